//! A modal block: the part `[start, start + length]` of the deck whose deflection is one set
//! of mass-normalized modes `y(x, t) = sum_j phi_j(x) eta_j(t)`, each an oscillator
//! `eta_j'' + 2 zeta_j omega_j eta_j' + omega_j^2 eta_j = -sum_i F_i phi_j(x_i)`.
//!
//! Every bridge model is a list of blocks, and the coupling and the stepper consume blocks,
//! not bridge types: a simply-supported span is one [`BlockShape::Sine`] block (closed-form
//! sines, whose phase the stepper rotates per step), a continuous girder or a modal file one
//! [`BlockShape::Sampled`] block over the whole deck (shapes at nodes, cubic Hermite
//! interpolation between them).
//!
//! A tyre's shape vector depends on its lateral position `y` (m from the deck's centre line,
//! positive to the left) where the block twists: a sine block with torsion appends its
//! torsional modes, whose shape at `(x, y)` is `y theta_n(x)`; a sampled block from a modal
//! file may give its shapes along several wheel tracks, interpolated linearly across them.

use std::f64::consts::PI;
use std::ops::Range;
use std::sync::Arc;

use crate::bridge::span::SpanModel;

/// How a block's mode shapes are evaluated along it.
#[derive(Clone, Debug)]
pub enum BlockShape {
    /// One simply-supported span: `phi_j(x) = A sin(j pi x / L)` (the span's own model, with
    /// its closed-form influence lines).
    Sine(SpanModel),
    /// Shapes sampled at nodes along the block.
    Sampled(Arc<SampledModes>),
}

/// Mass-normalized mode shapes sampled at the nodes of a deck, with their slopes and bending
/// moments. Between two nodes a shape is the cubic Hermite interpolant of the values and slopes
/// at its ends, which is exact for Euler-Bernoulli finite elements (their shape functions are
/// those cubics); the moment is interpolated linearly. With two or more `tracks` the shapes
/// and slopes are given along each wheel track and a point between two tracks takes the
/// linear interpolant of theirs (exact for a deck whose cross-section stays straight).
#[derive(Clone, Debug, PartialEq)]
pub struct SampledModes {
    /// Node positions from the start of the block, m, increasing, the first at 0.
    pub x: Vec<f64>,
    /// Number of modes.
    pub modes: usize,
    /// Lateral positions of the wheel tracks the shapes are given along, m from the deck's
    /// centre line (positive to the left), increasing; empty for one line of shapes that
    /// every lateral position shares.
    pub tracks: Vec<f64>,
    /// Shapes, node-major: `w[n * modes + j]` is mode `j` at node `n`, 1/sqrt(kg), upward;
    /// with tracks, track-major: `w[(t * nodes + n) * modes + j]` along track `t`.
    pub w: Vec<f64>,
    /// Slopes `d phi_j / dx`, same layout, 1/(m sqrt(kg)).
    pub slope: Vec<f64>,
    /// Bending moment per modal unit `EI phi_j''` (sagging positive), same layout.
    pub moment: Vec<f64>,
}

/// The element of a sampled deck under a point and its cubic Hermite weights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hermite {
    /// Left node of the element.
    pub node: usize,
    /// Weights of the left value, left slope, right value and right slope.
    pub h: [f64; 4],
    /// Linear weight of the right node (`xi`).
    pub xi: f64,
}

impl Hermite {
    /// Weights at `x` in the element `[x0, x1]`.
    pub fn at(node: usize, x0: f64, x1: f64, x: f64) -> Hermite {
        let len = x1 - x0;
        let xi = ((x - x0) / len).clamp(0.0, 1.0);
        let (x2, x3) = (xi * xi, xi * xi * xi);
        Hermite {
            node,
            h: [
                1.0 - 3.0 * x2 + 2.0 * x3,
                len * (xi - 2.0 * x2 + x3),
                3.0 * x2 - 2.0 * x3,
                len * (x3 - x2),
            ],
            xi,
        }
    }

