//! Warnings: a result that ran but that the user should not take at face value.
//!
//! A number that may be wrong is never printed plainly: what the library suspects (a tyre that
//! lifts off, a time step whose halving moves the DAF, given loads that do not add up to the
//! vehicle's weight) travels with the result as a [`Warning`], which the command line prints
//! on stderr and in its JSON (`warnings`).

use serde::{Deserialize, Serialize};

/// One warning: what it is about (a field, a tyre, the time step) and what is suspect.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Warning {
    /// What the warning is about, as the user named it: `speed_kmh`, `dt`, `axle 3`.
    pub subject: String,
    /// What is suspect, and what to do about it.
    pub message: String,
}

impl Warning {
    /// A warning about `subject`.
    pub fn new(subject: impl Into<String>, message: impl Into<String>) -> Warning {
        Warning {
            subject: subject.into(),
            message: message.into(),
        }
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.subject, self.message)
    }
}
