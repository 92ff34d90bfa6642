//! A vehicle named on a command line, in a scenario or in a study: a path to a RON description,
//! or the name of a built-in model, turned into the [`LinearVehicle`] the solver takes.
//!
//! This is the one place that resolves such names, so the command line, the studies, the tests
//! and another simulator that embeds the solver all get the same matrices from the same text.

use std::path::Path;

use kane_core::numeric::LinearVehicle;
use kane_core::{ModelError, StaticLoads, Vehicle};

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
/// ([`vehicles::Builtin::linear`]); a file, or `b-train-<n>`, is derived at run time. Both
/// give the same numbers for the same description.
pub fn linear(spec: &str, loads: Option<StaticLoads>) -> Result<LinearVehicle, VehicleError> {
    Ok(resolve(spec, loads)?.0)
}

/// [`linear`], with the static loads the model carries (`loads`, or the description's own
/// choice when `None`), from one reading of the description.
pub fn resolve(
    spec: &str,
    loads: Option<StaticLoads>,
) -> Result<(LinearVehicle, StaticLoads), VehicleError> {
    if !is_file(spec)
        && let Some(b) = vehicles::builtin(spec)
    {
        let loads = loads.unwrap_or(b.static_loads());
        return Ok((b.linear(Some(loads))?, loads));
    }
    let v = description(spec)?;
    let d = kane_core::derive(&v)?;
    let loads = loads.unwrap_or(d.static_loads);
    Ok((d.linear_vehicle_with(&d.defaults(), loads)?, loads))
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
