//! Parsers of the command line's numbers of things (spans, modes, repetitions, threads,
//! seeds). The standard parser's "invalid digit found in string" does not say what is wrong
//! with `--spans 1.6`; these say it, and refuse rather than round.

use std::str::FromStr;

/// A whole number written in digits. `1.6` is refused (a count is never rounded), and so are
/// negative numbers, `1e3` and values beyond the type, each with what is wrong.
pub(crate) fn whole<T: FromStr>(s: &str) -> Result<T, String> {
    if let Ok(n) = s.parse::<T>() {
        return Ok(n);
    }
    let t = s.trim();
    Err(match t.parse::<f64>() {
        Ok(x) if x.is_nan() => "must be a whole number, not NaN".to_string(),
        Ok(x) if x < 0.0 => "must be a whole number, zero or more".to_string(),
        Ok(x) if x.is_infinite() => "must be a whole number, not infinity".to_string(),
        Ok(x) if x.fract() != 0.0 => {
            "must be a whole number (a fraction is refused, not rounded)".to_string()
        }
        Ok(x) if t.bytes().all(|b| b.is_ascii_digit()) || x >= 1.8e19 => "is too large".to_string(),
        Ok(_) => "must be written in digits, without exponent or decimal point".to_string(),
        Err(_) if t.is_empty() => "must be a whole number, not empty".to_string(),
        Err(_) => "must be a whole number".to_string(),
    })
}

/// A whole number in `lo..=hi`: the bounds say what is absurd for the option, `why` says why.
pub(crate) fn whole_in(s: &str, lo: usize, hi: usize, why: &str) -> Result<usize, String> {
    let n: usize = whole(s)?;
    if n < lo || n > hi {
        return Err(format!("must be between {lo} and {hi} ({why})"));
    }
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_are_refused_with_what_is_wrong_never_rounded() {
        assert_eq!(whole::<usize>("15"), Ok(15));
        for (s, says) in [
            ("1.6", "fraction"),
            ("2.0", "digits"),
            ("1e3", "digits"),
            ("-3", "zero or more"),
            ("NaN", "NaN"),
            ("inf", "infinity"),
            ("", "empty"),
            ("three", "whole number"),
            ("99999999999999999999999", "too large"),
            ("1e300", "too large"),
        ] {
            let e = whole::<usize>(s).unwrap_err();
            assert!(e.contains(says), "{s:?}: {e}");
        }
        assert_eq!(whole_in("5", 1, 10, "why"), Ok(5));
        let e = whole_in("0", 1, 10, "the reason").unwrap_err();
        assert_eq!(e, "must be between 1 and 10 (the reason)");
        assert!(whole_in("11", 1, 10, "why").is_err());
    }
}
