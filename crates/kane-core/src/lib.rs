//! kane-core: Kane's method for multibody vehicle models, symbolically.
#![warn(missing_docs)]

pub mod codegen;
pub mod kane;
pub mod lower;
pub mod mech;
pub mod model;
#[cfg(feature = "numeric")]
pub mod numeric;
pub mod sym;

pub use lower::{Derivation, derive};
pub use model::{ModelError, StaticLoads, Vehicle};
