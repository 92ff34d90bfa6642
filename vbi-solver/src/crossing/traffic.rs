//! Traffic: the vehicles of one crossing, each moving along the bridge axis on its own.
//!
//! Every vehicle keeps its own matrices; together they are one composite vehicle whose mass,
//! damping and stiffness are block diagonal (one block per vehicle, [`composite`]) and whose
//! tyres are the vehicles' tyres one vehicle after the other. What differs per vehicle is how
//! it moves ([`Motion`]): where its front axle starts, its speed, a constant acceleration
//! (negative brakes; a vehicle that stops stays stopped) and its direction. The tyre `i` of a
//! vehicle with front axle at `X(t)` stands at `X(t) - offset_i` driving forward and at
//! `X(t) + offset_i` driving backward (from the far end toward the first support).

use std::ops::Range;

use kane_core::numeric::LinearVehicle;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Which way a vehicle drives along the bridge axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Direction {
    /// From the first support toward the last (increasing `x`).
    #[default]
    Forward,
    /// From the last support toward the first (decreasing `x`).
    Backward,
}

impl std::str::FromStr for Direction {
    type Err = kane_core::parse::ParseChoiceError;

    /// `forward` or `backward`, in any case.
    fn from_str(s: &str) -> Result<Direction, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "forward" => Ok(Direction::Forward),
            "backward" => Ok(Direction::Backward),
            _ => Err(kane_core::parse::ParseChoiceError {
                given: s.to_string(),
                expected: "`forward` or `backward`",
            }),
        }
    }
}

/// How one vehicle moves: constant acceleration from its start until it stops (if it brakes),
/// then at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Global position of the front axle at `t = 0`, m.
    pub start: f64,
    /// Speed at `t = 0`, m/s (zero or positive).
    pub speed: f64,
    /// Constant acceleration along the direction of travel, m/s^2 (negative brakes).
    pub accel: f64,
    /// Direction of travel.
    pub direction: Direction,
}

impl Motion {
    /// Forward at constant `speed` (m/s) from `start` (m): the one vehicle of a scenario
    /// without traffic.
    pub fn constant(start: f64, speed: f64) -> Motion {
        Motion {
            start,
            speed,
            accel: 0.0,
            direction: Direction::Forward,
        }
    }

    /// The instant from which the vehicle stands still, s, if it ever does: `speed / -accel`
    /// when braking, `0` when parked (no speed, no acceleration).
    pub fn stop_time(&self) -> Option<f64> {
        if self.accel < 0.0 {
            Some(self.speed / -self.accel)
        } else if self.accel == 0.0 && self.speed == 0.0 {
            Some(0.0)
        } else {
            None
        }
    }

    /// Distance driven by time `t`, m.
    pub fn travelled(&self, t: f64) -> f64 {
        if self.accel == 0.0 {
            // Exactly `speed t`: the arithmetic of a vehicle at constant speed.
            return self.speed * t;
        }
        let t = self.stop_time().map_or(t, |ts| t.min(ts));
        self.speed * t + 0.5 * self.accel * t * t
    }

    /// Global position of the front axle at time `t`, m.
    pub fn front(&self, t: f64) -> f64 {
        match self.direction {
            Direction::Forward => self.start + self.travelled(t),
            Direction::Backward => self.start - self.travelled(t),
        }
    }

    /// Speed at time `t`, m/s (zero once stopped).
    pub fn speed_at(&self, t: f64) -> f64 {
        if self.accel == 0.0 {
            self.speed
        } else {
            (self.speed + self.accel * t).max(0.0)
        }
    }

    /// `dx/dt` of the vehicle at time `t`, m/s (negative driving backward).
    pub fn velocity(&self, t: f64) -> f64 {
        match self.direction {
            Direction::Forward => self.speed_at(t),
            Direction::Backward => -self.speed_at(t),
        }
    }

    /// The instant at which the vehicle has driven `d` metres (`0` for `d <= 0`), or `None`
    /// when it stops before.
    pub fn time_to_travel(&self, d: f64) -> Option<f64> {
        if d <= 0.0 {
            return Some(0.0);
        }
        if self.accel == 0.0 {
            return (self.speed > 0.0).then(|| d / self.speed);
        }
        let disc = self.speed * self.speed + 2.0 * self.accel * d;
        if disc < 0.0 {
            return None;
        }
        // The root of speed t + accel t^2 / 2 = d without cancellation.
        Some(2.0 * d / (self.speed + disc.sqrt()))
    }

    /// The instant at which the front axle reaches global `x` (`None` when it is already past
    /// it at `t = 0`, or never gets there).
    pub fn time_at(&self, x: f64) -> Option<f64> {
        let d = match self.direction {
            Direction::Forward => x - self.start,
            Direction::Backward => self.start - x,
        };
        if d < 0.0 {
            return None;
        }
        self.time_to_travel(d)
    }
}

/// One vehicle of the traffic: where its coordinates and tyres sit in the composite vehicle,
/// and how it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct Member {
    /// The vehicle's model name.
    pub name: String,
    /// Its DOFs in the composite vehicle.
    pub dofs: Range<usize>,
    /// Its tyres in the composite vehicle.
    pub tyres: Range<usize>,
    /// How it moves.
    pub motion: Motion,
    /// Largest tyre offset behind its front axle, m (the rear axle's).
    pub length: f64,
    /// Smallest tyre offset, m (the front axle's, normally 0).
    pub front_offset: f64,
    /// The instant its part of the run ends, s: its rear tyre has covered the scenario's
    /// `departure_m` beyond the end of the bridge it leaves by, or, if it stops before, the
    /// instant it stops plus [`SETTLE_PERIODS`] of the slowest vibration of it and the bridge.
    pub end_time: f64,
}

