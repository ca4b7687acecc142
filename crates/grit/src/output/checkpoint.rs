//! Checkpoints in the run file: `/checkpoint/<k>/` holds a [`WorldCheckpoint`] taken with
//! snapshot `k` — every state column as a raw dataset (`f64` columns as IEEE-754 f64 datasets,
//! stored and read back without conversion, so bit for bit; `u64` columns as u64 datasets), and
//! as attributes the checkpoint format, grit version, normalised scene text, time [s], step count,
//! the snapshot index, the next output counter, the wear ledgers (RON: Rust writes f64 with the
//! shortest text that parses back to the same bits) and, written last, `complete = 1`.
//! Below `/checkpoint/<k>/report/<b>/` sits the report recorder of body index `b`
//! ([`RecorderState`]: `hit_grain` u64 and `hit_weight` f64 datasets, attribute `emitted_real`),
//! so the report of a resumed run covers the whole run; it is not part of the world's columns.
//! The file is flushed after each checkpoint; a checkpoint without `complete` (the process was
//! killed while writing it) is ignored by [`list`] users and by `grit resume`.

use std::path::Path;

use grit_couple::world::WorldCheckpoint;
use grit_dem::solver::{ColumnData, StateColumn, StateColumns};
use hdf5::types::{FloatSize, IntSize, TypeDescriptor, VarLenUnicode};

use super::OutputError;
use super::writer::{h5, parent_group, write_array, write_f64_attr, write_text_attr};
use crate::report::RecorderState;

/// Group of the checkpoints.
pub const CHECKPOINT_GROUP: &str = "checkpoint";
/// Subgroup of a checkpoint holding the report recorders' states.
pub const REPORT_GROUP: &str = "report";

/// A checkpoint's place in the run, as listed by [`list`].
#[derive(Clone, Debug, PartialEq)]
pub struct CheckpointInfo {
    /// Index of the snapshot written with it (also the group name).
    pub snapshot: usize,
    /// Simulated time [s].
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// The output counter of the next regular snapshot (its time is `next_output * every`).
    pub next_output: u64,
    /// Whether it was written completely.
    pub complete: bool,
}

fn u64_attr(
    location: &hdf5::Location,
    name: &str,
    value: u64,
    path: &Path,
) -> Result<(), OutputError> {
    location
        .new_attr::<u64>()
        .create(name)
        .and_then(|a| a.write_scalar(&value))
        .map_err(h5(path, name))
}

fn read_u64_attr(location: &hdf5::Location, name: &str, path: &Path) -> Result<u64, OutputError> {
    location
        .attr(name)
        .and_then(|a| a.read_scalar::<u64>())
        .map_err(h5(path, name))
}

fn read_text_attr(
    location: &hdf5::Location,
    name: &str,
    path: &Path,
) -> Result<String, OutputError> {
    let v: VarLenUnicode = location
        .attr(name)
        .and_then(|a| a.read_scalar())
        .map_err(h5(path, name))?;
    Ok(v.as_str().to_string())
}

