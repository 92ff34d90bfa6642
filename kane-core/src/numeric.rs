//! Numeric linear vehicle models: the hand-off from the symbolic engine to any simulator.
//!
//! A [`LinearVehicle`] is the linearized vehicle (pitch-plane, or with roll) about its static equilibrium:
//!
//! ```text
//! M q'' + C q' + K q = sum_i g_i (k_i w_i + c_i w_i')
//! ```
//!
//! where `q` are the independent coordinates (displacements positive **upward**, pitch positive
//! nose-down, roll right side down, SI units and radians), `w_i` is the elevation of the surface under tyre `i`
//! (road profile plus bridge deflection, positive upward, measured from the static reference)
//! and `g_i` is the tyre's [`Tyre::coupling`] row: the tyre-top displacement is `g_i . q`.
//! The tyre springs are already inside `K` and `C` (as `k_i g_i g_i^T`).
//!
//! The force that tyre `i` puts on the deck, compression positive, is
//! `W_i + k_i (w_i - g_i.q) + c_i (w_i' - g_i.q')`, with `W_i` the static load.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use serde::{Deserialize, Serialize};

use crate::lower::{Derivation, OutputLayout};
use crate::model::{ModelError, StaticLoads, Vehicle};

/// One tyre (or group of tyres on one axle) in contact with the road.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tyre {
    /// Name of the axle this tyre belongs to.
    pub axle: String,
    /// Index of the DOF that is the tyre top, when the tyre hangs under one DOF (an axle mass);
    /// `None` when the tyre sits directly under a body point (a combination of DOFs).
    pub dof: Option<usize>,
    /// Tyre-top displacement as a combination of the DOFs: `z_top = coupling . q`.
    pub coupling: Vec<f64>,
    /// Distance behind the front axle, in m (0 for the front axle, positive rearwards).
    pub offset_m: f64,
    /// Lateral position from the vehicle's centre line, m, positive to the left: `+-track/2`
    /// for the wheels of a tracked axle, 0 for a pitch-plane tyre (and in documents written
    /// before it existed).
    #[serde(default)]
    pub lateral_m: f64,
    /// Tyre vertical stiffness, N/m.
    pub tyre_stiffness: f64,
    /// Tyre vertical damping, N s/m.
    pub tyre_damping: f64,
    /// Static wheel force on the road, N (compression positive).
    pub static_load_n: f64,
}

impl Tyre {
    /// The axle's name, with the side for a wheel of a tracked axle (`steer.left`,
    /// `steer.right`, by the sign of [`Tyre::lateral_m`]): unique per tyre, for column names.
    pub fn label(&self) -> String {
        match self.lateral_m.total_cmp(&0.0) {
            std::cmp::Ordering::Greater => format!("{}.left", self.axle),
            std::cmp::Ordering::Less => format!("{}.right", self.axle),
            std::cmp::Ordering::Equal => self.axle.clone(),
        }
    }
}

/// A linear vehicle model ready to be coupled to a structure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearVehicle {
    /// Model name.
    pub name: String,
    /// Names of the independent coordinates, in matrix order (e.g. `tractor.bounce`).
    pub dofs: Vec<String>,
    /// Mass matrix, SI.
    pub mass: DMatrix<f64>,
    /// Damping matrix, SI (tyre damping included).
    pub damping: DMatrix<f64>,
    /// Stiffness matrix, SI (tyre stiffness included).
    pub stiffness: DMatrix<f64>,
    /// One entry per tyre, front to rear (`contacts` in files written before 0.2).
    #[serde(alias = "contacts")]
    pub tyres: Vec<Tyre>,
}

pub use crate::error::NumericError;

/// Natural frequencies and mass-normalized mode shapes.
#[derive(Clone, Debug)]
pub struct Modes {
    /// Undamped natural frequencies, Hz, ascending.
    pub frequencies_hz: Vec<f64>,
    /// Mode shapes as columns, mass-normalized (`phi^T M phi = I`), same order.
    pub shapes: DMatrix<f64>,
}

