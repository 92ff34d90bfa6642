//! Tests of the solver against closed forms, independent references and each other.
//!
//! One test binary per crate: each binary links the whole dependency tree, so one binary
//! instead of one per file saves a link per file on every build of the test command.

mod closed_forms;
mod common;
mod contact;
mod continuous;
mod daf;
mod fast_vs_dense;
mod history;
mod load_sharing;
mod lockstep;
mod numerics_pin;
mod scenario;
mod sections;
mod sprung_mass;
mod stock;
mod study;
mod time_step;
mod torsion;
mod traffic;
mod tyre_forces;
