//! The modal file of `bridge: Modal(file: "modes.csv")`: frequencies, modal masses, optional
//! damping ratios and mode shapes sampled along the deck, as another finite-element program
//! exports them (docs/modal-files.md).
//!
//! ```text
//! # any comment line
//! frequency_hz,3.646,5.694
//! modal_mass_kg,1,1                 (optional; shapes are divided by sqrt of it)
//! damping_ratio,0.005,0.005         (optional; else the scenario's damping)
//! x_m,phi_1,phi_2,slope_1,slope_2,moment_1,moment_2
//! 0,0,0,0.00189,0.0019,0,0
//! ...
//! ```
//!
//! `x_m` runs from the first support (0) to the end of the last span, increasing. `slope_j`
//! (d phi_j / dx) and `moment_j` (EI phi_j'', N m per modal unit, sagging positive for upward
//! `phi`) are optional: without slopes they are taken from the three-point derivative of the
//! samples (second order in the spacing), without moments from the spans' EI times the
//! three-point curvature (first order on an uneven grid). Exporters that have them should give
//! them: the crossing is then the exporter's model to round-off.
//!
//! A deck that twists gives its shapes along several wheel tracks: each shape and slope column
//! names its track's lateral position, `phi_j@y` (m from the deck's centre line, positive to
//! the left), one group of `n` columns per track in increasing `y`, the slopes (if any) in the
//! same groups, then the moments of the whole section (`moment_j`, one per mode):
//!
//! ```text
//! x_m,phi_1@-3.5,phi_2@-3.5,phi_1@3.5,phi_2@3.5,moment_1,moment_2
//! ```
//!
//! A wheel between two tracks takes the linear interpolant of their shapes (a cross-section
//! that stays straight between them); wheels outside the outermost tracks are refused.

use kane_core::digits::Sig;

use crate::bridge::block::SampledModes;
use crate::bridge::span::Span;
use crate::bridge::viaduct::{Viaduct, ViaductError};

/// Largest modal file read, bytes (1000 modes at 10 000 nodes in full precision is ~200 MB;
/// a bridge model needs far less).
pub const MAX_MODAL_FILE_BYTES: u64 = 64 << 20;

/// What is wrong with a modal file, with its place.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModalFileError {
    /// A cell or row at a line (1-based) and column (1-based, 0 for the whole line).
    #[error("line {line}, column {column}: {reason}")]
    At {
        /// Line, 1-based.
        line: usize,
        /// Column, 1-based (0: the line).
        column: usize,
        /// What is wrong.
        reason: String,
    },
    /// Something missing from the whole file.
    #[error("{0}")]
    Missing(String),
    /// The shapes do not fit the scenario's spans.
    #[error(transparent)]
    Viaduct(#[from] ViaductError),
}

/// A parsed modal file.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalFile {
    /// Natural frequencies, Hz.
    pub frequency_hz: Vec<f64>,
    /// Damping ratios, if given.
    pub damping_ratio: Option<Vec<f64>>,
    /// Node positions, m.
    pub x: Vec<f64>,
    /// Lateral positions of the wheel tracks, m (empty: one line of shapes).
    pub tracks: Vec<f64>,
    /// Mass-normalized shapes, slopes and moments if given, node-major (`[n * modes + j]`);
    /// shapes and slopes with tracks track-major (`[(t * nodes + n) * modes + j]`).
    pub w: Vec<f64>,
    /// Slopes, if given.
    pub slope: Option<Vec<f64>>,
    /// Moments, if given.
    pub moment: Option<Vec<f64>>,
}

fn at(line: usize, column: usize, reason: impl Into<String>) -> ModalFileError {
    ModalFileError::At {
        line,
        column,
        reason: reason.into(),
    }
}

fn number(cell: &str, line: usize, column: usize) -> Result<f64, ModalFileError> {
    let v: f64 = cell
        .trim()
        .parse()
        .map_err(|_| at(line, column, format!("`{}` is not a number", cell.trim())))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(at(line, column, format!("{v} is not finite")))
    }
}

