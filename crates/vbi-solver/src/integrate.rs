//! Newmark-beta integration of the coupled system, step by step.
//!
//! Two steppers with one interface ([`Stepper`]):
//!
//! - [`FastStepper`]: exploits the structure. Each step solves one dense system of the size of
//!   the number of tyres `T` (the rank of the contact coupling), whatever the number of spans
//!   and modes. With `K0 = K_v + a0 M_v + a1 C_v - G A G^T` (the vehicle without its tyres,
//!   constant), `A = diag(k_i + a1 c_i)`, `D = diag(omega_j^2 + a0 + a1 2 zeta_j omega_j)` (the
//!   diagonal modal blocks) and `S = N^T D^-1 N` (tyre-to-tyre bridge flexibility, nonzero only
//!   between tyres on the same span), the Newmark equations reduce exactly to
//!
//!   ```text
//!   (A^-1 + G^T K0^-1 G + S) p = N^T D^-1 f_b - G^T K0^-1 f_v
//!   q = K0^-1 (f_v + G p),   eta = D^-1 (f_b - N p)
//!   ```
//!
//!   where `p` are the incremental tyre forces and `f_v`, `f_b` the Newmark right-hand sides.
//!   `A^-1 + G^T K0^-1 G` and `K0^-1` are precomputed; per step the cost is `O(n_v^2 + T^2 m +
//!   T^3 + N m)` flops and no allocation. Spans not under a tyre evolve as free diagonal modal
//!   oscillators; spans not yet reached are skipped (exactly at rest).
//! - [`DenseStepper`]: the plain reference. Assembles the whole coupled `(M, C, K, F)` with
//!   faer every step and factors the full effective stiffness: `O((n_v + N m)^3)` per step.
//!
//! Both advance the same unknowns `u = [q; eta_1; ...; eta_N]` and agree to round-off.

// The kernels index several parallel arrays with one loop variable; iterator chains would
// hide the algebra.
#![allow(clippy::needless_range_loop)]

use faer::linalg::solvers::Solve;
use nalgebra::DMatrix;

use crate::coupling::CoupledSystem;

/// Newmark-beta parameters.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Newmark {
    /// `beta` (1/4 for average acceleration).
    pub beta: f64,
    /// `gamma` (1/2 for no numerical damping).
    pub gamma: f64,
}

impl Default for Newmark {
    /// Average acceleration: unconditionally stable, no numerical damping.
    fn default() -> Self {
        Newmark {
            beta: 0.25,
            gamma: 0.5,
        }
    }
}

impl Newmark {
    /// Unconditionally stable when `gamma >= 1/2` and `2 beta >= gamma`.
    pub fn unconditionally_stable(&self) -> bool {
        self.gamma >= 0.5 && 2.0 * self.beta >= self.gamma
    }

    /// Critical `omega dt` for conditionally stable parameters: `1 / sqrt(gamma/2 - beta)`.
    pub fn critical_omega_dt(&self) -> f64 {
        if self.unconditionally_stable() {
            f64::INFINITY
        } else {
            1.0 / (self.gamma / 2.0 - self.beta).sqrt()
        }
    }
}

/// Why integration cannot start or cannot go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    /// Bad Newmark parameters.
    #[error("field `{field}` = {value}: {reason}")]
    Parameter {
        /// Field name (`beta`, `gamma`, `dt`).
        field: &'static str,
        /// Value given.
        value: f64,
        /// Why it is rejected.
        reason: String,
    },
    /// The solution became non-finite.
    #[error(
        "the solution became non-finite at t = {time:.6} s (step {step}); reduce `dt` or check the model"
    )]
    NonFinite {
        /// Time, s.
        time: f64,
        /// Step index.
        step: usize,
    },
    /// The solution grew beyond any physical bound.
    #[error(
        "the solution diverged at t = {time:.6} s (step {step}): |{what}| = {value:e}; reduce `dt` or check the model"
    )]
    Diverged {
        /// Time, s.
        time: f64,
        /// Step index.
        step: usize,
        /// Which quantity.
        what: &'static str,
        /// Its magnitude.
        value: f64,
    },
    /// The effective matrix of a step is not positive definite (a bad model).
    #[error("the effective system at t = {time:.6} s is not positive definite")]
    NotPositiveDefinite {
        /// Time, s.
        time: f64,
    },
}

/// Vehicle displacements above this (m or rad) mean the run has diverged.
pub const DIVERGENCE_BOUND: f64 = 100.0;

/// Fraction of the governing period used by the default time step.
pub const DEFAULT_DT_FRACTION: f64 = 0.05;
/// Largest accepted fraction of the governing period for a user time step.
pub const MAX_DT_FRACTION: f64 = 0.25;

