//! Small helpers over roxmltree that turn every failure into a
//! [`ModelError`] naming the file, the element path and the line.

use super::error::ModelError;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use roxmltree::{Document, Node};
use std::path::Path;

/// Parses `text` as XML; a syntax error becomes [`ModelError::Xml`] with
/// roxmltree's line and column.
pub(crate) fn parse_document<'a>(text: &'a str, file: &Path) -> Result<Document<'a>, ModelError> {
    Document::parse(text).map_err(|e| {
        let pos = e.pos();
        ModelError::Xml {
            file: file.to_path_buf(),
            line: pos.row,
            column: pos.col,
            message: e.to_string(),
        }
    })
}

/// An XML document being read, with the file it came from.
#[derive(Clone, Copy)]
pub(crate) struct XmlFile<'a, 'input> {
    pub doc: &'a Document<'input>,
    pub file: &'a Path,
}

impl<'a, 'input> XmlFile<'a, 'input> {
    pub fn new(doc: &'a Document<'input>, file: &'a Path) -> Self {
        Self { doc, file }
    }

    /// 1-based line of the element's start tag.
    pub fn line(&self, node: Node) -> u32 {
        self.doc.text_pos_at(node.range().start).row
    }

    /// `world/model[wall]/link[l]/collision[c]`: the element's ancestry below
    /// the document root, with `name` attributes, for error messages.
    pub fn describe(&self, node: Node) -> String {
        let mut parts: Vec<String> = node
            .ancestors()
            .filter(|n| n.is_element())
            .map(|n| match n.attribute("name") {
                Some(name) => format!("{}[{}]", n.tag_name().name(), name),
                None => n.tag_name().name().to_string(),
            })
            .collect();
        // Drop the document element (<sdf>, <robot>) unless it is the node.
        if parts.len() > 1 {
            parts.pop();
        }
        parts.reverse();
        parts.join("/")
    }

    pub fn invalid(&self, node: Node, message: impl Into<String>) -> ModelError {
        ModelError::Invalid {
            file: self.file.to_path_buf(),
            element: self.describe(node),
            line: self.line(node),
            message: message.into(),
        }
    }

    pub fn unsupported(&self, node: Node, message: impl Into<String>) -> ModelError {
        ModelError::Unsupported {
            file: self.file.to_path_buf(),
            element: self.describe(node),
            line: self.line(node),
            message: message.into(),
        }
    }

    pub fn bad_number(&self, node: Node, text: &str, expected: &str) -> ModelError {
        ModelError::BadNumber {
            file: self.file.to_path_buf(),
            element: self.describe(node),
            line: self.line(node),
            text: crate::input_file::clip(text, 40),
            expected: expected.to_string(),
        }
    }

    /// First child element called `name`.
    pub fn child(&self, node: Node<'a, 'input>, name: &str) -> Option<Node<'a, 'input>> {
        node.children().find(|c| c.is_element() && c.tag_name().name() == name)
    }

    /// All child elements called `name`.
    pub fn children(&self, node: Node<'a, 'input>, name: &'a str) -> impl Iterator<Item = Node<'a, 'input>> + 'a {
        node.children().filter(move |c| c.is_element() && c.tag_name().name() == name)
    }

    /// First child element called `name`, or an error naming the parent.
    pub fn require_child(&self, node: Node<'a, 'input>, name: &str) -> Result<Node<'a, 'input>, ModelError> {
        self.child(node, name)
            .ok_or_else(|| self.invalid(node, format!("missing required element <{name}>")))
    }

    /// A required attribute.
    pub fn require_attr(&self, node: Node<'a, 'input>, name: &str) -> Result<&'a str, ModelError> {
        node.attribute(name)
            .ok_or_else(|| self.invalid(node, format!("missing required attribute {name:?}")))
    }

