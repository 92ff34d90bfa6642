//! Cholesky solve of the small SPD contact system of the `FastStepper` step.
//!
//! Up to 16 unknowns (every real vehicle's tyres) the solve factors `A = L D L^T` with unit
//! `L`: the step's latency chain is the factorization, column after column, and this form has
//! no square root on it and one division a column. Larger systems and the envelope solve
//! (several vehicles) keep `L L^T`, whose rows stay contiguous in place.

/// Solve the small SPD system `A x = b`: `A` is `n x n`, row-major with rows
/// `stride` apart, and only its lower triangle is read; `b` is overwritten with `x` and `A`'s
/// contents are unspecified afterwards. Returns false when `A` is not positive definite (a
/// pivot that is not positive, or NaN).
/// Sizes up to 16 (the tyre counts of real vehicles) run an `L D L^T` monomorphized for their
/// size, on fixed-size arrays whose loops have constant bounds; larger ones a general `L L^T`.
pub fn solve(a: &mut [f64], stride: usize, b: &mut [f64], n: usize) -> bool {
    macro_rules! by_size {
        ($($k:literal)*) => {
            match n {
                $($k => solve_fixed::<$k>(a, stride, b),)*
                _ => solve_any(a, stride, b, n),
            }
        };
    }
    by_size!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
}

