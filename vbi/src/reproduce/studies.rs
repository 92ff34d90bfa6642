//! The study behind each data set of the report, which targets need which data sets, and the
//! text that describes a study's settings (so the report states what actually ran).

use std::fmt::Write as _;

use vbi_solver::bridge::profile::{IsoClass, Roughness};
use vbi_solver::crossing::response::StaticMethod;
use vbi_solver::crossing::scenario::Scenario;
use vbi_solver::study::Study;

use super::paper::VEHICLES;

/// Every data set, in the order `vbi reproduce all` computes them.
pub const DATA_SETS: [&str; 7] = [
    "viaduct_speed",
    "single_speed_hog",
    "single_length_hog",
    "viaduct_length",
    "single_length",
    "nspan_speed",
    "nspan_length",
];

/// `a, a + s, ..., b`, each value rounded to 12 significant digits (as `vbi sweep` axes).
fn range(a: f64, b: f64, s: f64) -> Vec<f64> {
    let n = ((b - a) / s + 1e-9).floor() as usize;
    (0..=n)
        .map(|i| {
            let v = a + i as f64 * s;
            format!("{v:.12e}").parse().unwrap_or(v)
        })
        .collect()
}

fn study(name: &str, f: impl FnOnce(&mut Study)) -> Study {
    let mut s = Study {
        name: name.into(),
        // The paper's static wheel loads are its Table 1 loads, whatever a vehicle declares.
        base: Scenario {
            static_loads: Some(kane_core::StaticLoads::Given),
            // The paper's roughness is an independent realization per span (its Sec. 5).
            roughness_joints: vbi_solver::bridge::profile::RoughnessJoints::Independent,
            ..Scenario::default()
        },
        vehicle: VEHICLES.iter().map(|v| v.to_string()).collect(),
        roughness: vec![None, Some(IsoClass::B)],
        // Every case's step checked as `vbi run` checks it (the report counts the failures).
        check_step: true,
        ..Study::default()
    };
    f(&mut s);
    s
}

/// The study behind a data set, by name: `single_speed_hog` (Fig. 5), `single_length_hog`
/// (Fig. 7), `viaduct_speed` (Figs. 8, Table 3), `viaduct_length` (Figs. 9, 10),
/// `single_length` (Fig. 10), `nspan_speed` (Fig. 11), `nspan_length` (Fig. 12).
pub fn data_study(name: &str) -> Option<Study> {
    Some(match name {
        "single_speed_hog" => study(name, |s| {
            s.base.spans = 1;
            s.speed_kmh = range(20.0, 140.0, 1.0);
            s.hog_mm = range(0.0, 70.0, 1.0);
        }),
        "single_length_hog" => study(name, |s| {
            s.base.spans = 1;
            s.span_length_m = range(15.0, 40.0, 1.0);
            s.hog_l400 = range(0.0, 1.0, 0.05);
        }),
        "viaduct_speed" => study(name, |s| {
            s.speed_kmh = range(20.0, 140.0, 1.0);
        }),
        "viaduct_length" => study(name, |s| {
            s.span_length_m = range(15.0, 40.0, 1.0);
        }),
        "single_length" => study(name, |s| {
            s.base.spans = 1;
            s.roughness = vec![None];
            s.span_length_m = range(15.0, 40.0, 1.0);
        }),
        "nspan_speed" => study(name, |s| {
            s.roughness = vec![None];
            s.spans = (1..=15).collect();
            s.speed_kmh = range(20.0, 140.0, 2.0);
        }),
        "nspan_length" => study(name, |s| {
            s.roughness = vec![None];
            s.spans = (1..=15).collect();
            s.span_length_m = range(15.0, 40.0, 1.0);
        }),
        _ => return None,
    })
}

/// The study of a data set this module defines (panics on a name not in [`DATA_SETS`]).
pub(crate) fn known(name: &str) -> Study {
    data_study(name).unwrap_or_else(|| panic!("`{name}` is not a data set of the report"))
}

