//! One Euler-Bernoulli girder continuous over all the supports of its spans, pinned at each,
//! by finite elements: its modes (for the dynamics) and its exact static influence lines (for
//! the mode-acceleration recovery and the static reference of the DAF).
//!
//! Elements are the two-node cubic Hermite beam elements with consistent mass (Przemieniecki,
//! "Theory of Matrix Structural Analysis", ch. 5 and 11), `elements_per_span` equal ones per
//! span, each span with its own mass and rigidity. Degrees of freedom per node: the upward
//! deflection `w` and the slope `w'`; `w = 0` at every support. Modes solve `K phi = omega^2 M
//! phi` as the symmetric problem `L^-1 M L^-T y = y / omega^2` with `K = L L^T` (faer's
//! Cholesky and self-adjoint eigensolver; faer has no generalized symmetric one), whose
//! largest eigenvalues, the lowest modes, come out to machine precision.
//!
//! Static influence lines are exact, not approximated: a span carries no load between its
//! supports in the Mueller-Breslau picture, so the influence line of a support reaction (the
//! deflected shape of the girder with that support lifted by one) is a cubic between nodes,
//! which the elements represent exactly; the moment at any section follows from the reactions
//! by statics. The deflection at a node under a load anywhere is, by Maxwell's reciprocity,
//! the deflected shape under a unit load at that node, again exact between nodes.

use std::sync::{Arc, OnceLock};

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

use crate::bridge::block::{NodeIndex, SampledModes};
use crate::bridge::recent::{Recent, enabled};
use crate::bridge::span::Span;

/// Why a girder's modes cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GirderError {
    /// The eigensolver or a factorization failed (a singular model).
    #[error("the continuous girder's {0} failed: the model is singular")]
    Singular(&'static str),
    /// Fewer degrees of freedom than modes asked for.
    #[error(
        "the continuous girder has {dofs} degrees of freedom, fewer than the {modes} modes asked for"
    )]
    TooFewDofs {
        /// Free degrees of freedom.
        dofs: usize,
        /// Modes asked for.
        modes: usize,
    },
}

/// The finite-element mesh of a continuous girder.
#[derive(Clone, Debug)]
pub struct Girder {
    /// Node positions from the first support, m.
    pub nodes: Vec<f64>,
    /// Node index of each support (first, interior, last).
    pub supports: Vec<usize>,
    /// Per element: length, mass per length, rigidity, span index.
    elements: Vec<(f64, f64, f64, usize)>,
    /// Per node degree of freedom (`2 n` deflection, `2 n + 1` slope): its index among the free
    /// ones, or `None` at a support's deflection.
    free: Vec<Option<usize>>,
    nfree: usize,
}

/// The modes of a girder.
#[derive(Clone, Debug)]
pub struct GirderModes {
    /// Circular frequencies, rad/s.
    pub omega: Vec<f64>,
    /// Shapes at the nodes.
    pub shapes: Arc<SampledModes>,
    /// Share of each mode's strain energy in each span: `energy[j][s]`, summing to 1.
    pub energy: Vec<Vec<f64>>,
}

/// Element stiffness `EI / h^3 [...]` in the order `w1, w1', w2, w2'`.
fn element_stiffness(h: f64, ei: f64) -> [[f64; 4]; 4] {
    let c = ei / (h * h * h);
    let (h2, h1) = (h * h, h);
    [
        [12.0 * c, 6.0 * h1 * c, -12.0 * c, 6.0 * h1 * c],
        [6.0 * h1 * c, 4.0 * h2 * c, -6.0 * h1 * c, 2.0 * h2 * c],
        [-12.0 * c, -6.0 * h1 * c, 12.0 * c, -6.0 * h1 * c],
        [6.0 * h1 * c, 2.0 * h2 * c, -6.0 * h1 * c, 4.0 * h2 * c],
    ]
}

