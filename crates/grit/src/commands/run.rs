//! `grit run SCENE [--out FILE] [--end-time T] [--threads N]`: builds the world, steps it to the
//! end time writing a snapshot at every output interval and one series row per step, shows a
//! progress bar, and returns the run's summary. Checkpoints (`/checkpoint/<k>/`) are written with
//! the snapshots at the scene's `output.checkpoint_every` (default: every snapshot), at the end and
//! when the run is interrupted; [`resume`] continues a run from its last complete checkpoint.
//!
//! Sync points: the steps between two snapshots are those of `World::run_until(next snapshot
//! time)`, taken one at a time with `World::step_to`, so a run stopped after any step (the end
//! of `--end-time`, an interrupt) and resumed takes the same steps as the straight run.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use glam::DVec3;
use grit_couple::world::World;
use indicatif::{ProgressBar, ProgressStyle};

use super::CliError;
use crate::cli::{ResumeArgs, RunArgs};
use crate::frame;
use crate::output::{FileSummary, OutputError, RunFile, checkpoint};
use crate::report::{self, CaseRecorder, RecorderState};
use crate::scene_file;

/// Wear of one body under one model.
#[derive(Clone, Debug, PartialEq)]
pub struct WearTotal {
    /// Body name.
    pub body: String,
    /// Model label (`finnie`, `bitter`, ...).
    pub model: String,
    /// Removed volume [m^3].
    pub volume: f64,
    /// Removed mass [kg].
    pub mass: f64,
}

/// What a run did.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// Scene name.
    pub scene: String,
    /// The HDF5 file written.
    pub file: PathBuf,
    /// Simulated time reached [s].
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Snapshots written.
    pub snapshots: usize,
    /// Wall-clock time of the stepping [s].
    pub wall_s: f64,
    /// Sum over steps of the particles present (fluid + grains).
    pub particle_steps: f64,
    /// Fluid and grain counts at the end.
    pub final_counts: (usize, usize),
    /// Fluid force on each body in the last step [N].
    pub forces: Vec<(String, DVec3)>,
    /// Impacts per body.
    pub impacts: Vec<(String, u64)>,
    /// Wear totals per body and model.
    pub wear: Vec<WearTotal>,
    /// The report of each body that carries wear models (maps, series, histograms, summary
    /// and pattern tables written next to the HDF5 file), as markdown.
    pub reports: Vec<String>,
}

impl fmt::Display for RunSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "run `{}` -> {}", self.scene, self.file.display())?;
        writeln!(
            f,
            "  simulated time        {:.6e} s in {} steps, {} snapshots",
            self.time, self.steps, self.snapshots
        )?;
        let rate = if self.wall_s > 0.0 {
            self.particle_steps / self.wall_s
        } else {
            0.0
        };
        writeln!(
            f,
            "  wall time             {:.3} s ({rate:.4e} particle-steps/s)",
            self.wall_s
        )?;
        writeln!(
            f,
            "  particles at the end  fluid {}, grains {}",
            self.final_counts.0, self.final_counts.1
        )?;
        for (body, force) in &self.forces {
            writeln!(
                f,
                "  fluid force on {body:<8} ({:.4e}, {:.4e}, {:.4e}) N",
                force.x, force.y, force.z
            )?;
        }
        for (body, n) in &self.impacts {
            writeln!(f, "  impacts on {body:<12} {n}")?;
        }
        for w in &self.wear {
            writeln!(
                f,
                "  wear {:<8} {:<10} {:.4e} m^3 ({:.4e} kg)",
                w.body, w.model, w.volume, w.mass
            )?;
        }
        for r in &self.reports {
            writeln!(f)?;
            write!(f, "{r}")?;
        }
        Ok(())
    }
}

/// Checkpoints kept in a file (the newest ones; older ones are removed when a new one is
/// complete, so a run killed while writing one still has the one before).
pub const CHECKPOINTS_KEPT: usize = 2;

/// Runs the scene of `args` (never interrupted).
pub fn run(args: &RunArgs) -> Result<RunSummary, CliError> {
    run_until_stopped(args, &AtomicBool::new(false))
}

