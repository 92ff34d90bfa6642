//! Closed-form checks: a constant force crossing a simply-supported beam (Frýba 1972/1999,
//! ch. 1; docs/closed-forms.md) and the static influence lines.

use crate::common;

use std::f64::consts::PI;

use vbi_solver::bridge::profile::RoadProfile;
use vbi_solver::bridge::viaduct::Viaduct;
use vbi_solver::crossing::coupling::CoupledSystem;
use vbi_solver::crossing::integrate::{FastStepper, Newmark, Stepper};
use vbi_solver::crossing::response::{StaticMethod, static_peaks};

/// Downward midspan deflection of an undamped beam under a force `p` crossing at `c`, by the
/// series of docs/closed-forms.md truncated at `modes` terms (the same modes the model keeps).
pub fn fryba_midspan(p: f64, c: f64, t: f64, modes: usize) -> f64 {
    let (l, mu, ei): (f64, f64, f64) = (28.0, 19929.0, 6.6e10);
    (1..=modes)
        .map(|j| {
            let jf = j as f64;
            let w = (jf * PI / l).powi(2) * (ei / mu).sqrt();
            let om = jf * PI * c / l;
            let q = if (w - om).abs() < 1e-9 * w {
                // Limit Omega -> omega of [sin(Om t) - (Om/w) sin(w t)] / (w^2 - Om^2).
                (2.0 * p / (mu * l)) * ((w * t).sin() / w - t * (w * t).cos()) / (2.0 * w)
            } else {
                2.0 * p / (mu * l * (w * w - om * om)) * ((om * t).sin() - om / w * (w * t).sin())
            };
            q * (jf * PI / 2.0).sin()
        })
        .sum()
}

#[test]
fn constant_force_matches_the_series_solution_within_0_1_percent() {
    let p = 100.0e3;
    let f1 = 3.646_f64;
    let modes = 10;
    for alpha in [0.1, 0.25, 0.5, 1.0] {
        // Speed parameter alpha = c / (2 f_1 L); exact f_1 from the span, not the rounded one.
        let span = common::paper_span(modes, 0.0);
        let f1_exact = span.model().unwrap().frequency_hz(1);
        assert!((f1_exact - f1).abs() < 1e-3);
        let c = alpha * 2.0 * f1_exact * 28.0;
        let v = Viaduct::uniform(&span, 1, 0.0, 0.0).unwrap();
        let prof = RoadProfile::smooth(&v);
        let sys = CoupledSystem::new(common::moving_force(p), v, prof, c).unwrap();
        // dt = 1e-4 s: omega_1 dt = 2.3e-3, so the Newmark period error (omega dt)^2/12 is
        // 4e-7 for the dominant mode; mode 9 (1/6561 of the response) is still resolved.
        let dt = 1.0e-4;
        let mut st = FastStepper::new(&sys, Newmark::default(), dt).unwrap();
        let model = &sys.viaduct.blocks[0];
        let t_on = 28.0 / c;
        let (mut peak_num, mut peak_ref, mut worst) = (0.0f64, 0.0f64, 0.0f64);
        while st.state().time + dt <= t_on {
            st.step().unwrap();
            let s = st.state();
            let ours = -model.deflection(&s.u[1..1 + modes], 14.0);
            let exact = fryba_midspan(p, c, s.time, modes);
            peak_num = peak_num.max(ours);
            peak_ref = peak_ref.max(exact);
            worst = worst.max((ours - exact).abs());
        }
        // The soft tyre (1e-6 N/m) changes the force by < 1e-7 N; Newmark's error is ~1e-6
        // relative here, so 0.1 % of the peak is a loose bound on what must be round-off.
        assert!(
            worst < 1e-3 * peak_ref,
            "alpha {alpha}: history error {worst:e} vs peak {peak_ref:e}"
        );
        assert!(
            (peak_num / peak_ref - 1.0).abs() < 1e-3,
            "alpha {alpha}: peaks {peak_num} {peak_ref}"
        );
    }
}

#[test]
fn static_peaks_match_the_exact_influence_lines() {
    // Two equal loads P at spacing s < L/2 (the half car's 5 m wheelbase, loads made equal):
    // the largest midspan moment has one load at midspan, M = P L/4 + P (L/2 - s)/2; the
    // largest midspan deflection has the pair symmetric about midspan (the influence line is
    // concave and symmetric), w = 2 P b (3L^2 - 4b^2)/(48 EI) with b = L/2 - s/2.
    let mut veh = common::half_car(0.0);
    let p = 60.0e3;
    for c in &mut veh.tyres {
        c.static_load_n = p;
    }
    let span = common::paper_span(10, 0.0);
    let v = Viaduct::uniform(&span, 1, 0.0, 0.0).unwrap();
    let prof = RoadProfile::smooth(&v);
    let sys = CoupledSystem::new(veh, v, prof, 10.0).unwrap();
    let (l, ei, s) = (28.0, 6.6e10, 5.0);
    let (m, w) = static_peaks(&sys, 0, StaticMethod::Exact);
    let m_ref = p * l / 4.0 + p * (l / 2.0 - s) / 2.0;
    let b = l / 2.0 - s / 2.0;
    let w_ref = 2.0 * p * b * (3.0 * l * l - 4.0 * b * b) / (48.0 * ei);
    assert!((m / m_ref - 1.0).abs() < 1e-12, "{m} vs {m_ref}");
    // Golden-section refinement of a smooth maximum: 1e-10 relative.
    assert!((w / w_ref - 1.0).abs() < 1e-10, "{w} vs {w_ref}");
    // The 10-mode moment series differs from the influence line by its 1/j^2 tail, bounded at
    // the load point by 4/(pi^2 n) = 4 % of PL/4 (n = 10); its maximum over positions is off
    // by about 1 % here. The deflection tail is 1/j^4: sum over odd j > n of j^-4 against
    // pi^4/96 is about 1/(6 n^3) = 1.7e-4 at n = 10.
    let (mm, wm) = static_peaks(&sys, 0, StaticMethod::Modal);
    assert!(
        (mm / m - 1.0).abs() < 4.0 / (std::f64::consts::PI.powi(2) * 10.0),
        "{mm} vs {m}"
    );
    assert!((wm / w - 1.0).abs() < 5e-4, "{wm} vs {w}");
}
