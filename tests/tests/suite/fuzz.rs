//! Proptest-based fuzzing of the three text loaders: the RON vehicle loader (parse, derive,
//! linearize), the scenario loader (parse, validate, viaduct, profile) and the profile CSV
//! reader, and of the `vbi run` arguments (parser and option handling, in-process). Valid seeds are mutated (byte flips, truncation, token insertion and swaps, numbers
//! replaced by NaN, infinities, huge, negative and tiny values); every input must give `Ok` or
//! an error message, never a panic, and within a time bound.
//!
//! CI runs a few dozen cases per target. For a long local run:
//! `FUZZ_CASES=200000 cargo test --release -p kane-vbi-tests --test suite fuzz`.

use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

fn cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(48)
}

/// Time bound of one case. Generous: a debug build on a loaded machine.
const BOUND: Duration = Duration::from_secs(20);

const NUMBERS: &[&str] = &[
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-308",
    "0",
    "-0.0",
    "-1",
    "0.0",
    "1e18",
    "18446744073709551615",
    "-9223372036854775808",
    "4294967296",
    "1e6",
    "65",
    "201",
    "3",
];

const TOKENS: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    "\"",
    "Some(",
    "None",
    "\n",
    "//",
    "/*",
    "#",
    "\0",
    "\u{feff}",
    "é",
    "x",
    "-",
    ".",
    "e",
    "Equilibrium",
    "Given",
    "Steer",
    "SpringDamper(",
];

#[derive(Clone, Debug)]
enum Mutation {
    Flip(usize, u8),
    Truncate(usize),
    Insert(usize, usize),
    Delete(usize, usize),
    Number(usize, usize),
    Swap(usize, usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Mutation::Flip(p, b)),
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), 0..TOKENS.len()).prop_map(|(p, t)| Mutation::Insert(p, t)),
        (any::<usize>(), 1usize..16).prop_map(|(p, n)| Mutation::Delete(p, n)),
        (any::<usize>(), 0..NUMBERS.len()).prop_map(|(p, n)| Mutation::Number(p, n)),
        (any::<usize>(), any::<usize>(), 1usize..24).prop_map(|(a, b, n)| Mutation::Swap(a, b, n)),
        (any::<usize>(), 0..NUMBERS.len()).prop_map(|(p, n)| Mutation::Number(p, n)),
    ]
}

/// Spans of digits (with sign, dot, exponent) in `s`.
fn number_spans(s: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        if s[i].is_ascii_digit() {
            let mut a = i;
            if a > 0 && s[a - 1] == b'-' {
                a -= 1;
            }
            let mut b = i;
            while b < s.len() && (s[b].is_ascii_digit() || matches!(s[b], b'.' | b'e' | b'E')) {
                b += 1;
            }
            out.push((a, b));
            i = b;
        } else {
            i += 1;
        }
    }
    out
}

fn apply(seed: &str, muts: &[Mutation]) -> Vec<u8> {
    let mut s = seed.as_bytes().to_vec();
    for m in muts {
        let n = s.len().max(1);
        match *m {
            Mutation::Flip(p, b) => {
                if !s.is_empty() {
                    let i = p % s.len();
                    s[i] ^= b;
                }
            }
            Mutation::Truncate(p) => s.truncate(p % n),
            Mutation::Insert(p, t) => {
                let i = p % n;
                let i = i.min(s.len());
                s.splice(i..i, TOKENS[t].bytes());
            }
            Mutation::Delete(p, k) => {
                let i = (p % n).min(s.len());
                let j = (i + k).min(s.len());
                s.drain(i..j);
            }
            Mutation::Number(p, k) => {
                let spans = number_spans(&s);
                if !spans.is_empty() {
                    let (a, b) = spans[p % spans.len()];
                    s.splice(a..b, NUMBERS[k].bytes());
                }
            }
            Mutation::Swap(a, b, k) => {
                if s.len() > 2 * k {
                    let (a, b) = (a % (s.len() - k), b % (s.len() - k));
                    let (a, b) = (a.min(b), a.max(b));
                    if b >= a + k {
                        let x: Vec<u8> = s[a..a + k].to_vec();
                        let y: Vec<u8> = s[b..b + k].to_vec();
                        s.splice(b..b + k, x);
                        s.splice(a..a + k, y);
                    }
                }
            }
        }
    }
    s
}

