//! [`FastStepper`]: the stepper that exploits the structure of the coupled system (see the
//! parent module for the reduction it solves).
//!
//! Layout, chosen so that every inner loop is a fixed-width chunk loop over contiguous memory
//! (see [`lanes`](super::lanes)):
//!
//! - The traffic is a composite vehicle whose matrices are block diagonal, one block per
//!   vehicle (a [`Unit`] here): each vehicle's own products (`K0^-1 (a0 M + a1 C)`, `K0^-1 C`,
//!   `K0^-1 G`, one stack of columns padded to its DOF count) and its `P = A^-1 + G^T K0^-1 G`
//!   are its own, so a vehicle costs its own small products and nothing couples two vehicles
//!   but the deck.
//! - Tyres are kept internally vehicle after vehicle, each vehicle's in driving order (front
//!   first, by offset). Each step the tyres of the vehicles that stand on the bridge take the
//!   *lanes* of the contact system, sorted along the deck (ahead of the bridge, then block by
//!   block from the last, then behind it), padded with zero lanes to `ntp`, a multiple of
//!   [`LANES`]; for one vehicle driving forward that is its own order. The tyres standing on
//!   one modal block (a span of simple spans, the whole deck of a continuous girder) are
//!   then consecutive lanes, so the loaded blocks form a few [`Group`]s `first..end`.
//!   A vehicle with no tyre on the bridge solves its own small contact system `P p = h`
//!   (vehicles on the approach cost only that), and one whose part of the run has ended
//!   while off the bridge is no longer integrated.
//! - A sine block (a simple span) evaluates its shapes at a tyre by rotating the tyre's phase
//!   `pi x / L` by a fixed angle per step (the vehicle's, at constant speed; an accelerating
//!   vehicle's phases are set exactly every step) and a Chebyshev recurrence over the modes; a
//!   sampled block (continuous girder, modal file) by the cubic Hermite weights of the tyre's
//!   element, `modes` values per tyre. Either costs modes x tyres per step. A span that twists
//!   runs the recurrence once more for its torsional rows, started from `y_i sin(theta)` (the
//!   recurrence is linear, so it yields `y_i sin(n theta)`); a sampled block with wheel tracks
//!   interpolates between the two tracks around each tyre.
//! - Each group has a block of mode shapes at the tyres, mode-major (`phi[j * ntp + lane]`),
//!   written on the chunks of lanes its tyres occupy ([`Group::lanes`]) and zero on the lanes
//!   of other tyres there. Products with the tyre vectors then run over those chunks with no
//!   masking, and `S = sum_groups Phi^T D^-1 Phi` comes out block diagonal.
//!
//! - Beyond the glued linear tyre ([`contact`](super::contact)): a damped tyre on the deck
//!   adds its convective term `c_i v_i N'_i.eta` (the slopes of its group's shapes, `dphi`),
//!   which makes the contact system unsymmetric; a tyre in the air ([`Contact::Separating`])
//!   has its force fixed to zero. Either takes the dense LU over the lanes for that step.
//!   With `Separating` every step is checked for a tyre that leaves or lands inside it: the
//!   step is then redone in two parts split at the located instant ([`FastStepper::step`]).
//!
//! The public state ([`State`]) keeps the composite vehicle's own tyre order.

use std::ops::Range;

use nalgebra::DMatrix;

use super::cholesky;
use super::contact;

mod lockstep;
use super::lanes::{LANES, add_combination, add_gram_rows, padded, sine_series, sub_products};
use super::{Common, Consts, IntegrationError, Newmark, OFF_BRIDGE, State, Stepper};
use crate::bridge::block::{BlockShape, Hermite, ModalBlock, SampledModes};
use crate::crossing::coupling::{Contact, CoupledSystem};
use crate::crossing::traffic::{Direction, Motion};
pub use lockstep::{Lockstep, MAX_TYRES as LOCKSTEP_MAX_TYRES, WIDTH as LOCKSTEP_WIDTH};

/// Marker of a coupling row that is not a unit vector.
const DENSE: usize = usize::MAX;

/// Marker of a tyre without a lane this step (its vehicle is off the bridge).
const NO_LANE: usize = usize::MAX;

/// Most times one step is split at a tyre leaving or landing; a step with more events (a tyre
/// chattering on the surface) accepts its last part as it comes.
const MAX_SPLITS: usize = 8;

/// The shortest part of a step a split makes, as a fraction of the step: the instant of an
/// event is taken to within it of the step's ends.
const MIN_PART: f64 = 1e-3;

/// What a step changes beyond the common state, kept to redo the step split at an event.
#[derive(Clone, Debug)]
struct Snapshot {
    st: Common,
    sn: Vec<f64>,
    cs: Vec<f64>,
    herm: Vec<Hermite>,
    tspan: Vec<usize>,
}

/// The tyres standing on one block during a step: lanes `first..end`.
#[derive(Clone, Copy, Debug)]
struct Group {
    block: usize,
    first: usize,
    end: usize,
    /// Offset of the block's modal coordinates in `u`.
    off: usize,
    modes: usize,
}

impl Group {
    /// The whole chunks of lanes the group's tyres occupy: its shape block is zero outside
    /// them, so every product with the block runs over these lanes only.
    fn lanes(&self) -> Range<usize> {
        self.first / LANES * LANES..padded(self.end)
    }
}

/// One vehicle of the traffic as the step sees it: its block of the composite vehicle, its
/// motion, and the workspace of its own products.
#[derive(Clone, Debug)]
struct Unit {
    /// Its DOFs in `u`.
    dofs: Range<usize>,
    /// Its DOF count padded to whole chunks.
    nvp: usize,
    /// Its tyres, internal indices.
    tyres: Range<usize>,
    /// Its tyre count padded to whole chunks (the row stride of `p0` and `e`).
    ntp: usize,
    motion: Motion,
    /// Whether it moves at constant speed (its phases rotate by `rot_s`, `rot_c`).
    steady: bool,
    /// Steps of its part of the run: after them, off the bridge, it is no longer integrated.
    steps: usize,
    /// Whether it is integrated in the current step.
    live: bool,
    /// Whether a tyre of it stands on the bridge this step (its tyres take lanes), and whether
    /// its tyres are in the lanes of the last step.
    on: bool,
    in_lanes: bool,
    /// The first lane of its tyres this step (a scratch of [`envelope`]).
    first_lane: usize,
    /// Per block: `sin`, `cos` of its phase advance `pi v dt / L` per step (sine blocks).
    rot_s: Vec<f64>,
    rot_c: Vec<f64>,
    /// Columns of `K0^-1 (a0 M + a1 C)`, of `K0^-1 C` and of `Y = K0^-1 G`, each padded to
    /// `nvp`: `q_free = sum_b u~_b QA_b - sum_b v~_b QC_b + sum_i d_i Y_i`.
    vcols: Vec<f64>,
    /// Its coupling rows `g_i` on its own DOFs, `nt x nv`.
    g: Vec<f64>,
    /// Index (in its own DOFs) of the single unit entry of `g_i`, or [`DENSE`].
    gunit: Vec<usize>,
    /// `P = A^-1 + G^T K0^-1 G`, its tyres' rows `ntp` apart.
    p0: Vec<f64>,
    /// Coefficients of `vcols`: `[u~_q, -v~_q, d]`.
    vcoef: Vec<f64>,
    /// `q_free`, then `q`.
    qf: Vec<f64>,
    /// Its own contact system and right-hand side, off the bridge.
    e: Vec<f64>,
    rhs: Vec<f64>,
}

