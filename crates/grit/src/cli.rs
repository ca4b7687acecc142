//! The `grit` command line (clap): `run`, `resume`, `check`, `info`, `mesh check`, `mesh bucket`.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// grit: SPH-DEM prediction of abrasive wear. Scenes are RON files; runs write HDF5 + XDMF.
#[derive(Debug, Parser)]
#[command(name = "grit", version, about)]
pub struct Cli {
    /// More log output on stderr (-v info, -vv debug, -vvv trace); RUST_LOG overrides.
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    pub verbose: u8,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The sub-commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scene and write its HDF5 file (and XDMF sidecar).
    Run(RunArgs),
    /// Parse and validate a scene without running it; print the derived numbers.
    Check(CheckArgs),
    /// Continue a run from the last complete checkpoint in its HDF5 file.
    Resume(ResumeArgs),
    /// Print what a run file holds.
    Info(InfoArgs),
    /// Mesh tools.
    #[command(subcommand)]
    Mesh(MeshCommand),
}

/// `grit run SCENE [--out FILE] [--end-time T] [--threads N]`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The scene file (RON).
    pub scene: PathBuf,
    /// Output file [default: the scene's `output.file`, relative to the current folder].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Stop at this simulated time instead of the scene's `end_time` [s].
    #[arg(long)]
    pub end_time: Option<f64>,
    /// Worker threads [default: rayon's choice, the number of cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Do not draw the progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// `grit resume FILE [--end-time T] [--threads N] [--scene-dir DIR]`.
#[derive(Debug, Args)]
pub struct ResumeArgs {
    /// A run file written by `grit run` (continued in place).
    pub file: PathBuf,
    /// Stop at this simulated time instead of the scene's `end_time` [s] (may be later than
    /// the original end).
    #[arg(long)]
    pub end_time: Option<f64>,
    /// Worker threads [default: rayon's choice, the number of cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// Folder the scene's relative paths (meshes) start from [default: the original scene
    /// file's folder, recorded in the run file].
    #[arg(long)]
    pub scene_dir: Option<PathBuf>,
    /// Do not draw the progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// `grit check SCENE`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The scene file (RON).
    pub scene: PathBuf,
}

/// `grit info FILE`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// A run file written by `grit run`.
    pub file: PathBuf,
}

/// `grit mesh ...`.
#[derive(Debug, Subcommand)]
pub enum MeshCommand {
    /// Check an STL file: counts, degenerate/open/non-manifold edges, orientation, area, volume,
    /// bounding box. Exits non-zero when the mesh cannot serve as a boundary.
    Check {
        /// The STL file (binary or ASCII).
        file: PathBuf,
        /// Factor from the file's units to metres (1e-3 for millimetres).
        #[arg(long, default_value_t = 1.0)]
        scale: f64,
    },
    /// Write the procedural Pelton bucket as binary STL (metres).
    Bucket {
        /// Jet diameter the bucket is sized for [m].
        #[arg(long, default_value_t = 0.01)]
        jet_diameter: f64,
        /// The STL file to write.
        #[arg(long)]
        out: PathBuf,
    },
}
