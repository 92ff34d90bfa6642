//! The coupled vehicle-viaduct system (paper Sec. 3.3-3.4, Appendix C with the upward sign
//! convention of docs/errata.md): what couples to what, where the tyres are, and the plain dense
//! assembly of the whole system used as the reference.
//!
//! With `q` the vehicle DOFs and `eta` the modal coordinates of all blocks (mass-normalized, so
//! `M_b = I`), tyre `i` at position `x_i` on block `s_i` with shape vector `N_i = phi(x_i)` (zero
//! when the tyre is off the bridge), coupling row `g_i`, tyre stiffness `k_i`, damping `c_i` and
//! static load `W_i`:
//!
//! ```text
//! M q'' + C q' + K q - sum_i g_i [k_i N_i.eta + c_i N_i.eta'] = sum_i g_i (k_i r_i + c_i r_i')
//! eta'' + C_b eta' + K_b eta + sum_i N_i [k_i (N_i.eta - g_i.q) + c_i (N_i.eta' - g_i.q')]
//!                                                          = -sum_i N_i (W_i + k_i r_i + c_i r_i')
//! ```
//!
//! which is `eta'' + C_b eta' + K_b eta = -sum_i N_i F_i` with the tyre force on the deck
//! `F_i = W_i + k_i (r_i + N_i.eta - g_i.q) + c_i (r_i' + N_i.eta' - g_i.q')` (compression
//! positive). The tyre damper works on the rate of the tyre's deflection, whose deck part is
//! `d/dt w(x_i(t), t) = N_i.eta' + v_i N'_i.eta` (Fryba, *Vibration of Solids and Structures
//! under Moving Loads*, 1999, Ch. 1: the total derivative under a moving point), with `v_i` the
//! tyre's velocity along the deck and `N'_i = phi'(x_i)` the slopes of the shapes. Appendix C
//! keeps `N_i.eta'` alone; the convective part `c_i v_i N'_i.eta` is included here: it adds
//! `c_i v_i N_i N'_i^T` to the bridge's stiffness and `-c_i v_i g_i N'_i^T` to the vehicle's
//! (not symmetric), and vanishes with the tyre damping, zero in the paper's vehicles.
//!
//! With [`Contact::Separating`] a tyre whose force would become tensile leaves the road: while
//! in the air its force is zero (spring and damper), so the equations above hold with its
//! `F_i = 0` instead of the tyre's law, and it lands when its deflection and the force it would
//! carry are compressive again (see [`Contact`]).
//!
//! Each tyre runs at its own lateral position on the deck, `y_i = lane_offset + lateral_i` (m
//! from the deck's centre line, positive to the left), and `N_i = phi(x_i, y_i)`: on a deck that
//! twists the torsional modes see `y_i theta(x_i)` ([`crate::bridge::block`]). Its road is its
//! wheel track's ([`crate::bridge::profile::wheel_track`]).

use faer::Mat;
use kane_core::numeric::{LinearVehicle, NumericError};

use crate::bridge::profile::RoadProfile;
use crate::bridge::viaduct::Viaduct;
use crate::crossing::traffic::{self, Direction, Member, Motion, SETTLE_PERIODS, Traffic};

/// Why a coupled system cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CouplingError {
    /// The vehicle model is unusable.
    #[error("vehicle: {0}")]
    Vehicle(#[from] NumericError),
    /// The vehicle has no tyres.
    #[error("vehicle field `tyres` is empty: nothing couples the vehicle to the bridge")]
    NoTyres,
    /// A tyre field out of range.
    #[error("vehicle tyre {index} (axle `{axle}`): field `{field}` {reason}")]
    Tyre {
        /// Tyre index, 0-based.
        index: usize,
        /// Axle name.
        axle: String,
        /// Field name.
        field: &'static str,
        /// What is wrong.
        reason: &'static str,
    },
    /// A lane offset that is not finite, or that puts a wheel outside the tracks of a modal
    /// file's shapes.
    #[error("field `lane_offset_m`: {0}")]
    Lane(String),
    /// A non-positive or non-finite speed.
    #[error("field `speed` must be positive and finite, got {} m/s", kane_core::digits::Sig(*.0))]
    Speed(f64),
    /// No vehicle at all.
    #[error("field `traffic` must hold at least one vehicle")]
    NoTraffic,
    /// A vehicle's motion is unusable.
    #[error("traffic vehicle {vehicle}: field `{field}` {reason}")]
    Motion {
        /// The vehicle's place in the traffic, 1-based.
        vehicle: usize,
        /// Field name.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
}

/// How a tyre touches the road.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Contact {
    /// A linear spring and damper glued to the road: the force may become tensile (the
    /// paper's model; a tensile force is reported as a lift-off warning).
    #[default]
    Linear,
    /// A tyre that carries no tension: when the force it would carry, `W + k d + c d'` with
    /// `d` its deflection from static against the road surface (deck plus profile), falls
    /// below zero it leaves the road and carries nothing, and it lands when both its spring
    /// force `W + k d` and `W + k d + c d'` are compressive again (the no-tension tyre of
    /// wheel-jump studies; without tyre damping both are the spring's force). Each change is
    /// an event located inside the step, which is split there.
    Separating,
}

