//! What a broken rule of a vehicle description looks like: the [`Place`] it is at and the
//! [`Rule`] it breaks. Near a leaf of the crate (it names only [`crate::digits`]), so that the model's
//! error type can carry problems without depending on the rules that find them
//! ([`crate::validate`]).

use std::fmt;

use crate::digits::Sig;

/// Most units a description may have.
pub const MAX_UNITS: usize = 64;
/// Most axles a description may have.
pub const MAX_AXLES: usize = 256;

/// The part of a description a problem is about.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Item {
    /// The vehicle as a whole (gravity, the list of units, the axle loads).
    Vehicle,
    /// A unit, by name.
    Unit(String),
    /// A hitch, by name.
    Hitch(String),
    /// An axle, by name.
    Axle(String),
    /// A load-sharing group of axles, by name.
    Group(String),
    /// An entry of [`Vehicle::parameters`](crate::model::Vehicle::parameters), by name.
    Parameter(String),
}

impl Item {
    /// The kind of item in words (`"unit"`, `"axle"`, ...).
    pub fn kind(&self) -> &'static str {
        match self {
            Item::Vehicle => "vehicle",
            Item::Unit(_) => "unit",
            Item::Hitch(_) => "hitch",
            Item::Axle(_) => "axle",
            Item::Group(_) => "group",
            Item::Parameter(_) => "parameter",
        }
    }

    /// The item's name (empty for [`Item::Vehicle`]).
    pub fn name(&self) -> &str {
        match self {
            Item::Vehicle => "",
            Item::Unit(n)
            | Item::Hitch(n)
            | Item::Axle(n)
            | Item::Group(n)
            | Item::Parameter(n) => n,
        }
    }
}

impl fmt::Display for Item {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Item::Vehicle => f.write_str("vehicle"),
            other => write!(f, "{} `{}`", other.kind(), other.name()),
        }
    }
}

/// Where a problem is: an item and, when the problem is about one of its fields, the field's
/// path in the description (`"mass"`, `"tyre.stiffness"`, `"suspension"`, `"front_x"`).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Place {
    /// The unit, hitch, axle, parameter, or the vehicle.
    pub item: Item,
    /// The field of the item, if the problem is about one.
    pub field: Option<&'static str>,
}

impl Place {
    /// The item as a whole.
    pub fn item(item: Item) -> Place {
        Place { item, field: None }
    }

    /// One field of an item.
    pub fn field(item: Item, field: &'static str) -> Place {
        Place {
            item,
            field: Some(field),
        }
    }
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.field {
            None => write!(f, "{}", self.item),
            Some(field) => write!(f, "{}: {}", self.item, field.replace('.', " ")),
        }
    }
}

/// The range a numeric field must lie in.
///
/// The physical ranges ([`Range::Mass`] ... [`Range::Gravity`]) are wide: each admits every
/// road vehicle by two orders of magnitude or more and refuses what can only be a slip (a unit
/// typed wrong, an exponent too many), so that the field is named before a matrix built from it
/// fails, or silently gives a wrong number. `docs/cli.md` (Limits) lists them with their reasons.
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Range {
    /// `x > 0`, finite.
    Positive,
    /// `x >= 0`, finite.
    NonNegative,
    /// Any finite number.
    Finite,
    /// A mass, kg: unit and axle masses, given axle loads ([`MASS_KG`]).
    Mass,
    /// A pitch moment of inertia, kg m^2 ([`INERTIA_KG_M2`]).
    Inertia,
    /// A spring stiffness, N/m: suspensions and tyres ([`STIFFNESS_N_M`]).
    Stiffness,
    /// A viscous damping, N s/m: suspensions and tyres ([`DAMPING_N_S_M`]).
    Damping,
    /// A position on a unit from its centre of gravity, m: axles and hitch pins
    /// ([`POSITION_M`]).
    Position,
    /// The gravitational acceleration, m/s^2 ([`GRAVITY_M_S2`]).
    Gravity,
    /// A track width, m ([`TRACK_M`]).
    Track,
    /// A rotational stiffness, N m/rad: a fifth wheel's roll, a walking beam's linkage ([`ROLL_STIFFNESS_N_M_RAD`]).
    RotationalStiffness,
    /// A product of inertia, kg m^2, either sign ([`INERTIA_PRODUCT_KG_M2`]).
    InertiaProduct,
    /// A link's length, pin to pin, m ([`LINK_LENGTH_M`]).
    LinkLength,
}