/// Consistent element mass `mu h / 420 [...]`.
fn element_mass(h: f64, mu: f64) -> [[f64; 4]; 4] {
    let c = mu * h / 420.0;
    let h2 = h * h;
    [
        [156.0 * c, 22.0 * h * c, 54.0 * c, -13.0 * h * c],
        [22.0 * h * c, 4.0 * h2 * c, 13.0 * h * c, -3.0 * h2 * c],
        [54.0 * c, 13.0 * h * c, 156.0 * c, -22.0 * h * c],
        [-13.0 * h * c, -3.0 * h2 * c, -22.0 * h * c, 4.0 * h2 * c],
    ]
}

impl Girder {
    /// Mesh `spans` (lengths, masses, rigidities) with `elements_per_span` equal elements each.
    pub fn new(spans: &[Span], elements_per_span: usize) -> Girder {
        let ne = elements_per_span.max(1);
        let mut nodes = vec![0.0];
        let mut supports = vec![0];
        let mut elements = Vec::with_capacity(spans.len() * ne);
        let mut x0 = 0.0;
        for (k, s) in spans.iter().enumerate() {
            let h = s.length_m / ne as f64;
            for e in 1..=ne {
                // The last node of a span lands exactly on its support.
                nodes.push(if e == ne {
                    x0 + s.length_m
                } else {
                    x0 + e as f64 * h
                });
                elements.push((h, s.mass_per_length, s.flexural_rigidity, k));
            }
            x0 += s.length_m;
            supports.push(nodes.len() - 1);
        }
        let mut free = vec![None; 2 * nodes.len()];
        let mut nfree = 0;
        for (d, f) in free.iter_mut().enumerate() {
            if d % 2 == 0 && supports.contains(&(d / 2)) {
                continue;
            }
            *f = Some(nfree);
            nfree += 1;
        }
        Girder {
            nodes,
            supports,
            elements,
            free,
            nfree,
        }
    }

    /// Number of free degrees of freedom.
    pub fn free_dofs(&self) -> usize {
        self.nfree
    }

