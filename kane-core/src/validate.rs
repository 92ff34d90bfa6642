//! The rules a vehicle description must obey, in one place.
//!
//! [`Vehicle::check`] applies every rule and reports *every* broken one, each as a
//! [`Problem`] with its [`Place`]: the unit, hitch, axle or parameter and, where there is one,
//! the field. The run-time path prints the problems (the RON loader adds the line, see
//! [`Vehicle::from_ron_named`]); the `vehicle!` macro maps each place to the span of the token
//! that declared it, so both front ends enforce the same rules with their own way of pointing.
//!
//! A value taken from a parameter that breaks a rule is reported once, at the parameter, with
//! every use it breaks: the fix is one number, not one per use.

use std::collections::{BTreeMap, BTreeSet};

use crate::model::{Coupling, StaticLoads, Value, Vehicle, did_you_mean};
pub use crate::problem::{
    DAMPING_N_S_M, GRAVITY_M_S2, INERTIA_KG_M2, INERTIA_PRODUCT_KG_M2, Item, LINK_LENGTH_M,
    LOAD_SUM_REFUSED, LOAD_SUM_WARNED, MASS_KG, MAX_AXLES, MAX_UNITS, POSITION_M, Place, Problem,
    Problems, ROLL_STIFFNESS_N_M_RAD, Range, Rule, STIFFNESS_N_M, TRACK_M,
};

/// The given axle loads of a description against its masses, at the parameters' defaults.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct LoadSum {
    /// Sum of the given axle loads, kg.
    pub given_kg: f64,
    /// Sum of the unit and axle masses, kg: what the loads must carry.
    pub mass_kg: f64,
}

impl LoadSum {
    /// `|given - mass| / mass`: 0.017 for the paper's SA6.
    pub fn gap(&self) -> f64 {
        (self.given_kg - self.mass_kg).abs() / self.mass_kg
    }
}

/// The unit tree of a checked vehicle. Only [`Vehicle::check`] makes one (outside this
/// crate it cannot be built), so holding one means the description obeys every rule.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct Topology {
    /// Unit indices, lead unit first, parents before children.
    pub order: Vec<usize>,
    /// For each unit, the hitch that tows it (`None` for the lead unit).
    pub parent_hitch: Vec<Option<usize>>,
    /// For each unit, how it rolls (all [`Roll::None`] in a pitch-plane description).
    pub roll: Vec<Roll>,
}

/// How a unit rolls.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Roll {
    /// It does not roll.
    None,
    /// It has its own roll coordinate `<unit>.roll`.
    Own,
    /// It rolls with the unit of this index (through fifth wheels without roll stiffness),
    /// which has its own roll coordinate.
    With(usize),
}

impl Roll {
    /// The unit whose roll coordinate this unit's roll is, given its own index.
    pub fn owner(self, unit: usize) -> Option<usize> {
        match self {
            Roll::None => None,
            Roll::Own => Some(unit),
            Roll::With(u) => Some(u),
        }
    }
}

/// Names are identifiers so that they never collide with the engine's dotted symbol names
/// (`tractor.z`, `steer.k_s`).
fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// The rules, applied in description order, recording every problem.
struct Checker<'v> {
    v: &'v Vehicle,
    problems: Vec<Problem>,
    /// Parameters referred to by any field.
    used: BTreeSet<&'v str>,
    /// Parameters whose value breaks a using field's range, with those uses.
    bad_params: BTreeMap<&'v str, Vec<(Place, Range)>>,
}

impl<'v> Checker<'v> {
    fn report(&mut self, place: Place, rule: Rule) {
        self.problems.push(Problem {
            place,
            rule,
            line: None,
        });
    }

    /// A numeric field: its parameter exists, and its value lies in `range`.
    fn value(&mut self, item: &Item, field: &'static str, value: &'v Value, range: Range) {
        let place = Place::field(item.clone(), field);
        match value {
            Value::Num(x) => {
                if !range.holds(*x) {
                    self.report(place, Rule::OutOfRange { range, value: *x });
                }
            }
            Value::Param(p) => {
                self.used.insert(p);
                match self.v.parameters.get(p) {
                    None => {
                        let hint = did_you_mean(p, self.v.parameters.keys().map(String::as_str));
                        self.report(
                            place,
                            Rule::UnknownParameter {
                                name: p.clone(),
                                hint,
                            },
                        );
                    }
                    Some(&x) if !range.holds(x) => {
                        self.bad_params.entry(p).or_default().push((place, range));
                    }
                    Some(_) => {}
                }
            }
        }
    }

