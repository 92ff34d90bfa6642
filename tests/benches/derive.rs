//! Derive + linearize time of the paper's B-double and of tractor + N-trailer B-trains.
//! Run: `cargo bench -p kane-vbi-tests --bench derive`.

fn main() {
    divan::main();
}

#[divan::bench]
fn b_double(bencher: divan::Bencher) {
    let v = vehicles::by_name("b-double").unwrap();
    bencher.bench(|| kane_core::derive(divan::black_box(&v)).unwrap());
}

#[divan::bench(args = [1, 2, 4, 8, 16])]
fn b_train(bencher: divan::Bencher, n: usize) {
    let v = vehicles::btrain(n);
    bencher.bench(|| kane_core::derive(divan::black_box(&v)).unwrap());
}

/// Run-time evaluation of the compiled tape (what a parameter sweep pays per vehicle).
#[divan::bench]
fn b_double_evaluate(bencher: divan::Bencher) {
    let d = kane_core::derive(&vehicles::by_name("b-double").unwrap()).unwrap();
    bencher.bench(|| d.linear_vehicle().unwrap());
}