/// The frequency (Hz) that governs the time step: the largest of the highest vehicle frequency,
/// the third (or highest retained, if fewer) mode of any span, and the frequency at which the
/// tyres meet the shortest roughness wavelength (`v n_max`). Modes above the third are kept
/// stable by average acceleration and their static part is exact in the mode-acceleration
/// moment, so they do not govern accuracy.
pub fn governing_frequency(sys: &CoupledSystem) -> f64 {
    let fb = sys
        .viaduct
        .spans
        .iter()
        .map(|s| s.frequency_hz(s.modes().min(3)))
        .fold(0.0, f64::max);
    let fr = sys
        .profile
        .max_spatial_frequency()
        .map_or(0.0, |n| n * sys.speed);
    sys.vehicle_max_frequency().max(fb).max(fr)
}

/// Upper bound of the default time step, s: keeps the sampling error of the peak (the vehicle
/// moves `v dt` between samples) below about 3e-4 in DAF at highway speeds
/// (docs/validation.md).
pub const DEFAULT_DT_MAX: f64 = 1.0e-3;

/// Default time step, s: `min(0.05 / f_c, 1 ms)` (at least 20 steps per period of the governing
/// frequency, see [`governing_frequency`]).
pub fn default_dt(sys: &CoupledSystem) -> f64 {
    (DEFAULT_DT_FRACTION / governing_frequency(sys)).min(DEFAULT_DT_MAX)
}

/// Check `dt` and the Newmark parameters: `dt` positive, at most `0.25 / f_c` (at least 4 steps
/// per governing period), and within the stability limit of conditionally stable parameters for
/// the highest frequency of the whole system.
pub fn check_parameters(
    sys: &CoupledSystem,
    nm: &Newmark,
    dt: f64,
) -> Result<(), IntegrationError> {
    let bad = |field, value, reason: String| IntegrationError::Parameter {
        field,
        value,
        reason,
    };
    if !(nm.gamma.is_finite() && nm.gamma >= 0.5) {
        return Err(bad(
            "gamma",
            nm.gamma,
            "must be at least 1/2 (smaller values amplify)".into(),
        ));
    }
    if !(nm.beta.is_finite() && nm.beta > 0.0 && nm.beta <= 0.5) {
        return Err(bad("beta", nm.beta, "must lie in (0, 1/2]".into()));
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(bad("dt", dt, "must be positive and finite".into()));
    }
    let fc = governing_frequency(sys);
    if dt > MAX_DT_FRACTION / fc {
        return Err(bad(
            "dt",
            dt,
            format!(
                "too large for the frequencies involved: at most {:.3e} s (a quarter period of {fc:.2} Hz)",
                MAX_DT_FRACTION / fc
            ),
        ));
    }
    let wmax = 2.0
        * std::f64::consts::PI
        * sys
            .viaduct
            .spans
            .iter()
            .map(|s| s.frequency_hz(s.modes()))
            .fold(sys.vehicle_max_frequency(), f64::max);
    if wmax * dt >= nm.critical_omega_dt() {
        return Err(bad(
            "dt",
            dt,
            format!(
                "beyond the stability limit of beta = {}, gamma = {} for {:.1} Hz: at most {:.3e} s",
                nm.beta,
                nm.gamma,
                wmax / (2.0 * std::f64::consts::PI),
                nm.critical_omega_dt() / wmax
            ),
        ));
    }
    let steps = sys.duration() / dt;
    if steps > 5.0e8 {
        return Err(bad("dt", dt, format!("gives {steps:.2e} steps; too many")));
    }
    Ok(())
}

/// A view of the state after a step. `u = [q; eta_1; ...; eta_N]`.
#[derive(Clone, Copy, Debug)]
pub struct State<'a> {
    /// Time, s.
    pub time: f64,
    /// Step index (0 = initial state).
    pub step: usize,
    /// Displacements.
    pub u: &'a [f64],
    /// Velocities.
    pub v: &'a [f64],
    /// Accelerations.
    pub a: &'a [f64],
    /// Tyre forces on the deck (compression positive), N; the static load on rigid ground.
    pub contact_forces: &'a [f64],
    /// Global tyre positions, m.
    pub contact_x: &'a [f64],
    /// Span under each tyre, or [`OFF_BRIDGE`].
    pub contact_span: &'a [usize],
    /// Which spans have been reached (spans not yet reached are exactly at rest).
    pub span_active: &'a [bool],
}

/// Marker in [`State::contact_span`] for a tyre off the bridge.
pub const OFF_BRIDGE: usize = usize::MAX;

/// Marker of a coupling row that is not a unit vector.
const DENSE: usize = usize::MAX;

