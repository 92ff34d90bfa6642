//! The modal models of continuous girders, kept for the next crossing of the same girder.
//!
//! A continuous girder's modes come from a dense finite-element eigenproblem whose cost grows
//! with the cube of its unknowns (some 0.4 s for 15 spans of 10 modes), and a study crosses
//! each bridge of a stock many times (every vehicle, speed, hog and roughness realization). The
//! model depends only on the spans' lengths, masses and rigidities, the mesh and the number of
//! modes, and its computation is deterministic (faer runs sequentially here), so a model built
//! once is bit for bit the one any later crossing would build: [`girder_model`] keeps it.
//!
//! Bounded by construction ([`crate::bridge::recent`]; [`crate::bridge::recent::set_enabled`]
//! turns keeping off): each thread keeps the models of the last [`PER_THREAD`] girders it
//! used, so memory is at most that many models per thread (a 15-span girder of 10 modes per span
//! is some 14 MB, mostly the factored stiffness of its static lines), freed with the thread (a
//! sweep's pool ends with the sweep). A study's grid has the bridge of a stock outermost
//! (`crate::study`), and a worker takes consecutive crossings of the grid, so each bridge's model
//! is built about once per worker that reaches it, and a stock of any size never holds more
//! than those few models at once.

use std::cell::RefCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::bridge::girder::{Girder, GirderError, GirderModes, GirderStatics};
use crate::bridge::recent::{Recent, enabled};
use crate::bridge::span::Span;

/// Girder models each thread keeps: one for the bridge it is on, one more for a crossing of
/// another bridge taken in between (a worker that steals work from another).
pub const PER_THREAD: usize = 2;

/// A continuous girder's modes and exact static influence lines.
#[derive(Debug)]
pub struct GirderModel {
    /// Frequencies, shapes at the nodes, strain-energy shares per span.
    pub modes: GirderModes,
    /// The exact static influence lines.
    pub statics: Arc<GirderStatics>,
}

/// What decides a girder model, bit for bit: the mesh, the number of modes, and each span's
/// length, mass per length and flexural rigidity (damping does not enter the modes).
fn key(spans: &[Span], elements: usize, count: usize) -> Vec<u64> {
    let mut k = Vec::with_capacity(2 + 3 * spans.len());
    k.push(elements as u64);
    k.push(count as u64);
    for s in spans {
        k.extend([
            s.length_m.to_bits(),
            s.mass_per_length.to_bits(),
            s.flexural_rigidity.to_bits(),
        ]);
    }
    k
}

thread_local! {
    /// The models this thread used last, the most recent first.
    static RECENT: RefCell<Recent<GirderModel>> =
        const { RefCell::new(Recent::new(PER_THREAD, usize::MAX)) };
}

static BUILT: AtomicU64 = AtomicU64::new(0);
static REUSED: AtomicU64 = AtomicU64::new(0);

/// The model of the girder over `spans` meshed with `elements` elements per span, with its
/// lowest `count` modes: this thread's kept one if it has it, else built (and kept).
pub fn girder_model(
    spans: &[Span],
    elements: usize,
    count: usize,
) -> Result<Arc<GirderModel>, GirderError> {
    let enabled = enabled();
    let k = key(spans, elements, count);
    if enabled && let Some(m) = RECENT.with_borrow_mut(|r| r.find(&k)) {
        REUSED.fetch_add(1, Ordering::Relaxed);
        return Ok(m);
    }
    let girder = Girder::new(spans, elements);
    let modes = girder.modes(count)?;
    let statics = Arc::new(girder.statics()?);
    let m = Arc::new(GirderModel { modes, statics });
    BUILT.fetch_add(1, Ordering::Relaxed);
    if enabled {
        RECENT.with_borrow_mut(|r| r.keep(k, m.clone(), 1));
    }
    Ok(m)
}

/// Drop the models the calling thread keeps (its next girder is built afresh).
pub fn clear_thread() {
    RECENT.with_borrow_mut(Recent::clear);
}

/// Girder models built and reused since the process started, over all threads:
/// `(built, reused)`.
pub fn counts() -> (u64, u64) {
    (
        BUILT.load(Ordering::Relaxed),
        REUSED.load(Ordering::Relaxed),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bridge::span::Damping;

    fn spans(l: &[f64]) -> Vec<Span> {
        l.iter()
            .map(|&l| Span {
                length_m: l,
                mass_per_length: 19929.0,
                flexural_rigidity: 6.6e10,
                modes: 2,
                damping: Damping::Ratio(0.02),
            })
            .collect()
    }

    /// A kept model is the very one built for the same girder; another girder, mesh or mode
    /// count is built afresh and equals a fresh build bit for bit; at most [`PER_THREAD`] are
    /// kept. (Seen on this thread's cache only, as the same `Arc`, so other tests running
    /// beside it do not disturb it.)
    #[test]
    fn the_same_girder_is_built_once_per_thread() {
        let a = spans(&[20.0, 25.0]);
        let first = girder_model(&a, 16, 4).unwrap();
        let again = girder_model(&a, 16, 4).unwrap();
        assert!(Arc::ptr_eq(&first, &again));
        let mut b = a.clone();
        b[1].flexural_rigidity *= 1.0 + f64::EPSILON;
        let other = girder_model(&b, 16, 4).unwrap();
        assert!(!Arc::ptr_eq(&first, &other));
        assert_ne!(first.modes.omega, other.modes.omega);
        let fresh = Girder::new(&a, 16).modes(4).unwrap();
        assert_eq!(first.modes.omega, fresh.omega);
        assert_eq!(first.modes.shapes.w, fresh.shapes.w);
        assert_eq!(first.modes.energy, fresh.energy);
        // A third girder pushes the oldest out.
        girder_model(&a, 16, 2).unwrap();
        let after = girder_model(&a, 16, 4).unwrap();
        assert!(!Arc::ptr_eq(&first, &after));
        assert_eq!(first.modes.omega, after.modes.omega);
        assert!(RECENT.with_borrow(Recent::len) <= PER_THREAD);
    }
}