impl LinearVehicle {
    /// Number of degrees of freedom.
    pub fn ndof(&self) -> usize {
        self.dofs.len()
    }

    /// Sum of the static wheel forces, N.
    pub fn total_static_load(&self) -> f64 {
        self.tyres.iter().map(|c| c.static_load_n).sum()
    }

    /// Check sizes, finiteness, and that `M` is positive definite and `K` is not singular.
    pub fn validate(&self) -> Result<(), NumericError> {
        self.checked_modes().map(|_| ())
    }

    /// [`LinearVehicle::validate`], returning the [`LinearVehicle::modes`] the check solves for,
    /// for a caller that needs them too (the eigenproblem is solved once).
    pub fn checked_modes(&self) -> Result<Modes, NumericError> {
        let n = self.ndof();
        for (name, m) in [
            ("mass", &self.mass),
            ("damping", &self.damping),
            ("stiffness", &self.stiffness),
        ] {
            if m.nrows() != n || m.ncols() != n {
                return Err(NumericError::Shape {
                    name,
                    rows: m.nrows(),
                    cols: m.ncols(),
                    n,
                });
            }
            for row in 0..n {
                for col in 0..n {
                    if !m[(row, col)].is_finite() {
                        return Err(NumericError::NonFinite { name, row, col });
                    }
                }
            }
        }
        for c in &self.tyres {
            if c.coupling.len() != n {
                return Err(NumericError::TyreShape {
                    axle: c.axle.clone(),
                    len: c.coupling.len(),
                    n,
                });
            }
        }
        self.modes()
    }

    /// Solve the generalized symmetric eigenproblem `K phi = omega^2 M phi`.
    pub fn modes(&self) -> Result<Modes, NumericError> {
        let l = self
            .mass
            .clone()
            .cholesky()
            .ok_or(NumericError::MassNotPositiveDefinite)?;
        let l_inv = l
            .l()
            .try_inverse()
            .ok_or(NumericError::MassNotPositiveDefinite)?;
        let a = &l_inv * &self.stiffness * l_inv.transpose();
        let a = (&a + a.transpose()) * 0.5;
        let eig = SymmetricEigen::new(a);
        let mut order: Vec<usize> = (0..self.ndof()).collect();
        order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let scale = self.stiffness.amax().max(1.0) / self.mass.amax().max(1e-300);
        let mut frequencies_hz = Vec::with_capacity(order.len());
        let mut shapes = DMatrix::zeros(self.ndof(), self.ndof());
        for (k, &i) in order.iter().enumerate() {
            let lambda = eig.eigenvalues[i];
            let phi: DVector<f64> = l_inv.transpose() * eig.eigenvectors.column(i);
            if lambda <= 1e-9 * scale {
                let dof = phi.iamax();
                return Err(NumericError::Mechanism {
                    dof: self.dofs[dof].clone(),
                });
            }
            frequencies_hz.push(lambda.sqrt() / (2.0 * std::f64::consts::PI));
            shapes.set_column(k, &phi);
        }
        Ok(Modes {
            frequencies_hz,
            shapes,
        })
    }

    /// The tyre-input matrices `(K_w, C_w)`: column `i` is `g_i k_i` and `g_i c_i`, so that the
    /// vehicle's right-hand side is `K_w w + C_w w'`.
    pub fn input_matrices(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.ndof();
        let mut kw = DMatrix::zeros(n, self.tyres.len());
        let mut cw = DMatrix::zeros(n, self.tyres.len());
        for (i, c) in self.tyres.iter().enumerate() {
            for j in 0..n {
                kw[(j, i)] = c.coupling[j] * c.tyre_stiffness;
                cw[(j, i)] = c.coupling[j] * c.tyre_damping;
            }
        }
        (kw, cw)
    }

    /// The documented JSON exchange form (see `docs/json.md`): `dofs`, `mass`, `damping`,
    /// `stiffness` as row-major arrays of arrays, and `tyres`.
    pub fn to_json_value(&self) -> JsonVehicle {
        self.exchange_form()
    }

