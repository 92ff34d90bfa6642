//! Continuous girders against closed forms: frequencies of two and three equal spans, the pier
//! moment of two spans under a point load, the convergence of the finite elements with their
//! count, and a crossing of a one-span "continuous" girder against the simple span.

use std::f64::consts::PI;

use vbi_solver::bridge::girder::Girder;
use vbi_solver::bridge::span::{Damping, Span};
use vbi_solver::bridge::viaduct::Viaduct;
use vbi_solver::crossing::scenario::{BridgeModel, Scenario};

fn span(l: f64, modes: usize) -> Span {
    Span {
        length_m: l,
        mass_per_length: 19929.0,
        flexural_rigidity: 6.6e10,
        modes,
        damping: Damping::Ratio(0.0),
    }
}

/// Frequency of `lambda L` on a span `l` of the paper's deck: `lambda^2 sqrt(EI / mu)`, Hz.
fn hz(lambda_l: f64, l: f64) -> f64 {
    (lambda_l / l).powi(2) * (6.6e10f64 / 19929.0).sqrt() / (2.0 * PI)
}

#[test]
fn two_equal_spans_have_the_clamped_pinned_second_mode() {
    // Two equal pinned spans: mode 1 is each span's own sine (f1 of the simple span), mode 2
    // the symmetric mode whose spans act as clamped-pinned beams, lambda L the root of
    // tan x = tanh x near 3.9266 (Blevins, "Formulas for natural frequency and mode shape",
    // table 8-1), found here by Newton to round-off. 40 elements per span put the FE error of
    // these modes near 1e-8 (rate 4, test below), so 1e-6 is the check.
    let mut x: f64 = 3.9266;
    for _ in 0..50 {
        let f = x.tan() - x.tanh();
        let df = 1.0 / x.cos().powi(2) - 1.0 / x.cosh().powi(2);
        x -= f / df;
    }
    assert!((x - 3.9266).abs() < 1e-4, "{x}");
    let v = Viaduct::continuous(&[span(28.0, 5), span(28.0, 5)], 40, 0.0, 0.0).unwrap();
    let b = &v.blocks[0];
    let f1 = span(28.0, 5).model().unwrap().frequency_hz(1);
    assert!((b.frequency_hz(1) / f1 - 1.0).abs() < 1e-6);
    let ratio = b.frequency_hz(2) / b.frequency_hz(1);
    assert!((ratio / (x / PI).powi(2) - 1.0).abs() < 1e-6, "{ratio}");
}

#[test]
fn three_equal_spans_match_the_published_eigenvalues() {
    // Blevins, table 8-2 (beams on three equally spaced pinned supports): lambda L = 3.1416,
    // 3.5564, 4.2975, 6.2832, 6.7076, 7.4295, given to five digits, i.e. to 1.5e-5 in
    // lambda and 3e-5 in frequency (which goes with lambda^2). The same roots come out of
    // the exact dynamic stiffness of the three spans (the determinant of their rotational
    // stiffness, checked by hand to five digits).
    let v = Viaduct::continuous(&vec![span(30.0, 2); 3], 40, 0.0, 0.0).unwrap();
    let b = &v.blocks[0];
    // Modes 1 and 4 are the spans' own sines, lambda L = pi and 2 pi exactly.
    for (j, l) in [PI, 3.5564, 4.2975, 2.0 * PI, 6.7076, 7.4295]
        .into_iter()
        .enumerate()
    {
        let rel = b.frequency_hz(j + 1) / hz(l, 30.0) - 1.0;
        assert!(rel.abs() < 3e-5, "mode {}: {rel:e}", j + 1);
    }
}