impl ModalFile {
    /// Parse the text of a modal file.
    pub fn parse(text: &str) -> Result<ModalFile, ModalFileError> {
        let mut freq: Option<Vec<f64>> = None;
        let mut mass: Option<Vec<f64>> = None;
        let mut damping: Option<Vec<f64>> = None;
        // Once the header is read: modes, slopes and moments given, row width.
        let mut header: Option<(usize, bool, bool, usize)> = None;
        let mut tracks: Vec<f64> = Vec::new();
        let (mut x, mut rows): (Vec<f64>, Vec<Vec<f64>>) = (Vec::new(), Vec::new());
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let l = raw.trim();
            if l.is_empty() || l.starts_with('#') {
                continue;
            }
            let cells: Vec<&str> = l.split(',').collect();
            let key = cells[0].trim();
            if let Some((_, _, _, width)) = header {
                if cells.len() != width {
                    return Err(at(
                        line,
                        0,
                        format!("{} columns, the header has {width}", cells.len()),
                    ));
                }
                let v: Vec<f64> = cells
                    .iter()
                    .enumerate()
                    .map(|(c, s)| number(s, line, c + 1))
                    .collect::<Result<_, _>>()?;
                if let Some(&last) = x.last()
                    && v[0] <= last
                {
                    return Err(at(
                        line,
                        1,
                        format!(
                            "x_m = {} does not increase (previous {})",
                            Sig(v[0]),
                            Sig(last)
                        ),
                    ));
                }
                x.push(v[0]);
                rows.push(v[1..].to_vec());
                continue;
            }
            let values = |what: &str| -> Result<Vec<f64>, ModalFileError> {
                if cells.len() < 2 {
                    return Err(at(line, 2, format!("`{what}` needs one value per mode")));
                }
                cells[1..]
                    .iter()
                    .enumerate()
                    .map(|(c, s)| number(s, line, c + 2))
                    .collect()
            };
            match key {
                "frequency_hz" => {
                    let f = values(key)?;
                    for (c, &v) in f.iter().enumerate() {
                        if v <= 0.0 {
                            return Err(at(line, c + 2, "a frequency must be positive"));
                        }
                        if c > 0 && v < f[c - 1] {
                            return Err(at(line, c + 2, "frequencies must not decrease"));
                        }
                    }
                    freq = Some(f);
                }
                "modal_mass_kg" => {
                    let m = values(key)?;
                    if let Some(c) = m.iter().position(|&v| v <= 0.0) {
                        return Err(at(line, c + 2, "a modal mass must be positive"));
                    }
                    mass = Some(m);
                }
                "damping_ratio" => {
                    let d = values(key)?;
                    if let Some(c) = d.iter().position(|&v| !(0.0..1.0).contains(&v)) {
                        return Err(at(line, c + 2, "a damping ratio must lie in [0, 1)"));
                    }
                    damping = Some(d);
                }
                "x_m" => {
                    let n = freq.as_ref().map(Vec::len).ok_or_else(|| {
                        at(
                            line,
                            1,
                            "the `frequency_hz` row must come before the header",
                        )
                    })?;
                    let names: Vec<&str> = cells.iter().map(|c| c.trim()).collect();
                    tracks = header_tracks(&names, n, line)?;
                    let k = tracks.len().max(1);
                    let want = |prefix: &str, from: usize, y: Option<f64>| {
                        expect_group(&names, prefix, from, n, y, line)
                    };
                    if tracks.is_empty() {
                        if !want("phi_", 1, None)? {
                            return Err(at(line, 2, format!("expected `phi_1` .. `phi_{n}`")));
                        }
                    } else {
                        for (t, &y) in tracks.iter().enumerate() {
                            want("phi_", 1 + t * n, Some(y))?;
                        }
                    }
                    let mut slopes = true;
                    for t in 0..k {
                        let y = tracks.get(t).copied();
                        let got = want("slope_", 1 + (k + t) * n, y)?;
                        if !got && t == 0 {
                            slopes = false;
                            break;
                        }
                        if !got {
                            return Err(at(
                                line,
                                1 + (k + t) * n + 1,
                                format!("expected the slopes along every track ({k})"),
                            ));
                        }
                    }
                    let moments = want("moment_", 1 + n * k * (1 + slopes as usize), None)?;
                    let width = 1 + n * (k * (1 + slopes as usize) + moments as usize);
                    if names.len() != width {
                        return Err(at(
                            line,
                            width + 1,
                            format!(
                                "unexpected column `{}` (phi_, then optional slope_ and moment_ \
                                 columns, {n} each{})",
                                names.get(width).unwrap_or(&""),
                                if tracks.is_empty() { "" } else { " per track" }
                            ),
                        ));
                    }
                    header = Some((n, slopes, moments, width));
                }
                other => {
                    return Err(at(
                        line,
                        1,
                        format!(
                            "unknown row `{other}`: expected `frequency_hz`, `modal_mass_kg`, \
                             `damping_ratio` or the `x_m,phi_1,...` header"
                        ),
                    ));
                }
            }
            let n = freq.as_ref().map_or(0, Vec::len);
            for (what, v) in [("modal_mass_kg", &mass), ("damping_ratio", &damping)] {
                if let Some(v) = v
                    && freq.is_some()
                    && v.len() != n
                {
                    return Err(at(
                        line,
                        0,
                        format!("`{what}` has {} values for {n} frequencies", v.len()),
                    ));
                }
            }
        }
        let freq = freq.ok_or_else(|| ModalFileError::Missing("no `frequency_hz` row".into()))?;
        let (n, slopes, moments, _) =
            header.ok_or_else(|| ModalFileError::Missing("no `x_m,phi_1,...` header".into()))?;
        if x.len() < 2 {
            return Err(ModalFileError::Missing(
                "fewer than two rows of shapes".into(),
            ));
        }
        let scale: Vec<f64> = match &mass {
            Some(m) => m.iter().map(|v| 1.0 / v.sqrt()).collect(),
            None => vec![1.0; n],
        };
        let nn = x.len();
        let nt = tracks.len().max(1);
        let mut w = vec![0.0; nt * nn * n];
        let mut sl = slopes.then(|| vec![0.0; nt * nn * n]);
        let mut mo = moments.then(|| vec![0.0; nn * n]);
        for (k, r) in rows.iter().enumerate() {
            for j in 0..n {
                for t in 0..nt {
                    let at = (t * nn + k) * n + j;
                    w[at] = r[t * n + j] * scale[j];
                    if let Some(s) = sl.as_mut() {
                        s[at] = r[(nt + t) * n + j] * scale[j];
                    }
                }
                if let Some(m) = mo.as_mut() {
                    m[k * n + j] = r[n * nt * (1 + slopes as usize) + j] * scale[j];
                }
            }
        }
        Ok(ModalFile {
            frequency_hz: freq,
            damping_ratio: damping,
            x,
            tracks,
            w,
            slope: sl,
            moment: mo,
        })
    }

    /// Number of modes.
    pub fn modes(&self) -> usize {
        self.frequency_hz.len()
    }

    /// The viaduct of these modes over `spans` (their lengths and rigidities; damping from the
    /// file, else from the first span's damping model at each mode's frequency).
    pub fn viaduct(
        &self,
        spans: &[Span],
        approach_m: f64,
        departure_m: f64,
    ) -> Result<Viaduct, ModalFileError> {
        let n = self.modes();
        let nn = self.x.len();
        let omega: Vec<f64> = self
            .frequency_hz
            .iter()
            .map(|f| 2.0 * std::f64::consts::PI * f)
            .collect();
        let zeta = match &self.damping_ratio {
            Some(d) => d.clone(),
            None => omega
                .iter()
                .enumerate()
                .map(|(j, &w)| spans[0].damping.ratio(j + 1, w))
                .collect(),
        };
        let nt = self.tracks.len().max(1);
        let slope = match &self.slope {
            Some(s) => s.clone(),
            None => {
                let mut s = vec![0.0; nt * nn * n];
                for t in 0..nt {
                    let w = &self.w[t * nn * n..(t + 1) * nn * n];
                    for k in 0..nn {
                        let d = three_point(&self.x, k);
                        for j in 0..n {
                            s[(t * nn + k) * n + j] = d.1.0 * w[d.0[0] * n + j]
                                + d.1.1 * w[d.0[1] * n + j]
                                + d.1.2 * w[d.0[2] * n + j];
                        }
                    }
                }
                s
            }
        };
        // The centre line's shapes (the moments' curvature): between the tracks around y = 0.
        let centre: Vec<f64> = match self.tracks.len() {
            0 | 1 => self.w[..nn * n].to_vec(),
            _ => {
                let probe = SampledModes {
                    x: self.x.clone(),
                    modes: n,
                    tracks: self.tracks.clone(),
                    w: Vec::new(),
                    slope: Vec::new(),
                    moment: Vec::new(),
                };
                let (t, l) = probe.track_weights(0.0).expect("two tracks");
                (0..nn * n)
                    .map(|i| (1.0 - l) * self.w[t * nn * n + i] + l * self.w[(t + 1) * nn * n + i])
                    .collect()
            }
        };
        let moment = match &self.moment {
            Some(m) => m.clone(),
            None => {
                let mut m = vec![0.0; nn * n];
                let mut bounds = vec![0.0];
                for s in spans {
                    bounds.push(bounds.last().unwrap() + s.length_m);
                }
                for k in 0..nn {
                    let (idx, c) = curvature(&self.x, k);
                    let span = bounds[1..]
                        .partition_point(|&b| b < self.x[k])
                        .min(spans.len() - 1);
                    let ei = spans[span].flexural_rigidity;
                    for j in 0..n {
                        m[k * n + j] = ei
                            * (c.0 * centre[idx[0] * n + j]
                                + c.1 * centre[idx[1] * n + j]
                                + c.2 * centre[idx[2] * n + j]);
                    }
                }
                m
            }
        };
        let shapes = SampledModes {
            x: self.x.clone(),
            modes: n,
            tracks: if self.tracks.len() >= 2 {
                self.tracks.clone()
            } else {
                Vec::new()
            },
            w: if self.tracks.len() == 1 {
                self.w[..nn * n].to_vec()
            } else {
                self.w.clone()
            },
            slope,
            moment,
        };
        Ok(Viaduct::modal(
            spans,
            shapes,
            omega,
            zeta,
            approach_m,
            departure_m,
        )?)
    }
}

