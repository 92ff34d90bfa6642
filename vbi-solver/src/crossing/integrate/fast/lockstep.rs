//! [`Lockstep`]: up to [`WIDTH`] crossings, each its own [`FastStepper`], advanced together
//! with one crossing in each lane of the SIMD registers.
//!
//! Why: one crossing's step is a chain of small dense products (9 tyres, 13 vehicle DOFs, 10
//! modes a span) and a 9 x 9 Cholesky whose square roots and divisions wait on each other;
//! its kernels pad 9 tyres to 12 lanes. Crossings of the same shape (vehicle DOFs, tyres, modes
//! a span) but of any speed, time step, road, hog, span length, span count and damping run the
//! same instruction stream, so here each product and the factorization are done once for
//! [`WIDTH`] crossings, value `l` of every vector belonging to crossing `l`: the padding and
//! the latency chains are shared. What each lane still does on its own (its tyres' places and
//! road, its spans' predictors and correctors, and, in the driver, its recording) is most of
//! its step, so four crossings cost about three and a half (1.07-1.18 times faster on whole
//! crossings, `vbi bench lanes`, docs/performance.md).
//!
//! Each lane's arithmetic is that of [`FastStepper::advance`] on its own crossing, operation
//! for operation: the same products summed in the same order, with exact zeros where that step
//! has the zeros of another group's lanes. A crossing stepped here is therefore bit for bit the
//! crossing stepped alone (the test `a_lockstep_lane_is_its_fast_stepper_bit_for_bit` compares
//! every state with `==`), and no operation mixes lanes, so a crossing's numbers do not depend
//! on its neighbours.
//!
//! The lanes share the shape of the step, so a crossing takes a lane only in the form
//! [`FastStepper::lockstep_ready`] checks: one vehicle driving forward at constant speed on
//! glued, undamped tyres (at most [`MAX_TYRES`]) over simple spans that are all alike (length,
//! modes, frequencies, damping; no torsion). The tyres of a lane stand on consecutive spans
//! `low..=high`; span `low + r` is the lane's window slot `r`, and the products with a span's
//! modal vector run once per slot over all tyres, those on other slots masked to zero, as the
//! single stepper's group blocks hold zeros on the lanes of other groups.

use super::{FastStepper, OFF_BRIDGE, cpu_has_avx2_fma, free_oscillator};
use crate::bridge::block::{BlockShape, ModalBlock};
use crate::bridge::span::SpanModel;
use crate::crossing::integrate::IntegrationError;
#[cfg(doc)]
use crate::crossing::integrate::Stepper;
use crate::crossing::traffic::Direction;

/// Crossings advanced together: four `f64`, one AVX2 register.
pub const WIDTH: usize = 4;

/// Most tyres of a crossing in a lane (the single stepper's monomorphized Cholesky sizes).
pub const MAX_TYRES: usize = 16;

/// Most vehicle DOFs of a crossing in a lane (the accumulators of the vehicle products).
pub const MAX_DOFS: usize = 64;

/// One value per lane.
type V = [f64; WIDTH];
const ZERO: V = [0.0; WIDTH];

/// Marker of a tyre on no window slot (off the bridge).
const NO_SLOT: usize = usize::MAX;

