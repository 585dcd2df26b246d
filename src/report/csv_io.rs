//! The CSV files of a run directory, through the `csv` crate and serde: a
//! row is a struct, written in its field order and read back by header name.
//!
//! Numbers keep the form the files have always had, Rust's `Display` (the
//! shortest text that parses back to the same bits: `1`, `0.25`,
//! `0.0000001`), not the csv crate's own (`1.0`, `1e-7`): plots, other tools
//! and byte-for-byte comparisons of runs read these files. Row types opt in
//! per field with `#[serde(serialize_with = "csv_io::display")]`. Rows are
//! plain numbers and words, so no field is ever quoted.

use serde::de::{DeserializeOwned, DeserializeSeed, Deserializer, MapAccess, Visitor};
use serde::ser::Serializer;
use serde::{Deserialize, Serialize};
use std::cell::Cell;
use std::fmt::{self, Display};

/// Serializes a value with its `Display` form.
pub(crate) fn display<T: Display, S: Serializer>(value: &T, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(value)
}

/// [`display`] for an optional value; `None` is an empty field.
pub(crate) fn display_opt<T: Display, S: Serializer>(
    value: &Option<T>,
    s: S,
) -> Result<S::Ok, S::Error> {
    match value {
        Some(v) => s.collect_str(v),
        None => s.serialize_none(),
    }
}

/// A flag written as `1` or `0`.
pub(crate) mod bool_digit {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(value: &bool, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u8(u8::from(*value))
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
        match u8::deserialize(d)? {
            0 => Ok(false),
            1 => Ok(true),
            n => Err(serde::de::Error::custom(format!("{n} is neither 0 nor 1"))),
        }
    }
}

/// A header line (when given) and one line per row, each ended by `\n`.
pub(crate) fn to_csv<T: Serialize>(
    header: Option<&[&str]>,
    rows: impl IntoIterator<Item = T>,
) -> Vec<u8> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    // Into memory, rows of scalars: nothing here can fail but a row type
    // with a nested field, which is a bug.
    const BUG: &str = "a CSV row is a struct of scalars written to memory";
    if let Some(h) = header {
        w.write_record(h).expect(BUG);
    }
    for row in rows {
        w.serialize(row).expect(BUG);
    }
    w.into_inner().expect(BUG)
}

/// What is wrong with a CSV file, and where.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CsvError {
    /// 1-based line number.
    pub line: usize,
    pub message: String,
}

impl CsvError {
    fn new(line: u64, message: impl Into<String>) -> Self {
        Self {
            line: usize::try_from(line).unwrap_or(usize::MAX),
            message: message.into(),
        }
    }
}

/// The rows of a CSV text that starts with a header line, one at a time:
/// [`CsvRows::next_row`] reads a row, [`CsvRows::parse`] turns it into `T`
/// by column name, so a caller may stop before parsing a row. Fields are
/// trimmed; blank lines are skipped; the last line may lack its newline.
pub(crate) struct CsvRows<'a> {
    text: &'a [u8],
    reader: csv::Reader<&'a [u8]>,
    header: csv::StringRecord,
    row: csv::ByteRecord,
}

impl<'a> CsvRows<'a> {
    /// Reads the header, which must name every column of `required` (in any
    /// order, other columns allowed).
    pub fn new(text: &'a [u8], required: &[&str]) -> Result<Self, CsvError> {
        if text.is_empty() {
            return Err(CsvError::new(1, "empty file (no header)"));
        }
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            // Field counts are checked per row, with a clearer message.
            .flexible(true)
            .from_reader(text);
        let header = reader
            .headers()
            .map_err(|e| CsvError::new(1, format!("header: {e}")))?
            .clone();
        if let Some(missing) = required.iter().find(|c| !header.iter().any(|h| h == **c)) {
            return Err(CsvError::new(
                1,
                format!(
                    "the header '{}' has no column '{missing}' (expected '{}')",
                    header.iter().collect::<Vec<_>>().join(","),
                    required.join(",")
                ),
            ));
        }
        Ok(Self {
            text,
            reader,
            header,
            row: csv::ByteRecord::new(),
        })
    }