/// Step-by-step interface shared by the structured and the dense stepper, for other
/// simulators that drive the coupled system themselves.
pub trait Stepper {
    /// Advance one time step.
    fn step(&mut self) -> Result<(), IntegrationError>;
    /// The current state.
    fn state(&self) -> State<'_>;
    /// Time step, s.
    fn dt(&self) -> f64;
    /// Stop integrating span `k` (no tyre on it, and the caller no longer needs its response):
    /// its state is frozen and reported inactive. Returns false when the stepper cannot (the
    /// dense reference integrates everything).
    fn retire_span(&mut self, k: usize) -> bool {
        let _ = k;
        false
    }
}

/// Newmark integration constants.
#[derive(Clone, Copy, Debug)]
struct Consts {
    dt: f64,
    beta: f64,
    gamma: f64,
    a0: f64,
    a1: f64,
}

impl Consts {
    fn new(nm: &Newmark, dt: f64) -> Consts {
        Consts {
            dt,
            beta: nm.beta,
            gamma: nm.gamma,
            a0: 1.0 / (nm.beta * dt * dt),
            a1: nm.gamma / (nm.beta * dt),
        }
    }
}

/// Common state storage of both steppers.
#[derive(Clone, Debug)]
struct Common {
    c: Consts,
    time: f64,
    step: usize,
    u: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    force: Vec<f64>,
    cx: Vec<f64>,
    cspan: Vec<usize>,
    active: Vec<bool>,
}

impl Common {
    fn new(sys: &CoupledSystem, nm: &Newmark, dt: f64) -> Result<Common, IntegrationError> {
        check_parameters(sys, nm, dt)?;
        let n = sys.total_dofs();
        let mut u = vec![0.0; n];
        u[..sys.vehicle_dofs()].copy_from_slice(&sys.initial_vehicle_displacement());
        let t = sys.tyres();
        let mut me = Common {
            c: Consts::new(nm, dt),
            time: 0.0,
            step: 0,
            u,
            v: vec![0.0; n],
            a: vec![0.0; n],
            force: vec![0.0; t],
            cx: vec![0.0; t],
            cspan: vec![OFF_BRIDGE; t],
            active: vec![false; sys.viaduct.len()],
        };
        // Initial tyre forces: static equilibrium, bridge at rest (tyres on a rigid approach).
        for i in 0..t {
            me.cx[i] = sys.tyre_position(i, 0.0);
            me.force[i] = sys.vehicle.contacts[i].static_load_n;
            if let Some((s, _)) = sys.viaduct.locate(me.cx[i]) {
                me.cspan[i] = s;
                me.active[s] = true;
            }
        }
        Ok(me)
    }

    fn state(&self) -> State<'_> {
        State {
            time: self.time,
            step: self.step,
            u: &self.u,
            v: &self.v,
            a: &self.a,
            contact_forces: &self.force,
            contact_x: &self.cx,
            contact_span: &self.cspan,
            span_active: &self.active,
        }
    }

    fn check(&self, nv: usize) -> Result<(), IntegrationError> {
        let s: f64 = self.u.iter().sum::<f64>() + self.force.iter().sum::<f64>();
        if !s.is_finite() {
            return Err(IntegrationError::NonFinite {
                time: self.time,
                step: self.step,
            });
        }
        let qmax = self.u[..nv].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if qmax > DIVERGENCE_BOUND {
            return Err(IntegrationError::Diverged {
                time: self.time,
                step: self.step,
                what: "vehicle displacement",
                value: qmax,
            });
        }
        Ok(())
    }
}

