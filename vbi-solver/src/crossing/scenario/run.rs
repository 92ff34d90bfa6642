//! Running a scenario as `vbi run` does: the crossing, its time-step check, the equivalent
//! single span and the VAF, and the warnings that travel with the result.

use kane_core::digits::Sig;
use serde::{Deserialize, Serialize};

use super::{Scenario, ScenarioError};
use crate::crossing::coupling::CoupledSystem;
use crate::crossing::history::{History, Observer, Unobserved};
use crate::crossing::integrate::{
    FastStepper, IntegrationError, MAX_STEPS, Newmark, OFF_BRIDGE, Stepper, check_parameters,
    default_dt,
};
use crate::crossing::reactions::ReactionResult;
use crate::crossing::response::{
    CrossError, Crossing, Fork, Peaks, Share, StaticMethod, StaticPeaks, run_shared, vaf,
};
use crate::crossing::sections::{
    SectionError, SectionResult, SectionsError, SectionsObserver, SectionsTap, cross_sections,
};
use crate::crossing::torsion::{TwistObserver, TwistProbes};
use crate::crossing::traffic::Direction;
use crate::vehicle;
use crate::warning::Warning;

/// A span DAF below this, with tyres that left the road, is flagged: a vehicle on its wheels
/// loads a span with at least half its static response (dynamic tyre forces that large and
/// that long leave the tyres in the air).
pub const UNLOADED_DAF: f64 = 0.5;

/// Why a scenario's run ([`Scenario::run`]) failed: bad input, the integration, or the
/// observer that takes its time history.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scenario (or its vehicle) is unusable.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The integration failed (bad Newmark parameters, or a non-finite or diverging solution).
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// The observer could not take a sample (writing the time history failed).
    #[error("writing the time history")]
    History(#[source] std::io::Error),
}

impl From<CrossError> for RunError {
    fn from(e: CrossError) -> RunError {
        match e {
            CrossError::Integration(e) => RunError::Integration(e),
            CrossError::History(e) => RunError::History(e),
        }
    }
}

/// Largest change of any span's DAF between the run's time step and the compared one that the
/// step check accepts: 0.5 % of a DAF near 1. The sampling of the peak alone moves the
/// paper's DAFs by up to 1.3e-3 between 1 and 2 ms (docs/validation.md), so a tighter
/// tolerance would halve steps that are right; a step that is wrong moves them by far more
/// (7 % for stiff tyres at the old default step).
pub const STEP_CHECK_TOLERANCE: f64 = 5.0e-3;

/// Most halvings of the default time step the step check makes before it gives up and warns
/// (each doubles the cost of the run).
pub const MAX_STEP_HALVINGS: usize = 6;

/// The step check of a run: the DAF of every span at the step that ran against a second run
/// at twice that step (or half, where twice is refused), the default step halved until the
/// two agree within [`STEP_CHECK_TOLERANCE`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepCheck {
    /// The time step of the results, s.
    pub dt_s: f64,
    /// The time step it was compared with, s.
    pub compared_dt_s: f64,
    /// Largest change of a span's moment DAF between the two.
    pub max_daf_change: f64,
    /// [`STEP_CHECK_TOLERANCE`].
    pub tolerance: f64,
    /// How often the default step was halved to pass (0 for a step the user set, which is
    /// checked but kept).
    pub halvings: usize,
}

impl StepCheck {
    /// Whether the DAF moved by at most the tolerance.
    pub fn passed(&self) -> bool {
        self.max_daf_change <= self.tolerance
    }
}

/// The `schema` of the document [`ScenarioRun::to_json`] builds (docs/json.md,
/// docs/schemas/run.schema.json): its number changes when a key is removed, renamed or changes
/// meaning, so a reader can refuse a document it does not know.
pub const RUN_SCHEMA: &str = "kane-vbi/run/1";

