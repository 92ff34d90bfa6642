//! A viaduct: N discontinuous simply-supported spans end to end, each with its own modes, plus
//! rigid approach and departure lengths.
//!
//! Global coordinate `x` (m) runs along the road with `x = 0` at the first support of span 1;
//! the approach is `-approach_m <= x < 0`, span `k` covers `[start_k, start_k + L_k]`, and the
//! departure follows the last span. A tyre loads the span it stands on and no other.

use kane_core::digits::Sig;

use crate::bridge::span::{Span, SpanError, SpanModel};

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
}

/// The evaluated viaduct.
#[derive(Clone, Debug)]
pub struct Viaduct {
    /// Span models, in driving order.
    pub span_models: Vec<SpanModel>,
    /// Global position of the left support of each span, m.
    pub starts: Vec<f64>,
    /// Rigid approach before span 1, m.
    pub approach_m: f64,
    /// Rigid departure after the last span, m.
    pub departure_m: f64,
}

impl Viaduct {
    /// Build from span descriptions.
    pub fn new(spans: &[Span], approach_m: f64, departure_m: f64) -> Result<Viaduct, ViaductError> {
        if spans.is_empty() {
            return Err(ViaductError::NoSpans);
        }
        for (field, value) in [("approach_m", approach_m), ("departure_m", departure_m)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ViaductError::Length { field, value });
            }
        }
        let mut models = Vec::with_capacity(spans.len());
        let mut starts = Vec::with_capacity(spans.len());
        let mut x = 0.0;
        for (i, s) in spans.iter().enumerate() {
            models.push(s.model().map_err(|source| ViaductError::Span {
                index: i + 1,
                source,
            })?);
            starts.push(x);
            x += s.length_m;
        }
        Ok(Viaduct {
            span_models: models,
            starts,
            approach_m,
            departure_m,
        })
    }

    /// `n` equal spans.
    pub fn uniform(
        span: &Span,
        n: usize,
        approach_m: f64,
        departure_m: f64,
    ) -> Result<Viaduct, ViaductError> {
        Viaduct::new(&vec![span.clone(); n], approach_m, departure_m)
    }

    /// Number of spans.
    pub fn len(&self) -> usize {
        self.span_models.len()
    }

    /// Always false (a viaduct has at least one span); present for API symmetry with `len`.
    pub fn is_empty(&self) -> bool {
        self.span_models.is_empty()
    }

    /// Total bridge length (sum of the spans), m.
    pub fn bridge_length(&self) -> f64 {
        self.starts.last().unwrap() + self.span_models.last().unwrap().length()
    }

    /// The span under global position `x` and the local position in it, or `None` on the
    /// approach or departure. A point exactly on a joint belongs to the earlier span (the mode
    /// shapes vanish there, so the choice does not matter).
    pub fn locate(&self, x: f64) -> Option<(usize, f64)> {
        if x < 0.0 || x > self.bridge_length() {
            return None;
        }
        // Spans are few; a linear scan from the end is fast and branch-predictable.
        let k = self.starts.partition_point(|&s| s < x).saturating_sub(1);
        let local = x - self.starts[k];
        if local <= self.span_models[k].length() {
            Some((k, local))
        } else {
            Some((k + 1, x - self.starts[k + 1]))
        }
    }

    /// Total number of modal coordinates over all spans.
    pub fn total_modes(&self) -> usize {
        self.span_models.iter().map(SpanModel::modes).sum()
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
        assert!(matches!(
            Viaduct::new(&[], 0.0, 0.0),
            Err(ViaductError::NoSpans)
        ));
    }
}
