//! kane-core: Kane's method for multibody vehicle models, symbolically.
#![warn(missing_docs)]
// Index loops mirror the matrix formulas they implement; iterator chains would hide them.
#![allow(clippy::needless_range_loop)]

pub mod codegen;
#[cfg(feature = "numeric")]
pub mod export;
pub mod kane;
pub mod lower;
pub mod mech;
pub mod model;
#[cfg(feature = "numeric")]
pub mod numeric;
pub mod sym;

pub use lower::{Derivation, derive};
pub use model::{ModelError, StaticLoads, Vehicle};
