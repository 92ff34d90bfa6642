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
