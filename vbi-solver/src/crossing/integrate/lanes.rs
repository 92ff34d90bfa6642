//! Small dense kernels on vectors padded to whole chunks of [`LANES`] values.
//!
//! The `FastStepper` step works on vectors of the size of the tyre count (about 9) and the
//! vehicle DOF count (about 13), and on blocks of about 10 modes. Loops of such variable,
//! short lengths spend most of their instructions on bounds checks, remainders and loop
//! control; padded with zeros to a multiple of four and walked in fixed chunks, each chunk is
//! a few packed multiply-adds and the accumulators stay in registers. Padding lanes hold exact
//! zeros, so they add nothing to any result. The kernels are `inline(always)` so that they are
//! compiled into the caller, including its AVX2 build.
//!
//! Every multiply-add of a sum is fused (`f64::mul_add`: one rounding, not two). In the AVX2
//! build, which the step runs where the CPU also has FMA, that is one instruction for two;
//! elsewhere it is a call to the runtime's `fma` (Rust's `compiler_builtins` libm: the
//! instruction where the CPU has it, else a software routine), correctly rounded as the
//! instruction is, so both builds give the same bits.

/// Width of a chunk: four `f64`, one AVX register or two SSE2 registers.
pub const LANES: usize = 4;

/// `n` rounded up to whole chunks.
pub fn padded(n: usize) -> usize {
    n.next_multiple_of(LANES)
}

/// Widest block of chunks whose accumulators stay in registers.
const MAX_CHUNKS: usize = 4;

/// `out += sum_j coef[j] * row_j`, where row `j` starts at `rows[j * stride]` and has (at least)
/// `out.len()` values; `out.len()` is a multiple of [`LANES`]. Walked in blocks of up to
/// [`MAX_CHUNKS`] chunks, each block summed over `j` in registers.
#[inline(always)]
pub fn add_combination(out: &mut [f64], rows: &[f64], stride: usize, coef: &[f64]) {
    debug_assert!(out.len().is_multiple_of(LANES));
    let mut lo = 0;
    while lo < out.len() {
        let chunks = ((out.len() - lo) / LANES).min(MAX_CHUNKS);
        let (o, r) = (&mut out[lo..lo + chunks * LANES], &rows[lo..]);
        match chunks {
            1 => add_combination_block::<1>(o, r, stride, coef),
            2 => add_combination_block::<2>(o, r, stride, coef),
            3 => add_combination_block::<3>(o, r, stride, coef),
            _ => add_combination_block::<MAX_CHUNKS>(o, r, stride, coef),
        }
        lo += chunks * LANES;
    }
}

/// [`add_combination`] on exactly `C` chunks.
#[inline(always)]
fn add_combination_block<const C: usize>(
    out: &mut [f64],
    rows: &[f64],
    stride: usize,
    coef: &[f64],
) {
    let mut acc = [[0.0; LANES]; C];
    for (j, &x) in coef.iter().enumerate() {
        let row = &rows[j * stride..j * stride + C * LANES];
        for c in 0..C {
            for l in 0..LANES {
                acc[c][l] = x.mul_add(row[c * LANES + l], acc[c][l]);
            }
        }
    }
    for c in 0..C {
        for l in 0..LANES {
            out[c * LANES + l] += acc[c][l];
        }
    }
}

/// The rows of a Gram block into `e` (rows `stride` apart): for every row `i` in `rows` and
/// every column `b` of the chunks from `chunks.start` to the end of row `i`'s chunk,
/// `e[i * stride + b] += sum_j x_j(i) y_j(b)` over the `m` rows of `xs` and `ys` (row `j` at
/// `j * stride`, lane `b` at `b - chunks.start`), summed from zero over `j` in order as
/// [`add_combination`] sums. Four rows by four columns at a time, the sixteen sums in registers.
#[inline(always)]
pub fn add_gram_rows(
    e: &mut [f64],
    stride: usize,
    (xs, ys): (&[f64], &[f64]),
    m: usize,
    chunks: std::ops::Range<usize>,
    rows: std::ops::Range<usize>,
) {
    debug_assert!(chunks.start.is_multiple_of(LANES) && chunks.end.is_multiple_of(LANES));
    let base = chunks.start;
    for r0 in chunks.clone().step_by(LANES) {
        for c0 in (base..=r0).step_by(LANES) {
            let mut acc = [[0.0; LANES]; LANES];
            for j in 0..m {
                let x = &xs[j * stride + r0 - base..j * stride + r0 - base + LANES];
                let y = &ys[j * stride + c0 - base..j * stride + c0 - base + LANES];
                for a in 0..LANES {
                    for q in 0..LANES {
                        acc[a][q] = x[a].mul_add(y[q], acc[a][q]);
                    }
                }
            }
            for (a, acc) in acc.iter().enumerate() {
                let i = r0 + a;
                if rows.contains(&i) {
                    let row = &mut e[i * stride + c0..i * stride + c0 + LANES];
                    for q in 0..LANES {
                        row[q] += acc[q];
                    }
                }
            }
        }
    }
}