/// The structured stepper (see the module docs). Preallocates everything at construction.
#[derive(Clone, Debug)]
pub struct FastStepper<'s> {
    sys: &'s CoupledSystem,
    st: Common,
    nv: usize,
    nt: usize,
    /// Modal offsets of spans in `u`.
    offs: Vec<usize>,
    /// Per mode over all spans: `1/D_j`, `2 zeta_j omega_j`.
    dinv: Vec<f64>,
    cb: Vec<f64>,
    /// `K0^-1 (a0 M + a1 C)` and `K0^-1 C`, column-major `nv x nv`.
    qa: Vec<f64>,
    qc: Vec<f64>,
    /// `Y = K0^-1 G` stored per tyre: `y[i*nv..]` is column `i`.
    y: Vec<f64>,
    /// Coupling rows `g_i`, `nt x nv`.
    g: Vec<f64>,
    /// `P = A^-1 + G^T K0^-1 G`, `nt x nt`.
    p0: Vec<f64>,
    kt: Vec<f64>,
    ct: Vec<f64>,
    w: Vec<f64>,
    offset: Vec<f64>,
    /// Index of the single unit entry of `g_i`, or [`DENSE`] when `g_i` is a combination.
    gunit: Vec<usize>,
    /// Per span: `sin`, `cos` of the phase advance `pi v dt / L` per step.
    rot_s: Vec<f64>,
    rot_c: Vec<f64>,
    // Workspace.
    maxm: usize,
    phi: Vec<f64>,
    /// `psi_i = D^-1 phi_i` on the tyre's span.
    psi: Vec<f64>,
    /// Accumulators of one row of `S`.
    acc: Vec<f64>,
    /// `sin`, `cos` of each tyre's phase on its span.
    sn: Vec<f64>,
    cs: Vec<f64>,
    /// Span whose phase `sn`, `cs` track (starts off the bridge: first step locates).
    tspan: Vec<usize>,
    /// Spans no longer integrated (see [`Stepper::retire_span`]).
    retired: Vec<bool>,
    r: Vec<f64>,
    rd: Vec<f64>,
    ut: Vec<f64>,
    vt: Vec<f64>,
    gb: Vec<f64>,
    d: Vec<f64>,
    rhs: Vec<f64>,
    e: Vec<f64>,
    qf: Vec<f64>,
}

impl<'s> FastStepper<'s> {
    /// Prepare a stepper for `sys` with time step `dt` (s), starting from static equilibrium.
    pub fn new(
        sys: &'s CoupledSystem,
        nm: Newmark,
        dt: f64,
    ) -> Result<FastStepper<'s>, IntegrationError> {
        let st = Common::new(sys, &nm, dt)?;
        let c = st.c;
        let nv = sys.vehicle_dofs();
        let nt = sys.tyres();
        let offs: Vec<usize> = (0..sys.viaduct.len()).map(|k| sys.span_offset(k)).collect();
        let mut dinv = Vec::with_capacity(sys.viaduct.total_modes());
        let mut cb = Vec::with_capacity(sys.viaduct.total_modes());
        for s in &sys.viaduct.spans {
            for j in 0..s.modes() {
                let cj = 2.0 * s.zeta[j] * s.omega[j];
                cb.push(cj);
                dinv.push(1.0 / (s.omega[j] * s.omega[j] + c.a0 + c.a1 * cj));
            }
        }
        let veh = &sys.vehicle;
        let mut k0 = &veh.stiffness + &veh.mass * c.a0 + &veh.damping * c.a1;
        let mut gm = DMatrix::zeros(nv, nt);
        for (i, ct) in veh.contacts.iter().enumerate() {
            let alpha = ct.tyre_stiffness + c.a1 * ct.tyre_damping;
            for a in 0..nv {
                gm[(a, i)] = ct.coupling[a];
                for b in 0..nv {
                    k0[(a, b)] -= alpha * ct.coupling[a] * ct.coupling[b];
                }
            }
        }
        let k0inv = k0
            .clone()
            .cholesky()
            .map(|ch| ch.inverse())
            .ok_or(IntegrationError::NotPositiveDefinite { time: 0.0 })?;
        let qa = &k0inv * (&veh.mass * c.a0 + &veh.damping * c.a1);
        let qc = &k0inv * &veh.damping;
        let ym = &k0inv * &gm;
        let mut p0 = gm.transpose() * &ym;
        for (i, ct) in veh.contacts.iter().enumerate() {
            p0[(i, i)] += 1.0 / (ct.tyre_stiffness + c.a1 * ct.tyre_damping);
        }
        let rowmajor = |m: &DMatrix<f64>| -> Vec<f64> {
            (0..m.nrows())
                .flat_map(|r| (0..m.ncols()).map(move |s| (r, s)))
                .map(|(r, s)| m[(r, s)])
                .collect()
        };
        let maxm = sys
            .viaduct
            .spans
            .iter()
            .map(|s| s.modes())
            .max()
            .unwrap_or(0);
        let n = sys.total_dofs();
        Ok(FastStepper {
            sys,
            nv,
            nt,
            offs,
            dinv,
            cb,
            qa: rowmajor(&qa.transpose()),
            qc: rowmajor(&qc.transpose()),
            y: rowmajor(&ym.transpose()),
            g: rowmajor(&gm.transpose()),
            p0: rowmajor(&p0),
            kt: veh.contacts.iter().map(|c| c.tyre_stiffness).collect(),
            ct: veh.contacts.iter().map(|c| c.tyre_damping).collect(),
            w: veh.contacts.iter().map(|c| c.static_load_n).collect(),
            offset: veh.contacts.iter().map(|c| c.offset_m).collect(),
            gunit: veh
                .contacts
                .iter()
                .map(|c| {
                    let ones: Vec<usize> = (0..nv).filter(|&a| c.coupling[a] != 0.0).collect();
                    if ones.len() == 1 && c.coupling[ones[0]] == 1.0 {
                        ones[0]
                    } else {
                        DENSE
                    }
                })
                .collect(),
            rot_s: sys
                .viaduct
                .spans
                .iter()
                .map(|s| (std::f64::consts::PI * sys.speed * dt / s.length()).sin())
                .collect(),
            rot_c: sys
                .viaduct
                .spans
                .iter()
                .map(|s| (std::f64::consts::PI * sys.speed * dt / s.length()).cos())
                .collect(),
            maxm,
            phi: vec![0.0; nt * maxm],
            psi: vec![0.0; nt * maxm],
            acc: vec![0.0; nt],
            sn: vec![0.0; nt],
            cs: vec![0.0; nt],
            tspan: vec![OFF_BRIDGE; nt],
            retired: vec![false; sys.viaduct.len()],
            r: vec![0.0; nt],
            rd: vec![0.0; nt],
            ut: vec![0.0; n],
            vt: vec![0.0; n],
            gb: vec![0.0; n],
            d: vec![0.0; nt],
            rhs: vec![0.0; nt],
            e: vec![0.0; nt * nt],
            qf: vec![0.0; nv],
            st,
        })
    }

    /// The coupled system being integrated.
    pub fn system(&self) -> &CoupledSystem {
        self.sys
    }

    /// Continue from `state`, taken from a run of a system with the same vehicle and time step
    /// whose first spans equal this system's (e.g. a longer viaduct, before any tyre has left
    /// the spans this system has): time, step, vehicle and modal displacements, velocities,
    /// accelerations, tyre forces and span activity are copied; the tyre phases are recomputed
    /// exactly at the next step. Used by `batch::prefix_viaducts`.
    pub fn set_state(&mut self, state: &State<'_>) -> Result<(), IntegrationError> {
        let (n, ns) = (self.st.u.len(), self.st.active.len());
        let bad = |reason: &str| IntegrationError::Parameter {
            field: "state",
            value: state.time,
            reason: reason.into(),
        };
        if state.u.len() < n || state.contact_forces.len() != self.nt {
            return Err(bad(
                "the state does not belong to a system with this vehicle and these spans",
            ));
        }
        if state
            .contact_span
            .iter()
            .any(|&s| s != OFF_BRIDGE && s >= ns)
        {
            return Err(bad("a tyre is on a span this system does not have"));
        }
        self.st.time = state.time;
        self.st.step = state.step;
        self.st.u.copy_from_slice(&state.u[..n]);
        self.st.v.copy_from_slice(&state.v[..n]);
        self.st.a.copy_from_slice(&state.a[..n]);
        self.st.force.copy_from_slice(state.contact_forces);
        self.st.cx.copy_from_slice(state.contact_x);
        self.st.cspan.copy_from_slice(state.contact_span);
        self.st.active.copy_from_slice(&state.span_active[..ns]);
        self.tspan.fill(OFF_BRIDGE);
        Ok(())
    }
}