/// Vehicles driving over a viaduct with a road profile: one vehicle at constant speed
/// ([`CoupledSystem::new`]) or any traffic ([`CoupledSystem::with_traffic`]).
#[derive(Clone, Debug)]
pub struct CoupledSystem {
    /// The linear vehicle: the one vehicle, or the composite of the traffic's
    /// ([`traffic::composite`]), whose matrices are block diagonal.
    pub vehicle: LinearVehicle,
    /// Where each vehicle's DOFs and tyres sit in `vehicle`, and how each moves.
    pub traffic: Traffic,
    /// The bridge: its spans and modal blocks.
    pub viaduct: Viaduct,
    /// The road profile (hog + roughness).
    pub profile: RoadProfile,
    /// Lateral position of every vehicle's centre line on the deck, m from the deck's centre
    /// line, positive to the left of its driving direction
    /// ([`CoupledSystem::with_lane_offset`]; 0 by default).
    pub lane_offset_m: f64,
    /// How the tyres touch the road ([`CoupledSystem::with_contact`]; `Linear` by default).
    pub contact: Contact,
    /// Highest natural frequency of any vehicle, Hz.
    vehicle_fmax: f64,
}

/// Check `vehicle` and its tyres; its natural frequencies, Hz, ascending, from the
/// eigenproblem the check solves.
fn check_tyres(vehicle: &LinearVehicle) -> Result<Vec<f64>, CouplingError> {
    let modes = vehicle.checked_modes()?;
    if vehicle.tyres.is_empty() {
        return Err(CouplingError::NoTyres);
    }
    for (index, c) in vehicle.tyres.iter().enumerate() {
        let bad = |field, reason| CouplingError::Tyre {
            index,
            axle: c.axle.clone(),
            field,
            reason,
        };
        if !(c.offset_m.is_finite() && c.offset_m >= 0.0) {
            return Err(bad(
                "offset_m",
                "must be zero or positive (metres behind the front axle)",
            ));
        }
        if !(c.tyre_stiffness.is_finite() && c.tyre_stiffness > 0.0) {
            return Err(bad("tyre_stiffness", "must be positive and finite"));
        }
        if !(c.tyre_damping.is_finite() && c.tyre_damping >= 0.0) {
            return Err(bad("tyre_damping", "must be zero or positive and finite"));
        }
        if !(c.static_load_n.is_finite() && c.static_load_n >= 0.0) {
            return Err(bad("static_load_n", "must be zero or positive and finite"));
        }
        if c.coupling.iter().any(|g| !g.is_finite()) {
            return Err(bad("coupling", "must be finite"));
        }
    }
    Ok(modes.frequencies_hz)
}

impl CoupledSystem {
    /// Couple `vehicle` to `viaduct`; the vehicle starts with its front axle at the start of the
    /// approach and the run ends when the rear tyre has covered the departure length.
    pub fn new(
        vehicle: LinearVehicle,
        viaduct: Viaduct,
        profile: RoadProfile,
        speed: f64,
    ) -> Result<CoupledSystem, CouplingError> {
        // The vehicle and its tyres are checked by `with_traffic`, before anything else.
        if !(speed.is_finite() && speed > 0.0) {
            return Err(CouplingError::Speed(speed));
        }
        let (start, departure) = (-viaduct.approach_m, viaduct.departure_m);
        CoupledSystem::with_traffic(
            vec![(vehicle, Motion::constant(start, speed))],
            viaduct,
            profile,
            departure,
        )
    }

