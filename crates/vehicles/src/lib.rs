//! Ready vehicle models for kane-vbi, by name.
//!
//! Every model is a RON description under `ron/` (embedded at compile time), with the source
//! of its parameters cited in the file.
#![warn(missing_docs)]

use kane_core::model::{ModelError, Vehicle};

pub mod paper;

pub use paper::{BDouble, BDoubleParams, Sa5, Sa5Params, Sa6, Sa6Params};

/// Built-in models: (name, RON source).
const BUILTIN: &[(&str, &str)] = &[
    ("b-double", include_str!("../ron/b-double.ron")),
    ("sa6", include_str!("../ron/sa6.ron")),
    ("sa5", include_str!("../ron/sa5.ron")),
];

/// Names of the built-in vehicles.
pub fn names() -> Vec<&'static str> {
    BUILTIN.iter().map(|b| b.0).collect()
}

/// The RON source of a built-in vehicle.
pub fn ron_source(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|b| b.0 == name).map(|b| b.1)
}

/// A built-in vehicle by name.
pub fn by_name(name: &str) -> Option<Vehicle> {
    ron_source(name).map(|src| Vehicle::from_ron(src).expect("built-in vehicles parse"))
}

/// A built-in vehicle by name, or a clear error listing the names.
pub fn lookup(name: &str) -> Result<Vehicle, ModelError> {
    by_name(name).ok_or_else(|| ModelError::Unknown {
        place: "vehicle".into(),
        kind: "built-in vehicle",
        name: name.to_string(),
        hint: {
            let hint = kane_core::model::did_you_mean(name, names());
            if hint.is_empty() {
                format!(" (built-in: {})", names().join(", "))
            } else {
                hint
            }
        },
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_builtin_parses_and_round_trips() {
        for name in super::names() {
            let v = super::by_name(name).unwrap();
            let again = kane_core::Vehicle::from_ron(&v.to_ron()).unwrap();
            assert_eq!(v, again, "{name}");
        }
    }
}