    fn unit_index(&self, name: &str) -> Option<usize> {
        self.v.units.iter().position(|u| u.name == name)
    }

    fn unknown_unit(&mut self, place: Place, name: &str) {
        let hint = did_you_mean(name, self.v.units.iter().map(|u| u.name.as_str()));
        self.report(
            place,
            Rule::UnknownUnit {
                name: name.to_string(),
                hint,
            },
        );
    }
}

impl Vehicle {
    /// The sum of the given axle loads against the vehicle's masses, when every axle has a
    /// given load and every value resolves (parameters at their defaults); `None` otherwise.
    /// Above [`LOAD_SUM_REFUSED`] [`Vehicle::check`] refuses the description; above
    /// [`LOAD_SUM_WARNED`] a run with the given loads should say so.
    pub fn given_load_sum(&self) -> Option<LoadSum> {
        let num = |x: &Value| match x {
            Value::Num(x) => Some(*x),
            Value::Param(p) => self.parameters.get(p).copied(),
        };
        let mut given_kg = 0.0;
        for a in &self.axles {
            given_kg += num(self.axle_loads_kg.get(&a.name)?)?;
        }
        let mut mass_kg = 0.0;
        for u in &self.units {
            mass_kg += num(&u.mass)?;
        }
        for m in self.axles.iter().filter_map(|a| a.mass.as_ref()) {
            mass_kg += num(m)?;
        }
        (mass_kg > 0.0 && !self.axles.is_empty()).then_some(LoadSum { given_kg, mass_kg })
    }

    /// Apply every rule of a vehicle description: names, references, the unit tree, value
    /// ranges, given loads, unused parameters and support. Returns the unit tree, or every
    /// problem found (each with its [`Place`]).
    pub fn check(&self) -> Result<Topology, Problems> {
        let v = self;
        let mut c = Checker {
            v,
            problems: Vec::new(),
            used: BTreeSet::new(),
            bad_params: BTreeMap::new(),
        };
        let fail = |c: Checker<'_>| Problems {
            vehicle: v.name.clone(),
            path: String::new(),
            list: c.problems,
        };
        if v.units.len() > MAX_UNITS || v.axles.len() > MAX_AXLES {
            c.report(
                Place::item(Item::Vehicle),
                Rule::TooLarge {
                    units: v.units.len(),
                    axles: v.axles.len(),
                },
            );
            return Err(fail(c));
        }

        if !crate::problem::is_vehicle_name(&v.name) {
            c.report(
                Place::field(Item::Vehicle, "name"),
                Rule::BadVehicleName {
                    name: v.name.clone(),
                },
            );
        }
        // Names: identifiers, one namespace for units, hitches and axles.
        let items: Vec<Item> = v
            .units
            .iter()
            .map(|u| Item::Unit(u.name.clone()))
            .chain(v.hitches.iter().map(|h| Item::Hitch(h.name.clone())))
            .chain(v.axles.iter().map(|a| Item::Axle(a.name.clone())))
            .chain(v.groups.iter().map(|g| Item::Group(g.name.clone())))
            .collect();
        for item in items
            .iter()
            .cloned()
            .chain(v.parameters.keys().map(|p| Item::Parameter(p.clone())))
        {
            if !is_identifier(item.name()) {
                c.report(Place::item(item), Rule::BadName);
            }
        }
        if matches!(v.gravity, Value::Num(_)) && v.parameters.contains_key("g") {
            c.report(
                Place::item(Item::Parameter("g".into())),
                Rule::ShadowsGravity,
            );
        }
        let mut claimed: BTreeMap<&str, &Item> = BTreeMap::new();
        for item in &items {
            match claimed.get(item.name()) {
                Some(&first) => c.report(
                    Place::item(item.clone()),
                    Rule::Duplicate {
                        first: first.clone(),
                    },
                ),
                None => {
                    claimed.insert(item.name(), item);
                }
            }
        }
        if v.units.is_empty() {
            c.report(Place::item(Item::Vehicle), Rule::NoUnits);
        }