/// Up to [`WIDTH`] crossings stepped together (see the module docs). A lane holds a
/// [`FastStepper`] of its own; between steps each lane is that stepper, with its state, its
/// [`Stepper::state`] and [`Stepper::retire_block`].
#[derive(Debug)]
pub struct Lockstep<'s> {
    lanes: Vec<Option<FastStepper<'s>>>,
    /// Vehicle DOFs, tyres and modes a span, the same in every lane.
    nv: usize,
    nt: usize,
    m: usize,
    /// `nv` and `nt` padded to whole blocks of four, the strides of the mode-major shapes and of
    /// the vehicle's columns (padding holds zeros, so it adds nothing to any sum).
    nvp: usize,
    ntp: usize,
    /// Which coupling rows are a unit vector (their DOF), or dense; the same in every lane.
    gunit: Vec<usize>,
    wide: bool,
    // Each lane's constants, interleaved.
    /// Columns of `K0^-1 (a0 M + a1 C)`, `K0^-1 C`, `Y = K0^-1 G`: `[c * nvp + a]`.
    vcols: Vec<V>,
    /// `P = A^-1 + G^T K0^-1 G`: `[i * nt + k]`.
    p0: Vec<V>,
    /// Dense coupling rows `[i * nv + a]`.
    g: Vec<V>,
    kt: Vec<V>,
    w: Vec<V>,
    /// Shape amplitude of the lane's spans, and `D_j^-1` times it.
    amp: V,
    damp: Vec<V>,
    // Workspace of a step.
    /// Per tyre, its window slot in each lane, or [`NO_SLOT`].
    slot: Vec<[usize; WIDTH]>,
    /// Per window slot `r`, each tyre's mask `[r * ntp + i]`: 1 on the lanes where it stands
    /// on the slot, else 0.
    mk: Vec<V>,
    /// Per lane, the lowest span under a tyre (slot 0), or [`OFF_BRIDGE`].
    low: [usize; WIDTH],
    sn: Vec<V>,
    cs: Vec<V>,
    r: Vec<V>,
    /// Shapes at the tyres and `D^-1` times them, mode-major: `[j * ntp + i]`.
    phi: Vec<V>,
    psi: Vec<V>,
    /// Per window slot: the free-oscillator part and the modal displacements: `[r * m + j]`.
    gw: Vec<V>,
    uw: Vec<V>,
    ny: Vec<V>,
    load: Vec<V>,
    gq: Vec<V>,
    rhs: Vec<V>,
    coef: Vec<V>,
    qf: Vec<V>,
    e: Vec<V>,
}

impl<'s> Lockstep<'s> {
    /// An empty lockstep for crossings shaped as `f` (vehicle DOFs, tyres, modes a span,
    /// coupling rows); `None` when `f` cannot take a lane ([`FastStepper::lockstep_ready`]).
    pub fn like(f: &FastStepper<'_>) -> Option<Lockstep<'s>> {
        if !f.lockstep_ready() {
            return None;
        }
        let (nv, nt) = (f.nv, f.nt);
        let m = f.sys.viaduct.blocks[0].modes();
        let (nvp, ntp) = (nv.next_multiple_of(4), nt.next_multiple_of(4));
        let v = |n: usize| vec![ZERO; n];
        Some(Lockstep {
            lanes: (0..WIDTH).map(|_| None).collect(),
            nv,
            nt,
            m,
            nvp,
            ntp,
            gunit: f.units[0].gunit.clone(),
            wide: cpu_has_avx2_fma(),
            vcols: v((2 * nv + nt) * nvp),
            p0: v(nt * nt),
            g: v(nt * nv),
            kt: v(nt),
            w: v(nt),
            amp: ZERO,
            damp: v(m),
            slot: vec![[NO_SLOT; WIDTH]; nt],
            mk: v(2 * ntp),
            low: [OFF_BRIDGE; WIDTH],
            sn: v(ntp),
            cs: v(ntp),
            r: v(nt),
            phi: v(ntp * m),
            psi: v(ntp * m),
            gw: v(2 * m),
            uw: v(2 * m),
            ny: v(ntp),
            load: v(ntp),
            gq: v(nt),
            rhs: v(ntp),
            coef: v(2 * nv + nt),
            qf: v(nvp),
            e: v(nt * nt),
        })
    }

    /// Whether `f` can take a lane here: ready for a lane and of this lockstep's shape.
    pub fn fits(&self, f: &FastStepper<'_>) -> bool {
        f.lockstep_ready()
            && f.nv == self.nv
            && f.nt == self.nt
            && f.sys.viaduct.blocks[0].modes() == self.m
            && f.units[0].gunit == self.gunit
    }

    /// Put `f` in lane `l` (which must be empty), its constants into the lane.
    ///
    /// # Panics
    /// If lane `l` is taken or `f` does not [`fit`](Lockstep::fits).
    pub fn load(&mut self, l: usize, f: FastStepper<'s>) {
        assert!(self.lanes[l].is_none(), "lane {l} is taken");
        assert!(self.fits(&f), "the crossing does not fit this lockstep");
        let (nv, nt, nvp) = (self.nv, self.nt, self.nvp);
        let u = &f.units[0];
        for c in 0..2 * nv + nt {
            for a in 0..nv {
                self.vcols[c * nvp + a][l] = u.vcols[c * u.nvp + a];
            }
        }
        for i in 0..nt {
            for k in 0..nt {
                self.p0[i * nt + k][l] = u.p0[i * u.ntp + k];
            }
            for a in 0..nv {
                self.g[i * nv + a][l] = u.g[i * nv + a];
            }
            self.kt[i][l] = f.kt[i];
            self.w[i][l] = f.w[i];
        }
        let BlockShape::Sine(model) = &f.sys.viaduct.blocks[0].shape else {
            unreachable!("a lane's spans are sine blocks (lockstep_ready)");
        };
        self.amp[l] = model.amplitude;
        for j in 0..self.m {
            // As `sine_series` scales its rows.
            self.damp[j][l] = f.dinv[f.offs[0] + j] * model.amplitude;
        }
        self.lanes[l] = Some(f);
    }

    /// Take lane `l`'s stepper out (the lane is then empty).
    pub fn take(&mut self, l: usize) -> Option<FastStepper<'s>> {
        self.lanes[l].take()
    }