/// [`solve`] for `N x N`, on copies in fixed-size arrays.
fn solve_fixed<const N: usize>(a: &[f64], stride: usize, b: &mut [f64]) -> bool {
    // `c[i][k] = L_ik d_k` (the factor before its column is scaled), `l[i][k] = L_ik`,
    // `rd[k] = 1 / d_k`.
    let mut c = [[0.0; N]; N];
    let mut l = [[0.0; N]; N];
    let mut rd = [0.0; N];
    for (i, row) in c.iter_mut().enumerate() {
        row[..=i].copy_from_slice(&a[i * stride..i * stride + i + 1]);
    }
    for j in 0..N {
        let mut d = c[j][j];
        for k in 0..j {
            d -= c[j][k] * l[j][k];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let r = 1.0 / d;
        rd[j] = r;
        for i in j + 1..N {
            let mut s = c[i][j];
            for k in 0..j {
                s -= c[i][k] * l[j][k];
            }
            c[i][j] = s;
            l[i][j] = s * r;
        }
    }
    let mut x = [0.0; N];
    x.copy_from_slice(&b[..N]);
    for i in 0..N {
        for k in 0..i {
            x[i] -= l[i][k] * x[k];
        }
    }
    for i in 0..N {
        x[i] *= rd[i];
    }
    for i in (0..N).rev() {
        for k in i + 1..N {
            x[i] -= l[k][i] * x[k];
        }
    }
    b[..N].copy_from_slice(&x);
    true
}

/// [`solve`] for any size, in place, as `L L^T`: every inner loop runs over a contiguous row
/// (the back substitution in column-oriented form). An in-place `L D L^T` needs one of its two
/// factors by columns, and measured slower on 18 tyres than this (the B-double with roll:
/// 52-55 ms against 44 ms for its crossing).
fn solve_any(a: &mut [f64], stride: usize, b: &mut [f64], n: usize) -> bool {
    let serial_dot = |x: &[f64], y: &[f64]| -> f64 { x.iter().zip(y).map(|(x, y)| x * y).sum() };
    for j in 0..n {
        let (head, tail) = a.split_at_mut((j + 1) * stride);
        let (lj, ajj) = head[j * stride..j * stride + j + 1].split_at_mut(j);
        let d = ajj[0] - serial_dot(lj, lj);
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        // Keep the reciprocal of the pivot on the diagonal: one division per column.
        let rd = 1.0 / d.sqrt();
        ajj[0] = rd;
        for ri in tail.chunks_mut(stride).take(n - j - 1) {
            ri[j] = (ri[j] - serial_dot(&ri[..j], lj)) * rd;
        }
    }
    // L y = b.
    for i in 0..n {
        let ri = &a[i * stride..i * stride + i + 1];
        b[i] = (b[i] - serial_dot(&ri[..i], &b[..i])) * ri[i];
    }
    // L^T x = y, column by column: x_i = y_i / L_ii, then y_k -= L_ik x_i for k < i.
    for i in (0..n).rev() {
        let ri = &a[i * stride..i * stride + i + 1];
        let xi = b[i] * ri[i];
        b[i] = xi;
        for (bk, l) in b[..i].iter_mut().zip(&ri[..i]) {
            *bk -= l * xi;
        }
    }
    true
}

/// Solve the SPD system `A x = b` whose row `i` is zero left of column `first[i]` (its
/// envelope; `first[i] <= i`, `A` row-major with rows `stride` apart, its lower triangle read
/// within the envelope only): the Cholesky factor keeps the envelope, so the cost is the sum
/// over the rows of their width squared instead of `n^3 / 6`. `b` is overwritten with `x`;
/// returns false when `A` is not positive definite. The contact system of several vehicles
/// along a deck is banded so: a row couples to its own vehicle's tyres and to those on its
/// own span.
pub fn solve_envelope(a: &mut [f64], stride: usize, b: &mut [f64], first: &[usize]) -> bool {
    let n = first.len();
    let dot = |x: &[f64], y: &[f64]| -> f64 { x.iter().zip(y).map(|(x, y)| x * y).sum() };
    for i in 0..n {
        let fi = first[i];
        for j in fi..i {
            // L_ij = (A_ij - sum_k L_ik L_jk) / L_jj over the columns both rows hold.
            let k0 = fi.max(first[j]);
            let (head, tail) = a.split_at_mut(i * stride);
            let (rj, ri) = (&head[j * stride..j * stride + j + 1], &mut tail[..i + 1]);
            ri[j] = (ri[j] - dot(&ri[k0..j], &rj[k0..j])) * rj[j];
        }
        let ri = &mut a[i * stride..i * stride + i + 1];
        let d = ri[i] - dot(&ri[fi..i], &ri[fi..i]);
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        // Keep the reciprocal of the pivot on the diagonal: one division per column.
        ri[i] = 1.0 / d.sqrt();
    }
    // L y = b.
    for i in 0..n {
        let ri = &a[i * stride..i * stride + i + 1];
        b[i] = (b[i] - dot(&ri[first[i]..i], &b[first[i]..i])) * ri[i];
    }
    // L^T x = y, column by column.
    for i in (0..n).rev() {
        let ri = &a[i * stride..i * stride + i + 1];
        let xi = b[i] * ri[i];
        b[i] = xi;
        for (bk, l) in b[first[i]..i].iter_mut().zip(&ri[first[i]..i]) {
            *bk -= l * xi;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// Both paths (fixed size and general) against nalgebra's Cholesky solve of a random SPD
    /// matrix `B B^T + n I`, stored with padded rows.
    #[test]
    fn solves_spd_systems_of_every_size() {
        for n in [1, 2, 5, 9, 16, 17, 23] {
            let stride = n + 3;
            let b = DMatrix::from_fn(n, n, |i, j| (((i * 31 + j * 17) % 23) as f64 - 11.0) / 7.0);
            let m = &b * b.transpose() + DMatrix::identity(n, n) * n as f64;
            let rhs: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let want = m
                .clone()
                .cholesky()
                .unwrap()
                .solve(&nalgebra::DVector::from_vec(rhs.clone()));
            let mut a = vec![f64::NAN; n * stride];
            for i in 0..n {
                for k in 0..=i {
                    a[i * stride + k] = m[(i, k)];
                }
            }
            let mut x = rhs;
            assert!(solve(&mut a, stride, &mut x, n), "n = {n}");
            for i in 0..n {
                // Well-conditioned (eigenvalues in [n, ~3n]): a few ulps of the solution.
                assert!((x[i] - want[i]).abs() < 1e-13, "n = {n}, x[{i}]");
            }
        }
    }

    /// The envelope solve against nalgebra's on a banded SPD matrix with rows of different
    /// widths (entries left of each row's envelope are garbage: they must not be read).
    #[test]
    fn the_envelope_solve_equals_the_dense_one() {
        let n = 23;
        let first: Vec<usize> = (0..n)
            .map(|i: usize| i.saturating_sub(1 + (i * 7) % 5))
            .collect();
        let m = DMatrix::from_fn(n, n, |i, j| {
            let (hi, lo) = (i.max(j), i.min(j));
            if i == j {
                6.0 + (i % 3) as f64
            } else if lo >= first[hi] {
                (((i * 13 + j * 5) % 11) as f64 - 5.0) / 10.0
            } else {
                0.0
            }
        });
        let rhs: Vec<f64> = (0..n).map(|i| (i as f64 * 0.61).cos()).collect();
        let want = m
            .clone()
            .cholesky()
            .unwrap()
            .solve(&nalgebra::DVector::from_vec(rhs.clone()));
        let stride = n + 1;
        let mut a = vec![f64::NAN; n * stride];
        for i in 0..n {
            for k in first[i]..=i {
                a[i * stride + k] = m[(i, k)];
            }
        }
        let mut x = rhs;
        assert!(solve_envelope(&mut a, stride, &mut x, &first));
        for i in 0..n {
            // Diagonally dominant, well conditioned: a few ulps.
            assert!(
                (x[i] - want[i]).abs() < 1e-13,
                "x[{i}] {} vs {}",
                x[i],
                want[i]
            );
        }
    }

    #[test]
    fn rejects_indefinite_matrices() {
        for n in [2, 20] {
            let mut a = vec![0.0; n * n];
            for i in 0..n {
                a[i * n + i] = if i == n - 1 { -1.0 } else { 1.0 };
            }
            assert!(!solve(&mut a, n, &mut vec![1.0; n], n));
        }
    }
}
