//! Validation of a scenario: every field within the bounds of a road bridge and a road
//! vehicle, refused with the field named and the bound it passes (four significant digits).

use kane_core::digits::Sig;

use super::{BridgeModel, Scenario, ScenarioError};
use crate::bridge::viaduct::elements_per_span;
use crate::crossing::traffic::Direction;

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

/// Most unknowns of a continuous girder's finite-element model: its modes come from a dense
/// eigensolver whose cost grows with the cube of the count (the paper's 15 spans of 10 modes,
/// 1186 unknowns, take 0.5 s with the static lines, bench `continuous_girder_15_spans_modes`;
/// 2000 about 2.5 s), so more is a typo in `spans` or `modes`, or a job for a modal file.
pub const MAX_GIRDER_DOFS: usize = 2000;

/// Torsional rigidity of a span, N m^2: road decks have some 1e9..1e12 (a box girder the
/// most); outside 1e6..1e14 the value is a slip, as for the flexural rigidity.
pub const TORSIONAL_RIGIDITY_NM2: (f64, f64) = (1.0e6, 1.0e14);

/// Polar mass moment of inertia per unit length of a deck, kg m: its mass per length times
/// the square of its radius of gyration about the centre line, some 1e4..1e6 for road decks
/// (2e4 kg/m over a 10 m wide deck: 1.7e5); outside 1..1e8 the value is a slip.
pub const POLAR_INERTIA_KG_M: (f64, f64) = (1.0, 1.0e8);

/// Largest lateral offset of a lane from the deck's centre line, m: a road deck carries at
/// most some ten lanes (40 m); beyond 50 m the value is a slip.
pub const LANE_OFFSET_M: f64 = 50.0;

/// Main girders of a deck for the edge-girder rule: at least two (an edge each side), at most
/// 50 (a wider deck is a grillage, not Courbon's beam).
pub const GIRDER_COUNT: (usize, usize) = (2, 50);

/// Spacing of the main girders, m: some 1..4 m for road decks; outside 0.1..20 m a slip.
pub const GIRDER_SPACING_M: (f64, f64) = (0.1, 20.0);

/// Most sections a scenario may ask for: each costs about as much per step as a midspan, so
/// 100 (every 4 m of 15 spans of 28 m) keeps the sections' run within a few times the
/// midspans'; more is a typo or a job for a history.
pub const MAX_SECTIONS: usize = 100;

/// Most vehicles a scenario's `traffic` or `platoon` may hold: a 300 m span holds some 15 trucks
/// per lane; a thousand is a slip (and their composite matrices would fill memory).
pub const MAX_TRAFFIC: usize = 100;

/// Largest acceleration or deceleration of a traffic vehicle, m/s^2: an emergency stop on dry
/// asphalt is about 9 m/s^2, a truck's full throttle below 2; more is a slip (km/h/s).
pub const MAX_ACCEL_MS2: f64 = 10.0;