    /// Lane `l`'s stepper.
    pub fn lane(&self, l: usize) -> Option<&FastStepper<'s>> {
        self.lanes[l].as_ref()
    }

    /// Lane `l`'s stepper, to retire its spans.
    pub fn lane_mut(&mut self, l: usize) -> Option<&mut FastStepper<'s>> {
        self.lanes[l].as_mut()
    }

    /// Whether every lane is empty.
    pub fn is_empty(&self) -> bool {
        self.lanes.iter().all(Option::is_none)
    }

    /// One step of every lane that holds a crossing; lane `l`'s outcome is entry `l` (`Ok`
    /// for an empty lane). A lane that fails is left in an unspecified state.
    pub fn step(&mut self) -> [Result<(), IntegrationError>; WIDTH] {
        #[cfg(target_arch = "x86_64")]
        if self.wide {
            // SAFETY: `wide` is set only when the CPU reports AVX2 and FMA.
            return unsafe { self.step_avx2() };
        }
        self.step_lanes()
    }

    /// [`Lockstep::step_lanes`] compiled for AVX2 and FMA: every lane loop is one instruction.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn step_avx2(&mut self) -> [Result<(), IntegrationError>; WIDTH] {
        self.step_lanes()
    }

    /// One step; the numbered parts are those of [`FastStepper::advance`].
    #[inline(always)]
    fn step_lanes(&mut self) -> [Result<(), IntegrationError>; WIDTH] {
        let mut out: [Result<(), IntegrationError>; WIDTH] = std::array::from_fn(|_| Ok(()));
        let (nv, nt, m) = (self.nv, self.nt, self.m);
        let (nvp, ntp) = (self.nvp, self.ntp);
        let nc = 2 * nv + nt;

        // 1-2. Per lane: tyre geometry, road input and predictors, on its own stepper.
        let mut slots = 0;
        for l in 0..WIDTH {
            let Some(f) = self.lanes[l].as_mut() else {
                self.low[l] = OFF_BRIDGE;
                continue;
            };
            let (lo, hi) = f.lockstep_begin();
            self.low[l] = lo;
            if lo != OFF_BRIDGE {
                slots = slots.max(hi - lo + 1);
            }
            for i in 0..nt {
                let s = f.tspan[i];
                let on = s != OFF_BRIDGE;
                self.slot[i][l] = if on { s - lo } else { NO_SLOT };
                // A tyre off the bridge has no shape: its recurrence starts at sin = 0.
                self.sn[i][l] = if on { f.sn[i] } else { 0.0 };
                self.cs[i][l] = f.cs[i];
                self.r[i][l] = f.r[i];
            }
            let dofs = f.units[0].dofs.clone();
            for a in 0..nv {
                self.coef[a][l] = f.ut[dofs.start + a];
                self.coef[nv + a][l] = -f.vt[dofs.start + a];
            }
        }
        if self.gw.len() < slots * m {
            for v in [&mut self.gw, &mut self.uw] {
                v.resize(slots * m, ZERO);
            }
        }
        // The window's free-oscillator parts; zero on a slot past the lane's last span or not
        // yet reached (no tyre there: nothing loads it).
        for l in 0..WIDTH {
            let lo = self.low[l];
            let f = self.lanes[l].as_ref();
            for r in 0..slots {
                let span = f.filter(|_| lo != OFF_BRIDGE).and_then(|f| {
                    let b = lo + r;
                    (b < f.st.active.len() && f.st.active[b]).then(|| (f, f.offs[b]))
                });
                for j in 0..m {
                    self.gw[r * m + j][l] = span.map_or(0.0, |(f, o)| f.gb[o + j]);
                }
            }
        }

        // Per window slot, each tyre's mask (1 on the lanes where it stands on the slot).
        if self.mk.len() < slots * ntp {
            self.mk.resize(slots * ntp, ZERO);
        }
        for r in 0..slots {
            for (mk, s) in self.mk[r * ntp..].iter_mut().zip(&self.slot) {
                *mk = std::array::from_fn(|l| if s[l] == r { 1.0 } else { 0.0 });
            }
        }
        let mk = &self.mk[..slots * ntp];

        // Shape blocks, mode-major (`[j * ntp + i]`): amp sin(j theta) by the recurrence, and
        // D^-1 times them; the tyres' recurrences side by side.
        shape_series(
            (&mut self.phi, &mut self.psi),
            (&self.sn, &self.cs),
            (&self.amp, &self.damp),
            ntp,
        );
        let (phi, psi) = (&self.phi[..m * ntp], &self.psi[..m * ntp]);

        // 3. Tyre terms: d_i = k_i r_i (undamped, so `N_i y` does not enter), the load on the
        //    deck, and the loads into the window's free-oscillator parts.
        for i in 0..nt {
            for l in 0..WIDTH {
                let d = self.kt[i][l] * self.r[i][l];
                self.coef[2 * nv + i][l] = d;
                self.load[i][l] = self.w[i][l] + d;
            }
        }
        for r in 0..slots {
            sub_slot(
                &mut self.gw[r * m..(r + 1) * m],
                psi,
                &self.load,
                &mk[r * ntp..(r + 1) * ntp],
            );
        }

        // 4. The vehicle without tyres: q_free = QA u~ - QC v~ + Y d, and g_i . q_free.
        self.qf.fill(ZERO);
        combine(&mut self.qf, &self.vcols[..nc * nvp], &self.coef[..nc]);
        tyre_tops(&mut self.gq, &self.gunit, &self.g, &self.qf[..nv]);

        // 5. The contact system E p = h: E = P + S within each slot, h = N^T gb - G^T q_free.
        for (h, g) in self.rhs.iter_mut().zip(&self.gq) {
            *h = std::array::from_fn(|l| -g[l]);
        }
        slot_products(&mut self.rhs[..ntp], phi, &self.gw, mk, (m, slots), true);
        contact_matrix(&mut self.e, &self.p0, (phi, psi), mk, (nt, ntp));
        let solved = cholesky_lanes(&mut self.e, &mut self.rhs, nt);

        // 6. Back-substitution: q = q_free + Y p, eta = gb - D^-1 N p on the window.
        let mut yp = [ZERO; MAX_DOFS];
        combine(
            &mut yp[..nvp],
            &self.vcols[2 * nv * nvp..nc * nvp],
            &self.rhs[..nt],
        );
        for (q, y) in self.qf.iter_mut().zip(&yp) {
            for l in 0..WIDTH {
                q[l] += y[l];
            }
        }
        self.uw[..slots * m].copy_from_slice(&self.gw[..slots * m]);
        for r in 0..slots {
            sub_slot(
                &mut self.uw[r * m..(r + 1) * m],
                psi,
                &self.rhs,
                &mk[r * ntp..(r + 1) * ntp],
            );
        }

        // 7. Per lane: the new displacements in, accelerations and velocities.
        for l in 0..WIDTH {
            let Some(f) = self.lanes[l].as_mut() else {
                continue;
            };
            let dofs = f.units[0].dofs.clone();
            for a in 0..nv {
                f.st.u[dofs.start + a] = self.qf[a][l];
            }
            let lo = self.low[l];
            let window = |b: usize| lo != OFF_BRIDGE && (lo..lo + slots).contains(&b);
            for b in 0..f.st.active.len() {
                if !f.st.active[b] {
                    continue;
                }
                let o = f.offs[b];
                if window(b) {
                    for j in 0..m {
                        f.st.u[o + j] = self.uw[(b - lo) * m + j][l];
                    }
                } else {
                    let (u, gb) = (&mut f.st.u[o..o + m], &f.gb[o..o + m]);
                    u.copy_from_slice(gb);
                }
            }
            f.lockstep_correct();
        }

        // 8. Tyre forces from the deck deflection under each tyre and the vehicle above it.
        slot_products(&mut self.ny[..ntp], phi, &self.uw, mk, (m, slots), false);
        tyre_tops(&mut self.gq, &self.gunit, &self.g, &self.qf[..nv]);
        for (l, res) in out.iter_mut().enumerate() {
            let Some(f) = self.lanes[l].as_mut() else {
                continue;
            };
            for i in 0..nt {
                let (r, ny, gq) = (self.r[i][l], self.ny[i][l], self.gq[i][l]);
                f.st.force[f.order[i]] = self.w[i][l] + self.kt[i][l] * (r + ny - gq);
            }
            let t1 = (f.st.step + 1) as f64 * f.st.c.dt;
            f.st.time = t1;
            f.st.step += 1;
            *res = if solved[l] {
                f.st.check(nv)
            } else {
                Err(IntegrationError::NotPositiveDefinite { time: t1 })
            };
        }
        out
    }
}

