//! The parts of the `FastStepper`'s contact system that go beyond the glued linear tyre: a
//! tyre in the air, whose force is known instead of given by its law, and the convective
//! tyre-damping term, which makes the system unsymmetric. Both are rare or small (a tyre in
//! the air, a damped tyre on the deck), so they take a plain dense path over the lanes of the
//! tyres on the bridge instead of the banded Cholesky.

/// Copy the lower triangle of the symmetric `n x n` system `e` (rows `stride` apart, row `a`
/// valid from column `lo(a)`, zero left of it) into the full matrix `out` (rows `n` apart).
pub fn full_from_lower(
    e: &[f64],
    stride: usize,
    n: usize,
    lo: impl Fn(usize) -> usize,
    out: &mut [f64],
) {
    for a in 0..n {
        let f = lo(a);
        for b in 0..=a {
            let v = if b >= f { e[a * stride + b] } else { 0.0 };
            out[a * n + b] = v;
            out[b * n + a] = v;
        }
    }
}

/// Impose `x_k = value` on `A x = b` (`A` full, `n x n`, rows `stride` apart): column `k`
/// moves to the right-hand side and row `k` becomes the identity's. A symmetric positive
/// definite `A` stays so.
pub fn fix(a: &mut [f64], stride: usize, n: usize, b: &mut [f64], k: usize, value: f64) {
    for r in 0..n {
        if r != k {
            b[r] -= a[r * stride + k] * value;
            a[r * stride + k] = 0.0;
            a[k * stride + r] = 0.0;
        }
    }
    a[k * stride + k] = 1.0;
    b[k] = value;
}

/// Solve the general `n x n` system `A x = b` (rows `n` apart) by LU with partial pivoting, in
/// place: `b` becomes `x`. Returns false when `A` is singular.
pub fn lu_solve(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let (mut p, mut big) = (j, a[j * n + j].abs());
        for r in j + 1..n {
            if a[r * n + j].abs() > big {
                (p, big) = (r, a[r * n + j].abs());
            }
        }
        if big.is_nan() || big == 0.0 {
            return false;
        }
        if p != j {
            for c in 0..n {
                a.swap(j * n + c, p * n + c);
            }
            b.swap(j, p);
        }
        let d = a[j * n + j];
        for r in j + 1..n {
            let f = a[r * n + j] / d;
            if f == 0.0 {
                continue;
            }
            for c in j + 1..n {
                a[r * n + c] -= f * a[j * n + c];
            }
            b[r] -= f * b[j];
        }
    }
    for j in (0..n).rev() {
        let mut s = b[j];
        for c in j + 1..n {
            s -= a[j * n + c] * b[c];
        }
        b[j] = s / a[j * n + j];
    }
    true
}

/// Where inside a step the contact indicator `h` of a tyre crosses zero, as a fraction of the
/// step in `[0, 1]`, from its values at the step's ends (of opposite signs): linear
/// interpolation. `h` is smooth inside the step (the motion under one contact set), so the
/// located instant is off by `O(dt^3 h'' / h')`, below a microsecond at the default steps.
pub fn crossing_fraction(h0: f64, h1: f64) -> f64 {
    let d = h0 - h1;
    if d == 0.0 {
        return 1.0;
    }
    (h0 / d).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lu_solves_an_unsymmetric_system_that_needs_pivoting() {
        // [[0, 2], [3, 1]] x = [4, 5]: x = (1, 2).
        let mut a = [0.0, 2.0, 3.0, 1.0];
        let mut b = [4.0, 5.0];
        assert!(lu_solve(&mut a, &mut b, 2));
        assert!(
            (b[0] - 1.0).abs() < 1e-15 && (b[1] - 2.0).abs() < 1e-15,
            "{b:?}"
        );
    }

    #[test]
    fn a_fixed_unknown_keeps_the_others_solution() {
        // [[2, 1], [1, 3]] x = b with x = (1, -1): b = (1, -2). Fixing x_1 = -1 must leave
        // x_0 = 1.
        let mut a = [2.0, 1.0, 1.0, 3.0];
        let mut b = [1.0, -2.0];
        fix(&mut a, 2, 2, &mut b, 1, -1.0);
        assert!(lu_solve(&mut a, &mut b, 2));
        assert!((b[0] - 1.0).abs() < 1e-15 && b[1] == -1.0, "{b:?}");
    }

    #[test]
    fn a_crossing_is_located_by_linear_interpolation() {
        assert_eq!(crossing_fraction(1.0, -3.0), 0.25);
        assert_eq!(crossing_fraction(-2.0, 2.0), 0.5);
    }
}