    /// The interpolant of node values `v` and slopes `s` (one value per node).
    pub fn eval(&self, v: &[f64], s: &[f64]) -> f64 {
        let n = self.node;
        self.h[0] * v[n] + self.h[1] * s[n] + self.h[2] * v[n + 1] + self.h[3] * s[n + 1]
    }
}

impl SampledModes {
    /// Length of the sampled deck, m.
    pub fn length(&self) -> f64 {
        *self.x.last().unwrap_or(&0.0)
    }

    /// Hermite weights at `x` (clamped to the deck).
    pub fn hermite(&self, x: f64) -> Hermite {
        locate(&self.x, x)
    }

    /// Shapes of every mode at `x` into `out` (length = modes), on the deck's centre line.
    pub fn shapes_into(&self, x: f64, out: &mut [f64]) {
        if self.tracks.len() >= 2 {
            return self.shapes_at(x, 0.0, out);
        }
        let h = self.hermite(x);
        let m = self.modes;
        let (a, b) = (h.node * m, (h.node + 1) * m);
        for (j, o) in out.iter_mut().enumerate() {
            *o = h.h[0] * self.w[a + j]
                + h.h[1] * self.slope[a + j]
                + h.h[2] * self.w[b + j]
                + h.h[3] * self.slope[b + j];
        }
    }

    /// The tracks around lateral position `y` and the weight of the second: `(t, lambda)` with
    /// the shape `(1 - lambda) w_t + lambda w_{t+1}` (clamped to the outermost tracks); `None`
    /// without tracks.
    pub fn track_weights(&self, y: f64) -> Option<(usize, f64)> {
        let k = self.tracks.len();
        if k < 2 {
            return None;
        }
        let t = self
            .tracks
            .partition_point(|&p| p <= y)
            .saturating_sub(1)
            .min(k - 2);
        let (a, b) = (self.tracks[t], self.tracks[t + 1]);
        Some((t, ((y - a) / (b - a)).clamp(0.0, 1.0)))
    }

    /// Shapes of every mode at `(x, y)` into `out` (length = modes).
    pub fn shapes_at(&self, x: f64, y: f64, out: &mut [f64]) {
        let Some((t, lambda)) = self.track_weights(y) else {
            return self.shapes_into(x, out);
        };
        let h = self.hermite(x);
        let (m, nn) = (self.modes, self.x.len());
        let node = |t: usize, n: usize| (t * nn + n) * m;
        for (j, o) in out.iter_mut().enumerate() {
            let on = |t: usize| {
                let (a, b) = (node(t, h.node) + j, node(t, h.node + 1) + j);
                h.h[0] * self.w[a]
                    + h.h[1] * self.slope[a]
                    + h.h[2] * self.w[b]
                    + h.h[3] * self.slope[b]
            };
            *o = (1.0 - lambda) * on(t) + lambda * on(t + 1);
        }
    }

    /// Slopes of every mode at `(x, y)` into `out` (length = modes): the derivative of the
    /// cubic Hermite interpolant of [`SampledModes::shapes_at`], linear across tracks.
    pub fn slopes_at(&self, x: f64, y: f64, out: &mut [f64]) {
        let h = self.hermite(x);
        let len = self.x[h.node + 1] - self.x[h.node];
        let xi = h.xi;
        // d/dx of the four Hermite weights.
        let d = [
            6.0 * (xi * xi - xi) / len,
            1.0 - 4.0 * xi + 3.0 * xi * xi,
            6.0 * (xi - xi * xi) / len,
            3.0 * xi * xi - 2.0 * xi,
        ];
        let (m, nn) = (self.modes, self.x.len());
        let node = |t: usize, n: usize| (t * nn + n) * m;
        let on = |t: usize, j: usize| {
            let (a, b) = (node(t, h.node) + j, node(t, h.node + 1) + j);
            d[0] * self.w[a] + d[1] * self.slope[a] + d[2] * self.w[b] + d[3] * self.slope[b]
        };
        match self.track_weights(y) {
            Some((t, lambda)) => {
                for (j, o) in out.iter_mut().enumerate() {
                    *o = (1.0 - lambda) * on(t, j) + lambda * on(t + 1, j);
                }
            }
            None => {
                for (j, o) in out.iter_mut().enumerate() {
                    *o = on(0, j);
                }
            }
        }
    }

