//! The ranges every number of a description file must fall in, so that a
//! typo such as `1e308` is an error at load, not an obstacle that silently
//! vanishes from the scan (Bullet's broadphase drops shapes whose bounds
//! overflow) or a laser that never publishes.
//!
//! The limits are far outside anything a mobile-robot world holds, and each
//! error names the limit.

/// Largest size, radius, length or laser range, in metres.
pub const MAX_EXTENT_M: f64 = 1.0e4;
/// Largest pose coordinate (|x|, |y|, |z|), in metres, and largest angle in
/// radians.
pub const MAX_COORD: f64 = 1.0e5;
/// Most horizontal samples of one laser (Gazebo's LDS has 360, a Hokuyo
/// UTM-30LX 1081).
pub const MAX_LASER_SAMPLES: u32 = 20_000;
/// Most triangles in one mesh file.
pub const MAX_TRIANGLES: usize = 5_000_000;
/// Highest sensor, plugin or clock rate, in Hz.
pub const MAX_RATE_HZ: f64 = 1.0e5;

/// Formats a number for an error message: at most a few significant digits
/// (`1e308` prints as `1.000e308`, not as 309 digits).
pub fn num(v: f64) -> String {
    if v == 0.0 || (v.abs() >= 1e-3 && v.abs() < 1e6) {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else if v.is_finite() {
        format!("{v:.3e}")
    } else {
        format!("{v}")
    }
}

/// Why `v` is not a size (positive, at most [`MAX_EXTENT_M`]).
pub fn size_problem(v: f64) -> Option<String> {
    if !(v > 0.0) {
        Some(format!("must be positive, got {}", num(v)))
    } else if v > MAX_EXTENT_M {
        Some(format!("{} m is over the limit of {} m", num(v), num(MAX_EXTENT_M)))
    } else {
        None
    }
}

/// Why `v` is not a coordinate (finite, |v| at most [`MAX_COORD`]).
pub fn coord_problem(v: f64) -> Option<String> {
    if !v.is_finite() {
        Some(format!("must be finite, got {v}"))
    } else if v.abs() > MAX_COORD {
        Some(format!("{} is over the limit of +-{}", num(v), num(MAX_COORD)))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_short() {
        assert_eq!(num(1e308), "1.000e308");
        assert_eq!(num(0.25), "0.25");
        assert_eq!(num(-3.0), "-3");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(1.5e-7), "1.500e-7");
    }

    #[test]
    fn sizes_and_coordinates() {
        assert_eq!(size_problem(0.2), None);
        assert!(size_problem(0.0).unwrap().contains("positive"));
        assert!(size_problem(1e308).unwrap().contains("1.000e308 m is over the limit of 10000 m"));
        assert_eq!(coord_problem(-4.0), None);
        assert!(coord_problem(1e308).unwrap().contains("over the limit"));
    }
}