/// `check` returns how far the input got (0 = refused by the parser); the counts are printed.
fn fuzz(name: &str, seeds: &[String], check: impl Fn(&str) -> usize) {
    let reached = std::cell::RefCell::new([0usize; 5]);
    let mut runner = TestRunner::new(Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    });
    let strategy = (0..seeds.len(), proptest::collection::vec(mutation(), 0..6));
    let t0 = Instant::now();
    let result = runner.run(&strategy, |(k, muts)| {
        let bytes = apply(&seeds[k], &muts);
        let text = String::from_utf8_lossy(&bytes);
        let t = Instant::now();
        let stage = check(&text).min(4);
        reached.borrow_mut()[stage] += 1;
        prop_assert!(t.elapsed() < BOUND, "took {:?} on {:?}", t.elapsed(), text);
        Ok(())
    });
    eprintln!(
        "fuzz {name}: {} cases in {:.1?}; stage reached (0 = refused by the parser): {:?}",
        cases(),
        t0.elapsed(),
        reached.borrow()
    );
    if let Err(e) = result {
        panic!("fuzz {name}: {e}");
    }
}

fn vehicle_seeds() -> Vec<String> {
    ["quarter-car", "rigid-2", "sa5", "b-double"]
        .iter()
        .map(|n| vehicles::ron_source(n).expect("built-in").to_string())
        .collect()
}

#[test]
fn fuzz_vehicle_ron() {
    fuzz("vehicle", &vehicle_seeds(), |text| {
        let Ok(v) = kane_core::Vehicle::from_ron(text) else {
            return 0;
        };
        let Ok(d) = kane_core::derive(&v) else {
            return 1;
        };
        let Ok(lv) = d.linear_vehicle() else {
            return 2;
        };
        if lv.validate().is_err() {
            return 3;
        }
        let _ = lv.modes();
        4
    });
}

fn scenario_seeds() -> Vec<String> {
    use vbi_solver::crossing::scenario::Scenario;
    let d = Scenario::default();
    let mut two = d.clone();
    two.span_lengths_m = Some(vec![20.0, 35.0]);
    two.hog_mm = Some(30.0);
    two.roughness = vbi_solver::bridge::profile::IsoClass::parse("B");
    two.dt_s = Some(1e-3);
    two.approach_m = 10.0;
    vec![
        d.to_ron(),
        two.to_ron(),
        "(spans: 2, span_length_m: 30.0, speed_kmh: 80.0, modes: 4)".into(),
    ]
}

#[test]
fn fuzz_scenario_ron() {
    use vbi_solver::crossing::scenario::Scenario;
    fuzz("scenario", &scenario_seeds(), |text| {
        let Ok(s) = Scenario::from_ron(text) else {
            return 0;
        };
        if s.validate().is_err() {
            return 1;
        }
        let Ok(v) = s.viaduct() else {
            return 2;
        };
        if s.profile(&v).is_err() {
            return 3;
        }
        4
    });
}

#[test]
fn fuzz_profile_csv() {
    let seeds = vec![
        "x_m,elevation_m\n0,0\n1.5,0.002\n3,-0.001\n10,0\n".to_string(),
        "# hog\n0.0, 0.0\n14.0, 0.07\n28.0, 0.0\n".to_string(),
        "0,0\n1,1e-3\n".to_string(),
    ];
    fuzz("profile", &seeds, |text| {
        let Ok(t) = vbi_solver::bridge::profile::Table::from_csv(text) else {
            return 0;
        };
        for x in [f64::NEG_INFINITY, -1.0, 0.0, 0.5, 2.0, 1e300, f64::NAN] {
            let _ = t.eval(x);
        }
        4
    });
}

/// The options of `vbi run` that take a value, each with the scenario field its errors may
/// name instead.
const RUN_OPTIONS: &[(&str, &str)] = &[
    ("--vehicle", "vehicle"),
    ("--spans", "spans"),
    ("--span-length-m", "span_length_m"),
    ("--speed-kmh", "speed_kmh"),
    ("--hog-mm", "hog_mm"),
    ("--roughness", "roughness"),
    ("--seed", "seed"),
    ("--damping-ratio", "damping_ratio"),
    ("--modes", "modes"),
    ("--dt", "dt_s"),
    ("--static-loads", "static_loads"),
    ("--static", "static_method"),
    ("--scenario", "scenario"),
];