/// A scenario run as `vbi run` runs it: the crossing of its viaduct and the VAF.
#[derive(Clone, Debug)]
pub struct ScenarioRun {
    /// The scenario that ran: the one given with its static loads resolved (`Some`).
    pub scenario: Scenario,
    /// The crossing of the whole viaduct.
    pub crossing: Crossing,
    /// DAF of the equivalent single span ([`Scenario::single_span`]); on a one-span viaduct,
    /// that span's DAF. Crossed at the time step of `crossing`.
    pub single_span_daf: f64,
    /// Viaduct amplification factor, [`vaf`] of the two.
    pub vaf: f64,
    /// The time step check of `crossing`.
    pub step_check: StepCheck,
    /// What is suspect about these numbers (empty when nothing is): a failed step check, a
    /// tyre that lifts off.
    pub warnings: Vec<crate::warning::Warning>,
    /// The load sharing of the vehicle's axle groups over the crossing, when the run measured
    /// it ([`ScenarioRun::with_load_sharing`]); `None` otherwise.
    pub load_sharing: Option<Vec<crate::crossing::load_sharing::GroupSharing>>,
    /// The extremes at the scenario's `sections_m`, crossed at the step of `crossing` (empty
    /// without `sections_m`).
    pub sections: Vec<SectionResult>,
    /// The extremes of every support's reaction, crossed with the sections (empty without
    /// `sections_m`, and for a modal file).
    pub reactions: Vec<ReactionResult>,
}

impl ScenarioRun {
    /// The result as `vbi run --json` prints it (docs/json.md): the scenario that ran, the
    /// step and its check, every span's results, the single-span DAF and VAF, the tyre force
    /// extremes and the warnings. Kept here so that every front end (the command line, the
    /// Python package) writes the same document.
    pub fn to_json(&self) -> serde_json::Value {
        let mut doc = serde_json::json!({
            "schema": RUN_SCHEMA,
            "scenario": self.scenario,
            "dt_s": self.crossing.dt,
            "steps": self.crossing.steps,
            "step_check": self.step_check,
            "spans": self.crossing.span_results,
            "single_span_daf": self.single_span_daf,
            "vaf": self.vaf,
            "tyres": self.crossing.tyres,
            "warnings": self.warnings,
        });
        if !self.crossing.torsion.is_empty() {
            doc["torsion"] = serde_json::json!(self.crossing.torsion);
        }
        if !self.sections.is_empty() {
            doc["sections"] = serde_json::json!(self.sections);
            doc["reactions"] = serde_json::json!(self.reactions);
        }
        if let Some(sharing) = &self.load_sharing {
            doc["load_sharing"] = serde_json::json!(sharing);
        }
        doc
    }

    /// This run with the load sharing its crossing measured (a
    /// [`LoadSharing`](crate::crossing::load_sharing::LoadSharing) observer of the run).
    pub fn with_load_sharing(
        self,
        sharing: Vec<crate::crossing::load_sharing::GroupSharing>,
    ) -> ScenarioRun {
        ScenarioRun {
            load_sharing: Some(sharing),
            ..self
        }
    }
}

impl Scenario {
    /// Run the scenario as `vbi run` does: resolve its vehicle, cross the viaduct (with time
    /// histories in memory if `history`), check the time step ([`StepCheck`]), cross the
    /// equivalent single span unless the viaduct has one span, form the VAF, and warn about
    /// what is suspect.
    pub fn run(&self, history: bool) -> Result<ScenarioRun, RunError> {
        if history {
            let mut h = History::default();
            let mut r = self.run_observed(&mut h)?;
            r.crossing.history = Some(h);
            Ok(r)
        } else {
            self.run_observed(&mut Unobserved)
        }
    }