/// Unit and axle masses and given axle loads, kg: a wheel set weighs some 30 kg and the
/// heaviest road unit some 100 t; outside 0.1 kg..1000 t the value is a slip (g for kg, t for kg).
pub const MASS_KG: (f64, f64) = (0.1, 1.0e6);
/// Pitch inertias, kg m^2: real units have 1e3..1e6; outside 0.1..1e8 the value is a slip.
pub const INERTIA_KG_M2: (f64, f64) = (0.1, 1.0e8);
/// Stiffnesses, N/m: suspensions 1e5..4e6, tyres 1e6..5e6 per axle; at most 1e12 (a near-rigid
/// link some use on purpose: the default time step follows it down to microseconds; 1e300 is a
/// slip) and at least 1 N/m (softer carries no load).
pub const STIFFNESS_N_M: (f64, f64) = (1.0, 1.0e12);
/// Dampings, N s/m: suspensions up to some 1e5; at most 1e7, which would lock any suspension.
pub const DAMPING_N_S_M: (f64, f64) = (0.0, 1.0e7);
/// Axle and hitch positions, m from the unit's centre of gravity: no road unit is longer than
/// 20 m (semi-trailers reach 16 m), so a point 30 m from its centre of gravity is a slip (a
/// position measured from the front of the vehicle, or in mm).
pub const POSITION_M: (f64, f64) = (-30.0, 30.0);
/// Gravity, m/s^2: Earth's is 9.78..9.83; 1..30 admits any deliberate study (the Moon's 1.6,
/// Jupiter's 24.8) and refuses slips (981 for cm/s^2).
pub const GRAVITY_M_S2: (f64, f64) = (1.0, 30.0);

/// Track widths, m: road vehicles have 1.5..2.6 m between wheel centres; outside 0.1..10 m the
/// value is a slip (mm for m, or a half track doubled twice).
pub const TRACK_M: (f64, f64) = (0.1, 10.0);
/// Roll stiffnesses of a fifth wheel, N m/rad: measured couplings have some 1e6..1e8; at most
/// 1e12 (near-rigid on purpose) and at least 1.
pub const ROLL_STIFFNESS_N_M_RAD: (f64, f64) = (1.0, 1.0e12);
/// Link lengths, pin to pin, m: drawbars are some 1..5 m long; outside 0.1..30 m (a unit's
/// length, [`POSITION_M`]) the value is a slip (mm for m).
pub const LINK_LENGTH_M: (f64, f64) = (0.1, 30.0);
/// Products of inertia, kg m^2: a few percent of the inertias they couple, so within the
/// inertias' own bound ([`INERTIA_KG_M2`]) either way.
pub const INERTIA_PRODUCT_KG_M2: (f64, f64) = (-1.0e8, 1.0e8);

/// Given axle loads whose sum differs from the vehicle's mass by more than this fraction are
/// refused: the static wheel loads then do not carry the vehicle, and every DAF divides by a
/// wrong static response. Measured loads differ from a model's masses by a few percent (the
/// paper's SA6: 1.7 %); 20 % is far beyond any weighbridge's or model's error.
pub const LOAD_SUM_REFUSED: f64 = 0.20;
/// Given axle loads whose sum differs from the vehicle's mass by more than this fraction (and at
/// most [`LOAD_SUM_REFUSED`]) are run with a warning: 1 % is the accuracy of a weighbridge, so a
/// larger gap is the model's, and the reader of a DAF should know it.
pub const LOAD_SUM_WARNED: f64 = 0.01;

