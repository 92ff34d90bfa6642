//! vbi-solver: vehicle-bridge interaction on simply-supported spans and multi-span viaducts.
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
pub mod scenario;
pub mod study;
pub mod sweep;
pub mod viaduct;