impl Stepper for FastStepper<'_> {
    fn dt(&self) -> f64 {
        self.st.c.dt
    }

    fn retire_span(&mut self, k: usize) -> bool {
        if self.st.cspan.contains(&k) {
            return false;
        }
        self.st.active[k] = false;
        self.retired[k] = true;
        true
    }

    fn state(&self) -> State<'_> {
        self.st.state()
    }

    fn step(&mut self) -> Result<(), IntegrationError> {
        let sys = self.sys;
        let Consts {
            dt,
            beta,
            gamma,
            a0,
            a1,
        } = self.st.c;
        let (nv, nt, maxm) = (self.nv, self.nt, self.maxm);
        let t1 = (self.st.step + 1) as f64 * dt;
        let xf = sys.start_x + sys.speed * t1;

        // 1. Contact geometry and road input at t_{n+1}. A tyre that stays on its span
        //    advances its phase theta = pi x / L by a fixed rotation (no trigonometry); on
        //    entering a span the phase is set exactly.
        for i in 0..nt {
            let x = xf - self.offset[i];
            self.st.cx[i] = x;
            let mut s = self.tspan[i];
            let still = s != OFF_BRIDGE && {
                let l0 = sys.viaduct.starts[s];
                x >= l0 && x <= l0 + sys.viaduct.spans[s].length()
            };
            if still {
                let (sn, cs) = (self.sn[i], self.cs[i]);
                let (rs, rc) = (self.rot_s[s], self.rot_c[s]);
                self.sn[i] = sn * rc + cs * rs;
                self.cs[i] = cs * rc - sn * rs;
            } else {
                match sys.viaduct.locate(x) {
                    Some((k, xl)) => {
                        s = k;
                        let (sn, cs) =
                            (std::f64::consts::PI * xl / sys.viaduct.spans[k].length()).sin_cos();
                        self.sn[i] = sn;
                        self.cs[i] = cs;
                    }
                    None => s = OFF_BRIDGE,
                }
                self.tspan[i] = s;
            }
            self.st.cspan[i] = s;
            let (r, slope) = if s == OFF_BRIDGE {
                sys.profile.eval(x)
            } else {
                debug_assert!(!self.retired[s], "a retired span was reached again");
                self.st.active[s] = true;
                let span = &sys.viaduct.spans[s];
                let m = span.modes();
                let phi = &mut self.phi[i * maxm..i * maxm + m];
                span.shapes_from_phase(self.sn[i], self.cs[i], phi);
                let mo = self.offs[s] - nv;
                let psi = &mut self.psi[i * maxm..i * maxm + m];
                for j in 0..m {
                    psi[j] = self.dinv[mo + j] * phi[j];
                }
                sys.profile
                    .eval_on_span(x, s, x - sys.viaduct.starts[s], self.sn[i], self.cs[i])
            };
            self.r[i] = r;
            self.rd[i] = sys.speed * slope;
        }

        // 2. Predictors u~ = u + dt v + (1/2 - beta) dt^2 a, v~ = v + (1 - gamma) dt a, on the
        //    vehicle and every active span; y = a1 u~ - v~ is formed on the fly.
        let cu = (0.5 - beta) * dt * dt;
        let cv = (1.0 - gamma) * dt;
        let predict = |u: &[f64], v: &[f64], a: &[f64], ut: &mut [f64], vt: &mut [f64]| {
            for k in 0..u.len() {
                ut[k] = u[k] + dt * v[k] + cu * a[k];
                vt[k] = v[k] + cv * a[k];
            }
        };
        predict(
            &self.st.u[..nv],
            &self.st.v[..nv],
            &self.st.a[..nv],
            &mut self.ut[..nv],
            &mut self.vt[..nv],
        );
        for (s, span) in sys.viaduct.spans.iter().enumerate() {
            if !self.st.active[s] {
                continue;
            }
            let (o, m) = (self.offs[s], span.modes());
            predict(
                &self.st.u[o..o + m],
                &self.st.v[o..o + m],
                &self.st.a[o..o + m],
                &mut self.ut[o..o + m],
                &mut self.vt[o..o + m],
            );
            // Free-oscillator part of the bridge solution: gb = D^-1 (a0 u~ + C_b y).
            let mo = o - nv;
            for j in 0..m {
                let y = a1 * self.ut[o + j] - self.vt[o + j];
                self.gb[o + j] = self.dinv[mo + j] * (a0 * self.ut[o + j] + self.cb[mo + j] * y);
            }
        }

        // 3. Tyre terms: d_i enters the vehicle, e_i loads the bridge.
        for i in 0..nt {
            let s = self.st.cspan[i];
            let base = self.kt[i] * self.r[i] + self.ct[i] * self.rd[i];
            if s == OFF_BRIDGE {
                self.d[i] = base;
                continue;
            }
            let (o, m) = (self.offs[s], sys.viaduct.spans[s].modes());
            let phi = &self.phi[i * maxm..i * maxm + m];
            let mut ny = 0.0;
            for j in 0..m {
                ny += phi[j] * (a1 * self.ut[o + j] - self.vt[o + j]);
            }
            let d = base - self.ct[i] * ny;
            self.d[i] = d;
            // Bridge row of C_c y: N_i c_i (N_i.y_eta - g_i.y_q).
            let gy = match self.gunit[i] {
                DENSE => {
                    let gi = &self.g[i * nv..(i + 1) * nv];
                    let mut gy = 0.0;
                    for a in 0..nv {
                        gy += gi[a] * (a1 * self.ut[a] - self.vt[a]);
                    }
                    gy
                }
                a => a1 * self.ut[a] - self.vt[a],
            };
            let e = self.w[i] + d + self.ct[i] * gy;
            let psi = &self.psi[i * maxm..i * maxm + m];
            for j in 0..m {
                self.gb[o + j] -= psi[j] * e;
            }
        }

        // 4. Vehicle without tyres: q_free = K0^-1 f_v = QA u~ - QC v~ + Y d.
        // Column-oriented (axpy) so the compiler vectorizes; `qa`, `qc` are stored transposed.
        let qf = &mut self.qf[..nv];
        qf.fill(0.0);
        for b in 0..nv {
            let (ca, cc) = (
                &self.qa[b * nv..(b + 1) * nv],
                &self.qc[b * nv..(b + 1) * nv],
            );
            let (ub, vb) = (self.ut[b], self.vt[b]);
            for ((q, x), y) in qf.iter_mut().zip(ca).zip(cc) {
                *q += x * ub - y * vb;
            }
        }
        for i in 0..nt {
            let yi = &self.y[i * nv..(i + 1) * nv];
            let d = self.d[i];
            for a in 0..nv {
                self.qf[a] += yi[a] * d;
            }
        }

        // 5. Contact system E p = h - G^T q_free with E = P + S.
        self.e.copy_from_slice(&self.p0);
        for i in 0..nt {
            let si = self.st.cspan[i];
            let gi = &self.g[i * nv..(i + 1) * nv];
            let mut h = 0.0;
            if si != OFF_BRIDGE {
                let (o, m) = (self.offs[si], sys.viaduct.spans[si].modes());
                let phi_i = &self.phi[i * maxm..i * maxm + m];
                for j in 0..m {
                    h += phi_i[j] * self.gb[o + j];
                }
                // Row i of S (lower triangle only: the Cholesky reads no more), with one
                // independent accumulator per tyre k so the sums do not serialize; tyres on
                // other spans are computed and discarded (branch-free inner loop).
                let acc = &mut self.acc[..=i];
                acc.fill(0.0);
                for j in 0..m {
                    let pij = phi_i[j];
                    for (k, a) in acc.iter_mut().enumerate() {
                        *a += pij * self.psi[k * maxm + j];
                    }
                }
                for k in 0..=i {
                    if self.st.cspan[k] == si {
                        self.e[i * nt + k] += self.acc[k];
                    }
                }
            }
            let gq = match self.gunit[i] {
                DENSE => {
                    let mut gq = 0.0;
                    for a in 0..nv {
                        gq += gi[a] * self.qf[a];
                    }
                    gq
                }
                a => self.qf[a],
            };
            self.rhs[i] = h - gq;
        }
        if !cholesky_solve_in_place(&mut self.e, &mut self.rhs, nt) {
            return Err(IntegrationError::NotPositiveDefinite { time: t1 });
        }
        let p = &self.rhs;

        // 6. Back-substitute: q = q_free + Y p, eta = gb - D^-1 N p.
        for a in 0..nv {
            self.st.u[a] = self.qf[a];
        }
        for i in 0..nt {
            let yi = &self.y[i * nv..(i + 1) * nv];
            for a in 0..nv {
                self.st.u[a] += yi[a] * p[i];
            }
        }
        for (s, span) in sys.viaduct.spans.iter().enumerate() {
            if self.st.active[s] {
                let (o, m) = (self.offs[s], span.modes());
                self.st.u[o..o + m].copy_from_slice(&self.gb[o..o + m]);
            }
        }
        for i in 0..nt {
            let s = self.st.cspan[i];
            if s == OFF_BRIDGE {
                continue;
            }
            let (o, m) = (self.offs[s], sys.viaduct.spans[s].modes());
            let psi = &self.psi[i * maxm..i * maxm + m];
            for j in 0..m {
                self.st.u[o + j] -= psi[j] * p[i];
            }
        }

        // 7. Accelerations and velocities.
        let update = |u: &[f64], ut: &[f64], vt: &[f64], v: &mut [f64], a: &mut [f64]| {
            for k in 0..u.len() {
                a[k] = a0 * (u[k] - ut[k]);
                v[k] = vt[k] + gamma * dt * a[k];
            }
        };
        {
            let st = &mut self.st;
            update(
                &st.u[..nv],
                &self.ut[..nv],
                &self.vt[..nv],
                &mut st.v[..nv],
                &mut st.a[..nv],
            );
            for (s, span) in sys.viaduct.spans.iter().enumerate() {
                if st.active[s] {
                    let (o, m) = (self.offs[s], span.modes());
                    update(
                        &st.u[o..o + m],
                        &self.ut[o..o + m],
                        &self.vt[o..o + m],
                        &mut st.v[o..o + m],
                        &mut st.a[o..o + m],
                    );
                }
            }
        }

        // 8. Tyre forces on the deck.
        for i in 0..nt {
            let (gq, gv) = match self.gunit[i] {
                DENSE => {
                    let gi = &self.g[i * nv..(i + 1) * nv];
                    let (mut gq, mut gv) = (0.0, 0.0);
                    for a in 0..nv {
                        gq += gi[a] * self.st.u[a];
                        gv += gi[a] * self.st.v[a];
                    }
                    (gq, gv)
                }
                a => (self.st.u[a], self.st.v[a]),
            };
            let (mut z, mut zd) = (0.0, 0.0);
            let s = self.st.cspan[i];
            if s != OFF_BRIDGE {
                let (o, m) = (self.offs[s], sys.viaduct.spans[s].modes());
                let phi = &self.phi[i * maxm..i * maxm + m];
                for j in 0..m {
                    z += phi[j] * self.st.u[o + j];
                    zd += phi[j] * self.st.v[o + j];
                }
            }
            self.st.force[i] =
                self.w[i] + self.kt[i] * (self.r[i] + z - gq) + self.ct[i] * (self.rd[i] + zd - gv);
        }
        self.st.time = t1;
        self.st.step += 1;
        self.st.check(nv)
    }
}

