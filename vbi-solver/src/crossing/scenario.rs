//! A crossing scenario as one serde (RON) document, with the embedded default of `vbi run`,
//! validation that names the offending field, and assembly of the coupled system.
//!
//! Units at this boundary follow the command line: speed in km/h, hog in mm; everything else SI.
//! The default is the paper's Sec. 5 case: B-double (Table 1 loads), 15 spans of 28 m,
//! 19929 kg/m, EI 6.6e10 N m^2, 10 modes, 100 km/h, hog L/400, smooth road.

use std::path::PathBuf;

use kane_core::StaticLoads;
use kane_core::digits::Sig;
use kane_core::numeric::LinearVehicle;
use serde::{Deserialize, Serialize};

use crate::bridge::profile::{
    Hog, IsoClass, ProfileError, RoadProfile, Roughness, RoughnessJoints, Table,
};
use crate::bridge::span::{Damping, Span};
use crate::bridge::viaduct::{Viaduct, ViaductError};
use crate::crossing::coupling::{CoupledSystem, CouplingError};
use crate::crossing::history::{History, Observer, Unobserved};
use crate::crossing::integrate::{
    FastStepper, IntegrationError, MAX_STEPS, Newmark, check_parameters, default_dt,
};
use crate::crossing::response::{
    CrossError, Crossing, CrossingOptions, StaticMethod, cross, run_observed, vaf,
};
use crate::ron_input::RonError;
use crate::vehicle::{self, VehicleError};
use crate::warning::Warning;

/// Default bridge damping ratio (all modes): 0.5 %. The paper does not state it; 0.5 % is the
/// best match to its Table 3 (`docs/validation.md`).
pub const DEFAULT_DAMPING_RATIO: f64 = 0.005;

/// Largest number of spans a scenario may have (a larger count is a typo, and would exhaust
/// memory before anything could report it).
pub const MAX_SPANS: usize = 1000;

/// Longest road a scenario may describe (approach, spans and departure), m. Roughness is
/// sampled every [`crate::bridge::profile::ROUGHNESS_DX_M`], so this also bounds its memory.
pub const MAX_ROAD_M: f64 = 100_000.0;

/// Span lengths a scenario may have, m: a simply-supported girder span of a road bridge is
/// some 10..60 m (the longest about 100 m); outside 1..300 m the value is a slip (mm for m, a
/// viaduct's length for a span's) and the beam model no road bridge.
pub const SPAN_LENGTH_M: (f64, f64) = (1.0, 300.0);

/// Deck mass per unit length, kg/m: road girder decks weigh some 5e3..5e4 kg/m; outside
/// 10..1e6 kg/m the value is a slip (t/m for kg/m).
pub const MASS_PER_LENGTH_KG_M: (f64, f64) = (10.0, 1.0e6);

/// Flexural rigidity of a span, N m^2: road girders have some 1e9..1e12; outside 1e6..1e14 the
/// value is a slip (kN m^2 or N mm^2 for N m^2).
pub const FLEXURAL_RIGIDITY_NM2: (f64, f64) = (1.0e6, 1.0e14);

/// Highest speed a scenario may have, km/h: above the fastest wheeled run (575 km/h), so that
/// moving-load resonance studies beyond truck speeds still run (the paper stops at 140 km/h);
/// faster is a slip, mostly a digit. The retained modes bound the speed further
/// ([`crate::crossing::integrate::max_resolved_speed`]).
pub const MAX_SPEED_KMH: f64 = 600.0;

/// Most modes per span: the 200th mode of a 28 m span is at 40 000 times the first frequency,
/// far beyond anything a vehicle excites, and the cost grows with the count.
pub const MAX_MODES: usize = 200;