impl Range {
    /// The physical bounds `(lowest, highest)` and their unit, for the physical ranges.
    pub fn bounds(self) -> Option<((f64, f64), &'static str)> {
        Some(match self {
            Range::Positive | Range::NonNegative | Range::Finite => return None,
            Range::Mass => (MASS_KG, "kg"),
            Range::Inertia => (INERTIA_KG_M2, "kg m^2"),
            Range::Stiffness => (STIFFNESS_N_M, "N/m"),
            Range::Damping => (DAMPING_N_S_M, "N s/m"),
            Range::Position => (POSITION_M, "m"),
            Range::Gravity => (GRAVITY_M_S2, "m/s^2"),
            Range::Track => (TRACK_M, "m"),
            Range::RotationalStiffness => (ROLL_STIFFNESS_N_M_RAD, "N m/rad"),
            Range::InertiaProduct => (INERTIA_PRODUCT_KG_M2, "kg m^2"),
            Range::LinkLength => (LINK_LENGTH_M, "m"),
        })
    }

    /// The sign a value of the range must have, if any: positive (masses, stiffnesses),
    /// non-negative (dampings) or none (positions).
    fn sign(self) -> Range {
        match self {
            Range::Positive
            | Range::Mass
            | Range::Inertia
            | Range::Stiffness
            | Range::Gravity
            | Range::Track
            | Range::LinkLength
            | Range::RotationalStiffness => Range::Positive,
            Range::NonNegative | Range::Damping => Range::NonNegative,
            Range::Finite | Range::Position | Range::InertiaProduct => Range::Finite,
        }
    }

    /// Does `x` lie in the range?
    pub fn holds(self, x: f64) -> bool {
        let signed = match self.sign() {
            Range::Positive => x.is_finite() && x > 0.0,
            Range::NonNegative => x.is_finite() && x >= 0.0,
            _ => x.is_finite(),
        };
        signed && self.bounds().is_none_or(|((lo, hi), _)| lo <= x && x <= hi)
    }

    /// What `x`, which breaks the range, must be instead: the sign it lacks (`"positive and
    /// finite"`) or the bound it passes (`"at most 1e+12 N/m"`).
    pub fn requirement(self, x: f64) -> String {
        let sign = self.sign();
        if !sign.holds_sign(x) {
            return sign.to_string();
        }
        match self.bounds() {
            Some(((lo, _), unit)) if x < lo => format!("at least {} {unit}", Sig(lo)),
            Some(((_, hi), unit)) if x > hi => format!("at most {} {unit}", Sig(hi)),
            _ => self.to_string(),
        }
    }

    /// [`Range::requirement`] with the sign in one word (`"positive"`), for the `vehicle!`
    /// macro's messages.
    pub fn requirement_word(self, x: f64) -> String {
        if self.holds_sign(x) {
            self.requirement(x)
        } else {
            self.sign().word()
        }
    }

    fn holds_sign(self, x: f64) -> bool {
        Range::holds(self.sign(), x)
    }

    /// The range in one word (`"positive"`), for messages that say "finite" elsewhere; the
    /// physical ranges in their bounds (`"between 1 and 1e+12 N/m"`).
    pub fn word(self) -> String {
        match self {
            Range::Positive => "positive".into(),
            Range::NonNegative => "non-negative".into(),
            Range::Finite => "finite".into(),
            other => other.to_string(),
        }
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.bounds() {
            Some(((lo, hi), unit)) => write!(f, "between {} and {} {unit}", Sig(lo), Sig(hi)),
            None => f.write_str(match self {
                Range::Positive => "positive and finite",
                Range::NonNegative => "non-negative and finite",
                _ => "finite",
            }),
        }
    }
}

