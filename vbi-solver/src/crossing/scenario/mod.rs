//! A crossing scenario as one serde (RON) document, with the embedded default of `vbi run`,
//! and assembly of the coupled system; its validation, which names the offending field, is
//! [`validate`](Scenario::validate) (`validate.rs`), and its run as `vbi run` runs it, with the
//! time-step check, is [`run`](Scenario::run) (`run.rs`).
//!
//! Units at this boundary follow the command line: speed in km/h, hog in mm; everything else SI.
//! The default is the paper's Sec. 5 case: B-double (Table 1 loads), 15 spans of 28 m,
//! 19929 kg/m, EI 6.6e10 N m^2, 10 modes, 100 km/h, hog L/400, smooth road.

use std::path::PathBuf;

use kane_core::StaticLoads;
use kane_core::numeric::LinearVehicle;
use serde::{Deserialize, Serialize};

use crate::bridge::modal_file::{MAX_MODAL_FILE_BYTES, ModalFile, ModalFileError};
use crate::bridge::profile::{
    Hog, IsoClass, ProfileError, RoadProfile, Roughness, RoughnessJoints, RoughnessTracks, Table,
};
use crate::bridge::span::{Damping, Span, Torsion};
use crate::bridge::viaduct::{Viaduct, ViaductError, elements_per_span};
use crate::crossing::coupling::{Contact, CoupledSystem, CouplingError};
use crate::crossing::integrate::Newmark;
use crate::crossing::response::{CrossingOptions, StaticMethod};
use crate::crossing::torsion::DeckGirders;
use crate::crossing::traffic::{Direction, Motion};
use crate::ron_input::RonError;
use crate::vehicle::{self, VehicleError};

mod run;
mod validate;

pub use run::{
    MAX_STEP_HALVINGS, RUN_SCHEMA, RunError, STEP_CHECK_TOLERANCE, ScenarioRun, StepCheck,
    UNLOADED_DAF,
};
pub use validate::{
    FLEXURAL_RIGIDITY_NM2, GIRDER_COUNT, GIRDER_SPACING_M, LANE_OFFSET_M, MASS_PER_LENGTH_KG_M,
    MAX_ACCEL_MS2, MAX_GAP_M, MAX_GIRDER_DOFS, MAX_MODES, MAX_ROAD_M, MAX_SPANS, MAX_SPEED_KMH,
    MAX_TRAFFIC, POLAR_INERTIA_KG_M, SPAN_LENGTH_M, TORSIONAL_RIGIDITY_NM2,
};

/// Default bridge damping ratio (all modes): 0.5 %. The paper does not state it; 0.5 % is the
/// best match to its Table 3 (`docs/validation.md`).
pub const DEFAULT_DAMPING_RATIO: f64 = 0.005;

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
    /// Mass per unit length, kg/m (every span, unless `span_properties` is given).
    pub mass_per_length_kg_m: f64,
    /// Flexural rigidity, N m^2 (every span, unless `span_properties` is given).
    pub flexural_rigidity_nm2: f64,
    /// Per span `(mass_per_length_kg_m, flexural_rigidity_nm2, damping_ratio)`, one entry per
    /// span in driving order, replacing the single values (and `damping_ratio`) on each.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub span_properties: Option<Vec<(f64, f64, f64)>>,
    /// St Venant torsional rigidity `GJ` of every span, N m^2: with `polar_inertia_kg_m`, the
    /// spans twist (torsional modes beside the bending ones; simple spans only). `None`: no
    /// torsion, every wheel loads the one girder line.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torsional_rigidity_nm2: Option<f64>,
    /// Polar mass moment of inertia per unit length `I_p` of every span, kg m (kg m^2 per m);
    /// given with `torsional_rigidity_nm2`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub polar_inertia_kg_m: Option<f64>,
    /// The deck's main girders, for the edge-girder moments of the run (Courbon's rule,
    /// `crossing::torsion`); `None`: not reported.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub deck_girders: Option<DeckGirders>,
    /// The bridge model: discontinuous simple spans (the default), one girder continuous over
    /// every support, or modes read from a file.
    #[serde(skip_serializing_if = "BridgeModel::is_simple")]
    pub bridge: BridgeModel,
    /// Modes per span.
    pub modes: usize,
    /// Damping ratio of every mode (ignored when `damping` is given).
    pub damping_ratio: f64,
    /// Full damping model (per-mode ratios or Rayleigh), overriding `damping_ratio`.
    pub damping: Option<Damping>,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Lateral position of the vehicle's centre line from the deck's centre line, m, positive
    /// to the left (of the driving direction): each wheel at `lane_offset_m + lateral_m`.
    #[serde(skip_serializing_if = "is_zero")]
    pub lane_offset_m: f64,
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
    /// How the right wheel track's roughness relates to the left's: the same road (default),
    /// an independent realization, or a constant coherence.
    #[serde(skip_serializing_if = "is_same_road")]
    pub roughness_tracks: RoughnessTracks,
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
    /// Sections, m from the first support, where the run also reports the extreme moments
    /// (sagging and hogging), shears, deflections and accelerations with their static
    /// counterparts and DAF, and every support's reaction (`crate::crossing::sections`, also
    /// as history columns); `None` for the midspans alone.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sections_m: Option<Vec<f64>>,
    /// Several vehicles, each with its own start, speed, acceleration and direction, instead
    /// of the one `vehicle` at `speed_kmh` (which are then not used).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub traffic: Option<Vec<TrafficVehicle>>,
    /// A platoon of copies of `vehicle` at `speed_kmh` (exclusive with `traffic`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub platoon: Option<Platoon>,
    /// How the tyres touch the road: `Linear` (glued springs and dampers, the paper's) or
    /// `Separating` (a tyre that would carry tension leaves the road and lands again).
    #[serde(skip_serializing_if = "is_linear_contact")]
    pub contact: Contact,
}