    /// The header's column names.
    pub fn header(&self) -> &csv::StringRecord {
        &self.header
    }

    /// Reads the next row (without parsing it), skipping blank lines;
    /// `false` at the end.
    pub fn next_row(&mut self) -> Result<bool, CsvError> {
        loop {
            let more = self
                .reader
                .read_byte_record(&mut self.row)
                .map_err(|e| CsvError::new(e.position().map_or(0, |p| p.line()), e.to_string()))?;
            // The reader skips empty lines itself; this skips lines of spaces.
            let blank = self.row.len() == 1 && self.row[0].is_empty();
            if !more || !blank {
                return Ok(more);
            }
        }
    }

    /// 1-based line of the row last read.
    pub fn line(&self) -> usize {
        let Some(pos) = self.row.position() else {
            return 0;
        };
        // A row's position is where the reader began to look for it, before
        // the empty lines it skipped.
        let start = usize::try_from(pos.byte())
            .unwrap_or(usize::MAX)
            .min(self.text.len());
        let skipped = self.text[start..]
            .iter()
            .take_while(|&&b| b == b'\n' || b == b'\r')
            .filter(|&&b| b == b'\n')
            .count();
        usize::try_from(pos.line())
            .unwrap_or(usize::MAX)
            .saturating_add(skipped)
    }

    /// Bytes of the text up to the end of the row last read (after its
    /// newline), or of the header before any row.
    pub fn end_byte(&self) -> usize {
        self.reader.position().byte() as usize
    }

    /// The row last read as a `T`. The error names the column and its value.
    pub fn parse<T: DeserializeOwned>(&self) -> Result<T, CsvError> {
        let line = self.line() as u64;
        if self.row.len() != self.header.len() {
            return Err(CsvError::new(
                line,
                format!(
                    "expected {} fields, found {}",
                    self.header.len(),
                    self.row.len()
                ),
            ));
        }
        let header = csv::ByteRecord::from(self.header.clone());
        let e = match self.row.deserialize(Some(&header)) {
            Ok(value) => return Ok(value),
            Err(e) => e,
        };
        let csv::ErrorKind::Deserialize { err, .. } = e.kind() else {
            return Err(CsvError::new(line, e.to_string()));
        };
        // csv knows the field of a number that does not parse, not of a
        // value a visitor refused (an unknown outcome word): count the
        // fields read until the failure.
        let column = match err.field() {
            Some(i) => usize::try_from(i).ok(),
            None => match self.row.deserialize::<FailedAt<T>>(Some(&header)) {
                Ok(FailedAt(Err(i))) => Some(i),
                _ => None,
            },
        }
        .filter(|&i| i < self.row.len());
        let message = match column {
            Some(i) => format!(
                "column '{}': '{}': {}",
                &self.header[i],
                String::from_utf8_lossy(&self.row[i]),
                err.kind()
            ),
            None => err.kind().to_string(),
        };
        Err(CsvError::new(line, message))
    }
}

/// A row `T` (a struct of scalars), or the index of the field whose value
/// it refused: csv hands a struct its fields as map entries in column
/// order, so the failing column is the number of values read, less one.
struct FailedAt<T>(Result<T, usize>);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for FailedAt<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let values = Cell::new(0);
        let row = T::deserialize(Counting {
            inner: d,
            values: &values,
        });
        Ok(Self(row.map_err(|_| values.get().saturating_sub(1))))
    }
}

/// Wraps csv's deserializer, then the struct's visitor, then csv's map
/// access, to count the values read ([`FailedAt`]).
struct Counting<'a, X> {
    inner: X,
    values: &'a Cell<usize>,
}