    /// Twist of every mode at `x`, rad per modal unit: the difference of the outermost tracks'
    /// shapes over their distance (the rotation of a straight cross-section); `None` without
    /// tracks.
    pub fn twist_into(&self, x: f64, out: &mut [f64]) -> Option<()> {
        let (&lo, &hi) = (self.tracks.first()?, self.tracks.last()?);
        if self.tracks.len() < 2 {
            return None;
        }
        let mut right = vec![0.0; self.modes];
        self.shapes_at(x, lo, &mut right);
        self.shapes_at(x, hi, out);
        for (o, r) in out.iter_mut().zip(&right) {
            *o = (*o - r) / (hi - lo);
        }
        Some(())
    }

    /// Moments per modal unit at `x` into `out`.
    pub fn moments_into(&self, x: f64, out: &mut [f64]) {
        let h = self.hermite(x);
        let m = self.modes;
        let (a, b) = (h.node * m, (h.node + 1) * m);
        for (j, o) in out.iter_mut().enumerate() {
            *o = (1.0 - h.xi) * self.moment[a + j] + h.xi * self.moment[b + j];
        }
    }

    /// Shears per modal unit at `x` into `out`: the slope of the moment's linear interpolation,
    /// constant over an element: the one left of `x` (at a node, the shear just left of it,
    /// as the sections take it), the first at the start.
    pub fn shears_into(&self, x: f64, out: &mut [f64]) {
        let k = self
            .x
            .partition_point(|&p| p < x)
            .clamp(1, self.x.len() - 1)
            - 1;
        let m = self.modes;
        let (a, b) = (k * m, (k + 1) * m);
        let len = self.x[k + 1] - self.x[k];
        for (j, o) in out.iter_mut().enumerate() {
            *o = (self.moment[b + j] - self.moment[a + j]) / len;
        }
    }
}

/// `out[j-1] = scale j cos(j theta)` for `j = 1..`, from `cos theta` by the Chebyshev
/// recurrence `cos((j+1) t) = 2 cos t cos(j t) - cos((j-1) t)`.
fn cosine_series(cos: f64, scale: f64, out: &mut [f64]) {
    let (mut prev, mut cur) = (1.0, cos);
    for (j, v) in out.iter_mut().enumerate() {
        *v = scale * (j + 1) as f64 * cur;
        let next = 2.0 * cos * cur - prev;
        prev = cur;
        cur = next;
    }
}

/// Hermite weights at `x` on the nodes `nodes` (increasing, at least two).
pub fn locate(nodes: &[f64], x: f64) -> Hermite {
    let last = nodes.len() - 2;
    let k = nodes
        .partition_point(|&p| p <= x)
        .saturating_sub(1)
        .min(last);
    Hermite::at(k, nodes[k], nodes[k + 1], x)
}

/// A mesh's nodes with an index for [`locate`] in a few comparisons instead of a binary
/// search: buckets as wide as the shortest element, each holding the element where it starts,
/// so a point's element is at most a few nodes on from its bucket's. It finds the element
/// [`locate`] finds (test), and so gives the same weights to the bit.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeIndex {
    nodes: Vec<f64>,
    /// Buckets per metre.
    inv_h: f64,
    /// Per bucket `b`, the element `locate` finds at `b / inv_h` (a lower bound of the element
    /// of every point beyond it).
    first: Vec<usize>,
}

impl NodeIndex {
    /// At most this many buckets per node (a mesh with one very short element has coarser
    /// buckets and walks further).
    const BUCKETS_PER_NODE: usize = 8;

