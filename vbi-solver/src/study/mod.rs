//! Many crossings: parametric grids of scenarios, superposition of crossings that share their
//! system matrices, and resumable, shardable sweeps to CSV. No user interface: a front end
//! observes a sweep through [`sweep::Progress`].

pub mod batch;
mod definition;
pub mod stock;
pub mod sweep;

pub use definition::{
    AxisError, Case, FileDigests, MAX_CASES, NUMERICS_VERSION, Study, StudyError, case_identity,
    derive_seed, groups, parse_axis, parse_roughness_axis, stable_id,
};