        // The unit tree.
        let nu = v.units.len();
        let mut parent: Vec<Option<usize>> = vec![None; nu];
        let mut front_of: Vec<Option<usize>> = vec![None; v.hitches.len()];
        for (k, h) in v.hitches.iter().enumerate() {
            let item = Item::Hitch(h.name.clone());
            let f = c.unit_index(&h.front);
            let r = c.unit_index(&h.rear);
            if f.is_none() {
                c.unknown_unit(Place::field(item.clone(), "front"), &h.front);
            }
            if r.is_none() {
                c.unknown_unit(Place::field(item.clone(), "rear"), &h.rear);
            }
            let (Some(f), Some(r)) = (f, r) else { continue };
            if f == r {
                c.report(
                    Place::field(item, "rear"),
                    Rule::TowsItself {
                        unit: h.rear.clone(),
                    },
                );
                continue;
            }
            if let Some(other) = parent[r] {
                c.report(
                    Place::field(item, "rear"),
                    Rule::TowedTwice {
                        unit: h.rear.clone(),
                        first: v.hitches[other].name.clone(),
                    },
                );
                continue;
            }
            parent[r] = Some(k);
            front_of[k] = Some(f);
        }
        // Follow the hitches forward from every unit: a cycle never reaches a lead unit.
        let mut cycle = false;
        for u in 0..nu {
            let mut cur = u;
            let mut steps = 0;
            while let Some(h) = parent[cur] {
                cur = front_of[h].expect("a towing hitch has a front unit");
                steps += 1;
                if steps > nu {
                    let h = parent[u].expect("a unit on a cycle is towed");
                    c.report(
                        Place::field(Item::Hitch(v.hitches[h].name.clone()), "front"),
                        Rule::Cycle {
                            unit: v.units[u].name.clone(),
                        },
                    );
                    cycle = true;
                    break;
                }
            }
        }
        let roots: Vec<usize> = (0..nu).filter(|&u| parent[u].is_none()).collect();
        if !cycle && roots.len() > 1 {
            c.report(
                Place::item(Item::Vehicle),
                Rule::LeadUnits {
                    units: roots.iter().map(|&r| v.units[r].name.clone()).collect(),
                },
            );
        }