#[test]
fn the_pier_moment_of_two_spans_matches_the_closed_form() {
    // Two equal spans L, a point load P at a from the end support of span 1 (b = L - a): the
    // moment over the middle support is M_B = -P a b (L + a) / (4 L^2) (three-moment
    // equation; Roark's "Formulas for stress and strain", continuous beams). The influence
    // lines are exact whatever the mesh (cubic between nodes), so 4 elements per span are
    // enough and the tolerance is round-off. By symmetry a load in span 2 gives the mirror.
    let l = 25.0;
    let g = Girder::new(&[span(l, 2), span(l, 2)], 4);
    let st = g.statics().unwrap();
    let pier = st.section(4);
    assert_eq!(pier.x, l);
    for a in [0.0, 1.3, 6.25, 10.0, 12.5, 17.9, 24.0, 25.0] {
        let exact = -a * (l - a) * (l + a) / (4.0 * l * l);
        assert!((pier.moment(a) - exact).abs() < 1e-11 * l, "a {a}");
        assert!(
            (pier.moment(2.0 * l - a) - exact).abs() < 1e-11 * l,
            "mirror {a}"
        );
        // The reactions carry the load: R_A + R_B + R_C = 1.
        let sum: f64 = (0..3).map(|s| st.reaction(s, a)).sum();
        assert!((sum - 1.0).abs() < 1e-12);
    }
    // Midspan of span 1 under a load at midspan: M = P L (1/4 - 3/64) = 13 P L / 64.
    let mid = st.section(2);
    assert!((mid.moment(l / 2.0) - 13.0 * l / 64.0).abs() < 1e-11 * l);
}

#[test]
fn girder_frequencies_converge_at_the_fourth_power_of_the_element_size() {
    // Cubic elements with consistent mass: the eigenvalue error goes with h^4 (Strang & Fix,
    // "An analysis of the finite element method", sec. 6.3), so frequency errors fall 16-fold
    // per halving. Modes 1 and 4 of three equal spans are exactly each span's first and second
    // sine (lambda L = pi, 2 pi, Blevins table 8-2), so their errors are known exactly; from
    // 4, 8, 16, 32 elements per span (measured: 2.6e-4, 1.6e-5, 1.0e-6, 6.7e-8 for mode 1) the
    // observed rate log2(e_n / e_2n) must lie within 3.8..4.2, every error positive (consistent
    // mass bounds frequencies from above).
    for (mode, lambda) in [(1, PI), (4, 2.0 * PI)] {
        let errors: Vec<f64> = [4, 8, 16, 32]
            .iter()
            .map(|&n| {
                let v = Viaduct::continuous(&vec![span(30.0, 2); 3], n, 0.0, 0.0).unwrap();
                v.blocks[0].frequency_hz(mode) / hz(lambda, 30.0) - 1.0
            })
            .collect();
        assert!(errors.iter().all(|&e| e > 0.0), "{errors:?}");
        for w in errors.windows(2) {
            let rate = (w[0] / w[1]).log2();
            assert!(
                (3.8..4.2).contains(&rate),
                "mode {mode}: {errors:?}: rate {rate}"
            );
        }
    }
}

#[test]
fn a_one_span_continuous_girder_crosses_like_the_simple_span() {
    // One span pinned at both ends is the simple span: the girder's modes are the sines to
    // the FE error (1e-7 in frequency for mode 3 of 40 elements, far less in the shapes'
    // effect on the crossing), and the static lines are exact, so the DAF agrees to 1e-5.
    let base = Scenario {
        spans: 1,
        modes: 3,
        ..Default::default()
    };
    let cont = Scenario {
        bridge: BridgeModel::Continuous,
        ..base.clone()
    };
    let a = base.run(false).unwrap().crossing.span_results[0].clone();
    let b = cont.run(false).unwrap().crossing.span_results[0].clone();
    assert!((a.daf - b.daf).abs() < 1e-5, "{} {}", a.daf, b.daf);
    assert!(
        (a.max_static_moment_nm / b.max_static_moment_nm - 1.0).abs() < 1e-9,
        "{} {}",
        a.max_static_moment_nm,
        b.max_static_moment_nm
    );
    assert!((a.daf_deflection - b.daf_deflection).abs() < 1e-5);
}