    /// Assemble `(K, M)` over the free degrees of freedom.
    fn assemble(&self) -> (Mat<f64>, Mat<f64>) {
        let n = self.nfree;
        let mut k = Mat::<f64>::zeros(n, n);
        let mut m = Mat::<f64>::zeros(n, n);
        for (e, &(h, mu, ei, _)) in self.elements.iter().enumerate() {
            let (ke, me) = (element_stiffness(h, ei), element_mass(h, mu));
            let dofs = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3];
            for (a, &da) in dofs.iter().enumerate() {
                let Some(ra) = self.free[da] else { continue };
                for (b, &db) in dofs.iter().enumerate() {
                    let Some(rb) = self.free[db] else { continue };
                    k[(ra, rb)] += ke[a][b];
                    m[(ra, rb)] += me[a][b];
                }
            }
        }
        (k, m)
    }

    /// Node values (deflection, slope) of a free-dof vector, with zeros at the supports.
    fn nodal(&self, u: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let nn = self.nodes.len();
        let get = |d: usize| self.free[d].map_or(0.0, |i| u[i]);
        (
            (0..nn).map(|n| get(2 * n)).collect(),
            (0..nn).map(|n| get(2 * n + 1)).collect(),
        )
    }

    /// The lowest `count` modes, mass-normalized, each signed so that its slope at the first
    /// support is positive (as `sin(j pi x / L)`), with their moments at the nodes.
    pub fn modes(&self, count: usize) -> Result<GirderModes, GirderError> {
        let n = self.nfree;
        if count > n {
            return Err(GirderError::TooFewDofs {
                dofs: n,
                modes: count,
            });
        }
        let (k, m) = self.assemble();
        // The lowest modes are the largest eigenvalues 1 / omega^2 of L^-1 M L^-T with
        // K = L L^T: computed to a relative round-off of the largest, i.e. to machine
        // precision, where L^-1 K L^-T would lose them under its highest frequencies (1e-3 of
        // mode 1 at 128 elements per span).
        let llt = k
            .llt(Side::Lower)
            .map_err(|_| GirderError::Singular("stiffness factorization"))?;
        let l = llt.L();
        // B = L^-1 M L^-T: X = L^-1 M, then B = L^-1 X^T (M symmetric).
        let mut x = m.clone();
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(
            l,
            x.as_mut(),
            faer::Par::Seq,
        );
        let mut b = x.transpose().to_owned();
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(
            l,
            b.as_mut(),
            faer::Par::Seq,
        );
        // Symmetrize the round-off before the self-adjoint solver reads one triangle.
        let b = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (b[(i, j)] + b[(j, i)]));
        let evd = b
            .self_adjoint_eigen(Side::Lower)
            .map_err(|_| GirderError::Singular("eigensolver"))?;
        let (s, u) = (evd.S(), evd.U());
        // Eigenvalues ascend: mode j is column n - 1 - j. phi = L^-T y, then mass-normalized.
        let mut y = Mat::<f64>::from_fn(n, count, |i, j| u[(i, n - 1 - j)]);
        faer::linalg::triangular_solve::solve_upper_triangular_in_place(
            l.transpose(),
            y.as_mut(),
            faer::Par::Seq,
        );
        for j in 0..count {
            let col: Vec<f64> = (0..n).map(|i| y[(i, j)]).collect();
            let (w, s) = self.nodal(&col);
            let norm = self
                .element_sums(&w, &s, |h, mu, _| element_mass(h, mu))
                .iter()
                .sum::<f64>()
                .sqrt();
            for i in 0..n {
                y[(i, j)] /= norm;
            }
        }
        let nn = self.nodes.len();
        let mut w = vec![0.0; nn * count];
        let mut slope = vec![0.0; nn * count];
        let mut moment = vec![0.0; nn * count];
        let mut omega = Vec::with_capacity(count);
        let mut energy = Vec::with_capacity(count);
        for j in 0..count {
            let mu = s[n - 1 - j];
            if !(mu.is_finite() && mu > 0.0) {
                return Err(GirderError::Singular("eigensolver"));
            }
            let lam = 1.0 / mu;
            omega.push(lam.sqrt());
            let phi: Vec<f64> = (0..n).map(|i| y[(i, j)]).collect();
            let (mut wv, mut sv) = self.nodal(&phi);
            let largest = sv.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let sign = if sv[0].abs() > 1e-6 * largest {
                sv[0].signum()
            } else {
                let big = wv
                    .iter()
                    .copied()
                    .fold(0.0f64, |a, v| if v.abs() > a.abs() { v } else { a });
                big.signum()
            };
            if sign < 0.0 {
                wv.iter_mut().for_each(|v| *v = -*v);
                sv.iter_mut().for_each(|v| *v = -*v);
            }
            let mv = self.nodal_moments(&wv, &sv, lam);
            for nd in 0..nn {
                w[nd * count + j] = wv[nd];
                slope[nd * count + j] = sv[nd];
                moment[nd * count + j] = mv[nd];
            }
            let parts: Vec<f64> = self
                .element_sums(&wv, &sv, |h, _, ei| element_stiffness(h, ei))
                .iter()
                .map(|p| p.max(0.0))
                .collect();
            let total: f64 = parts.iter().sum();
            energy.push(parts.iter().map(|p| p / total).collect());
        }
        Ok(GirderModes {
            omega,
            shapes: Arc::new(SampledModes {
                x: self.nodes.clone(),
                modes: count,
                tracks: Vec::new(),
                w,
                slope,
                moment,
            }),
            energy,
        })
    }

    /// Per span, `sum_e u_e^T A_e u_e` over its elements of the nodal deflections `w` and
    /// slopes `s`, with `A_e = matrix(h, mu, EI)` (the element's stiffness: twice its strain
    /// energy; its mass: its share of the modal mass).
    fn element_sums(
        &self,
        w: &[f64],
        s: &[f64],
        matrix: impl Fn(f64, f64, f64) -> [[f64; 4]; 4],
    ) -> Vec<f64> {
        let mut out = vec![0.0; self.supports.len() - 1];
        for (e, &(h, mu, ei, span)) in self.elements.iter().enumerate() {
            let a = matrix(h, mu, ei);
            let u = [w[e], s[e], w[e + 1], s[e + 1]];
            for r in 0..4 {
                for c in 0..4 {
                    out[span] += u[r] * a[r][c] * u[c];
                }
            }
        }
        out
    }

    /// Bending moments (sagging positive) at the nodes of a mode with eigenvalue `lam`, from the
    /// element end forces `(K_e - lam M_e) u_e`, which equilibrium makes agree between the two
    /// elements at a node: the left end of an element carries `-f_2`, the right end `f_4`.
    fn nodal_moments(&self, w: &[f64], s: &[f64], lam: f64) -> Vec<f64> {
        let nn = self.nodes.len();
        let mut sum = vec![0.0; nn];
        let mut count = vec![0.0; nn];
        for (e, &(h, mu, ei, _)) in self.elements.iter().enumerate() {
            let (ke, me) = (element_stiffness(h, ei), element_mass(h, mu));
            let u = [w[e], s[e], w[e + 1], s[e + 1]];
            let f = |r: usize| {
                (0..4)
                    .map(|c| (ke[r][c] - lam * me[r][c]) * u[c])
                    .sum::<f64>()
            };
            sum[e] -= f(1);
            count[e] += 1.0;
            sum[e + 1] += f(3);
            count[e + 1] += 1.0;
        }
        sum.iter().zip(&count).map(|(s, c)| s / c).collect()
    }

    /// The exact static influence lines of this girder.
    pub fn statics(&self) -> Result<GirderStatics, GirderError> {
        let (k, _) = self.assemble();
        let llt = k
            .llt(Side::Lower)
            .map_err(|_| GirderError::Singular("stiffness factorization"))?;
        let n = self.nfree;
        let solve = |rhs: Mat<f64>| -> (Vec<f64>, Vec<f64>) {
            let u = llt.solve(&rhs);
            let v: Vec<f64> = (0..n).map(|i| u[(i, 0)]).collect();
            self.nodal(&v)
        };
        // Reaction of support s under a unit downward load at a: the shape of the girder with
        // that support lifted by one (Mueller-Breslau): K_ff u = -K_fs.
        let (kfull, _) = self.assemble_full();
        let mut reactions = Vec::with_capacity(self.supports.len());
        for &sn in &self.supports {
            let d = 2 * sn;
            let rhs = Mat::<f64>::from_fn(n, 1, |_, _| 0.0);
            let mut rhs = rhs;
            for (col, f) in self.free.iter().enumerate() {
                if let Some(i) = f {
                    rhs[(*i, 0)] = -kfull[(col, d)];
                }
            }
            let (mut w, s) = solve(rhs);
            w[sn] = 1.0;
            reactions.push((w, s));
        }
        Ok(GirderStatics {
            nodes: self.nodes.clone(),
            supports: self.supports.iter().map(|&i| self.nodes[i]).collect(),
            reactions,
            flexibility: Arc::new(GirderFlex {
                llt,
                free: self.free.clone(),
                nodes: self.nodes.clone(),
            }),
            sections: (0..self.nodes.len()).map(|_| OnceLock::new()).collect(),
            index: Arc::new(NodeIndex::new(&self.nodes)),
            peaks: Arc::default(),
        })
    }

    /// The full stiffness over every degree of freedom (supports included), for reactions.
    fn assemble_full(&self) -> (Mat<f64>, ()) {
        let nd = 2 * self.nodes.len();
        let mut k = Mat::<f64>::zeros(nd, nd);
        for (e, &(h, _, ei, _)) in self.elements.iter().enumerate() {
            let ke = element_stiffness(h, ei);
            for a in 0..4 {
                for b in 0..4 {
                    k[(2 * e + a, 2 * e + b)] += ke[a][b];
                }
            }
        }
        (k, ())
    }
}

