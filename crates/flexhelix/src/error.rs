//! The error every module uses for a parameter outside its range.

/// A parameter outside its allowed range: its name, its value, its unit and what is allowed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{name} = {value:e}{unit}: must be {requirement}")]
pub struct InvalidParameter {
    pub name: &'static str,
    pub value: f64,
    /// The SI unit with a leading space (`" m"`), or empty for a pure number.
    pub unit: &'static str,
    pub requirement: &'static str,
}

impl InvalidParameter {
    /// `value` if it is positive and finite.
    ///
    /// # Errors
    /// [`InvalidParameter`] with the requirement "positive and finite".
    pub fn positive(name: &'static str, value: f64, unit: &'static str) -> Result<f64, Self> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(InvalidParameter { name, value, unit, requirement: "positive and finite" })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_value_unit_and_requirement() {
        assert_eq!(InvalidParameter::positive("radius", 2.0, " m"), Ok(2.0));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = InvalidParameter::positive("radius", bad, " m").unwrap_err();
            assert_eq!(e.to_string(), format!("radius = {bad:e} m: must be positive and finite"));
        }
    }
}
