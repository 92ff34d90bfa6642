//! `vbi run`: drive a vehicle over a viaduct and print the DAF of every span and the VAF.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use kane_core::StaticLoads;

use super::CliError;
use super::args::whole;
use kane_core::digits::Sig;
use vbi_solver::bridge::profile::{IsoClass, parse_surface};
use vbi_solver::crossing::response::StaticMethod;
use vbi_solver::crossing::scenario::{Scenario, ScenarioRun};

/// Arguments of `vbi run`. Without options: the embedded default scenario (B-double, 15 spans
/// of 28 m, 100 km/h, hog L/400, smooth road).
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (RON); command-line options override its fields.
    #[arg(long, value_name = "FILE.ron")]
    scenario: Option<PathBuf>,
    /// Built-in vehicle name or vehicle RON file.
    #[arg(long, value_name = "NAME|FILE.ron")]
    vehicle: Option<String>,
    /// Number of equal spans.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole::<usize>)]
    spans: Option<usize>,
    /// Span length, m.
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    span_length_m: Option<f64>,
    /// Speed, km/h.
    #[arg(long, value_name = "V", allow_negative_numbers = true)]
    speed_kmh: Option<f64>,
    /// Upward hog at midspan, mm (default L/400).
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    hog_mm: Option<f64>,
    /// Road roughness: `none` or an ISO 8608 class A..H.
    #[arg(long, value_name = "none|A..H")]
    roughness: Option<Surface>,
    /// Seed of the roughness realizations (needs a rough road).
    #[arg(long, value_name = "S", allow_negative_numbers = true, value_parser = whole::<u64>)]
    seed: Option<u64>,
    /// Bridge damping ratio (every mode).
    #[arg(long, value_name = "Z", allow_negative_numbers = true)]
    damping_ratio: Option<f64>,
    /// Modes per span.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole::<usize>)]
    modes: Option<usize>,
    /// Time step, s (default: min(1/20 of the period of the governing frequency, 1 ms)).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    dt: Option<f64>,
    /// Static wheel loads: `given` (the model's axle loads, paper Table 1) or `equilibrium`
    /// (any case); default: the vehicle's own choice.
    #[arg(long, value_name = "given|equilibrium")]
    static_loads: Option<StaticLoads>,
    /// Static response and matching recovery: `exact` (influence lines + mode acceleration,
    /// default) or `modal` (mode displacement with the retained modes).
    #[arg(long, value_name = "exact|modal")]
    r#static: Option<StaticMethod>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Write time histories to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    history: Option<PathBuf>,
}

/// A road surface on the command line: `none` or an ISO 8608 class (parsed by the library).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Surface(pub(crate) Option<IsoClass>);

impl std::str::FromStr for Surface {
    type Err = kane_core::parse::ParseChoiceError;
    fn from_str(s: &str) -> Result<Surface, Self::Err> {
        parse_surface(s).map(Surface)
    }
}

