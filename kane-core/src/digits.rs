//! Numbers in messages: a few significant digits, never hundreds.
//!
//! `format!("{x}")` prints the shortest decimal that reads back as the same `f64`, which for
//! `5e-300` is three hundred digits. Messages show what the user set, or a limit, to four
//! significant digits: enough to recognise the value, short enough to read.

use std::fmt;

/// `x` to four significant digits: `0.001`, `28`, `1.235e+06`, `5e-300`, `inf`, `NaN`. The
/// integer part of a number below 1e6 is never rounded (`36944`, not `3.694e+04`): a mass or a
/// load reads as the user wrote it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sig(pub f64);

impl fmt::Display for Sig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if !x.is_finite() || x == 0.0 {
            return write!(f, "{x}");
        }
        let a = x.abs();
        if !(1e-4..1e6).contains(&a) {
            // Exponent form with trailing zeros of the mantissa removed.
            let s = format!("{x:.3e}");
            let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
            let m = trim_zeros(m);
            let e: i32 = e.parse().unwrap_or(0);
            return write!(f, "{m}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs());
        }
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        write!(f, "{}", trim_zeros(&format!("{x:.decimals$}")))
    }
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::Sig;

    #[test]
    fn four_significant_digits() {
        let cases = [
            (5e-300, "5e-300"),
            (0.001, "0.001"),
            (0.000_123_456, "0.0001235"),
            (28.0, "28"),
            (-80.0, "-80"),
            (100.0 / 3.0, "33.33"),
            (1_234_567.0, "1.235e+06"),
            (1e300, "1e+300"),
            (0.5, "0.5"),
            (999.96, "1000"),
            (f64::INFINITY, "inf"),
            (0.0, "0"),
        ];
        for (x, want) in cases {
            assert_eq!(Sig(x).to_string(), want, "{x}");
        }
    }
}