    /// The element's text, trimmed ("" when empty).
    pub fn text(&self, node: Node<'a, 'input>) -> &'a str {
        node.text().map(str::trim).unwrap_or("")
    }

    /// The element's text as one finite number.
    pub fn f64_of(&self, node: Node) -> Result<f64, ModelError> {
        let text = node.text().map(str::trim).unwrap_or("");
        parse_f64(text).ok_or_else(|| self.bad_number(node, text, "a finite number"))
    }

    /// The element's text as exactly `N` finite numbers separated by blanks.
    pub fn vec_of<const N: usize>(&self, node: Node) -> Result<[f64; N], ModelError> {
        let text = node.text().map(str::trim).unwrap_or("");
        parse_vec::<N>(text).ok_or_else(|| self.bad_number(node, text, &format!("{N} finite numbers")))
    }

    /// The element's text as an unsigned integer.
    pub fn u32_of(&self, node: Node) -> Result<u32, ModelError> {
        let text = node.text().map(str::trim).unwrap_or("");
        text.parse::<u32>()
            .map_err(|_| self.bad_number(node, text, "a non-negative integer"))
    }

    /// The element's text as a boolean: `true`/`false`/`1`/`0` as SDF and
    /// Gazebo plugins accept them.
    pub fn bool_of(&self, node: Node) -> Result<bool, ModelError> {
        let text = node.text().map(str::trim).unwrap_or("");
        match text.to_ascii_lowercase().as_str() {
            "true" | "1" => Ok(true),
            "false" | "0" => Ok(false),
            _ => Err(self.bad_number(node, text, "a boolean (true, false, 1, 0)")),
        }
    }

    /// Optional child number with a default.
    pub fn child_f64(&self, node: Node<'a, 'input>, name: &str, default: f64) -> Result<f64, ModelError> {
        match self.child(node, name) {
            Some(c) => self.f64_of(c),
            None => Ok(default),
        }
    }

    /// Optional child integer with a default.
    pub fn child_u32(&self, node: Node<'a, 'input>, name: &str, default: u32) -> Result<u32, ModelError> {
        match self.child(node, name) {
            Some(c) => self.u32_of(c),
            None => Ok(default),
        }
    }

    /// Optional child boolean with a default.
    pub fn child_bool(&self, node: Node<'a, 'input>, name: &str, default: bool) -> Result<bool, ModelError> {
        match self.child(node, name) {
            Some(c) => self.bool_of(c),
            None => Ok(default),
        }
    }

    /// Optional child text with a default.
    pub fn child_text(&self, node: Node<'a, 'input>, name: &str, default: &str) -> String {
        match self.child(node, name) {
            Some(c) => self.text(c).to_string(),
            None => default.to_string(),
        }
    }

    /// The `<pose>` child of `node` (identity when absent), as SDF writes it:
    /// `x y z roll pitch yaw` in metres and radians, fixed-axis roll-pitch-yaw
    /// (the same convention as URDF's `rpy`). SDF 1.9's `degrees="true"` and
    /// `rotation_format="quat_xyzw"` are honoured; a frame reference
    /// (`relative_to`, or the older `frame`) is rejected, because this subset
    /// always composes poses along the element tree.
    pub fn pose_child(&self, node: Node<'a, 'input>) -> Result<Isometry3<f64>, ModelError> {
        match self.child(node, "pose") {
            Some(p) => self.pose_of(p),
            None => Ok(Isometry3::identity()),
        }
    }

    /// Parses a `<pose>` element; see [`XmlFile::pose_child`].
    pub fn pose_of(&self, p: Node) -> Result<Isometry3<f64>, ModelError> {
        for attr in ["relative_to", "frame"] {
            if let Some(frame) = p.attribute(attr) {
                if !frame.trim().is_empty() {
                    return Err(self.unsupported(
                        p,
                        format!(
                            "<pose {attr}=\"{frame}\">: poses are always relative to the parent element in this SDF subset; \
                             remove the attribute and give the pose in the parent's frame"
                        ),
                    ));
                }
            }
        }
        let text = p.text().map(str::trim).unwrap_or("");
        let quat = match p.attribute("rotation_format") {
            None | Some("euler_rpy") => false,
            Some("quat_xyzw") => true,
            Some(other) => {
                return Err(self.unsupported(p, format!("rotation_format {other:?} (use euler_rpy or quat_xyzw)")))
            }
        };
        if quat {
            let v = parse_vec::<7>(text).ok_or_else(|| self.bad_number(p, text, "7 numbers: x y z qx qy qz qw"))?;
            if let Some(problem) = v.iter().find_map(|&c| super::limits::coord_problem(c)) {
                return Err(self.invalid(p, format!("pose {problem}")));
            }
            let q = Quaternion::new(v[6], v[3], v[4], v[5]);
            if q.norm() < 1e-9 {
                return Err(self.bad_number(p, text, "a non-zero quaternion"));
            }
            return Ok(Isometry3::from_parts(
                Translation3::new(v[0], v[1], v[2]),
                UnitQuaternion::from_quaternion(q),
            ));
        }
        let degrees = match p.attribute("degrees") {
            None => false,
            Some(d) => match d.trim() {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(self.bad_number(p, d, "a boolean degrees attribute")),
            },
        };
        let v = parse_vec::<6>(text).ok_or_else(|| self.bad_number(p, text, "6 numbers: x y z roll pitch yaw"))?;
        if let Some(problem) = v.iter().find_map(|&c| super::limits::coord_problem(c)) {
            return Err(self.invalid(p, format!("pose {problem}")));
        }
        let k = if degrees { std::f64::consts::PI / 180.0 } else { 1.0 };
        Ok(xyz_rpy(
            [v[0], v[1], v[2]],
            [v[3] * k, v[4] * k, v[5] * k],
        ))
    }
}