    /// The index of `nodes` (increasing from 0, at least two).
    pub fn new(nodes: &[f64]) -> NodeIndex {
        let last = nodes[nodes.len() - 1];
        let shortest = nodes
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let buckets = ((last / shortest).ceil() as usize)
            .saturating_add(1)
            .min(Self::BUCKETS_PER_NODE * nodes.len())
            .max(1);
        let inv_h = buckets as f64 / last;
        let first = (0..=buckets)
            .map(|b| locate(nodes, b as f64 / inv_h).node)
            .collect();
        NodeIndex {
            nodes: nodes.to_vec(),
            inv_h,
            first,
        }
    }

    /// The nodes.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// [`locate`] on the nodes: the same element and weights.
    #[inline]
    pub fn locate(&self, x: f64) -> Hermite {
        let nodes = &self.nodes;
        if x.is_nan() || x < 0.0 {
            return locate(nodes, x);
        }
        // One bucket back from the point's: its start is below the point whatever the rounding
        // of the product.
        let b = ((x * self.inv_h) as usize)
            .saturating_sub(1)
            .min(self.first.len() - 1);
        let last = nodes.len() - 2;
        let mut k = self.first[b];
        while k < last && nodes[k + 1] <= x {
            k += 1;
        }
        Hermite::at(k, nodes[k], nodes[k + 1], x)
    }
}

/// One modal block of a bridge.
#[derive(Clone, Debug)]
pub struct ModalBlock {
    /// Global position of its start, m.
    pub start: f64,
    /// Its length, m.
    pub length: f64,
    /// Circular frequencies, rad/s, mode 1 first.
    pub omega: Vec<f64>,
    /// Damping ratios.
    pub zeta: Vec<f64>,
    /// The spans of the bridge it covers (indices).
    pub spans: Range<usize>,
    /// How its shapes are evaluated.
    pub shape: BlockShape,
}

impl ModalBlock {
    /// A simply-supported span starting at `start` as its own block.
    /// Its bending modes come first, then its torsional modes if it twists.
    pub fn sine(model: SpanModel, start: f64, span: usize) -> ModalBlock {
        let (mut omega, mut zeta) = (model.omega.clone(), model.zeta.clone());
        if let Some(t) = &model.torsion {
            omega.extend(&t.omega);
            zeta.extend(&t.zeta);
        }
        ModalBlock {
            start,
            length: model.length(),
            omega,
            zeta,
            spans: span..span + 1,
            shape: BlockShape::Sine(model),
        }
    }

    /// Number of modes.
    pub fn modes(&self) -> usize {
        self.omega.len()
    }

    /// Block length, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Natural frequency of mode `j` (1-based), Hz.
    pub fn frequency_hz(&self, j: usize) -> f64 {
        self.omega[j - 1] / (2.0 * PI)
    }

    /// The span model of a sine block.
    pub fn sine_model(&self) -> Option<&SpanModel> {
        match &self.shape {
            BlockShape::Sine(s) => Some(s),
            BlockShape::Sampled(_) => None,
        }
    }

    /// The modes of a sine block that are torsional (empty for any other block).
    pub fn torsion_modes(&self) -> Range<usize> {
        match &self.shape {
            BlockShape::Sine(s) => s.modes()..s.modes() + s.torsion_modes(),
            BlockShape::Sampled(_) => 0..0,
        }
    }

    /// The number of half-waves per span of its highest mode of each kind: the bending modes
    /// of a sine block (its torsional ones have as many), every mode of a sampled block.
    pub fn bending_modes(&self) -> usize {
        match &self.shape {
            BlockShape::Sine(s) => s.modes(),
            BlockShape::Sampled(_) => self.modes(),
        }
    }

    /// Highest natural frequency of the block, Hz.
    pub fn max_frequency_hz(&self) -> f64 {
        self.omega.iter().fold(0.0, |m: f64, &w| m.max(w)) / (2.0 * PI)
    }

    /// Whether a tyre's shape vector depends on its lateral position (a sine block with
    /// torsion, a sampled block with tracks).
    pub fn twists(&self) -> bool {
        match &self.shape {
            BlockShape::Sine(s) => s.torsion.is_some(),
            BlockShape::Sampled(s) => s.tracks.len() >= 2,
        }
    }