/// The factored stiffness of a girder, for deflection influence lines.
struct GirderFlex {
    llt: faer::linalg::solvers::Llt<f64>,
    free: Vec<Option<usize>>,
    nodes: Vec<f64>,
}

impl std::fmt::Debug for GirderFlex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GirderFlex")
            .field("nodes", &self.nodes.len())
            .finish()
    }
}

/// Exact static influence lines of a continuous girder (positions from its first support).
#[derive(Clone, Debug)]
pub struct GirderStatics {
    /// Node positions, m.
    pub nodes: Vec<f64>,
    /// Support positions, m.
    pub supports: Vec<f64>,
    /// Per support, the influence line of its upward reaction under a unit downward load:
    /// values and slopes at the nodes.
    pub reactions: Vec<(Vec<f64>, Vec<f64>)>,
    flexibility: Arc<GirderFlex>,
    /// The sections' lines as they are first asked for, per node: a crossing asks for every
    /// midspan's twice (recovery and static peaks), and every crossing of a kept model for
    /// the same again. Computed deterministically, so a kept section is the fresh one.
    sections: Arc<[OnceLock<Arc<SectionLines>>]>,
    /// The nodes' index, one for the girder: its reactions and every section's lines are
    /// evaluated at thousands of load positions.
    index: Arc<NodeIndex>,
    /// Static peaks of its sections under the vehicles that crossed it ([`GirderStatics::peaks`]).
    peaks: Arc<KeptPeaks>,
}

