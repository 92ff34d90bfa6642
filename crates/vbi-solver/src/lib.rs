//! vbi-solver: vehicle-bridge interaction on simply-supported spans and multi-span viaducts.
#![warn(missing_docs)]

pub mod bridge;
pub mod cli;
pub mod coupling;
pub mod integrate;
pub mod profile;
pub mod response;
pub mod scenario;
pub mod viaduct;
pub mod batch;
pub mod study;
pub mod sweep;
pub mod plot;
pub mod reproduce;
