//! vbi-solver: vehicle-bridge interaction on simply-supported spans and multi-span viaducts.
//!
//! Spans are Euler-Bernoulli beams by modal superposition ([`bridge`]), joined into
//! discontinuous viaducts ([`viaduct`]) under a road profile of hog plus ISO 8608 roughness
//! ([`profile`]). Any [`kane_core::numeric::LinearVehicle`] couples to them ([`coupling`]) and
//! is integrated by Newmark-beta with a structured stepper ([`integrate`]); [`response`] gives
//! DAF per span and VAF, and [`study`], [`batch`], [`sweep`] and [`reproduce`] run parametric
//! studies. The `vbi` binary is the command line ([`cli`]).
//!
//! ```
//! use vbi_solver::{response, scenario::Scenario};
//!
//! // The paper's 28 m span, B-double at 100 km/h with a 70 mm hog.
//! let scenario = Scenario { spans: 1, ..Scenario::default() };
//! let vehicle = vehicles::by_name("b-double").unwrap().linear().unwrap();
//! let crossing = response::cross(&scenario.system(vehicle)?, &scenario.options(false))?;
//! assert!(crossing.spans[0].daf > 1.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod batch;
pub mod bridge;
pub mod cli;
pub mod coupling;
pub mod integrate;
pub mod plot;
pub mod profile;
pub mod reproduce;
pub mod response;
mod ron_input;
pub mod scenario;
pub mod study;
pub mod sweep;
pub mod viaduct;
