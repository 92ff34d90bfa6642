//! A bridge stock: every bridge of a stock file crossed with the other axes gives the rows of
//! the equivalent separate sweeps, one per bridge, and says which bridge each row is.

use std::path::Path;

use vbi_solver::crossing::scenario::{BridgeModel, Scenario};
use vbi_solver::study::Study;
use vbi_solver::study::stock::STOCK_HEADER;
use vbi_solver::study::sweep::{SweepOptions, SweepTable, resolve_vehicle, sweep};

/// A small base: a short vehicle, short approach, few modes.
fn base() -> Scenario {
    Scenario {
        vehicle: "sa5".into(),
        modes: 2,
        approach_m: 20.0,
        departure_m: 5.0,
        ..Scenario::default()
    }
}

fn axes(st: Study) -> Study {
    Study {
        speed_kmh: vec![60.0, 90.0],
        hog_mm: vec![0.0, 5.0],
        ..st
    }
}

fn run(st: &Study, out: &Path) -> SweepTable {
    let opts = SweepOptions {
        out: out.to_path_buf(),
        threads: Some(2),
        ..SweepOptions::default()
    };
    let r = sweep(st, &opts, &resolve_vehicle).unwrap();
    assert!(r.complete);
    SweepTable::read(out).unwrap()
}

/// Bit for bit: a stock case runs the very scenario of the separate sweep (the same spans,
/// properties and model, computed the same way), so every input and result column prints the
/// same shortest round-trip text; only the case index, identity, bridge id and study columns
/// differ.
#[test]
fn a_stock_gives_the_rows_of_separate_sweeps() {
    let d = tempfile::tempdir().unwrap();
    let stock = d.path().join("stock.csv");
    std::fs::write(
        &stock,
        format!(
            "{STOCK_HEADER}\n\
             A,1,16,19929,6.6e10,0.02,simple\n\
             B,2,12;16,15000;18000,4e10;5.5e10,0.02;0.03,continuous\n\
             C,2,14,17000,5e10,0.025,simple\n"
        ),
    )
    .unwrap();
    let all = run(
        &axes(Study {
            base: base(),
            bridges: Some(stock.clone()),
            ..Study::default()
        }),
        &d.path().join("stock-sweep.csv"),
    );
    // The same bridges written by hand as base scenarios.
    let separate = [
        (
            "A",
            Scenario {
                span_lengths_m: Some(vec![16.0]),
                span_properties: Some(vec![(19929.0, 6.6e10, 0.02)]),
                ..base()
            },
        ),
        (
            "B",
            Scenario {
                span_lengths_m: Some(vec![12.0, 16.0]),
                span_properties: Some(vec![(15000.0, 4e10, 0.02), (18000.0, 5.5e10, 0.03)]),
                bridge: BridgeModel::Continuous,
                ..base()
            },
        ),
        (
            "C",
            Scenario {
                span_lengths_m: Some(vec![14.0, 14.0]),
                span_properties: Some(vec![(17000.0, 5e10, 0.025); 2]),
                ..base()
            },
        ),
    ];
    let bid = all.col("bridge_id").unwrap();
    let skip = ["case", "case_id", "bridge_id", "study_id", "study_cases"].map(|c| all.col(c));
    let mut seen = 0;
    for (id, s) in separate {
        let one = run(
            &axes(Study {
                base: s.clone(),
                ..Study::default()
            }),
            &d.path().join(format!("{id}.csv")),
        );
        let mine: Vec<&Vec<String>> = all.rows.iter().filter(|r| r[bid] == id).collect();
        // 2 speeds x 2 hogs, one row per span.
        assert_eq!(mine.len(), 4 * s.lengths().len(), "bridge {id}");
        assert_eq!(mine.len(), one.rows.len(), "bridge {id}");
        for (a, b) in mine.iter().zip(&one.rows) {
            for (c, (x, y)) in a.iter().zip(b).enumerate() {
                if !skip.contains(&Some(c)) {
                    assert_eq!(x, y, "bridge {id}, column {}", all.columns[c]);
                }
            }
        }
        seen += mine.len();
    }
    assert_eq!(seen, all.rows.len());
    let model = all.col("bridge").unwrap();
    assert!(
        all.rows
            .iter()
            .all(|r| (r[model] == "Continuous") == (r[bid] == "B"))
    );
}