    /// [`Scenario::run`] with the viaduct's crossing watched by `obs` (its history streamed,
    /// its progress). When the step check halves the default step, `obs` sees the run at the
    /// finer step begin again ([`Observer::begin`]); the rows of the last run are those of the
    /// results.
    ///
    /// With `sections_m`, a recorded history carries the sections' and reactions' columns
    /// too, and their extremes are taken in the observed run itself ([`SectionsObserver`]);
    /// without a history they are crossed in a run of their own, which is the same run (same
    /// stepper and step, no span retired), so the results do not depend on the history.
    ///
    /// The compared run of the step check runs on a second thread beside the observed one,
    /// and the single span continues the viaduct's run (see `Runs::crossing`): the numbers
    /// are those of the runs one after the other, bit for bit.
    pub fn run_observed(&self, obs: &mut dyn Observer) -> Result<ScenarioRun, RunError> {
        let (vehicle, loads, mut warnings) =
            vehicle::resolve_with_warnings(&self.vehicle, self.static_loads)
                .map_err(ScenarioError::from)?;
        let mut scenario = Scenario {
            static_loads: Some(loads),
            ..self.clone()
        };
        if let Some(list) = &mut scenario.traffic {
            // The scenario's own `vehicle` does not run: the warnings are the traffic's.
            warnings.clear();
            let mut seen = Vec::new();
            for t in list.iter_mut() {
                let key = (t.vehicle.clone(), t.static_loads.or(self.static_loads));
                let (_, l, w) =
                    vehicle::resolve_with_warnings(&key.0, key.1).map_err(ScenarioError::from)?;
                t.static_loads = Some(l);
                if !seen.contains(&key) {
                    warnings.extend(w);
                    seen.push(key);
                }
            }
        }
        let sys = scenario.couple(vehicle.clone())?;
        let opts = scenario.options(false);
        let section_error = |e: SectionError| {
            RunError::Scenario(ScenarioError::Field {
                field: "sections_m",
                reason: e.to_string(),
            })
        };
        let tap = match &scenario.sections_m {
            Some(xs) if obs.records() => {
                Some(SectionsTap::new(&sys, opts.static_method, xs).map_err(section_error)?)
            }
            _ => None,
        };
        // The twist's columns after the sections' (the sections' observer sets the columns it
        // passes on; the twist's appends to them).
        let twist = obs
            .records()
            .then(|| TwistProbes::new(&sys, opts.static_method, sys.viaduct.deck_girders))
            .flatten();
        let mut twisted = TwistObserver::new(obs, twist);
        let mut watched = SectionsObserver::new(&mut twisted, tap);
        let obs: &mut dyn Observer = &mut watched;
        let single = if scenario.lengths().len() > 1 {
            Some(scenario.single_span().couple(vehicle)?)
        } else {
            None
        };
        let nm = opts.newmark;
        let user_dt = scenario.dt_s;
        let mut dt = user_dt.unwrap_or_else(|| default_dt(&sys));
        check_parameters(&sys, &nm, dt)?;
        let runs = Runs {
            sys: &sys,
            single: single.as_ref(),
            nm,
            method: opts.static_method,
            statics: StaticPeaks::new(&sys, opts.static_method),
        };
        let change = |a: &Crossed, b: &Crossed| {
            a.crossing
                .span_results
                .iter()
                .zip(&b.crossing.span_results)
                .map(|(x, y)| (x.daf - y.daf).abs())
                .fold(0.0, f64::max)
        };
        // The compared run: twice the step (half the cost) where the parameters admit it, else
        // half the step; beside the observed run, on a second thread.
        let (mut run, mut compared_dt, mut max_change) =
            if check_parameters(&sys, &nm, 2.0 * dt).is_ok() {
                let (coarse, fine) = beside(
                    || runs.crossing(2.0 * dt, &mut Unobserved, false),
                    || runs.crossing(dt, obs, true),
                );
                let (coarse, fine) = (coarse?, fine?);
                let c = change(&coarse, &fine);
                (fine, 2.0 * dt, c)
            } else {
                let (finer, fine) = beside(
                    || runs.crossing(dt / 2.0, &mut Unobserved, false),
                    || runs.crossing(dt, obs, true),
                );
                let (fine, finer) = (fine?, finer?);
                let c = change(&fine, &finer);
                (fine, dt / 2.0, c)
            };
        let mut halvings = 0;
        while user_dt.is_none()
            && max_change > STEP_CHECK_TOLERANCE
            && halvings < MAX_STEP_HALVINGS
            && check_parameters(&sys, &nm, dt / 2.0).is_ok()
        {
            let finer = runs.crossing(dt / 2.0, obs, true)?;
            max_change = change(&run, &finer);
            compared_dt = dt;
            dt /= 2.0;
            run = finer;
            halvings += 1;
        }
        let step_check = StepCheck {
            dt_s: dt,
            compared_dt_s: compared_dt,
            max_daf_change: max_change,
            tolerance: STEP_CHECK_TOLERANCE,
            halvings,
        };
        let single_span_daf = run.single_span_daf();
        let crossing = run.crossing;
        if !step_check.passed() {
            let what = if user_dt.is_some() {
                "set a smaller `dt`".to_string()
            } else {
                format!(
                    "after {halvings} halvings of the default step; set a smaller `dt` (at most \
                     {} steps)",
                    Sig(MAX_STEPS)
                )
            };
            warnings.push(Warning::new(
                "dt",
                format!(
                    "the DAF is not converged in the time step: it moves by {} between dt = {} s \
                     and {} s, more than {}; {what}",
                    Sig(max_change),
                    Sig(dt),
                    Sig(compared_dt),
                    Sig(STEP_CHECK_TOLERANCE)
                ),
            ));
        }
        for r in &crossing.span_results {
            if r.max_static_moment_nm.is_nan() || r.max_static_moment_nm <= 0.0 {
                warnings.push(Warning::new(
                    format!("span {}", r.index),
                    "no vehicle loads it (the traffic stops before it or starts beyond it): \
                     it has no static response, so its DAF is not defined",
                ));
            }
        }
        // Separating tyres: a span crossed by a vehicle in the air has a DAF that measures a
        // flight, not a vehicle on its wheels.
        let longest_flight = crossing
            .tyres
            .iter()
            .filter_map(|t| t.time_in_air_s)
            .fold(0.0, f64::max);
        if longest_flight > 0.0 {
            for r in &crossing.span_results {
                if r.daf < UNLOADED_DAF {
                    warnings.push(Warning::new(
                        format!("span {}", r.index),
                        format!(
                            "DAF {}: less than {} of the static response, because the tyres \
                             were in the air (up to {} s) while the vehicle crossed it; the DAF \
                             of a vehicle in flight, not one on its wheels",
                            Sig(r.daf),
                            Sig(UNLOADED_DAF),
                            Sig(longest_flight)
                        ),
                    ));
                }
            }
        }
        for (i, t) in crossing
            .tyres
            .iter()
            .enumerate()
            .filter(|(_, t)| t.lift_off)
        {
            let subject = if sys.traffic.len() > 1 {
                format!(
                    "vehicle {} (`{}`) tyre `{}`",
                    sys.traffic.tyre_member[i] + 1,
                    t.vehicle,
                    t.axle
                )
            } else {
                format!("tyre `{}`", t.axle)
            };
            warnings.push(Warning::new(
                subject,
                format!(
                    "lifts off the road: its force falls to {} kN (static load {} kN). The linear \
                     model holds a tyre glued to the road, so the responses after that instant \
                     are not those of a real vehicle",
                    Sig(t.min_force_n / 1e3),
                    Sig(t.static_load_n / 1e3)
                ),
            ));
        }
        let found = match (&watched.tap, &scenario.sections_m) {
            (Some(tap), _) => Some(tap.finish(&sys)),
            (None, Some(xs)) => Some(
                cross_sections(&sys, nm, dt, opts.static_method, xs).map_err(|e| match e {
                    SectionsError::Integration(e) => RunError::Integration(e),
                    SectionsError::Section(e) => section_error(e),
                })?,
            ),
            (None, None) => None,
        };
        let (sections, reactions) = match found {
            Some(found) => {
                warnings.extend(found.warnings);
                (found.sections, found.reactions)
            }
            None => (Vec::new(), Vec::new()),
        };
        Ok(ScenarioRun {
            vaf: vaf(&crossing, single_span_daf),
            scenario,
            crossing,
            single_span_daf,
            step_check,
            warnings,
            load_sharing: None,
            sections,
            reactions,
        })
    }
}