    /// Shapes at local position `x` (m from the block's start) on the deck's centre line into
    /// `out`; zero off the block.
    pub fn shapes_into(&self, x: f64, out: &mut [f64]) {
        self.shapes_at(x, 0.0, out)
    }

    /// Shapes at local position `x` and lateral position `y` (m from the deck's centre line,
    /// positive to the left) into `out`: the deck's upward displacement there per modal unit
    /// of each mode; zero off the block.
    pub fn shapes_at(&self, x: f64, y: f64, out: &mut [f64]) {
        match &self.shape {
            BlockShape::Sine(s) => {
                let (bend, twist) = out.split_at_mut(s.modes());
                s.shapes_into(x, bend);
                if !twist.is_empty() {
                    s.twist_shapes_into(x, twist);
                    twist.iter_mut().for_each(|v| *v *= y);
                }
            }
            BlockShape::Sampled(s) => {
                if (0.0..=self.length).contains(&x) {
                    s.shapes_at(x, y, out)
                } else {
                    out.fill(0.0)
                }
            }
        }
    }

    /// Slopes `d phi_j / dx` at local position `x` and lateral position `y` into `out`, 1/(m
    /// sqrt(kg)): the closed form `A (j pi / L) cos(j pi x / L)` on a sine block (times `y`
    /// for its torsional rows), the slope of the cubic Hermite interpolant on a sampled one;
    /// zero off the block. The tyre damper sees the deck's slope times the tyre's speed.
    pub fn slopes_at(&self, x: f64, y: f64, out: &mut [f64]) {
        if !(0.0..=self.length).contains(&x) {
            out.fill(0.0);
            return;
        }
        match &self.shape {
            BlockShape::Sine(s) => {
                let (bend, twist) = out.split_at_mut(s.modes());
                let k = PI / self.length;
                let c = (k * x).cos();
                cosine_series(c, k * s.amplitude, bend);
                if let Some(t) = &s.torsion {
                    cosine_series(c, k * t.amplitude * y, twist);
                }
            }
            BlockShape::Sampled(s) => s.slopes_at(x, y, out),
        }
    }

    /// Twist per modal unit of each mode at local `x`, rad (left side up positive): zero for
    /// bending modes and `theta_n(x)` for torsional ones of a sine block, the rotation between
    /// the outermost tracks of a sampled block with tracks; `None` where the block does not
    /// twist.
    pub fn twist_factors(&self, x: f64) -> Option<Vec<f64>> {
        let mut v = vec![0.0; self.modes()];
        match &self.shape {
            BlockShape::Sine(s) => {
                s.torsion.as_ref()?;
                s.twist_shapes_into(x, &mut v[s.modes()..]);
            }
            BlockShape::Sampled(s) => {
                if !(0.0..=self.length).contains(&x) {
                    return Some(v);
                }
                s.twist_into(x, &mut v)?;
            }
        }
        Some(v)
    }

    /// Shapes at local `x`, allocated.
    pub fn shapes(&self, x: f64) -> Vec<f64> {
        let mut v = vec![0.0; self.modes()];
        self.shapes_into(x, &mut v);
        v
    }

    /// Modal bending moments `EI phi_j''(x)` at local `x` (sagging positive), N m per modal
    /// unit (zero for torsional modes, which bend nothing).
    pub fn moment_factors(&self, x: f64) -> Vec<f64> {
        match &self.shape {
            BlockShape::Sine(s) => {
                let mut v = s.moment_factors(x);
                v.resize(self.modes(), 0.0);
                v
            }
            BlockShape::Sampled(s) => {
                let mut v = vec![0.0; self.modes()];
                if (0.0..=self.length).contains(&x) {
                    s.moments_into(x, &mut v);
                }
                v
            }
        }
    }

    /// Modal shear factors `dM_j/dx` at local `x`, N per modal unit: exact for a simple span,
    /// the slope of the interpolated moments (constant per element) for sampled shapes; zero
    /// for torsional modes, as the moments.
    pub fn shear_factors(&self, x: f64) -> Vec<f64> {
        match &self.shape {
            BlockShape::Sine(s) => {
                let mut v = s.shear_factors(x);
                v.resize(self.modes(), 0.0);
                v
            }
            BlockShape::Sampled(s) => {
                let mut v = vec![0.0; self.modes()];
                if (0.0..=self.length).contains(&x) {
                    s.shears_into(x, &mut v);
                }
                v
            }
        }
    }