/// What a stock run keeps (`bridge::recent`: girder models, roughness realizations) changes no
/// number: the same stock on smooth and rough roads swept with everything computed afresh and
/// with it kept gives byte-identical files, and the kept run did reuse the girders. The counts
/// are process-wide and other tests may add to them beside this one, so they are bounded from
/// below only: with keeping off each of the 16 crossings of the two continuous girders builds
/// its model; with it on, on one thread, each girder's 8 crossings build it at most once, so at
/// least 7 of them reuse it.
#[test]
fn kept_girder_models_give_the_same_stock_file() {
    use vbi_solver::bridge::girder_cache::counts;
    use vbi_solver::bridge::recent::set_enabled;
    let d = tempfile::tempdir().unwrap();
    let stock = d.path().join("stock.csv");
    std::fs::write(
        &stock,
        format!(
            "{STOCK_HEADER}\n\
             B,2,12;16,15000;18000,4e10;5.5e10,0.02;0.03,continuous\n\
             A,1,16,19929,6.6e10,0.02,simple\n\
             D,3,14;18;14,17000,5e10,0.025,continuous\n"
        ),
    )
    .unwrap();
    let st = axes(Study {
        base: base(),
        bridges: Some(stock),
        roughness: vec![None, Some(vbi_solver::bridge::profile::IsoClass::B)],
        ..Study::default()
    });
    let sweep_to = |name: &str, threads: usize| {
        let out = d.path().join(name);
        let opts = SweepOptions {
            out: out.clone(),
            threads: Some(threads),
            ..SweepOptions::default()
        };
        assert!(sweep(&st, &opts, &resolve_vehicle).unwrap().complete);
        std::fs::read(out).unwrap()
    };
    set_enabled(false);
    let (built0, _) = counts();
    let fresh = sweep_to("fresh.csv", 2);
    let (built1, reused1) = counts();
    set_enabled(true);
    let kept = sweep_to("kept.csv", 1);
    let (_, reused2) = counts();
    assert!(built1 - built0 >= 16, "built {}", built1 - built0);
    assert!(reused2 - reused1 >= 14, "reused {}", reused2 - reused1);
    assert!(fresh == kept, "the files differ");
}

/// A stock with an axis it replaces is refused by name; a bad stock file is refused with its
/// line and column when the study is built.
#[test]
fn stocks_that_cannot_be_trusted_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let stock = d.path().join("stock.csv");
    std::fs::write(
        &stock,
        format!("{STOCK_HEADER}\nA,1,16,19929,6.6e10,0.02,simple\n"),
    )
    .unwrap();
    let st = Study {
        bridges: Some(stock.clone()),
        spans: vec![1, 2],
        ..Study::default()
    };
    let e = st.cases().unwrap_err().to_string();
    assert!(
        e.contains("study field `bridges`") && e.contains("drop `spans`"),
        "{e}"
    );
    std::fs::write(
        &stock,
        format!("{STOCK_HEADER}\nA,1,16,19929,6.6e10,0.02,simple\nB,2,16;x,1,1,0,simple\n"),
    )
    .unwrap();
    let st = Study {
        bridges: Some(stock.clone()),
        ..Study::default()
    };
    let e = st.cases().unwrap_err().to_string();
    assert!(
        e.contains("line 3, column `span_length_m`: `x` is not a number"),
        "{e}"
    );
    let missing = Study {
        bridges: Some(d.path().join("nothing.csv")),
        ..Study::default()
    };
    let e = missing.count().unwrap_err().to_string();
    assert!(e.contains("nothing.csv"), "{e}");
}