/// One vehicle of a scenario's `traffic`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrafficVehicle {
    /// Built-in vehicle name or path of a vehicle `.ron` file.
    pub vehicle: String,
    /// Position of the front axle at `t = 0` along the bridge axis, m from the first support
    /// (negative on the approach, beyond the bridge's length on the far side).
    pub start_m: f64,
    /// Speed at `t = 0`, km/h.
    pub speed_kmh: f64,
    /// Constant acceleration, m/s^2 (negative brakes; a vehicle that stops stays stopped).
    #[serde(default)]
    pub accel_ms2: f64,
    /// `Forward` (from the first support toward the last) or `Backward`.
    #[serde(default)]
    pub direction: Direction,
    /// Its static wheel loads (`Given`, `Equilibrium`); left out, the scenario's
    /// `static_loads`, else the vehicle's own choice.
    #[serde(default, with = "loads_field", skip_serializing_if = "Option::is_none")]
    pub static_loads: Option<StaticLoads>,
}

/// `vehicles` copies of the scenario's vehicle at its speed, one behind the other: the lead's
/// front axle at the start of the approach, each next one's `gap_m` behind the rear axle of
/// the one before.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Platoon {
    /// Number of vehicles.
    pub vehicles: usize,
    /// Clear distance from the rear axle of one vehicle to the front axle of the next, m.
    pub gap_m: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn is_linear_contact(c: &Contact) -> bool {
    *c == Contact::Linear
}

fn is_same_road(t: &RoughnessTracks) -> bool {
    *t == RoughnessTracks::Same
}

/// The structural model of the bridge.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum BridgeModel {
    /// Discontinuous simply-supported spans, each free to rotate at both ends (the paper).
    #[default]
    Simple,
    /// One Euler-Bernoulli girder continuous over all supports, pinned at each; its modes
    /// from finite elements (`modes` per span, [`crate::bridge::viaduct::elements_per_span`]).
    Continuous,
    /// Modes read from a CSV file exported from another model (docs/modal-files.md).
    Modal {
        /// The file.
        file: PathBuf,
    },
}

impl BridgeModel {
    /// Whether this is the default (simple spans).
    pub fn is_simple(&self) -> bool {
        *self == BridgeModel::Simple
    }
}

impl std::str::FromStr for BridgeModel {
    type Err = kane_core::parse::ParseChoiceError;