/// Writes `cp` and the report recorders' states `recorders` as `/checkpoint/<snapshot>/` and
/// flushes; then removes the oldest complete checkpoints so that at most `keep` remain
/// (`keep` >= 1).
pub fn write(
    file: &hdf5::File,
    path: &Path,
    snapshot: usize,
    next_output: u64,
    cp: &WorldCheckpoint,
    recorders: &[RecorderState],
    keep: usize,
) -> Result<(), OutputError> {
    let root = if file.link_exists(CHECKPOINT_GROUP) {
        file.group(CHECKPOINT_GROUP)
    } else {
        file.create_group(CHECKPOINT_GROUP)
    }
    .map_err(h5(path, CHECKPOINT_GROUP))?;
    let name = snapshot.to_string();
    if root.link_exists(&name) {
        root.unlink(&name).map_err(h5(path, &name))?;
    }
    let g = root.create_group(&name).map_err(h5(path, &name))?;
    for c in &cp.columns.columns {
        let (parent, last) = parent_group(&g, &c.name, path)?;
        match &c.data {
            ColumnData::F64(v) => write_array(&parent, last, v, v.len(), 1, None, path)?,
            ColumnData::U64(v) => write_array(&parent, last, v, v.len(), 1, None, path)?,
        }
    }
    write_recorders(&g, recorders, path)?;
    let time = cp.time().unwrap_or(f64::NAN);
    let steps = cp.steps().unwrap_or(0);
    u64_attr(&g, "format", cp.format, path)?;
    write_text_attr(&g, "version", &cp.version, path)?;
    write_text_attr(&g, "scene", &cp.scene, path)?;
    write_f64_attr(&g, "time", time, path)?;
    u64_attr(&g, "steps", steps, path)?;
    u64_attr(&g, "snapshot", snapshot as u64, path)?;
    u64_attr(&g, "next_output", next_output, path)?;
    let wear = ron::to_string(&cp.wear).map_err(|e| OutputError::Invalid {
        field: format!("{CHECKPOINT_GROUP}/{name}/wear"),
        message: e.to_string(),
    })?;
    write_text_attr(&g, "wear", &wear, path)?;
    file.flush().map_err(h5(path, "/"))?;
    u64_attr(&g, "complete", 1, path)?;
    file.flush().map_err(h5(path, "/"))?;
    let done: Vec<CheckpointInfo> = list(file, path)?
        .into_iter()
        .filter(|c| c.complete)
        .collect();
    if done.len() > keep.max(1) {
        for old in &done[..done.len() - keep.max(1)] {
            let n = old.snapshot.to_string();
            root.unlink(&n).map_err(h5(path, &n))?;
        }
        file.flush().map_err(h5(path, "/"))?;
    }
    Ok(())
}

/// The checkpoints of the file, by snapshot index (none when the file has no checkpoint group).
pub fn list(file: &hdf5::File, path: &Path) -> Result<Vec<CheckpointInfo>, OutputError> {
    if !file.link_exists(CHECKPOINT_GROUP) {
        return Ok(Vec::new());
    }
    let root = file
        .group(CHECKPOINT_GROUP)
        .map_err(h5(path, CHECKPOINT_GROUP))?;
    let mut out = Vec::new();
    for name in root.member_names().map_err(h5(path, CHECKPOINT_GROUP))? {
        let Ok(snapshot) = name.parse::<usize>() else {
            continue;
        };
        let g = root.group(&name).map_err(h5(path, &name))?;
        let complete = g.attr("complete").is_ok();
        let time = g
            .attr("time")
            .and_then(|a| a.read_scalar::<f64>())
            .unwrap_or(f64::NAN);
        let steps = g
            .attr("steps")
            .and_then(|a| a.read_scalar::<u64>())
            .unwrap_or(0);
        let next_output = g
            .attr("next_output")
            .and_then(|a| a.read_scalar::<u64>())
            .unwrap_or(0);
        out.push(CheckpointInfo {
            snapshot,
            time,
            steps,
            next_output,
            complete,
        });
    }
    out.sort_by_key(|c| c.snapshot);
    Ok(out)
}

/// Writes the recorders' states below `g/report/<body>/`.
fn write_recorders(
    g: &hdf5::Group,
    recorders: &[RecorderState],
    path: &Path,
) -> Result<(), OutputError> {
    let report = g
        .create_group(REPORT_GROUP)
        .map_err(h5(path, REPORT_GROUP))?;
    for r in recorders {
        let name = r.body.to_string();
        let b = report.create_group(&name).map_err(h5(path, &name))?;
        let n = r.hit_grains.len();
        if r.hit_weights.len() != n {
            return Err(OutputError::Length {
                field: format!("{REPORT_GROUP}/{name}/hit_weight"),
                expected: n,
                got: r.hit_weights.len(),
            });
        }
        write_array(&b, "hit_grain", &r.hit_grains, n, 1, None, path)?;
        write_array(&b, "hit_weight", &r.hit_weights, n, 1, Some("1"), path)?;
        write_f64_attr(&b, "emitted_real", r.emitted_real, path)?;
    }
    Ok(())
}