    /// The vehicle document: [`LinearVehicle::to_json_value`] with its `schema`.
    pub fn to_json_document(&self) -> VehicleDocument {
        VehicleDocument {
            schema: VEHICLE_SCHEMA,
            vehicle: self.exchange_form(),
        }
    }

    fn exchange_form(&self) -> JsonVehicle {
        let rows = |m: &DMatrix<f64>| -> Vec<Vec<f64>> {
            (0..m.nrows())
                .map(|r| (0..m.ncols()).map(|c| m[(r, c)]).collect())
                .collect()
        };
        JsonVehicle {
            name: self.name.clone(),
            dofs: self.dofs.clone(),
            mass: rows(&self.mass),
            damping: rows(&self.damping),
            stiffness: rows(&self.stiffness),
            tyres: self.tyres.clone(),
        }
    }
}

/// The `schema` of the vehicle document ([`LinearVehicle::to_json_document`]; docs/json.md,
/// docs/schemas/vehicle.schema.json): its number changes when a key is removed, renamed or
/// changes meaning.
pub const VEHICLE_SCHEMA: &str = "kane-vbi/vehicle/1";

/// The vehicle JSON document that every front end writes (`vbi vehicle matrices --json`,
/// `vbi vehicle export --format json`, the Python package): the exchange form with its
/// `schema` first.
#[derive(Clone, Debug, Serialize)]
pub struct VehicleDocument {
    /// [`VEHICLE_SCHEMA`].
    pub schema: &'static str,
    /// The exchange form.
    #[serde(flatten)]
    pub vehicle: JsonVehicle,
}

/// Serializable exchange form of a [`LinearVehicle`] (row-major nested arrays).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JsonVehicle {
    /// Model name.
    pub name: String,
    /// DOF names.
    pub dofs: Vec<String>,
    /// Mass matrix rows.
    pub mass: Vec<Vec<f64>>,
    /// Damping matrix rows.
    pub damping: Vec<Vec<f64>>,
    /// Stiffness matrix rows.
    pub stiffness: Vec<Vec<f64>>,
    /// Tyres, front to rear (`contacts` in files written before 0.2).
    #[serde(alias = "contacts")]
    pub tyres: Vec<Tyre>,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_dof() -> LinearVehicle {
        // Quarter car: body (index 0) on suspension, axle (index 1) on tyre.
        let (mb, ma, ks, kt) = (400.0, 40.0, 2.0e4, 2.0e5);
        LinearVehicle {
            name: "quarter".into(),
            dofs: vec!["body".into(), "axle".into()],
            mass: DMatrix::from_row_slice(2, 2, &[mb, 0.0, 0.0, ma]),
            damping: DMatrix::zeros(2, 2),
            stiffness: DMatrix::from_row_slice(2, 2, &[ks, -ks, -ks, ks + kt]),
            tyres: vec![Tyre {
                axle: "axle".into(),
                dof: Some(1),
                coupling: vec![0.0, 1.0],
                offset_m: 0.0,
                lateral_m: 0.0,
                tyre_stiffness: kt,
                tyre_damping: 0.0,
                static_load_n: (mb + ma) * 9.81,
            }],
        }
    }

    #[test]
    fn quarter_car_frequencies_match_the_closed_form() {
        // det(K - w^2 M) = 0 for the 2x2 case, solved by hand:
        // mb ma w^4 - (mb (ks+kt) + ma ks) w^2 + ks kt = 0.
        let v = two_dof();
        let (mb, ma, ks, kt) = (400.0f64, 40.0f64, 2.0e4f64, 2.0e5f64);
        let b = mb * (ks + kt) + ma * ks;
        let disc = (b * b - 4.0 * mb * ma * ks * kt).sqrt();
        let w1 = ((b - disc) / (2.0 * mb * ma)).sqrt() / (2.0 * std::f64::consts::PI);
        let w2 = ((b + disc) / (2.0 * mb * ma)).sqrt() / (2.0 * std::f64::consts::PI);
        let modes = v.modes().unwrap();
        approx::assert_relative_eq!(modes.frequencies_hz[0], w1, max_relative = 1e-12);
        approx::assert_relative_eq!(modes.frequencies_hz[1], w2, max_relative = 1e-12);
        let orth = modes.shapes.transpose() * &v.mass * &modes.shapes;
        approx::assert_relative_eq!(orth, DMatrix::identity(2, 2), epsilon = 1e-10);
    }

    #[test]
    fn singular_stiffness_names_the_free_dof() {
        let mut v = two_dof();
        v.stiffness = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.0, 1.0e5]);
        assert_eq!(
            v.validate(),
            Err(NumericError::Mechanism { dof: "body".into() })
        );
    }
}