/// The stepper that exploits the structure of the coupled system. Preallocates everything at
/// construction; a step allocates nothing.
#[derive(Clone, Debug)]
pub struct FastStepper<'s> {
    sys: &'s CoupledSystem,
    st: Common,
    nv: usize,
    nt: usize,
    /// `nt` padded to whole chunks: the lanes.
    ntp: usize,
    /// Whether the CPU has AVX2 and FMA (the step runs `FastStepper::advance_avx2`).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    wide: bool,
    /// Largest mode count of any block (the row count of a group's shape block).
    maxm: usize,
    /// Whether a block has sampled shapes (tyres there carry Hermite weights).
    sampled: bool,
    units: Vec<Unit>,
    /// Internal tyre `i` is the composite vehicle's tyre `order[i]`.
    order: Vec<usize>,
    /// The unit of each internal tyre.
    unit_of: Vec<usize>,
    /// Modal offsets of blocks in `u`.
    offs: Vec<usize>,
    /// Per entry of `u` (vehicle entries unused): `1/D_j` and `2 zeta_j omega_j` of the mode.
    dinv: Vec<f64>,
    cb: Vec<f64>,
    kt: Vec<f64>,
    ct: Vec<f64>,
    w: Vec<f64>,
    offset: Vec<f64>,
    /// Each tyre's lateral position on the deck, m, and its wheel track of the road.
    lat: Vec<f64>,
    track: Vec<usize>,
    /// `sin`, `cos` of each tyre's phase `pi x / L` on its span.
    sn: Vec<f64>,
    cs: Vec<f64>,
    /// Hermite weights of each tyre on a sampled block.
    herm: Vec<Hermite>,
    /// Block whose phase `sn`, `cs` track (starts off the bridge: the first step locates).
    tspan: Vec<usize>,
    /// Blocks no longer integrated (see [`Stepper::retire_block`]).
    retired: Vec<bool>,
    // Workspace, all sized at construction.
    /// Per tyre: position, road input and its rate, `g_i . x` of some vehicle vector (see
    /// [`tyre_tops`]), the tyre term `d_i`, the incremental force `p_i`, its lane.
    x: Vec<f64>,
    r: Vec<f64>,
    rd: Vec<f64>,
    gq: Vec<f64>,
    gv: Vec<f64>,
    d: Vec<f64>,
    p: Vec<f64>,
    lane: Vec<usize>,
    /// Per lane: the tyre on it (the first `on` lanes), its sort key, its phase and weights,
    /// and the first lane its row of the contact system couples to (its envelope).
    slot: Vec<usize>,
    first: Vec<usize>,
    rank: Vec<usize>,
    lsn: Vec<f64>,
    lcs: Vec<f64>,
    lherm: Vec<Hermite>,
    /// Per lane: its tyre's lateral position (torsional rows, wheel tracks of a modal file).
    llat: Vec<f64>,
    groups: Vec<Group>,
    /// Per group, `maxm` rows of `ntp` lanes: mode shapes at the tyres and `psi = D^-1 phi`.
    phi: Vec<f64>,
    psi: Vec<f64>,
    /// Starting sines of one group's lanes (zero on the lanes of other tyres).
    start: Vec<f64>,
    ut: Vec<f64>,
    vt: Vec<f64>,
    /// `a1 u~ - v~` (the damping predictor), per entry of `u`.
    yb: Vec<f64>,
    gb: Vec<f64>,
    /// Per lane: a modal sum across the tyre's span (`N_i y`, then deck deflection, velocity).
    ny: Vec<f64>,
    nyd: Vec<f64>,
    /// Per lane: the load of the tyre on the deck in the Newmark right-hand side.
    load: Vec<f64>,
    rhs: Vec<f64>,
    e: Vec<f64>,
    /// Whether tyres may leave the road ([`Contact::Separating`]), and whether a tyre is
    /// damped (its convective term is formed).
    separating: bool,
    damped: bool,
    /// Newmark parameters (to build the constants of a split step).
    nm: Newmark,
    /// Per tyre: its velocity along the deck, and the increment `p_i` that makes its total
    /// force zero (in the air).
    vx: Vec<f64>,
    pfix: Vec<f64>,
    /// Per group (when a tyre is damped), the slopes of the shapes at its damped tyres,
    /// laid out as `phi`; per lane `c_i v_i / (k_i + a1 c_i)` and `N'_i.eta`.
    dphi: Vec<f64>,
    bconv: Vec<f64>,
    nconv: Vec<f64>,
    /// One column of slopes.
    scol: Vec<f64>,
    /// The dense contact system of a step with a tyre in the air or damped on the deck.
    ef: Vec<f64>,
    /// Per tyre (composite order), the contact indicator `min(W + k d, W + k d + c d')` at the
    /// start and at the end of the step: it changes sign when the tyre leaves or lands.
    h_prev: Vec<f64>,
    h_now: Vec<f64>,
    /// Per tyre (composite order), the force it would carry in contact at the end of the step.
    f_would: Vec<f64>,
    /// Per tyre (composite order), `M^-1 g_i`, the vehicle's accelerations per newton of its
    /// force (separating, and the mass matrix regular; else empty): a tyre that lands with its
    /// damper pushing changes the accelerations at once.
    minv_g: Vec<Vec<f64>>,
    /// Inside a split step: its end time, and exact phases for every vehicle.
    t_end: Option<f64>,
    snap: Option<Box<Snapshot>>,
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
        let nt = sys.tyres();
        let ntp = padded(nt);
        let n = sys.total_dofs();
        let veh = &sys.vehicle;
        let nb = sys.viaduct.blocks.len();
        let offs: Vec<usize> = (0..nb).map(|k| sys.block_offset(k)).collect();
        let mut dinv = vec![0.0; n];
        let mut cb = vec![0.0; n];
        for (s, o) in sys.viaduct.blocks.iter().zip(&offs) {
            for j in 0..s.modes() {
                let cj = 2.0 * s.zeta[j] * s.omega[j];
                cb[o + j] = cj;
                dinv[o + j] = 1.0 / (s.omega[j] * s.omega[j] + c.a0 + c.a1 * cj);
            }
        }
        let mut order = Vec::with_capacity(nt);
        let mut unit_of = Vec::with_capacity(nt);
        let mut units = Vec::with_capacity(sys.traffic.len());
        for (k, m) in sys.traffic.members.iter().enumerate() {
            let mut mine: Vec<usize> = m.tyres.clone().collect();
            mine.sort_by(|&a, &b| veh.tyres[a].offset_m.total_cmp(&veh.tyres[b].offset_m));
            let first = order.len();
            order.extend(&mine);
            unit_of.extend(std::iter::repeat_n(k, mine.len()));
            units.push(Unit::new(sys, &c, m, &mine, first..order.len())?);
        }
        let maxm = sys
            .viaduct
            .blocks
            .iter()
            .map(|s| s.modes())
            .max()
            .unwrap_or(0);
        // At most one group per tyre and per block.
        let slots = nt.min(nb);
        let per_tyre = |f: fn(&kane_core::numeric::Tyre) -> f64| -> Vec<f64> {
            order.iter().map(|&i| f(&veh.tyres[i])).collect()
        };
        let h0 = Hermite::at(0, 0.0, 1.0, 0.0);
        let separating = sys.contact == Contact::Separating;
        let damped = veh.tyres.iter().any(|c| c.tyre_damping != 0.0);
        let snap = separating.then(|| {
            Box::new(Snapshot {
                st: st.clone(),
                sn: vec![0.0; nt],
                cs: vec![0.0; nt],
                herm: vec![h0; nt],
                tspan: vec![OFF_BRIDGE; nt],
            })
        });
        let dense_ws = if separating || damped { nt * nt } else { 0 };
        Ok(FastStepper {
            separating,
            damped,
            nm,
            vx: vec![0.0; nt],
            pfix: vec![0.0; nt],
            dphi: vec![0.0; if damped { slots * maxm * ntp } else { 0 }],
            bconv: vec![0.0; ntp],
            nconv: vec![0.0; ntp],
            scol: vec![0.0; maxm],
            ef: vec![0.0; dense_ws],
            h_prev: st.force.clone(),
            h_now: st.force.clone(),
            f_would: st.force.clone(),
            minv_g: if separating {
                let lu = veh.mass.clone().lu();
                veh.tyres
                    .iter()
                    .map(|c| nalgebra::DVector::from_column_slice(&c.coupling))
                    .map(|g| lu.solve(&g).map(|x| x.iter().copied().collect()))
                    .collect::<Option<Vec<Vec<f64>>>>()
                    .unwrap_or_default()
            } else {
                Vec::new()
            },
            t_end: None,
            snap,
            sys,
            nv: sys.vehicle_dofs(),
            nt,
            ntp,
            wide: cpu_has_avx2_fma(),
            maxm,
            sampled: sys
                .viaduct
                .blocks
                .iter()
                .any(|b| matches!(b.shape, BlockShape::Sampled(_))),
            units,
            offs,
            dinv,
            cb,
            kt: per_tyre(|c| c.tyre_stiffness),
            ct: per_tyre(|c| c.tyre_damping),
            w: per_tyre(|c| c.static_load_n),
            offset: per_tyre(|c| c.offset_m),
            lat: order.iter().map(|&i| sys.tyre_lateral(i)).collect(),
            track: order.iter().map(|&i| sys.tyre_track(i)).collect(),
            order,
            unit_of,
            sn: vec![0.0; nt],
            cs: vec![0.0; nt],
            herm: vec![h0; nt],
            tspan: vec![OFF_BRIDGE; nt],
            retired: vec![false; nb],
            x: vec![0.0; nt],
            r: vec![0.0; nt],
            rd: vec![0.0; nt],
            gq: vec![0.0; nt],
            gv: vec![0.0; nt],
            d: vec![0.0; nt],
            p: vec![0.0; nt],
            lane: vec![NO_LANE; nt],
            slot: Vec::with_capacity(nt),
            first: vec![0; ntp],
            rank: vec![0; nt],
            lsn: vec![0.0; ntp],
            lcs: vec![0.0; ntp],
            lherm: vec![h0; ntp],
            llat: vec![0.0; ntp],
            groups: Vec::with_capacity(slots),
            phi: vec![0.0; slots * maxm * ntp],
            psi: vec![0.0; slots * maxm * ntp],
            start: vec![0.0; ntp],
            ut: vec![0.0; n],
            vt: vec![0.0; n],
            yb: vec![0.0; n],
            gb: vec![0.0; n],
            ny: vec![0.0; ntp],
            nyd: vec![0.0; ntp],
            load: vec![0.0; ntp],
            rhs: vec![0.0; ntp],
            e: vec![0.0; nt * ntp],
            st,
        })
    }

    /// The coupled system being integrated.
    pub fn system(&self) -> &CoupledSystem {
        self.sys
    }

    /// Run the portable build of the step even where the CPU has AVX2 and FMA. The two builds
    /// give bit-identical results (a test checks it); this is for that comparison and for
    /// timing.
    pub fn portable(mut self) -> Self {
        self.wide = false;
        self
    }

    /// Whether the step runs its AVX2 build (the CPU has AVX2 and FMA, and
    /// [`FastStepper::portable`] was not asked for).
    pub fn uses_avx2(&self) -> bool {
        self.wide
    }

    /// Continue from `state`, taken from a run of a system with the same vehicle and time step
    /// whose first spans equal this system's (e.g. a longer viaduct, before any tyre has left
    /// the spans this system has): time, step, vehicle and modal displacements, velocities,
    /// accelerations, tyre forces and span activity are copied; the tyre phases are recomputed
    /// exactly at the next step; the tyres' contact indicators are the state's. Used by
    /// `batch::prefix_viaducts`.
    pub fn set_state(&mut self, state: &State<'_>) -> Result<(), IntegrationError> {
        self.st.set(state)?;
        self.h_prev.copy_from_slice(state.tyre_contact);
        self.tspan.fill(OFF_BRIDGE);
        self.forget_lanes();
        Ok(())
    }

    /// Continue exactly where `from` stands: a stepper of a system with the same vehicle, time
    /// step and Newmark parameters whose first spans and road equal this system's, before any
    /// tyre has left the spans both have. Unlike [`FastStepper::set_state`], the tyres' phases
    /// on their spans are copied too, so every later step is bit for bit the one this stepper
    /// would have taken from the start. `Scenario::run` continues the VAF's single span from
    /// the viaduct's run so.
    pub fn continue_from(&mut self, from: &FastStepper<'_>) -> Result<(), IntegrationError> {
        let (a, b) = (&self.st.c, &from.st.c);
        if (a.dt, a.beta, a.gamma) != (b.dt, b.beta, b.gamma)
            || self.order != from.order
            || from.retired.len() < self.retired.len()
        {
            return Err(IntegrationError::Parameter {
                field: "state",
                value: from.st.time,
                reason: "the stepper continued from has another time step, Newmark parameters \
                         or vehicle, or fewer spans"
                    .into(),
            });
        }
        self.st.set(&from.state())?;
        self.h_prev.copy_from_slice(&from.h_prev);
        self.sn.copy_from_slice(&from.sn);
        self.cs.copy_from_slice(&from.cs);
        self.tspan.copy_from_slice(&from.tspan);
        let spans = self.retired.len();
        self.retired.copy_from_slice(&from.retired[..spans]);
        self.forget_lanes();
        Ok(())
    }

    /// The Newmark constants of the predictor and corrector at the current step.
    fn newmark_range(&self) -> NewmarkRange {
        NewmarkRange::new(&self.st.c)
    }

    /// Start the lanes afresh (their order is a function of the state: only the sort's work
    /// depends on the last step's).
    fn forget_lanes(&mut self) {
        self.slot.clear();
        for u in &mut self.units {
            u.in_lanes = false;
        }
    }
}

