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
//!   oscillators; spans not yet reached are skipped (exactly at rest). The kernels work on
//!   tyre vectors padded to whole chunks of four lanes (`lanes`), so their inner loops are
//!   fixed-width and vectorize, and their multiply-adds are fused; where the CPU has AVX2 and
//!   FMA the step runs a build for it, with bit-identical results (see `fast`).
//! - [`DenseStepper`]: the plain reference. Assembles the whole coupled `(M, C, K, F)` with
//!   faer every step and factors the full effective stiffness: `O((n_v + N m)^3)` per step.
//!
//! Both advance the same unknowns `u = [q; eta_1; ...; eta_N]` and agree to round-off: a
//! single step from the same state to 1e-11 and whole histories to 1e-9 (tests
//! `fast_vs_dense`).

// The kernels index several parallel arrays with one loop variable; iterator chains would
// hide the algebra.
#![allow(clippy::needless_range_loop)]

mod cholesky;
mod contact;
mod dense;
mod fast;
mod lanes;

pub use dense::DenseStepper;
pub(crate) use fast::cpu_has_avx2;
pub use fast::{FastStepper, LOCKSTEP_MAX_TYRES, LOCKSTEP_WIDTH, Lockstep};

use kane_core::digits::Sig;

use crate::bridge::block::{BlockShape, ModalBlock};
#[cfg(doc)]
use crate::crossing::coupling::Contact;
use crate::crossing::coupling::CoupledSystem;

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
    /// A parameter the user set (Newmark `beta`, `gamma`, `dt`, or the speed or road that the
    /// time step cannot resolve in a bounded number of steps) is refused.
    #[error("field `{field}` = {}: {reason}", Sig(*value))]
    Parameter {
        /// Field name (`beta`, `gamma`, `dt`, `speed_kmh`).
        field: &'static str,
        /// Value given, in the field's own unit.
        value: f64,
        /// Why it is rejected.
        reason: String,
    },
    /// The solution became non-finite.
    #[error(
        "the solution became non-finite at t = {} s (step {step}); reduce `dt` or check the model",
        Sig(*time)
    )]
    NonFinite {
        /// Time, s.
        time: f64,
        /// Step index.
        step: usize,
    },
    /// The solution grew beyond any physical bound.
    #[error(
        "the solution diverged at t = {} s (step {step}): |{what}| = {}; reduce `dt` or check the model",
        Sig(*time),
        Sig(*value)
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
    #[error("the effective system at t = {} s is not positive definite", Sig(*time))]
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

/// Largest distance a tyre may travel in one default step, as a fraction of the shortest span:
/// 28 mm on the paper's 28 m span, the travel of 1 ms at 100 km/h, where the sampling error of
/// the DAF peak was measured below 3e-4 (docs/validation.md). The peak of the midspan moment is
/// a kink of its influence line, so this error grows with the travel per step, not with a
/// frequency: without this rule 1 ms at 500 km/h was 4.7e-3 off.
pub const DEFAULT_TRANSIT_FRACTION: f64 = 1.0e-3;

/// Largest distance a tyre may travel in one default step, as a fraction of the shortest
/// resolved wavelength (see [`resolved_wavelength`]): 100 samples per wavelength.
pub const DEFAULT_WAVELENGTH_FRACTION: f64 = 0.01;

/// Largest distance a tyre may travel in one step of any time step, as a fraction of the
/// shortest resolved wavelength: below 20 samples per wavelength the deck under a tyre is
/// sampled too coarsely to couple it to the highest retained mode, and at a whole span per
/// step the tyre jumps over the midspan the DAF is measured at (DAF 0 at 1e6 km/h and 1 ms).
pub const MAX_WAVELENGTH_FRACTION: f64 = 0.05;

/// Most steps one crossing may take. The fast stepper takes about 1-2 µs a step on the
/// paper's B-double (docs/performance.md), so this is a few minutes; more comes from a typo in
/// the speed, the time step or the span count (1e-6 km/h gave 1.6e12 steps).
pub const MAX_STEPS: f64 = 5.0e7;