    /// Couple several vehicles to `viaduct`, each with its own motion. They share the bridge's
    /// modal coordinates; their own coordinates are one composite vehicle, in the order given.
    /// The run ends when every vehicle's part of it has ([`Member::end_time`]): its rear tyre
    /// has covered `departure_m` beyond the end of the bridge it leaves by (the far end driving
    /// forward, the first support driving backward), or it has stopped and settled. The road
    /// (`viaduct`'s approach and departure, the profile) must reach every vehicle's start.
    pub fn with_traffic(
        vehicles: Vec<(LinearVehicle, Motion)>,
        viaduct: Viaduct,
        profile: RoadProfile,
        departure_m: f64,
    ) -> Result<CoupledSystem, CouplingError> {
        if vehicles.is_empty() {
            return Err(CouplingError::NoTraffic);
        }
        let bridge_f1 = viaduct
            .blocks
            .iter()
            .map(|b| b.frequency_hz(1))
            .fold(f64::INFINITY, f64::min);
        let length = viaduct.bridge_length();
        // Where any tyre is at the start or the end of its vehicle's run: the road must reach
        // them all (`RoadProfile::covering`).
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut members, mut tyre_member) = (Vec::with_capacity(vehicles.len()), Vec::new());
        let (mut dof, mut tyre) = (0, 0);
        let mut vehicle_fmax = 0.0f64;
        for (k, (v, m)) in vehicles.iter().enumerate() {
            let freqs = check_tyres(v)?;
            vehicle_fmax = vehicle_fmax.max(freqs.last().copied().unwrap_or(0.0));
            let bad = |field, reason: &str| CouplingError::Motion {
                vehicle: k + 1,
                field,
                reason: reason.to_string(),
            };
            if !m.start.is_finite() {
                return Err(bad("start_m", "must be finite"));
            }
            if !(m.speed.is_finite() && m.speed >= 0.0) {
                return Err(bad("speed_kmh", "must be zero or positive and finite"));
            }
            if !m.accel.is_finite() {
                return Err(bad("accel_ms2", "must be finite"));
            }
            let rear = v.tyres.iter().map(|c| c.offset_m).fold(0.0, f64::max);
            let front = v
                .tyres
                .iter()
                .map(|c| c.offset_m)
                .fold(f64::INFINITY, f64::min);
            // The front axle's position when the rear tyre has covered the departure.
            let exit = match m.direction {
                Direction::Forward => length + departure_m + rear,
                Direction::Backward => -departure_m - rear,
            };
            let d = match m.direction {
                Direction::Forward => exit - m.start,
                Direction::Backward => m.start - exit,
            };
            let end_time = match m.time_to_travel(d) {
                Some(t) => t,
                None => {
                    let stop = m.stop_time().unwrap_or(0.0);
                    let fv = freqs.first().copied().unwrap_or(f64::INFINITY);
                    stop + SETTLE_PERIODS / bridge_f1.min(fv)
                }
            };
            // The front axle at the start and at the end (at the exit, or where the vehicle
            // stops), and the tyres up to `rear` from it either way.
            let moved = m.front(end_time);
            lo = lo.min(m.start.min(moved) - rear);
            hi = hi.max(m.start.max(moved) + rear);
            members.push(Member {
                name: v.name.clone(),
                dofs: dof..dof + v.ndof(),
                tyres: tyre..tyre + v.tyres.len(),
                motion: *m,
                length: rear,
                front_offset: front,
                end_time,
            });
            tyre_member.extend(std::iter::repeat_n(k, v.tyres.len()));
            dof += v.ndof();
            tyre += v.tyres.len();
        }
        let list: Vec<LinearVehicle> = vehicles.into_iter().map(|(v, _)| v).collect();
        Ok(CoupledSystem {
            vehicle: traffic::composite(&list),
            traffic: Traffic {
                members,
                tyre_member,
            },
            viaduct,
            profile: profile.covering(lo, hi),
            lane_offset_m: 0.0,
            contact: Contact::Linear,
            vehicle_fmax,
        })
    }

    /// The vehicles driven in a lane `lane_offset_m` from the deck's centre line (positive to
    /// the left of each one's driving direction): each wheel at `lane_offset_m + lateral_m` on
    /// its vehicle's left, so a vehicle driving backward is on the other side of the deck's
    /// centre line (the deck turned end for end). Refused when not finite or when a
    /// wheel would leave the wheel tracks a modal file's shapes are given along (they are
    /// interpolated between tracks, not extrapolated).
    pub fn with_lane_offset(mut self, lane_offset_m: f64) -> Result<CoupledSystem, CouplingError> {
        if !lane_offset_m.is_finite() {
            return Err(CouplingError::Lane(format!(
                "must be finite, got {}",
                kane_core::digits::Sig(lane_offset_m)
            )));
        }
        self.lane_offset_m = lane_offset_m;
        for b in &self.viaduct.blocks {
            let crate::bridge::block::BlockShape::Sampled(m) = &b.shape else {
                continue;
            };
            let (Some(&lo), Some(&hi)) = (m.tracks.first(), m.tracks.last()) else {
                continue;
            };
            for i in 0..self.tyres() {
                let y = self.tyre_lateral(i);
                if y < lo - 1e-9 || y > hi + 1e-9 {
                    use kane_core::digits::Sig;
                    return Err(CouplingError::Lane(format!(
                        "{} puts tyre `{}` at {} m from the deck's centre line, outside the \
                         modal file's wheel tracks {}..{} m",
                        Sig(lane_offset_m),
                        self.vehicle.tyres[i].label(),
                        Sig(y),
                        Sig(lo),
                        Sig(hi)
                    )));
                }
            }
        }
        Ok(self)
    }

    /// The tyres touching the road as `contact` says.
    pub fn with_contact(mut self, contact: Contact) -> CoupledSystem {
        self.contact = contact;
        self
    }

    /// Lateral position of tyre `i` on the deck, m from its centre line, positive to the left
    /// of the deck's forward direction (a vehicle driving backward has its left on the right).
    pub fn tyre_lateral(&self, i: usize) -> f64 {
        let y = self.lane_offset_m + self.vehicle.tyres[i].lateral_m;
        match self.traffic.member_of(i).motion.direction {
            Direction::Forward => y,
            Direction::Backward => -y,
        }
    }

    /// The wheel track of tyre `i`'s road (0 its vehicle's left, 1 its right).
    pub fn tyre_track(&self, i: usize) -> usize {
        crate::bridge::profile::wheel_track(self.vehicle.tyres[i].lateral_m)
    }

    /// Number of vehicle DOFs (of all vehicles).
    pub fn vehicle_dofs(&self) -> usize {
        self.vehicle.ndof()
    }

    /// Number of tyres (of all vehicles).
    pub fn tyres(&self) -> usize {
        self.vehicle.tyres.len()
    }

    /// Total number of unknowns of the whole coupled system (vehicle DOFs + all modes).
    pub fn total_dofs(&self) -> usize {
        self.vehicle_dofs() + self.viaduct.total_modes()
    }

    /// Offset of block `k`'s modal coordinates in the full state vector.
    pub fn block_offset(&self, k: usize) -> usize {
        self.vehicle_dofs()
            + self.viaduct.blocks[..k]
                .iter()
                .map(|s| s.modes())
                .sum::<usize>()
    }

    /// Duration of the run, s: until every vehicle's part of it has ended.
    pub fn duration(&self) -> f64 {
        self.traffic
            .members
            .iter()
            .map(|m| m.end_time)
            .fold(0.0, f64::max)
    }

    /// Highest speed of any vehicle over the run, m/s: what the time step and the retained
    /// modes must resolve.
    pub fn max_speed(&self) -> f64 {
        self.traffic
            .members
            .iter()
            .map(Member::max_speed)
            .fold(0.0, f64::max)
    }

    /// The scenario field that sets the speed: `speed_kmh` for one vehicle, `traffic` for
    /// several (messages name it).
    pub fn speed_field(&self) -> &'static str {
        if self.traffic.len() > 1 {
            "traffic"
        } else {
            "speed_kmh"
        }
    }

    /// Global position of tyre `i` at time `t`, m.
    pub fn tyre_position(&self, i: usize, t: f64) -> f64 {
        self.traffic
            .member_of(i)
            .tyre_x(self.vehicle.tyres[i].offset_m, t)
    }

    /// `dx/dt` of tyre `i` at time `t`, m/s (negative driving backward).
    pub fn tyre_velocity(&self, i: usize, t: f64) -> f64 {
        self.traffic.member_of(i).motion.velocity(t)
    }

    /// Initial displacements of every unknown: static equilibrium at `t = 0`. With no tyre
    /// inside a span, the bridge is at rest and the vehicles in equilibrium on the profile
    /// under their tyres ([`CoupledSystem::initial_vehicle_displacement`]); with a vehicle
    /// already on the bridge, the static solution of the whole coupled system `K u = F`
    /// (so that a vehicle standing on the deck does not drop onto it).
    pub fn initial_displacement(&self) -> Vec<f64> {
        let n = self.total_dofs();
        if !self.starts_on_bridge() {
            let mut u = vec![0.0; n];
            u[..self.vehicle_dofs()].copy_from_slice(&self.initial_vehicle_displacement());
            return u;
        }
        let (_, _, k, f) = self.dense_matrices(0.0);
        let k = nalgebra::DMatrix::from_fn(n, n, |r, c| k[(r, c)]);
        let f = nalgebra::DVector::from_fn(n, |r, _| f[(r, 0)]);
        // K is positive definite (a vehicle without mechanism on springs over a bridge).
        k.lu()
            .solve(&f)
            .map(|u| u.iter().copied().collect())
            .unwrap_or_else(|| vec![0.0; n])
    }

    /// Whether a tyre stands inside the bridge (not on a support) at `t = 0`.
    pub fn starts_on_bridge(&self) -> bool {
        let l = self.viaduct.bridge_length();
        (0..self.tyres()).any(|i| {
            let x = self.tyre_position(i, 0.0);
            x > 0.0 && x < l
        })
    }

    /// The force of tyre `i` on the deck (compression positive) with displacements `u` and
    /// velocities `v` of every unknown at time `t`, as a linear tyre carries it:
    /// `W_i + k_i (r_i + N_i.eta - g_i.q) + c_i (r_i' + N_i.eta' + v_i N'_i.eta - g_i.q')`.
    pub fn tyre_force(&self, i: usize, t: f64, u: &[f64], v: &[f64]) -> f64 {
        let c = &self.vehicle.tyres[i];
        let x = self.tyre_position(i, t);
        let vel = self.tyre_velocity(i, t);
        let (r, slope) = self.profile.eval_track(x, self.tyre_track(i));
        let (mut z, mut zd) = (0.0, 0.0);
        if let Some((s, xl)) = self.viaduct.locate(x) {
            let o = self.block_offset(s);
            let blk = &self.viaduct.blocks[s];
            let mut phi = vec![0.0; blk.modes()];
            blk.shapes_at(xl, self.tyre_lateral(i), &mut phi);
            for (j, p) in phi.iter().enumerate() {
                z += p * u[o + j];
                zd += p * v[o + j];
            }
            if c.tyre_damping != 0.0 {
                blk.slopes_at(xl, self.tyre_lateral(i), &mut phi);
                for (j, p) in phi.iter().enumerate() {
                    zd += vel * p * u[o + j];
                }
            }
        }
        let nv = self.vehicle_dofs();
        let gq: f64 = (0..nv).map(|a| c.coupling[a] * u[a]).sum();
        let gv: f64 = (0..nv).map(|a| c.coupling[a] * v[a]).sum();
        c.static_load_n + c.tyre_stiffness * (r + z - gq) + c.tyre_damping * (vel * slope + zd - gv)
    }

    /// Initial vehicle displacements: static equilibrium on the profile under the tyres at
    /// `t = 0` (`K q = sum_i g_i k_i r_i`), with the bridge at rest. Zero on a flat approach.
    pub fn initial_vehicle_displacement(&self) -> Vec<f64> {
        let n = self.vehicle_dofs();
        let mut rhs = nalgebra::DVector::zeros(n);
        let mut any = false;
        for (i, c) in self.vehicle.tyres.iter().enumerate() {
            let (r, _) = self
                .profile
                .eval_track(self.tyre_position(i, 0.0), self.tyre_track(i));
            if r != 0.0 {
                any = true;
            }
            for j in 0..n {
                rhs[j] += c.coupling[j] * c.tyre_stiffness * r;
            }
        }
        if !any {
            return vec![0.0; n];
        }
        // K is positive definite (validated: no mechanism), so LU cannot fail here.
        let q = self
            .vehicle
            .stiffness
            .clone()
            .lu()
            .solve(&rhs)
            .unwrap_or_else(|| nalgebra::DVector::zeros(n));
        q.iter().copied().collect()
    }

    /// Highest vehicle natural frequency, Hz (of any vehicle: the composite's matrices are
    /// block diagonal, so its frequencies are theirs).
    pub fn vehicle_max_frequency(&self) -> f64 {
        self.vehicle_fmax
    }

    /// Per tyre at time `t`: `(block index, local x in m)`, or `None` off the bridge.
    pub fn tyre_blocks(&self, t: f64) -> Vec<Option<(usize, f64)>> {
        (0..self.tyres())
            .map(|i| self.viaduct.locate(self.tyre_position(i, t)))
            .collect()
    }

    /// Plain dense assembly of the whole coupled system at time `t`: `(M, C, K, F)` with
    /// `F` the external force (profile and static loads), over all vehicle DOFs and all modes of
    /// all spans. The reference for the `FastStepper`; `O((n_v + N m)^2)` memory.
    pub fn dense_matrices(&self, t: f64) -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
        let nv = self.vehicle_dofs();
        let n = self.total_dofs();
        let mut m = Mat::<f64>::zeros(n, n);
        let mut c = Mat::<f64>::zeros(n, n);
        let mut k = Mat::<f64>::zeros(n, n);
        let mut f = Mat::<f64>::zeros(n, 1);
        for r in 0..nv {
            for s in 0..nv {
                m[(r, s)] = self.vehicle.mass[(r, s)];
                c[(r, s)] = self.vehicle.damping[(r, s)];
                k[(r, s)] = self.vehicle.stiffness[(r, s)];
            }
        }
        for (sk, span) in self.viaduct.blocks.iter().enumerate() {
            let o = self.block_offset(sk);
            for j in 0..span.modes() {
                m[(o + j, o + j)] = 1.0;
                c[(o + j, o + j)] = 2.0 * span.zeta[j] * span.omega[j];
                k[(o + j, o + j)] = span.omega[j] * span.omega[j];
            }
        }
        for (i, ct) in self.vehicle.tyres.iter().enumerate() {
            let x = self.tyre_position(i, t);
            let (r, slope) = self.profile.eval_track(x, self.tyre_track(i));
            let rd = self.tyre_velocity(i, t) * slope;
            // Full-length shape vector N_i and slopes N'_i (zero outside the block under
            // the tyre; the slopes only where the tyre is damped).
            let mut nvec = vec![0.0; n];
            let mut dvec = vec![0.0; n];
            let g = &ct.coupling;
            let (kt, cty) = (ct.tyre_stiffness, ct.tyre_damping);
            if let Some((sk, xl)) = self.viaduct.locate(x) {
                let o = self.block_offset(sk);
                let span = &self.viaduct.blocks[sk];
                let y = self.tyre_lateral(i);
                span.shapes_at(xl, y, &mut nvec[o..o + span.modes()]);
                if cty != 0.0 {
                    span.slopes_at(xl, y, &mut dvec[o..o + span.modes()]);
                }
            }
            // The convective part of the damper, c_i v_i N'_i.eta in F_i: on the bridge's
            // rows N_i F_i, on the vehicle's -g_i F_i.
            let cv = cty * self.tyre_velocity(i, t);
            if cv != 0.0 {
                for b in nv..n {
                    if dvec[b] == 0.0 {
                        continue;
                    }
                    for a in nv..n {
                        k[(a, b)] += cv * nvec[a] * dvec[b];
                    }
                    for a in 0..nv {
                        k[(a, b)] -= cv * g[a] * dvec[b];
                    }
                }
            }
            for a in 0..nv {
                f[(a, 0)] += g[a] * (kt * r + cty * rd);
            }
            for a in nv..n {
                f[(a, 0)] -= nvec[a] * (ct.static_load_n + kt * r + cty * rd);
            }
            for a in nv..n {
                if nvec[a] == 0.0 {
                    continue;
                }
                for b in nv..n {
                    k[(a, b)] += kt * nvec[a] * nvec[b];
                    c[(a, b)] += cty * nvec[a] * nvec[b];
                }
                for b in 0..nv {
                    k[(a, b)] -= kt * nvec[a] * g[b];
                    k[(b, a)] -= kt * nvec[a] * g[b];
                    c[(a, b)] -= cty * nvec[a] * g[b];
                    c[(b, a)] -= cty * nvec[a] * g[b];
                }
            }
        }
        (m, c, k, f)
    }
}