impl Unit {
    /// The unit of traffic member `m`, whose tyres (composite indices, in driving order)
    /// are `mine` and take the internal indices `tyres`.
    fn new(
        sys: &CoupledSystem,
        c: &Consts,
        m: &crate::crossing::traffic::Member,
        mine: &[usize],
        tyres: Range<usize>,
    ) -> Result<Unit, IntegrationError> {
        let veh = &sys.vehicle;
        let dofs = m.dofs.clone();
        let (nv, nt) = (dofs.len(), mine.len());
        let (nvp, ntp) = (padded(nv), padded(nt));
        let block = |a: &DMatrix<f64>| a.view((dofs.start, dofs.start), (nv, nv)).into_owned();
        let (mass, damping, stiffness) =
            (block(&veh.mass), block(&veh.damping), block(&veh.stiffness));
        let tyre = |i: usize| &veh.tyres[mine[i]];
        let g = |i: usize, a: usize| tyre(i).coupling[dofs.start + a];
        let mut k0 = &stiffness + &mass * c.a0 + &damping * c.a1;
        let mut gm = DMatrix::zeros(nv, nt);
        for i in 0..nt {
            let ct = tyre(i);
            let alpha = ct.tyre_stiffness + c.a1 * ct.tyre_damping;
            for a in 0..nv {
                gm[(a, i)] = g(i, a);
                for b in 0..nv {
                    k0[(a, b)] -= alpha * g(i, a) * g(i, b);
                }
            }
        }
        let k0inv = k0
            .cholesky()
            .map(|ch| ch.inverse())
            .ok_or(IntegrationError::NotPositiveDefinite { time: 0.0 })?;
        let qa = &k0inv * (&mass * c.a0 + &damping * c.a1);
        let qc = &k0inv * &damping;
        let ym = &k0inv * &gm;
        let mut p0m = gm.transpose() * &ym;
        for i in 0..nt {
            let ct = tyre(i);
            p0m[(i, i)] += 1.0 / (ct.tyre_stiffness + c.a1 * ct.tyre_damping);
        }
        let mut vcols = vec![0.0; (2 * nv + nt) * nvp];
        for (k, mat) in [&qa, &qc, &ym].into_iter().enumerate() {
            for b in 0..mat.ncols() {
                let col = &mut vcols[(k * nv + b) * nvp..];
                for a in 0..nv {
                    col[a] = mat[(a, b)];
                }
            }
        }
        let mut p0 = vec![0.0; nt * ntp];
        for i in 0..nt {
            for k in 0..nt {
                p0[i * ntp + k] = p0m[(i, k)];
            }
        }
        let motion = m.motion;
        let steady = motion.accel == 0.0;
        // The phase advance per step at constant speed; backward it turns the other way.
        let phase = |s: &ModalBlock| std::f64::consts::PI * motion.speed * c.dt / s.length();
        let sign = match motion.direction {
            Direction::Forward => 1.0,
            Direction::Backward => -1.0,
        };
        let blocks = &sys.viaduct.blocks;
        Ok(Unit {
            nvp,
            ntp,
            tyres,
            motion,
            steady,
            steps: (m.end_time / c.dt).ceil() as usize,
            live: true,
            on: false,
            in_lanes: false,
            first_lane: 0,
            rot_s: blocks.iter().map(|s| sign * phase(s).sin()).collect(),
            rot_c: blocks.iter().map(|s| phase(s).cos()).collect(),
            vcols,
            g: (0..nt)
                .flat_map(|i| (0..nv).map(move |a| (i, a)))
                .map(|(i, a)| g(i, a))
                .collect(),
            gunit: (0..nt)
                .map(|i| {
                    let ones: Vec<usize> = (0..nv).filter(|&a| g(i, a) != 0.0).collect();
                    if ones.len() == 1 && g(i, ones[0]) == 1.0 {
                        ones[0]
                    } else {
                        DENSE
                    }
                })
                .collect(),
            p0,
            vcoef: vec![0.0; 2 * nv + nt],
            qf: vec![0.0; nvp],
            e: vec![0.0; nt * ntp],
            rhs: vec![0.0; ntp],
            dofs,
        })
    }
}