/// The lateral positions of the wheel tracks a header names (`phi_1@y` columns, one group of
/// `n` per track), increasing; empty for a header without tracks (`phi_1`).
fn header_tracks(names: &[&str], n: usize, line: usize) -> Result<Vec<f64>, ModalFileError> {
    let mut tracks: Vec<f64> = Vec::new();
    let mut c = 1;
    while let Some(name) = names.get(c).filter(|s| s.starts_with("phi_")) {
        let Some((_, y)) = name.split_once('@') else {
            if tracks.is_empty() {
                return Ok(tracks);
            }
            return Err(at(
                line,
                c + 1,
                format!("`{name}` names no track (`phi_j@y`)"),
            ));
        };
        let y: f64 = y
            .trim()
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| {
                at(
                    line,
                    c + 1,
                    format!("`{y}` in `{name}` is not a lateral position"),
                )
            })?;
        if let Some(&last) = tracks.last()
            && y <= last
        {
            return Err(at(
                line,
                c + 1,
                format!(
                    "track {} m does not increase (previous {} m)",
                    Sig(y),
                    Sig(last)
                ),
            ));
        }
        tracks.push(y);
        c += n;
    }
    Ok(tracks)
}

/// Whether the `n` columns of `names` from `from` are `prefix1..prefix{n}`, each with `@y`
/// when `y` is given; an error at the first that differs once the group has begun.
fn expect_group(
    names: &[&str],
    prefix: &str,
    from: usize,
    n: usize,
    y: Option<f64>,
    line: usize,
) -> Result<bool, ModalFileError> {
    if names.len() < from + n || !names[from].starts_with(prefix) {
        return Ok(false);
    }
    for j in 0..n {
        let name = names[from + j];
        let (base, track) = match name.split_once('@') {
            Some((b, t)) => (b, t.trim().parse::<f64>().ok()),
            None => (name, None),
        };
        let ok = base == format!("{prefix}{}", j + 1)
            && match y {
                Some(y) => track == Some(y),
                None => !name.contains('@'),
            };
        if !ok {
            let expect = match y {
                Some(y) => format!("{prefix}{}@{}", j + 1, y),
                None => format!("{prefix}{}", j + 1),
            };
            return Err(at(
                line,
                from + j + 1,
                format!("expected `{expect}`, found `{name}`"),
            ));
        }
    }
    Ok(true)
}