/// The shapes at the tyres, mode-major: `phi[j * ntp + i] = amp sin((j+1) theta_i)` by the
/// recurrence `sin((j+1) t) = 2 cos t sin(j t) - sin((j-1) t)` from `sin`, `cos` of each tyre's
/// phase, and `psi[j * ntp + i] = damp_j sin((j+1) theta_i)` (`damp_j = D_j^-1 amp`), in the
/// operations of `lanes::sine_series`; a tyre starting at `sin = 0` (off the bridge, padding)
/// gets zeros.
#[inline(always)]
fn shape_series(
    (phi, psi): (&mut [V], &mut [V]),
    (sin, cos): (&[V], &[V]),
    (amp, damp): (&V, &[V]),
    ntp: usize,
) {
    for (b, (s4, c4)) in sin[..ntp]
        .chunks_exact(4)
        .zip(cos.chunks_exact(4))
        .enumerate()
    {
        let mut cur: [V; 4] = [s4[0], s4[1], s4[2], s4[3]];
        let mut prev = [ZERO; 4];
        let two_cos: [V; 4] = std::array::from_fn(|q| std::array::from_fn(|l| 2.0 * c4[q][l]));
        for (j, dj) in damp.iter().enumerate() {
            let o = j * ntp + 4 * b;
            let (ph, ps) = (&mut phi[o..o + 4], &mut psi[o..o + 4]);
            for q in 0..4 {
                for l in 0..WIDTH {
                    ph[q][l] = amp[l] * cur[q][l];
                    ps[q][l] = dj[l] * cur[q][l];
                    let next = two_cos[q][l].mul_add(cur[q][l], -prev[q][l]);
                    prev[q][l] = cur[q][l];
                    cur[q][l] = next;
                }
            }
        }
    }
}