/// `out[j] -= row_j . x` for each `j`, row `j` starting at `rows[j * stride]`; `x.len()` is a
/// multiple of [`LANES`].
#[inline(always)]
pub fn sub_products(out: &mut [f64], rows: &[f64], stride: usize, x: &[f64]) {
    debug_assert!(x.len().is_multiple_of(LANES));
    match x.len() / LANES {
        1 => sub_products_block::<1>(out, rows, stride, x),
        2 => sub_products_block::<2>(out, rows, stride, x),
        3 => sub_products_block::<3>(out, rows, stride, x),
        4 => sub_products_block::<4>(out, rows, stride, x),
        _ => {
            for (j, o) in out.iter_mut().enumerate() {
                *o -= dot(&rows[j * stride..j * stride + x.len()], x);
            }
        }
    }
}

/// [`sub_products`] with `x` of exactly `C` chunks, held in registers across the rows.
#[inline(always)]
fn sub_products_block<const C: usize>(out: &mut [f64], rows: &[f64], stride: usize, x: &[f64]) {
    let x = &x[..C * LANES];
    for (j, o) in out.iter_mut().enumerate() {
        let row = &rows[j * stride..j * stride + C * LANES];
        let mut acc = [0.0; LANES];
        for c in 0..C {
            for l in 0..LANES {
                acc[l] = row[c * LANES + l].mul_add(x[c * LANES + l], acc[l]);
            }
        }
        *o -= (acc[0] + acc[1]) + (acc[2] + acc[3]);
    }
}

