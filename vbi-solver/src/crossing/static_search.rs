//! Where the static loads stand when a static extreme is searched: the static reference of
//! every DAF is the extreme of a linear response (an influence line times each tyre's static
//! load, summed) over the configurations the traffic passes through.
//!
//! One vehicle driving forward at constant speed from the approach sweeps every position of
//! its front axle, so its search runs over that position, as it always has. Any other traffic
//! (several vehicles, one that accelerates, brakes, starts on the deck or drives backward) is
//! searched over the run's time: every vehicle's tyres at their places at each instant, so the
//! static reference is the static response to the same traffic.
//!
//! The candidates are the instants some tyre passes a breakpoint of the lines (a support,
//! the section, midspan: where a line piecewise linear in the load's position has its
//! extremes, so that under vehicles at constant speed the search is exact there), the run's
//! first and last instants, and a scan of the instants some tyre is on the region; the best
//! scanned candidate is refined by a golden-section search.

use crate::crossing::coupling::CoupledSystem;
use crate::crossing::traffic::Direction;

/// How a static search places the traffic.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Search {
    /// One vehicle forward at constant speed from the approach: over its front axle's
    /// position (each module's own search, unchanged).
    Front,
    /// Any other traffic: over these instants of the run.
    Time(Instants),
}

/// Instants of a traffic run to search a static line at.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Instants {
    /// The candidates, s.
    pub points: Vec<f64>,
    /// The scan's spacing, s: the golden-section bracket either side of the best candidate
    /// (0 when there is no scan: the candidates are exact).
    pub h: f64,
    /// The run's instants, s: no refinement leaves them.
    pub bounds: (f64, f64),
}

/// What lines a search covers: `region` (global m) where they are non-zero, their
/// breakpoints `breaks` (global m), whether a line jumps there (a shear: candidates a hair
/// either side of each pass), and whether the lines are exact piecewise-linear ones (no scan
/// needed under traffic at constant speed).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lines<'a> {
    pub region: (f64, f64),
    pub breaks: &'a [f64],
    pub jumps: bool,
    pub piecewise_linear: bool,
}

/// The way to search `lines` under the traffic of `sys`.
pub(crate) fn search(sys: &CoupledSystem, lines: Lines<'_>) -> Search {
    let first_support = sys.viaduct.supports[0];
    let sweeps = match sys.traffic.members.as_slice() {
        [m] => {
            m.motion.direction == Direction::Forward
                && m.motion.accel == 0.0
                && m.motion.speed > 0.0
                && m.motion.start <= first_support
        }
        _ => false,
    };
    if sweeps {
        Search::Front
    } else {
        Search::Time(instants(sys, lines))
    }
}

/// The instants at which some tyre of `sys` passes a breakpoint of `lines`, the run's ends,
/// and (unless the lines are piecewise linear and every vehicle at constant speed) 4000
/// instants per region length plus vehicle length driven at the highest speed over the time
/// some tyre is on the region, at most 400 000.
pub(crate) fn instants(sys: &CoupledSystem, lines: Lines<'_>) -> Instants {
    let end = sys.duration();
    let (lo, hi) = lines.region;
    let (mut ta, mut tb) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut points = vec![0.0, end];
    let mut passes = Vec::new();
    for (i, c) in sys.vehicle.tyres.iter().enumerate() {
        let m = sys.traffic.member_of(i);
        // The front axle's position when this tyre is at `x`.
        let off = match m.motion.direction {
            Direction::Forward => c.offset_m,
            Direction::Backward => -c.offset_m,
        };
        let (near, far) = match m.motion.direction {
            Direction::Forward => (lo, hi),
            Direction::Backward => (hi, lo),
        };
        let x0 = sys.tyre_position(i, 0.0);
        let enter = if (lo..=hi).contains(&x0) {
            Some(0.0)
        } else {
            m.motion.time_at(near + off)
        };
        if let Some(t) = enter.filter(|&t| t <= end) {
            ta = ta.min(t);
            tb = tb.max(m.motion.time_at(far + off).map_or(end, |t| t.min(end)));
        }
        for &b in lines.breaks {
            if let Some(t) = m.motion.time_at(b + off).filter(|&t| t <= end) {
                passes.push((i, t));
            }
        }
    }
    for &(i, t) in &passes {
        points.push(t);
        if lines.jumps {
            // A hair either side (1e-9 of the region driven at the tyre's speed then: a
            // line's slope changes the value by 1e-9 of the load).
            let v = sys.tyre_velocity(i, t).abs();
            if v > 0.0 {
                let eps = 1e-9 * (hi - lo) / v;
                points.extend([(t - eps).max(0.0), (t + eps).min(end)]);
            }
        }
    }
    let steady = sys.traffic.members.iter().all(|m| m.motion.accel == 0.0);
    if (lines.piecewise_linear && steady) || ta >= tb {
        return Instants {
            points,
            h: 0.0,
            bounds: (0.0, end),
        };
    }
    let longest = sys
        .traffic
        .members
        .iter()
        .map(|m| m.length)
        .fold(0.0, f64::max);
    let laps = ((tb - ta) * sys.max_speed() / (hi - lo + longest))
        .ceil()
        .clamp(1.0, 100.0);
    let n = 4000 * laps as usize;
    points.extend((0..=n).map(|k| ta + (tb - ta) * k as f64 / n as f64));
    Instants {
        points,
        h: (tb - ta) / n as f64,
        bounds: (ta, tb),
    }
}

impl Instants {
    /// The largest `f` over the instants.
    pub fn max(&self, f: &dyn Fn(f64) -> f64) -> f64 {
        scan_max(f, &self.points, self.h, self.bounds)
    }

    /// The least `f` over the instants.
    pub fn min(&self, f: &dyn Fn(f64) -> f64) -> f64 {
        -scan_max(&|t| -f(t), &self.points, self.h, self.bounds)
    }
}

/// The largest `f` over `points`, refined by a golden-section search within `h` either side
/// of the best of them, inside `bounds` (where a scan `h` apart may have missed the peak
/// between two).
pub(crate) fn scan_max(
    f: &dyn Fn(f64) -> f64,
    points: &[f64],
    h: f64,
    (lo, hi): (f64, f64),
) -> f64 {
    let mut best = (0.0, f64::NEG_INFINITY);
    for &p in points {
        let v = f(p);
        if v > best.1 {
            best = (p, v);
        }
    }
    if h == 0.0 {
        return best.1;
    }
    golden(f, ((best.0 - h).max(lo), (best.0 + h).min(hi)), best.1)
}

/// Golden-section refinement of the largest `f` on `[a, b]` (60 divisions: the bracket
/// shrinks 1e-12-fold), with the best value `best` found so far.
pub(crate) fn golden(f: &dyn Fn(f64) -> f64, (mut a, mut b): (f64, f64), best: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (c1, c2) = (b - g * (b - a), a + g * (b - a));
        if f(c1) > f(c2) {
            b = c2;
        } else {
            a = c1;
        }
    }
    best.max(f(0.5 * (a + b)))
}