/// Names that go with a derivation's numeric outputs (see
/// [`OutputLayout`]). Generated code holds one as a `static`.
#[derive(Copy, Clone, Debug)]
pub struct VehicleLayout<'a> {
    /// Model name.
    pub name: &'a str,
    /// DOF names.
    pub dofs: &'a [&'a str],
    /// Per tyre (axle declaration order, a tracked axle's left wheel then its right): axle
    /// name and its DOF, if suspended.
    pub axles: &'a [(&'a str, Option<usize>)],
}

/// Build a [`LinearVehicle`] from evaluated outputs: matrices, tyre couplings (`K_w` column over
/// `k_t`), tyres sorted front to rear with offsets behind the front axle (a tracked axle's left
/// wheel before its right), and static loads
/// from the chosen source. Shared by the run-time path and macro-generated code, so both give
/// the same vehicle from the same numbers.
pub fn assemble(
    layout: &VehicleLayout<'_>,
    out: &[f64],
    loads: StaticLoads,
) -> Result<LinearVehicle, NumericError> {
    let n = layout.dofs.len();
    let nc = layout.axles.len();
    let shape = OutputLayout { n, nc };
    assert_eq!(
        out.len(),
        shape.len(),
        "output vector does not match the layout"
    );
    let mut at = 0;
    let mut take = |len: usize| {
        let s = &out[at..at + len];
        at += len;
        s
    };
    let mass = DMatrix::from_row_slice(n, n, take(n * n));
    let damping = DMatrix::from_row_slice(n, n, take(n * n));
    let stiffness = DMatrix::from_row_slice(n, n, take(n * n));
    let kw = DMatrix::from_row_slice(n, nc, take(n * nc));
    let _cw = DMatrix::from_row_slice(n, nc, take(n * nc));
    let f0 = DVector::from_row_slice(take(n));
    let x = take(nc).to_vec();
    let kt = take(nc).to_vec();
    let ct = take(nc).to_vec();
    let given = take(nc).to_vec();
    let lateral = take(nc).to_vec();
    let g = take(1)[0];
    let mut v = LinearVehicle {
        name: layout.name.to_string(),
        dofs: layout.dofs.iter().map(|s| s.to_string()).collect(),
        mass,
        damping,
        stiffness,
        tyres: Vec::new(),
    };
    let front = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut tyres: Vec<Tyre> = (0..nc)
        .map(|i| Tyre {
            axle: layout.axles[i].0.to_string(),
            dof: layout.axles[i].1,
            coupling: (0..n).map(|j| kw[(j, i)] / kt[i]).collect(),
            offset_m: front - x[i],
            lateral_m: lateral[i],
            tyre_stiffness: kt[i],
            tyre_damping: ct[i],
            static_load_n: 0.0,
        })
        .collect();
    // Validate before solving for the static deflection (a mechanism has no equilibrium).
    v.tyres = tyres.clone();
    v.validate()?;
    match loads {
        StaticLoads::Given => {
            for (c, kg) in tyres.iter_mut().zip(&given) {
                c.static_load_n = kg * g;
            }
        }
        StaticLoads::Equilibrium => {
            let qs = v
                .stiffness
                .clone()
                .lu()
                .solve(&f0)
                .ok_or(NumericError::Mechanism {
                    dof: v.dofs[0].clone(),
                })?;
            for (i, c) in tyres.iter_mut().enumerate() {
                // Tyre compression at w = 0 is -(g_i . q_s); the force is k_t times that.
                c.static_load_n = -(kw.column(i).dot(&qs));
            }
        }
    }
    tyres.sort_by(|a, b| a.offset_m.total_cmp(&b.offset_m));
    v.tyres = tyres;
    Ok(v)
}

