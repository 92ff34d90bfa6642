//! `vbi vehicle codegen` through the binary: it prints exactly what the library generates
//! (for a built-in name and for a RON file), takes the language in any case, and refuses an
//! unknown vehicle with exit 2 and nothing on stdout. What the generated code computes is
//! checked in `tests/tests/suite/generated_code.rs`.

use std::path::Path;
use std::process::{Command, Output};

use kane_core::source::{Language, generate};

fn vbi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(args)
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join(".."))
        .output()
        .expect("vbi runs")
}

#[test]
fn codegen_prints_the_library_source_for_names_and_files() {
    let b = vehicles::builtin("sa5").unwrap();
    let d = kane_core::derive(b.description()).unwrap();
    for (spec, lang, language) in [
        ("sa5", "c", Language::C),
        ("vehicles/ron/sa5.ron", "Python", Language::Python),
        ("sa5", "MATLAB", Language::Matlab),
        ("vehicles/ron/sa5.ron", "julia", Language::Julia),
        ("sa5", "rust", Language::Rust),
    ] {
        let out = vbi(&["vehicle", "codegen", spec, "--lang", lang]);
        assert!(
            out.status.success(),
            "{spec} {lang}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(
            String::from_utf8(out.stdout).unwrap(),
            generate(&d, language),
            "{spec} {lang}"
        );
    }
}

#[test]
fn codegen_refuses_an_unknown_vehicle_and_language() {
    for args in [
        ["vehicle", "codegen", "no-such-truck", "--lang", "c"],
        ["vehicle", "codegen", "sa5", "--lang", "fortran"],
    ] {
        let out = vbi(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?}");
        assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
    }
}
