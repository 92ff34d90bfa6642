//! A vehicle named on a command line, in a scenario or in a study: a path to a RON description,
//! or the name of a built-in model, turned into the [`LinearVehicle`] the solver takes.
//!
//! This is the one place that resolves such names, so the command line, the studies, the tests
//! and another simulator that embeds the solver all get the same matrices from the same text.

use std::path::Path;

use kane_core::digits::Sig;
use kane_core::numeric::LinearVehicle;
use kane_core::validate::{LOAD_SUM_WARNED, LoadSum};
use kane_core::{ModelError, StaticLoads, Vehicle};

use crate::warning::Warning;

/// Why a vehicle cannot be had.
#[derive(Debug, thiserror::Error)]
pub enum VehicleError {
    /// The description file cannot be read.
    #[error(transparent)]
    Read(#[from] crate::files::FileError),
    /// The description is invalid, or its derivation or evaluation failed.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// Is `spec` a description file rather than a built-in name? A `.ron` path, or any existing
/// file.
pub fn is_file(spec: &str) -> bool {
    spec.ends_with(".ron") || Path::new(spec).is_file()
}

/// Resolve `spec`: a path to a `.ron` file (or any existing file), else a built-in name.
pub fn description(spec: &str) -> Result<Vehicle, VehicleError> {
    if is_file(spec) {
        let src = crate::files::read_text(
            Path::new(spec),
            "vehicle file",
            crate::files::MAX_DESCRIPTION_BYTES,
        )?;
        return Ok(Vehicle::from_ron_named(&src, spec)?);
    }
    Ok(vehicles::lookup(spec)?)
}

/// The linear model of `spec` at its default parameters. `loads` overrides the description's
/// own choice of static wheel loads; `None` keeps it.
///
/// A built-in name gives the matrices its `vehicle!` declaration compiled
/// ([`vehicles::Builtin::linear`]): nothing is derived or parsed; a file, or `b-train-<n>`,
/// is derived at run time. Both give the same numbers for the same description.
pub fn linear(spec: &str, loads: Option<StaticLoads>) -> Result<LinearVehicle, VehicleError> {
    Ok(resolve(spec, loads)?.0)
}

/// [`linear`], with the static loads the model carries (`loads`, or the description's own
/// choice when `None`), from one reading of the description.
pub fn resolve(
    spec: &str,
    loads: Option<StaticLoads>,
) -> Result<(LinearVehicle, StaticLoads), VehicleError> {
    resolve_with_warnings(spec, loads).map(|(v, l, _)| (v, l))
}

/// [`resolve`], with what is suspect about running the model with those loads
/// ([`warnings`]), from the same reading of the description.
pub fn resolve_with_warnings(
    spec: &str,
    loads: Option<StaticLoads>,
) -> Result<(LinearVehicle, StaticLoads, Vec<Warning>), VehicleError> {
    if !is_file(spec)
        && let Some(b) = vehicles::builtin(spec)
    {
        let loads = loads.unwrap_or(b.static_loads());
        let warned = load_sum_warnings(b.name(), b.given_load_sum(), loads);
        return Ok((b.linear(Some(loads))?, loads, warned));
    }
    let v = description(spec)?;
    let d = kane_core::derive(&v)?;
    let loads = loads.unwrap_or(d.static_loads);
    let warned = warnings(&v, loads);
    Ok((d.linear_vehicle_with(&d.defaults(), loads)?, loads, warned))
}

/// [`warnings`] of the vehicle `spec` (a built-in name or a vehicle file) run with `loads`,
/// without deriving it: what `vbi run` warns of about the vehicle itself, for a sweep to say
/// too. Empty for a name this module does not know (a caller's own resolver may know it).
pub fn load_warnings(spec: &str, loads: StaticLoads) -> Vec<Warning> {
    if !is_file(spec)
        && let Some(b) = vehicles::builtin(spec)
    {
        return load_sum_warnings(b.name(), b.given_load_sum(), loads);
    }
    description(spec).map_or(Vec::new(), |v| warnings(&v, loads))
}

/// What is suspect about running the checked description `v` with `loads`: given axle loads
/// whose sum differs from the vehicle's mass by more than [`LOAD_SUM_WARNED`] (the check
/// refuses more than [`kane_core::validate::LOAD_SUM_REFUSED`]): the static wheel loads then
/// carry more or less than the vehicle, and the DAF's static response is off by as much.
pub fn warnings(v: &Vehicle, loads: StaticLoads) -> Vec<Warning> {
    load_sum_warnings(&v.name, v.given_load_sum(), loads)
}

/// [`warnings`] from the vehicle's name and [`Vehicle::given_load_sum`] (which a built-in has
/// compiled in).
fn load_sum_warnings(name: &str, sum: Option<LoadSum>, loads: StaticLoads) -> Vec<Warning> {
    let mut out = Vec::new();
    if loads == StaticLoads::Given
        && let Some(sum) = sum
        && sum.gap() > LOAD_SUM_WARNED
    {
        out.push(Warning::new(
            format!("vehicle `{name}`: axle_loads_kg"),
            format!(
                "the given axle loads sum to {} kg, {} % {} than its units and axles weigh ({} kg); the static wheel loads are the given ones (use static_loads: Equilibrium for loads that carry the model's weight)",
                Sig(sum.given_kg),
                Sig(100.0 * sum.gap()),
                if sum.given_kg > sum.mass_kg { "more" } else { "less" },
                Sig(sum.mass_kg)
            ),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The run-time path: derive the description.
    fn derived(v: &Vehicle, loads: Option<StaticLoads>) -> Result<LinearVehicle, ModelError> {
        let d = kane_core::derive(v)?;
        d.linear_vehicle_with(&d.defaults(), loads.unwrap_or(d.static_loads))
    }

    #[test]
    fn built_in_names_give_the_derived_numbers() {
        for name in vehicles::names() {
            let v = description(name).unwrap();
            for loads in [
                None,
                Some(StaticLoads::Given),
                Some(StaticLoads::Equilibrium),
            ] {
                match (linear(name, loads), derived(&v, loads)) {
                    (Ok(a), Ok(b)) => assert!(a == b, "{name} ({loads:?})"),
                    (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                    (a, b) => panic!("{name} ({loads:?}): {:?} vs {:?}", a.is_ok(), b.is_ok()),
                }
            }
        }
    }

    #[test]
    fn given_loads_a_few_percent_off_the_mass_are_warned_not_refused() {
        // The paper's SA6: its Table 1 loads and its Table 2 masses differ by 1.7 %, more than
        // the 1 % of a weighbridge: it runs, with a warning naming the field.
        let v = description("sa6").unwrap();
        let gap = v.given_load_sum().unwrap().gap();
        assert!((gap - 0.017).abs() < 0.0005, "SA6 gap {gap}");
        let (_, loads, w) = resolve_with_warnings("sa6", Some(StaticLoads::Given)).unwrap();
        assert_eq!(loads, StaticLoads::Given);
        assert_eq!(w.len(), 1, "{w:?}");
        assert_eq!(w[0].subject, "vehicle `sa6`: axle_loads_kg");
        assert!(w[0].message.contains("1.7"), "{}", w[0].message);
        // With its own equilibrium loads nothing is suspect.
        let (_, _, w) = resolve_with_warnings("sa6", Some(StaticLoads::Equilibrium)).unwrap();
        assert!(w.is_empty(), "{w:?}");
    }

    #[test]
    fn built_in_names_warn_as_their_parsed_descriptions() {
        // The compiled load sums give the warnings the description itself gives.
        for name in vehicles::names() {
            let v = description(name).unwrap();
            for loads in [StaticLoads::Given, StaticLoads::Equilibrium] {
                let Ok((_, _, got)) = resolve_with_warnings(name, Some(loads)) else {
                    continue; // no given loads to run with
                };
                assert_eq!(got, warnings(&v, loads), "{name} ({loads:?})");
            }
        }
    }

    #[test]
    fn files_and_b_trains_are_derived() {
        // A description file: the built-in's own RON twin, read and derived.
        let file = format!("{}/../vehicles/ron/sa5.ron", env!("CARGO_MANIFEST_DIR"));
        assert_eq!(
            linear(&file, None).unwrap(),
            linear("sa5", None).unwrap(),
            "the file and the compiled type"
        );
        let b = linear("b-train-4", None).unwrap();
        assert_eq!(b.ndof(), 5 + 4 * 4);
        assert!(matches!(
            linear("no-such-vehicle", None),
            Err(VehicleError::Model(_))
        ));
        assert!(matches!(
            linear("/no/such/file.ron", None),
            Err(VehicleError::Read(_))
        ));
    }
}