impl<'de, D: Deserializer<'de>> Deserializer<'de> for Counting<'_, D> {
    type Error = D::Error;

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, D::Error> {
        let visitor = Counting {
            inner: visitor,
            values: self.values,
        };
        self.inner.deserialize_struct(name, fields, visitor)
    }

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, D::Error> {
        self.inner.deserialize_any(visitor)
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf option unit unit_struct newtype_struct seq tuple
        tuple_struct map enum identifier ignored_any
    }
}

impl<'de, V: Visitor<'de>> Visitor<'de> for Counting<'_, V> {
    type Value = V::Value;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        self.inner.expecting(f)
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<V::Value, A::Error> {
        self.inner.visit_map(Counting {
            inner: map,
            values: self.values,
        })
    }
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for Counting<'_, A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        self.inner.next_key_seed(seed)
    }

    fn next_value_seed<S: DeserializeSeed<'de>>(&mut self, seed: S) -> Result<S::Value, A::Error> {
        self.values.set(self.values.get() + 1);
        self.inner.next_value_seed(seed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Row {
        #[serde(serialize_with = "display")]
        x: f64,
        #[serde(serialize_with = "display_opt")]
        y: Option<f64>,
        #[serde(with = "bool_digit")]
        flag: bool,
    }

    fn rows(text: &str) -> Result<Vec<Row>, CsvError> {
        let mut r = CsvRows::new(text.as_bytes(), &["x", "y", "flag"])?;
        let mut out = Vec::new();
        while r.next_row()? {
            out.push(r.parse()?);
        }
        Ok(out)
    }

    #[test]
    fn numbers_are_written_as_display_and_read_back_exactly() {
        let data = [
            Row {
                x: 1.0,
                y: Some(1e-7),
                flag: true,
            },
            Row {
                x: 0.1 + 0.2,
                y: None,
                flag: false,
            },
        ];
        let text = String::from_utf8(to_csv(Some(&["x", "y", "flag"]), &data)).unwrap();
        assert_eq!(text, "x,y,flag\n1,0.0000001,1\n0.30000000000000004,,0\n");
        assert_eq!(rows(&text).unwrap(), data);
    }

    #[test]
    fn columns_are_found_by_name() {
        let got = rows("flag , y,x\n1, 2 ,3\n\n  \n0,,4").unwrap();
        assert_eq!(
            got[0],
            Row {
                x: 3.0,
                y: Some(2.0),
                flag: true
            }
        );
        assert_eq!(
            got[1],
            Row {
                x: 4.0,
                y: None,
                flag: false
            }
        );
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = rows("x,y,flag\n1,2,1\n1,b,0\n").unwrap_err();
        assert_eq!(e.line, 3);
        assert!(e.message.contains("column 'y': 'b'"), "{e:?}");
        let e = rows("x,y,flag\n1,2,7\n").unwrap_err();
        assert_eq!(
            (e.line, e.message.as_str()),
            (2, "column 'flag': '7': 7 is neither 0 nor 1")
        );
        let e = rows("flag,other,x,y\n1,z,1,a\n").unwrap_err();
        assert_eq!(e.message, "column 'y': 'a': invalid float literal");
        let e = rows("flag,other,x,y\n2,z,1,a\n").unwrap_err();
        assert_eq!(e.message, "column 'flag': '2': 2 is neither 0 nor 1");
        let e = rows("x,y,flag\n\n1,b,0\n").unwrap_err();
        assert_eq!(e.line, 3, "{e:?}");
        let e = rows("x,y,flag\n1,2\n").unwrap_err();
        assert_eq!(
            (e.line, e.message.as_str()),
            (2, "expected 3 fields, found 2")
        );
        let e = rows("x,flag\n1,1\n").unwrap_err();
        assert!(e.line == 1 && e.message.contains("no column 'y'"), "{e:?}");
        assert_eq!(rows("").unwrap_err().line, 1);
    }
}