/// Runs the scene of `args`; when `stop` becomes true the run ends after the current step with
/// a snapshot and a checkpoint and returns [`CliError::Interrupted`].
pub fn run_until_stopped(args: &RunArgs, stop: &AtomicBool) -> Result<RunSummary, CliError> {
    let mut loaded = scene_file::load(&args.scene)?;
    if let Some(t) = args.end_time {
        if !(t.is_finite() && t > 0.0) {
            return Err(CliError::Argument(format!(
                "--end-time {t}: give a time > 0 in seconds"
            )));
        }
        loaded.scene.end_time = t;
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(&loaded.scene.output.file));
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| {
            CliError::Output(OutputError::Io {
                path: dir.display().to_string(),
                message: e.to_string(),
            })
        })?;
    }
    let pool = thread_pool(args.threads)?;
    pool.install(|| run_loaded(&loaded, &out, !args.quiet, stop))
}

/// A rayon pool of `threads` workers (rayon's choice when `None`).
fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, CliError> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            return Err(CliError::Argument(
                "--threads 0: give at least 1 thread".to_string(),
            ));
        }
        builder = builder.num_threads(n);
    }
    builder
        .build()
        .map_err(|e| CliError::Argument(format!("thread pool: {e}")))
}

/// Continues the run in `args.file` from its last complete checkpoint to the scene's end time
/// (or `--end-time`), appending snapshots and series rows to the same file. Refuses a file
/// without a checkpoint, a checkpoint of another grit version, and a scene changed other than
/// in its end time.
pub fn resume(args: &ResumeArgs, stop: &AtomicBool) -> Result<RunSummary, CliError> {
    let path = &args.file;
    let summary = FileSummary::read(path)?;
    let Some(at) = summary
        .checkpoints
        .iter()
        .rev()
        .find(|c| c.complete)
        .cloned()
    else {
        return Err(CliError::Resume(format!(
            "{} holds no complete checkpoint (written by a grit without checkpoints, or killed \
             before the first one): start the run again with `grit run`",
            path.display()
        )));
    };
    let base_dir = match &args.scene_dir {
        Some(d) => d.clone(),
        None => summary
            .scene_dir
            .clone()
            .map(PathBuf::from)
            .unwrap_or_else(|| {
                path.parent()
                    .filter(|d| !d.as_os_str().is_empty())
                    .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
            }),
    };
    let mut scene = scene_file::parse(&summary.scene_text, path)?;
    if let Some(t) = args.end_time {
        if !(t.is_finite() && t > 0.0) {
            return Err(CliError::Argument(format!(
                "--end-time {t}: give a time > 0 in seconds"
            )));
        }
        scene.end_time = t;
    }
    if at.time >= scene.end_time * (1.0 - 1e-12) {
        return Err(CliError::Resume(format!(
            "{} already reached t = {:e} s (end time {:e} s): pass a later --end-time to go on",
            path.display(),
            at.time,
            scene.end_time
        )));
    }
    let loaded = scene_file::LoadedScene {
        scene,
        text: summary.scene_text.clone(),
        path: path.clone(),
        base_dir,
    };
    let pool = thread_pool(args.threads)?;
    pool.install(|| resume_loaded(&loaded, path, &at, !args.quiet, stop))
}

/// The resumed run, inside the thread pool.
fn resume_loaded(
    loaded: &scene_file::LoadedScene,
    path: &Path,
    at: &checkpoint::CheckpointInfo,
    progress: bool,
    stop: &AtomicBool,
) -> Result<RunSummary, CliError> {
    // The header (meshes, series columns) depends on the scene only.
    let fresh = World::from_scene(&loaded.scene, &loaded.base_dir)?;
    let header = frame::header(&fresh, &loaded.text);
    drop(fresh);
    let (mut file, cp) = RunFile::resume(path, &header, at)?;
    let world = World::restore(&loaded.scene, &loaded.base_dir, &cp)
        .map_err(|e| CliError::Resume(format!("cannot resume {}: {e}", path.display())))?;
    file.align_records(&frame::frame(&world))?;
    let recorders = resumed_recorders(&file, &world, at, loaded.scene.end_time)?;
    tracing::info!(
        time = at.time,
        steps = at.steps,
        "resuming from the checkpoint of snapshot {}",
        at.snapshot
    );
    drive(
        loaded,
        world,
        file,
        recorders,
        at.next_output,
        at.time,
        path,
        progress,
        stop,
    )
}

