//! The validation rules, each written once. Every check returns the value it accepts, so a
//! constructor reads `let mass = positive("mass", mass)?;`.

use crate::ParameterError;

/// A finite number.
pub fn finite(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParameterError::new(name, value, "finite"))
    }
}

/// A finite number greater than zero.
pub fn positive(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ParameterError::new(
            name,
            value,
            "finite and greater than zero",
        ))
    }
}

/// A finite number at least zero.
pub fn non_negative(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ParameterError::new(name, value, "finite and at least zero"))
    }
}

/// A finite number in the open interval (0, 1): a relative tolerance, a fraction.
pub fn fraction(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() && value > 0.0 && value < 1.0 {
        Ok(value)
    } else {
        Err(ParameterError::new(
            name,
            value,
            "finite, greater than zero and less than one",
        ))
    }
}

/// A finite number at least `min`; `requirement` states the bound in words.
pub fn at_least(
    name: &'static str,
    value: f64,
    min: f64,
    requirement: &'static str,
) -> Result<f64, ParameterError> {
    if value.is_finite() && value >= min {
        Ok(value)
    } else {
        Err(ParameterError::new(name, value, requirement))
    }
}

/// A count in `min..=max`; `requirement` states the bounds in words.
pub fn count(
    name: &'static str,
    value: usize,
    min: usize,
    max: usize,
    requirement: &'static str,
) -> Result<usize, ParameterError> {
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(ParameterError::count(name, value, requirement))
    }
}

/// A count of at least one (steps, iterations, segments, periods).
pub fn at_least_one(name: &'static str, value: usize) -> Result<usize, ParameterError> {
    count(name, value, 1, usize::MAX, "at least 1")
}

/// A non-empty list of finite numbers, each greater than zero and greater than the one before.
/// An empty list is reported with its length, 0.
pub fn increasing_positive(name: &'static str, values: &[f64]) -> Result<(), ParameterError> {
    ordered(
        name,
        values,
        |last, v| v > last,
        "finite, greater than zero and increasing",
    )
}

/// A non-empty list of finite numbers, each at least zero and at least the one before.
/// An empty list is reported with its length, 0.
pub fn non_decreasing(name: &'static str, values: &[f64]) -> Result<(), ParameterError> {
    ordered(
        name,
        values,
        |last, v| v >= last,
        "finite, non-negative and non-decreasing",
    )
}

/// A non-empty list of finite numbers in which each value `follows` the one before (the first
/// follows 0).
fn ordered(
    name: &'static str,
    values: &[f64],
    follows: fn(f64, f64) -> bool,
    requirement: &'static str,
) -> Result<(), ParameterError> {
    if values.is_empty() {
        return Err(ParameterError::count(
            name,
            0,
            "a list of at least one value",
        ));
    }
    let mut last = 0.0;
    for &v in values {
        if !(v.is_finite() && follows(last, v)) {
            return Err(ParameterError::new(name, v, requirement));
        }
        last = v;
    }
    Ok(())
}
