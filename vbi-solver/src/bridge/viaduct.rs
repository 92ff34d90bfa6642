//! A viaduct: spans end to end between supports, their dynamics as modal blocks, their
//! statics as influence lines, plus rigid approach and departure lengths.
//!
//! Global coordinate `x` (m) runs along the road with `x = 0` at the first support of span 1;
//! the approach is `-approach_m <= x < 0`, span `k` covers `[supports[k], supports[k + 1]]`,
//! and the departure follows the last span. The bridge model decides the blocks:
//!
//! - [`Viaduct::new`]: discontinuous simply-supported spans, one sine block per span; a tyre
//!   loads the span it stands on and no other (the paper's viaduct).
//! - [`Viaduct::continuous`]: one girder continuous over every support, one sampled block
//!   over the whole deck from its finite-element modes ([`crate::bridge::girder`]).
//! - [`Viaduct::modal`]: one sampled block of modes given from outside (a modal file).

use std::sync::Arc;

use kane_core::digits::Sig;

use crate::bridge::block::{BlockShape, ModalBlock, SampledModes};
use crate::bridge::deck::DeckGirders;
use crate::bridge::girder::{GirderError, GirderStatics};
use crate::bridge::girder_cache::girder_model;
use crate::bridge::span::{Span, SpanError, Torsion};

/// Why a viaduct description is unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ViaductError {
    /// No spans.
    #[error("viaduct field `spans` must hold at least one span")]
    NoSpans,
    /// A span is invalid.
    #[error("span {index}: {source}")]
    Span {
        /// Span index, 1-based.
        index: usize,
        /// What is wrong.
        source: SpanError,
    },
    /// Negative or non-finite approach or departure.
    #[error(
        "viaduct field `{field}` must be zero or positive and finite, got {}",
        Sig(*.value)
    )]
    Length {
        /// Field name.
        field: &'static str,
        /// Value given.
        value: f64,
    },
    /// The continuous girder's modes cannot be computed.
    #[error(transparent)]
    Girder(#[from] GirderError),
    /// Torsion asked of a bridge model that has no closed-form torsion.
    #[error(
        "torsion (`torsional_rigidity_nm2`, `polar_inertia_kg_m`) is for simply-supported spans \
         (`bridge: Simple`); a modal file gives a deck's twist by its wheel tracks \
         (docs/modal-files.md)"
    )]
    Torsion,
    /// Modes from outside that do not fit the spans.
    #[error("modal block: {0}")]
    Modal(String),
}

/// How the static influence lines of a viaduct are had.
#[derive(Clone, Debug)]
pub enum Statics {
    /// Closed forms of each simply-supported span.
    SimpleSpans,
    /// The exact lines of a continuous girder.
    Girder(Arc<GirderStatics>),
    /// The static limit of the modal series of the block's own modes (a modal file carries no
    /// stiffness to solve, so this is all it defines; it converges with the modes it holds).
    ModalSeries,
}

/// The evaluated viaduct.
#[derive(Clone, Debug)]
pub struct Viaduct {
    /// The span descriptions, in driving order.
    pub spans: Vec<Span>,
    /// Global positions of the supports, m (one more than the spans).
    pub supports: Vec<f64>,
    /// The modal blocks, in driving order.
    pub blocks: Vec<ModalBlock>,
    /// The static influence lines.
    pub statics: Statics,
    /// Rigid approach before span 1, m.
    pub approach_m: f64,
    /// Rigid departure after the last span, m.
    pub departure_m: f64,
    /// The deck's main girders, for the edge-girder moments (`None`: not reported).
    pub deck_girders: Option<DeckGirders>,
}

/// Elements per span of a continuous girder with `modes` modes per span: four per half-wave
/// of the highest mode (at least 16, always even so that midspan is a node). A mode with `j`
/// half-waves per span of `n` elements is then high by `(j pi / n)^4 / 1440` of its frequency
/// (2.6e-4 for the highest, 2.6e-8 for the first of 10 modes per span; tests
/// `girder::tests` and `continuous`), far below what a deck's mass and stiffness are known to;
/// the static influence lines are exact whatever the count.
pub fn elements_per_span(modes: usize) -> usize {
    let n = (4 * modes).max(16);
    n + n % 2
}

fn check(spans: &[Span], approach_m: f64, departure_m: f64) -> Result<Vec<f64>, ViaductError> {
    if spans.is_empty() {
        return Err(ViaductError::NoSpans);
    }
    for (field, value) in [("approach_m", approach_m), ("departure_m", departure_m)] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(ViaductError::Length { field, value });
        }
    }
    let mut supports = Vec::with_capacity(spans.len() + 1);
    let mut x = 0.0;
    for (i, s) in spans.iter().enumerate() {
        s.model().map_err(|source| ViaductError::Span {
            index: i + 1,
            source,
        })?;
        supports.push(x);
        x += s.length_m;
    }
    supports.push(x);
    Ok(supports)
}