/// The report recorders of a resumed run, ending at `end_time` [s]: the grains that hit and the
/// real grains emitted from the checkpoint `at`, the series and force integral replayed from
/// the file's `/series` rows before it, so the end-of-run report covers the whole run.
fn resumed_recorders(
    file: &RunFile,
    world: &World,
    at: &checkpoint::CheckpointInfo,
    end_time: f64,
) -> Result<Vec<CaseRecorder>, CliError> {
    let rows = file.read_series()?;
    let stored = file.read_recorders(at.snapshot)?;
    if stored.is_none() {
        tracing::warn!(
            "the checkpoint of snapshot {} holds no report recorders (written by an older grit): \
             the end-of-run report counts only the grains that hit after it",
            at.snapshot
        );
    }
    let stored = stored.unwrap_or_default();
    let mut recorders = Vec::new();
    for body in recorded_bodies(world) {
        let state = stored
            .iter()
            .find(|r| r.body == body)
            .cloned()
            .unwrap_or(RecorderState {
                body,
                ..RecorderState::default()
            });
        let history = rows
            .iter()
            .enumerate()
            .map(|(i, row)| {
                frame::recorded_step(row, body).ok_or_else(|| {
                    CliError::Resume(format!(
                        "series row {i} has {} values, too few for body {body}: the file is \
                         damaged; start the run again with `grit run`",
                        row.values.len()
                    ))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        recorders.push(CaseRecorder::resumed(&state, end_time, history).map_err(CliError::Report)?);
    }
    Ok(recorders)
}

/// Indices of the bodies that carry wear models (one report recorder each).
fn recorded_bodies(world: &World) -> Vec<usize> {
    world
        .bodies()
        .iter()
        .enumerate()
        .filter(|(_, b)| b.ledger.is_some())
        .map(|(i, _)| i)
        .collect()
}

/// The recorders' states for a checkpoint.
fn states(recorders: &[CaseRecorder]) -> Vec<RecorderState> {
    recorders.iter().map(CaseRecorder::state).collect()
}

/// A new run, inside the thread pool.
fn run_loaded(
    loaded: &scene_file::LoadedScene,
    out: &Path,
    progress: bool,
    stop: &AtomicBool,
) -> Result<RunSummary, CliError> {
    let world = World::from_scene(&loaded.scene, &loaded.base_dir)?;
    let mut file = RunFile::create(out, &frame::header(&world, &loaded.text))?;
    let dir = std::fs::canonicalize(&loaded.base_dir).unwrap_or_else(|_| loaded.base_dir.clone());
    file.write_root_text("scene_dir", &dir.to_string_lossy())?;
    file.write_snapshot(&frame::frame(&world))?;
    // One report recorder per body that carries wear models.
    let recorders: Vec<CaseRecorder> = recorded_bodies(&world)
        .into_iter()
        .map(|i| CaseRecorder::new(i, loaded.scene.end_time))
        .collect();
    file.write_checkpoint(
        &world.checkpoint(),
        &states(&recorders),
        1,
        CHECKPOINTS_KEPT,
    )?;
    drive(loaded, world, file, recorders, 1, 0.0, out, progress, stop)
}

/// The time loop from output counter `k` (the next regular snapshot is at `k * every`), with
/// the last checkpoint at `last_checkpoint` [s] and the report `recorders` (one per body with
/// wear models; stored with every checkpoint).
#[allow(clippy::too_many_arguments)]
fn drive(
    loaded: &scene_file::LoadedScene,
    mut world: World,
    mut file: RunFile,
    mut recorders: Vec<CaseRecorder>,
    mut k: u64,
    mut last_checkpoint: f64,
    out: &Path,
    progress: bool,
    stop: &AtomicBool,
) -> Result<RunSummary, CliError> {
    let scene = &loaded.scene;
    let bar = if progress {
        ProgressBar::new(1000)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {percent:>3}% eta {eta} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let end = scene.end_time;
    let every = scene.output.every;
    let checkpoint_every = scene.output.checkpoint_every;
    let start = Instant::now();
    let mut particle_steps = 0.0;
    let mut interrupted = false;
    while world.time() < end * (1.0 - 1e-12) && !interrupted {
        let target = (k as f64 * every).min(end);
        while let Some(s) = world.step_to(target)? {
            particle_steps += (s.fluid_count + s.grain_count) as f64;
            for r in &mut recorders {
                r.observe(&world, &s);
            }
            file.append_series(frame::series_row(&world, &s))?;
            bar.set_position((1000.0 * s.time / end) as u64);
            bar.set_message(format!(
                "t {:.3e} s  dt {:.2e} s ({})  fluid {}  grains {}",
                s.time, s.dt, s.limit, s.fluid_count, s.grain_count
            ));
            if stop.load(Ordering::SeqCst) {
                interrupted = true;
                break;
            }
        }
        file.write_snapshot(&frame::frame(&world))?;
        let t = world.time();
        if t >= target * (1.0 - 1e-12) {
            k += 1;
        }
        let at_end = t >= end * (1.0 - 1e-12);
        let due = match checkpoint_every {
            Some(c) if c > 0.0 => (t / c).floor() > (last_checkpoint / c).floor(),
            _ => true,
        };
        if due || at_end || interrupted {
            file.write_checkpoint(
                &world.checkpoint(),
                &states(&recorders),
                k,
                CHECKPOINTS_KEPT,
            )?;
            last_checkpoint = t;
        }
    }
    bar.finish_and_clear();
    let wall_s = start.elapsed().as_secs_f64();
    let finals: Vec<_> = world
        .bodies()
        .iter()
        .map(|b| frame::mesh_fields(b, false))
        .collect();
    let snapshots = file.snapshot_count();
    file.finish(&finals)?;
    if interrupted {
        return Err(CliError::Interrupted {
            file: out.to_path_buf(),
            time: world.time(),
            steps: world.steps(),
        });
    }
    let reports = write_reports(&recorders, &world, out)?;
    let mut wear = Vec::new();
    for b in world.bodies() {
        if let Some(l) = &b.ledger {
            for (m, label) in l.model_labels().into_iter().enumerate() {
                wear.push(WearTotal {
                    body: b.name.clone(),
                    model: label,
                    volume: l.total_volume(m).unwrap_or(0.0),
                    mass: l.total_mass(m).unwrap_or(0.0),
                });
            }
        }
    }
    Ok(RunSummary {
        scene: scene.name.clone(),
        file: out.to_path_buf(),
        time: world.time(),
        steps: world.steps(),
        snapshots,
        wall_s,
        particle_steps,
        final_counts: (
            world.fluid().map_or(0, |f| f.position.len()),
            world.grains().map_or(0, |g| g.position.len()),
        ),
        forces: world
            .bodies()
            .iter()
            .map(|b| (b.name.clone(), b.fluid_force))
            .collect(),
        impacts: world
            .bodies()
            .iter()
            .map(|b| (b.name.clone(), b.impacts))
            .collect(),
        wear,
        reports,
    })
}

/// Writes the report of every recorded body next to `out` (`<stem>[_<body>]_wear_map.svg`, ...)
/// and returns their markdown.
fn write_reports(
    recorders: &[CaseRecorder],
    world: &World,
    out: &Path,
) -> Result<Vec<String>, CliError> {
    let dir = out
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let stem = out
        .file_stem()
        .map_or_else(|| "run".to_string(), |s| s.to_string_lossy().into_owned());
    let mut texts = Vec::new();
    for r in recorders {
        let case = if recorders.len() == 1 {
            stem.clone()
        } else {
            format!("{stem}_{}", world.bodies()[r.body()].name)
        };
        let data = r.case_data(world, &case).map_err(CliError::Report)?;
        let report = report::report_case(&data, dir).map_err(CliError::Report)?;
        texts.push(report.markdown);
    }
    Ok(texts)
}