/// `out_i = N_i . x_r` (or `out_i += ...` when `add`) per lane for the `ntp` tyres, `r` the
/// window slot tyre `i` stands on, `x_r = x[r * m..]`: each tyre's shapes summed against each
/// slot's modal vector from zero over the modes (as `add_combination` sums) and masked to its
/// own slot, which adds zeros for the others (`0 + 1 a + 0 b = a`). A tyre on no slot gets zero
/// (or keeps `out_i`). Four tyres at a time, their sums in registers.
#[inline(always)]
fn slot_products(
    out: &mut [V],
    phi: &[V],
    x: &[V],
    mk: &[V],
    (m, slots): (usize, usize),
    add: bool,
) {
    let ntp = out.len();
    for (b, o4) in out.chunks_exact_mut(4).enumerate() {
        let mut tot = [ZERO; 4];
        for r in 0..slots {
            let mut acc = [ZERO; 4];
            for (j, y) in x[r * m..(r + 1) * m].iter().enumerate() {
                let p = &phi[j * ntp + 4 * b..j * ntp + 4 * b + 4];
                for q in 0..4 {
                    for l in 0..WIDTH {
                        acc[q][l] = y[l].mul_add(p[q][l], acc[q][l]);
                    }
                }
            }
            let k = &mk[r * ntp + 4 * b..r * ntp + 4 * b + 4];
            for q in 0..4 {
                for l in 0..WIDTH {
                    tot[q][l] += k[q][l] * acc[q][l];
                }
            }
        }
        for q in 0..4 {
            for l in 0..WIDTH {
                o4[q][l] = if add { o4[q][l] + tot[q][l] } else { tot[q][l] };
            }
        }
    }
}