#[test]
fn a_girder_exported_to_a_modal_file_crosses_the_same_when_read_back() {
    // `modal_file::export` writes every number in Rust's shortest round-trip form, so the
    // file holds the built-in girder's shapes exactly and its frequencies in Hz, whose
    // omega = 2 pi f comes back within an ulp; read back, the crossing must agree to
    // round-off (measured 1.2e-12 relative at most; 1e-10 asserted). Moments by mode displacement (`Modal`), which both define the same way (a
    // modal file has no stiffness for the exact static lines); the tyre forces and
    // deflections do not depend on the recovery.
    use vbi_solver::bridge::modal_file::export;
    use vbi_solver::crossing::response::StaticMethod;
    let cont = Scenario {
        spans: 3,
        span_length_m: 24.0,
        modes: 3,
        speed_kmh: 90.0,
        bridge: BridgeModel::Continuous,
        span_properties: Some(vec![
            (19929.0, 6.6e10, 0.005),
            (25000.0, 9.0e10, 0.01),
            (19929.0, 6.6e10, 0.005),
        ]),
        static_method: StaticMethod::Modal,
        ..Default::default()
    };
    let text = export(&cont.viaduct().unwrap()).expect("a sampled block");
    let dir = std::env::temp_dir().join(format!("vbi-modal-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("modes.csv");
    std::fs::write(&file, &text).unwrap();
    let modal = Scenario {
        bridge: BridgeModel::Modal { file: file.clone() },
        ..cont.clone()
    };
    let (a, b) = (cont.run(false).unwrap(), modal.run(false).unwrap());
    for (x, y) in a.crossing.span_results.iter().zip(&b.crossing.span_results) {
        for (p, q) in [
            (x.daf, y.daf),
            (x.max_total_moment_nm, y.max_total_moment_nm),
            (x.max_static_moment_nm, y.max_static_moment_nm),
            (x.max_total_deflection_m, y.max_total_deflection_m),
            (x.max_abs_acceleration, y.max_abs_acceleration),
        ] {
            assert!((p - q).abs() <= 1e-10 * p.abs(), "{x:?}\n{y:?}");
        }
    }
    for (x, y) in a.crossing.tyres.iter().zip(&b.crossing.tyres) {
        assert!((x.max_force_n - y.max_force_n).abs() <= 1e-9 * x.max_force_n);
    }
    // A file that does not cover the spans is refused with the field named.
    let short = Scenario {
        span_length_m: 20.0,
        ..modal
    };
    let e = format!("{:#}", anyhow_chain(&short.viaduct().unwrap_err()));
    assert!(e.contains("`bridge`") && e.contains("0..72 m"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An error with its chain of causes, as the binary prints it.
fn anyhow_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut c = e.source();
    while let Some(x) = c {
        s += &format!(": {x}");
        c = x.source();
    }
    s
}

#[test]
fn span_properties_give_each_span_its_own_deck() {
    // Equal entries are the single values: the same crossing bit for bit. A stiffer second
    // span has its own closed-form frequency (f ~ sqrt(EI / mu)) and its own damping.
    let base = Scenario {
        spans: 3,
        modes: 4,
        ..Default::default()
    };
    let same = Scenario {
        span_properties: Some(vec![(19929.0, 6.6e10, 0.005); 3]),
        ..base.clone()
    };
    let (a, b) = (base.run(false).unwrap(), same.run(false).unwrap());
    assert_eq!(a.crossing.span_results, b.crossing.span_results);
    let stiff = Scenario {
        span_properties: Some(vec![
            (19929.0, 6.6e10, 0.005),
            (19929.0, 4.0 * 6.6e10, 0.02),
            (19929.0, 6.6e10, 0.005),
        ]),
        ..base.clone()
    };
    let v = stiff.viaduct().unwrap();
    let ratio = v.blocks[1].frequency_hz(1) / v.blocks[0].frequency_hz(1);
    assert!((ratio - 2.0).abs() < 1e-12, "{ratio}");
    assert_eq!(v.blocks[1].zeta[0], 0.02);
    let cases = [
        (
            Some(vec![(19929.0, 6.6e10, 0.005); 2]),
            None,
            "scenario field `span_properties`: has 2 entries for 3 spans",
        ),
        (
            Some(vec![
                (19929.0, 6.6e10, 0.005),
                (1.0, 6.6e10, 0.005),
                (19929.0, 6.6e10, 0.0),
            ]),
            None,
            "scenario field `span_properties`: span 2: mass_per_length_kg_m: 1 kg/m is outside",
        ),
        (
            Some(vec![
                (19929.0, 6.6e10, 0.005),
                (19929.0, 6.6e10, 1.0),
                (19929.0, 6.6e10, 0.0),
            ]),
            None,
            "scenario field `span_properties`: span 2: damping ratio 1 must lie in [0, 1)",
        ),
        (
            Some(vec![(19929.0, 6.6e10, 0.005); 3]),
            Some(Damping::Ratio(0.01)),
            "scenario field `span_properties`: gives every span its own damping ratio",
        ),
    ];
    for (p, d, want) in cases {
        let s = Scenario {
            span_properties: p,
            damping: d,
            ..base.clone()
        };
        let e = s.validate().unwrap_err().to_string();
        assert!(e.starts_with(want), "{e}");
    }
    // RON spells it as a list of tuples; without it the text is as before (identities of
    // existing sweep files do not change).
    let r = Scenario::from_ron(
        "(spans: 2, bridge: Continuous, span_properties: Some([(2e4, 7e10, 0.01), (2e4, 7e10, 0.02)]))",
    )
    .unwrap();
    assert_eq!(r.span_properties.as_ref().unwrap()[1], (2e4, 7e10, 0.02));
    assert!(!Scenario::default().to_ron().contains("span_properties"));
    assert!(!Scenario::default().to_ron().contains("bridge"));
    assert_eq!(Scenario::from_ron(&r.to_ron()).unwrap(), r);
}

#[test]
fn block_probes_equal_the_one_span_recovery() {
    // The midspans of a block over several spans are recovered together, across the lanes of
    // a chunk (`MidspanProbes::eval_all`); each span's sums keep the order of the one-span
    // recovery (`MidspanProbes::eval`), so every instant must agree to the bit (`to_bits`:
    // even the sign of a zero). Three and six spans of unequal decks (a chunk and a half),
    // both recoveries, on a Class C road with tyres entering and leaving the girder, and a
    // modal file's deck (its lines are the modal series).
    use vbi_solver::bridge::modal_file::export;
    use vbi_solver::bridge::profile::IsoClass;
    use vbi_solver::crossing::history::Midspan;
    use vbi_solver::crossing::integrate::{FastStepper, Newmark, Stepper};
    use vbi_solver::crossing::response::{MidspanProbes, StaticMethod};
    let deck = |k: usize| (19929.0 + 1000.0 * k as f64, 6.6e10 + 1e9 * k as f64, 0.005);
    let girder = |spans: usize, method| Scenario {
        spans,
        span_length_m: 24.0,
        modes: 3,
        speed_kmh: 90.0,
        bridge: BridgeModel::Continuous,
        span_properties: Some((0..spans).map(deck).collect()),
        roughness: Some(IsoClass::C),
        approach_m: 5.0,
        departure_m: 5.0,
        static_method: method,
        ..Default::default()
    };
    let dir = std::env::temp_dir().join(format!("vbi-block-probes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("modes.csv");
    let three = girder(3, StaticMethod::Exact);
    std::fs::write(&file, export(&three.viaduct().unwrap()).unwrap()).unwrap();
    let modal = Scenario {
        bridge: BridgeModel::Modal { file: file.clone() },
        ..three.clone()
    };
    let bits = |m: &Midspan| [m.moment, m.deflection, m.acceleration].map(f64::to_bits);
    for s in [
        three,
        girder(3, StaticMethod::Modal),
        girder(6, StaticMethod::Exact),
        girder(6, StaticMethod::Modal),
        modal,
    ] {
        let sys = s.system().unwrap();
        let probes = MidspanProbes::new(&sys, s.static_method);
        let mut st = FastStepper::new(&sys, Newmark::default(), 2e-3).unwrap();
        let mut all = vec![Midspan::default(); s.spans];
        let (mut loaded, mut steps) = (0, 0);
        while st.state().time < sys.duration() {
            st.step().unwrap();
            let state = st.state();
            probes.eval_all(&state, &mut all);
            for (k, got) in all.iter().enumerate() {
                let want = match state.span_active[k] {
                    true => probes.eval(k, &state),
                    false => Midspan::default(),
                };
                assert_eq!(bits(got), bits(&want), "span {k} at step {}", state.step);
            }
            loaded += usize::from(state.tyre_block.contains(&0));
            steps += 1;
        }
        // The comparison covered the crossing, with tyres on the girder.
        assert!(loaded > steps / 2, "{loaded} of {steps}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