/// The generated stock of the benchmark: written as a stock file, it reads back bit for bit,
/// and every bridge lies within the documented ranges.
#[test]
fn a_generated_stock_reads_back_and_keeps_its_bounds() {
    use vbi_solver::study::stock::generate::{
        DAMPING_RATIO, END_SPAN_FRACTION, MASS_PER_LENGTH_KG_M, SPAN_LENGTH_M, SPANS,
        first_frequency_hz, frequency_band_hz, generate,
    };
    use vbi_solver::study::stock::{parse_stock, stock_csv};
    let stock = generate(1000, 7);
    let text = stock_csv("1000 generated bridges, seed 7", &stock).unwrap();
    assert!(
        text.starts_with("# 1000 generated bridges, seed 7\n"),
        "{text}"
    );
    assert_eq!(parse_stock(&text, Path::new("gen.csv")).unwrap(), stock);
    // A seed gives one stock; bridge k does not depend on how many follow it.
    assert_eq!(generate(1000, 7), stock);
    assert_eq!(generate(10, 7)[..], stock[..10]);
    assert_ne!(generate(10, 8)[..], stock[..10]);
    let mut counts = [0usize; 16];
    let mut continuous = 0;
    for b in &stock {
        let n = b.span_lengths_m.len();
        assert!(SPANS.contains(&n), "{}: {n} spans", b.id);
        counts[n] += 1;
        let main = b.span_lengths_m.iter().cloned().fold(0.0, f64::max);
        for &l in &b.span_lengths_m {
            assert!(
                (SPAN_LENGTH_M.0..=SPAN_LENGTH_M.1).contains(&l),
                "{}: {l} m",
                b.id
            );
            // The main span, or an end span of 0.8 of it to the nearest 0.5 m (at least 15).
            let end = (0.5 * (END_SPAN_FRACTION * main / 0.5).round()).max(SPAN_LENGTH_M.0);
            assert!(l == main || l == end, "{}: {:?}", b.id, b.span_lengths_m);
            assert_eq!(
                (2.0 * l).fract(),
                0.0,
                "{}: {l} m is not on the 0.5 m grid",
                b.id
            );
        }
        let (m, ei, zeta) = b.span_properties[0];
        assert!(
            b.span_properties.iter().all(|p| *p == (m, ei, zeta)),
            "{}",
            b.id
        );
        assert!((MASS_PER_LENGTH_KG_M.0..=MASS_PER_LENGTH_KG_M.1).contains(&m));
        assert!(
            (DAMPING_RATIO.0..=DAMPING_RATIO.1).contains(&zeta),
            "{zeta}"
        );
        // The main span's first frequency in the EN 1991-2 band: EI is rounded to three
        // significant digits (at most 0.5 % of it), which moves the frequency by at most half
        // that, 0.25 %.
        let f = first_frequency_hz(main, m, ei);
        let (lo, hi) = frequency_band_hz(main);
        assert!(
            f >= lo * (1.0 - 2.5e-3) && f <= hi * (1.0 + 2.5e-3),
            "{}: {f} Hz outside [{lo}, {hi}]",
            b.id
        );
        if b.bridge == BridgeModel::Continuous {
            assert!(n >= 2, "{}: a continuous girder of one span", b.id);
            continuous += 1;
        }
        // Every bridge is a scenario the sweep accepts.
        b.apply(&base()).validate().unwrap();
    }
    // Every count of spans is drawn (1,000 draws of 15 counts: each expected 67 times; fewer
    // than 30 has a chance of 8e-8 per count), and about a third of the multi-span ones continuous.
    for (n, &c) in counts.iter().enumerate().skip(1) {
        assert!(c >= 30, "{n} spans drawn {c} times");
    }
    let multi = 1000 - counts[1];
    assert!(
        (continuous as f64 / multi as f64 - 1.0 / 3.0).abs() < 0.06,
        "{continuous} of {multi}"
    );
}

/// The paper's own span lies in the frequency band the generator draws from (a check of the
/// band's formulas against the published figure: 3.65 Hz for 28 m, 19929 kg/m, 6.6e10 N m^2).
#[test]
fn the_papers_span_lies_in_the_generated_band() {
    use vbi_solver::study::stock::generate::{first_frequency_hz, frequency_band_hz};
    let f = first_frequency_hz(28.0, 19929.0, 6.6e10);
    assert!((f - 3.646).abs() < 1e-3, "{f}");
    let (lo, hi) = frequency_band_hz(28.0);
    assert!(
        (lo - 3.280).abs() < 1e-3 && (hi - 7.837).abs() < 1e-3,
        "{lo} {hi}"
    );
    // The lower limit is continuous where its two branches meet (80 / 20 = 4.0 Hz).
    let (a, b) = (frequency_band_hz(20.0).0, frequency_band_hz(20.0 + 1e-9).0);
    assert!((a - 4.0).abs() < 1e-12 && (b - a).abs() < 1e-2, "{a} {b}");
}

/// The benchmark's sample: distinct indices within the study, ascending, each index drawn with
/// the same chance.
#[test]
fn a_sample_draws_distinct_cases_uniformly() {
    use vbi_solver::study::stock::generate::Draws;
    let mut d = Draws::new(11);
    assert_eq!(d.sample(5, 9), vec![0, 1, 2, 3, 4]);
    let mut hits = [0usize; 10];
    for _ in 0..20_000 {
        let s = d.sample(10, 3);
        assert_eq!(s.len(), 3);
        assert!(s.windows(2).all(|w| w[0] < w[1]) && s[2] < 10, "{s:?}");
        for i in s {
            hits[i] += 1;
        }
    }
    // Each index is in a sample with chance 3/10: 6,000 of 20,000, standard deviation about
    // 65; 400 off is six of them.
    for (i, &h) in hits.iter().enumerate() {
        assert!(h.abs_diff(6000) < 400, "index {i}: {h}");
    }
}
