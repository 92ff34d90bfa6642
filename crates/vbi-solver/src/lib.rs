//! vbi-solver: vehicle-bridge interaction on simply-supported spans and multi-span viaducts.
#![warn(missing_docs)]

pub mod cli;