/// Newmark constants for the predictor and corrector on a contiguous range of unknowns.
#[derive(Clone, Copy)]
struct NewmarkRange {
    dt: f64,
    /// `(1/2 - beta) dt^2`, `(1 - gamma) dt`, `gamma dt`.
    cu: f64,
    cv: f64,
    gdt: f64,
    a0: f64,
    a1: f64,
}

impl NewmarkRange {
    fn new(c: &Consts) -> NewmarkRange {
        let dt = c.dt;
        NewmarkRange {
            dt,
            cu: (0.5 - c.beta) * dt * dt,
            cv: (1.0 - c.gamma) * dt,
            a0: c.a0,
            a1: c.a1,
            gdt: c.gamma * dt,
        }
    }

    /// `u~ = u + dt v + cu a`, `v~ = v + cv a`, `y = a1 u~ - v~` on the entries `m` of the
    /// state `(u, v, a)`.
    #[inline(always)]
    fn predict(
        &self,
        m: Range<usize>,
        (u, v, a): (&[f64], &[f64], &[f64]),
        ut: &mut [f64],
        vt: &mut [f64],
        y: &mut [f64],
    ) {
        let n = m.len();
        let (u, v, a) = (&u[m.clone()], &v[m.clone()], &a[m.clone()]);
        let (ut, vt, y) = (&mut ut[m.clone()], &mut vt[m.clone()], &mut y[m]);
        for k in 0..n {
            ut[k] = u[k] + self.dt * v[k] + self.cu * a[k];
            vt[k] = v[k] + self.cv * a[k];
            y[k] = self.a1 * ut[k] - vt[k];
        }
    }

    /// `a = a0 (u - u~)`, `v = v~ + gamma dt a`.
    #[inline(always)]
    fn correct(&self, u: &mut [f64], v: &mut [f64], a: &mut [f64], ut: &[f64], vt: &[f64]) {
        let n = u.len();
        let (v, a, ut, vt) = (&mut v[..n], &mut a[..n], &ut[..n], &vt[..n]);
        for k in 0..n {
            a[k] = self.a0 * (u[k] - ut[k]);
            v[k] = vt[k] + self.gdt * a[k];
        }
    }
}

/// Free-oscillator part of a span's Newmark solution: `gb = D^-1 (a0 u~ + C_b y)`.
#[inline(always)]
fn free_oscillator(gb: &mut [f64], dinv: &[f64], cb: &[f64], ut: &[f64], y: &[f64], a0: f64) {
    let n = gb.len();
    let (dinv, cb, ut, y) = (&dinv[..n], &cb[..n], &ut[..n], &y[..n]);
    for k in 0..n {
        gb[k] = dinv[k] * (a0 * ut[k] + cb[k] * y[k]);
    }
}

/// The shapes of a sampled block at the tyres `tyres` of a group whose chunks are `lanes`:
/// row `j` of `phi` (at `j * stride`, from the group's first lane) the cubic Hermite
/// interpolant of mode `j` at each tyre (between the two wheel tracks around its lateral
/// position `lat`, where the block has tracks), zero on the other lanes; `psi` the same times
/// `scale[j]`.
#[inline(always)]
fn sampled_series(
    phi: &mut [f64],
    psi: &mut [f64],
    stride: usize,
    scale: &[f64],
    modes: &SampledModes,
    (lanes, tyres): (Range<usize>, Range<usize>),
    (herm, lat): (&[Hermite], &[f64]),
) {
    let m = modes.modes;
    // The tyres' lanes are written below, mode by mode; only the group's other lanes of its
    // chunks (padding, or tyres of a neighbouring group) need zeros. Those are a few lanes at
    // either end, so element by element rather than a `fill` (a library call) per mode.
    let (head, tail, width) = (
        tyres.start - lanes.start,
        tyres.end - lanes.start,
        lanes.len(),
    );
    for j in 0..scale.len() {
        for l in (0..head).chain(tail..width) {
            phi[j * stride + l] = 0.0;
            psi[j * stride + l] = 0.0;
        }
    }
    if modes.tracks.len() >= 2 {
        // Between the two wheel tracks around the tyre, linearly.
        let nn = modes.x.len();
        for i in tyres {
            let lane = i - lanes.start;
            let h = &herm[i];
            let (t, lambda) = modes.track_weights(lat[i]).expect("two tracks or more");
            let at = |t: usize, j: usize| {
                let (a, b) = ((t * nn + h.node) * m + j, (t * nn + h.node + 1) * m + j);
                h.h[0] * modes.w[a]
                    + h.h[1] * modes.slope[a]
                    + h.h[2] * modes.w[b]
                    + h.h[3] * modes.slope[b]
            };
            for (j, &dj) in scale.iter().enumerate() {
                let v = (1.0 - lambda) * at(t, j) + lambda * at(t + 1, j);
                phi[j * stride + lane] = v;
                psi[j * stride + lane] = dj * v;
            }
        }
        return;
    }
    for i in tyres {
        let lane = i - lanes.start;
        let h = &herm[i];
        let (a, b) = (h.node * m, (h.node + 1) * m);
        let (wa, sa) = (&modes.w[a..a + m], &modes.slope[a..a + m]);
        let (wb, sb) = (&modes.w[b..b + m], &modes.slope[b..b + m]);
        for (j, &dj) in scale.iter().enumerate() {
            let v = h.h[0] * wa[j] + h.h[1] * sa[j] + h.h[2] * wb[j] + h.h[3] * sb[j];
            phi[j * stride + lane] = v;
            psi[j * stride + lane] = dj * v;
        }
    }
}

/// The envelope of the contact system over the lanes `slot`: per lane, the first lane its row
/// couples to, through its vehicle (`P`, every tyre of one vehicle) or its group (`S`, the
/// tyres on one block).
fn envelope(
    first: &mut [usize],
    slot: &[usize],
    unit_of: &[usize],
    units: &mut [Unit],
    groups: &[Group],
) {
    for u in units.iter_mut() {
        u.first_lane = usize::MAX;
    }
    for (a, &i) in slot.iter().enumerate() {
        let u = &mut units[unit_of[i]];
        u.first_lane = u.first_lane.min(a);
        first[a] = u.first_lane;
    }
    for gr in groups {
        for f in &mut first[gr.first..gr.end] {
            *f = (*f).min(gr.first);
        }
    }
}

/// Whether the midspan recovery can run its AVX2 build.
pub(crate) fn cpu_has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Whether the step can run its AVX2 build, whose fused multiply-adds are instructions.
pub(crate) fn cpu_has_avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        cpu_has_avx2() && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// `out_i = g_i . x`, the motion of the vehicle under each tyre, for coupling rows `g` (one
/// row of `x.len()` per tyre) stored as a unit index where they are one.
#[inline(always)]
fn tyre_tops(out: &mut [f64], unit: &[usize], g: &[f64], x: &[f64]) {
    for ((o, &u), gi) in out.iter_mut().zip(unit).zip(g.chunks_exact(x.len())) {
        *o = match u {
            DENSE => gi.iter().zip(x).map(|(g, x)| g * x).sum(),
            a => x[a],
        };
    }
}