/// `out_j -= sum_i psi_ij mk_i x_i` per lane for the `m` rows of `out`, over the `ntp` tyres
/// masked by `mk` to one window slot, summed as `lanes::sub_products` sums a padded row: one
/// accumulator per tyre index modulo four, the four added pairwise.
#[inline(always)]
fn sub_slot(out: &mut [V], psi: &[V], x: &[V], mk: &[V]) {
    let ntp = mk.len();
    let mut xm = [ZERO; MAX_TYRES];
    for ((o, x), k) in xm.iter_mut().zip(x).zip(mk) {
        *o = std::array::from_fn(|l| k[l] * x[l]);
    }
    let xm = &xm[..ntp];
    for (o, row) in out.iter_mut().zip(psi.chunks_exact(ntp)) {
        let mut acc = [ZERO; 4];
        for (p4, x4) in row.chunks_exact(4).zip(xm.chunks_exact(4)) {
            for q in 0..4 {
                for l in 0..WIDTH {
                    acc[q][l] = p4[q][l].mul_add(x4[q][l], acc[q][l]);
                }
            }
        }
        for l in 0..WIDTH {
            o[l] -= (acc[0][l] + acc[1][l]) + (acc[2][l] + acc[3][l]);
        }
    }
}

/// `out += sum_c coef_c col_c` per lane, column `c` the `out.len()` (a multiple of four) values
/// at `cols[c * out.len()..]`: each entry summed over the columns in order from zero, as
/// `add_combination` sums; four entries at a time, their sums in registers.
#[inline(always)]
fn combine(out: &mut [V], cols: &[V], coef: &[V]) {
    let n = out.len();
    for (b, o4) in out.chunks_exact_mut(4).enumerate() {
        let mut acc = [ZERO; 4];
        for (col, x) in cols.chunks_exact(n).zip(coef) {
            let c = &col[4 * b..4 * b + 4];
            for q in 0..4 {
                for l in 0..WIDTH {
                    acc[q][l] = x[l].mul_add(c[q][l], acc[q][l]);
                }
            }
        }
        for q in 0..4 {
            for l in 0..WIDTH {
                o4[q][l] += acc[q][l];
            }
        }
    }
}

/// `E = P + S` per lane, lower triangle (`nt x nt`, rows `nt` apart), `S_ik = sum_j phi_ij
/// psi_kj` where tyres `i` and `k` stand on one window slot (masks `mk`, rows `ntp` apart) and
/// zero elsewhere: the sums from zero over the modes as the single stepper forms its rows,
/// four columns at a time in registers.
#[inline(always)]
fn contact_matrix(
    e: &mut [V],
    p0: &[V],
    (phi, psi): (&[V], &[V]),
    mk: &[V],
    (nt, ntp): (usize, usize),
) {
    for i in 0..nt {
        for kb in (0..=i).step_by(4) {
            let mut acc = [ZERO; 4];
            for (ph, ps) in phi.chunks_exact(ntp).zip(psi.chunks_exact(ntp)) {
                let x = ph[i];
                let p = &ps[kb..kb + 4];
                for q in 0..4 {
                    for l in 0..WIDTH {
                        acc[q][l] = x[l].mul_add(p[q][l], acc[q][l]);
                    }
                }
            }
            // Both on one slot: the sum of the slot masks' products is 1, else 0.
            let mut same = [ZERO; 4];
            for mr in mk.chunks_exact(ntp) {
                let k = &mr[kb..kb + 4];
                for q in 0..4 {
                    for l in 0..WIDTH {
                        same[q][l] += mr[i][l] * k[q][l];
                    }
                }
            }
            for q in 0..(i + 1 - kb).min(4) {
                let (o, p) = (i * nt + kb + q, &p0[i * nt + kb + q]);
                for l in 0..WIDTH {
                    e[o][l] = p[l] + same[q][l] * acc[q][l];
                }
            }
        }
    }
}

/// `out_i = g_i . q` per lane, a unit coupling row read off (as the single stepper's
/// `tyre_tops`).
#[inline(always)]
fn tyre_tops(out: &mut [V], gunit: &[usize], g: &[V], q: &[V]) {
    let nv = q.len();
    for (i, (o, &u)) in out.iter_mut().zip(gunit).enumerate() {
        *o = match u {
            super::DENSE => {
                let mut s = [-0.0; WIDTH];
                for (g, q) in g[i * nv..(i + 1) * nv].iter().zip(q) {
                    for l in 0..WIDTH {
                        s[l] += g[l] * q[l];
                    }
                }
                s
            }
            a => q[a],
        };
    }
}

