//! What a thread computed for one crossing and the next crossing will ask for again, kept
//! within a bound: the modes of a continuous girder ([`crate::bridge::girder_cache`]) and the
//! roughness realizations of a road ([`crate::bridge::profile`]). A study crosses the same
//! bridge and the same road many times (every vehicle, speed and hog), and both are
//! deterministic functions of their inputs, so what is kept is bit for bit what would be
//! computed again.
//!
//! Kept most recent first, within a count and a weight (the oldest go first): girder models
//! per thread (no lock, freed with the thread: a sweep's pool ends with the sweep), roughness
//! for the whole process (its bound is on all of it).

use std::collections::VecDeque;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

static ENABLED: AtomicBool = AtomicBool::new(true);

/// Keep and reuse (`true`, the default) or compute everything afresh (`false`: what the
/// benchmarks and the tests compare against). Process-wide; results are the same either way.
pub fn set_enabled(on: bool) {
    ENABLED.store(on, Ordering::Relaxed);
}

/// Whether [`set_enabled`] left keeping on.
pub(crate) fn enabled() -> bool {
    ENABLED.load(Ordering::Relaxed)
}

/// Values by exact key (the bits of every input), most recent first, at most `max_entries`
/// of them with weights summing to at most `max_weight`.
pub(crate) struct Recent<V> {
    entries: VecDeque<(Vec<u64>, Arc<V>, usize)>,
    max_entries: usize,
    max_weight: usize,
}

impl<V> Recent<V> {
    /// Empty, with its bounds.
    pub(crate) const fn new(max_entries: usize, max_weight: usize) -> Recent<V> {
        Recent {
            entries: VecDeque::new(),
            max_entries,
            max_weight,
        }
    }

    /// The value kept under `key`, now the most recent.
    pub(crate) fn find(&mut self, key: &[u64]) -> Option<Arc<V>> {
        let i = self.entries.iter().position(|(k, _, _)| k == key)?;
        let e = self.entries.remove(i)?;
        let v = e.1.clone();
        self.entries.push_front(e);
        Some(v)
    }

    /// Keep `value` of `weight` under `key` as the most recent, dropping the oldest beyond the
    /// bounds (a value heavier than the bound alone is not kept).
    pub(crate) fn keep(&mut self, key: Vec<u64>, value: Arc<V>, weight: usize) {
        if weight > self.max_weight {
            return;
        }
        self.entries.push_front((key, value, weight));
        let mut total = 0;
        let mut n = 0;
        for e in &self.entries {
            if n == self.max_entries || total + e.2 > self.max_weight {
                break;
            }
            total += e.2;
            n += 1;
        }
        self.entries.truncate(n);
    }

    /// Values kept.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.entries.len()
    }

    /// Drop every value.
    pub(crate) fn clear(&mut self) {
        self.entries.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The most recent stay within both bounds; a find makes a value the most recent.
    #[test]
    fn the_oldest_go_first_within_count_and_weight() {
        let mut r: Recent<u32> = Recent::new(3, 10);
        for k in 0..3u64 {
            r.keep(vec![k], Arc::new(k as u32), 2);
        }
        assert_eq!(r.len(), 3);
        assert_eq!(r.find(&[0]).as_deref(), Some(&0));
        // Key 0 is now the most recent: a fourth pushes out key 1.
        r.keep(vec![3], Arc::new(3), 2);
        assert_eq!(r.len(), 3);
        assert!(r.find(&[1]).is_none());
        assert!(r.find(&[0]).is_some() && r.find(&[2]).is_some());
        // Weight 7 with the most recent: only two fit in 10.
        r.keep(vec![4], Arc::new(4), 7);
        assert_eq!(r.len(), 2);
        r.keep(vec![5], Arc::new(5), 11);
        assert!(r.find(&[5]).is_none());
        assert_eq!(r.len(), 2);
    }
}