/// What is wrong, with the names and numbers a message needs.
#[derive(Clone, Debug, PartialEq)]
pub enum Rule {
    /// More units or axles than the derivation can afford.
    TooLarge {
        /// Units declared.
        units: usize,
        /// Axles declared.
        axles: usize,
    },
    /// A name that is not an identifier (it would clash with dotted symbol names).
    BadName,
    /// A vehicle name outside `VEHICLE_NAME_CHARS` or `MAX_VEHICLE_NAME` characters: it goes
    /// into every output and into the comments and strings of generated code.
    BadVehicleName {
        /// The name given.
        name: String,
    },
    /// A parameter `g` while gravity is a literal: the parameter would silently not be gravity.
    ShadowsGravity,
    /// A unit, hitch or axle name used twice (they share one namespace: they name DOFs).
    Duplicate {
        /// The item that claimed the name first.
        first: Item,
    },
    /// The vehicle declares no units.
    NoUnits,
    /// The vehicle declares no axles.
    NoAxles,
    /// A reference to a unit that does not exist.
    UnknownUnit {
        /// The name given.
        name: String,
        /// A "did you mean" suffix, or empty.
        hint: String,
    },
    /// A reference to a parameter that does not exist.
    UnknownParameter {
        /// The name given.
        name: String,
        /// A "did you mean" suffix, or empty.
        hint: String,
    },
    /// An axle load for an axle that does not exist.
    UnknownAxle {
        /// The name given.
        name: String,
        /// A "did you mean" suffix, or empty.
        hint: String,
    },
    /// A hitch whose front and rear are the same unit.
    TowsItself {
        /// The unit.
        unit: String,
    },
    /// A second hitch towing a unit that already has one.
    TowedTwice {
        /// The unit.
        unit: String,
        /// The hitch that tows it first.
        first: String,
    },
    /// Following the hitches forward from this unit never reaches a lead unit.
    Cycle {
        /// The unit on the cycle that the hitch tows.
        unit: String,
    },
    /// More than one unit is towed by no hitch.
    LeadUnits {
        /// The units no hitch tows, in declaration order; the first may lead.
        units: Vec<String>,
    },
    /// A unit towed by a pin or fifth wheel without a pitch inertia (it must pitch about its
    /// hitch).
    TowedWithoutPitch,
    /// A literal value out of its range.
    OutOfRange {
        /// The range.
        range: Range,
        /// The value given.
        value: f64,
    },
    /// A parameter whose value breaks the range of fields that use it.
    ParameterOutOfRange {
        /// The parameter's value.
        value: f64,
        /// Every field that uses it and whose range it breaks, in description order.
        uses: Vec<(Place, Range)>,
    },
    /// An axle with a suspension but no mass (a spring to nothing).
    SuspensionWithoutMass,
    /// `static_loads: Given` without this axle's entry in [`Vehicle::axle_loads_kg`](crate::model::Vehicle::axle_loads_kg).
    MissingAxleLoad,
    /// A parameter that no field refers to (it would silently change nothing).
    UnusedParameter,
    /// Given axle loads whose sum differs from the vehicle's mass by more than
    /// [`LOAD_SUM_REFUSED`].
    LoadsDisagree {
        /// The sum of the given axle loads, kg.
        given_kg: f64,
        /// The sum of the unit and axle masses, kg.
        mass_kg: f64,
    },
    /// A unit locked in roll to a rolling unit ahead (a fifth wheel without roll stiffness)
    /// but without a roll inertia of its own.
    RollWithoutInertia {
        /// The rolling unit ahead.
        front: String,
    },
    /// A unit with a roll inertia whose fifth wheel locks it to a unit ahead that does not
    /// roll: it cannot roll, and its roll inertia would change nothing.
    RollLocked {
        /// The unit ahead.
        front: String,
    },
    /// A roll stiffness on a hitch that is free in roll (a pin or a link), or whose towed
    /// unit does not roll.
    RollStiffnessIdle {
        /// The hitch's coupling when it is free in roll (`"pin"`, `"link"`); `None`: a fifth
        /// wheel whose towed unit does not roll.
        free: Option<&'static str>,
    },
    /// A link without its [`length`](crate::model::Hitch::length).
    LinkWithoutLength,
    /// A `length` or `rise` on a hitch that is not a link: it would change nothing.
    LinkFieldIdle {
        /// The field (`"length"`, `"rise"`).
        field: &'static str,
    },
    /// A link that cannot rise as much as it is long: `|rise| >= length`.
    LinkTooSteep {
        /// Its length, m.
        length: f64,
        /// Its rise, m.
        rise: f64,
    },
    /// A product of inertia on a unit without both a roll and a pitch inertia.
    ProductWithoutInertias,
    /// Roll inertia, pitch inertia and their product that are no inertia of a body:
    /// `I_roll I_pitch <= I_xy^2`.
    InertiaNotPositive {
        /// Roll inertia.
        roll: f64,
        /// Pitch inertia.
        pitch: f64,
        /// Their product.
        product: f64,
    },
    /// A unit that rolls with nothing to resist it: no axle with a track and no roll
    /// stiffness among the units that roll with it.
    RollUnsupported,
    /// An axle's `group` names no group.
    UnknownGroup {
        /// The name given.
        name: String,
        /// A "did you mean" suffix, or empty.
        hint: String,
    },
    /// An axle in a group under another unit than the group's.
    GroupOnOtherUnit {
        /// The group's unit.
        unit: String,
    },
    /// An axle in a group with what only the group may have (`"suspension"`, `"track"`) or
    /// without what it needs (`"mass"`).
    GroupedAxle {
        /// The field.
        field: &'static str,
    },
    /// A group with fewer than two axles: its beam would pitch freely (or share nothing).
    GroupTooSmall {
        /// Its axles.
        axles: usize,
    },
    /// A unit with fewer supports than it has free motions: the vehicle is a mechanism.
    Unsupported {
        /// Its axles, the hitch that tows it and the grounded units it tows (a link supports
        /// neither of the units it joins).
        supports: usize,
        /// Is it towed by a hitch that carries it (not a link)?
        towed: bool,
    },
}