/// A crossing scenario. Every field has the default of `vbi run`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// Built-in vehicle name or path of a vehicle `.ron` file.
    pub vehicle: String,
    /// Static wheel loads: `Some(Given)` (the model's axle loads, paper Table 1),
    /// `Some(Equilibrium)` (its static equilibrium), or `None` for the vehicle's own choice
    /// (the `static_loads` of its description). RON spells it `static_loads: Given`; `None` is
    /// written by leaving the field out.
    #[serde(with = "loads_field", skip_serializing_if = "Option::is_none")]
    pub static_loads: Option<StaticLoads>,
    /// Number of equal spans (ignored when `span_lengths_m` is given).
    pub spans: usize,
    /// Length of each span, m.
    pub span_length_m: f64,
    /// Individual span lengths, m, overriding `spans` and `span_length_m`.
    pub span_lengths_m: Option<Vec<f64>>,
    /// Mass per unit length, kg/m.
    pub mass_per_length_kg_m: f64,
    /// Flexural rigidity, N m^2.
    pub flexural_rigidity_nm2: f64,
    /// Modes per span.
    pub modes: usize,
    /// Damping ratio of every mode (ignored when `damping` is given).
    pub damping_ratio: f64,
    /// Full damping model (per-mode ratios or Rayleigh), overriding `damping_ratio`.
    pub damping: Option<Damping>,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Upward hog at midspan, mm; `None` = L/400 of each span.
    pub hog_mm: Option<f64>,
    /// Hog shape table `x_m,elevation_m` in span-local coordinates (CSV file), replacing the
    /// half sine on every span.
    pub hog_csv: Option<PathBuf>,
    /// ISO 8608 roughness class, `None` for a smooth road.
    pub roughness: Option<IsoClass>,
    /// Whether the roughness runs on across the supports (`Continuous`, one road along the
    /// whole viaduct) or is an independent realization per span, approach and departure
    /// (`Independent`, a step at every joint, as the paper's Sec. 5).
    pub roughness_joints: RoughnessJoints,
    /// Seed of the roughness realizations.
    pub seed: u64,
    /// Extra global profile `x_m,elevation_m` (CSV file) added to hog and roughness.
    pub profile_csv: Option<PathBuf>,
    /// Rigid approach before span 1, m.
    pub approach_m: f64,
    /// Rigid departure after the last span, m.
    pub departure_m: f64,
    /// Time step, s; `None` for the default rule (`integrate::default_dt`).
    pub dt_s: Option<f64>,
    /// Newmark `beta`.
    pub beta: f64,
    /// Newmark `gamma`.
    pub gamma: f64,
    /// Moment/deflection recovery for DAF.
    pub static_method: StaticMethod,
}

/// `static_loads` as files spell it: the bare choice (`Given`, `Equilibrium`) for `Some`, the
/// field left out for `None`, so files written before the field was optional read unchanged.
mod loads_field {
    use kane_core::StaticLoads;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &Option<StaticLoads>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(l) => l.serialize(s),
            None => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<StaticLoads>, D::Error> {
        StaticLoads::deserialize(d).map(Some)
    }
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            vehicle: "b-double".into(),
            static_loads: None,
            spans: 15,
            span_length_m: 28.0,
            span_lengths_m: None,
            mass_per_length_kg_m: 19929.0,
            flexural_rigidity_nm2: 6.6e10,
            modes: 10,
            damping_ratio: DEFAULT_DAMPING_RATIO,
            damping: None,
            speed_kmh: 100.0,
            hog_mm: None,
            hog_csv: None,
            roughness: None,
            roughness_joints: RoughnessJoints::Continuous,
            seed: 1,
            profile_csv: None,
            approach_m: 0.0,
            departure_m: 0.0,
            dt_s: None,
            beta: 0.25,
            gamma: 0.5,
            static_method: StaticMethod::Exact,
        }
    }
}