impl Stepper for FastStepper<'_> {
    fn dt(&self) -> f64 {
        self.st.c.dt
    }

    fn retire_block(&mut self, k: usize) -> bool {
        if self.st.cblock.contains(&k) {
            return false;
        }
        self.st.deactivate(self.sys, k);
        self.retired[k] = true;
        true
    }

    fn state(&self) -> State<'_> {
        // The indicators are kept only when tyres may leave the road; glued, they are the
        // forces (the common state's).
        let st = self.st.state();
        State {
            tyre_contact: if self.separating {
                &self.h_prev
            } else {
                st.tyre_contact
            },
            ..st
        }
    }

    /// One step. With [`Contact::Separating`] the step is checked for a tyre whose contact
    /// indicator changed sign (a tyre that left or landed): it is then redone from its start,
    /// to the instant located by linear interpolation of the indicator with the old contact
    /// set and on from there with the new one, and the rest checked again (at most 8 times). A step without an event is the step `Linear` takes, bit for bit.
    fn step(&mut self) -> Result<(), IntegrationError> {
        if !self.separating {
            return self.advance_any();
        }
        let (t0, dt) = (self.st.time, self.st.c.dt);
        let n = self.st.step;
        let t1 = (n + 1) as f64 * dt;
        self.save();
        self.advance_any()?;
        let mut event = self.first_event();
        let mut ta = t0;
        let mut splits = 0;
        while let Some(theta) = event {
            if splits == MAX_SPLITS {
                break;
            }
            splits += 1;
            let tm = ta + theta * (t1 - ta);
            // A part shorter than `MIN_PART` of a step would lose the accelerations to
            // round-off (`a = a0 (u - u~)`, `a0 = 1 / (beta h^2)`): an event that close to the
            // step's end is taken at the end, one that close to its start at the start.
            if t1 - tm < MIN_PART * dt {
                break;
            }
            // The tyres that change first (by the trial just taken); back to `ta`, on to the
            // event with the old contact set, and those tyres toggled.
            let hits: Vec<usize> = self.events(theta + 1e-9).collect();
            self.restore();
            if tm - ta > MIN_PART * dt {
                self.substep(tm)?;
                self.add_air_time(tm - ta);
            }
            for i in hits {
                self.toggle(i);
            }
            self.h_prev.copy_from_slice(&self.h_now);
            ta = tm;
            self.save();
            self.substep(t1)?;
            event = self.first_event();
        }
        self.add_air_time(t1 - ta);
        // A tyre still on the wrong side after the last split (or with its event within
        // `MIN_PART` of the end) changes at the end of the step.
        let late: Vec<usize> = self.events(1.0).collect();
        for i in late {
            self.toggle(i);
        }
        self.st.step = n + 1;
        self.st.time = t1;
        self.h_prev.copy_from_slice(&self.h_now);
        Ok(())
    }
}

