//! `vbi run`: drive a vehicle over a viaduct and print the DAF of every span and the VAF.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use kane_core::StaticLoads;

use kane_core::digits::Sig;
use vbi_solver::bridge::profile::{IsoClass, RoughnessJoints, parse_surface};
use vbi_solver::bridge::span::Damping;
use vbi_solver::crossing::history::{HistoryCsv, Layout, Observer, Sample};
use vbi_solver::crossing::load_sharing::{LoadSharing, axle_sets};
use vbi_solver::crossing::response::StaticMethod;
use vbi_solver::crossing::scenario::{BridgeModel, Platoon, RunError, Scenario, ScenarioRun};
use vbi_solver::crossing::traffic::Direction;
use vbi_solver::files::AtomicFile;

use super::CliError;
use super::args::whole;
use crate::progress::CrossingProgress;

/// Arguments of `vbi run`. Without options: the embedded default scenario (B-double, 15 spans
/// of 28 m, 100 km/h, hog L/400, smooth road).
#[derive(Debug, Args)]
#[command(after_help = run_help())]
pub struct RunArgs {
    /// Scenario file (RON); command-line options override its fields.
    #[arg(long, value_name = "FILE.ron")]
    scenario: Option<PathBuf>,
    /// Built-in vehicle name or vehicle RON file.
    #[arg(long, value_name = "NAME|FILE.ron")]
    vehicle: Option<String>,
    /// Bridge model: `simple` (discontinuous simply-supported spans, the paper's) or
    /// `continuous` (one girder over every support, pinned at each); a scenario file may also
    /// name a modal file.
    #[arg(long, value_name = "simple|continuous")]
    bridge: Option<BridgeModel>,
    /// Number of equal spans.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole::<usize>)]
    spans: Option<usize>,
    /// Span length, m.
    #[arg(long, value_name = "L", allow_negative_numbers = true)]
    span_length_m: Option<f64>,
    /// Speed, km/h.
    #[arg(long, value_name = "V", allow_negative_numbers = true)]
    speed_kmh: Option<f64>,
    /// Lateral position of the vehicle's centre line, m from the deck's centre line, positive
    /// to the left (matters on a deck that twists).
    #[arg(long, value_name = "Y", allow_negative_numbers = true)]
    lane_offset_m: Option<f64>,
    /// Sections, m from the first support, where the run also reports the extreme moments,
    /// shears, deflections and accelerations with their DAF, and every support's reaction
    /// (the scenario's `sections_m`; also history columns).
    #[arg(long, value_name = "X,Y,...", allow_hyphen_values = true)]
    sections_m: Option<String>,
    /// Upward hog at midspan, mm (default L/400).
    #[arg(long, value_name = "H", allow_negative_numbers = true)]
    hog_mm: Option<f64>,
    /// Road roughness: `none` or an ISO 8608 class A..H.
    #[arg(long, value_name = "none|A..H")]
    roughness: Option<Surface>,
    /// How the roughness meets the supports: `continuous` (one road along the viaduct,
    /// default) or `independent` (a new realization on every span: a step at every joint).
    #[arg(long, value_name = "continuous|independent")]
    roughness_joints: Option<RoughnessJoints>,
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
    /// Also measure how each axle group (a walking beam, or a unit's axles of one role)
    /// shares its load: the load-sharing coefficient and its dynamic peak per axle.
    #[arg(long)]
    load_sharing: bool,
    /// Write time histories to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    history: Option<PathBuf>,
    /// Run N copies of the vehicle one behind the other (a platoon; give --gap-m).
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole::<usize>)]
    platoon: Option<usize>,
    /// The platoon's gap from the rear axle of one vehicle to the front axle of the next, m.
    #[arg(long, value_name = "G", allow_negative_numbers = true)]
    gap_m: Option<f64>,
}