        // Values and ranges.
        c.value(&Item::Vehicle, "gravity", &v.gravity, Range::Gravity);
        for (i, u) in v.units.iter().enumerate() {
            let item = Item::Unit(u.name.clone());
            c.value(&item, "mass", &u.mass, Range::Mass);
            match &u.pitch_inertia {
                Some(inertia) => c.value(&item, "pitch_inertia", inertia, Range::Inertia),
                // A link leaves its towed unit's bounce free, so that unit may be a point mass.
                None if parent[i].is_some_and(|h| v.hitches[h].coupling != Coupling::Link) => c
                    .report(
                        Place::field(item.clone(), "pitch_inertia"),
                        Rule::TowedWithoutPitch,
                    ),
                None => {}
            }
            if let Some(inertia) = &u.roll_inertia {
                c.value(&item, "roll_inertia", inertia, Range::Inertia);
            }
            if let Some(product) = &u.roll_pitch_product {
                c.value(&item, "roll_pitch_product", product, Range::InertiaProduct);
                if u.roll_inertia.is_none() || u.pitch_inertia.is_none() {
                    c.report(
                        Place::field(item.clone(), "roll_pitch_product"),
                        Rule::ProductWithoutInertias,
                    );
                }
            }
        }
        for h in &v.hitches {
            let item = Item::Hitch(h.name.clone());
            c.value(&item, "front_x", &h.front_x, Range::Position);
            c.value(&item, "rear_x", &h.rear_x, Range::Position);
            if let Some(k) = &h.roll_stiffness {
                c.value(&item, "roll_stiffness", k, Range::RotationalStiffness);
            }
            if let Some(l) = &h.length {
                c.value(&item, "length", l, Range::LinkLength);
            }
            if let Some(r) = &h.rise {
                c.value(&item, "rise", r, Range::Position);
            }
            if h.coupling == Coupling::Link {
                if h.length.is_none() {
                    c.report(Place::item(item.clone()), Rule::LinkWithoutLength);
                }
                // The link must reach its rise (values at the parameters' defaults).
                let num = |x: &Value| match x {
                    Value::Num(x) => Some(*x),
                    Value::Param(p) => v.parameters.get(p).copied(),
                };
                if let (Some(length), Some(rise)) = (
                    h.length.as_ref().and_then(num),
                    h.rise.as_ref().and_then(num),
                ) && rise.abs() >= length
                    && Range::LinkLength.holds(length)
                    && Range::Position.holds(rise)
                {
                    c.report(
                        Place::field(item.clone(), "rise"),
                        Rule::LinkTooSteep { length, rise },
                    );
                }
            } else {
                for (field, given) in [("length", h.length.is_some()), ("rise", h.rise.is_some())] {
                    if given {
                        c.report(
                            Place::field(item.clone(), field),
                            Rule::LinkFieldIdle { field },
                        );
                    }
                }
            }
        }
        if v.axles.is_empty() {
            c.report(Place::item(Item::Vehicle), Rule::NoAxles);
        }
        for a in &v.axles {
            let item = Item::Axle(a.name.clone());
            if c.unit_index(&a.unit).is_none() {
                c.unknown_unit(Place::field(item.clone(), "unit"), &a.unit);
            }
            c.value(&item, "x", &a.x, Range::Position);
            if let Some(m) = &a.mass {
                c.value(&item, "mass", m, Range::Mass);
            }
            if let Some(s) = &a.suspension {
                c.value(
                    &item,
                    "suspension.stiffness",
                    &s.stiffness,
                    Range::Stiffness,
                );
                c.value(&item, "suspension.damping", &s.damping, Range::Damping);
                if a.mass.is_none() {
                    c.report(
                        Place::field(item.clone(), "suspension"),
                        Rule::SuspensionWithoutMass,
                    );
                }
            }
            c.value(&item, "tyre.stiffness", &a.tyre.stiffness, Range::Stiffness);
            c.value(&item, "tyre.damping", &a.tyre.damping, Range::Damping);
            if let Some(track) = &a.track {
                c.value(&item, "track", track, Range::Track);
            }
            if let Some(g) = &a.group {
                match v.groups.iter().find(|x| &x.name == g) {
                    None => {
                        let hint = did_you_mean(g, v.groups.iter().map(|x| x.name.as_str()));
                        c.report(
                            Place::field(item.clone(), "group"),
                            Rule::UnknownGroup {
                                name: g.clone(),
                                hint,
                            },
                        );
                    }
                    Some(group) if group.unit != a.unit => c.report(
                        Place::field(item.clone(), "group"),
                        Rule::GroupOnOtherUnit {
                            unit: group.unit.clone(),
                        },
                    ),
                    Some(_) => {}
                }
                for (field, wrong) in [
                    ("suspension", a.suspension.is_some()),
                    ("track", a.track.is_some()),
                    ("mass", a.mass.is_none()),
                ] {
                    if wrong {
                        c.report(
                            Place::field(item.clone(), field),
                            Rule::GroupedAxle { field },
                        );
                    }
                }
            }
        }
        for g in &v.groups {
            let item = Item::Group(g.name.clone());
            if c.unit_index(&g.unit).is_none() {
                c.unknown_unit(Place::field(item.clone(), "unit"), &g.unit);
            }
            c.value(&item, "x", &g.x, Range::Position);
            c.value(
                &item,
                "suspension.stiffness",
                &g.suspension.stiffness,
                Range::Stiffness,
            );
            c.value(
                &item,
                "suspension.damping",
                &g.suspension.damping,
                Range::Damping,
            );
            if let Some(k) = &g.pitch_stiffness {
                c.value(&item, "pitch_stiffness", k, Range::RotationalStiffness);
            }
            let axles = v
                .axles
                .iter()
                .filter(|a| a.group.as_ref() == Some(&g.name))
                .count();
            if axles < 2 {
                c.report(Place::item(item), Rule::GroupTooSmall { axles });
            }
        }
        for (axle, load) in &v.axle_loads_kg {
            if v.axles.iter().any(|a| &a.name == axle) {
                c.value(
                    &Item::Axle(axle.clone()),
                    "axle_loads_kg",
                    load,
                    Range::Mass,
                );
            } else {
                let hint = did_you_mean(axle, v.axles.iter().map(|a| a.name.as_str()));
                c.report(
                    Place::field(Item::Vehicle, "axle_loads_kg"),
                    Rule::UnknownAxle {
                        name: axle.clone(),
                        hint,
                    },
                );
            }
        }
        if v.static_loads == StaticLoads::Given {
            for a in &v.axles {
                if !v.axle_loads_kg.contains_key(&a.name) {
                    c.report(
                        Place::field(Item::Axle(a.name.clone()), "axle_loads_kg"),
                        Rule::MissingAxleLoad,
                    );
                }
            }
        }
        for (p, uses) in std::mem::take(&mut c.bad_params) {
            c.report(
                Place::item(Item::Parameter(p.to_string())),
                Rule::ParameterOutOfRange {
                    value: v.parameters[p],
                    uses,
                },
            );
        }
        for p in v.parameters.keys() {
            if !c.used.contains(p.as_str()) {
                c.report(
                    Place::item(Item::Parameter(p.clone())),
                    Rule::UnusedParameter,
                );
            }
        }
        if !c.problems.is_empty() {
            return Err(fail(c));
        }

