//! Time-step control, output and resource limits of a scene.

use serde::{Deserialize, Serialize};

/// Time-step control.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum TimeStepSpec {
    /// The fluid step adapts to the CFL, viscous and force limits; grains sub-step inside it when
    /// their contact-time limit is smaller.
    Adaptive {
        /// Courant number [-], in (0, 0.4].
        cfl: f64,
    },
    /// One fixed step [s] for everything; rejected when above any stability limit.
    Fixed(f64),
}

impl Default for TimeStepSpec {
    fn default() -> Self {
        TimeStepSpec::Adaptive { cfl: 0.25 }
    }
}

/// Output settings (the runner writes the file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Snapshot interval [s].
    pub every: f64,
    /// Output file, relative to the run folder.
    pub file: String,
    /// Checkpoint interval [s] (checkpoints are written at the first snapshot at or after each
    /// multiple, and at the end); `None`: at every snapshot.
    #[serde(default)]
    pub checkpoint_every: Option<f64>,
}

/// Limits a scene must stay under (checked by `Scene::validate` against `Scene::derived`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Largest number of particles (fluid + grains) present at once.
    #[serde(default = "default_max_particles")]
    pub max_particles: u64,
    /// Largest memory estimate [bytes].
    #[serde(default = "default_max_memory")]
    pub max_memory_bytes: u64,
}

fn default_max_particles() -> u64 {
    20_000_000
}

fn default_max_memory() -> u64 {
    16 << 30
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_particles: default_max_particles(),
            max_memory_bytes: default_max_memory(),
        }
    }
}
