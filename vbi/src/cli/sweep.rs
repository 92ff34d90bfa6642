//! `vbi sweep`: a grid of crossings from ranges on the command line or a RON study file,
//! streamed to a resumable CSV (see [`vbi_solver::study::sweep`]).

use std::path::PathBuf;

use std::io::Write;

use clap::Args;
use kane_core::StaticLoads;
use kane_core::digits::Sig;

use super::CliError;
use vbi_solver::crossing::response::StaticMethod;
use vbi_solver::crossing::scenario::{BridgeModel, Scenario};
use vbi_solver::study::sweep::{
    Shard, SweepError, SweepOptions, resolve_vehicle, sweep_with_progress,
};
use vbi_solver::study::{Study, parse_axis, parse_roughness_axis};

/// The end of `vbi sweep --help`: the RANGE syntax and examples.
const SWEEP_HELP: &str = "A RANGE is START:STOP:STEP (both ends included: 60:120:20 is 60, 80, \
100, 120; a STOP off the steps, 60:70:3, is refused), a comma list a,b,c, or one value.

Examples:
  vbi sweep --speed-kmh 60:120:10 --spans 1,5,15 --out sweep.csv
  vbi sweep --study study.ron --out big.csv --shard 1/4    # then vbi merge
  vbi sweep --bridges stock.csv --vehicle b-double,sa6 --speed-kmh 60:120:10 --out stock-daf.csv
  vbi sweep --vehicle b-double,sa6 --roughness none,B,C --realizations 20 --out mc.csv
  vbi sweep --platoon 1,2,4 --gap-m 5,20 --spans 3 --out platoon.csv
  vbi sweep --bridge simple,continuous --spans 3 --speed-kmh 60:120:20 --out girder.csv
  vbi sweep --vehicle sa6-3d --torsional-rigidity-nm2 2e10 --polar-inertia-kg-m 1e5,2e5 \
      --lane-offset-m 0,1.75 --out lanes.csv
  vbi sweep --vehicle rigid-3-walking-beam,rigid-3 --roughness B --load-sharing --out lsc.csv";

/// Arguments of `vbi sweep`. Axis options take the names of `vbi run` with values
/// `START:STOP:STEP`, `a,b,c` or one value; command-line axes replace the study file's.
#[derive(Debug, Args)]
#[command(after_help = SWEEP_HELP)]
pub struct SweepArgs {
    /// Study file (RON: `base` scenario and axes); see docs/studies.md.
    #[arg(long, value_name = "FILE.ron")]
    study: Option<PathBuf>,
    /// Base scenario file (RON), as for `vbi run`.
    #[arg(long, value_name = "FILE.ron")]
    scenario: Option<PathBuf>,
    /// Output CSV, one row per case and span; an existing file is resumed.
    #[arg(long, value_name = "FILE.csv")]
    out: PathBuf,
    /// Bridge stock: a CSV file of bridges (id, spans, lengths, properties, continuity), each
    /// crossed with the other axes; see docs/studies.md.
    #[arg(
        long,
        value_name = "FILE.csv",
        conflicts_with_all = ["spans", "span_length_m", "damping_ratio", "bridge"]
    )]
    bridges: Option<PathBuf>,
    /// Bridge models: comma list of `simple` (discontinuous simply-supported spans) and
    /// `continuous` (one girder over every support); a study file may also list modal files.
    #[arg(long, value_name = "simple,continuous")]
    bridge: Option<String>,
    /// Vehicles: comma list of built-in names or RON files.
    #[arg(long, value_name = "A,B,...")]
    vehicle: Option<String>,
    /// Numbers of spans.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    spans: Option<String>,
    /// Span lengths, m.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    span_length_m: Option<String>,
    /// Speeds, km/h.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    speed_kmh: Option<String>,
    /// Hog heights at midspan, mm (negative: a sag).
    #[arg(
        long,
        value_name = "RANGE",
        allow_hyphen_values = true,
        conflicts_with = "hog_l400"
    )]
    hog_mm: Option<String>,
    /// Hog heights as fractions of L/400.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    hog_l400: Option<String>,
    /// Roughness: comma list of `none` and ISO 8608 classes A..H.
    #[arg(long, value_name = "none,B,...")]
    roughness: Option<String>,
    /// Study seed (every realization's seed derives from it).
    #[arg(long, value_name = "S")]
    seed: Option<u64>,
    /// Roughness realizations per cell (Monte Carlo; summary in FILE.summary.csv).
    #[arg(long, value_name = "N")]
    realizations: Option<usize>,
    /// Bridge damping ratios.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    damping_ratio: Option<String>,
    /// Lane offsets of the vehicle from the deck's centre line, m (positive to the left).
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    lane_offset_m: Option<String>,
    /// Torsional rigidities GJ of the spans, N m^2 (the spans twist; with
    /// --polar-inertia-kg-m or the scenario's).
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    torsional_rigidity_nm2: Option<String>,
    /// Polar mass moments of inertia per length of the spans, kg m (with
    /// --torsional-rigidity-nm2 or the scenario's).
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    polar_inertia_kg_m: Option<String>,
    /// Also measure how each vehicle's axle groups share their load (columns lsc_max,
    /// peak_dlsc_max, load_sharing); every case then runs directly.
    #[arg(long)]
    load_sharing: bool,
    /// Also check each case's time step as `vbi run` does (crossed again at twice its step,
    /// the default step halved until two steps agree; column step_daf_change): about half
    /// again the cost.
    #[arg(long)]
    check_step: bool,
    /// Platoon sizes: each case runs that many copies of its vehicle (give --gap-m).
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    platoon: Option<String>,
    /// Platoon gaps from the rear axle of one vehicle to the front axle of the next, m.
    #[arg(long, value_name = "RANGE", allow_hyphen_values = true)]
    gap_m: Option<String>,
    /// Modes per span.
    #[arg(long, value_name = "N")]
    modes: Option<usize>,
    /// Time step, s (default: the solver's rule per case).
    #[arg(long, value_name = "S")]
    dt: Option<f64>,
    /// Static wheel loads: `given` or `equilibrium` (any case); default: each vehicle's own.
    #[arg(long, value_name = "given|equilibrium")]
    static_loads: Option<StaticLoads>,
    /// Recovery: `exact` (default) or `modal`.
    #[arg(long, value_name = "exact|modal")]
    r#static: Option<StaticMethod>,
    /// Run part K of N of the grid (whole groups); join the parts with `vbi merge`.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Worker threads, 1 to 1024 (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Record a failing case (its reason in the `error` column) and go on; exit 3 at the end
    /// if any failed. A resume retries failed cases.
    #[arg(long)]
    keep_going: bool,
    /// Drop the rows of an existing output file that this study does not define (another
    /// grid, vehicle content, shard or solver) instead of refusing the file.
    #[arg(long)]
    discard_stale: bool,
    /// No progress display.
    #[arg(long)]
    quiet: bool,
    /// Print the study as RON and the number of cases, and exit.
    #[arg(long)]
    dry_run: bool,
}

