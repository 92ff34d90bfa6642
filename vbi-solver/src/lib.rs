//! vbi-solver: vehicle-bridge interaction on simply-supported spans and multi-span viaducts.
//!
//! The library is what another simulator links: numerics and studies, no user interface (the
//! `vbi` command line, its progress display, plots and the paper report live in the `vbi`
//! crate). Its layers, each a folder, use only the layers above them in this list:
//!
//! - [`bridge`]: the bridge model. Simply-supported Euler-Bernoulli spans by modal
//!   superposition ([`bridge::span`]), discontinuous viaducts of them ([`bridge::viaduct`]) and
//!   the deck's road profile of hog plus ISO 8608 roughness ([`bridge::profile`]).
//! - [`crossing`]: one vehicle crossing one viaduct. The scenario that describes it
//!   ([`crossing::scenario`]), the coupled system ([`crossing::coupling`]), Newmark-beta
//!   integration with the `FastStepper` ([`crossing::integrate`]) and the responses: DAF
//!   per span and VAF ([`crossing::response`]).
//! - [`study`]: many crossings. Parametric grids ([`study::Study`]), superposition of crossings
//!   that share their system matrices ([`study::batch`]) and resumable, shardable sweeps to CSV
//!   ([`study::sweep`]).
//!
//! [`vehicle`] turns a vehicle name or file into the [`LinearVehicle`] every layer takes.
//!
//! ```
//! use vbi_solver::crossing::{response, scenario::Scenario};
//!
//! // The paper's 28 m span, B-double at 100 km/h with a 70 mm hog.
//! let scenario = Scenario { spans: 1, ..Scenario::default() };
//! let crossing = response::cross(&scenario.system()?, &scenario.options(false))?;
//! assert!(crossing.span_results[0].daf > 1.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! [`LinearVehicle`]: kane_core::numeric::LinearVehicle
#![warn(missing_docs)]

pub mod bridge;
pub mod crossing;
pub mod files;
mod ron_input;
pub use ron_input::RonError;
pub mod study;
pub mod vehicle;
pub mod warning;