/// The report recorders' states stored with `/checkpoint/<snapshot>/`, by body index; `None`
/// when the checkpoint has no report group (written by a grit before recorders were stored).
pub fn read_recorders(
    file: &hdf5::File,
    path: &Path,
    snapshot: usize,
) -> Result<Option<Vec<RecorderState>>, OutputError> {
    let name = format!("{CHECKPOINT_GROUP}/{snapshot}/{REPORT_GROUP}");
    if !file.link_exists(&name) {
        return Ok(None);
    }
    let g = file.group(&name).map_err(h5(path, &name))?;
    let mut out = Vec::new();
    for b in g.member_names().map_err(h5(path, &name))? {
        let field = format!("{name}/{b}");
        let body = b.parse::<usize>().map_err(|_| OutputError::Invalid {
            field: field.clone(),
            message: "report groups are named by body index: the file is not from grit".into(),
        })?;
        let bg = g.group(&b).map_err(h5(path, &field))?;
        let hit_grains = bg
            .dataset("hit_grain")
            .and_then(|d| d.read_raw::<u64>())
            .map_err(h5(path, &format!("{field}/hit_grain")))?;
        let hit_weights = bg
            .dataset("hit_weight")
            .and_then(|d| d.read_raw::<f64>())
            .map_err(h5(path, &format!("{field}/hit_weight")))?;
        let emitted_real = bg
            .attr("emitted_real")
            .and_then(|a| a.read_scalar::<f64>())
            .map_err(h5(path, &format!("{field}/emitted_real")))?;
        out.push(RecorderState {
            body,
            hit_grains,
            hit_weights,
            emitted_real,
        });
    }
    out.sort_by_key(|r| r.body);
    Ok(Some(out))
}

/// Every dataset below `g` as a column named by its path relative to the checkpoint group.
fn read_columns(
    g: &hdf5::Group,
    prefix: &str,
    path: &Path,
    out: &mut Vec<StateColumn>,
) -> Result<(), OutputError> {
    for name in g.member_names().map_err(h5(path, prefix))? {
        let full = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}/{name}")
        };
        if let Ok(sub) = g.group(&name) {
            read_columns(&sub, &full, path, out)?;
            continue;
        }
        let ds = g.dataset(&name).map_err(h5(path, &full))?;
        let kind = ds
            .dtype()
            .and_then(|t| t.to_descriptor())
            .map_err(h5(path, &full))?;
        let data = match kind {
            TypeDescriptor::Float(FloatSize::U8) => {
                ColumnData::F64(ds.read_raw::<f64>().map_err(h5(path, &full))?)
            }
            TypeDescriptor::Unsigned(IntSize::U8) => {
                ColumnData::U64(ds.read_raw::<u64>().map_err(h5(path, &full))?)
            }
            other => {
                return Err(OutputError::Invalid {
                    field: format!("{CHECKPOINT_GROUP}/{full}"),
                    message: format!(
                        "checkpoint datasets are f64 or u64, this one is {other:?}: the file is \
                         not from grit"
                    ),
                });
            }
        };
        out.push(StateColumn { name: full, data });
    }
    Ok(())
}

/// Reads `/checkpoint/<snapshot>/` back into a [`WorldCheckpoint`].
pub fn read(
    file: &hdf5::File,
    path: &Path,
    snapshot: usize,
) -> Result<WorldCheckpoint, OutputError> {
    let name = format!("{CHECKPOINT_GROUP}/{snapshot}");
    let g = file.group(&name).map_err(h5(path, &name))?;
    let mut columns = Vec::new();
    read_columns(&g, "", path, &mut columns)?;
    // The report recorders are the runner's, not the world's.
    columns.retain(|c| !c.name.starts_with(&format!("{REPORT_GROUP}/")));
    let wear_text = read_text_attr(&g, "wear", path)?;
    let wear = ron::from_str(&wear_text).map_err(|e| OutputError::Invalid {
        field: format!("{name}/wear"),
        message: format!("wear ledgers do not parse: {e}"),
    })?;
    Ok(WorldCheckpoint {
        format: read_u64_attr(&g, "format", path)?,
        version: read_text_attr(&g, "version", path)?,
        scene: read_text_attr(&g, "scene", path)?,
        columns: StateColumns { columns },
        wear,
    })
}