/// The shortest wavelength of deck deflection that the retained modes resolve along the
/// road, m: `2 L / m` for a block of length `L` with `m` modes, capped at its shortest span,
/// the least over the blocks (a continuous girder of `N` equal spans has about `N` modes per
/// half-wave count, so `2 L / m` is again twice the span over the half-waves per span).
pub fn resolved_wavelength(sys: &CoupledSystem) -> f64 {
    let via = &sys.viaduct;
    via.blocks
        .iter()
        .map(|b| match b.shape {
            BlockShape::Sine(_) => b.length() * (2.0 / b.bending_modes() as f64).min(1.0),
            BlockShape::Sampled(_) => {
                let shortest = b
                    .spans
                    .clone()
                    .map(|k| via.span_length(k))
                    .fold(f64::INFINITY, f64::min);
                (2.0 * b.length() / b.modes() as f64).min(shortest)
            }
        })
        .fold(f64::INFINITY, f64::min)
}

/// Shortest span length, m.
fn shortest_span(sys: &CoupledSystem) -> f64 {
    sys.viaduct.shortest_span()
}

/// The frequency (Hz) of block `b` that governs the time step: its mode the third of a span,
/// the third per span of a block over several spans (or the highest retained, if fewer); of a
/// span that twists, the higher of its third bending and third torsional modes.
fn governing_frequency_of(b: &ModalBlock) -> f64 {
    let j = b.bending_modes().min(3 * b.spans.len());
    let t = b.torsion_modes();
    let ft = match t.len() {
        0 => 0.0,
        n => b.frequency_hz(t.start + n.min(3)),
    };
    b.frequency_hz(j).max(ft)
}

/// The frequency (Hz) that governs the time step: the largest of the highest vehicle frequency,
/// the third (or highest retained, if fewer) mode of any span, and the frequency at which the
/// tyres meet the shortest roughness wavelength (`v n_max`). Modes above the third are kept
/// stable by average acceleration and their static part is exact in the mode-acceleration
/// moment, so they do not govern accuracy.
pub fn governing_frequency(sys: &CoupledSystem) -> f64 {
    let fb = sys
        .viaduct
        .blocks
        .iter()
        .map(governing_frequency_of)
        .fold(0.0, f64::max);
    let fr = sys
        .profile
        .max_spatial_frequency()
        .map_or(0.0, |n| n * sys.max_speed());
    sys.vehicle_max_frequency().max(fb).max(fr)
}

/// Upper bound of the default time step, s: keeps the sampling error of the peak (the vehicle
/// moves `v dt` between samples) below about 3e-4 in DAF at highway speeds
/// (docs/validation.md).
pub const DEFAULT_DT_MAX: f64 = 1.0e-3;

/// Default time step, s: the least of `0.05 / f_c` (20 steps per period of the governing
/// frequency, see [`governing_frequency`]), 1 ms, and the tyre transit rules: a tyre travels at
/// most [`DEFAULT_TRANSIT_FRACTION`] of the shortest span and [`DEFAULT_WAVELENGTH_FRACTION`] of
/// the shortest resolved wavelength per step. `Scenario::run` verifies it by a step check.
pub fn default_dt(sys: &CoupledSystem) -> f64 {
    let transit = (DEFAULT_TRANSIT_FRACTION * shortest_span(sys))
        .min(DEFAULT_WAVELENGTH_FRACTION * resolved_wavelength(sys))
        / sys.max_speed();
    (DEFAULT_DT_FRACTION / governing_frequency(sys))
        .min(DEFAULT_DT_MAX)
        .min(transit)
}

/// Fastest speed the retained modes resolve, m/s: a tyre must take at least one period of the
/// highest retained mode `m` of every block to cross its half-wave `L / m`, i.e.
/// `v <= L f_m / m` (on a simple span `f_m = m^2 f_1`, so this is `m / 2` times the critical
/// speed `2 L f_1`).
/// Faster, the load changes quicker than the highest mode can follow: the modes left out are
/// excited dynamically, which neither the truncated series nor the mode-acceleration
/// recovery (quasi-static above the last mode) represents. The torsional modes of a span
/// that twists obey the same rule (`L f_n / n`, the span's length over its torsional period).
pub fn max_resolved_speed(sys: &CoupledSystem) -> f64 {
    sys.viaduct
        .blocks
        .iter()
        .map(|s| {
            let m = s.bending_modes();
            let t = s.torsion_modes();
            let bend = s.length() * s.frequency_hz(m) / m as f64;
            match t.len() {
                0 => bend,
                n => bend.min(s.length() * s.frequency_hz(t.end) / n as f64),
            }
        })
        .fold(f64::INFINITY, f64::min)
}