/// Periods of the slowest vibration (the bridge's first mode or the vehicle's) that a run
/// goes on after a vehicle stops: the response to the stop is in its first few cycles.
pub const SETTLE_PERIODS: f64 = 3.0;

impl Member {
    /// Global position of a tyre `offset` metres behind the front axle at time `t`, m.
    pub fn tyre_x(&self, offset: f64, t: f64) -> f64 {
        let x = self.motion.front(t);
        match self.motion.direction {
            Direction::Forward => x - offset,
            Direction::Backward => x + offset,
        }
    }

    /// Global position of its rearmost tyre at time `t`, m.
    pub fn rear_x(&self, t: f64) -> f64 {
        self.tyre_x(self.length, t)
    }

    /// Highest speed over its part of the run, m/s.
    pub fn max_speed(&self) -> f64 {
        self.motion.speed.max(self.motion.speed_at(self.end_time))
    }

    /// Whether none of its tyres will ever stand on `[a, b]` (global m) after time `t`: it
    /// has passed it, or stops (or its run ends) before reaching it.
    pub fn done_with(&self, a: f64, b: f64, t: f64) -> bool {
        let last = self.motion.front(self.end_time);
        match self.motion.direction {
            Direction::Forward => b < self.rear_x(t) || last - self.front_offset < a,
            Direction::Backward => self.rear_x(t) < a || last + self.front_offset > b,
        }
    }
}

/// The vehicles of a crossing, in the order of the composite vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct Traffic {
    /// One entry per vehicle.
    pub members: Vec<Member>,
    /// The vehicle of each tyre of the composite.
    pub tyre_member: Vec<usize>,
}

impl Traffic {
    /// Number of vehicles.
    pub fn len(&self) -> usize {
        self.members.len()
    }

    /// Whether there is no vehicle (never, for a coupled system).
    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    /// The member a tyre of the composite belongs to.
    pub fn member_of(&self, tyre: usize) -> &Member {
        &self.members[self.tyre_member[tyre]]
    }

    /// The name of tyre `i` in history columns: its label, prefixed with `v<k>.` (the
    /// vehicle's place in the traffic, 1-based) when there are several vehicles.
    pub fn tyre_label(&self, i: usize, label: &str) -> String {
        if self.members.len() > 1 {
            format!("v{}.{label}", self.tyre_member[i] + 1)
        } else {
            label.to_string()
        }
    }
}

/// One vehicle: the composite vehicle of several, with block-diagonal matrices; its DOFs
/// are prefixed `v<k>.` (1-based) and its name joins theirs. One vehicle is itself, unchanged.
pub fn composite(vehicles: &[LinearVehicle]) -> LinearVehicle {
    if let [one] = vehicles {
        return one.clone();
    }
    let n: usize = vehicles.iter().map(LinearVehicle::ndof).sum();
    let mut mass = DMatrix::zeros(n, n);
    let mut damping = DMatrix::zeros(n, n);
    let mut stiffness = DMatrix::zeros(n, n);
    let (mut dofs, mut tyres) = (Vec::with_capacity(n), Vec::new());
    let mut o = 0;
    for (k, v) in vehicles.iter().enumerate() {
        let m = v.ndof();
        mass.view_mut((o, o), (m, m)).copy_from(&v.mass);
        damping.view_mut((o, o), (m, m)).copy_from(&v.damping);
        stiffness.view_mut((o, o), (m, m)).copy_from(&v.stiffness);
        dofs.extend(v.dofs.iter().map(|d| format!("v{}.{d}", k + 1)));
        for t in &v.tyres {
            let mut t = t.clone();
            let mut g = vec![0.0; n];
            g[o..o + m].copy_from_slice(&t.coupling);
            t.coupling = g;
            t.dof = t.dof.map(|d| d + o);
            tyres.push(t);
        }
        o += m;
    }
    LinearVehicle {
        name: vehicles
            .iter()
            .map(|v| v.name.as_str())
            .collect::<Vec<_>>()
            .join(" + "),
        dofs,
        mass,
        damping,
        stiffness,
        tyres,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_braking_vehicle_stops_and_stays() {
        // 20 m/s braking at 4 m/s^2 stops after 5 s and 50 m.
        let m = Motion {
            start: 10.0,
            speed: 20.0,
            accel: -4.0,
            direction: Direction::Backward,
        };
        assert_eq!(m.stop_time(), Some(5.0));
        assert_eq!(m.front(5.0), -40.0);
        assert_eq!(m.front(9.0), -40.0);
        assert_eq!(m.velocity(6.0), 0.0);
        assert_eq!(m.velocity(1.0), -16.0);
        assert_eq!(m.time_to_travel(50.0), Some(5.0));
        assert_eq!(m.time_to_travel(50.1), None);
        // 32 m: 20 t - 2 t^2 = 32 at t = 2 s.
        assert!((m.time_at(-22.0).unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(m.time_at(11.0), None);
    }

    #[test]
    fn constant_speed_is_start_plus_speed_times_t() {
        let m = Motion::constant(-3.0, 27.5);
        for t in [0.0, 0.001, 1.234, 17.0] {
            assert_eq!(m.front(t), -3.0 + 27.5 * t);
        }
        assert_eq!(m.time_to_travel(55.0), Some(2.0));
        assert_eq!(m.stop_time(), None);
    }
}