        // Given loads must carry the vehicle (every value is in range by now).
        if let Some(sum) = v.given_load_sum()
            && sum.gap() > LOAD_SUM_REFUSED
        {
            c.report(
                Place::field(Item::Vehicle, "axle_loads_kg"),
                Rule::LoadsDisagree {
                    given_kg: sum.given_kg,
                    mass_kg: sum.mass_kg,
                },
            );
            return Err(fail(c));
        }

        // Support, on a well-formed tree: a pitching unit needs two supports, a bounce-only
        // unit one. Supports are its axles, the hitch that tows it, and each hitch whose towed
        // unit reaches the ground.
        // A walking beam is one support of its unit, however many axles it carries.
        let axles: Vec<usize> = (0..nu)
            .map(|u| {
                let name = &v.units[u].name;
                v.axles
                    .iter()
                    .filter(|a| &a.unit == name && a.group.is_none())
                    .count()
                    + v.groups.iter().filter(|g| &g.unit == name).count()
            })
            .collect();
        // A link carries no load (nothing pushes along it), so it supports neither of its
        // units: the towed unit stands on its own axles and is no support of the one ahead.
        let carries = |h: usize| v.hitches[h].coupling != Coupling::Link;
        let parent_unit = |u: usize| parent[u].filter(|&h| carries(h)).and_then(|h| front_of[h]);
        let mut grounded: Vec<bool> = axles.iter().map(|&n| n > 0).collect();
        for _ in 0..nu {
            for u in 0..nu {
                if let Some(p) = parent_unit(u)
                    && grounded[u]
                {
                    grounded[p] = true;
                }
            }
        }
        for (u, unit) in v.units.iter().enumerate() {
            let children = (0..nu)
                .filter(|&k| parent_unit(k) == Some(u) && grounded[k])
                .count();
            let towed = parent[u].is_some_and(carries);
            let supports = axles[u] + usize::from(towed) + children;
            let need = if unit.pitch_inertia.is_some() { 2 } else { 1 };
            if supports < need {
                c.report(
                    Place::item(Item::Unit(unit.name.clone())),
                    Rule::Unsupported { supports, towed },
                );
            }
        }
        if !c.problems.is_empty() {
            return Err(fail(c));
        }

        // Tree order: breadth-first from the lead unit, children in declaration order.
        let mut order = vec![roots[0]];
        let mut i = 0;
        while i < order.len() {
            let p = order[i];
            for (k, _) in v.hitches.iter().enumerate() {
                if front_of[k] == Some(p) {
                    order.push(
                        v.units
                            .iter()
                            .position(|u| u.name == v.hitches[k].rear)
                            .expect("checked"),
                    );
                }
            }
            i += 1;
        }
        let roll = roll_of(&mut c, &order, &parent, &front_of);
        if !c.problems.is_empty() {
            return Err(fail(c));
        }
        Ok(Topology {
            order,
            parent_hitch: parent,
            roll,
        })
    }
}

