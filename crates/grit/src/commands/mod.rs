//! The sub-commands of `grit`, one file each, and their shared error type.

pub mod check;
pub mod info;
pub mod mesh;
pub mod run;

use grit_couple::validate::SceneProblem;
use grit_couple::world::WorldError;

use crate::output::OutputError;
use crate::scene_file::SceneFileError;

/// Why a command failed.
#[derive(Debug)]
pub enum CliError {
    /// The scene file could not be read or parsed: see the position given.
    Scene(SceneFileError),
    /// The scene parsed but cannot run: every problem with its field path and a hint.
    Invalid(Vec<SceneProblem>),
    /// Building or stepping the world failed.
    World(WorldError),
    /// Writing or reading the run file failed.
    Output(OutputError),
    /// A mesh could not be read, built or written.
    Mesh(String),
    /// A command-line value is out of range (e.g. `--threads 0`, a negative `--end-time`).
    Argument(String),
    /// The mesh check found a mesh that cannot serve as a boundary (the report was printed).
    MeshUnusable,
    /// The end-of-run report (wear maps, series, tables) could not be made or written: the run
    /// file itself is complete; see the message for the array or file at fault.
    Report(crate::report::ReportError),
    /// `grit resume` cannot continue this file: the message says why and what to do.
    Resume(String),
    /// The run was interrupted (SIGINT/SIGTERM): it stopped after a step and wrote a snapshot
    /// and a checkpoint; continue it with `grit resume FILE`.
    Interrupted {
        /// The run file.
        file: std::path::PathBuf,
        /// Simulated time reached [s].
        time: f64,
        /// Steps taken.
        steps: u64,
    },
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::Scene(e) => write!(f, "{e}"),
            CliError::Invalid(problems) => {
                writeln!(f, "the scene has {} problem(s):", problems.len())?;
                for p in problems {
                    writeln!(f, "  {p}")?;
                }
                Ok(())
            }
            CliError::World(e) => write!(f, "{e}"),
            CliError::Output(e) => write!(f, "{e}"),
            CliError::Mesh(m) => write!(f, "{m}"),
            CliError::Report(e) => write!(f, "report: {e}"),
            CliError::Argument(m) => write!(f, "{m}"),
            CliError::MeshUnusable => write!(f, "the mesh cannot serve as a boundary"),
            CliError::Resume(m) => write!(f, "{m}"),
            CliError::Interrupted { file, time, steps } => write!(
                f,
                "interrupted at t = {time:e} s after {steps} steps; the last snapshot and a \
                 checkpoint are in {}: continue with `grit resume {}`",
                file.display(),
                file.display()
            ),
        }
    }
}

impl std::error::Error for CliError {}

impl From<SceneFileError> for CliError {
    fn from(e: SceneFileError) -> Self {
        CliError::Scene(e)
    }
}

impl From<OutputError> for CliError {
    fn from(e: OutputError) -> Self {
        CliError::Output(e)
    }
}

impl From<WorldError> for CliError {
    fn from(e: WorldError) -> Self {
        match e {
            WorldError::Invalid(problems) => CliError::Invalid(problems),
            other => CliError::World(other),
        }
    }
}

/// Runs the parsed command line; the text it returns is printed to stdout.
pub fn dispatch(cli: &crate::cli::Cli) -> Result<(), CliError> {
    dispatch_until_stopped(cli, &std::sync::atomic::AtomicBool::new(false))
}

/// As [`dispatch`]; `run` and `resume` stop after the current step (snapshot + checkpoint,
/// [`CliError::Interrupted`]) once `stop` is set, e.g. by a SIGINT handler.
pub fn dispatch_until_stopped(
    cli: &crate::cli::Cli,
    stop: &std::sync::atomic::AtomicBool,
) -> Result<(), CliError> {
    use crate::cli::{Command, MeshCommand};
    match &cli.command {
        Command::Run(args) => run::run_until_stopped(args, stop).map(|summary| print!("{summary}")),
        Command::Resume(args) => run::resume(args, stop).map(|summary| print!("{summary}")),
        Command::Check(args) => check::check(&args.scene).map(|text| print!("{text}")),
        Command::Info(args) => info::info(&args.file).map(|text| print!("{text}")),
        Command::Mesh(MeshCommand::Check { file, scale }) => {
            let (text, usable) = mesh::check(file, *scale)?;
            print!("{text}");
            if usable {
                Ok(())
            } else {
                Err(CliError::MeshUnusable)
            }
        }
        Command::Mesh(MeshCommand::Bucket { jet_diameter, out }) => {
            mesh::bucket(*jet_diameter, out).map(|text| print!("{text}"))
        }
    }
}