/// The characters a vehicle name may hold besides ASCII letters, digits and spaces: none that
/// ends a comment or a string in a language code is generated for.
pub const VEHICLE_NAME_CHARS: &str = "_-.()+,";

/// Most characters of a vehicle name.
pub const MAX_VEHICLE_NAME: usize = 64;

/// Whether `name` is a usable vehicle name ([`VEHICLE_NAME_CHARS`], [`MAX_VEHICLE_NAME`]).
pub fn is_vehicle_name(name: &str) -> bool {
    (1..=MAX_VEHICLE_NAME).contains(&name.chars().count())
        && name.trim() == name
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == ' ' || VEHICLE_NAME_CHARS.contains(c))
}

/// One broken rule at its place.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Where.
    pub place: Place,
    /// What.
    pub rule: Rule,
    /// The 1-based line of the place in the source text, when the loader could find it.
    pub line: Option<usize>,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.line {
            write!(f, "line {line}: ")?;
        }
        let item = &self.place.item;
        let name = item.name();
        match &self.rule {
            Rule::TooLarge { units, axles } => write!(
                f,
                "{item} has {units} units and {axles} axles; at most {MAX_UNITS} units and {MAX_AXLES} axles are supported (the derivation grows as the cube of the chain length)"
            ),
            Rule::BadName => write!(
                f,
                "{} name `{name}` must start with a letter or `_` and contain only letters, digits, `_` and `-`",
                item.kind()
            ),
            Rule::BadVehicleName { name } => write!(
                f,
                "vehicle name `{}` must be 1 to {MAX_VEHICLE_NAME} characters: letters, digits, \
                 spaces and `{VEHICLE_NAME_CHARS}` (it names the model in every output and in \
                 generated code)",
                name.escape_debug()
            ),
            Rule::ShadowsGravity => f.write_str(
                "parameter `g` would shadow gravity: write `gravity: \"g\"` to make gravity that parameter, or rename it",
            ),
            Rule::Duplicate { first } => {
                write!(f, "duplicate name `{name}`: used by {first} and by {item}")
            }
            Rule::NoUnits => write!(f, "{item} has no units"),
            Rule::NoAxles => write!(f, "{item} has no axles: nothing supports it"),
            Rule::UnknownUnit { name, hint } => write!(f, "{item}: unknown unit `{name}`{hint}"),
            Rule::UnknownParameter { name, hint } => {
                write!(f, "{}: unknown parameter `{name}`{hint}", self.place)
            }
            Rule::UnknownAxle { name, hint } => {
                write!(f, "axle_loads_kg: unknown axle `{name}`{hint}")
            }
            Rule::TowsItself { unit } => write!(f, "{item} joins unit `{unit}` to itself"),
            Rule::TowedTwice { unit, first } => write!(
                f,
                "unit `{unit}` is towed by two hitches, `{first}` and `{name}`"
            ),
            Rule::Cycle { unit } => write!(f, "the hitches form a cycle through unit `{unit}`"),
            Rule::LeadUnits { units } => write!(
                f,
                "expected one lead unit (a unit no hitch tows); found {}: {} — join them with hitches",
                units.len(),
                units.join(", ")
            ),
            Rule::TowedWithoutPitch => write!(
                f,
                "{item} is towed by a hitch and so must pitch: give it a pitch_inertia"
            ),
            Rule::OutOfRange { range, value } => write!(
                f,
                "{} must be {}, got {}",
                self.place,
                range.requirement(*value),
                Sig(*value)
            ),
            Rule::ParameterOutOfRange { value, uses } => {
                write!(f, "{item} is {}, but ", Sig(*value))?;
                for (k, (place, range)) in uses.iter().enumerate() {
                    if k > 0 {
                        f.write_str("; ")?;
                    }
                    write!(f, "{place} must be {}", range.requirement(*value))?;
                }
                Ok(())
            }
            Rule::LoadsDisagree { given_kg, mass_kg } => write!(
                f,
                "axle_loads_kg: the given axle loads sum to {} kg but the vehicle's units and axles weigh {} kg, {} % apart (more than {} %, so the static wheel loads would not carry the vehicle): correct the loads or the masses",
                Sig(*given_kg),
                Sig(*mass_kg),
                Sig(100.0 * (given_kg - mass_kg).abs() / mass_kg),
                Sig(100.0 * LOAD_SUM_REFUSED)
            ),
            Rule::SuspensionWithoutMass => write!(
                f,
                "{item} has a suspension but no mass: give it a mass, or drop the suspension to put the tyre directly under the unit"
            ),
            Rule::MissingAxleLoad => write!(
                f,
                "static_loads: Given: no axle load for {item} (add it to axle_loads_kg, or use static_loads: Equilibrium)"
            ),
            Rule::UnusedParameter => write!(
                f,
                "{item} is declared but never used (remove it, or refer to it by name)"
            ),
            Rule::RollWithoutInertia { front } => write!(
                f,
                "{item} rolls with unit `{front}` (its fifth wheel has no roll_stiffness), so it needs a roll_inertia (or make the hitch a pin)"
            ),
            Rule::RollLocked { front } => write!(
                f,
                "{item} has a roll_inertia but its fifth wheel locks it to unit `{front}`, which does not roll: give `{front}` a roll_inertia, the hitch a roll_stiffness, or make it a pin"
            ),
            Rule::RollStiffnessIdle { free } => match free {
                Some("link") => write!(f, "{item} is a link (pinned at both ends, free in roll), so its roll_stiffness would change nothing: remove it, or make the hitch a fifth wheel"),
                Some(coupling) => write!(f, "{item} is a {coupling} (free in roll), so its roll_stiffness would change nothing: remove it, or make the hitch a fifth wheel"),
                None => write!(f, "{item} has a roll_stiffness but the unit it tows does not roll: give that unit a roll_inertia, or remove the roll_stiffness"),
            },
            Rule::LinkWithoutLength => write!(
                f,
                "{item} is a link but has no length: give it its length pin to pin (`length: Some(...)`, m)"
            ),
            Rule::LinkFieldIdle { field } => write!(
                f,
                "{item} is not a link, so its {field} would change nothing: remove it, or make the hitch a link (`coupling: Link`)"
            ),
            Rule::LinkTooSteep { length, rise } => write!(
                f,
                "{item}: a link {} m long cannot rise {} m between its pins: the rise must be smaller than the length",
                Sig(*length),
                Sig(*rise)
            ),
            Rule::ProductWithoutInertias => write!(
                f,
                "{item} has a roll_pitch_product but not both a roll_inertia and a pitch_inertia"
            ),
            Rule::InertiaNotPositive {
                roll,
                pitch,
                product,
            } => write!(
                f,
                "{item}: roll_inertia {} and pitch_inertia {} with roll_pitch_product {} are no body's inertia (the product must be smaller than the square root of the inertias' product, {} kg m^2)",
                Sig(*roll),
                Sig(*pitch),
                Sig(*product),
                Sig((roll * pitch).sqrt())
            ),
            Rule::RollUnsupported => write!(
                f,
                "{item} rolls freely (`{name}.roll` is unrestrained): give it an axle with a track, or its fifth wheel a roll_stiffness"
            ),
            Rule::UnknownGroup { name, hint } => {
                write!(f, "{item}: unknown group `{name}`{hint}")
            }
            Rule::GroupOnOtherUnit { unit } => write!(
                f,
                "{item} is in a group under unit `{unit}` but is under another unit: an axle's group is under its own unit"
            ),
            Rule::GroupedAxle { field } => match *field {
                "mass" => write!(
                    f,
                    "{item} rides on its group's walking beam and needs a mass (the beam's inertia is its axles')"
                ),
                other => write!(
                    f,
                    "{item} rides on its group's walking beam, so it has no {other} of its own: remove it (the group's suspension carries the beam)"
                ),
            },
            Rule::GroupTooSmall { axles } => write!(
                f,
                "{item} has {axles} axle(s); a walking beam carries at least two (give more axles `group: \"{name}\"`, or remove the group)"
            ),
            Rule::Unsupported { supports, towed } => {
                if *supports == 0 {
                    write!(f, "nothing supports {item} (`{name}.z` is unrestrained): give it an axle")
                } else if *towed {
                    write!(
                        f,
                        "{item} hangs on its hitch alone and pitches freely about it (`{name}.pitch` is unrestrained): give it an axle"
                    )
                } else {
                    write!(
                        f,
                        "{item} rests on one support and pitches freely about it (`{name}.pitch` is unrestrained): give it another axle (or drop `pitch_inertia` to lock its pitch)"
                    )
                }
            }
        }
    }
}

/// Every problem of a description (never empty when returned as an error).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct Problems {
    /// The vehicle's name.
    pub vehicle: String,
    /// The source the description was read from (`"file.ron"`), or empty.
    pub path: String,
    /// The problems, in description order.
    pub list: Vec<Problem>,
}

impl fmt::Display for Problems {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.path.is_empty() {
            write!(f, "{}: ", self.path)?;
        }
        match self.list.as_slice() {
            [one] => write!(f, "{one}"),
            list => {
                write!(f, "vehicle `{}` has {} problems:", self.vehicle, list.len())?;
                for p in list {
                    write!(f, "\n  {p}")?;
                }
                Ok(())
            }
        }
    }
}