/// A vehicle model known at compile time, as generated by `kane_derive::vehicle!`, so that
/// simulators can be generic over declared vehicles. The generated type also has inherent
/// items with fixed sizes (`mass(&Params) -> SMatrix<f64, DOF, DOF>` and so on).
pub trait VehicleModel {
    /// The parameter values (serde; `Default` gives the declared values).
    type Params: Clone + Default + std::fmt::Debug;
    /// Model name (as in the RON description and the registry).
    const NAME: &'static str;
    /// Number of degrees of freedom.
    const DOF: usize;
    /// Number of tyres.
    const TYRES: usize;
    /// The description's static-load choice.
    const STATIC_LOADS: StaticLoads;
    /// DOF names, in matrix order.
    fn dof_names() -> &'static [&'static str];
    /// Parameter values in [`Derivation::parameters`](crate::lower::Derivation::parameters)
    /// order (the run-time tape's input order).
    fn parameter_values(p: &Self::Params) -> Vec<f64>;
    /// Every numeric output in [`OutputLayout`] order (`M`, `C`,
    /// `K`, `K_w`, `C_w`, `f_0`, tyre positions, stiffnesses, dampings, given loads, `g`): the
    /// same numbers as the run-time tape's outputs.
    fn output_values(p: &Self::Params) -> Vec<f64>;
    /// The numeric linear vehicle with a chosen static-load source.
    fn linear_with(p: &Self::Params, loads: StaticLoads) -> Result<LinearVehicle, ModelError>;
    /// The numeric linear vehicle with the description's static-load choice.
    fn linear(p: &Self::Params) -> Result<LinearVehicle, ModelError> {
        Self::linear_with(p, Self::STATIC_LOADS)
    }
    /// The description (write it with [`Vehicle::to_ron`](crate::model::Vehicle::to_ron)).
    fn model() -> Vehicle;
}

// Evaluation of a derivation sits here, above lowering, so that lowering never depends on
// the numeric layer.
impl Derivation {
    /// The numeric linear vehicle at the default parameter values, with the description's
    /// static-load choice.
    pub fn linear_vehicle(&self) -> Result<LinearVehicle, ModelError> {
        self.linear_vehicle_with(&self.defaults(), self.static_loads)
    }

    /// The numeric linear vehicle at given parameter values and static-load choice.
    pub fn linear_vehicle_with(
        &self,
        values: &[f64],
        loads: StaticLoads,
    ) -> Result<LinearVehicle, ModelError> {
        if loads == StaticLoads::Given && !self.has_given_loads() {
            return Err(ModelError::NoGivenLoads {
                vehicle: self.name.clone(),
            });
        }
        let outputs = self.tape.eval(values);
        let dofs: Vec<&str> = self.dofs.iter().map(String::as_str).collect();
        let axles: Vec<(&str, Option<usize>)> = self
            .tyres
            .iter()
            .map(|c| (c.axle.as_str(), c.dof))
            .collect();
        assemble(
            &VehicleLayout {
                name: &self.name,
                dofs: &dofs,
                axles: &axles,
            },
            &outputs,
            loads,
        )
        .map_err(|source| ModelError::Numeric {
            vehicle: self.name.clone(),
            source,
        })
    }
}

impl Vehicle {
    /// Derive and evaluate at the default parameter values (a shorthand for
    /// [`derive()`](crate::derive) + [`Derivation::linear_vehicle`]).
    pub fn linear(&self) -> Result<LinearVehicle, ModelError> {
        crate::lower::derive(self)?.linear_vehicle()
    }
}