/// Odd values: huge, negative, NaN, empty, fractional, words, and a few valid ones.
const ARG_VALUES: &[&str] = &[
    "1",
    "3",
    "28",
    "80",
    "0",
    "-1",
    "-0",
    "1.6",
    "2.0",
    "1e3",
    "1e308",
    "-1e308",
    "1e-308",
    "NaN",
    "inf",
    "-inf",
    "",
    " ",
    "99999999999999999999",
    "18446744073709551616",
    "0x10",
    "B",
    "none",
    "Z",
    "given",
    "Equilibrium",
    "modal",
    "exact",
    "quarter-car",
    "sa5",
    "no-such-truck",
    "/no/such/file.ron",
    "--json",
    "-",
    "é",
];

#[test]
fn fuzz_run_arguments() {
    use clap::Parser;
    // An argument vector of options and values (or a flag alone), in any order and number.
    // Numbers every numeric option parses, so that most vectors reach the option handling.
    const NUMERIC: &[&str] = &[
        "1", "3", "28", "80", "0", "1.6", "NaN", "inf", "1e308", "-1e308",
    ];
    let arg = prop_oneof![
        (0..RUN_OPTIONS.len(), 0..NUMERIC.len())
            .prop_map(|(o, v)| vec![RUN_OPTIONS[o].0.to_string(), NUMERIC[v].to_string()]),
        (0..RUN_OPTIONS.len(), 0..NUMERIC.len())
            .prop_map(|(o, v)| vec![RUN_OPTIONS[o].0.to_string(), NUMERIC[v].to_string()]),
        (0..RUN_OPTIONS.len(), 0..ARG_VALUES.len())
            .prop_map(|(o, v)| vec![RUN_OPTIONS[o].0.to_string(), ARG_VALUES[v].to_string()]),
        (0..RUN_OPTIONS.len(), 0..ARG_VALUES.len())
            .prop_map(|(o, v)| vec![format!("{}={}", RUN_OPTIONS[o].0, ARG_VALUES[v])]),
        Just(vec!["--json".to_string()]),
        (0..RUN_OPTIONS.len()).prop_map(|o| vec![RUN_OPTIONS[o].0.to_string()]),
    ];
    let mut runner = TestRunner::new(Config {
        cases: cases() * 8,
        failure_persistence: None,
        ..Config::default()
    });
    let (parsed, accepted) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    let result = runner.run(&proptest::collection::vec(arg, 0..4), |argv| {
        let argv: Vec<String> = argv.into_iter().flatten().collect();
        // What an error may name: an option or field the vector uses, or a value it gives
        // (quoted, as `1` or '1').
        let values: Vec<&str> = argv
            .iter()
            .map(|a| a.split_once('=').map_or(a.as_str(), |(_, v)| v))
            .filter(|v| !v.is_empty())
            .collect();
        let named = |text: &str| {
            RUN_OPTIONS
                .iter()
                .filter(|(o, _)| argv.iter().any(|a| a.starts_with(o)))
                .any(|(o, f)| text.contains(o) || text.contains(&format!("`{f}`")))
                || values
                    .iter()
                    .any(|v| text.contains(&format!("`{v}`")) || text.contains(&format!("'{v}'")))
                // The parser quotes the part of a token it stopped at (`'-1'` of `-1e308`).
                || text
                    .split('\'')
                    .skip(1)
                    .step_by(2)
                    .any(|q| !q.is_empty() && argv.iter().any(|a| a.contains(q)))
        };
        let full = std::iter::once("vbi".to_string())
            .chain(std::iter::once("run".to_string()))
            .chain(argv.iter().cloned());
        match vbi::cli::Cli::try_parse_from(full) {
            Err(e) => {
                let text = e.to_string();
                prop_assert!(named(&text), "{argv:?}: parser error names nothing: {text}");
            }
            Ok(cli) => {
                parsed.set(parsed.get() + 1);
                match cli.run_scenario().expect("a run command") {
                    Ok(_) => accepted.set(accepted.get() + 1),
                    Err(e) => {
                        let mut text = e.to_string();
                        let mut source = std::error::Error::source(&e);
                        while let Some(s) = source {
                            text.push_str(&format!("\n{s}"));
                            source = s.source();
                        }
                        prop_assert!(named(&text), "{argv:?}: error names nothing: {text}");
                        prop_assert!(
                            e.exit_code() == 2,
                            "{argv:?}: exit {}: {text}",
                            e.exit_code()
                        );
                    }
                }
            }
        }
        Ok(())
    });
    eprintln!(
        "fuzz run arguments: {} cases, {} parsed, {} accepted",
        cases() * 8,
        parsed.get(),
        accepted.get()
    );
    if let Err(e) = result {
        panic!("fuzz run arguments: {e}");
    }
}