    /// Deflection at local `x` (m, upward) from modal displacements.
    pub fn deflection(&self, eta: &[f64], x: f64) -> f64 {
        crate::bridge::span::dot(&self.shapes(x), eta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampled_shears_are_the_slope_of_the_moment_left_of_a_node() {
        // One mode whose moment is 0, 2, 8 at nodes 0, 1, 3: slopes 2 on the first element
        // and 3 on the second; at the node between them the left one.
        let modes = SampledModes {
            x: vec![0.0, 1.0, 3.0],
            modes: 1,
            tracks: Vec::new(),
            w: vec![0.0; 3],
            slope: vec![0.0; 3],
            moment: vec![0.0, 2.0, 8.0],
        };
        let mut v = [0.0];
        for (x, want) in [(0.0, 2.0), (0.5, 2.0), (1.0, 2.0), (1.5, 3.0), (3.0, 3.0)] {
            modes.shears_into(x, &mut v);
            assert_eq!(v[0], want, "x {x}");
        }
    }

    #[test]
    fn the_node_index_finds_the_element_the_binary_search_finds() {
        // Uniform, graded (a one-span girder's 16 elements next to a 40 m span's 40) and
        // irregular meshes, one with a very short element (coarser buckets), one with a
        // repeated node (no shortest element), at random points,
        // at every node and a hair either side, off both ends, and at NaN: the same element
        // and the same weights to the bit.
        let graded: Vec<f64> = (0..=16)
            .map(|i| i as f64 * 15.0 / 16.0)
            .chain((1..=40).map(|i| 15.0 + i as f64))
            .collect();
        let mut rng = 0x2545_f491_4f6c_dd1du64;
        let mut uniform01 = move || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut irregular = vec![0.0];
        for _ in 0..200 {
            irregular.push(irregular.last().unwrap() + 0.05 + uniform01());
        }
        let tiny = vec![0.0, 1e-6, 1.0, 2.0, 30.0];
        let repeated = vec![0.0, 1.0, 1.0, 2.5];
        let uniform: Vec<f64> = (0..=600).map(|i| i as f64 * 0.7).collect();
        for nodes in [uniform, graded, irregular, tiny, repeated] {
            let index = NodeIndex::new(&nodes);
            let last = *nodes.last().unwrap();
            let mut points: Vec<f64> = (0..5000).map(|_| uniform01() * last).collect();
            for &n in &nodes {
                points.extend([n, n.next_up(), n.next_down()]);
            }
            points.extend([
                -1.0,
                -0.0,
                last * 2.0,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NAN,
            ]);
            for x in points {
                let (want, got) = (locate(&nodes, x), index.locate(x));
                assert_eq!(want.node, got.node, "x {x}");
                assert_eq!(want.h.map(f64::to_bits), got.h.map(f64::to_bits), "x {x}");
                assert_eq!(want.xi.to_bits(), got.xi.to_bits(), "x {x}");
            }
        }
    }

    #[test]
    fn hermite_interpolation_reproduces_cubics() {
        // Any cubic is its own Hermite interpolant: the weights must reproduce it to round-off.
        let f = |x: f64| 2.0 - x + 0.5 * x * x - 0.1 * x * x * x;
        let df = |x: f64| -1.0 + x - 0.3 * x * x;
        let nodes = [0.0, 1.5, 4.0];
        let v: Vec<f64> = nodes.iter().map(|&x| f(x)).collect();
        let s: Vec<f64> = nodes.iter().map(|&x| df(x)).collect();
        for x in [0.0, 0.3, 1.5, 2.2, 3.9, 4.0] {
            let h = locate(&nodes, x);
            assert!((h.eval(&v, &s) - f(x)).abs() < 1e-13, "x {x}");
        }
    }
}