/// `a` on a second thread and `b` on this one, both to the end; a panic in either goes on.
fn beside<A: Send, B>(a: impl FnOnce() -> A + Send, b: impl FnOnce() -> B) -> (A, B) {
    std::thread::scope(|scope| {
        let a = scope.spawn(a);
        let b = b();
        (
            a.join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
            b,
        )
    })
}

/// A crossing at one time step, with the VAF's single span crossed alongside.
struct Crossed {
    crossing: Crossing,
    /// The single span's crossing; `None` when not asked for (the compared run of the step
    /// check) and on a one-span viaduct, whose span is its own single span.
    single: Option<Crossing>,
    /// Whether the single span continued the viaduct's run (else it was crossed from the
    /// start; the numbers are the same). Read by the tests.
    #[cfg_attr(not(test), allow(dead_code))]
    single_continued: bool,
}

impl Crossed {
    /// The single-span DAF of the VAF: the single span's, or on one span that span's.
    fn single_span_daf(&self) -> f64 {
        self.single.as_ref().unwrap_or(&self.crossing).span_results[0].daf
    }
}

/// What every crossing of one scenario's run shares: the systems, the integration and the
/// static peaks of the viaduct's spans (which no time step changes; the first run to finish
/// computes them, usually the compared run, off the observed run's thread).
struct Runs<'a> {
    sys: &'a CoupledSystem,
    /// The equivalent single span, `None` on a one-span viaduct (its span is its own).
    single: Option<&'a CoupledSystem>,
    nm: Newmark,
    method: StaticMethod,
    statics: StaticPeaks<'a>,
}