/// How each unit rolls, with the roll rules: what a fifth wheel locks, roll stiffnesses that
/// act, inertias that are a body's, and a restraint for every roll coordinate. `order` has
/// parents before children.
fn roll_of(
    c: &mut Checker<'_>,
    order: &[usize],
    parent: &[Option<usize>],
    front_of: &[Option<usize>],
) -> Vec<Roll> {
    let v = c.v;
    let mut roll = vec![Roll::None; v.units.len()];
    for &u in order {
        let unit = &v.units[u];
        let item = Item::Unit(unit.name.clone());
        let rolls = unit.roll_inertia.is_some();
        roll[u] = match parent[u] {
            None => {
                if rolls {
                    Roll::Own
                } else {
                    Roll::None
                }
            }
            Some(h) => {
                let hitch = &v.hitches[h];
                let front = front_of[h].expect("a towing hitch has a front unit");
                let hitem = Item::Hitch(hitch.name.clone());
                match (hitch.coupling, &hitch.roll_stiffness) {
                    (free @ (Coupling::Pin | Coupling::Link), stiffness) => {
                        if stiffness.is_some() {
                            let free = if free == Coupling::Pin { "pin" } else { "link" };
                            c.report(
                                Place::field(hitem, "roll_stiffness"),
                                Rule::RollStiffnessIdle { free: Some(free) },
                            );
                        }
                        if rolls { Roll::Own } else { Roll::None }
                    }
                    (Coupling::FifthWheel, Some(_)) => {
                        if rolls {
                            Roll::Own
                        } else {
                            c.report(
                                Place::field(hitem, "roll_stiffness"),
                                Rule::RollStiffnessIdle { free: None },
                            );
                            Roll::None
                        }
                    }
                    (Coupling::FifthWheel, None) => match roll[front].owner(front) {
                        Some(owner) => {
                            if !rolls {
                                c.report(
                                    Place::field(item, "roll_inertia"),
                                    Rule::RollWithoutInertia {
                                        front: v.units[front].name.clone(),
                                    },
                                );
                            }
                            Roll::With(owner)
                        }
                        None => {
                            if rolls {
                                c.report(
                                    Place::field(item, "roll_inertia"),
                                    Rule::RollLocked {
                                        front: v.units[front].name.clone(),
                                    },
                                );
                            }
                            Roll::None
                        }
                    },
                }
            }
        };
    }
    // Inertias that are a body's (values at the parameters' defaults).
    let num = |x: &Value| match x {
        Value::Num(x) => Some(*x),
        Value::Param(p) => v.parameters.get(p).copied(),
    };
    for unit in &v.units {
        if let (Some(r), Some(p), Some(x)) = (
            unit.roll_inertia.as_ref().and_then(num),
            unit.pitch_inertia.as_ref().and_then(num),
            unit.roll_pitch_product.as_ref().and_then(num),
        ) && r * p <= x * x
        {
            c.report(
                Place::field(Item::Unit(unit.name.clone()), "roll_pitch_product"),
                Rule::InertiaNotPositive {
                    roll: r,
                    pitch: p,
                    product: x,
                },
            );
        }
    }
    // Every roll coordinate restrained: a tracked axle or a roll stiffness in its group.
    for (owner, _) in roll.iter().enumerate().filter(|(_, r)| **r == Roll::Own) {
        let in_group = |u: usize| roll[u].owner(u) == Some(owner);
        let tracked = v.axles.iter().any(|a| {
            a.track.is_some()
                && v.units
                    .iter()
                    .position(|u| u.name == a.unit)
                    .is_some_and(in_group)
        });
        let sprung = v.hitches.iter().enumerate().any(|(h, hitch)| {
            hitch.roll_stiffness.is_some()
                && hitch.coupling == Coupling::FifthWheel
                && (front_of[h].is_some_and(in_group)
                    || parent
                        .iter()
                        .position(|&p| p == Some(h))
                        .is_some_and(in_group))
        });
        if !tracked && !sprung {
            c.report(
                Place::item(Item::Unit(v.units[owner].name.clone())),
                Rule::RollUnsupported,
            );
        }
    }
    roll
}