/// `x . y` for equal lengths that are multiples of [`LANES`], with one accumulator per lane.
#[inline(always)]
pub fn dot(x: &[f64], y: &[f64]) -> f64 {
    debug_assert!(x.len() == y.len() && x.len().is_multiple_of(LANES));
    let mut acc = [0.0; LANES];
    for (a, b) in x.chunks_exact(LANES).zip(y.chunks_exact(LANES)) {
        for l in 0..LANES {
            acc[l] = a[l].mul_add(b[l], acc[l]);
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// Mode shapes `amp sin(j theta)` for `j = 1..=scale.len()` on `w = sin.len()` lanes (a
/// multiple of [`LANES`]), by the recurrence `sin((j+1) t) = 2 cos t sin(j t) - sin((j-1) t)`,
/// into row `j - 1` of `phi` (at `(j - 1) * stride`), and `scale[j-1]` times them into `psi`.
/// `sin`, `cos`: the lanes' phases. The recurrence of a chunk stays in registers.
#[inline(always)]
pub fn sine_series(
    phi: &mut [f64],
    psi: &mut [f64],
    stride: usize,
    scale: &[f64],
    amp: f64,
    (sin, cos): (&[f64], &[f64]),
) {
    debug_assert!(sin.len().is_multiple_of(LANES) && cos.len() == sin.len());
    for (c, (s4, c4)) in sin
        .chunks_exact(LANES)
        .zip(cos.chunks_exact(LANES))
        .enumerate()
    {
        let mut cur = [0.0; LANES];
        let mut two_cos = [0.0; LANES];
        for l in 0..LANES {
            cur[l] = s4[l];
            two_cos[l] = 2.0 * c4[l];
        }
        let mut prev = [0.0; LANES];
        for (j, &dj) in scale.iter().enumerate() {
            let o = j * stride + c * LANES;
            let (ph, ps) = (&mut phi[o..o + LANES], &mut psi[o..o + LANES]);
            let dj = dj * amp;
            for l in 0..LANES {
                ph[l] = amp * cur[l];
                ps[l] = dj * cur[l];
                let next = two_cos[l].mul_add(cur[l], -prev[l]);
                prev[l] = cur[l];
                cur[l] = next;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(m: usize, stride: usize) -> Vec<f64> {
        (0..m * stride)
            .map(|k| ((k * 7919) % 101) as f64 / 13.0 - 3.0)
            .collect()
    }

    // The kernels sum in another order (one accumulator per lane), so they agree with the plain
    // sums to a few ulps: a relative 1e-14 for sums of at most 12 terms of size ~10.
    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-14 * (1.0 + a.abs().max(b.abs()))
    }

    #[test]
    fn add_combination_equals_plain_sums() {
        for w in [4, 8, 12, 16, 20, 28] {
            add_combination_case(7, w + 4, w);
        }
    }

    fn add_combination_case(m: usize, stride: usize, w: usize) {
        let r = rows(m, stride);
        let coef: Vec<f64> = (0..m).map(|j| j as f64 * 0.5 - 1.25).collect();
        let mut out = vec![1.0; w];
        add_combination(&mut out, &r, stride, &coef);
        for l in 0..w {
            let want = 1.0 + (0..m).map(|j| coef[j] * r[j * stride + l]).sum::<f64>();
            assert!(close(out[l], want), "lane {l}: {} vs {want}", out[l]);
        }
    }

    #[test]
    fn sub_products_and_dot_equal_plain_sums() {
        for stride in [4, 8, 12, 16, 20] {
            sub_products_case(5, stride);
        }
    }

    #[test]
    fn add_gram_rows_equals_plain_sums_on_its_rows_only() {
        // A group of tyres 5..11 on the chunks 4..12 of 16 lanes, 7 modes: rows 5..11 get
        // their sums up to the end of their chunk; rows outside the group and the upper
        // chunks are untouched.
        let (stride, m) = (16, 7);
        let (xs, ys) = (rows(m, stride), rows(m, stride + 3)[3..].to_vec());
        let mut e = vec![0.5; stride * stride];
        add_gram_rows(&mut e, stride, (&xs, &ys), m, 4..12, 5..11);
        for i in 0..stride {
            for b in 0..stride {
                let inside = (5..11).contains(&i) && (4..padded(i + 1)).contains(&b);
                let want = if inside {
                    let sum: f64 = (0..m)
                        .map(|j| xs[j * stride + i - 4] * ys[j * stride + b - 4])
                        .sum();
                    0.5 + sum
                } else {
                    0.5
                };
                assert!(
                    close(e[i * stride + b], want),
                    "({i}, {b}): {} vs {want}",
                    e[i * stride + b]
                );
            }
        }
    }

    #[test]
    fn sine_series_equals_sines() {
        let theta = [0.3, 1.1, 0.0, 2.9];
        let (sin, cos): (Vec<f64>, Vec<f64>) = theta.iter().map(|t: &f64| t.sin_cos()).unzip();
        let scale = [2.0, 0.5, 3.0, 1.5, 0.25];
        let (mut phi, mut psi) = (vec![0.0; 20], vec![0.0; 20]);
        sine_series(&mut phi, &mut psi, 4, &scale, 0.7, (&sin, &cos));
        for j in 0..5 {
            for l in 0..4 {
                let want = 0.7 * ((j + 1) as f64 * theta[l]).sin();
                // The recurrence loses about one ulp per order: 1e-14 for five orders.
                assert!((phi[j * 4 + l] - want).abs() < 1e-14, "j {j} lane {l}");
                assert!(
                    (psi[j * 4 + l] - scale[j] * want).abs() < 1e-13,
                    "j {j} lane {l}"
                );
            }
        }
        // A lane that starts at sin = 0 stays exactly 0 (how lanes outside a group are kept).
        assert!((0..5).all(|j| phi[j * 4 + 2] == 0.0 && psi[j * 4 + 2] == 0.0));
    }

    fn sub_products_case(m: usize, stride: usize) {
        let r = rows(m, stride);
        let x: Vec<f64> = (0..stride).map(|l| 2.0 - l as f64 * 0.75).collect();
        let mut out = vec![0.5; m];
        sub_products(&mut out, &r, stride, &x);
        for j in 0..m {
            let want = 0.5 - (0..stride).map(|l| r[j * stride + l] * x[l]).sum::<f64>();
            assert!(close(out[j], want), "row {j}: {} vs {want}", out[j]);
        }
        assert_eq!(padded(9), 12);
        assert_eq!(padded(12), 12);
        assert_eq!(padded(0), 0);
    }
}