impl<'a> Runs<'a> {
    /// Cross the viaduct at `dt` watched by `obs`, and with `single` the VAF's single span.
    ///
    /// The single span is the viaduct without its spans 2.., so the two runs are the same
    /// until a tyre passes the end of span 1: the vehicle, span 1 and the road under the tyres
    /// are the same, the later spans are at rest and unloaded. The single span's run therefore
    /// continues the viaduct's from that last common step ([`FastStepper::continue_from`]) on a
    /// second thread, with the peaks recorded so far; after it the two differ (the front tyre
    /// loads span 2 of the viaduct and the vehicle feels it), so nothing more is shared. The
    /// result is bit for bit that of the single span crossed from the start (tested).
    fn crossing(&self, dt: f64, obs: &mut dyn Observer, single: bool) -> Result<Crossed, RunError> {
        let mut stepper = FastStepper::new(self.sys, self.nm, dt)?;
        let share = || Share {
            statics: Some(&self.statics),
            ..Share::default()
        };
        let Some(single_sys) = self.single.filter(|_| single) else {
            return Ok(Crossed {
                crossing: run_shared(self.sys, &mut stepper, self.method, obs, share())?,
                single: None,
                single_continued: false,
            });
        };
        // Span 1 of simply-supported spans is the single span, static peaks included; span 1
        // of a continuous girder is not (its pier carries a hogging moment), so the single
        // span computes its own.
        let statics = self.sys.viaduct.is_simple().then_some(&self.statics);
        let (nm, method) = (self.nm, self.method);
        let shared = last_shared_step(self.sys, dt);
        std::thread::scope(|scope| {
            let mut tail = None;
            let mut fork = |main: &FastStepper<'a>, peaks: &Peaks| {
                let st = main.state();
                let alone = st.tyre_span.iter().all(|&s| s == OFF_BRIDGE || s == 0)
                    && !st.span_active[1..].contains(&true);
                if alone {
                    let (main, peaks) = (main.clone(), peaks.first_spans(1));
                    tail = Some(scope.spawn(move || {
                        single_span(single_sys, nm, dt, method, statics, Some((&main, peaks)))
                    }));
                }
            };
            let fork = shared.map(|at| (at, &mut fork as Fork<'_, FastStepper<'a>>));
            let crossing = run_shared(
                self.sys,
                &mut stepper,
                self.method,
                obs,
                Share { fork, ..share() },
            );
            let single = match tail {
                Some(h) => h
                    .join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
                // Not continued: crossed from the start, after the viaduct's run.
                None => {
                    let crossing = crossing?;
                    let (single, continued) =
                        single_span(single_sys, nm, dt, method, statics, None)?;
                    return Ok(Crossed {
                        crossing,
                        single: Some(single),
                        single_continued: continued,
                    });
                }
            };
            let crossing = crossing?;
            let (single, continued) = single?;
            Ok(Crossed {
                crossing,
                single: Some(single),
                single_continued: continued,
            })
        })
    }
}