/// Why a scenario is unusable. Every message names the field.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// A field with a bad value.
    #[error("scenario field `{field}`: {reason}")]
    Field {
        /// Field name.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The RON text does not parse.
    #[error("scenario: {0}")]
    Parse(RonError),
    /// A file named by a field cannot be read.
    #[error("scenario field `{field}`")]
    Read {
        /// Field name.
        field: &'static str,
        /// The cause (names the file).
        #[source]
        source: crate::files::FileError,
    },
    /// A file named by a field is not an `x_m,elevation_m` table.
    #[error("scenario field `{field}`: `{path}` is not an `x_m,elevation_m` table")]
    Table {
        /// Field name.
        field: &'static str,
        /// The path.
        path: String,
        /// What is wrong with it.
        #[source]
        source: ProfileError,
    },
    /// The scenario's vehicle cannot be had.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// The viaduct is invalid.
    #[error(transparent)]
    Viaduct(#[from] ViaductError),
    /// The profile is invalid.
    #[error(transparent)]
    Profile(#[from] ProfileError),
    /// The coupling is invalid.
    #[error(transparent)]
    Coupling(#[from] CouplingError),
}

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
}

impl ScenarioRun {
    /// The result as `vbi run --json` prints it (docs/json.md): the scenario that ran, the
    /// step and its check, every span's results, the single-span DAF and VAF, the tyre force
    /// extremes and the warnings. Kept here so that every front end (the command line, the
    /// Python package) writes the same document.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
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
        })
    }
}

fn field(field: &'static str, reason: impl Into<String>) -> ScenarioError {
    ScenarioError::Field {
        field,
        reason: reason.into(),
    }
}

fn positive(name: &'static str, v: f64) -> Result<(), ScenarioError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(field(
            name,
            format!("must be positive and finite, got {}", Sig(v)),
        ))
    }
}

/// `v` is positive, finite and within `(lo, hi)` `unit`, the range of `what`, else an error
/// naming the field.
fn within(
    name: &'static str,
    v: f64,
    (lo, hi): (f64, f64),
    unit: &str,
    what: &str,
) -> Result<(), ScenarioError> {
    positive(name, v)?;
    if v < lo || v > hi {
        return Err(field(
            name,
            format!(
                "{} {unit} is outside {}..{} {unit}, {what}",
                Sig(v),
                Sig(lo),
                Sig(hi)
            ),
        ));
    }
    Ok(())
}

impl Scenario {
    /// Parse RON text (missing fields take the defaults).
    pub fn from_ron(text: &str) -> Result<Scenario, ScenarioError> {
        crate::ron_input::parse(text).map_err(ScenarioError::Parse)
    }

    /// Pretty RON text.
    pub fn to_ron(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
            .expect("a scenario always serializes")
    }

    /// The span lengths, m.
    pub fn lengths(&self) -> Vec<f64> {
        self.span_lengths_m
            .clone()
            .unwrap_or_else(|| vec![self.span_length_m; self.spans])
    }

