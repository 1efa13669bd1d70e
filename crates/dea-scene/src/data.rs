//! Measured data files: CSV with a header row naming the columns, numbers in SI units.

use std::path::Path;

use crate::SceneError;

/// The largest data file read, in bytes.
pub const MAX_DATA_BYTES: u64 = 16 << 20;

/// Reads a CSV of steady amplitudes, header `frequency,amplitude` (Hz, m), at `path` (relative
/// to `directory`, the scene's; `-` is standard input). Errors name the key `data` and the
/// line.
pub fn read_amplitudes(directory: Option<&Path>, path: &str) -> Result<Vec<[f64; 2]>, SceneError> {
    let full = match directory {
        Some(d) if path != "-" && Path::new(path).is_relative() => d.join(path),
        _ => Path::new(path).to_path_buf(),
    };
    let bytes = crate::files::read_bounded(&full, MAX_DATA_BYTES).map_err(|e| {
        SceneError::invalid(
            "data",
            format!("{:?}", full.display().to_string()),
            format!("a readable data file ({e})"),
        )
    })?;
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        SceneError::invalid(
            "data",
            format!("{path:?}"),
            format!("UTF-8 text (byte {} is invalid)", e.valid_up_to()),
        )
    })?;
    parse_amplitudes(text, path)
}

/// Parses the text of a `frequency,amplitude` CSV (`name` names it in errors). Lines that are
/// empty or start with `#` are skipped.
pub fn parse_amplitudes(text: &str, name: &str) -> Result<Vec<[f64; 2]>, SceneError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let bad = |line: usize, why: &str| {
        SceneError::invalid("data", format!("{name:?} line {}", line + 1), why)
    };
    let Some((i, header)) = lines.next() else {
        return Err(bad(
            0,
            "a CSV with the header frequency,amplitude and at least one row (the file is empty)",
        ));
    };
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    if cols != ["frequency", "amplitude"] {
        return Err(bad(i, "the header frequency,amplitude (Hz, m)"));
    }
    let mut points = Vec::new();
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let [f, a] = cells.as_slice() else {
            return Err(bad(i, "two numbers, frequency,amplitude"));
        };
        let (Ok(f), Ok(a)) = (f.parse::<f64>(), a.parse::<f64>()) else {
            return Err(bad(i, "two numbers, frequency,amplitude"));
        };
        points.push([f, a]);
    }
    check_amplitudes(points, "data")
}

/// Checks measured amplitudes: at least one point, frequencies finite, positive and strictly
/// increasing, amplitudes finite and positive.
pub fn check_amplitudes(points: Vec<[f64; 2]>, key: &str) -> Result<Vec<[f64; 2]>, SceneError> {
    if points.is_empty() {
        return Err(SceneError::invalid(
            key,
            "(no rows)",
            "at least one measured point",
        ));
    }
    for (i, w) in points.iter().enumerate() {
        let [f, a] = *w;
        if !(f.is_finite() && f > 0.0) {
            return Err(SceneError::invalid(
                format!("{key}[{i}].frequency"),
                f,
                "finite and positive, in Hz",
            ));
        }
        if !(a.is_finite() && a > 0.0) {
            return Err(SceneError::invalid(
                format!("{key}[{i}].amplitude"),
                a,
                "finite and positive, in m",
            ));
        }
        if i > 0 && f <= points[i - 1][0] {
            return Err(SceneError::invalid(
                format!("{key}[{i}].frequency"),
                f,
                format!(
                    "above the previous frequency ({}): the data must be sorted by frequency",
                    points[i - 1][0]
                ),
            ));
        }
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_sorted_amplitudes_and_refuses_the_rest() {
        let ok = parse_amplitudes(
            "# measured\nfrequency,amplitude\n21,1e-3\n22.5,2e-3\n",
            "d.csv",
        )
        .unwrap();
        assert_eq!(ok, [[21.0, 1e-3], [22.5, 2e-3]]);
        for (text, needle) in [
            ("", "empty"),
            ("frequency,amplitude\n", "at least one"),
            ("f,a\n1,2\n", "header"),
            ("frequency,amplitude\n1,x\n", "two numbers"),
            ("frequency,amplitude\n2,1e-3\n1,1e-3\n", "sorted"),
            ("frequency,amplitude\n1,-1e-3\n", "positive"),
        ] {
            let e = parse_amplitudes(text, "d.csv").unwrap_err().to_string();
            assert!(e.contains(needle), "{text:?}: {e}");
        }
    }
}
