//! Progress of a sweep on stderr: an indicatif bar on a terminal, a plain line every 10 %
//! otherwise (so a log file of a batch job shows how far it got). The solver library reports
//! progress through [`vbi_solver::study::sweep::Progress`] and prints nothing itself.

use std::io::{IsTerminal, Write};
use std::time::Instant;

use vbi_solver::study::sweep::Progress;

/// The display of `vbi sweep` and `vbi reproduce`; shows nothing when `enabled` is false.
pub struct SweepProgress {
    enabled: bool,
    bar: Option<indicatif::ProgressBar>,
    plain: Option<(u64, u64, Instant)>,
}

impl SweepProgress {
    /// A display that shows progress if `enabled`.
    pub fn new(enabled: bool) -> SweepProgress {
        SweepProgress {
            enabled,
            bar: None,
            plain: None,
        }
    }
}

impl Progress for SweepProgress {
    fn start(&mut self, total: u64) {
        if !self.enabled || total == 0 {
            return;
        }
        if std::io::stderr().is_terminal() {
            let b = indicatif::ProgressBar::new(total);
            if let Ok(st) = indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} cases  {per_sec}  elapsed {elapsed}  ETA {eta}",
            ) {
                b.set_style(st);
            }
            self.bar = Some(b);
        } else {
            self.plain = Some((0, total, Instant::now()));
        }
    }

    fn advance(&mut self, n: u64) {
        if let Some(b) = &self.bar {
            b.inc(n);
        }
        if let Some((done, total, t0)) = &mut self.plain {
            let before = *done * 10 / (*total).max(1);
            *done += n;
            let after = *done * 10 / (*total).max(1);
            if after > before {
                let el = t0.elapsed().as_secs_f64();
                let eta = el / *done as f64 * (*total - *done) as f64;
                // Ignoring errors: `eprintln!` panics on a closed stderr.
                let _ = writeln!(
                    std::io::stderr(),
                    "{done}/{total} cases, {el:.1} s elapsed, ETA {eta:.1} s"
                );
            }
        }
    }

    fn finish(&mut self) {
        if let Some(b) = &self.bar {
            b.finish();
        }
    }
}

/// Steps of one crossing above which `vbi run` shows its progress (about a second of the
/// fast stepper and more).
pub const CROSSING_PROGRESS_STEPS: usize = 1_000_000;

/// The progress of the crossings of `vbi run` on stderr: an indicatif bar of steps, shown only
/// when stderr is a terminal and the crossing is long ([`CROSSING_PROGRESS_STEPS`]). Each run
/// of the step check gets its own bar.
#[derive(Default)]
pub struct CrossingProgress {
    bar: Option<indicatif::ProgressBar>,
}

impl CrossingProgress {
    /// Show `step` of `steps`.
    pub fn show(&mut self, step: usize, steps: usize) {
        if steps < CROSSING_PROGRESS_STEPS || !std::io::stderr().is_terminal() {
            return;
        }
        let fresh = self
            .bar
            .as_ref()
            .is_none_or(|b| b.length() != Some(steps as u64));
        if fresh {
            if let Some(b) = self.bar.take() {
                b.finish_and_clear();
            }
            let b = indicatif::ProgressBar::new(steps as u64);
            if let Ok(st) = indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} steps  elapsed {elapsed}  ETA {eta}",
            ) {
                b.set_style(st);
            }
            self.bar = Some(b);
        }
        if let Some(b) = &self.bar {
            b.set_position(step as u64);
            if step >= steps {
                b.finish_and_clear();
                self.bar = None;
            }
        }
    }
}
