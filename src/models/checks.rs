//! Range checks shared by the models' parameter validation: each names the first bad
//! parameter and its value, so an FMU can pass the message on to the user unchanged.

/// Every value must be finite and `> 0`.
pub fn all_positive(values: &[(&str, f64)]) -> Result<(), String> {
    match values.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
        Some((name, v)) => Err(format!("{name} = {v} must be > 0")),
        None => Ok(()),
    }
}

/// Every value must be finite and `>= 0`.
pub fn all_non_negative(values: &[(&str, f64)]) -> Result<(), String> {
    match values.iter().find(|(_, v)| !(v.is_finite() && *v >= 0.0)) {
        Some((name, v)) => Err(format!("{name} = {v} must be >= 0")),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_first_bad_value() {
        assert_eq!(
            all_positive(&[("a", 1.0), ("b", 0.0)]).unwrap_err(),
            "b = 0 must be > 0"
        );
        assert!(all_positive(&[("a", f64::NAN)]).is_err());
        assert!(all_non_negative(&[("a", 0.0)]).is_ok());
        assert!(
            all_non_negative(&[("a", -1e-9)])
                .unwrap_err()
                .starts_with("a = ")
        );
        assert!(all_non_negative(&[("a", f64::INFINITY)]).is_err());
    }
}
