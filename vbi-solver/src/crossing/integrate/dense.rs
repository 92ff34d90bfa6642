//! The plain dense reference: the whole coupled `(M, C, K, F)` assembled with faer and the full
//! effective stiffness factored every step (the convective tyre-damping term included, see
//! [`CoupledSystem::dense_matrices`]; glued tyres only).

use faer::linalg::solvers::Solve;

use super::{Common, Consts, IntegrationError, Newmark, OFF_BRIDGE, State, Stepper};
use crate::crossing::coupling::CoupledSystem;

/// The dense reference stepper (see the module docs). Allocates every step; for tests and
/// benchmarks only.
#[derive(Clone, Debug)]
pub struct DenseStepper<'s> {
    sys: &'s CoupledSystem,
    st: Common,
}

impl<'s> DenseStepper<'s> {
    /// Prepare a dense stepper, same initial state as [`FastStepper::new`](super::FastStepper::new).
    pub fn new(
        sys: &'s CoupledSystem,
        nm: Newmark,
        dt: f64,
    ) -> Result<DenseStepper<'s>, IntegrationError> {
        if sys.contact != crate::crossing::coupling::Contact::Linear {
            return Err(IntegrationError::Parameter {
                field: "contact",
                value: dt,
                reason: "the dense reference integrates glued tyres only (`Linear`); \
                         `Separating` runs on the structured stepper"
                    .into(),
            });
        }
        Ok(DenseStepper {
            sys,
            st: Common::new(sys, &nm, dt)?,
        })
    }

    /// Continue from `state`, as [`FastStepper::set_state`](super::FastStepper::set_state); lets a test compare single steps
    /// of the two steppers from the same state.
    pub fn set_state(&mut self, state: &State<'_>) -> Result<(), IntegrationError> {
        self.st.set(state)
    }
}

impl Stepper for DenseStepper<'_> {
    fn dt(&self) -> f64 {
        self.st.c.dt
    }

    fn state(&self) -> State<'_> {
        self.st.state()
    }

    fn step(&mut self) -> Result<(), IntegrationError> {
        let sys = self.sys;
        let Consts {
            dt,
            beta,
            gamma,
            a0,
            a1,
        } = self.st.c;
        let n = sys.total_dofs();
        let nv = sys.vehicle_dofs();
        let t1 = (self.st.step + 1) as f64 * dt;
        let (m, c, k, f) = sys.dense_matrices(t1);
        let mut ut = faer::Mat::<f64>::zeros(n, 1);
        let mut y = faer::Mat::<f64>::zeros(n, 1);
        for i in 0..n {
            ut[(i, 0)] = self.st.u[i] + dt * self.st.v[i] + (0.5 - beta) * dt * dt * self.st.a[i];
            let vt = self.st.v[i] + (1.0 - gamma) * dt * self.st.a[i];
            y[(i, 0)] = a1 * ut[(i, 0)] - vt;
        }
        // (K + a0 M + a1 C) u = F + a0 M u~ + C (a1 u~ - v~).
        let khat = &k + &m * faer::Scale(a0) + &c * faer::Scale(a1);
        let mut rhs = &f + &m * &ut * faer::Scale(a0) + &c * &y;
        khat.partial_piv_lu().solve_in_place(rhs.as_mut());
        for i in 0..n {
            let vt = self.st.v[i] + (1.0 - gamma) * dt * self.st.a[i];
            self.st.u[i] = rhs[(i, 0)];
            self.st.a[i] = a0 * (rhs[(i, 0)] - ut[(i, 0)]);
            self.st.v[i] = vt + gamma * dt * self.st.a[i];
        }
        // Tyre forces from the state.
        for i in 0..sys.tyres() {
            let x = sys.tyre_position(i, t1);
            self.st.cx[i] = x;
            self.st.cspan[i] = OFF_BRIDGE;
            self.st.cblock[i] = OFF_BRIDGE;
            if let Some((s, _)) = sys.viaduct.locate(x) {
                self.st.cblock[i] = s;
                self.st.cspan[i] = sys.viaduct.span_at(x).unwrap_or(OFF_BRIDGE);
                self.st.activate(sys, s);
            }
            self.st.force[i] = sys.tyre_force(i, t1, &self.st.u, &self.st.v);
        }
        self.st.time = t1;
        self.st.step += 1;
        self.st.check(nv)
    }
}