/// Check `dt`, the speed and the Newmark parameters: `dt` positive, at most `0.25 / f_c` (at
/// least 4 steps per governing period), within the stability limit of conditionally stable
/// parameters for the highest frequency of the whole system, with a tyre travel per step of
/// at most [`MAX_WAVELENGTH_FRACTION`] of the shortest resolved wavelength; the speed at most
/// [`max_resolved_speed`]; at most [`MAX_STEPS`] steps.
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
    let speed = sys.max_speed();
    let speed_field = sys.speed_field();
    let kmh = speed * 3.6;
    let vmax = max_resolved_speed(sys);
    if speed > vmax {
        return Err(bad(
            speed_field,
            kmh,
            format!(
                "too fast for the retained modes: a tyre would cross the half-wave of the highest \
                 mode in less than its period, so the modes left out respond dynamically and the \
                 DAF is not resolved; at most {} km/h, or raise `modes`",
                Sig(vmax * 3.6)
            ),
        ));
    }
    let fc = governing_frequency(sys);
    if dt > MAX_DT_FRACTION / fc {
        return Err(bad(
            "dt",
            dt,
            format!(
                "too large for the frequencies involved: at most {} s (a quarter period of {} Hz)",
                Sig(MAX_DT_FRACTION / fc),
                Sig(fc)
            ),
        ));
    }
    let lambda = resolved_wavelength(sys);
    if speed * dt > MAX_WAVELENGTH_FRACTION * lambda {
        return Err(bad(
            "dt",
            dt,
            format!(
                "too large for {} km/h: a tyre would travel {} m per step, more than {} of the \
                 shortest resolved wavelength {} m (2 L / modes); at most {} s",
                Sig(kmh),
                Sig(speed * dt),
                Sig(MAX_WAVELENGTH_FRACTION),
                Sig(lambda),
                Sig(MAX_WAVELENGTH_FRACTION * lambda / speed)
            ),
        ));
    }
    let wmax = 2.0
        * std::f64::consts::PI
        * sys
            .viaduct
            .blocks
            .iter()
            .map(ModalBlock::max_frequency_hz)
            .fold(sys.vehicle_max_frequency(), f64::max);
    if wmax * dt >= nm.critical_omega_dt() {
        return Err(bad(
            "dt",
            dt,
            format!(
                "beyond the stability limit of beta = {}, gamma = {} for {} Hz: at most {} s",
                Sig(nm.beta),
                Sig(nm.gamma),
                Sig(wmax / (2.0 * std::f64::consts::PI)),
                Sig(nm.critical_omega_dt() / wmax)
            ),
        ));
    }
    let steps = sys.duration() / dt;
    if steps > MAX_STEPS {
        let road = sys.duration() * speed;
        let reason = format!(
            "the crossing would take {} steps ({} m of road at {} km/h, dt = {} s), too many: \
             at most {}; check `{speed_field}`, `dt` and the number of spans",
            Sig(steps),
            Sig(road),
            Sig(kmh),
            Sig(dt),
            Sig(MAX_STEPS)
        );
        // Name what is absurd: the time step if the default one would fit, else the speed.
        return Err(if sys.duration() / default_dt(sys) <= MAX_STEPS {
            bad("dt", dt, reason)
        } else {
            bad(speed_field, kmh, reason)
        });
    }
    Ok(())
}