/// Static peaks kept with a girder's lines: a study crosses one bridge with one vehicle at every
/// speed, hog and road, and a crossing's static peaks (a scan of the lines at 4,000 positions
/// per span) do not depend on any of them.
struct KeptPeaks(std::sync::Mutex<Recent<(f64, f64)>>);

impl Default for KeptPeaks {
    fn default() -> Self {
        KeptPeaks(std::sync::Mutex::new(Recent::new(KEPT_PEAKS, KEPT_PEAKS)))
    }
}

/// Static peaks a girder keeps: its sections times the vehicles of a study, several times over.
const KEPT_PEAKS: usize = 256;

impl std::fmt::Debug for KeptPeaks {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("KeptPeaks")
    }
}

/// The influence lines of one section of a girder: moment and downward deflection at `x` per
/// unit downward load at `a`.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionLines {
    /// The section, m.
    pub x: f64,
    /// Node positions, m.
    pub nodes: Vec<f64>,
    /// `sum_{supports s < x} R_s(a) (x - x_s)`: values and slopes at the nodes; the moment is
    /// this minus `max(x - a, 0)`.
    moment: (Vec<f64>, Vec<f64>),
    /// `sum_{supports s < x} R_s(a)`, the first support always included: values and slopes
    /// at the nodes; the shear is this minus one for a load left of `x`.
    shear: (Vec<f64>, Vec<f64>),
    /// Downward deflection at `x`: values and slopes at the nodes.
    deflection: (Vec<f64>, Vec<f64>),
    /// The girder's index of the nodes (shared by its sections).
    index: Arc<NodeIndex>,
}

impl GirderStatics {
    /// The influence lines of the section at node `node` (deflections need a node: the
    /// deflected shape under a load there has its kink there).
    pub fn section(&self, node: usize) -> Arc<SectionLines> {
        self.sections[node]
            .get_or_init(|| Arc::new(self.new_section(node)))
            .clone()
    }

