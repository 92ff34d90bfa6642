//! Ready vehicle models for kane-vbi, by name.
//!
//! Each model is declared once, as a type written with [`kane_derive::vehicle!`]: the macro
//! derives its equations by Kane's method at compile time and generates straight-line code
//! for its matrices, and embeds its description (units, hitches, axles, parameters, and the
//! `source` of its numbers). [`builtin`] hands them out by name; the RON files under `ron/`
//! are generated from the declarations (for reading, or as a start for a file of your own)
//! and a test keeps them equal. The axle properties of the paper's Table 2 are declared once
//! for every model that uses them. "The paper" is [`PAPER`].
//!
//! | name | type | DOFs | parameters from |
//! |:---|:---|---:|:---|
//! | `b-double` | [`BDouble`] | 13 | paper Tables 1-2 |
//! | `sa6` | [`Sa6`] | 9 | paper Tables 1-2 |
//! | `sa5` | [`Sa5`] | 8 | paper Tables 1-2 |
//! | `b-double-3d` | [`BDoubleRoll`] | 23 | paper Tables 1-2; tracks and roll inertias illustrative |
//! | `sa6-3d` | [`Sa6Roll`] | 16 | paper Tables 1-2; tracks and roll inertias illustrative |
//! | `sa5-3d` | [`Sa5Roll`] | 14 | paper Tables 1-2; tracks and roll inertias illustrative |
//! | `sprung-mass` | [`SprungMass`] | 1 | illustrative |
//! | `quarter-car` | [`QuarterCar`] | 2 | Golden Car (Sayers 1995), scale illustrative |
//! | `rigid-2` | [`Rigid2`] | 4 | axles Table 2, body illustrative |
//! | `rigid-3` | [`Rigid3`] | 5 | axles Table 2, body illustrative |
//! | `rigid-3-walking-beam` | [`Rigid3WalkingBeam`] | 5 | axles Table 2, body and walking beam illustrative |
//! | `a-double` | [`ADouble`] | 16 | SA6 units (Table 1), dolly illustrative |
//! | `b-triple` | [`BTriple`] | 17 | B-double units (Table 1), combination illustrative |
//! | `b-train-<n>` | [`btrain`]`(n)` (run time) | 5 + 4n | as `b-triple` |
//!
//! By type, with its parameters as a struct:
//!
//! ```
//! use vehicles::{BDouble, BDoubleParams};
//! let p = BDoubleParams::default();
//! let m = BDouble::mass(&p); // nalgebra::SMatrix<f64, 13, 13>
//! assert_eq!(m[(0, 0)], 6550.0 + 18397.0 + 27375.0);
//! let v = BDouble::linear(&p).unwrap(); // kane_core::numeric::LinearVehicle
//! assert_eq!(v.dofs.len(), BDouble::DOF);
//! ```
//!
//! By name, at the declared values (what `vbi` does with a built-in name):
//!
//! ```
//! for b in vehicles::builtins() {
//!     let v = b.linear(None).unwrap(); // the compiled matrices, nothing derived
//!     assert_eq!(v.ndof(), b.dof());
//!     println!("{:<12} {:>3} DOFs  {}", b.name(), b.dof(), b.title());
//! }
//! let sa5 = vehicles::builtin("sa5").unwrap();
//! assert_eq!(sa5.type_name(), "Sa5");
//! assert!(sa5.source().contains(vehicles::PAPER));
//! ```
#![warn(missing_docs)]

use kane_core::model::{ModelError, Vehicle};

#[macro_use]
mod table2;
mod btrain;
pub mod paper;
pub mod paper3d;
mod registry;
pub mod trucks;
pub mod verification;

pub use btrain::btrain;
pub use paper::{BDouble, BDoubleParams, Sa5, Sa5Params, Sa6, Sa6Params};
pub use paper3d::{BDoubleRoll, BDoubleRollParams, Sa5Roll, Sa5RollParams, Sa6Roll, Sa6RollParams};
pub use registry::{Builtin, builtin, builtins};
pub use trucks::{
    ADouble, ADoubleParams, BTriple, BTripleParams, Rigid2, Rigid2Params, Rigid3, Rigid3Params,
    Rigid3WalkingBeam, Rigid3WalkingBeamParams,
};
pub use verification::{QuarterCar, QuarterCarParams, SprungMass, SprungMassParams};

/// The paper whose Tables 1-2 the built-in trucks take their numbers from, as their `source`
/// fields cite it.
pub const PAPER: &str = "\"Dynamic amplification of multi-span simply-supported prestressed concrete girder viaducts subjected to multi-body heavy vehicles\"";

/// Names of the built-in vehicles (the compiled types; see [`builtins`]).
pub fn names() -> Vec<&'static str> {
    builtins().iter().map(Builtin::name).collect()
}

/// The RON description of a built-in vehicle, as its `vehicle!` declaration generated it.
pub fn ron_source(name: &str) -> Option<&'static str> {
    builtin(name).map(|b: &'static Builtin| b.ron())
}

/// Trailers of the longest `b-train-<n>` by name.
pub const MAX_BTRAIN_TRAILERS: usize = 64;

/// A built-in vehicle by name; also `b-train-<n>` for [`btrain`]`(n)` (1 to
/// [`MAX_BTRAIN_TRAILERS`] trailers: a B-train has at least one).
pub fn by_name(name: &str) -> Option<Vehicle> {
    if let Some(n) = name.strip_prefix("b-train-") {
        return (n.parse::<usize>().ok())
            .filter(|n| (1..=MAX_BTRAIN_TRAILERS).contains(n))
            .map(btrain);
    }
    builtin(name).map(|b| b.description().clone())
}

/// A built-in vehicle by name, or a clear error listing the names.
pub fn lookup(name: &str) -> Result<Vehicle, ModelError> {
    by_name(name).ok_or_else(|| ModelError::Unknown {
        place: "vehicle".into(),
        kind: "built-in vehicle",
        name: name.to_string(),
        hint: {
            let hint = kane_core::model::did_you_mean(name, names());
            if name.starts_with("b-train-") {
                format!(" (b-train-<n> takes n = 1 to {MAX_BTRAIN_TRAILERS} trailers)")
            } else if hint.is_empty() {
                format!(" (built-in: {}, b-train-<n>)", names().join(", "))
            } else {
                hint
            }
        },
    })
}

#[cfg(test)]
mod tests {
    /// A B-train has 1 to 64 trailers by name; `b-train-0` (a prime mover whose trailer
    /// parameters go unused) is refused naming the range, not derived into a model that
    /// `vbi vehicle check` then faults for parameters the user cannot edit.
    #[test]
    fn b_trains_by_name_take_one_to_64_trailers() {
        assert!(super::by_name("b-train-1").is_some());
        assert!(super::by_name("b-train-64").is_some());
        for bad in ["b-train-0", "b-train-65", "b-train-x"] {
            assert!(super::by_name(bad).is_none(), "{bad}");
            let e = super::lookup(bad).unwrap_err().to_string();
            assert!(e.contains("b-train-<n> takes n = 1 to 64 trailers"), "{e}");
        }
    }

    #[test]
    fn every_builtin_parses_and_round_trips() {
        for name in super::names() {
            let v = super::by_name(name).unwrap();
            let again = kane_core::Vehicle::from_ron(&v.to_ron()).unwrap();
            assert_eq!(v, again, "{name}");
        }
    }
}