/// A view of the state after a step. `u = [q; eta_1; ...; eta_N]`, `eta_b` the modal
/// coordinates of block `b` (of span `b` on a viaduct of simple spans).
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
    pub tyre_forces: &'a [f64],
    /// Global tyre positions, m.
    pub tyre_x: &'a [f64],
    /// Span under each tyre, or [`OFF_BRIDGE`].
    pub tyre_span: &'a [usize],
    /// Which spans have been reached (those whose block is not yet reached are exactly at
    /// rest).
    pub span_active: &'a [bool],
    /// Modal block under each tyre, or [`OFF_BRIDGE`] (the span on a viaduct of simple spans).
    pub tyre_block: &'a [usize],
    /// Which blocks are integrated (reached and not retired).
    pub block_active: &'a [bool],
    /// Per tyre, whether it is in the air ([`Contact::Separating`]; always false with
    /// `Linear`).
    pub tyre_airborne: &'a [bool],
    /// Per tyre, the time it has spent in the air since the start, s (the instants it left
    /// and landed located inside their steps).
    pub tyre_air_time: &'a [f64],
    /// Per tyre, its contact indicator `min(W + k d, W + k d + c d')` ([`Contact::Separating`]:
    /// negative in the air, where the force is zero; the tyre force itself otherwise), so that
    /// a stepper set to this state sees a tyre leave or land where it would have.
    pub tyre_contact: &'a [f64],
}

/// Marker in [`State::tyre_span`] for a tyre off the bridge.
pub const OFF_BRIDGE: usize = usize::MAX;

/// Step-by-step interface shared by `FastStepper` and `DenseStepper`, for other
/// simulators that drive the coupled system themselves.
pub trait Stepper {
    /// Advance one time step.
    fn step(&mut self) -> Result<(), IntegrationError>;
    /// The current state.
    fn state(&self) -> State<'_>;
    /// Time step, s.
    fn dt(&self) -> f64;
    /// Stop integrating block `k` (no tyre on it, and the caller no longer needs its
    /// response): its state is frozen and reported inactive. Returns false when the stepper
    /// cannot (the dense reference integrates everything).
    fn retire_block(&mut self, k: usize) -> bool {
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
    /// Block and span under each tyre.
    cblock: Vec<usize>,
    cspan: Vec<usize>,
    /// Which blocks are integrated, and which spans belong to an active block.
    active: Vec<bool>,
    span_active: Vec<bool>,
    /// Per tyre (the composite vehicle's order): in the air, and the time spent there.
    airborne: Vec<bool>,
    air_time: Vec<f64>,
}

impl Common {
    fn new(sys: &CoupledSystem, nm: &Newmark, dt: f64) -> Result<Common, IntegrationError> {
        check_parameters(sys, nm, dt)?;
        let n = sys.total_dofs();
        let u = sys.initial_displacement();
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
            cblock: vec![OFF_BRIDGE; t],
            cspan: vec![OFF_BRIDGE; t],
            active: vec![false; sys.viaduct.blocks.len()],
            span_active: vec![false; sys.viaduct.len()],
            airborne: vec![false; t],
            air_time: vec![0.0; t],
        };
        // Initial tyre forces: static equilibrium, bridge at rest (tyres on a rigid approach),
        // or from the coupled static state when a vehicle stands on the bridge.
        let on = sys.starts_on_bridge();
        for i in 0..t {
            me.cx[i] = sys.tyre_position(i, 0.0);
            me.force[i] = if on {
                sys.tyre_force(i, 0.0, &me.u, &me.v)
            } else {
                sys.vehicle.tyres[i].static_load_n
            };
            if let Some((s, _)) = sys.viaduct.locate(me.cx[i]) {
                me.cblock[i] = s;
                me.cspan[i] = sys.viaduct.span_at(me.cx[i]).unwrap_or(OFF_BRIDGE);
                me.activate(sys, s);
            }
        }
        Ok(me)
    }

    /// Block `b` is reached: it and its spans are integrated from now on.
    #[inline]
    fn activate(&mut self, sys: &CoupledSystem, b: usize) {
        if !self.active[b] {
            self.active[b] = true;
            for k in sys.viaduct.blocks[b].spans.clone() {
                self.span_active[k] = true;
            }
        }
    }