/// Largest gap of a platoon, m: trucks a kilometre apart are not a platoon.
pub const MAX_GAP_M: f64 = 1000.0;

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
        if let Some(xs) = &self.sections_m {
            let length: f64 = self.lengths().iter().sum();
            if xs.is_empty() {
                return Err(field(
                    "sections_m",
                    "must hold at least one section (leave it out for the midspans alone)",
                ));
            }
            if xs.len() > MAX_SECTIONS {
                return Err(field(
                    "sections_m",
                    format!("{} sections is more than {MAX_SECTIONS}", xs.len()),
                ));
            }
            for (i, &x) in xs.iter().enumerate() {
                // Each section names its history columns (`M_x{x}_nm`, ...).
                if xs[..i].contains(&x) {
                    return Err(field(
                        "sections_m",
                        format!("section {x} m is listed twice"),
                    ));
                }
                if !(x.is_finite() && (0.0..=length).contains(&x)) {
                    return Err(field(
                        "sections_m",
                        format!(
                            // Unrounded: 28.0000001 on a 28 m bridge must not read "28".
                            "section {x} m is not on the bridge (0 to {length} m from the first \
                             support)"
                        ),
                    ));
                }
            }
        }
        self.validate_traffic()?;
        let length: f64 = self.lengths().iter().sum();
        let (mut approach, mut departure) = (self.approach_m, self.departure_m);
        for t in self.traffic.iter().flatten() {
            match t.direction {
                Direction::Forward => approach = approach.max(-t.start_m),
                Direction::Backward => departure = departure.max(t.start_m - length),
            }
        }
        if let Some(p) = self.platoon {
            approach += (p.vehicles.saturating_sub(1)) as f64 * p.gap_m;
        }
        let road = length + approach + departure;
        let own = length + self.approach_m + self.departure_m;
        if road > MAX_ROAD_M && own <= MAX_ROAD_M {
            // The vehicles' starts make the road long: name what placed them.
            let name = if self.platoon.is_some() {
                "platoon"
            } else {
                "traffic"
            };
            return Err(field(
                name,
                format!(
                    "the vehicles' starts make the road {} m long, more than {} m",
                    Sig(road),
                    Sig(MAX_ROAD_M)
                ),
            ));
        }
        let road = own;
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
        self.validate_bridge()?;
        self.validate_torsion()
    }

    /// The lane, the torsion data (both or neither, simple spans only), the deck's girders
    /// and the two wheel tracks' roughness.
    fn validate_torsion(&self) -> Result<(), ScenarioError> {
        if !self.lane_offset_m.is_finite() || self.lane_offset_m.abs() > LANE_OFFSET_M {
            return Err(field(
                "lane_offset_m",
                format!(
                    "{} m from the deck's centre line is more than {} m, wider than any road deck",
                    Sig(self.lane_offset_m),
                    Sig(LANE_OFFSET_M)
                ),
            ));
        }
        match (self.torsional_rigidity_nm2, self.polar_inertia_kg_m) {
            (Some(gj), Some(ip)) => {
                within(
                    "torsional_rigidity_nm2",
                    gj,
                    TORSIONAL_RIGIDITY_NM2,
                    "N m^2",
                    "the range of road bridge decks",
                )?;
                within(
                    "polar_inertia_kg_m",
                    ip,
                    POLAR_INERTIA_KG_M,
                    "kg m",
                    "the range of road bridge decks",
                )?;
                if self.bridge != BridgeModel::Simple {
                    return Err(field(
                        "torsional_rigidity_nm2",
                        "torsion is for simply-supported spans (`bridge: Simple`); a modal file \
                         gives a deck's twist by its wheel tracks (docs/modal-files.md)",
                    ));
                }
            }
            (Some(_), None) => {
                return Err(field(
                    "polar_inertia_kg_m",
                    "must be given with `torsional_rigidity_nm2`: a span twists with both",
                ));
            }
            (None, Some(_)) => {
                return Err(field(
                    "torsional_rigidity_nm2",
                    "must be given with `polar_inertia_kg_m`: a span twists with both",
                ));
            }
            (None, None) => {}
        }
        if let Some(g) = &self.deck_girders {
            let (lo, hi) = GIRDER_COUNT;
            if !(lo..=hi).contains(&g.count) {
                return Err(field(
                    "deck_girders",
                    format!("`count` {} must lie in {lo}..{hi}", g.count),
                ));
            }
            within(
                "deck_girders",
                g.spacing_m,
                GIRDER_SPACING_M,
                "m",
                "the range of girder spacings (`spacing_m`)",
            )?;
            if self.bridge != BridgeModel::Simple {
                return Err(field(
                    "deck_girders",
                    "the edge-girder rule is for simply-supported spans (`bridge: Simple`)",
                ));
            }
        }
        if let crate::bridge::profile::RoughnessTracks::Correlated { coherence } =
            self.roughness_tracks
            && !(coherence.is_finite() && (0.0..=1.0).contains(&coherence))
        {
            return Err(field(
                "roughness_tracks",
                format!("coherence {} must lie in [0, 1]", Sig(coherence)),
            ));
        }
        Ok(())
    }

    /// `traffic` (each vehicle's start, speed and acceleration finite and within the bounds of
    /// road traffic) or `platoon`, not both.
    fn validate_traffic(&self) -> Result<(), ScenarioError> {
        if let Some(p) = self.platoon {
            if self.traffic.is_some() {
                return Err(field(
                    "platoon",
                    "copies the scenario's `vehicle`, so `traffic` cannot be given too: list the \
                     platoon's vehicles in `traffic`, or drop it",
                ));
            }
            if p.vehicles == 0 || p.vehicles > MAX_TRAFFIC {
                return Err(field(
                    "platoon",
                    format!("`vehicles` = {} must lie in 1..{MAX_TRAFFIC}", p.vehicles),
                ));
            }
            if !(p.gap_m.is_finite() && (0.0..=MAX_GAP_M).contains(&p.gap_m)) {
                return Err(field(
                    "platoon",
                    format!(
                        "`gap_m` = {} m must lie in 0..{} m",
                        Sig(p.gap_m),
                        Sig(MAX_GAP_M)
                    ),
                ));
            }
        }
        let Some(list) = &self.traffic else {
            return Ok(());
        };
        if list.is_empty() || list.len() > MAX_TRAFFIC {
            return Err(field(
                "traffic",
                format!("holds {} vehicles: give 1..{MAX_TRAFFIC}", list.len()),
            ));
        }
        for (k, t) in list.iter().enumerate() {
            let bad = |name: &str, reason: String| {
                field(
                    "traffic",
                    format!("vehicle {}: field `{name}`: {reason}", k + 1),
                )
            };
            if t.vehicle.trim().is_empty() {
                return Err(bad("vehicle", "is empty".into()));
            }
            if !(t.start_m.is_finite() && t.start_m.abs() <= MAX_ROAD_M) {
                return Err(bad(
                    "start_m",
                    format!(
                        "{} m is outside -{m}..{m} m",
                        Sig(t.start_m),
                        m = Sig(MAX_ROAD_M)
                    ),
                ));
            }
            if !(t.speed_kmh.is_finite() && (0.0..=MAX_SPEED_KMH).contains(&t.speed_kmh)) {
                return Err(bad(
                    "speed_kmh",
                    format!(
                        "{} km/h is outside 0..{} km/h",
                        Sig(t.speed_kmh),
                        Sig(MAX_SPEED_KMH)
                    ),
                ));
            }
            if !(t.accel_ms2.is_finite() && t.accel_ms2.abs() <= MAX_ACCEL_MS2) {
                return Err(bad(
                    "accel_ms2",
                    format!(
                        "{} m/s^2 is outside -{a}..{a} m/s^2, beyond the braking and traction \
                         of road vehicles",
                        Sig(t.accel_ms2),
                        a = Sig(MAX_ACCEL_MS2)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// `span_properties` (one entry per span, each within the bounds of the single values)
    /// and the size of a continuous girder's model.
    fn validate_bridge(&self) -> Result<(), ScenarioError> {
        let n = self.lengths().len();
        if let Some(p) = &self.span_properties {
            if p.len() != n {
                return Err(field(
                    "span_properties",
                    format!("has {} entries for {n} spans: give one per span", p.len()),
                ));
            }
            if self.damping.is_some() {
                return Err(field(
                    "span_properties",
                    "gives every span its own damping ratio, so `damping` cannot be given too",
                ));
            }
            for (k, &(mu, ei, zeta)) in p.iter().enumerate() {
                let entry = |e: ScenarioError| match e {
                    ScenarioError::Field { field: f, reason } => {
                        field("span_properties", format!("span {}: {f}: {reason}", k + 1))
                    }
                    other => other,
                };
                within(
                    "mass_per_length_kg_m",
                    mu,
                    MASS_PER_LENGTH_KG_M,
                    "kg/m",
                    "the range of road bridge decks",
                )
                .map_err(entry)?;
                within(
                    "flexural_rigidity_nm2",
                    ei,
                    FLEXURAL_RIGIDITY_NM2,
                    "N m^2",
                    "the range of road bridge girders",
                )
                .map_err(entry)?;
                if !(zeta.is_finite() && (0.0..1.0).contains(&zeta)) {
                    return Err(field(
                        "span_properties",
                        format!(
                            "span {}: damping ratio {} must lie in [0, 1)",
                            k + 1,
                            Sig(zeta)
                        ),
                    ));
                }
            }
        }
        if self.bridge == BridgeModel::Continuous {
            let dofs = 2 * (n * elements_per_span(self.modes) + 1) - (n + 1);
            if dofs > MAX_GIRDER_DOFS {
                return Err(field(
                    "bridge",
                    format!(
                        "a continuous girder of {n} spans with {} modes per span needs {dofs} \
                         finite-element unknowns, more than {MAX_GIRDER_DOFS}: use fewer spans or \
                         modes, or export the modes of a coarser model to a modal file",
                        self.modes
                    ),
                ));
            }
        }
        Ok(())
    }
}