impl FastStepper<'_> {
    /// [`FastStepper::advance`] in the build the CPU runs.
    fn advance_any(&mut self) -> Result<(), IntegrationError> {
        #[cfg(target_arch = "x86_64")]
        if self.wide {
            // SAFETY: `wide` is set only when the CPU reports AVX2 and FMA (`FastStepper::new`).
            return unsafe { self.advance_avx2() };
        }
        self.advance()
    }

    /// The tyres whose indicator crossed zero in the step just taken at a fraction of it up
    /// to `theta`: in contact with a negative indicator, or in the air with a positive one.
    fn events(&self, theta: f64) -> impl Iterator<Item = usize> + '_ {
        (0..self.nt).filter(move |&i| {
            let (h0, h1) = (self.h_prev[i], self.h_now[i]);
            let changed = if self.st.airborne[i] {
                h1 > 0.0
            } else {
                h1 < 0.0
            };
            changed && contact::crossing_fraction(h0, h1) <= theta
        })
    }

    /// The earliest event of the step just taken, as a fraction of it.
    fn first_event(&self) -> Option<f64> {
        self.events(1.0)
            .map(|i| contact::crossing_fraction(self.h_prev[i], self.h_now[i]))
            .min_by(f64::total_cmp)
    }

    /// Tyre `i` (composite order) leaves the road or lands at the current time: its force
    /// jumps to zero or to the force it would carry (a damped tyre lands with its damper
    /// pushing), and the accelerations with it, `M^-1 g_i dF` on the vehicle and
    /// `-N_i dF` on the deck (mass-normalized modes), so that the next part of the step starts
    /// from the accelerations after the event.
    fn toggle(&mut self, i: usize) {
        let st = &mut self.st;
        st.airborne[i] = !st.airborne[i];
        let df = if st.airborne[i] {
            -st.force[i]
        } else {
            self.f_would[i]
        };
        st.force[i] += df;
        if df == 0.0 {
            return;
        }
        if let Some(m) = self.minv_g.get(i) {
            for (a, x) in st.a.iter_mut().zip(m) {
                *a += x * df;
            }
        }
        let sys = self.sys;
        if let Some((b, xl)) = sys.viaduct.locate(st.cx[i]) {
            let blk = &sys.viaduct.blocks[b];
            let o = self.offs[b];
            let mut phi = vec![0.0; blk.modes()];
            blk.shapes_at(xl, sys.tyre_lateral(i), &mut phi);
            for (a, p) in st.a[o..o + blk.modes()].iter_mut().zip(&phi) {
                *a -= p * df;
            }
        }
    }

    /// Add `dt` to the time in the air of every tyre in the air whose vehicle is still
    /// integrated: a vehicle whose part of the run has ended stays as it was, and a tyre it
    /// left in the air is not flying for the rest of the run.
    fn add_air_time(&mut self, dt: f64) {
        for u in self.units.iter().filter(|u| u.live) {
            for i in u.tyres.clone() {
                let oi = self.order[i];
                if self.st.airborne[oi] {
                    self.st.air_time[oi] += dt;
                }
            }
        }
    }

    /// Keep the state at the start of a (part of a) step.
    fn save(&mut self) {
        let s = self
            .snap
            .as_mut()
            .expect("a separating stepper keeps snapshots");
        s.st.copy_from(&self.st);
        s.sn.copy_from_slice(&self.sn);
        s.cs.copy_from_slice(&self.cs);
        s.herm.copy_from_slice(&self.herm);
        s.tspan.copy_from_slice(&self.tspan);
    }

    /// Go back to the state kept by [`FastStepper::save`].
    fn restore(&mut self) {
        let s = self
            .snap
            .as_ref()
            .expect("a separating stepper keeps snapshots");
        self.st.copy_from(&s.st);
        self.sn.copy_from_slice(&s.sn);
        self.cs.copy_from_slice(&s.cs);
        self.herm.copy_from_slice(&s.herm);
        self.tspan.copy_from_slice(&s.tspan);
        self.forget_lanes();
    }

    /// A part of a step, from the current time to `tb`: the Newmark constants, the modal
    /// factors and each vehicle's products for its length (rebuilt: events are rare), exact
    /// phases. The step count is left as it was.
    fn substep(&mut self, tb: f64) -> Result<(), IntegrationError> {
        let main = self.st.c;
        let c = Consts::new(&self.nm, tb - self.st.time);
        let sys = self.sys;
        let mut dinv = self.dinv.clone();
        for (s, &o) in sys.viaduct.blocks.iter().zip(&self.offs) {
            for j in 0..s.modes() {
                let cj = 2.0 * s.zeta[j] * s.omega[j];
                dinv[o + j] = 1.0 / (s.omega[j] * s.omega[j] + c.a0 + c.a1 * cj);
            }
        }
        let mut units = Vec::with_capacity(self.units.len());
        for (k, u) in self.units.iter().enumerate() {
            let mut sub = Unit::new(
                sys,
                &c,
                &sys.traffic.members[k],
                &self.order[u.tyres.clone()],
                u.tyres.clone(),
            )?;
            sub.steps = u.steps;
            sub.steady = false;
            units.push(sub);
        }
        std::mem::swap(&mut self.dinv, &mut dinv);
        std::mem::swap(&mut self.units, &mut units);
        self.st.c = c;
        self.t_end = Some(tb);
        let step = self.st.step;
        let done = self.advance_any();
        std::mem::swap(&mut self.dinv, &mut dinv);
        std::mem::swap(&mut self.units, &mut units);
        self.st.c = main;
        self.t_end = None;
        self.st.step = step;
        self.forget_lanes();
        done
    }

    /// [`FastStepper::advance`] compiled for AVX2 and FMA: the lane kernels inlined into it run
    /// on 256-bit registers, one instruction a chunk, and their `mul_add`s are fused
    /// instructions. Same operations in the same order as the portable build, whose `mul_add`
    /// is the runtime's `fma` (rounded once, as the instruction), so the results are
    /// bit-identical.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn advance_avx2(&mut self) -> Result<(), IntegrationError> {
        self.advance()
    }

    /// One step (see the module docs).
    #[inline(always)]
    fn advance(&mut self) -> Result<(), IntegrationError> {
        // Every field as a local binding: the slices' pointers and lengths stay in registers.
        let FastStepper {
            sys,
            st,
            nv,
            nt,
            ntp,
            wide: _,
            maxm,
            sampled,
            units,
            order,
            unit_of,
            offs,
            dinv,
            cb,
            kt,
            ct,
            w,
            offset,
            lat,
            track,
            sn,
            cs,
            herm,
            tspan,
            retired,
            x,
            r,
            rd,
            gq,
            gv,
            d,
            p,
            lane,
            slot,
            first,
            rank,
            lsn,
            lcs,
            lherm,
            llat,
            groups,
            phi,
            psi,
            start,
            ut,
            vt,
            yb,
            gb,
            ny,
            nyd,
            load,
            rhs,
            e,
            separating,
            damped,
            nm: _,
            vx,
            pfix,
            dphi,
            bconv,
            nconv,
            scol,
            ef,
            h_prev: _,
            h_now,
            f_would,
            minv_g: _,
            t_end,
            snap: _,
        } = self;
        let (separating, damped) = (*separating, *damped);
        let sys: &CoupledSystem = sys;
        let (nv, nt, ntp) = (*nv, *nt, *ntp);
        // Per-tyre arrays cut to `nt` so that the tyre loops need no bounds checks.
        let (kt, ct, w, offset) = (&kt[..nt], &ct[..nt], &w[..nt], &offset[..nt]);
        let (lat, track) = (&lat[..nt], &track[..nt]);
        let (r, rd, gq, gv) = (&mut r[..nt], &mut rd[..nt], &mut gq[..nt], &mut gv[..nt]);
        let (x, d, p, lane) = (&mut x[..nt], &mut d[..nt], &mut p[..nt], &mut lane[..nt]);
        let (sn, cs, tspan, herm) = (
            &mut sn[..nt],
            &mut cs[..nt],
            &mut tspan[..nt],
            &mut herm[..nt],
        );
        let (order, rank) = (&order[..nt], &mut rank[..nt]);
        let block = *maxm * ntp;
        let Consts { dt, a0, a1, .. } = st.c;
        let t1 = t_end.unwrap_or((st.step + 1) as f64 * dt);
        let via = &sys.viaduct;
        let nb = via.blocks.len();
        let length = via.bridge_length();

        // 0. A vehicle whose part of the run has ended, off the bridge, stays as it is.
        for u in units.iter_mut() {
            u.live =
                st.step < u.steps || u.tyres.clone().any(|i| st.cblock[order[i]] != OFF_BRIDGE);
        }
        lane.fill(NO_LANE);

        // 1. Tyre geometry and road input at t_{n+1}. A tyre that stays on a sine block
        //    advances its phase theta = pi x / L by its vehicle's fixed rotation (no
        //    trigonometry; an accelerating vehicle's phases are set exactly); on entering one
        //    the phase is set exactly. On a sampled block it takes the Hermite weights of its
        //    element. The vehicles with a tyre on the bridge take the lanes.
        for u in units.iter_mut() {
            u.on = false;
            if !u.live {
                continue;
            }
            let xf = u.motion.front(t1);
            let vel = u.motion.velocity(t1);
            let mut on = false;
            // Within the per-tyre arrays: no bounds checks in the loop.
            assert!(u.tyres.end <= nt);
            for i in u.tyres.clone() {
                let xi = match u.motion.direction {
                    Direction::Forward => xf - offset[i],
                    Direction::Backward => xf + offset[i],
                };
                let mut s = tspan[i];
                // On its block as `Viaduct::locate` has it: a joint belongs to the earlier
                // block (reached from above only driving backward).
                let still = s != OFF_BRIDGE && {
                    let l0 = via.blocks[s].start;
                    (xi > l0 || (s == 0 && xi >= l0)) && xi <= l0 + via.blocks[s].length()
                };
                if still {
                    if u.steady {
                        let (sn0, cs0) = (sn[i], cs[i]);
                        let (rs, rc) = (u.rot_s[s], u.rot_c[s]);
                        sn[i] = sn0 * rc + cs0 * rs;
                        cs[i] = cs0 * rc - sn0 * rs;
                    } else {
                        let blk = &via.blocks[s];
                        (sn[i], cs[i]) =
                            (std::f64::consts::PI * (xi - blk.start) / blk.length()).sin_cos();
                    }
                } else {
                    match via.locate(xi) {
                        Some((k, xl)) => {
                            s = k;
                            (sn[i], cs[i]) =
                                (std::f64::consts::PI * xl / via.blocks[k].length()).sin_cos();
                        }
                        None => s = OFF_BRIDGE,
                    }
                    tspan[i] = s;
                }
                let oi = order[i];
                x[i] = xi;
                vx[i] = vel;
                st.cx[oi] = xi;
                st.cblock[oi] = s;
                let (ri, slope) = if s == OFF_BRIDGE {
                    st.cspan[oi] = OFF_BRIDGE;
                    rank[i] = if xi > length { 0 } else { nb + 1 };
                    sys.profile.eval_track(xi, track[i])
                } else {
                    debug_assert!(!retired[s], "a retired block was reached again");
                    st.activate(sys, s);
                    on = true;
                    rank[i] = nb - s;
                    let blk = &via.blocks[s];
                    match &blk.shape {
                        BlockShape::Sine(_) => {
                            st.cspan[oi] = blk.spans.start;
                            let (k, xl) = (blk.spans.start, xi - blk.start);
                            sys.profile
                                .eval_on_span_track(xi, k, xl, (sn[i], cs[i]), track[i])
                        }
                        BlockShape::Sampled(m) => {
                            herm[i] = m.hermite(xi - blk.start);
                            st.cspan[oi] = via.span_at(xi).unwrap_or(OFF_BRIDGE);
                            sys.profile.eval_track(xi, track[i])
                        }
                    }
                };
                r[i] = ri;
                rd[i] = vel * slope;
            }
            u.on = on;
        }
        // Lanes along the deck: ahead of the bridge, then block by block from the last, then
        // behind it; along each, front first. Insertion sort from the last step's order (the
        // vehicles that left the bridge dropped, those that reached it appended): tyres pass
        // each other rarely, so this is about a pass over the lanes.
        if units.iter().any(|u| u.in_lanes && !u.on) {
            slot.retain(|&i| units[unit_of[i]].on);
        }
        for u in units.iter_mut() {
            if u.on && !u.in_lanes {
                slot.extend(u.tyres.clone());
            }
            u.in_lanes = u.on;
        }
        // (rank, -x, tyre) lexicographically.
        let before = |a: usize, b: usize| {
            rank[a] < rank[b] || (rank[a] == rank[b] && (x[a] > x[b] || (x[a] == x[b] && a < b)))
        };
        // One vehicle driving forward: its tyres, in driving order, are in order along the
        // deck as they stand (`tspan` follows `Viaduct::locate`, which never goes back).
        let lone = units.iter().filter(|u| u.on).count() == 1;
        let forward = units
            .iter()
            .all(|u| !u.on || u.motion.direction == Direction::Forward);
        let one = lone && forward;
        if !one {
            for k in 1..slot.len() {
                let mut j = k;
                while j > 0 && before(slot[j], slot[j - 1]) {
                    slot.swap(j, j - 1);
                    j -= 1;
                }
            }
        }
        debug_assert!(
            slot.windows(2).all(|w| !before(w[1], w[0])),
            "lanes out of order"
        );
        let on = slot.len();
        groups.clear();
        for (l, &i) in slot.iter().enumerate() {
            lane[i] = l;
            let s = tspan[i];
            lsn[l] = sn[i];
            lcs[l] = cs[i];
            llat[l] = lat[i];
            if *sampled {
                lherm[l] = herm[i];
            }
            if s == OFF_BRIDGE {
                continue;
            }
            match groups.last_mut() {
                Some(gr) if gr.block == s => gr.end = l + 1,
                last => {
                    debug_assert!(last.is_none_or(|gr| gr.block > s), "tyres out of order");
                    groups.push(Group {
                        block: s,
                        first: l,
                        end: l + 1,
                        off: offs[s],
                        modes: via.blocks[s].modes(),
                    });
                }
            }
        }
        // Shape blocks: phi_j = A sin(j theta) on the group's lanes of a sine block; the lanes
        // of other tyres start at sin = 0 and so stay exactly 0. On a sampled block the Hermite
        // interpolant, other lanes zeroed. psi = D^-1 phi alongside.
        for (k, gr) in groups.iter().enumerate() {
            let l = gr.lanes();
            match &via.blocks[gr.block].shape {
                BlockShape::Sine(model) => {
                    let lanes = &mut start[l.clone()];
                    lanes.fill(0.0);
                    lanes[gr.first - l.start..gr.end - l.start]
                        .copy_from_slice(&lsn[gr.first..gr.end]);
                    let mb = model.modes();
                    sine_series(
                        &mut phi[k * block + l.start..],
                        &mut psi[k * block + l.start..],
                        ntp,
                        &dinv[gr.off..gr.off + mb],
                        model.amplitude,
                        (lanes, &lcs[l.clone()]),
                    );
                    if let Some(tm) = &model.torsion {
                        // Torsional rows: the recurrence from y_i sin(theta) gives y_i sin(n theta).
                        for (s0, y) in lanes.iter_mut().zip(&llat[l.clone()]) {
                            *s0 *= y;
                        }
                        let o = k * block + mb * ntp + l.start;
                        sine_series(
                            &mut phi[o..],
                            &mut psi[o..],
                            ntp,
                            &dinv[gr.off + mb..gr.off + gr.modes],
                            tm.amplitude,
                            (lanes, &lcs[l]),
                        );
                    }
                }
                BlockShape::Sampled(m) => sampled_series(
                    &mut phi[k * block + l.start..],
                    &mut psi[k * block + l.start..],
                    ntp,
                    &dinv[gr.off..gr.off + gr.modes],
                    m,
                    (l.clone(), gr.first..gr.end),
                    (lherm, llat),
                ),
            }
        }
        // Slopes of the shapes at the damped tyres on the deck, and their convective factors
        // c_i v_i / (k_i + a1 c_i).
        let mut convective = false;
        if damped {
            bconv.fill(0.0);
            for (k, gr) in groups.iter().enumerate() {
                let l = gr.lanes();
                for j in 0..gr.modes {
                    let row = k * block + j * ntp;
                    dphi[row + l.start..row + l.end].fill(0.0);
                }
                let blk = &via.blocks[gr.block];
                for a in gr.first..gr.end {
                    let i = slot[a];
                    if ct[i] == 0.0 || vx[i] == 0.0 {
                        continue;
                    }
                    blk.slopes_at(x[i] - blk.start, lat[i], &mut scol[..gr.modes]);
                    for (j, &sj) in scol[..gr.modes].iter().enumerate() {
                        dphi[k * block + j * ntp + a] = sj;
                    }
                    bconv[a] = ct[i] * vx[i] / (kt[i] + a1 * ct[i]);
                    convective = true;
                }
            }
        }

        // Group k's blocks from its first lane: row j at `j * ntp`.
        let shapes = |k: usize, l: &Range<usize>| &phi[k * block + l.start..(k + 1) * block];
        let scaled = |k: usize, l: &Range<usize>| &psi[k * block + l.start..(k + 1) * block];

        // 2. Predictors u~ = u + dt v + (1/2 - beta) dt^2 a, v~ = v + (1 - gamma) dt a and
        //    y = a1 u~ - v~, on the vehicles and every active span; the free-oscillator part of
        //    the bridge solution gb = D^-1 (a0 u~ + C_b y).
        let nmk = NewmarkRange::new(&st.c);
        for u in units.iter() {
            if u.live {
                nmk.predict(u.dofs.clone(), (&st.u, &st.v, &st.a), ut, vt, yb);
            }
        }
        for (s, span) in via.blocks.iter().enumerate() {
            if st.active[s] {
                let m = offs[s]..offs[s] + span.modes();
                nmk.predict(m.clone(), (&st.u, &st.v, &st.a), ut, vt, yb);
                free_oscillator(
                    &mut gb[m.clone()],
                    &dinv[m.clone()],
                    &cb[m.clone()],
                    &ut[m.clone()],
                    &yb[m],
                    a0,
                );
            }
        }

        // 3. Tyre terms: d_i enters the vehicle, the load e_i the bridge. The deck's damping
        //    predictor under a tyre, N_i y, enters only through the tyre's damping.
        ny.fill(0.0);
        load.fill(0.0);
        for (k, gr) in groups.iter().enumerate().filter(|_| damped) {
            let l = gr.lanes();
            add_combination(
                &mut ny[l.clone()],
                shapes(k, &l),
                ntp,
                &yb[gr.off..gr.off + gr.modes],
            );
        }
        // With the bridge row of C_c y, N_i c_i (N_i.y_eta - g_i.y_q). Tyres off the bridge get a
        // load too; no shape block has a nonzero on their lanes.
        for u in units.iter() {
            if !u.live {
                continue;
            }
            let t = u.tyres.clone();
            if !damped {
                // Undamped tyres: d_i = k_i r_i, and the load W_i + d_i.
                for i in t {
                    d[i] = kt[i] * r[i];
                    if separating {
                        pfix[i] = -(w[i] + d[i]);
                    }
                    if lane[i] != NO_LANE {
                        load[lane[i]] = w[i] + d[i];
                    }
                }
                continue;
            }
            tyre_tops(&mut gq[t.clone()], &u.gunit, &u.g, &yb[u.dofs.clone()]);
            for i in t {
                let nyi = match lane[i] {
                    NO_LANE => 0.0,
                    l => ny[l],
                };
                d[i] = kt[i] * r[i] + ct[i] * (rd[i] - nyi);
                if separating {
                    // In the air: the total force W + F, F = d + c g.y + p, is zero.
                    pfix[i] = -(w[i] + d[i] + ct[i] * gq[i]);
                }
                if lane[i] != NO_LANE {
                    load[lane[i]] = w[i] + d[i] + ct[i] * gq[i];
                }
            }
        }
        for (k, gr) in groups.iter().enumerate() {
            let l = gr.lanes();
            sub_products(
                &mut gb[gr.off..gr.off + gr.modes],
                scaled(k, &l),
                ntp,
                &load[l],
            );
        }

        // 4. Each vehicle without tyres: q_free = K0^-1 f_v = QA u~ - QC v~ + Y d.
        for u in units.iter_mut() {
            if !u.live {
                continue;
            }
            let nvu = u.dofs.len();
            let (vuv, du) = u.vcoef.split_at_mut(2 * nvu);
            vuv[..nvu].copy_from_slice(&ut[u.dofs.clone()]);
            for (c, v) in vuv[nvu..].iter_mut().zip(&vt[u.dofs.clone()]) {
                *c = -v;
            }
            du.copy_from_slice(&d[u.tyres.clone()]);
            u.qf.fill(0.0);
            add_combination(&mut u.qf, &u.vcols, u.nvp, &u.vcoef);
            tyre_tops(&mut gq[u.tyres.clone()], &u.gunit, &u.g, &u.qf[..nvu]);
        }

        // 5. Tyre system E p = h - G^T q_free, E = P + S, over the lanes: P of each vehicle on
        //    its own tyres, zero between vehicles; row i of S is the combination of the rows
        //    of the group's `psi` block with the shapes at tyre i; it is zero outside the
        //    group and only its lower triangle (whole chunks of it) is formed.
        // One vehicle on the bridge driving forward, its tyres in its own order: its `P` as it
        // is, and the dense factorization of the whole system. Else each row
        // within its envelope: from the first lane of its vehicle's tyres or of its group,
        // whichever comes first (the lanes run along the deck, so that is a band about a
        // vehicle's tyres plus a span's wide), factored within the envelope.
        if one && units.len() == 1 {
            e.copy_from_slice(&units[0].p0);
        } else if one {
            let u = &units[unit_of[slot[0]]];
            for a in 0..on {
                e[a * ntp..a * ntp + on].copy_from_slice(&u.p0[a * u.ntp..a * u.ntp + on]);
            }
        } else {
            envelope(first, slot, unit_of, units, groups);
            for (a, &i) in slot.iter().enumerate() {
                let f = first[a];
                let row = &mut e[a * ntp..(a + 1) * ntp];
                row[f / LANES * LANES..padded(a + 1).min(ntp)].fill(0.0);
                let u = &units[unit_of[i]];
                for (b, &j) in slot.iter().enumerate().take(a + 1).skip(f) {
                    if unit_of[j] == unit_of[i] {
                        row[b] = u.p0[(i - u.tyres.start) * u.ntp + j - u.tyres.start];
                    }
                }
            }
        }
        for (a, &i) in slot.iter().enumerate() {
            rhs[a] = -gq[i];
        }
        rhs[on..].fill(0.0);
        for (k, gr) in groups.iter().enumerate() {
            let l = gr.lanes();
            let (ph, ps) = (shapes(k, &l), scaled(k, &l));
            add_combination(&mut rhs[l.clone()], ph, ntp, &gb[gr.off..gr.off + gr.modes]);
            add_gram_rows(e, ntp, (ph, ps), gr.modes, l, gr.first..gr.end);
        }
        // A damped tyre's convective term (row i: + b_i N'_i.(gb - psi p)) or a tyre in the air
        // (p_i fixed): the full system over the lanes, by LU.
        let air = separating && slot.iter().any(|&i| st.airborne[order[i]]);
        let solved = match on {
            0 => true,
            _ if convective || air => {
                let ef = &mut ef[..on * on];
                contact::full_from_lower(e, ntp, on, |a| if one { 0 } else { first[a] }, ef);
                if convective {
                    for (k, gr) in groups.iter().enumerate() {
                        for a in gr.first..gr.end {
                            let b = bconv[a];
                            if b == 0.0 {
                                continue;
                            }
                            let slope = |j: usize| dphi[k * block + j * ntp + a];
                            let mut dg = 0.0;
                            for j in 0..gr.modes {
                                dg += slope(j) * gb[gr.off + j];
                            }
                            rhs[a] += b * dg;
                            for c in gr.first..gr.end {
                                let mut sp = 0.0;
                                for j in 0..gr.modes {
                                    sp += slope(j) * psi[k * block + j * ntp + c];
                                }
                                ef[a * on + c] += b * sp;
                            }
                        }
                    }
                }
                if air {
                    for (a, &i) in slot.iter().enumerate() {
                        if st.airborne[order[i]] {
                            contact::fix(ef, on, on, rhs, a, pfix[i]);
                        }
                    }
                }
                contact::lu_solve(ef, rhs, on)
            }
            _ if one => cholesky::solve(e, ntp, rhs, on),
            _ => cholesky::solve_envelope(e, ntp, rhs, &first[..on]),
        };
        if !solved {
            return Err(IntegrationError::NotPositiveDefinite { time: t1 });
        }
        for (&i, &pi) in slot.iter().zip(rhs.iter()) {
            p[i] = pi;
        }
        // A vehicle off the bridge: its own system P p = -G^T q_free.
        for u in units.iter_mut() {
            if !u.live || lane[u.tyres.start] != NO_LANE {
                continue;
            }
            let ntu = u.tyres.len();
            u.e.copy_from_slice(&u.p0);
            for (h, g) in u.rhs.iter_mut().zip(&gq[u.tyres.clone()]) {
                *h = -g;
            }
            if separating {
                for i in u.tyres.clone() {
                    if st.airborne[order[i]] {
                        let k = i - u.tyres.start;
                        contact::fix(&mut u.e, u.ntp, ntu, &mut u.rhs, k, pfix[i]);
                    }
                }
            }
            if !cholesky::solve(&mut u.e, u.ntp, &mut u.rhs, ntu) {
                return Err(IntegrationError::NotPositiveDefinite { time: t1 });
            }
            p[u.tyres.clone()].copy_from_slice(&u.rhs[..ntu]);
        }

        // 6. Back-substitute: q = q_free + Y p, eta = gb - D^-1 N p.
        for u in units.iter_mut() {
            if !u.live {
                continue;
            }
            let nvu = u.dofs.len();
            add_combination(
                &mut u.qf,
                &u.vcols[2 * nvu * u.nvp..],
                u.nvp,
                &p[u.tyres.clone()],
            );
            st.u[u.dofs.clone()].copy_from_slice(&u.qf[..nvu]);
        }
        for (s, span) in via.blocks.iter().enumerate() {
            if st.active[s] {
                let o = offs[s];
                st.u[o..o + span.modes()].copy_from_slice(&gb[o..o + span.modes()]);
            }
        }
        for (k, gr) in groups.iter().enumerate() {
            let l = gr.lanes();
            sub_products(
                &mut st.u[gr.off..gr.off + gr.modes],
                scaled(k, &l),
                ntp,
                &rhs[l],
            );
        }

        // 7. Accelerations and velocities.
        for u in units.iter() {
            if !u.live {
                continue;
            }
            let m = u.dofs.clone();
            nmk.correct(
                &mut st.u[m.clone()],
                &mut st.v[m.clone()],
                &mut st.a[m.clone()],
                &ut[m.clone()],
                &vt[m],
            );
        }
        for (s, span) in via.blocks.iter().enumerate() {
            if st.active[s] {
                let m = offs[s]..offs[s] + span.modes();
                nmk.correct(
                    &mut st.u[m.clone()],
                    &mut st.v[m.clone()],
                    &mut st.a[m.clone()],
                    &ut[m.clone()],
                    &vt[m],
                );
            }
        }

        // 8. Tyre forces on the deck, from the deck deflection and velocity under each tyre
        //    (the velocities only through a tyre's damping).
        ny.fill(0.0);
        nyd.fill(0.0);
        for (k, gr) in groups.iter().enumerate() {
            let (l, m) = (gr.lanes(), gr.off..gr.off + gr.modes);
            add_combination(&mut ny[l.clone()], shapes(k, &l), ntp, &st.u[m.clone()]);
            if damped {
                add_combination(&mut nyd[l.clone()], shapes(k, &l), ntp, &st.v[m]);
            }
        }
        // The convective rate v_i N'_i.eta under the damped tyres.
        if convective {
            nconv.fill(0.0);
            for (k, gr) in groups.iter().enumerate() {
                for a in gr.first..gr.end {
                    if bconv[a] == 0.0 {
                        continue;
                    }
                    let mut s = 0.0;
                    for j in 0..gr.modes {
                        s += dphi[k * block + j * ntp + a] * st.u[gr.off + j];
                    }
                    nconv[a] = vx[slot[a]] * s;
                }
            }
        }
        for u in units.iter() {
            if !u.live {
                continue;
            }
            let t = u.tyres.clone();
            tyre_tops(&mut gq[t.clone()], &u.gunit, &u.g, &st.u[u.dofs.clone()]);
            if damped {
                tyre_tops(&mut gv[t.clone()], &u.gunit, &u.g, &st.v[u.dofs.clone()]);
            }
            for i in t {
                let (nyi, mut nydi) = match lane[i] {
                    NO_LANE => (0.0, 0.0),
                    l => (ny[l], nyd[l]),
                };
                if convective && lane[i] != NO_LANE {
                    nydi += nconv[lane[i]];
                }
                let oi = order[i];
                st.force[oi] = w[i] + kt[i] * (r[i] + nyi - gq[i]);
                if damped {
                    st.force[oi] += ct[i] * (rd[i] + nydi - gv[i]);
                }
                if separating {
                    // The force it would carry in contact, and its spring's part.
                    let spring = w[i] + kt[i] * (r[i] + nyi - gq[i]);
                    h_now[oi] = spring.min(st.force[oi]);
                    f_would[oi] = st.force[oi];
                    if st.airborne[oi] {
                        st.force[oi] = 0.0;
                    }
                }
            }
        }
        st.time = t1;
        st.step += 1;
        st.check(nv)
    }
}
