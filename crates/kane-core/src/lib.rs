//! kane-core: Kane's method for multibody vehicle models, symbolically.
#![warn(missing_docs)]

#[cfg(feature = "numeric")]
pub mod numeric;
pub mod sym;
