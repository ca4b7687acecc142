//! Errors of world assembly and stepping.

use crate::validate::SceneProblem;

/// Why a world could not be built or stepped.
#[derive(Debug, Clone, PartialEq)]
pub enum WorldError {
    /// The scene did not validate: every problem is listed with its field path and a hint.
    Invalid(Vec<SceneProblem>),
    /// A body's mesh could not be built or loaded: the message names the file or parameter.
    Mesh {
        /// Body name.
        body: String,
        /// grit-mesh's message.
        message: String,
    },
    /// The SPH solver rejected its settings or went unstable: see the message.
    Sph(String),
    /// The DEM solver rejected its settings or a grain: see the message.
    Dem(String),
    /// A wear ledger could not be built or fed: the message names the model or value.
    Wear {
        /// Body name.
        body: String,
        /// grit-wear's message.
        message: String,
    },
    /// A jet could not be built: fix `emitters[index]`.
    Emitter {
        /// Emitter index.
        index: usize,
        /// What is wrong.
        message: String,
    },
    /// `run_until` was asked for a time before the current one: ask for a later time.
    TimeInPast {
        /// The current time [s].
        now: f64,
        /// The time asked for [s].
        asked: f64,
    },
    /// A checkpoint could not be restored: see the message for what to do.
    Restore(crate::world::RestoreError),
}

impl std::fmt::Display for WorldError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WorldError::Invalid(ps) => {
                writeln!(f, "the scene has {} problem(s):", ps.len())?;
                for p in ps {
                    writeln!(f, "  {p}")?;
                }
                Ok(())
            }
            WorldError::Mesh { body, message } => write!(f, "body \"{body}\": {message}"),
            WorldError::Sph(m) => write!(f, "SPH: {m}"),
            WorldError::Dem(m) => write!(f, "DEM: {m}"),
            WorldError::Wear { body, message } => write!(f, "wear on \"{body}\": {message}"),
            WorldError::Emitter { index, message } => write!(f, "emitters[{index}]: {message}"),
            WorldError::Restore(e) => write!(f, "{e}"),
            WorldError::TimeInPast { now, asked } => {
                write!(
                    f,
                    "asked to run until {asked} s but the world is at {now} s"
                )
            }
        }
    }
}

impl std::error::Error for WorldError {}