    /// Check every field that does not need the vehicle: each is finite, of the right sign,
    /// and within the bounds of a road bridge ([`SPAN_LENGTH_M`], [`MAX_SPEED_KMH`] ...).
    pub fn validate(&self) -> Result<(), ScenarioError> {
        const SPANS: &str = "the range of simply-supported road bridge spans";
        if self.span_lengths_m.is_none() {
            if self.spans == 0 {
                return Err(field("spans", "must be at least 1"));
            }
            if self.spans > MAX_SPANS {
                return Err(field(
                    "spans",
                    format!("{} is more than {MAX_SPANS}", self.spans),
                ));
            }
            within(
                "span_length_m",
                self.span_length_m,
                SPAN_LENGTH_M,
                "m",
                SPANS,
            )?;
        } else {
            let l = self.lengths();
            if l.is_empty() {
                return Err(field("span_lengths_m", "must hold at least one span"));
            }
            if l.len() > MAX_SPANS {
                return Err(field(
                    "span_lengths_m",
                    format!("{} spans is more than {MAX_SPANS}", l.len()),
                ));
            }
            for v in l {
                within("span_lengths_m", v, SPAN_LENGTH_M, "m", SPANS)?;
            }
        }
        within(
            "mass_per_length_kg_m",
            self.mass_per_length_kg_m,
            MASS_PER_LENGTH_KG_M,
            "kg/m",
            "the range of road bridge decks",
        )?;
        within(
            "flexural_rigidity_nm2",
            self.flexural_rigidity_nm2,
            FLEXURAL_RIGIDITY_NM2,
            "N m^2",
            "the range of road bridge girders",
        )?;
        positive("speed_kmh", self.speed_kmh)?;
        if self.speed_kmh > MAX_SPEED_KMH {
            return Err(field(
                "speed_kmh",
                format!(
                    "{} km/h is faster than {} km/h, beyond any wheeled vehicle",
                    Sig(self.speed_kmh),
                    Sig(MAX_SPEED_KMH)
                ),
            ));
        }
        if self.modes == 0 {
            return Err(field("modes", "must be at least 1"));
        }
        if self.modes > MAX_MODES {
            return Err(field(
                "modes",
                format!("{} is more than {MAX_MODES}", self.modes),
            ));
        }
        if self.damping.is_none()
            && !(self.damping_ratio.is_finite() && (0.0..1.0).contains(&self.damping_ratio))
        {
            return Err(field(
                "damping_ratio",
                format!(
                    "must lie in [0, 1) (1 is critical damping: no vibration at all), got {}",
                    Sig(self.damping_ratio)
                ),
            ));
        }
        for (name, v) in [
            ("approach_m", self.approach_m),
            ("departure_m", self.departure_m),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(field(
                    name,
                    format!("must be zero or positive, got {}", Sig(v)),
                ));
            }
        }
        let road = self.lengths().iter().sum::<f64>() + self.approach_m + self.departure_m;
        if road > MAX_ROAD_M {
            let name = if self.approach_m > self.departure_m && self.approach_m > road / 2.0 {
                "approach_m"
            } else if self.departure_m > road / 2.0 {
                "departure_m"
            } else if self.span_lengths_m.is_some() {
                "span_lengths_m"
            } else {
                "span_length_m"
            };
            return Err(field(
                name,
                format!(
                    "the road would be {} m long, more than {} m",
                    Sig(road),
                    Sig(MAX_ROAD_M)
                ),
            ));
        }
        if let Some(h) = self.hog_mm {
            // A rise beyond L/100 is not a prestress hog any more; a downward "hog" of the same size
            // (sag) is allowed for studies.
            let lmin = self.lengths().into_iter().fold(f64::INFINITY, f64::min);
            if !h.is_finite() || h.abs() > lmin * 1000.0 / 100.0 {
                return Err(field(
                    "hog_mm",
                    format!(
                        "{} mm makes no sense for a {} m span (|hog| must be at most L/100 = {} mm)",
                        Sig(h),
                        Sig(lmin),
                        Sig(lmin * 10.0)
                    ),
                ));
            }
        }
        if let Some(dt) = self.dt_s {
            positive("dt_s", dt)?;
        }
        Ok(())
    }

    /// Speed, m/s.
    pub fn speed_ms(&self) -> f64 {
        self.speed_kmh / 3.6
    }

    /// The span descriptions.
    pub fn span_list(&self) -> Vec<Span> {
        let damping = self
            .damping
            .clone()
            .unwrap_or(Damping::Ratio(self.damping_ratio));
        self.lengths()
            .into_iter()
            .map(|l| Span {
                length_m: l,
                mass_per_length: self.mass_per_length_kg_m,
                flexural_rigidity: self.flexural_rigidity_nm2,
                modes: self.modes,
                damping: damping.clone(),
            })
            .collect()
    }

    /// The viaduct.
    pub fn viaduct(&self) -> Result<Viaduct, ScenarioError> {
        self.validate()?;
        Ok(Viaduct::new(
            &self.span_list(),
            self.approach_m,
            self.departure_m,
        )?)
    }

    fn read(name: &'static str, p: &std::path::Path) -> Result<Table, ScenarioError> {
        let text =
            crate::files::read_text(p, name, crate::files::MAX_TABLE_BYTES).map_err(|source| {
                ScenarioError::Read {
                    field: name,
                    source,
                }
            })?;
        Table::from_csv(&text).map_err(|source| ScenarioError::Table {
            field: name,
            path: p.display().to_string(),
            source,
        })
    }

    /// The road profile over `viaduct`.
    pub fn profile(&self, viaduct: &Viaduct) -> Result<RoadProfile, ScenarioError> {
        let hogs: Vec<Hog> = match &self.hog_csv {
            Some(p) => vec![Hog::Table(Scenario::read("hog_csv", p)?); viaduct.len()],
            None => viaduct
                .span_models
                .iter()
                .map(|s| Hog::Sine(self.hog_mm.map_or(s.length() / 400.0, |h| h / 1000.0)))
                .collect(),
        };
        let rough = self.roughness.map(|c| Roughness {
            joints: self.roughness_joints,
            ..Roughness::new(c, self.seed)
        });
        let mut p = RoadProfile::with_hogs(viaduct, &hogs, rough.as_ref())?;
        if let Some(path) = &self.profile_csv {
            p = p.with_extra(Scenario::read("profile_csv", path)?);
        }
        Ok(p)
    }

    /// The static loads this scenario runs with: its own [`Scenario::static_loads`] if given,
    /// else the choice of its vehicle's description.
    pub fn resolved_static_loads(&self) -> Result<StaticLoads, ScenarioError> {
        Ok(match self.static_loads {
            Some(l) => l,
            None => vehicle::description(&self.vehicle)?.static_loads,
        })
    }

    /// This scenario as it runs: with [`Scenario::static_loads`] resolved to `Some`, so that
    /// [`Scenario::to_ron`] records exactly what ran.
    pub fn resolved(&self) -> Result<Scenario, ScenarioError> {
        Ok(Scenario {
            static_loads: Some(self.resolved_static_loads()?),
            ..self.clone()
        })
    }

    /// The linear model of [`Scenario::vehicle`] with [`Scenario::static_loads`] (the
    /// vehicle's own choice when `None`), resolved by [`crate::vehicle::linear`].
    pub fn vehicle(&self) -> Result<LinearVehicle, ScenarioError> {
        Ok(vehicle::linear(&self.vehicle, self.static_loads)?)
    }

    /// The coupled system of this scenario: its own vehicle (name or file) with its own static
    /// loads ([`Scenario::vehicle`]) on its viaduct and profile.
    pub fn system(&self) -> Result<CoupledSystem, ScenarioError> {
        self.couple(self.vehicle()?)
    }

    /// The coupled system with a vehicle the caller built instead of [`Scenario::vehicle`].
    /// The scenario then records what runs: `vehicle` becomes the model's name and
    /// `static_loads` `None` (the loads the model carries).
    pub fn system_with(&mut self, vehicle: LinearVehicle) -> Result<CoupledSystem, ScenarioError> {
        self.vehicle = vehicle.name.clone();
        self.static_loads = None;
        self.couple(vehicle)
    }

    /// Couple `vehicle`, which the caller resolved from this scenario's own `vehicle` and
    /// `static_loads` (the studies resolve each vehicle once for many cases).
    pub(crate) fn couple(&self, vehicle: LinearVehicle) -> Result<CoupledSystem, ScenarioError> {
        let v = self.viaduct()?;
        let p = self.profile(&v)?;
        Ok(CoupledSystem::new(vehicle, v, p, self.speed_ms())?)
    }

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
    pub fn run_observed(&self, obs: &mut dyn Observer) -> Result<ScenarioRun, RunError> {
        let (vehicle, loads, mut warnings) =
            vehicle::resolve_with_warnings(&self.vehicle, self.static_loads)
                .map_err(ScenarioError::from)?;
        let scenario = Scenario {
            static_loads: Some(loads),
            ..self.clone()
        };
        let sys = scenario.couple(vehicle.clone())?;
        let opts = scenario.options(false);
        let nm = opts.newmark;
        let user_dt = scenario.dt_s;
        let mut dt = user_dt.unwrap_or_else(|| default_dt(&sys));
        check_parameters(&sys, &nm, dt)?;
        let at = |dt: f64, obs: &mut dyn Observer| -> Result<Crossing, RunError> {
            let mut stepper = FastStepper::new(&sys, nm, dt)?;
            Ok(run_observed(&sys, &mut stepper, opts.static_method, obs)?)
        };
        let change = |a: &Crossing, b: &Crossing| {
            a.span_results
                .iter()
                .zip(&b.span_results)
                .map(|(x, y)| (x.daf - y.daf).abs())
                .fold(0.0, f64::max)
        };
        // The compared run: twice the step (half the cost) where the parameters admit it.
        let (mut crossing, compared_dt, mut max_change) =
            if check_parameters(&sys, &nm, 2.0 * dt).is_ok() {
                let coarse = at(2.0 * dt, &mut ProgressOnly(obs))?;
                let fine = at(dt, obs)?;
                let c = change(&coarse, &fine);
                (fine, 2.0 * dt, c)
            } else {
                let fine = at(dt, obs)?;
                let finer = at(dt / 2.0, &mut ProgressOnly(obs))?;
                let c = change(&fine, &finer);
                (fine, dt / 2.0, c)
            };
        let mut compared_dt = compared_dt;
        let mut halvings = 0;
        while user_dt.is_none()
            && max_change > STEP_CHECK_TOLERANCE
            && halvings < MAX_STEP_HALVINGS
            && check_parameters(&sys, &nm, dt / 2.0).is_ok()
        {
            let finer = at(dt / 2.0, obs)?;
            max_change = change(&crossing, &finer);
            compared_dt = dt;
            dt /= 2.0;
            crossing = finer;
            halvings += 1;
        }
        let step_check = StepCheck {
            dt_s: dt,
            compared_dt_s: compared_dt,
            max_daf_change: max_change,
            tolerance: STEP_CHECK_TOLERANCE,
            halvings,
        };
        let single_span_daf = if scenario.lengths().len() == 1 {
            crossing.span_results[0].daf
        } else {
            let mut single = scenario.single_span();
            single.dt_s = Some(dt);
            cross(&single.couple(vehicle)?, &single.options(false))?.span_results[0].daf
        };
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
        for t in crossing.lifted_tyres() {
            warnings.push(Warning::new(
                format!("tyre `{}`", t.axle),
                format!(
                    "lifts off the road: its force falls to {} kN (static load {} kN). The linear \
                     model holds a tyre glued to the road, so the responses after that instant \
                     are not those of a real vehicle",
                    Sig(t.min_force_n / 1e3),
                    Sig(t.static_load_n / 1e3)
                ),
            ));
        }
        Ok(ScenarioRun {
            vaf: vaf(&crossing, single_span_daf),
            scenario,
            crossing,
            single_span_daf,
            step_check,
            warnings,
        })
    }

    /// The same scenario on one span (the first one): the "equivalent single span" of the VAF.
    pub fn single_span(&self) -> Scenario {
        let mut s = self.clone();
        s.span_lengths_m = Some(vec![self.lengths()[0]]);
        s
    }

    /// Integration and recovery options.
    pub fn options(&self, history: bool) -> CrossingOptions {
        CrossingOptions {
            dt: self.dt_s,
            newmark: Newmark {
                beta: self.beta,
                gamma: self.gamma,
            },
            static_method: self.static_method,
            history,
        }
    }
}