/// The header of the text output: what a bridge engineer needs to read the table (the
/// vehicle and its gross weight, the spans, the bridge's properties and first frequency, the
/// damping in percent, the road, the step), in words rather than the scenario's enum names.
fn print_header(
    out: &mut impl Write,
    s: &Scenario,
    dt: f64,
    tyres: &[vbi_solver::crossing::response::TyreForces],
) -> Result<(), CliError> {
    let lengths = s.lengths();
    let spans = match lengths.as_slice() {
        [l] => format!("1 span of {} m", Sig(*l)),
        [l, rest @ ..] if rest.iter().all(|x| x == l) => {
            format!("{} spans of {} m", lengths.len(), Sig(*l))
        }
        _ => format!(
            "{} spans of {} m",
            lengths.len(),
            lengths
                .iter()
                .map(|l| Sig(*l).to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let gross_n: f64 = tyres.iter().map(|t| t.static_load_n).sum();
    let who = match (&s.traffic, s.platoon) {
        (Some(list), _) => format!(
            "traffic of {} vehicles ({}), gross weight {} kN ({} t),",
            list.len(),
            list.iter()
                .map(|t| format!(
                    "{} from {} m at {} km/h{}{}",
                    t.vehicle,
                    Sig(t.start_m),
                    Sig(t.speed_kmh),
                    match t.accel_ms2 {
                        0.0 => String::new(),
                        a => format!(", {} m/s^2", Sig(a)),
                    },
                    match t.direction {
                        Direction::Forward => "",
                        Direction::Backward => ", backward",
                    }
                ))
                .collect::<Vec<_>>()
                .join("; "),
            Sig(gross_n / 1e3),
            Sig(gross_n / 9.81 / 1e3),
        ),
        (None, Some(p)) if p.vehicles > 1 => format!(
            "platoon of {} x {} ({} m from rear axle to front axle), gross weight {} kN ({} t), \
             at {} km/h",
            p.vehicles,
            s.vehicle,
            Sig(p.gap_m),
            Sig(gross_n / 1e3),
            Sig(gross_n / 9.81 / 1e3),
            Sig(s.speed_kmh),
        ),
        _ => format!(
            "{}, gross weight {} kN ({} t), at {} km/h",
            s.vehicle,
            Sig(gross_n / 1e3),
            // The models' gravity, 9.81 m/s^2.
            Sig(gross_n / 9.81 / 1e3),
            Sig(s.speed_kmh),
        ),
    };
    writeln!(
        out,
        "# {who} over {spans}; hog {}; roughness {}",
        match (&s.hog_csv, s.hog_mm) {
            (Some(p), _) => format!("table `{}`", p.display()),
            (None, Some(h)) => format!("{} mm at midspan", Sig(h)),
            (None, None) => "L/400 at midspan".to_string(),
        },
        s.roughness
            .map_or("none (smooth road)".to_string(), |c| format!(
                "ISO 8608 class {c:?} (seed {}, {})",
                s.seed,
                match s.roughness_joints {
                    RoughnessJoints::Continuous => "one road continuous across the joints",
                    RoughnessJoints::Independent => "a new realization on every span",
                }
            )),
    )?;
    let viaduct = s.viaduct()?;
    let modes: usize = viaduct.blocks.iter().map(|b| b.omega.len()).sum();
    let first = viaduct.blocks.into_iter().next();
    let (f1, zeta1) = first.map_or((f64::NAN, f64::NAN), |m| {
        (
            m.frequency_hz(1),
            m.zeta.first().copied().unwrap_or(f64::NAN),
        )
    });
    let damping = match (&s.damping, &s.span_properties) {
        (_, Some(_)) => format!(
            "per span (span_properties), {} % of critical in mode 1",
            Sig(zeta1 * 100.0)
        ),
        (None, None) => format!(
            "{} % of critical in every mode",
            Sig(s.damping_ratio * 100.0)
        ),
        (Some(Damping::Ratio(z)), None) => {
            format!("{} % of critical in every mode", Sig(z * 100.0))
        }
        (Some(Damping::PerMode(_)), None) => {
            format!("per mode, {} % of critical in mode 1", Sig(zeta1 * 100.0))
        }
        (Some(Damping::Rayleigh { .. }), None) => {
            format!("Rayleigh, {} % of critical in mode 1", Sig(zeta1 * 100.0))
        }
    };
    // The girder's properties: one pair for every span, or each span's own.
    let properties = match &s.span_properties {
        None => format!(
            "EI {} N m^2, {} kg/m",
            Sig(s.flexural_rigidity_nm2),
            Sig(s.mass_per_length_kg_m)
        ),
        Some(p) => format!(
            "per span {}",
            p.iter()
                .map(|(m, ei, _)| format!("(EI {} N m^2, {} kg/m)", Sig(*ei), Sig(*m)))
                .collect::<Vec<_>>()
                .join(" ")
        ),
    };
    let model = match &s.bridge {
        BridgeModel::Simple => format!(
            "simply-supported spans, {properties}, first frequency {} Hz (span 1), damping \
             {damping}, {} modes per span",
            Sig(f1),
            s.modes
        ),
        BridgeModel::Continuous => format!(
            "one girder continuous over {} supports (pinned), {properties}, first frequency {} \
             Hz (the girder's mode 1), damping {damping}, {modes} modes",
            lengths.len() + 1,
            Sig(f1),
        ),
        BridgeModel::Modal { file } => format!(
            "modes read from `{}` ({modes} modes), first frequency {} Hz, damping {damping}",
            file.display(),
            Sig(f1),
        ),
    };
    writeln!(out, "# bridge: {model}")?;
    if let Some(line) = deck_line(s, &viaduct_twist(s)?) {
        writeln!(out, "# deck: {line}")?;
    }
    let said = |l: StaticLoads| match l {
        StaticLoads::Given => "given (the model's axle loads)",
        StaticLoads::Equilibrium => "from the vehicle's static equilibrium",
    };
    // With a traffic list, each vehicle's own loads (the scenario's vehicle does not run).
    let loads = match &s.resolved()?.traffic {
        Some(list) => {
            let each: Vec<String> = (list.iter().enumerate())
                .map(|(k, t)| {
                    let l = format!("{:?}", t.static_loads.expect("resolved"));
                    format!("v{} {} {}", k + 1, t.vehicle, l.to_lowercase())
                })
                .collect();
            format!("each vehicle's own ({})", each.join(", "))
        }
        None => said(s.resolved_static_loads()?).to_string(),
    };
    writeln!(
        out,
        "# static wheel loads {loads}; static response {}; time step {:.3e} s",
        match s.static_method {
            StaticMethod::Exact => "exact (influence lines, mode acceleration)",
            StaticMethod::Modal => "modal (mode displacement)",
        },
        dt,
    )?;
    Ok(())
}

/// The first torsional frequency of the scenario's bridge (Hz), if its spans twist.
fn viaduct_twist(s: &Scenario) -> Result<Option<f64>, CliError> {
    let v = s.viaduct()?;
    Ok(v.blocks
        .first()
        .filter(|b| !b.torsion_modes().is_empty())
        .map(|b| b.frequency_hz(b.torsion_modes().start + 1)))
}

/// The header line of what the deck does beyond bending (torsion, lane, wheel tracks, edge
/// girders), or `None` for a pitch-plane crossing.
fn deck_line(s: &Scenario, torsion_hz: &Option<f64>) -> Option<String> {
    use vbi_solver::bridge::profile::RoughnessTracks;
    let mut parts = Vec::new();
    if let (Some(gj), Some(ip), Some(f)) =
        (s.torsional_rigidity_nm2, s.polar_inertia_kg_m, torsion_hz)
    {
        parts.push(format!(
            "twisting (GJ {} N m^2, I_p {} kg m, first torsional frequency {} Hz, {} torsional \
             modes per span)",
            Sig(gj),
            Sig(ip),
            Sig(*f),
            s.modes
        ));
    }
    if s.lane_offset_m != 0.0 {
        parts.push(format!(
            "vehicle {} m {} of the centre line",
            Sig(s.lane_offset_m.abs()),
            if s.lane_offset_m > 0.0 {
                "left"
            } else {
                "right"
            }
        ));
    }
    if s.roughness.is_some() {
        match s.roughness_tracks {
            RoughnessTracks::Same => {}
            RoughnessTracks::Independent => {
                parts.push("independent roughness in the two wheel tracks".into())
            }
            RoughnessTracks::Correlated { coherence } => parts.push(format!(
                "wheel tracks' roughness of coherence {}",
                Sig(coherence)
            )),
        }
    }
    if let Some(g) = &s.deck_girders {
        parts.push(format!(
            "{} girders at {} m (edge girders by Courbon's rule)",
            g.count,
            Sig(g.spacing_m)
        ));
    }
    (!parts.is_empty()).then(|| parts.join("; "))
}

/// The end of `vbi run --help`: the defaults an option replaces, read from the embedded
/// scenario itself so the help cannot drift from it, and examples.
fn run_help() -> String {
    let d = Scenario::default();
    format!(
        "Defaults (the embedded scenario; a --scenario file's fields replace them):
  --vehicle {} --bridge simple --spans {} --span-length-m {} --speed-kmh {} --hog-mm L/400
  --roughness none --roughness-joints continuous --seed {} --damping-ratio {} --modes {}
  --static-loads the vehicle's own --static exact
  bridge: {} kg/m, EI {} N m^2 (a scenario file sets them)

Examples:
  vbi run --vehicle sa6 --spans 5 --speed-kmh 80
  vbi run --roughness B --seed 7 --history h.csv
  vbi run --platoon 2 --gap-m 10 --spans 3   # two B-doubles, 10 m from rear axle to front
  vbi run --spans 2 --sections-m 14,28,42     # midspan, pier and midspan of 28 m spans
  vbi run --bridge continuous --spans 3       # one girder over the four supports
  vbi run --scenario s.ron --json > run.json",
        d.vehicle,
        d.spans,
        Sig(d.span_length_m),
        Sig(d.speed_kmh),
        d.seed,
        Sig(d.damping_ratio),
        d.modes,
        Sig(d.mass_per_length_kg_m),
        Sig(d.flexural_rigidity_nm2),
    )
}

/// The sections of `--sections-m`: a comma list of numbers (the scenario's validation then
/// refuses a section off the bridge or not finite, naming `sections_m`).
fn parse_sections(list: &str) -> Result<Vec<f64>, CliError> {
    list.split(',')
        .map(|w| {
            w.trim().parse::<f64>().map_err(|_| {
                CliError::Input(format!(
                    "option `--sections-m`: `{}` is not a number (give m from the first \
                     support, comma-separated: --sections-m 14,28)",
                    w.trim()
                ))
            })
        })
        .collect()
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
        if let Some(b) = &self.bridge {
            s.bridge = b.clone();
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
        if let Some(y) = self.lane_offset_m {
            s.lane_offset_m = y;
        }
        if let Some(h) = self.hog_mm {
            s.hog_mm = Some(h);
        }
        if let Some(list) = &self.sections_m {
            s.sections_m = Some(parse_sections(list)?);
        }
        if let Some(Surface(r)) = self.roughness {
            s.roughness = r;
        }
        if let Some(j) = self.roughness_joints {
            if s.roughness.is_none() {
                return Err(CliError::Input(
                    "option `--roughness-joints` has no effect on a smooth road: give \
                     `--roughness A..H` or a scenario with `roughness`"
                        .into(),
                ));
            }
            s.roughness_joints = j;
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
        match (self.platoon, self.gap_m) {
            (Some(n), Some(gap_m)) => s.platoon = Some(Platoon { vehicles: n, gap_m }),
            (Some(1), None) => {
                s.platoon = Some(Platoon {
                    vehicles: 1,
                    gap_m: 0.0,
                })
            }
            (Some(n), None) => {
                return Err(CliError::Input(format!(
                    "option `--platoon` {n} needs `--gap-m`, the gap from the rear axle of one \
                     vehicle to the front axle of the next"
                )));
            }
            (None, Some(g)) => {
                return Err(CliError::Input(format!(
                    "option `--gap-m` {} has no effect without `--platoon N`",
                    Sig(g)
                )));
            }
            (None, None) => {}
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
        if let (Some(z), Some(p)) = (self.damping_ratio, &s.span_properties) {
            // Each span's entry carries its own ratio.
            return Err(conflict(
                "damping-ratio",
                Sig(z).to_string(),
                "span_properties",
                format!("of {} spans", p.len()),
            ));
        }
        if let (Some(n), Some(list)) = (self.platoon, &s.traffic) {
            return Err(conflict(
                "platoon",
                n.to_string(),
                "traffic",
                format!("of {} vehicles", list.len()),
            ));
        }
        if let Some(list) = &s.traffic {
            // The traffic's vehicles carry their own names and speeds.
            if let Some(v) = &self.vehicle {
                return Err(conflict(
                    "vehicle",
                    format!("`{v}`"),
                    "traffic",
                    format!("of {} vehicles", list.len()),
                ));
            }
            if let Some(v) = self.speed_kmh {
                return Err(conflict(
                    "speed-kmh",
                    Sig(v).to_string(),
                    "traffic",
                    format!("of {} vehicles", list.len()),
                ));
            }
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

/// What `vbi run` watches a crossing with: the history streamed to its file (when asked),
/// and the progress of long crossings.
struct RunObserver {
    /// The history's file as the user named it.
    path: Option<PathBuf>,
    /// The history of the current run, written to a temporary file that becomes `path` only
    /// on commit; a run repeated at a finer step starts a new one (the old one is removed).
    csv: Option<HistoryCsv<AtomicFile>>,
    /// The load sharing of the vehicle's axle groups, when asked (`--load-sharing`).
    sharing: Option<LoadSharing>,
    progress: CrossingProgress,
}

impl Observer for RunObserver {
    fn records(&self) -> bool {
        self.path.is_some() || self.sharing.is_some()
    }

    fn begin(&mut self, layout: &Layout) -> std::io::Result<()> {
        self.csv = None;
        if let Some(s) = &mut self.sharing {
            s.begin(layout)?;
        }
        if let Some(p) = &self.path {
            let file = AtomicFile::create(p).map_err(std::io::Error::other)?;
            let mut csv = HistoryCsv::new(file);
            csv.begin(layout)?;
            self.csv = Some(csv);
        }
        Ok(())
    }

    fn sample(&mut self, s: &Sample<'_>) -> std::io::Result<()> {
        if let Some(sharing) = &mut self.sharing {
            sharing.sample(s)?;
        }
        match &mut self.csv {
            Some(c) => c.sample(s),
            None => Ok(()),
        }
    }

    fn progress(&mut self, step: usize, steps: usize) {
        self.progress.show(step, steps);
    }
}

/// The torsional table: each span's largest midspan twist and its edge girders' moments.
fn print_torsion(
    out: &mut impl Write,
    spans: &[vbi_solver::crossing::torsion::SpanTorsion],
) -> Result<(), CliError> {
    writeln!(
        out,
        "# torsion: largest |twist| at midspan, total and static (mrad); edge girders' largest \
         midspan moments by Courbon's rule (M/n +- y_e M_e / sum y^2) and their DAF"
    )?;
    writeln!(
        out,
        "span  twist_mrad  static_mrad  M_left_kNm  DAF_left  M_right_kNm  DAF_right"
    )?;
    let mrad = |v: Option<f64>| v.map_or("-".to_string(), |t| format!("{:.4}", t * 1e3));
    for t in spans {
        let edge = |e: &Option<vbi_solver::crossing::torsion::EdgeMoment>| match e {
            Some(e) => (
                format!("{:.1}", e.max_total_moment_nm / 1e3),
                format!("{:.4}", e.daf),
            ),
            None => ("-".into(), "-".into()),
        };
        let ((ml, dl), (mr, dr)) = (edge(&t.left_edge), edge(&t.right_edge));
        writeln!(
            out,
            "{:>4}  {:>10}  {:>11}  {ml:>10}  {dl:>8}  {mr:>11}  {dr:>9}",
            t.index,
            mrad(t.max_abs_twist_rad),
            mrad(t.max_static_abs_twist_rad),
        )?;
    }
    Ok(())
}

/// `vbi run`.
pub(crate) fn run(args: RunArgs) -> Result<(), CliError> {
    run_and_print(&args).inspect_err(|_| {
        // The history of a failed run is never written; a file of an earlier run is left as
        // it was, and said to be so, rather than taken for this run's.
        if let Some(p) = args.history.as_deref().filter(|p| p.is_file()) {
            note!(
                "note: `{}` was not written; it still holds an earlier run",
                p.display()
            );
        }
    })
}

fn run_and_print(args: &RunArgs) -> Result<(), CliError> {
    let scenario = args.scenario()?;
    if let Some(p) = &args.history {
        // Refuse a target that cannot be written before the crossing runs.
        vbi_solver::files::output_target(p)?;
    }
    if args.load_sharing && scenario.traffic_count() > 1 {
        return Err(CliError::Input(
            "option `--load-sharing` measures one vehicle's axle groups; the scenario runs \
             several (`traffic` or `--platoon`): run the vehicle alone"
                .into(),
        ));
    }
    let sharing = match args.load_sharing {
        true => Some(LoadSharing::new(axle_sets(
            &vbi_solver::vehicle::description(&scenario.vehicle).map_err(|e| {
                CliError::Run(RunError::from(
                    vbi_solver::crossing::scenario::ScenarioError::from(e),
                ))
            })?,
        ))),
        false => None,
    };
    let mut obs = RunObserver {
        path: args.history.clone(),
        csv: None,
        sharing,
        progress: CrossingProgress::default(),
    };
    // A history that could not be started is the file's own error, which names it.
    let history_error =
        |source: std::io::Error| match source.downcast::<vbi_solver::files::FileError>() {
            Ok(file) => CliError::File(file),
            Err(source) => match &args.history {
                Some(p) => CliError::Write {
                    path: p.display().to_string(),
                    source,
                },
                None => CliError::Io(source),
            },
        };
    let result = scenario
        .run_observed(&mut obs)
        .map_err(|e| match e {
            RunError::History(source) => history_error(source),
            e => CliError::Run(e),
        })
        .and_then(|run| match obs.csv.take() {
            Some(csv) => Ok(csv.into_inner().commit().map(|()| run)?),
            None => Ok(run),
        })?;
    let result = match &obs.sharing {
        Some(s) => result.with_load_sharing(s.result()),
        None => result,
    };
    let ScenarioRun {
        scenario: s,
        crossing: main,
        single_span_daf: single,
        vaf,
        step_check,
        warnings,
        load_sharing,
        sections,
        reactions,
    } = &result;
    let (single, vaf) = (*single, *vaf);
    for w in warnings {
        note!("warning: {w}");
    }
    let mut out = std::io::stdout().lock();
    if args.json {
        let text =
            serde_json::to_string_pretty(&result.to_json()).map_err(std::io::Error::other)?;
        writeln!(out, "{text}")?;
    } else {
        print_header(&mut out, s, main.dt, &main.tyres)?;
        writeln!(
            out,
            "# step check: largest DAF change {} against dt {:.3e} s ({}, tolerance {}{})",
            Sig(step_check.max_daf_change),
            step_check.compared_dt_s,
            if step_check.passed() {
                "passed"
            } else {
                "FAILED"
            },
            Sig(step_check.tolerance),
            match step_check.halvings {
                0 => String::new(),
                n => format!(", default step halved {n} times"),
            }
        )?;
        writeln!(
            out,
            "# DAF: largest total / largest static midspan moment (DAF_defl: the same for the \
             downward midspan deflection), each span"
        )?;
        writeln!(out, "span  DAF     DAF_defl  M_total_kNm  M_static_kNm")?;
        // A DAF without a static response (a span no vehicle loads, which a warning names) is
        // `-`, in the column's width, as the sections print theirs.
        let ratio = |x: f64| match x.is_finite() {
            true => format!("{x:.4}"),
            false => format!("{:<6}", "-"),
        };
        for r in &main.span_results {
            writeln!(
                out,
                "{:>4}  {}  {}    {:>11.1}  {:>12.1}",
                r.index,
                ratio(r.daf),
                ratio(r.daf_deflection),
                r.max_total_moment_nm / 1e3,
                r.max_static_moment_nm / 1e3
            )?;
        }
        writeln!(
            out,
            "single-span DAF {single:.4} (the first span alone, crossed the same way); \
             VAF {vaf:.4} (the largest span DAF / the single-span DAF)"
        )?;
        // With several vehicles, the axle is named with its vehicle's place (v2.steer).
        // Separating tyres leave the road as a real tyre does: their last column is the time
        // each spent in the air, not the glued model's lift-off flag.
        let separating = main.tyres.iter().any(|t| t.time_in_air_s.is_some());
        let last = if separating { "in_air_s" } else { "lift-off" };
        writeln!(out, "tyre  axle          F_min_kN  F_max_kN  {last}")?;
        for (i, t) in main.tyres.iter().enumerate() {
            let flag = match t.time_in_air_s {
                Some(air) => format!("{air:.4}"),
                None if t.lift_off => "yes".into(),
                None => "no".into(),
            };
            writeln!(
                out,
                "{:>4}  {:<12}  {:>8.1}  {:>8.1}  {}",
                i + 1,
                match t.vehicle_index {
                    Some(k) => format!("v{k}.{}", t.axle),
                    None => t.axle.clone(),
                },
                t.min_force_n / 1e3,
                t.max_force_n / 1e3,
                flag
            )?;
        }
        if !main.torsion.is_empty() {
            print_torsion(&mut out, &main.torsion)?;
        }
        if let Some(groups) = load_sharing {
            writeln!(
                out,
                "# load sharing: LSC = n mean(F_i) / sum mean(F_j); peak DLSC = largest n F_i(t) / sum F_j(t)"
            )?;
            writeln!(out, "group             axle          LSC     peak_DLSC")?;
            for g in groups {
                for (i, a) in g.axles.iter().enumerate() {
                    writeln!(
                        out,
                        "{:<16}  {:<12}  {:.4}  {:.4}",
                        g.name, a, g.lsc[i], g.peak_dlsc[i]
                    )?;
                }
            }
        }
        if !sections.is_empty() {
            writeln!(
                out,
                "# sections: extreme total and static moments (sagging +, hogging -), downward \
                 deflections; DAF = dynamic / static extreme of the sign whose static extreme is larger"
            )?;
            writeln!(
                out,
                "x_m       M_max_kNm  M_min_kNm  Ms_max_kNm  Ms_min_kNm  w_max_mm  w_min_mm  \
                 a_max_ms2  sign     DAF"
            )?;
            for r in sections {
                writeln!(
                    out,
                    "{:<8}  {:>9.1}  {:>9.1}  {:>10.1}  {:>10.1}  {:>8.3}  {:>8.3}  {:>9.4}  {:<7}  {}",
                    Sig(r.x_m).to_string(),
                    r.max_moment_nm / 1e3,
                    r.min_moment_nm / 1e3,
                    r.max_static_moment_nm / 1e3,
                    r.min_static_moment_nm / 1e3,
                    r.max_deflection_m * 1e3,
                    r.min_deflection_m * 1e3,
                    r.max_abs_acceleration_ms2,
                    r.daf_sign,
                    r.daf.map_or("-".to_string(), |d| format!("{d:.4}"))
                )?;
            }
            writeln!(
                out,
                "# sections: extreme total and static shear forces (dM/dx: the part left of the \
                 section pushed up +), kN"
            )?;
            writeln!(out, "x_m       V_max_kN  V_min_kN  Vs_max_kN  Vs_min_kN")?;
            for r in sections {
                writeln!(
                    out,
                    "{:<8}  {:>8.1}  {:>8.1}  {:>9.1}  {:>9.1}",
                    Sig(r.x_m).to_string(),
                    r.max_shear_n / 1e3,
                    r.min_shear_n / 1e3,
                    r.max_static_shear_n / 1e3,
                    r.min_static_shear_n / 1e3
                )?;
            }
            if !reactions.is_empty() {
                writeln!(
                    out,
                    "# support reactions (upward +): extreme total and static, kN"
                )?;
                writeln!(
                    out,
                    "support  x_m       R_max_kN  R_min_kN  Rs_max_kN  Rs_min_kN"
                )?;
                for r in reactions {
                    writeln!(
                        out,
                        "{:>7}  {:<8}  {:>8.1}  {:>8.1}  {:>9.1}  {:>9.1}",
                        r.support,
                        Sig(r.x_m).to_string(),
                        r.max_reaction_n / 1e3,
                        r.min_reaction_n / 1e3,
                        r.max_static_reaction_n / 1e3,
                        r.min_static_reaction_n / 1e3
                    )?;
                }
            }
        }
    }
    Ok(())
}