    /// `simple` or `continuous`, in any case (the RON words); a modal file is named in a
    /// scenario or study file, as `Modal(file: "modes.csv")`.
    fn from_str(s: &str) -> Result<BridgeModel, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "simple" => Ok(BridgeModel::Simple),
            "continuous" => Ok(BridgeModel::Continuous),
            _ => Err(kane_core::parse::ParseChoiceError {
                given: s.to_string(),
                expected: "`simple` or `continuous` (a scenario or study file names a modal \
                           file as `Modal(file: \"modes.csv\")`)",
            }),
        }
    }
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
            span_properties: None,
            torsional_rigidity_nm2: None,
            polar_inertia_kg_m: None,
            deck_girders: None,
            bridge: BridgeModel::Simple,
            modes: 10,
            damping_ratio: DEFAULT_DAMPING_RATIO,
            damping: None,
            speed_kmh: 100.0,
            lane_offset_m: 0.0,
            hog_mm: None,
            hog_csv: None,
            roughness: None,
            roughness_joints: RoughnessJoints::Continuous,
            roughness_tracks: RoughnessTracks::Same,
            seed: 1,
            profile_csv: None,
            approach_m: 0.0,
            departure_m: 0.0,
            dt_s: None,
            beta: 0.25,
            gamma: 0.5,
            static_method: StaticMethod::Exact,
            sections_m: None,
            traffic: None,
            platoon: None,
            contact: Contact::Linear,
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
    /// The modal file of `bridge: Modal(file: ...)` is unusable.
    #[error("scenario field `bridge`: modal file `{path}`")]
    ModalFile {
        /// The file.
        path: String,
        /// What is wrong (with its line and column).
        #[source]
        source: ModalFileError,
    },
    /// The profile is invalid.
    #[error(transparent)]
    Profile(#[from] ProfileError),
    /// The coupling is invalid.
    #[error(transparent)]
    Coupling(#[from] CouplingError),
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

    /// Speed, m/s.
    pub fn speed_ms(&self) -> f64 {
        self.speed_kmh / 3.6
    }

    /// The span descriptions: the single values, or each span's own `span_properties`.
    pub fn span_list(&self) -> Vec<Span> {
        let damping = self
            .damping
            .clone()
            .unwrap_or(Damping::Ratio(self.damping_ratio));
        self.lengths()
            .into_iter()
            .enumerate()
            .map(
                |(k, l)| match self.span_properties.as_ref().and_then(|p| p.get(k)) {
                    Some(&(mu, ei, zeta)) => Span {
                        length_m: l,
                        mass_per_length: mu,
                        flexural_rigidity: ei,
                        modes: self.modes,
                        damping: Damping::Ratio(zeta),
                    },
                    None => Span {
                        length_m: l,
                        mass_per_length: self.mass_per_length_kg_m,
                        flexural_rigidity: self.flexural_rigidity_nm2,
                        modes: self.modes,
                        damping: damping.clone(),
                    },
                },
            )
            .collect()
    }

    /// The torsional properties of the spans, when the scenario gives them.
    pub fn torsion(&self) -> Option<Torsion> {
        Some(Torsion {
            rigidity: self.torsional_rigidity_nm2?,
            polar_inertia: self.polar_inertia_kg_m?,
        })
    }

    /// The viaduct of the scenario's bridge model, twisting when it has torsion data.
    pub fn viaduct(&self) -> Result<Viaduct, ScenarioError> {
        let mut v = self.bending_viaduct()?;
        v.deck_girders = self.deck_girders;
        Ok(match self.torsion() {
            Some(t) => v.with_torsion(t)?,
            None => v,
        })
    }

    fn bending_viaduct(&self) -> Result<Viaduct, ScenarioError> {
        self.validate()?;
        let spans = self.span_list();
        let (a, d) = (self.approach_m, self.departure_m);
        Ok(match &self.bridge {
            BridgeModel::Simple => Viaduct::new(&spans, a, d)?,
            BridgeModel::Continuous => {
                Viaduct::continuous(&spans, elements_per_span(self.modes), a, d)?
            }
            BridgeModel::Modal { file } => {
                let text = crate::files::read_text(file, "bridge", MAX_MODAL_FILE_BYTES).map_err(
                    |source| ScenarioError::Read {
                        field: "bridge",
                        source,
                    },
                )?;
                let m = ModalFile::parse(&text).map_err(|source| ScenarioError::ModalFile {
                    path: file.display().to_string(),
                    source,
                })?;
                m.viaduct(&spans, a, d)
                    .map_err(|source| ScenarioError::ModalFile {
                        path: file.display().to_string(),
                        source,
                    })?
            }
        })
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
                .spans
                .iter()
                .map(|s| Hog::Sine(self.hog_mm.map_or(s.length_m / 400.0, |h| h / 1000.0)))
                .collect(),
        };
        let rough = self.roughness.map(|c| Roughness {
            joints: self.roughness_joints,
            tracks: self.roughness_tracks,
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

    /// This scenario as it runs: with [`Scenario::static_loads`] resolved to `Some` (and
    /// each traffic vehicle's), so that [`Scenario::to_ron`] records exactly what ran.
    pub fn resolved(&self) -> Result<Scenario, ScenarioError> {
        let mut s = Scenario {
            static_loads: Some(self.resolved_static_loads()?),
            ..self.clone()
        };
        if let Some(list) = &mut s.traffic {
            for t in list {
                t.static_loads = Some(match t.static_loads.or(self.static_loads) {
                    Some(l) => l,
                    None => vehicle::description(&t.vehicle)?.static_loads,
                });
            }
        }
        Ok(s)
    }

    /// Whether more than the one `vehicle` at `speed_kmh` runs (`traffic` or `platoon`).
    pub fn has_traffic(&self) -> bool {
        self.traffic.is_some() || self.platoon.is_some()
    }

    /// Number of vehicles that run.
    pub fn traffic_count(&self) -> usize {
        match (&self.traffic, self.platoon) {
            (Some(list), _) => list.len(),
            (None, Some(p)) => p.vehicles,
            (None, None) => 1,
        }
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
    /// `static_loads` (the studies resolve each vehicle once for many cases): alone, or the
    /// copies of a `platoon`; the vehicles of a `traffic` list are resolved here.
    pub(crate) fn couple(&self, vehicle: LinearVehicle) -> Result<CoupledSystem, ScenarioError> {
        if !self.has_traffic() {
            let v = self.viaduct()?;
            let p = self.profile(&v)?;
            return Ok(CoupledSystem::new(vehicle, v, p, self.speed_ms())?
                .with_lane_offset(self.lane_offset_m)?
                .with_contact(self.contact));
        }
        let members = self.traffic_members(vehicle)?;
        // The approach and the departure extend to every vehicle's start.
        let length: f64 = self.lengths().iter().sum();
        let (mut approach, mut departure) = (self.approach_m, self.departure_m);
        for (_, m) in &members {
            match m.direction {
                Direction::Forward => approach = approach.max(-m.start),
                Direction::Backward => departure = departure.max(m.start - length),
            }
        }
        let road = Scenario {
            approach_m: approach,
            departure_m: departure,
            ..self.clone()
        };
        let v = road.viaduct()?;
        let p = road.profile(&v)?;
        Ok(
            CoupledSystem::with_traffic(members, v, p, self.departure_m)?
                .with_lane_offset(self.lane_offset_m)?
                .with_contact(self.contact),
        )
    }

    /// The vehicles of `traffic` (each resolved with its own static loads, else the
    /// scenario's, else its own choice), or the copies of `vehicle` of a `platoon`, with their
    /// motions.
    fn traffic_members(
        &self,
        vehicle: LinearVehicle,
    ) -> Result<Vec<(LinearVehicle, Motion)>, ScenarioError> {
        if let Some(p) = self.platoon {
            let length = vehicle.tyres.iter().map(|c| c.offset_m).fold(0.0, f64::max);
            let speed = self.speed_ms();
            return Ok((0..p.vehicles)
                .map(|k| {
                    let start = -self.approach_m - k as f64 * (length + p.gap_m);
                    (vehicle.clone(), Motion::constant(start, speed))
                })
                .collect());
        }
        let list = self.traffic.as_deref().unwrap_or_default();
        let mut resolved: Vec<((String, Option<StaticLoads>), LinearVehicle)> = Vec::new();
        let mut out = Vec::with_capacity(list.len());
        for t in list {
            let key = (t.vehicle.clone(), t.static_loads.or(self.static_loads));
            let v = match resolved.iter().find(|(k, _)| *k == key) {
                Some((_, v)) => v.clone(),
                None => {
                    let v = vehicle::linear(&key.0, key.1)?;
                    resolved.push((key, v.clone()));
                    v
                }
            };
            out.push((
                v,
                Motion {
                    start: t.start_m,
                    speed: t.speed_kmh / 3.6,
                    accel: t.accel_ms2,
                    direction: t.direction,
                },
            ));
        }
        Ok(out)
    }

    /// The same scenario on one span (the first one): the "equivalent single span" of the VAF.
    ///
    /// A simply-supported span with the first span's length and properties, whatever the
    /// bridge model (one span of a continuous girder is the same beam).
    pub fn single_span(&self) -> Scenario {
        let mut s = self.clone();
        s.span_lengths_m = Some(vec![self.lengths()[0]]);
        s.span_properties = self.span_properties.as_ref().map(|p| p[..1].to_vec());
        s.bridge = BridgeModel::Simple;
        // Its DAF is of the midspan; the sections are the viaduct's.
        s.sections_m = None;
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