/// A pose from a translation and fixed-axis roll, pitch, yaw (radians):
/// R = Rz(yaw) Ry(pitch) Rx(roll), the URDF and SDF convention.
pub(crate) fn xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// One finite number; `None` for anything else (including NaN and inf,
/// which no description file means on purpose).
pub(crate) fn parse_f64(text: &str) -> Option<f64> {
    text.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Exactly `N` finite numbers separated by whitespace.
pub(crate) fn parse_vec<const N: usize>(text: &str) -> Option<[f64; N]> {
    let mut out = [0.0; N];
    let mut it = text.split_whitespace();
    for slot in out.iter_mut() {
        *slot = parse_f64(it.next()?)?;
    }
    if it.next().is_some() {
        return None;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_vec_needs_exact_count_of_finite_numbers() {
        assert_eq!(parse_vec::<3>("1 2.5 -3"), Some([1.0, 2.5, -3.0]));
        assert_eq!(parse_vec::<3>("1 2"), None);
        assert_eq!(parse_vec::<3>("1 2 3 4"), None);
        assert_eq!(parse_vec::<3>("1 x 3"), None);
        assert_eq!(parse_vec::<1>("nan"), None);
        assert_eq!(parse_vec::<1>("inf"), None);
    }

    #[test]
    fn rpy_is_fixed_axis_roll_then_pitch_then_yaw() {
        // Yaw 90 degrees maps +x to +y; roll 90 then yaw 90 maps +z to +x
        // (roll turns z into -y, yaw turns -y into +x).
        let p = xyz_rpy([0.0; 3], [std::f64::consts::FRAC_PI_2, 0.0, std::f64::consts::FRAC_PI_2]);
        let z = p * nalgebra::Vector3::z();
        assert!((z - nalgebra::Vector3::x()).norm() < 1e-12, "{z}");
    }

    #[test]
    fn pose_relative_to_is_rejected_with_line() {
        let xml = "<sdf>\n<model name='m'>\n<pose relative_to='other'>1 2 3 0 0 0</pose>\n</model></sdf>";
        let doc = parse_document(xml, Path::new("t.sdf")).unwrap();
        let f = XmlFile::new(&doc, Path::new("t.sdf"));
        let model = doc.root_element().first_element_child().unwrap();
        let err = f.pose_child(model).unwrap_err();
        match &err {
            ModelError::Unsupported { line, element, message, .. } => {
                assert_eq!(*line, 3);
                assert_eq!(element, "model[m]/pose");
                assert!(message.contains("relative_to"), "{message}");
            }
            other => panic!("unexpected {other:?}"),
        }
    }

    #[test]
    fn pose_degrees_and_quaternion() {
        let xml = "<sdf><a><pose degrees='true'>0 0 0 0 0 90</pose></a>\
                   <b><pose rotation_format='quat_xyzw'>1 0 0 0 0 0.7071067811865476 0.7071067811865476</pose></b></sdf>";
        let doc = parse_document(xml, Path::new("t.sdf")).unwrap();
        let f = XmlFile::new(&doc, Path::new("t.sdf"));
        let mut it = doc.root_element().children().filter(|n| n.is_element());
        let a = f.pose_child(it.next().unwrap()).unwrap();
        let b = f.pose_child(it.next().unwrap()).unwrap();
        let ya = (a * nalgebra::Vector3::x()).y;
        let yb = (b * nalgebra::Vector3::x()).y;
        assert!((ya - 1.0).abs() < 1e-12 && (yb - 1.0).abs() < 1e-9);
        assert!((b.translation.vector.x - 1.0).abs() < 1e-12);
    }
}