    /// The static peaks (moment, deflection) that `compute` gives for `key`, kept for the next
    /// call with the same key: `key` must hold the bits of every input of `compute` besides
    /// these lines (the section, the loads and their positions, the reach of the run), so that
    /// what is kept is what `compute` would give again. With keeping off
    /// ([`crate::bridge::recent::set_enabled`]) every call computes.
    pub(crate) fn peaks(&self, key: Vec<u64>, compute: impl FnOnce() -> (f64, f64)) -> (f64, f64) {
        if !enabled() {
            return compute();
        }
        let kept = || self.peaks.0.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(p) = kept().find(&key) {
            return *p;
        }
        // Computed outside the lock: two threads asking at once compute the same value.
        let p = compute();
        kept().keep(key, Arc::new(p), 1);
        p
    }

    /// Static peaks kept ([`GirderStatics::peaks`]).
    #[cfg(test)]
    pub(crate) fn kept_peaks(&self) -> usize {
        self.peaks.0.lock().unwrap_or_else(|p| p.into_inner()).len()
    }

    /// [`GirderStatics::section`], computed.
    fn new_section(&self, node: usize) -> SectionLines {
        let x = self.nodes[node];
        let nn = self.nodes.len();
        let (mut mv, mut ms) = (vec![0.0; nn], vec![0.0; nn]);
        let (mut vv, mut vs) = (vec![0.0; nn], vec![0.0; nn]);
        for (i, (xs, (w, s))) in self.supports.iter().zip(&self.reactions).enumerate() {
            if *xs < x {
                for n in 0..nn {
                    mv[n] += w[n] * (x - xs);
                    ms[n] += s[n] * (x - xs);
                }
            }
            // The shear just left of a support, but inside the girder at its first one.
            if *xs < x || i == 0 {
                for n in 0..nn {
                    vv[n] += w[n];
                    vs[n] += s[n];
                }
            }
        }
        let f = &self.flexibility;
        let nf = f.free.iter().flatten().count();
        let mut rhs = Mat::<f64>::zeros(nf, 1);
        if let Some(i) = f.free[2 * node] {
            // A unit downward load in the upward convention; the deflection is then minus u.
            rhs[(i, 0)] = -1.0;
        }
        let u = f.llt.solve(&rhs);
        let get = |d: usize| f.free[d].map_or(0.0, |i| -u[(i, 0)]);
        SectionLines {
            x,
            nodes: self.nodes.clone(),
            moment: (mv, ms),
            shear: (vv, vs),
            deflection: (
                (0..nn).map(|n| get(2 * n)).collect(),
                (0..nn).map(|n| get(2 * n + 1)).collect(),
            ),
            index: self.index.clone(),
        }
    }

    /// Upward reaction of support `s` under a unit downward load at `a`.
    pub fn reaction(&self, s: usize, a: f64) -> f64 {
        if !(0.0..=*self.nodes.last().unwrap()).contains(&a) {
            return 0.0;
        }
        let (w, sl) = &self.reactions[s];
        self.index.locate(a).eval(w, sl)
    }
}

impl SectionLines {
    /// The index of the nodes, the girder's.
    pub(crate) fn index(&self) -> &Arc<NodeIndex> {
        &self.index
    }

    /// The moment line without its `max(x - a, 0)` term at the nodes: values and slopes.
    pub(crate) fn moment_nodes(&self) -> (&[f64], &[f64]) {
        (&self.moment.0, &self.moment.1)
    }

    /// The deflection line at the nodes: values and slopes.
    pub(crate) fn deflection_nodes(&self) -> (&[f64], &[f64]) {
        (&self.deflection.0, &self.deflection.1)
    }

    /// Sagging moment at the section per unit downward load at `a` (zero off the girder).
    pub fn moment(&self, a: f64) -> f64 {
        if !(0.0..=*self.nodes.last().unwrap()).contains(&a) {
            return 0.0;
        }
        self.index.locate(a).eval(&self.moment.0, &self.moment.1) - (self.x - a).max(0.0)
    }

    /// Shear force at the section per unit downward load at `a` (`dM/dx`, positive when the
    /// part left of the section is pushed up; zero off the girder). As on a simple span, the
    /// jump under the load is on the left of the section: at a pier this is the shear just
    /// left of it, at the first support the one just right of it.
    pub fn shear(&self, a: f64) -> f64 {
        if !(0.0..=*self.nodes.last().unwrap()).contains(&a) {
            return 0.0;
        }
        let left = if a < self.x { 1.0 } else { 0.0 };
        self.index.locate(a).eval(&self.shear.0, &self.shear.1) - left
    }

