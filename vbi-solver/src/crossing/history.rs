//! Time histories of a crossing as it runs: the [`Observer`] a front end passes into the
//! crossing, the in-memory [`History`], and [`HistoryCsv`], which streams the same CSV to any
//! writer with constant memory (a whole history of 1000 spans held in memory was 24 GB).

use std::io::{self, Write};

use crate::crossing::integrate::State;

/// What one history row holds, in column order.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Number of spans (three columns each).
    pub spans: usize,
    /// Tyre names ([`kane_core::numeric::Tyre::label`]: the axle's, with the side of a
    /// tracked axle's wheel), the vehicle's tyre order.
    pub tyre_names: Vec<String>,
    /// Vehicle DOF names.
    pub vehicle_names: Vec<String>,
    /// Names of the columns of the scenario's sections and support reactions
    /// ([`crate::crossing::sections::SectionsTap::columns`]), then of the twist and edge
    /// girders ([`crate::crossing::torsion::TwistObserver::columns`]), after the vehicle's;
    /// empty without `sections_m`, torsion data and `deck_girders`.
    pub sections: Vec<String>,
}

/// Midspan response of one span at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Midspan {
    /// Bending moment, N m (sagging positive).
    pub moment: f64,
    /// Deflection, m (upward positive).
    pub deflection: f64,
    /// Acceleration, m/s^2 (upward positive).
    pub acceleration: f64,
}

/// One recorded instant.
#[derive(Clone, Copy, Debug)]
pub struct Sample<'a> {
    /// Time, s.
    pub time: f64,
    /// Midspan response of every span (zero on spans not reached or retired).
    pub midspan: &'a [Midspan],
    /// Tyre forces on the deck, N, compression positive.
    pub tyre_forces: &'a [f64],
    /// Vehicle DOFs.
    pub vehicle: &'a [f64],
    /// The values of [`Layout::sections`] (empty where the layout has none).
    pub sections: &'a [f64],
    /// The coupled system's whole state at this instant, for observers that derive columns of
    /// their own from it; `None` for rows replayed from memory ([`History::write_csv`]).
    pub state: Option<&'a State<'a>>,
}

/// Watches a crossing step by step. Every method has a default that does nothing, so an
/// observer implements only what it needs.
pub trait Observer {
    /// Whether [`Observer::sample`] wants every step (then no span is retired early).
    fn records(&self) -> bool {
        false
    }
    /// A recorded run starts: the rows that follow have this layout. Called again when a run
    /// is repeated with a finer step (the step check), whose rows replace the earlier ones.
    fn begin(&mut self, layout: &Layout) -> io::Result<()> {
        let _ = layout;
        Ok(())
    }
    /// One instant (the initial state, then every step).
    fn sample(&mut self, sample: &Sample<'_>) -> io::Result<()> {
        let _ = sample;
        Ok(())
    }
    /// `step` of `steps` steps are done (called every [`PROGRESS_EVERY`] steps).
    fn progress(&mut self, step: usize, steps: usize) {
        let _ = (step, steps);
    }
}

/// Steps between two [`Observer::progress`] calls.
pub const PROGRESS_EVERY: usize = 1 << 14;

/// An observer that watches nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct Unobserved;

impl Observer for Unobserved {}

/// Time histories of a crossing held in memory, one column per quantity.
#[derive(Clone, Debug, Default)]
pub struct History {
    /// Time, s.
    pub time: Vec<f64>,
    /// Midspan moment per span, N m: `moment[k][n]`.
    pub moment: Vec<Vec<f64>>,
    /// Midspan deflection per span, m.
    pub deflection: Vec<Vec<f64>>,
    /// Midspan acceleration per span, m/s^2.
    pub acceleration: Vec<Vec<f64>>,
    /// Tyre forces on the deck, N: `tyre_force[i][n]`.
    pub tyre_force: Vec<Vec<f64>>,
    /// Vehicle DOFs: `vehicle[j][n]`.
    pub vehicle: Vec<Vec<f64>>,
    /// Vehicle DOF names.
    pub vehicle_names: Vec<String>,
    /// Tyre names ([`kane_core::numeric::Tyre::label`]).
    pub tyre_names: Vec<String>,
    /// The sections', reactions' and twist's columns ([`Layout::sections`]): `sections[c][n]`.
    pub sections: Vec<Vec<f64>>,
    /// Their names.
    pub section_names: Vec<String>,
}

impl Observer for History {
    fn records(&self) -> bool {
        true
    }

    fn begin(&mut self, layout: &Layout) -> io::Result<()> {
        let cols = |n: usize| vec![Vec::new(); n];
        *self = History {
            time: Vec::new(),
            moment: cols(layout.spans),
            deflection: cols(layout.spans),
            acceleration: cols(layout.spans),
            tyre_force: cols(layout.tyre_names.len()),
            vehicle: cols(layout.vehicle_names.len()),
            vehicle_names: layout.vehicle_names.clone(),
            tyre_names: layout.tyre_names.clone(),
            sections: cols(layout.sections.len()),
            section_names: layout.sections.clone(),
        };
        Ok(())
    }