/// Solve `E x = b` per lane as `L D L^T`, `E` `n x n` row-major (lower triangle read), `b`
/// overwritten with `x`: the operations of `cholesky::solve` for size `n`, in its order.
/// Lane `l` is false where its `E` is not positive definite.
#[inline(always)]
fn cholesky_lanes(e: &mut [V], b: &mut [V], n: usize) -> [bool; WIDTH] {
    macro_rules! by_size {
        ($($k:literal)*) => {
            match n {
                $($k => cholesky_fixed::<$k>(e, b),)*
                _ => unreachable!("at most MAX_TYRES tyres take a lane"),
            }
        };
    }
    by_size!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
}

/// [`cholesky_lanes`] for `N x N`: constant loop bounds. `e` keeps the unscaled factor
/// (`L_ik d_k`), `l` the unit one.
#[inline(always)]
fn cholesky_fixed<const N: usize>(e: &mut [V], b: &mut [V]) -> [bool; WIDTH] {
    let e = &mut e[..N * N];
    let b = &mut b[..N];
    let mut l = [[ZERO; N]; N];
    let mut rd = [ZERO; N];
    let mut ok = [true; WIDTH];
    for j in 0..N {
        let mut d = e[j * N + j];
        for k in 0..j {
            let (c, u) = (e[j * N + k], l[j][k]);
            for w in 0..WIDTH {
                d[w] -= c[w] * u[w];
            }
        }
        for w in 0..WIDTH {
            ok[w] &= d[w] > 0.0;
            rd[j][w] = 1.0 / d[w];
        }
        for i in j + 1..N {
            let mut s = e[i * N + j];
            for k in 0..j {
                let (c, u) = (e[i * N + k], l[j][k]);
                for w in 0..WIDTH {
                    s[w] -= c[w] * u[w];
                }
            }
            e[i * N + j] = s;
            for w in 0..WIDTH {
                l[i][j][w] = s[w] * rd[j][w];
            }
        }
    }
    for i in 0..N {
        let mut x = b[i];
        for k in 0..i {
            let (u, y) = (l[i][k], b[k]);
            for w in 0..WIDTH {
                x[w] -= u[w] * y[w];
            }
        }
        b[i] = x;
    }
    for i in 0..N {
        for w in 0..WIDTH {
            b[i][w] *= rd[i][w];
        }
    }
    for i in (0..N).rev() {
        let mut x = b[i];
        for k in i + 1..N {
            let (u, y) = (l[k][i], b[k]);
            for w in 0..WIDTH {
                x[w] -= u[w] * y[w];
            }
        }
        b[i] = x;
    }
    ok
}

