//! Study throughput: a speed x hog group by superposition against direct crossings, and a
//! sweep's bundles of superposed groups and of prefix viaducts with their crossings in SIMD
//! lanes against the same one stepper at a time.
//! `cargo bench -p vbi-solver --bench study`.

use vbi_solver::bridge::profile::IsoClass;
use vbi_solver::crossing::scenario::Scenario;
use vbi_solver::study::batch::{Mode, Stepping, prefix_viaducts_many, run_group, superpose_many};

fn main() {
    divan::main();
}

fn group(n_hog: usize) -> Vec<Scenario> {
    (0..n_hog)
        .map(|i| Scenario {
            spans: 1,
            speed_kmh: 100.0,
            hog_mm: Some(i as f64 * 70.0 / (n_hog.max(2) - 1) as f64),
            ..Scenario::default()
        })
        .collect()
}

fn vehicle() -> kane_core::numeric::LinearVehicle {
    vbi_solver::vehicle::linear("b-double", None).unwrap()
}

/// One Fig. 5 column: 71 hog values (0-70 mm) on a 28 m span at 100 km/h, by superposition
/// (2 crossings).
#[divan::bench(sample_count = 10)]
fn superposed_71_hogs(b: divan::Bencher) {
    let (g, v) = (group(71), vehicle());
    b.bench(|| run_group(&g, &v, Mode::Superpose).unwrap());
}

/// The same 71 cases run directly (71 crossings).
#[divan::bench(sample_count = 10)]
fn direct_71_hogs(b: divan::Bencher) {
    let (g, v) = (group(71), vehicle());
    b.bench(|| run_group(&g, &v, Mode::Direct).unwrap());
}

/// A sweep's bundle of Fig. 5 columns: six speeds (95-120 km/h) of 71 hogs on a Class B road,
/// 3 component crossings each, 18 in all.
fn columns() -> Vec<Vec<Scenario>> {
    (0..6)
        .map(|k| {
            group(71)
                .into_iter()
                .map(|s| Scenario {
                    speed_kmh: 95.0 + 5.0 * k as f64,
                    roughness: Some(IsoClass::B),
                    seed: 1,
                    ..s
                })
                .collect()
        })
        .collect()
}

/// The six columns with their 18 component crossings in SIMD lanes.
#[divan::bench(sample_count = 10)]
fn superposed_6_columns_lanes(b: divan::Bencher) {
    let (g, v) = (columns(), vehicle());
    let g: Vec<&[Scenario]> = g.iter().map(Vec::as_slice).collect();
    b.bench(|| superpose_many(&g, &v, Stepping::Lanes));
}

/// The same one stepper at a time.
#[divan::bench(sample_count = 10)]
fn superposed_6_columns_alone(b: divan::Bencher) {
    let (g, v) = (columns(), vehicle());
    let g: Vec<&[Scenario]> = g.iter().map(Vec::as_slice).collect();
    b.bench(|| superpose_many(&g, &v, Stepping::Alone));
}

/// A sweep's bundle of Fig. 11 cells: the viaducts of 1-15 spans at four speeds (80-110
/// km/h), four long crossings and their 56 branches.
fn cells() -> Vec<Scenario> {
    (0..4)
        .map(|k| Scenario {
            speed_kmh: 80.0 + 10.0 * k as f64,
            ..Scenario::default()
        })
        .collect()
}

/// The four cells with their crossings in SIMD lanes.
#[divan::bench(sample_count = 5)]
fn prefix_4_cells_lanes(b: divan::Bencher) {
    let (c, v) = (cells(), vehicle());
    let items: Vec<(&Scenario, usize)> = c.iter().map(|s| (s, 15)).collect();
    b.bench(|| prefix_viaducts_many(&items, &v, Stepping::Lanes));
}

/// The same one stepper at a time.
#[divan::bench(sample_count = 5)]
fn prefix_4_cells_alone(b: divan::Bencher) {
    let (c, v) = (cells(), vehicle());
    let items: Vec<(&Scenario, usize)> = c.iter().map(|s| (s, 15)).collect();
    b.bench(|| prefix_viaducts_many(&items, &v, Stepping::Alone));
}
