//! Tests of the `vbi` command line and the reproduction of the paper.
//!
//! One test binary per crate: each binary links the whole dependency tree, so one binary
//! instead of one per file saves a link per file on every build of the test command.

mod cli_corpus;
mod codegen;
mod deck_axes;
mod run_numerics;
mod run_text;
mod schemas;
mod shell;
mod slurm;
mod streams;
mod support;
mod sweep_trust;
mod table3;
