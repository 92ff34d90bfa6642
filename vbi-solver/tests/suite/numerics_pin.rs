//! The numbers a sweep writes are pinned to [`NUMERICS_VERSION`], which every case identity
//! holds: a change to the solver that moves any bit of them must raise the version, so that a
//! resumed sweep recomputes the rows an older solver wrote instead of mixing them with new
//! ones, and pin the new bits here with it.

use vbi_solver::bridge::profile::IsoClass;
use vbi_solver::crossing::integrate::{FastStepper, Newmark};
use vbi_solver::crossing::response::{CrossingOptions, run};
use vbi_solver::crossing::scenario::Scenario;
use vbi_solver::study::NUMERICS_VERSION;

/// The version these bits were computed with, and the bits: per span the largest total
/// moment, downward deflection and acceleration magnitude, then every tyre's least force.
const PINNED: (u32, &[u64]) = (
    3,
    &[
        4699416480112200465,
        4565799720919607874,
        4599787218587417697,
        4699029088190805226,
        4565773119708130453,
        4599556588362238553,
        4670761259781901225,
        4675857411262564870,
        4673206656358208084,
        4672267037757607959,
        4672862455826618096,
    ],
);

/// The bits of an SA5 crossing of two 28 m spans at 80 km/h on a Class B road, dt 1 ms: it
/// runs the step's kernels, the contact solve on one span and on two, the road, the
/// recovery and the peaks. Linux on x86-64 only: the phases on entering a span come from the
/// platform's `sin_cos`, whose last bit another C library may round otherwise.
#[test]
#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
fn a_number_that_changes_raises_the_numerics_version() {
    let s = Scenario {
        vehicle: "sa5".into(),
        spans: 2,
        speed_kmh: 80.0,
        roughness: Some(IsoClass::B),
        ..Scenario::default()
    };
    let sys = s.system().unwrap();
    let mut st = FastStepper::new(&sys, Newmark::default(), 1.0e-3).unwrap();
    let opts = CrossingOptions {
        dt: Some(1.0e-3),
        ..Default::default()
    };
    let c = run(&sys, &mut st, &opts).unwrap();
    let mut bits = Vec::new();
    for r in &c.span_results {
        for x in [
            r.max_total_moment_nm,
            r.max_total_deflection_m,
            r.max_abs_acceleration,
        ] {
            bits.push(x.to_bits());
        }
    }
    bits.extend(c.tyres.iter().map(|t| t.min_force_n.to_bits()));
    assert_eq!(
        (NUMERICS_VERSION, bits.as_slice()),
        PINNED,
        "the solver's numbers changed: raise NUMERICS_VERSION and pin the new bits \
         (or, with the version raised, pin the bits it computes)"
    );
}
