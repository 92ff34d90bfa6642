//! `vbi vehicle codegen VEHICLE --lang LANG`: one self-contained source file that evaluates
//! the vehicle's matrices as functions of its parameters (`kane_core::source`).

use std::io::Write;

use clap::{Args, ValueEnum};
use kane_core::source::Language;

use super::{CliError, load_vehicle};

/// Languages of `vbi vehicle codegen`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum Lang {
    /// C99 (`cc -std=c99`): `PREFIX_mass(const double *p, double *out)`, row-major.
    C,
    /// Python 3: `DEFAULTS` and `mass(p)` on a dict; lists, or NumPy arrays if installed.
    Python,
    /// MATLAB/Octave function file `PREFIX.m` returning a struct of function handles.
    Matlab,
    /// A Julia module: `DEFAULTS` and `mass(p)` on a `Dict`.
    Julia,
    /// Rust without dependencies: fixed-size arrays.
    Rust,
}

impl From<Lang> for Language {
    fn from(l: Lang) -> Language {
        match l {
            Lang::C => Language::C,
            Lang::Python => Language::Python,
            Lang::Matlab => Language::Matlab,
            Lang::Julia => Language::Julia,
            Lang::Rust => Language::Rust,
        }
    }
}

/// Arguments of `vbi vehicle codegen`.
#[derive(Debug, Args)]
pub(crate) struct CodegenArgs {
    /// A built-in name (see `vbi vehicle list`) or a `.ron` file.
    vehicle: String,
    /// Target language.
    #[arg(long, value_enum, ignore_case = true)]
    lang: Lang,
}

/// Derive the vehicle and print its source file on stdout.
pub(crate) fn run(args: CodegenArgs) -> Result<(), CliError> {
    let v = load_vehicle(&args.vehicle)?;
    let d = kane_core::derive(&v)?;
    let text = kane_core::source::generate(&d, args.lang.into());
    let mut out = std::io::stdout().lock();
    write!(out, "{text}")?;
    out.flush()?;
    Ok(())
}