/// The three nodes around node `k` (inward at the ends).
fn around(n: usize, k: usize) -> [usize; 3] {
    let c = k.clamp(1, n - 2);
    [c - 1, c, c + 1]
}

/// Weights of the first derivative at node `k` by the parabola through three nodes.
fn three_point(x: &[f64], k: usize) -> ([usize; 3], (f64, f64, f64)) {
    if x.len() == 2 {
        let d = 1.0 / (x[1] - x[0]);
        return ([0, 1, 1], (-d, d, 0.0));
    }
    let i = around(x.len(), k);
    let (x0, x1, x2, t) = (x[i[0]], x[i[1]], x[i[2]], x[k]);
    // Derivatives of the Lagrange basis at t.
    let l0 = ((t - x1) + (t - x2)) / ((x0 - x1) * (x0 - x2));
    let l1 = ((t - x0) + (t - x2)) / ((x1 - x0) * (x1 - x2));
    let l2 = ((t - x0) + (t - x1)) / ((x2 - x0) * (x2 - x1));
    (i, (l0, l1, l2))
}

/// Weights of the second derivative at node `k` by the parabola through three nodes.
fn curvature(x: &[f64], k: usize) -> ([usize; 3], (f64, f64, f64)) {
    if x.len() == 2 {
        return ([0, 1, 1], (0.0, 0.0, 0.0));
    }
    let i = around(x.len(), k);
    let (x0, x1, x2) = (x[i[0]], x[i[1]], x[i[2]]);
    (
        i,
        (
            2.0 / ((x0 - x1) * (x0 - x2)),
            2.0 / ((x1 - x0) * (x1 - x2)),
            2.0 / ((x2 - x0) * (x2 - x1)),
        ),
    )
}

