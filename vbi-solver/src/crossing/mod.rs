//! Vehicles crossing one viaduct: the scenario that describes it, the traffic, the coupled
//! system, its time integration and the responses (DAF per span, VAF).

pub(crate) mod block_probes;
pub mod coupling;
pub mod history;
pub mod inertia;
pub mod integrate;
pub(crate) mod lane_runs;
pub mod load_sharing;
pub mod reactions;
pub mod response;
pub mod scenario;
pub mod sections;
pub mod static_search;
pub mod torsion;
pub mod traffic;