impl RunArgs {
    /// The scenario: file (or embedded default) with the options applied on top, validated.
    /// An option that the scenario would ignore, or that would silently drop a field the
    /// scenario sets, is refused with both named: what runs is what the user wrote.
    pub fn scenario(&self) -> Result<Scenario, CliError> {
        let mut s = match &self.scenario {
            Some(p) => {
                let text = vbi_solver::files::read_text(
                    p,
                    "scenario",
                    vbi_solver::files::MAX_DESCRIPTION_BYTES,
                )?;
                Scenario::from_ron(&text)?
            }
            None => Scenario::default(),
        };
        self.refuse_conflicts(&s)?;
        if let Some(v) = &self.vehicle {
            s.vehicle = v.clone();
        }
        if let Some(n) = self.spans {
            s.spans = n;
        }
        if let Some(l) = self.span_length_m {
            s.span_length_m = l;
        }
        if let Some(v) = self.speed_kmh {
            s.speed_kmh = v;
        }
        if let Some(h) = self.hog_mm {
            s.hog_mm = Some(h);
        }
        if let Some(Surface(r)) = self.roughness {
            s.roughness = r;
        }
        if let Some(v) = self.seed {
            if s.roughness.is_none() {
                return Err(CliError::Input(
                    "option `--seed` has no effect on a smooth road: give `--roughness A..H` \
                     or a scenario with `roughness`"
                        .into(),
                ));
            }
            s.seed = v;
        }
        if let Some(z) = self.damping_ratio {
            s.damping_ratio = z;
        }
        if let Some(n) = self.modes {
            s.modes = n;
        }
        if let Some(dt) = self.dt {
            s.dt_s = Some(dt);
        }
        if let Some(l) = self.static_loads {
            s.static_loads = Some(l);
        }
        if let Some(m) = self.r#static {
            s.static_method = m;
        }
        s.validate()?;
        Ok(s)
    }

    /// Options that a field of the scenario file would override, or that would have to drop
    /// it: the scenario's span list against `--spans`/`--span-length-m`, its damping model
    /// against `--damping-ratio`, its hog table against `--hog-mm`.
    fn refuse_conflicts(&self, s: &Scenario) -> Result<(), CliError> {
        let conflict = |option: &str, value: String, field: &str, set: String| {
            CliError::Input(format!(
                "option `--{option}` {value} conflicts with the scenario's `{field}` {set}: \
                 one would silently override the other, so give only one"
            ))
        };
        if let Some(list) = &s.span_lengths_m {
            let set = format!(
                "[{}]",
                list.iter()
                    .map(|l| Sig(*l).to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            if let Some(n) = self.spans {
                return Err(conflict("spans", n.to_string(), "span_lengths_m", set));
            }
            if let Some(l) = self.span_length_m {
                return Err(conflict(
                    "span-length-m",
                    Sig(l).to_string(),
                    "span_lengths_m",
                    set,
                ));
            }
        }
        if let (Some(z), Some(d)) = (self.damping_ratio, &s.damping) {
            return Err(conflict(
                "damping-ratio",
                Sig(z).to_string(),
                "damping",
                format!("{d:?}"),
            ));
        }
        if let (Some(h), Some(p)) = (self.hog_mm, &s.hog_csv) {
            return Err(conflict(
                "hog-mm",
                Sig(h).to_string(),
                "hog_csv",
                format!("`{}`", p.display()),
            ));
        }
        Ok(())
    }
}

/// `vbi run`.
pub(crate) fn run(args: RunArgs) -> Result<(), CliError> {
    let ScenarioRun {
        scenario: s,
        crossing: main,
        single_span_daf: single,
        vaf,
        warnings,
    } = args.scenario()?.run(args.history.is_some())?;
    {
        // Ignoring errors: `eprintln!` panics on a closed stderr.
        let mut err = std::io::stderr().lock();
        for w in &warnings {
            let _ = writeln!(err, "warning: {w}");
        }
    }
    if let (Some(path), Some(h)) = (&args.history, &main.history) {
        let f = std::fs::File::create(path).map_err(|source| CliError::Write {
            path: path.display().to_string(),
            source,
        })?;
        let mut w = std::io::BufWriter::new(f);
        h.write_csv(&mut w)?;
    }
    let mut out = std::io::stdout().lock();
    if args.json {
        let json = serde_json::json!({
            "scenario": s,
            "dt_s": main.dt,
            "steps": main.steps,
            "spans": main.span_results,
            "single_span_daf": single,
            "vaf": vaf,
            "warnings": warnings,
        });
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&json).map_err(std::io::Error::other)?
        )?;
    } else {
        writeln!(
            out,
            "# {} over {} span(s) at {} km/h, hog {}, roughness {}, damping {}, {} modes, dt {:.3e} s, static {:?}, loads {:?}",
            s.vehicle,
            s.lengths().len(),
            s.speed_kmh,
            s.hog_mm.map_or("L/400".to_string(), |h| format!("{h} mm")),
            s.roughness
                .map_or("none".to_string(), |c| format!("{c:?} (seed {})", s.seed)),
            s.damping
                .as_ref()
                .map_or(format!("{}", s.damping_ratio), |d| format!("{d:?}")),
            s.modes,
            main.dt,
            s.static_method,
            s.resolved_static_loads()?,
        )?;
        writeln!(out, "span  DAF     DAF_defl  M_total_kNm  M_static_kNm")?;
        for r in &main.span_results {
            writeln!(
                out,
                "{:>4}  {:.4}  {:.4}    {:>11.1}  {:>12.1}",
                r.index,
                r.daf,
                r.daf_deflection,
                r.max_total_moment_nm / 1e3,
                r.max_static_moment_nm / 1e3
            )?;
        }
        writeln!(out, "single-span DAF {single:.4}; VAF {vaf:.4}")?;
    }
    Ok(())
}