/// In-place Cholesky factorization and solve of a small SPD system (row-major `n x n`, only the
/// lower triangle is read or written). Returns false when the matrix is not positive definite.
fn cholesky_solve_in_place(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        // Keep the reciprocal of the pivot on the diagonal: one division per column.
        let rd = 1.0 / d.sqrt();
        a[j * n + j] = rd;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s * rd;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s * a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s * a[i * n + i];
    }
    true
}

/// The dense reference stepper (see the module docs). Allocates every step; for tests and
/// benchmarks only.
#[derive(Clone, Debug)]
pub struct DenseStepper<'s> {
    sys: &'s CoupledSystem,
    st: Common,
}

impl<'s> DenseStepper<'s> {
    /// Prepare a dense stepper, same initial state as [`FastStepper::new`].
    pub fn new(
        sys: &'s CoupledSystem,
        nm: Newmark,
        dt: f64,
    ) -> Result<DenseStepper<'s>, IntegrationError> {
        Ok(DenseStepper {
            sys,
            st: Common::new(sys, &nm, dt)?,
        })
    }
}

impl Stepper for DenseStepper<'_> {
    fn dt(&self) -> f64 {
        self.st.c.dt
    }

    fn state(&self) -> State<'_> {
        self.st.state()
    }

    fn step(&mut self) -> Result<(), IntegrationError> {
        let sys = self.sys;
        let Consts {
            dt,
            beta,
            gamma,
            a0,
            a1,
        } = self.st.c;
        let n = sys.total_dofs();
        let nv = sys.vehicle_dofs();
        let t1 = (self.st.step + 1) as f64 * dt;
        let (m, c, k, f) = sys.dense_matrices(t1);
        let mut ut = faer::Mat::<f64>::zeros(n, 1);
        let mut y = faer::Mat::<f64>::zeros(n, 1);
        for i in 0..n {
            ut[(i, 0)] = self.st.u[i] + dt * self.st.v[i] + (0.5 - beta) * dt * dt * self.st.a[i];
            let vt = self.st.v[i] + (1.0 - gamma) * dt * self.st.a[i];
            y[(i, 0)] = a1 * ut[(i, 0)] - vt;
        }
        // (K + a0 M + a1 C) u = F + a0 M u~ + C (a1 u~ - v~).
        let khat = &k + &m * faer::Scale(a0) + &c * faer::Scale(a1);
        let mut rhs = &f + &m * &ut * faer::Scale(a0) + &c * &y;
        khat.partial_piv_lu().solve_in_place(rhs.as_mut());
        for i in 0..n {
            let vt = self.st.v[i] + (1.0 - gamma) * dt * self.st.a[i];
            self.st.u[i] = rhs[(i, 0)];
            self.st.a[i] = a0 * (rhs[(i, 0)] - ut[(i, 0)]);
            self.st.v[i] = vt + gamma * dt * self.st.a[i];
        }
        // Tyre forces from the state.
        for (i, ct) in sys.vehicle.contacts.iter().enumerate() {
            let x = sys.tyre_position(i, t1);
            self.st.cx[i] = x;
            let (r, slope) = sys.profile.eval(x);
            let (mut z, mut zd) = (0.0, 0.0);
            self.st.cspan[i] = OFF_BRIDGE;
            if let Some((s, xl)) = sys.viaduct.locate(x) {
                self.st.cspan[i] = s;
                self.st.active[s] = true;
                let o = sys.span_offset(s);
                let phi = sys.viaduct.spans[s].shapes(xl);
                for (j, p) in phi.iter().enumerate() {
                    z += p * self.st.u[o + j];
                    zd += p * self.st.v[o + j];
                }
            }
            let gq: f64 = (0..nv).map(|a| ct.coupling[a] * self.st.u[a]).sum();
            let gv: f64 = (0..nv).map(|a| ct.coupling[a] * self.st.v[a]).sum();
            self.st.force[i] = ct.static_load_n
                + ct.tyre_stiffness * (r + z - gq)
                + ct.tyre_damping * (sys.speed * slope + zd - gv);
        }
        self.st.time = t1;
        self.st.step += 1;
        self.st.check(nv)
    }
}
