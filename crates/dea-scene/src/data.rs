//! Measured data files: CSV with a header row naming the columns, numbers in SI units.

use std::path::Path;

use crate::SceneError;

/// The largest data file read, in bytes.
pub const MAX_DATA_BYTES: u64 = 16 << 20;

/// The bytes of a data file at `path` (relative to `directory`, the scene's; `-` is standard
/// input) as UTF-8 text, at most [`MAX_DATA_BYTES`]. Errors name the key `data`.
fn read_text(directory: Option<&Path>, path: &str) -> Result<String, SceneError> {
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
    String::from_utf8(bytes).map_err(|e| {
        SceneError::invalid(
            "data",
            format!("{path:?}"),
            format!(
                "UTF-8 text (byte {} is invalid)",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// Reads a CSV of steady amplitudes, header `frequency,amplitude` (Hz, m), at `path` (relative
/// to `directory`, the scene's; `-` is standard input). Errors name the key `data` and the
/// line.
pub fn read_amplitudes(directory: Option<&Path>, path: &str) -> Result<Vec<[f64; 2]>, SceneError> {
    parse_amplitudes(&read_text(directory, path)?, path)
}

/// Reads a two-column CSV of measurements: its header's two names and its rows, numbers,
/// the first column finite and strictly increasing (sorted, no duplicates), the second finite.
pub fn read_measurements(
    directory: Option<&Path>,
    path: &str,
) -> Result<([String; 2], Vec<[f64; 2]>), SceneError> {
    parse_pairs(&read_text(directory, path)?, path)
}

/// Parses a two-column CSV (`name` names it in errors): the header's names and the rows. Lines
/// that are empty or start with `#` are skipped.
pub fn parse_pairs(text: &str, name: &str) -> Result<([String; 2], Vec<[f64; 2]>), SceneError> {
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
            "a CSV with a header of two column names and at least one row (the file is empty)",
        ));
    };
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let [x, y] = cols.as_slice() else {
        return Err(bad(i, "a header of two column names"));
    };
    let header = [(*x).to_string(), (*y).to_string()];
    let mut points: Vec<[f64; 2]> = Vec::new();
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let pair = match cells.as_slice() {
            [a, b] => a.parse::<f64>().ok().zip(b.parse::<f64>().ok()),
            _ => None,
        };
        let Some((a, b)) = pair.filter(|(a, b)| a.is_finite() && b.is_finite()) else {
            return Err(bad(
                i,
                &format!("two numbers, {},{}, both finite", header[0], header[1]),
            ));
        };
        if let Some(last) = points.last()
            && a <= last[0]
        {
            return Err(bad(
                i,
                &format!(
                    "{} = {a} above the previous row's {}: sorted, without duplicates",
                    header[0], last[0]
                ),
            ));
        }
        points.push([a, b]);
    }
    if points.is_empty() {
        return Err(bad(i, "at least one row after the header"));
    }
    Ok((header, points))
}

/// Parses the text of a `frequency,amplitude` CSV (`name` names it in errors). Lines that are
/// empty or start with `#` are skipped.
pub fn parse_amplitudes(text: &str, name: &str) -> Result<Vec<[f64; 2]>, SceneError> {
    let (header, points) = parse_pairs(text, name)?;
    if header != ["frequency", "amplitude"] {
        return Err(SceneError::invalid(
            "data",
            format!("{name:?} header {:?}", header.join(",")),
            "the header frequency,amplitude (Hz, m)",
        ));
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