/// The data sets a target reads.
pub(crate) fn needs(target: &str) -> &'static [&'static str] {
    match target {
        "table3" => &["viaduct_speed", "single_speed_hog"],
        "fig5" => &["single_speed_hog"],
        "fig7" => &["single_length_hog"],
        "fig8" => &["viaduct_speed"],
        "fig9" => &["viaduct_length"],
        "fig10" => &["viaduct_length", "single_length"],
        "fig11" => &["nspan_speed"],
        "fig12" => &["nspan_length"],
        _ => &[],
    }
}

/// A number as short as it prints (`20`, `0.05`), rounded to 1e-9 so that `28 / 0.4` prints
/// as `70`.
pub(crate) fn num(x: f64) -> String {
    let r = (x * 1e9).round() / 1e9;
    format!("{r}")
}

/// The step of an evenly spaced axis (`None` for fewer than two values or uneven spacing).
pub(crate) fn step(v: &[f64]) -> Option<f64> {
    if v.len() < 2 {
        return None;
    }
    let s = v[1] - v[0];
    let even = v
        .windows(2)
        .all(|w| ((w[1] - w[0]) - s).abs() <= 1e-9 * s.abs().max(1.0));
    even.then_some(s)
}

/// An axis as text: `20-140 km/h by 1`, a list when uneven, the value when single.
pub(crate) fn axis(v: &[f64], unit: &str) -> String {
    let u = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    match (v.first(), v.last(), step(v)) {
        (Some(a), _, _) if v.len() == 1 => format!("{}{u}", num(*a)),
        (Some(a), Some(b), Some(s)) => format!("{}-{}{u} by {}{u}", num(*a), num(*b), num(s)),
        _ => format!(
            "{}{u}",
            v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// An integer axis as text: `1..15`, or a list.
pub(crate) fn count_axis(v: &[usize]) -> String {
    let contiguous = v.windows(2).all(|w| w[1] == w[0] + 1);
    match (v.first(), v.last()) {
        (Some(a), Some(b)) if contiguous && v.len() > 1 => format!("{a}..{b}"),
        _ => v
            .iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(", "),
    }
}

/// The hog of a study's base scenario as text (`L/400 = 70 mm` or `35 mm`).
pub(crate) fn base_hog(s: &Study) -> String {
    match s.base.hog_mm {
        None => format!("L/400 = {} mm", num(s.base.span_length_m / 0.4)),
        Some(h) => format!("{} mm", num(h)),
    }
}

/// The hog of a study's base scenario, mm.
pub(crate) fn base_hog_mm(s: &Study) -> f64 {
    s.base.hog_mm.unwrap_or(s.base.span_length_m / 0.4)
}

/// One setting of the base scenario of the report's studies: the value shared by every data set
/// in `names`, or each data set's value when they differ.
fn shared(names: &[&str], f: impl Fn(&Study) -> String) -> String {
    let values: Vec<(String, &str)> = names.iter().map(|n| (f(&known(n)), *n)).collect();
    if values.iter().all(|v| v.0 == values[0].0) {
        values.first().map_or(String::new(), |v| v.0.clone())
    } else {
        values
            .iter()
            .map(|(v, n)| format!("{v} ({n})"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The assumptions paragraph: every setting the paper does not state, read from the studies of
/// the data sets `names`, and `tyre_damping`, the largest tyre damping (N s/m) of the vehicles
/// as resolved for the run.
pub(crate) fn assumptions(names: &[&str], tyre_damping: f64) -> String {
    let damping = shared(names, |s| match &s.base.damping {
        None if s.damping_ratio.is_empty() => {
            format!("{} % in every mode", num(s.base.damping_ratio * 100.0))
        }
        None => format!(
            "{} % in every mode",
            axis(
                &s.damping_ratio
                    .iter()
                    .map(|z| z * 100.0)
                    .collect::<Vec<_>>(),
                ""
            )
        ),
        Some(d) => format!("{d:?}"),
    });
    let modes = shared(names, |s| s.base.modes.to_string());
    let rho = shared(names, |s| num(s.base.mass_per_length_kg_m));
    let ei = shared(names, |s| format!("{:e}", s.base.flexural_rigidity_nm2));
    let dt = shared(names, |s| match s.base.dt_s {
        None if s.check_step => {
            "the time step of `integrate::default_dt` (written per row in the data), \
            each case's checked by a second crossing at twice it (`step_daf_change`, \
            \"Flagged cases\" below)"
                .into()
        }
        None => "the time step of `integrate::default_dt` (written per row in the data)".into(),
        Some(dt) => format!("a time step of {} ms", num(dt * 1e3)),
    });
    let ends = shared(names, |s| {
        if s.base.approach_m == 0.0 && s.base.departure_m == 0.0 {
            "the vehicle starting with its front axle at the first support and the run ending \
             when the last axle leaves the last span (no approach or departure)"
                .into()
        } else {
            format!(
                "an approach of {} m and a departure of {} m",
                num(s.base.approach_m),
                num(s.base.departure_m)
            )
        }
    });
    let loads = shared(names, |s| match s.base.static_loads {
        Some(kane_core::StaticLoads::Given) => {
            "Table 1 axle loads as static wheel loads (`static_loads: Given`)".into()
        }
        Some(other) => format!("static wheel loads `{other:?}`"),
        None => "each vehicle's own choice of static wheel loads".into(),
    });
    let recovery = shared(names, |s| match s.base.static_method {
        StaticMethod::Exact => "`--static exact` recovery (influence line of the tyre forces \
                                plus mode-acceleration correction)"
            .into(),
        other => format!("`{other:?}` recovery"),
    });
    let newmark = shared(names, |s| {
        format!(
            "Newmark beta = {}, gamma = {}",
            num(s.base.beta),
            num(s.base.gamma)
        )
    });
    let hog = shared(names, |s| match &s.base.hog_csv {
        None => "half-sine, the same on every span".into(),
        Some(p) => format!("the shape of `{}` on every span", p.display()),
    });
    let rough: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| known(n).roughness.iter().any(Option::is_some))
        .collect();
    let mut md = String::from("## Assumptions\n\n");
    let _ = write!(
        md,
        "The paper does not state its damping, time step or approach length. Every data set \
         runs the settings of its study (`data/<name>.ron`), written here from those studies: \
         bridge damping {damping}, {modes} modes per span, rho = {rho} kg/m, \
         EI = {ei} N m^2, {dt}, {ends}, {loads}, {recovery}, {newmark}, largest tyre damping of \
         the three vehicles {} N s/m.",
        num(tyre_damping)
    );
    if !rough.is_empty() {
        let classes = shared(&rough, |s| {
            s.roughness
                .iter()
                .flatten()
                .map(|c| format!("{c:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        });
        let band = shared(&rough, |s| {
            let class = s.roughness.iter().flatten().next().copied();
            class.map_or(String::new(), |c| {
                let r = Roughness::new(c, s.seed);
                format!("{}-{} cycles/m", num(r.n_min), num(r.n_max))
            })
        });
        let seed = shared(&rough, |s| s.seed.to_string());
        let realizations = shared(&rough, |s| match s.realizations {
            1 => "one realization".into(),
            n => format!("{n} realizations"),
        });
        let _ = write!(
            md,
            " Class {classes} roughness ({}): ISO 8608 band {band}, {realizations} \
             per data set derived from the study seed {seed}; the same road for every vehicle, \
             speed and hog.",
            rough.join(", ")
        );
    }
    let _ = writeln!(
        md,
        " DAF = max total midspan moment / max static midspan moment of the same span. \
         Hog: {hog}.\n"
    );
    md
}