pub(super) fn read(what: &'static str, p: &std::path::Path) -> Result<String, CliError> {
    Ok(vbi_solver::files::read_text(
        p,
        what,
        vbi_solver::files::MAX_DESCRIPTION_BYTES,
    )?)
}

impl SweepArgs {
    fn study(&self) -> Result<Study, CliError> {
        let mut st = match &self.study {
            Some(p) => Study::from_ron(&read("study", p)?)?,
            None => Study::default(),
        };
        if let Some(p) = &self.scenario {
            st.base = Scenario::from_ron(&read("scenario", p)?)?;
        }
        let axis = |name: &str, v: &str| -> Result<Vec<f64>, CliError> {
            parse_axis(v).map_err(|source| CliError::Axis {
                name: name.to_string(),
                source,
            })
        };
        if let Some(p) = &self.bridges {
            st.bridges = Some(p.clone());
        }
        if let Some(v) = &self.vehicle {
            st.vehicle = v.split(',').map(|s| s.trim().to_string()).collect();
        }
        if let Some(v) = &self.bridge {
            st.bridge = v
                .split(',')
                .map(|w| {
                    w.parse::<BridgeModel>()
                        .map_err(|e| CliError::Input(format!("option `--bridge`: {e}")))
                })
                .collect::<Result<_, _>>()?;
        }
        if let Some(v) = &self.lane_offset_m {
            st.lane_offset_m = axis("lane-offset-m", v)?;
        }
        if let Some(v) = &self.torsional_rigidity_nm2 {
            st.torsional_rigidity_nm2 = axis("torsional-rigidity-nm2", v)?;
        }
        if let Some(v) = &self.polar_inertia_kg_m {
            st.polar_inertia_kg_m = axis("polar-inertia-kg-m", v)?;
        }
        if self.load_sharing {
            st.load_sharing = true;
        }
        if self.check_step {
            st.check_step = true;
        }
        let whole = |name: &str, what: &str, v: &str| -> Result<Vec<usize>, CliError> {
            axis(name, v)?
                .into_iter()
                .map(|x| {
                    if x.fract() == 0.0 && (1.0..=1e9).contains(&x) {
                        Ok(x as usize)
                    } else {
                        Err(CliError::Input(format!(
                            "option `--{name}`: {} is not a whole number of {what} (at least 1)",
                            Sig(x)
                        )))
                    }
                })
                .collect()
        };
        if let Some(v) = &self.spans {
            st.spans = whole("spans", "spans", v)?;
        }
        if let Some(v) = &self.platoon {
            st.platoon = whole("platoon", "vehicles", v)?;
        }
        if let Some(v) = &self.gap_m {
            st.gap_m = axis("gap-m", v)?;
        }
        if let Some(v) = &self.span_length_m {
            st.span_length_m = axis("span-length-m", v)?;
        }
        if let Some(v) = &self.speed_kmh {
            st.speed_kmh = axis("speed-kmh", v)?;
        }
        if let Some(v) = &self.hog_mm {
            st.hog_mm = axis("hog-mm", v)?;
            st.hog_l400.clear();
        }
        if let Some(v) = &self.hog_l400 {
            st.hog_l400 = axis("hog-l400", v)?;
            st.hog_mm.clear();
        }
        if let Some(v) = &self.roughness {
            st.roughness = parse_roughness_axis(v).map_err(|source| CliError::Axis {
                name: "roughness".into(),
                source,
            })?;
        }
        if let Some(v) = self.seed {
            st.seed = v;
        }
        if let Some(v) = self.realizations {
            st.realizations = v;
        }
        if let Some(v) = &self.damping_ratio {
            st.damping_ratio = axis("damping-ratio", v)?;
        }
        if let Some(n) = self.modes {
            st.base.modes = n;
        }
        if let Some(dt) = self.dt {
            st.base.dt_s = Some(dt);
        }
        if let Some(l) = self.static_loads {
            st.base.static_loads = Some(l);
        }
        if let Some(m) = self.r#static {
            st.base.static_method = m;
        }
        Ok(st)
    }
}