    /// Block `b` is retired: it and its spans are reported inactive.
    fn deactivate(&mut self, sys: &CoupledSystem, b: usize) {
        self.active[b] = false;
        for k in sys.viaduct.blocks[b].spans.clone() {
            self.span_active[k] = false;
        }
    }

    fn state(&self) -> State<'_> {
        State {
            time: self.time,
            step: self.step,
            u: &self.u,
            v: &self.v,
            a: &self.a,
            tyre_forces: &self.force,
            tyre_x: &self.cx,
            tyre_span: &self.cspan,
            span_active: &self.span_active,
            tyre_block: &self.cblock,
            block_active: &self.active,
            tyre_airborne: &self.airborne,
            tyre_air_time: &self.air_time,
            tyre_contact: &self.force,
        }
    }

    /// Copy `o` (of the same system) into this one without allocating.
    fn copy_from(&mut self, o: &Common) {
        self.c = o.c;
        self.time = o.time;
        self.step = o.step;
        self.u.copy_from_slice(&o.u);
        self.v.copy_from_slice(&o.v);
        self.a.copy_from_slice(&o.a);
        self.force.copy_from_slice(&o.force);
        self.cx.copy_from_slice(&o.cx);
        self.cblock.copy_from_slice(&o.cblock);
        self.cspan.copy_from_slice(&o.cspan);
        self.active.copy_from_slice(&o.active);
        self.span_active.copy_from_slice(&o.span_active);
        self.airborne.copy_from_slice(&o.airborne);
        self.air_time.copy_from_slice(&o.air_time);
    }

    /// Copy `state` (from a system with the same vehicle whose first spans equal these).
    fn set(&mut self, state: &State<'_>) -> Result<(), IntegrationError> {
        let (n, ns, nk) = (self.u.len(), self.active.len(), self.span_active.len());
        let bad = |reason: &str| IntegrationError::Parameter {
            field: "state",
            value: state.time,
            reason: reason.into(),
        };
        if state.u.len() < n
            || state.tyre_forces.len() != self.force.len()
            || state.block_active.len() < ns
            || state.span_active.len() < nk
        {
            return Err(bad(
                "the state does not belong to a system with this vehicle and these spans",
            ));
        }
        if state.tyre_block.iter().any(|&s| s != OFF_BRIDGE && s >= ns) {
            return Err(bad("a tyre is on a span this system does not have"));
        }
        self.time = state.time;
        self.step = state.step;
        self.u.copy_from_slice(&state.u[..n]);
        self.v.copy_from_slice(&state.v[..n]);
        self.a.copy_from_slice(&state.a[..n]);
        self.force.copy_from_slice(state.tyre_forces);
        self.cx.copy_from_slice(state.tyre_x);
        self.cspan.copy_from_slice(state.tyre_span);
        self.cblock.copy_from_slice(state.tyre_block);
        self.active.copy_from_slice(&state.block_active[..ns]);
        self.span_active.copy_from_slice(&state.span_active[..nk]);
        if state.tyre_airborne.len() == self.airborne.len() {
            self.airborne.copy_from_slice(state.tyre_airborne);
            self.air_time.copy_from_slice(state.tyre_air_time);
        }
        Ok(())
    }

    /// Stop on a non-finite or diverging state. The vehicle and the tyre forces are checked:
    /// a span under a tyre passes any non-finite value to its force in the same step, and a
    /// span under none only vibrates freely from a state that was checked, so it stays finite.
    fn check(&self, nv: usize) -> Result<(), IntegrationError> {
        let s: f64 = self.u[..nv].iter().sum::<f64>() + self.force.iter().sum::<f64>();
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameter_messages_print_few_digits() {
        let e = IntegrationError::Parameter {
            field: "dt",
            value: 5e-300,
            reason: "x".into(),
        };
        assert_eq!(e.to_string(), "field `dt` = 5e-300: x");
        let e = IntegrationError::Diverged {
            time: 0.2277751234,
            step: 293,
            what: "vehicle displacement",
            value: 123456789.0,
        };
        let s = e.to_string();
        assert!(s.contains("t = 0.2278 s") && s.contains("1.235e+08"), "{s}");
    }
}