/// The modal file of a viaduct's sampled block (with slopes and moments): what
/// `vbi bridge modes --csv` writes. `None` for a viaduct of simple spans, whose modes are
/// closed forms per span, not one block.
pub fn export(viaduct: &Viaduct) -> Option<String> {
    let [blk] = viaduct.blocks.as_slice() else {
        return None;
    };
    let crate::bridge::block::BlockShape::Sampled(m) = &blk.shape else {
        return None;
    };
    let n = m.modes;
    let join = |v: &mut dyn Iterator<Item = String>| v.collect::<Vec<_>>().join(",");
    let mut out = String::from(
        "# kane-vbi modal file: frequencies, then mass-normalized shapes, slopes and moments\n",
    );
    out += &format!(
        "frequency_hz,{}\n",
        join(&mut (0..n).map(|j| format!("{:e}", blk.frequency_hz(j + 1))))
    );
    out += &format!(
        "damping_ratio,{}\n",
        join(&mut blk.zeta.iter().map(|z| format!("{z:e}")))
    );
    // One group of shape and slope columns per track (one group without tracks).
    let tracks: Vec<Option<f64>> = match m.tracks.len() {
        0 | 1 => vec![None],
        _ => m.tracks.iter().map(|&y| Some(y)).collect(),
    };
    let names = |p: &'static str, y: Option<f64>| {
        (1..=n).map(move |j| match y {
            Some(y) => format!("{p}{j}@{y}"),
            None => format!("{p}{j}"),
        })
    };
    let mut header: Vec<String> = Vec::new();
    for p in ["phi_", "slope_"] {
        for &y in &tracks {
            header.extend(names(p, y));
        }
    }
    header.extend(names("moment_", None));
    out += &format!("x_m,{}\n", header.join(","));
    let nn = m.x.len();
    for (k, x) in m.x.iter().enumerate() {
        let mut row: Vec<f64> = Vec::new();
        for v in [&m.w, &m.slope] {
            for t in 0..tracks.len() {
                let r = (t * nn + k) * n..(t * nn + k + 1) * n;
                row.extend(&v[r]);
            }
        }
        row.extend(&m.moment[k * n..(k + 1) * n]);
        out += &format!(
            "{x:e},{}\n",
            join(&mut row.iter().map(|v| format!("{v:e}")))
        );
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_the_line_and_column() {
        let cases = [
            (
                "x_m,phi_1\n0,0\n",
                "line 1, column 1: the `frequency_hz` row must come",
            ),
            (
                "frequency_hz,1,-2\n",
                "line 1, column 3: a frequency must be positive",
            ),
            (
                "frequency_hz,1\nx_m,phi_2\n",
                "line 2, column 2: expected `phi_1`",
            ),
            (
                "frequency_hz,1\nx_m,phi_1\n0,0\n1,zz\n",
                "line 4, column 2: `zz` is not a number",
            ),
            (
                "frequency_hz,1\nx_m,phi_1\n0,0\n0,1\n",
                "line 4, column 1: x_m = 0 does not increase",
            ),
            (
                "frequency_hz,1\nx_m,phi_1\n0,0\n1\n",
                "line 4, column 0: 1 columns",
            ),
            (
                "frequency_hz,1\nwhat,1\n",
                "line 2, column 1: unknown row `what`",
            ),
            (
                "frequency_hz,1,2\nmodal_mass_kg,1\n",
                "line 2, column 0: `modal_mass_kg` has 1",
            ),
            ("frequency_hz,1\n", "no `x_m,phi_1,...` header"),
        ];
        for (text, want) in cases {
            let e = ModalFile::parse(text).unwrap_err().to_string();
            assert!(e.starts_with(want), "{text:?}: {e}");
        }
    }

    /// Samples that do not run from the first support to the last are refused with their
    /// own first and last positions, unrounded. (A defect found by trying it: a first `x_m`
    /// of -1 read "sampled over 0..40 m, but the spans cover 0..40 m".)
    #[test]
    fn samples_off_the_supports_are_refused_with_their_positions() {
        let span = Span {
            length_m: 20.0,
            mass_per_length: 1.0e4,
            flexural_rigidity: 1.0e10,
            modes: 1,
            damping: crate::bridge::span::Damping::Ratio(0.0),
        };
        let file = |x: [f64; 3]| {
            format!(
                "frequency_hz,5\nx_m,phi_1\n{},0\n{},0.01\n{},0\n",
                x[0], x[1], x[2]
            )
        };
        for (x, want) in [
            ([-1.0, 20.0, 40.0], "sampled over -1..40 m"),
            ([0.5, 20.0, 40.0], "sampled over 0.5..40 m"),
            ([0.0, 20.0, 39.999], "sampled over 0..39.999 m"),
        ] {
            let m = ModalFile::parse(&file(x)).unwrap();
            let e = m
                .viaduct(&[span.clone(), span.clone()], 0.0, 0.0)
                .unwrap_err();
            let text = format!("{e}");
            assert!(
                text.contains(want) && text.contains("cover 0..40 m"),
                "{text}"
            );
        }
        let m = ModalFile::parse(&file([0.0, 20.0, 40.0])).unwrap();
        assert!(m.viaduct(&[span.clone(), span], 0.0, 0.0).is_ok());
    }

    #[test]
    fn derivatives_of_a_parabola_are_exact() {
        // The three-point formulas are exact for quadratics on any grid.
        let x = [0.0, 0.7, 1.5, 3.0];
        let f = |t: f64| 1.0 + 2.0 * t - 0.5 * t * t;
        for k in 0..4 {
            let (i, (a, b, c)) = three_point(&x, k);
            let d = a * f(x[i[0]]) + b * f(x[i[1]]) + c * f(x[i[2]]);
            assert!((d - (2.0 - x[k])).abs() < 1e-12);
            let (i, (a, b, c)) = curvature(&x, k);
            let d2 = a * f(x[i[0]]) + b * f(x[i[1]]) + c * f(x[i[2]]);
            assert!((d2 + 1.0).abs() < 1e-12);
        }
    }
}