    fn sample(&mut self, s: &Sample<'_>) -> io::Result<()> {
        self.time.push(s.time);
        for (k, r) in s.midspan.iter().enumerate() {
            self.moment[k].push(r.moment);
            self.deflection[k].push(r.deflection);
            self.acceleration[k].push(r.acceleration);
        }
        for (c, f) in self.tyre_force.iter_mut().zip(s.tyre_forces) {
            c.push(*f);
        }
        for (c, q) in self.vehicle.iter_mut().zip(s.vehicle) {
            c.push(*q);
        }
        for (c, q) in self.sections.iter_mut().zip(s.sections) {
            c.push(*q);
        }
        Ok(())
    }
}

impl History {
    /// The layout of these columns.
    pub fn layout(&self) -> Layout {
        Layout {
            spans: self.moment.len(),
            tyre_names: self.tyre_names.clone(),
            vehicle_names: self.vehicle_names.clone(),
            sections: self.section_names.clone(),
        }
    }

    /// Write as CSV, the format of [`HistoryCsv`].
    pub fn write_csv(&self, w: &mut impl Write) -> io::Result<()> {
        let mut csv = HistoryCsv::new(w);
        csv.begin(&self.layout())?;
        let mut mid = vec![Midspan::default(); self.moment.len()];
        let mut forces = vec![0.0; self.tyre_force.len()];
        let mut q = vec![0.0; self.vehicle.len()];
        let mut sec = vec![0.0; self.sections.len()];
        for n in 0..self.time.len() {
            for (k, m) in mid.iter_mut().enumerate() {
                *m = Midspan {
                    moment: self.moment[k][n],
                    deflection: self.deflection[k][n],
                    acceleration: self.acceleration[k][n],
                };
            }
            for (f, c) in forces.iter_mut().zip(&self.tyre_force) {
                *f = c[n];
            }
            for (x, c) in q.iter_mut().zip(&self.vehicle) {
                *x = c[n];
            }
            for (x, c) in sec.iter_mut().zip(&self.sections) {
                *x = c[n];
            }
            csv.sample(&Sample {
                time: self.time[n],
                midspan: &mid,
                tyre_forces: &forces,
                vehicle: &q,
                sections: &sec,
                state: None,
            })?;
        }
        Ok(())
    }
}

/// Streams a history as CSV, one row per step as it is computed: `t_s`, then per span
/// `M{k}_nm,y{k}_m,a{k}_ms2`, per tyre `F{i}_{axle}_n`, per vehicle DOF its name, then the
/// sections', reactions' and twist's columns ([`Layout::sections`]). Time in the shortest form that
/// reads back exactly, the rest in exponent form.
pub struct HistoryCsv<W: Write> {
    out: W,
    line: String,
}

impl<W: Write> HistoryCsv<W> {
    /// A writer of history rows to `out` (buffer it: rows are written one at a time).
    pub fn new(out: W) -> HistoryCsv<W> {
        HistoryCsv {
            out,
            line: String::new(),
        }
    }

    /// The writer, to flush or commit it.
    pub fn into_inner(self) -> W {
        self.out
    }
}

impl<W: Write> Observer for HistoryCsv<W> {
    fn records(&self) -> bool {
        true
    }

    fn begin(&mut self, layout: &Layout) -> io::Result<()> {
        let mut head = vec!["t_s".to_string()];
        for k in 1..=layout.spans {
            head.push(format!("M{k}_nm"));
            head.push(format!("y{k}_m"));
            head.push(format!("a{k}_ms2"));
        }
        for (i, n) in layout.tyre_names.iter().enumerate() {
            head.push(format!("F{}_{}_n", i + 1, n));
        }
        head.extend(layout.vehicle_names.iter().cloned());
        head.extend(layout.sections.iter().cloned());
        writeln!(self.out, "{}", head.join(","))
    }

    fn sample(&mut self, s: &Sample<'_>) -> io::Result<()> {
        use std::fmt::Write as _;
        let l = &mut self.line;
        l.clear();
        // Writing to a String cannot fail.
        let _ = write!(l, "{}", s.time);
        for r in s.midspan {
            let _ = write!(l, ",{:e},{:e},{:e}", r.moment, r.deflection, r.acceleration);
        }
        for f in s.tyre_forces {
            let _ = write!(l, ",{f:e}");
        }
        for q in s.vehicle.iter().chain(s.sections) {
            let _ = write!(l, ",{q:e}");
        }
        l.push('\n');
        self.out.write_all(l.as_bytes())
    }
}