    /// Downward deflection at the section per unit downward load at `a`.
    pub fn deflection(&self, a: f64) -> f64 {
        if !(0.0..=*self.nodes.last().unwrap()).contains(&a) {
            return 0.0;
        }
        self.index
            .locate(a)
            .eval(&self.deflection.0, &self.deflection.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bridge::span::{Damping, deflection_influence, moment_influence};
    use std::f64::consts::PI;

    fn span(l: f64) -> Span {
        Span {
            length_m: l,
            mass_per_length: 19929.0,
            flexural_rigidity: 6.6e10,
            modes: 10,
            damping: Damping::Ratio(0.0),
        }
    }

    #[test]
    fn one_span_gives_the_simple_span_closed_forms() {
        // A girder over one span is simply supported: omega_j = (j pi / L)^2 sqrt(EI / mu),
        // shapes sqrt(2 / (mu L)) sin(j pi x / L). Consistent-mass cubic elements overestimate
        // omega by (k h)^4 / 1440 to leading order (k = j pi / L, h the element): 2.6e-4 for
        // mode 10 of 40 elements (k h = pi / 4). Each mode must be above the exact value and
        // within 5 % of that leading term (the next term is of relative order (k h)^2 / 40).
        let g = Girder::new(&[span(28.0)], 40);
        let m = g.modes(10).unwrap();
        let c = (6.6e10f64 / 19929.0).sqrt();
        for j in 1..=10 {
            let exact = (j as f64 * PI / 28.0).powi(2) * c;
            let rel = m.omega[j - 1] / exact - 1.0;
            let lead = (j as f64 * PI / 40.0).powi(4) / 1440.0;
            assert!(
                rel > 0.0 && (rel / lead - 1.0).abs() < 0.05,
                "mode {j}: {rel:e} vs {lead:e}"
            );
        }
        let amp = (2.0 / (19929.0 * 28.0f64)).sqrt();
        let mut phi = vec![0.0; 10];
        m.shapes.shapes_into(9.3, &mut phi);
        for (j, p) in phi.iter().enumerate().take(3) {
            let exact = amp * ((j + 1) as f64 * PI * 9.3 / 28.0).sin();
            assert!(
                (p - exact).abs() < 1e-6 * amp,
                "mode {}: {p} {exact}",
                j + 1
            );
        }
        // Static lines: exact for the simple span whatever the mesh (here 4 elements).
        let st = Girder::new(&[span(28.0)], 4).statics().unwrap();
        let sec = st.section(2);
        for a in [0.0, 3.0, 10.0, 14.0, 20.3, 28.0] {
            let m = moment_influence(28.0, 14.0, a);
            let y = deflection_influence(28.0, 6.6e10, 14.0, a);
            assert!((sec.moment(a) - m).abs() < 1e-12 * 28.0, "a {a}");
            assert!(
                (sec.deflection(a) - y).abs() < 1e-12 * y.max(1e-12),
                "a {a}"
            );
        }
    }

    #[test]
    fn a_section_is_kept_and_is_the_one_computed_afresh() {
        // A section asked for again is the kept one (the same allocation), in a clone of the
        // statics too, and equal to the section of statics computed afresh (the computation
        // is deterministic).
        let g = Girder::new(&[span(28.0), span(35.0), span(28.0)], 8);
        let st = g.statics().unwrap();
        let first = st.section(12);
        assert!(Arc::ptr_eq(&first, &st.section(12)));
        assert!(Arc::ptr_eq(&first, &st.clone().section(12)));
        assert!(!Arc::ptr_eq(&first, &st.section(11)));
        assert_eq!(*first, *g.statics().unwrap().section(12));
    }
}