/// `vbi sweep`.
pub(crate) fn run(args: SweepArgs) -> Result<(), CliError> {
    let st = args.study()?;
    // Counted before the grid is built, so a huge grid is refused without allocating it.
    st.count()?;
    let n = st.cases()?.len();
    if args.dry_run {
        let mut out = std::io::stdout().lock();
        writeln!(out, "{}", st.to_ron())?;
        writeln!(out, "// {n} cases")?;
        return Ok(());
    }
    let opts = SweepOptions {
        out: args.out.clone(),
        shard: args.shard,
        threads: args.threads,
        max_groups: None,
        keep_going: args.keep_going,
        discard_stale: args.discard_stale,
    };
    let mut progress = crate::progress::SweepProgress::new(!args.quiet);
    let r = sweep_with_progress(&st, &opts, &resolve_vehicle, &mut progress)?;
    let file = args.out.display();
    if r.discarded_rows > 0 {
        note!(
            "warning: {file}: dropped {} rows of cases this study does not define (--discard-stale)",
            r.discarded_rows
        );
    }
    if r.rejected_rows > 0 {
        note!(
            "warning: {file}: {} rows were not valid (a corrupted value or a cut line) and their \
             cases were computed again",
            r.rejected_rows
        );
    }
    note!(
        "{file}: {} cases ({} resumed, {} computed{}) with {} crossings in {:.1} s{}",
        r.cases,
        r.resumed,
        r.computed,
        if r.failed > 0 {
            format!(", {} failed", r.failed)
        } else {
            String::new()
        },
        r.crossings,
        r.seconds,
        if r.complete { "" } else { "; incomplete" }
    );
    for w in &r.warnings {
        note!("warning: {file}: {w}");
    }
    if r.lifted_cases > 0 {
        note!(
            "warning: {file}: on {} a tyre lifted off the road (column `lift_off` names the \
             tyres, `min_tyre_force_ratio` how far the force fell): the linear model held it \
             glued, so the DAFs of {} are not those of a real vehicle (`contact: Separating` \
             lets tyres leave the road)",
            super::count(r.lifted_cases, "case"),
            if r.lifted_cases == 1 {
                "that case"
            } else {
                "those cases"
            },
        );
    }
    if r.step_failed_cases > 0 {
        note!(
            "warning: {file}: on {} the step check moved a span's DAF by more than {} \
             (column `step_daf_change`) at the step kept (the study's own `dt_s`, or the \
             default halved {} times): the step is too coarse for them; set a smaller `dt_s`",
            super::count(r.step_failed_cases, "case"),
            vbi_solver::crossing::scenario::STEP_CHECK_TOLERANCE,
            vbi_solver::crossing::scenario::MAX_STEP_HALVINGS
        );
    }
    if r.failed > 0 {
        return Err(SweepError::Failed {
            failed: r.failed,
            path: file.to_string(),
        }
        .into());
    }
    Ok(())
}