impl FastStepper<'_> {
    /// Whether this crossing can take a [`Lockstep`] lane: one vehicle driving forward at
    /// constant speed, integrated to the end of the run, on glued undamped tyres (at most
    /// [`MAX_TYRES`]), over simple spans all alike (sine blocks of one span, one length,
    /// amplitude and `D^-1` mode by mode, no torsion), at the start of its run.
    pub fn lockstep_ready(&self) -> bool {
        let via = &self.sys.viaduct;
        let Some(b0) = via.blocks.first() else {
            return false;
        };
        let u = &self.units[0];
        let run_steps = (self.sys.duration() / self.st.c.dt).ceil() as usize;
        fn sine(b: &ModalBlock) -> Option<&SpanModel> {
            match &b.shape {
                BlockShape::Sine(s) => (s.torsion.is_none() && b.spans.len() == 1).then_some(s),
                BlockShape::Sampled(_) => None,
            }
        }
        let Some(s0) = sine(b0) else {
            return false;
        };
        let m = b0.modes();
        let alike = via.blocks.iter().enumerate().all(|(k, b)| {
            sine(b).is_some_and(|s| s.amplitude.to_bits() == s0.amplitude.to_bits())
                && b.modes() == m
                && b.length().to_bits() == b0.length().to_bits()
                && (0..m).all(|j| {
                    let (a, z) = (self.offs[k] + j, self.offs[0] + j);
                    self.dinv[a].to_bits() == self.dinv[z].to_bits()
                        && self.cb[a].to_bits() == self.cb[z].to_bits()
                })
                && u.rot_s[k].to_bits() == u.rot_s[0].to_bits()
                && u.rot_c[k].to_bits() == u.rot_c[0].to_bits()
        });
        self.units.len() == 1
            && u.steady
            && u.motion.direction == Direction::Forward
            && u.steps >= run_steps
            && !self.separating
            && !self.damped
            && (1..=MAX_TYRES).contains(&self.nt)
            && self.nv <= MAX_DOFS
            && self.t_end.is_none()
            && alike
    }

    /// Parts 1 and 2 of [`FastStepper::advance`] for a lane: the tyres' places, phases and
    /// road input at the end of the step, and the predictors of the vehicle and of every
    /// active span with their free-oscillator parts. Returns the lowest and highest span
    /// under a tyre (`OFF_BRIDGE` when none is).
    fn lockstep_begin(&mut self) -> (usize, usize) {
        let sys = self.sys;
        let via = &sys.viaduct;
        let nmk = self.newmark_range();
        let st = &mut self.st;
        let u = &self.units[0];
        let dt = st.c.dt;
        let t1 = (st.step + 1) as f64 * dt;
        let xf = u.motion.front(t1);
        let (mut lo, mut hi) = (OFF_BRIDGE, 0);
        for i in 0..self.nt {
            let xi = xf - self.offset[i];
            let mut s = self.tspan[i];
            let still = s != OFF_BRIDGE && {
                let l0 = via.blocks[s].start;
                (xi > l0 || (s == 0 && xi >= l0)) && xi <= l0 + via.blocks[s].length()
            };
            if still {
                let (sn0, cs0) = (self.sn[i], self.cs[i]);
                let (rs, rc) = (u.rot_s[s], u.rot_c[s]);
                self.sn[i] = sn0 * rc + cs0 * rs;
                self.cs[i] = cs0 * rc - sn0 * rs;
            } else {
                match via.locate(xi) {
                    Some((k, xl)) => {
                        s = k;
                        (self.sn[i], self.cs[i]) =
                            (std::f64::consts::PI * xl / via.blocks[k].length()).sin_cos();
                    }
                    None => s = OFF_BRIDGE,
                }
                self.tspan[i] = s;
            }
            let oi = self.order[i];
            self.x[i] = xi;
            st.cx[oi] = xi;
            st.cblock[oi] = s;
            let track = self.track[i];
            self.r[i] = if s == OFF_BRIDGE {
                st.cspan[oi] = OFF_BRIDGE;
                sys.profile.eval_track(xi, track).0
            } else {
                st.activate(sys, s);
                lo = lo.min(s);
                hi = hi.max(s);
                let blk = &via.blocks[s];
                st.cspan[oi] = blk.spans.start;
                let (k, xl) = (blk.spans.start, xi - blk.start);
                sys.profile
                    .eval_on_span_track(xi, k, xl, (self.sn[i], self.cs[i]), track)
                    .0
            };
        }
        nmk.predict(
            u.dofs.clone(),
            (&st.u, &st.v, &st.a),
            &mut self.ut,
            &mut self.vt,
            &mut self.yb,
        );
        for (s, span) in via.blocks.iter().enumerate() {
            if st.active[s] {
                let m = self.offs[s]..self.offs[s] + span.modes();
                nmk.predict(
                    m.clone(),
                    (&st.u, &st.v, &st.a),
                    &mut self.ut,
                    &mut self.vt,
                    &mut self.yb,
                );
                free_oscillator(
                    &mut self.gb[m.clone()],
                    &self.dinv[m.clone()],
                    &self.cb[m.clone()],
                    &self.ut[m.clone()],
                    &self.yb[m],
                    nmk.a0,
                );
            }
        }
        (lo, hi)
    }

    /// Part 7 of [`FastStepper::advance`] for a lane whose new displacements are in:
    /// accelerations and velocities of the vehicle and of every active span.
    fn lockstep_correct(&mut self) {
        let nmk = self.newmark_range();
        let st = &mut self.st;
        let dofs = self.units[0].dofs.clone();
        nmk.correct(
            &mut st.u[dofs.clone()],
            &mut st.v[dofs.clone()],
            &mut st.a[dofs.clone()],
            &self.ut[dofs.clone()],
            &self.vt[dofs],
        );
        for (s, span) in self.sys.viaduct.blocks.iter().enumerate() {
            if st.active[s] {
                let m = self.offs[s]..self.offs[s] + span.modes();
                nmk.correct(
                    &mut st.u[m.clone()],
                    &mut st.v[m.clone()],
                    &mut st.a[m.clone()],
                    &self.ut[m.clone()],
                    &self.vt[m],
                );
            }
        }
    }
}