impl Viaduct {
    /// Discontinuous simply-supported spans, each its own sine block.
    pub fn new(spans: &[Span], approach_m: f64, departure_m: f64) -> Result<Viaduct, ViaductError> {
        let supports = check(spans, approach_m, departure_m)?;
        let blocks = spans
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let model = s.model().expect("checked");
                ModalBlock::sine(model, supports[k], k)
            })
            .collect();
        Ok(Viaduct {
            spans: spans.to_vec(),
            supports,
            blocks,
            statics: Statics::SimpleSpans,
            approach_m,
            departure_m,
            deck_girders: None,
        })
    }

    /// `n` equal simply-supported spans.
    pub fn uniform(
        span: &Span,
        n: usize,
        approach_m: f64,
        departure_m: f64,
    ) -> Result<Viaduct, ViaductError> {
        Viaduct::new(&vec![span.clone(); n], approach_m, departure_m)
    }

    /// One girder continuous over the supports of `spans`, pinned at each, meshed with
    /// `elements` elements per span, keeping the sum of the spans' `modes`. The damping ratio
    /// of a mode is the average of the spans' ratios (at that mode's index and frequency)
    /// weighted by the mode's strain energy in each span (the modal strain energy method), so
    /// equal spans keep their ratio.
    pub fn continuous(
        spans: &[Span],
        elements: usize,
        approach_m: f64,
        departure_m: f64,
    ) -> Result<Viaduct, ViaductError> {
        let supports = check(spans, approach_m, departure_m)?;
        let count: usize = spans.iter().map(|s| s.modes).sum();
        // Built once per girder and thread: a study crosses each bridge many times.
        let model = girder_model(spans, elements, count)?;
        let modes = &model.modes;
        let zeta = modes
            .omega
            .iter()
            .zip(&modes.energy)
            .enumerate()
            .map(|(j, (&w, e))| {
                let z: f64 = spans
                    .iter()
                    .zip(e)
                    .map(|(s, share)| share * s.damping.ratio(j + 1, w))
                    .sum();
                z.clamp(0.0, 0.999_999)
            })
            .collect();
        let length = *supports.last().unwrap();
        Ok(Viaduct {
            spans: spans.to_vec(),
            blocks: vec![ModalBlock {
                start: 0.0,
                length,
                omega: modes.omega.clone(),
                zeta,
                spans: 0..spans.len(),
                shape: BlockShape::Sampled(modes.shapes.clone()),
            }],
            supports,
            statics: Statics::Girder(model.statics.clone()),
            approach_m,
            departure_m,
            deck_girders: None,
        })
    }

    /// One block of modes given from outside over the whole deck of `spans` (their lengths
    /// place the supports; the rest of their description is not used).
    pub fn modal(
        spans: &[Span],
        shapes: SampledModes,
        omega: Vec<f64>,
        zeta: Vec<f64>,
        approach_m: f64,
        departure_m: f64,
    ) -> Result<Viaduct, ViaductError> {
        let supports = check(spans, approach_m, departure_m)?;
        let length = *supports.last().unwrap();
        // The first and last sample positions, unrounded: a first x of -1 or 0.5, or a last of
        // 39.999 on 40 m, must read as what it is.
        let (first, last) = (
            shapes.x.first().copied().unwrap_or(f64::NAN),
            shapes.x.last().copied().unwrap_or(f64::NAN),
        );
        if first != 0.0 || (last - length).abs() > 1e-6 * length {
            return Err(ViaductError::Modal(format!(
                "the shapes are sampled over {first}..{last} m (the first and last `x_m`), but \
                 the spans cover 0..{length} m: the samples must start at the first support, \
                 0, and end at the last"
            )));
        }
        if omega.len() != shapes.modes || zeta.len() != shapes.modes {
            return Err(ViaductError::Modal(
                "one frequency and one damping ratio per mode".into(),
            ));
        }
        Ok(Viaduct {
            spans: spans.to_vec(),
            blocks: vec![ModalBlock {
                start: 0.0,
                length,
                omega,
                zeta,
                spans: 0..spans.len(),
                shape: BlockShape::Sampled(Arc::new(shapes)),
            }],
            supports,
            statics: Statics::ModalSeries,
            approach_m,
            departure_m,
            deck_girders: None,
        })
    }

    /// This viaduct with every simply-supported span twisting too ([`Torsion`]): its torsional
    /// modes join each span's block. Refused for a continuous girder or a modal file, whose
    /// twist is not a span's closed form (a modal file gives it by its wheel tracks).
    pub fn with_torsion(mut self, torsion: Torsion) -> Result<Viaduct, ViaductError> {
        if !self.is_simple() {
            return Err(ViaductError::Torsion);
        }
        for (k, b) in self.blocks.iter_mut().enumerate() {
            let start = b.start;
            let model = b
                .sine_model()
                .expect("simple spans are sine blocks")
                .clone();
            let model = model
                .with_torsion(torsion)
                .map_err(|source| ViaductError::Span {
                    index: k + 1,
                    source,
                })?;
            *b = ModalBlock::sine(model, start, k);
        }
        Ok(self)
    }

    /// The torsional properties of its spans, if they twist.
    pub fn torsion(&self) -> Option<Torsion> {
        self.blocks
            .iter()
            .find_map(|b| b.sine_model()?.torsion.as_ref().map(|t| t.torsion))
    }

    /// Number of spans.
    pub fn len(&self) -> usize {
        self.spans.len()
    }

    /// Always false (a viaduct has at least one span); present for API symmetry with `len`.
    pub fn is_empty(&self) -> bool {
        self.spans.is_empty()
    }

    /// Whether every span is its own simply-supported block (the paper's viaduct).
    pub fn is_simple(&self) -> bool {
        matches!(self.statics, Statics::SimpleSpans)
    }

    /// Total bridge length (sum of the spans), m.
    pub fn bridge_length(&self) -> f64 {
        *self.supports.last().unwrap()
    }

    /// Length of span `k`, m.
    pub fn span_length(&self, k: usize) -> f64 {
        self.spans[k].length_m
    }

    /// Shortest span, m.
    pub fn shortest_span(&self) -> f64 {
        self.spans
            .iter()
            .map(|s| s.length_m)
            .fold(f64::INFINITY, f64::min)
    }

    /// The block under global position `x` and the local position in it, or `None` on the
    /// approach or departure. A point exactly on a joint belongs to the earlier block (the mode
    /// shapes of simple spans vanish there, so the choice does not matter).
    pub fn locate(&self, x: f64) -> Option<(usize, f64)> {
        if x < 0.0 || x > self.bridge_length() {
            return None;
        }
        let k = self
            .blocks
            .partition_point(|b| b.start < x)
            .saturating_sub(1);
        let local = x - self.blocks[k].start;
        if local <= self.blocks[k].length() {
            Some((k, local))
        } else {
            Some((k + 1, x - self.blocks[k + 1].start))
        }
    }

    /// The span under global position `x` (a support belongs to the earlier span).
    pub fn span_at(&self, x: f64) -> Option<usize> {
        if x < 0.0 || x > self.bridge_length() {
            return None;
        }
        let n = self.spans.len();
        Some(self.supports[1..n].partition_point(|&s| s < x).min(n - 1))
    }

    /// The block that carries span `k`.
    pub fn block_of_span(&self, k: usize) -> usize {
        self.blocks
            .iter()
            .position(|b| b.spans.contains(&k))
            .expect("every span is in a block")
    }

    /// Total number of modal coordinates over all blocks.
    pub fn total_modes(&self) -> usize {
        self.blocks.iter().map(ModalBlock::modes).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bridge::span::Damping;

    #[test]
    fn locate_finds_spans_and_joints() {
        let s = |l| Span {
            length_m: l,
            mass_per_length: 1.0e4,
            flexural_rigidity: 1.0e10,
            modes: 3,
            damping: Damping::Ratio(0.0),
        };
        let v = Viaduct::new(&[s(10.0), s(20.0)], 5.0, 0.0).unwrap();
        assert_eq!(v.locate(-1.0), None);
        assert_eq!(v.locate(0.0), Some((0, 0.0)));
        assert_eq!(v.locate(10.0), Some((0, 10.0)));
        assert_eq!(v.locate(10.5), Some((1, 0.5)));
        assert_eq!(v.locate(30.0), Some((1, 20.0)));
        assert_eq!(v.locate(30.1), None);
        for (x, k) in [(0.0, 0), (10.0, 0), (10.5, 1), (30.0, 1)] {
            assert_eq!(v.span_at(x), Some(k));
        }
        assert!(matches!(
            Viaduct::new(&[], 0.0, 0.0),
            Err(ViaductError::NoSpans)
        ));
        let c = Viaduct::continuous(&[s(10.0), s(20.0)], 8, 5.0, 0.0).unwrap();
        assert_eq!(c.blocks.len(), 1);
        assert_eq!(c.locate(10.5), Some((0, 10.5)));
        assert_eq!(c.span_at(10.5), Some(1));
        assert_eq!(c.total_modes(), 6);
    }
}
