//! `vbi completions` and `vbi man` cover the command line `vbi --help` describes: every
//! subcommand, read from the help itself (not from a list kept here), appears in every
//! shell's script and in the manual page, and so do the options of `vbi run`.

use std::process::Command;

use super::support::stdout_of as vbi;

/// The subcommands `vbi --help` lists (its `Commands:` section), without `help`.
fn subcommands() -> Vec<String> {
    let help = vbi(&["--help"]);
    let names: Vec<String> = help
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .filter(|n| n != "help")
        .collect();
    assert!(names.len() >= 6, "{help}");
    names
}

/// The long options `vbi run --help` lists.
fn run_options() -> Vec<String> {
    let help = vbi(&["run", "--help"]);
    let opts: Vec<String> = help
        .split_whitespace()
        .filter(|w| w.starts_with("--") && w.len() > 2)
        .map(|w| w.trim_end_matches([',', '.', ')']).to_string())
        .filter(|w| {
            w.chars()
                .skip(2)
                .all(|c| c.is_ascii_lowercase() || c == '-')
        })
        .collect();
    assert!(opts.iter().any(|o| o == "--speed-kmh"), "{help}");
    opts
}

#[test]
fn every_shell_completes_every_subcommand_and_run_option() {
    let (commands, options) = (subcommands(), run_options());
    for shell in ["bash", "zsh", "fish"] {
        let script = vbi(&["completions", shell]);
        for c in &commands {
            assert!(script.contains(c.as_str()), "{shell}: no `{c}`");
        }
        for o in &options {
            // Fish names long options without their dashes (`-l speed-kmh`).
            assert!(
                script.contains(o.as_str()) || script.contains(&format!("-l {}", &o[2..])),
                "{shell}: no `{o}`"
            );
        }
    }
    // The shell is a choice of three: another is refused naming the choices.
    let out = Command::new(env!("CARGO_BIN_EXE_vbi"))
        .args(["completions", "tcsh"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("bash"));
}

#[test]
fn the_manual_page_is_roff_naming_every_subcommand() {
    let page = vbi(&["man"]);
    assert!(
        page.starts_with(".ie") || page.contains(".TH vbi"),
        "{page}"
    );
    assert!(page.contains(".TH vbi 1"), "not a section-1 page");
    for c in subcommands() {
        assert!(page.contains(&c), "the page does not name `{c}`");
    }
}