/// Forwards only the progress of a run to another observer: the compared run of the step
/// check counts in the progress but writes no history.
struct ProgressOnly<'a>(&'a mut dyn Observer);

impl Observer for ProgressOnly<'_> {
    fn progress(&mut self, step: usize, steps: usize) {
        self.0.progress(step, steps);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_round_trips_through_ron_and_partial_documents_take_defaults() {
        let s = Scenario::default();
        assert_eq!(Scenario::from_ron(&s.to_ron()).unwrap(), s);
        let p = Scenario::from_ron("(spans: 3, speed_kmh: 80.0, roughness: Some(B))").unwrap();
        assert_eq!(p.spans, 3);
        assert_eq!(p.roughness, Some(IsoClass::B));
        assert_eq!(p.span_length_m, 28.0);
    }

    #[test]
    fn bad_fields_are_named() {
        let cases: Vec<(Scenario, &str)> = vec![
            (
                Scenario {
                    spans: 0,
                    ..Default::default()
                },
                "spans",
            ),
            (
                Scenario {
                    span_length_m: -3.0,
                    ..Default::default()
                },
                "span_length_m",
            ),
            (
                Scenario {
                    mass_per_length_kg_m: 0.0,
                    ..Default::default()
                },
                "mass_per_length_kg_m",
            ),
            (
                Scenario {
                    flexural_rigidity_nm2: f64::NAN,
                    ..Default::default()
                },
                "flexural_rigidity_nm2",
            ),
            (
                Scenario {
                    speed_kmh: 0.0,
                    ..Default::default()
                },
                "speed_kmh",
            ),
            (
                Scenario {
                    hog_mm: Some(5000.0),
                    ..Default::default()
                },
                "hog_mm",
            ),
            (
                Scenario {
                    damping_ratio: 1.5,
                    ..Default::default()
                },
                "damping_ratio",
            ),
            (
                Scenario {
                    modes: 0,
                    ..Default::default()
                },
                "modes",
            ),
        ];
        for (s, name) in cases {
            let e = s.validate().unwrap_err().to_string();
            assert!(e.contains(&format!("`{name}`")), "{e}");
        }
        let e = Scenario::from_ron("(spanz: 3)").unwrap_err().to_string();
        assert!(e.contains("spanz"), "{e}");
    }

    #[test]
    fn absurd_but_finite_fields_are_refused_with_their_bounds() {
        let cases: Vec<(Scenario, &str)> = vec![
            (
                Scenario {
                    span_length_m: 1e-9,
                    ..Default::default()
                },
                "scenario field `span_length_m`: 1e-09 m is outside 1..300 m",
            ),
            (
                Scenario {
                    span_lengths_m: Some(vec![28.0, 1e9]),
                    ..Default::default()
                },
                "scenario field `span_lengths_m`: 1e+09 m is outside 1..300 m",
            ),
            (
                Scenario {
                    mass_per_length_kg_m: 19.929,
                    flexural_rigidity_nm2: 6.6e10,
                    ..Default::default()
                },
                "",
            ),
            (
                Scenario {
                    mass_per_length_kg_m: 1.9929,
                    ..Default::default()
                },
                "scenario field `mass_per_length_kg_m`: 1.993 kg/m is outside 10..1e+06 kg/m",
            ),
            (
                Scenario {
                    flexural_rigidity_nm2: 6.6e19,
                    ..Default::default()
                },
                "scenario field `flexural_rigidity_nm2`: 6.6e+19 N m^2 is outside 1e+06..1e+14 N m^2",
            ),
            (
                Scenario {
                    speed_kmh: 1e4,
                    ..Default::default()
                },
                "scenario field `speed_kmh`: 10000 km/h is faster than 600 km/h",
            ),
            (
                Scenario {
                    modes: 1_000_000_000,
                    ..Default::default()
                },
                "scenario field `modes`: 1000000000 is more than 200",
            ),
            (
                Scenario {
                    damping_ratio: 1.0,
                    ..Default::default()
                },
                "scenario field `damping_ratio`: must lie in [0, 1)",
            ),
            (
                Scenario {
                    approach_m: 1e9,
                    ..Default::default()
                },
                "scenario field `approach_m`: the road would be 1e+09 m long, more than 100000 m",
            ),
            (
                Scenario {
                    flexural_rigidity_nm2: -5e-300,
                    ..Default::default()
                },
                "scenario field `flexural_rigidity_nm2`: must be positive and finite, got -5e-300",
            ),
        ];
        for (s, want) in cases {
            match s.validate() {
                Ok(()) => assert!(want.is_empty(), "accepted, expected {want}"),
                Err(e) => {
                    let e = e.to_string();
                    assert!(!want.is_empty() && e.starts_with(want), "{e}");
                }
            }
        }
    }
}
