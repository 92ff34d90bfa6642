//! Many crossings stepped together in SIMD lanes ([`Lockstep`]), each watched after every
//! step by whoever owns it (its peaks, its histories, its spans to retire), and free to branch
//! new crossings off its state.
//!
//! Why: a sweep's direct crossings, superposition's component crossings and the prefix
//! viaducts' long crossings and their branches are many crossings of one shape (one vehicle,
//! the same kind of spans), which four lanes step for about the cost of three. A crossing in a lane is bit for bit its own
//! [`FastStepper`] stepped alone (the lockstep's contract), and each one's watcher sees only
//! its own states, so what a study computes from them does not depend on the [`Stepping`].

use std::collections::VecDeque;

use crate::crossing::integrate::{
    FastStepper, IntegrationError, LOCKSTEP_WIDTH, Lockstep, Stepper,
};

/// How the crossings are stepped; the numbers are the same either way.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stepping {
    /// One stepper at a time, each to the end of its run.
    Alone,
    /// Crossings of one shape together in SIMD lanes where they can take one.
    Lanes,
}

/// A crossing to step: its stepper, the step its run ends at, and its owner's record.
pub(crate) struct Run<'s, T> {
    pub stepper: FastStepper<'s>,
    pub end: usize,
    pub tag: T,
}

/// What a crossing's watcher does after each step: record the stepper's state into the tag,
/// retire the stepper's spans it no longer needs, and push any crossing branched off it.
pub(crate) type Watch<'w, 's, T> = dyn FnMut(&mut T, &mut FastStepper<'s>, &mut Vec<Run<'s, T>>) -> Result<(), IntegrationError>
    + 'w;

/// Fewest crossings that step faster in lanes than one after the other: only full lanes pay
/// (`vbi bench lanes`, the B-double over 3 spans: four crossings in lanes took 0.86 of their
/// time one after the other, three 1.02, and an empty lane costs as much as a full one). Fewer
/// left in the lanes, with none queued to join them, go on alone (the same steppers, so the
/// same numbers).
const LANES_PAY_FROM: usize = 4;

/// Step every run (and every run branched off one) to its end, calling `watch` after each
/// step (not at the state a run starts from). Returns each run's tag with its outcome, in the
/// order the runs ended; a run whose step or watcher fails ends there with the error.
pub(crate) fn step_all<'s, T>(
    runs: Vec<Run<'s, T>>,
    stepping: Stepping,
    watch: &mut Watch<'_, 's, T>,
) -> Vec<(T, Result<(), IntegrationError>)> {
    let mut queue: VecDeque<Run<'s, T>> = runs.into();
    let mut done = Vec::new();
    while let Some(first) = queue.pop_front() {
        if stepping == Stepping::Alone || !first.stepper.lockstep_ready() {
            let mut born = Vec::new();
            let Run {
                mut stepper,
                end,
                mut tag,
            } = first;
            let r = alone(&mut stepper, end, &mut tag, watch, &mut born);
            done.push((tag, r));
            queue.extend(born);
            continue;
        }
        let mut lock = Lockstep::like(&first.stepper).expect("a ready stepper takes a lane");
        queue.push_front(first);
        in_lanes(&mut lock, &mut queue, watch, &mut done);
    }
    done
}

/// Step one run to its end alone.
fn alone<'s, T>(
    f: &mut FastStepper<'s>,
    end: usize,
    tag: &mut T,
    watch: &mut Watch<'_, 's, T>,
    born: &mut Vec<Run<'s, T>>,
) -> Result<(), IntegrationError> {
    while f.state().step < end {
        f.step()?;
        watch(tag, f, born)?;
    }
    Ok(())
}

/// Step the runs of `queue` that fit `lock` in its lanes, each run taking a lane as one
/// leaves; runs branched off them join the queue (those that fit take lanes here too).
fn in_lanes<'s, T>(
    lock: &mut Lockstep<'s>,
    queue: &mut VecDeque<Run<'s, T>>,
    watch: &mut Watch<'_, 's, T>,
    done: &mut Vec<(T, Result<(), IntegrationError>)>,
) {
    // Each lane's (tag, end step).
    let mut lanes: Vec<Option<(T, usize)>> = (0..LOCKSTEP_WIDTH).map(|_| None).collect();
    let mut born = Vec::new();
    loop {
        for (l, lane) in lanes.iter_mut().enumerate() {
            while lane.is_none() {
                let Some(i) = queue.iter().position(|r| lock.fits(&r.stepper)) else {
                    break;
                };
                let run = queue.remove(i).expect("a queued run");
                if run.stepper.state().step >= run.end {
                    done.push((run.tag, Ok(())));
                    continue;
                }
                lock.load(l, run.stepper);
                *lane = Some((run.tag, run.end));
            }
        }
        if lock.is_empty() {
            return;
        }
        let occupied = lanes.iter().filter(|l| l.is_some()).count();
        if occupied < LANES_PAY_FROM && !queue.iter().any(|r| lock.fits(&r.stepper)) {
            for (l, slot) in lanes.iter_mut().enumerate() {
                let Some((mut tag, end)) = slot.take() else {
                    continue;
                };
                let mut f = lock.take(l).expect("a lane with a crossing");
                let r = alone(&mut f, end, &mut tag, watch, &mut born);
                queue.extend(born.drain(..));
                done.push((tag, r));
            }
            return;
        }
        let stepped = lock.step();
        for (l, (slot, res)) in lanes.iter_mut().zip(stepped).enumerate() {
            let Some((tag, end)) = slot.as_mut() else {
                continue;
            };
            let f = lock.lane_mut(l).expect("a lane with a crossing");
            let r = res.and_then(|()| watch(tag, f, &mut born));
            let ended = f.state().step >= *end;
            queue.extend(born.drain(..));
            if r.is_err() || ended {
                lock.take(l);
                let (tag, _) = slot.take().expect("a lane with a crossing");
                done.push((tag, r));
            }
        }
    }
}
