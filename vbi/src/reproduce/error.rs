//! Why a reproduction failed.

use std::path::PathBuf;

use vbi_solver::study::StudyError;
use vbi_solver::study::sweep::SweepError;

use crate::plot::PlotError;

/// Why `vbi reproduce` failed. Each variant keeps its cause ([`std::error::Error::source`]).
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    /// The target is not one of [`super::TARGETS`] or `all`.
    #[error("unknown target `{target}`: one of {} or all", super::TARGETS.join(", "))]
    UnknownTarget {
        /// What was asked for.
        target: String,
    },
    /// A directory or file of the output could not be written.
    #[error("cannot write `{}`", path.display())]
    Write {
        /// The directory or file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A file of the output could not be written (a full disk, a device or FIFO in the way).
    #[error(transparent)]
    File(#[from] vbi_solver::files::FileError),
    /// The study of a data set is invalid (a bug in [`super::data_study`]).
    #[error("data set `{name}`: invalid study")]
    Study {
        /// Data set.
        name: String,
        /// The cause (boxed: study errors are large and rare).
        #[source]
        source: Box<StudyError>,
    },
    /// A vehicle of the paper cannot be resolved.
    #[error("vehicle `{vehicle}`: {reason}")]
    Vehicle {
        /// Vehicle name.
        vehicle: String,
        /// What the resolver said.
        reason: String,
    },
    /// The sweep of a data set failed.
    #[error("data set `{name}`: sweep failed")]
    Sweep {
        /// Data set.
        name: String,
        /// The cause (boxed: sweep errors are large and rare).
        #[source]
        source: Box<SweepError>,
    },
    /// A sweep file cannot be read back.
    #[error("cannot read `{}`", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause (boxed: sweep errors are large and rare).
        #[source]
        source: Box<SweepError>,
    },
    /// A sweep file lacks a column the report needs.
    #[error("`{}`: no column `{column}`", path.display())]
    Column {
        /// The file.
        path: PathBuf,
        /// The missing column.
        column: &'static str,
    },
    /// A figure could not be drawn.
    #[error("figure `{figure}`")]
    Plot {
        /// Target name.
        figure: &'static str,
        /// The cause.
        #[source]
        source: PlotError,
    },
}

impl ReproduceError {
    /// True when the error comes from what the user asked for or from files already in the
    /// output directory (an unknown target, a vehicle, a study, a sweep file that does not
    /// parse), false for failures to write, to draw or of the numerics.
    pub fn is_input(&self) -> bool {
        match self {
            ReproduceError::UnknownTarget { .. }
            | ReproduceError::Study { .. }
            | ReproduceError::Vehicle { .. }
            | ReproduceError::Column { .. } => true,
            ReproduceError::Sweep { source, .. } | ReproduceError::Read { source, .. } => {
                matches!(
                    **source,
                    SweepError::Study(_) | SweepError::Vehicle { .. } | SweepError::Format { .. }
                )
            }
            ReproduceError::File(e) => e.is_input(),
            ReproduceError::Write { .. } | ReproduceError::Plot { .. } => false,
        }
    }

    /// True when a crossing of a data set failed numerically.
    pub fn is_numerical(&self) -> bool {
        match self {
            ReproduceError::Sweep { source, .. } => matches!(**source, SweepError::Case { .. }),
            _ => false,
        }
    }
}