/// The single span's crossing at `dt`: continued from `from`, the viaduct's stepper after its
/// last shared step and the peaks so far, where the stepper accepts it; else from the start.
/// `statics` are the viaduct's static peaks where its span 1 is this span (simple spans), else
/// `None` and the run computes its own. Whether it was continued comes with it.
fn single_span(
    sys: &CoupledSystem,
    nm: Newmark,
    dt: f64,
    method: StaticMethod,
    statics: Option<&StaticPeaks<'_>>,
    from: Option<(&FastStepper<'_>, Peaks)>,
) -> Result<(Crossing, bool), CrossError> {
    let mut stepper = FastStepper::new(sys, nm, dt)?;
    let mut share = Share {
        statics,
        ..Share::default()
    };
    // `continue_from` refuses before it changes anything, so a refusal leaves a fresh stepper.
    if let Some((main, peaks)) = from
        && stepper.continue_from(main).is_ok()
    {
        share.from = Some(peaks);
    }
    let continued = share.from.is_some();
    let crossing = run_shared(sys, &mut stepper, method, &mut Unobserved, share)?;
    Ok((crossing, continued))
}

/// The last step after which no tyre has passed the end of span 1 (each vehicle's front tyre
/// position computed as the stepper computes it), if it is one of the run's steps. Only spans
/// that are simply supported share it: a continuous girder's span 2 moves as soon as span 1 is
/// loaded, so its crossing differs from the single span's from the first step; and only
/// traffic driving forward (a vehicle driving backward comes from the far end).
fn last_shared_step(sys: &CoupledSystem, dt: f64) -> Option<usize> {
    if !sys.viaduct.is_simple() {
        return None;
    }
    let end = sys.viaduct.supports[1];
    let steps = (sys.duration() / dt).ceil() as usize;
    let mut last = steps;
    for m in &sys.traffic.members {
        if m.motion.direction == Direction::Backward {
            return None;
        }
        let x = |n: usize| m.motion.front(n as f64 * dt) - m.front_offset;
        if x(0) > end {
            return None;
        }
        // The last n with x(n) <= end: positions never decrease, so bisect.
        let (mut lo, mut hi) = (0, steps + 1);
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if x(mid) <= end {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        last = last.min(lo);
    }
    (last >= 1 && last < steps).then_some(last)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bridge::profile::{IsoClass, RoughnessJoints};
    use crate::crossing::response::cross;

    /// `s` as its own pieces, crossed one after the other from the start: the viaduct at `dt`
    /// and its single span at `dt`, as `Scenario::run` crossed them before it shared work.
    fn direct(s: &Scenario, dt: f64) -> (Crossing, Crossing) {
        let s = Scenario {
            dt_s: Some(dt),
            ..s.clone()
        };
        let viaduct = cross(&s.system().unwrap(), &s.options(false)).unwrap();
        let single = s.single_span();
        let single = cross(&single.system().unwrap(), &single.options(false)).unwrap();
        (viaduct, single)
    }

    fn scenarios() -> Vec<Scenario> {
        let d = Scenario::default;
        vec![
            Scenario { spans: 3, ..d() },
            Scenario {
                vehicle: "sa5".into(),
                spans: 2,
                speed_kmh: 80.0,
                approach_m: 12.3,
                departure_m: 7.0,
                ..d()
            },
            Scenario {
                vehicle: "sa6".into(),
                span_lengths_m: Some(vec![20.0, 35.0, 25.0]),
                roughness: Some(IsoClass::B),
                seed: 3,
                ..d()
            },
            Scenario {
                vehicle: "sa6".into(),
                spans: 3,
                roughness: Some(IsoClass::C),
                roughness_joints: RoughnessJoints::Independent,
                hog_mm: Some(30.0),
                static_method: StaticMethod::Modal,
                ..d()
            },
            Scenario {
                vehicle: "quarter-car".into(),
                spans: 2,
                span_length_m: 12.0,
                speed_kmh: 130.0,
                dt_s: Some(7.0e-4),
                ..d()
            },
            Scenario {
                vehicle: "sa5".into(),
                spans: 3,
                speed_kmh: 90.0,
                roughness: Some(IsoClass::B),
                platoon: Some(super::super::Platoon {
                    vehicles: 2,
                    gap_m: 6.0,
                }),
                ..d()
            },
            // Separating tyres that leave the road on span 1 (the fork carries their flights
            // and contact indicators), two vehicles of traffic, one starting on the deck.
            Scenario {
                vehicle: "rigid-2".into(),
                spans: 2,
                speed_kmh: 120.0,
                roughness: Some(IsoClass::H),
                contact: crate::crossing::coupling::Contact::Separating,
                traffic: Some(vec![
                    super::super::TrafficVehicle {
                        vehicle: "rigid-2".into(),
                        start_m: 4.0,
                        speed_kmh: 110.0,
                        accel_ms2: 0.0,
                        direction: crate::crossing::traffic::Direction::Forward,
                        static_loads: None,
                    },
                    super::super::TrafficVehicle {
                        vehicle: "quarter-car".into(),
                        start_m: -15.0,
                        speed_kmh: 120.0,
                        accel_ms2: -1.0,
                        direction: crate::crossing::traffic::Direction::Forward,
                        static_loads: Some(kane_core::StaticLoads::Equilibrium),
                    },
                ]),
                ..d()
            },
        ]
    }

    #[test]
    fn the_single_span_continued_from_the_viaduct_is_the_single_span_bit_for_bit() {
        // The single span shares the viaduct's run until a tyre passes the end of span 1 and
        // continues alone from there; every number of both crossings must be those of the two
        // crossed separately from the start (compared as f64 with ==: bit for bit).
        for s in scenarios() {
            let (vehicle, _) = vehicle::resolve(&s.vehicle, s.static_loads).unwrap();
            let sys = s.couple(vehicle.clone()).unwrap();
            let single_sys = s.single_span().couple(vehicle).unwrap();
            let dt = s.dt_s.unwrap_or_else(|| default_dt(&sys));
            let method = s.static_method;
            let runs = Runs {
                sys: &sys,
                single: Some(&single_sys),
                nm: s.options(false).newmark,
                method,
                statics: StaticPeaks::new(&sys, method),
            };
            let got = runs.crossing(dt, &mut Unobserved, true).unwrap();
            let (viaduct, single) = direct(&s, dt);
            let label = format!("{} over {:?}", s.vehicle, s.lengths());
            assert!(got.single_continued, "{label}: not continued");
            assert_eq!(got.crossing.span_results, viaduct.span_results, "{label}");
            assert_eq!(got.crossing.tyres, viaduct.tyres, "{label}");
            let got_single = got.single.unwrap();
            assert_eq!(got_single.span_results, single.span_results, "{label}");
            assert_eq!(got_single.tyres, single.tyres, "{label}");
            assert_eq!(got_single.steps, single.steps, "{label}");
            if s.contact == crate::crossing::coupling::Contact::Separating {
                let flew = |c: &Crossing| c.tyres.iter().any(|t| t.time_in_air_s > Some(0.0));
                assert!(
                    flew(&single) && flew(&viaduct),
                    "{label}: no tyre left the road"
                );
            }
        }
    }

    #[test]
    fn a_run_gives_the_numbers_of_its_crossings_one_after_the_other() {
        // What `vbi run` prints: the step check against a crossing at twice the step (run
        // beside the observed one), the single-span DAF and the VAF, equal bit for bit to
        // the crossings made separately.
        for s in scenarios() {
            let run = s.run(false).unwrap();
            // With halvings (the Class C road), the compared run is the one at the step before.
            let dt = run.step_check.dt_s;
            let (viaduct, single) = direct(&s, dt);
            let (coarse, _) = direct(&s, run.step_check.compared_dt_s);
            let change = viaduct
                .span_results
                .iter()
                .zip(&coarse.span_results)
                .map(|(a, b)| (a.daf - b.daf).abs())
                .fold(0.0, f64::max);
            assert_eq!(run.step_check.max_daf_change, change);
            assert_eq!(run.single_span_daf, single.span_results[0].daf);
            assert_eq!(run.vaf, vaf(&viaduct, single.span_results[0].daf));
            assert_eq!(run.crossing.span_results, viaduct.span_results);
        }
    }

    #[test]
    fn a_continuous_girder_shares_no_step_with_its_single_span() {
        // Span 2 of a continuous girder moves as soon as span 1 is loaded, so the single span
        // is crossed from the start: its DAF must be that of the single span crossed alone.
        let s = Scenario {
            spans: 2,
            modes: 4,
            bridge: super::super::BridgeModel::Continuous,
            ..Scenario::default()
        };
        let sys = s.system().unwrap();
        assert_eq!(last_shared_step(&sys, 1.0e-3), None);
        let run = s.run(false).unwrap();
        let (viaduct, single) = direct(&s, run.step_check.dt_s);
        assert_eq!(run.single_span_daf, single.span_results[0].daf);
        assert_eq!(run.crossing.span_results, viaduct.span_results);
    }

    #[test]
    fn the_last_shared_step_is_the_last_before_the_front_tyre_passes_span_1() {
        // SA5 at 80 km/h on 28 m spans from an approach of 12.3 m at dt 1 ms: its front tyre
        // reaches x = 28 m after (12.3 + 28) / (80 / 3.6) s = 1.81350 s, so step 1813 is the
        // last with every tyre on the approach or span 1.
        let s = Scenario {
            vehicle: "sa5".into(),
            spans: 2,
            speed_kmh: 80.0,
            approach_m: 12.3,
            ..Scenario::default()
        };
        let sys = s.system().unwrap();
        assert_eq!(last_shared_step(&sys, 1.0e-3), Some(1813));
        // On the paper's case the front tyre is at 28 m exactly at t = 1.008 s in exact
        // arithmetic; the step is shared only if its computed position is not past the end.
        let sys = Scenario::default().system().unwrap();
        let n = last_shared_step(&sys, 1.0e-3).unwrap();
        let m = sys.traffic.members[0].motion;
        let x = |n: usize| m.start + m.speed * (n as f64 * 1.0e-3);
        assert!(
            x(n) <= 28.0 && x(n + 1) > 28.0,
            "{n}: {} {}",
            x(n),
            x(n + 1)
        );
        assert!((1007..=1008).contains(&n), "{n}");
    }
}
