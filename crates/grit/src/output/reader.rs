//! Reading a run file back: what `grit info` prints and what the read-back tests check.

use std::path::Path;

use glam::DVec3;
use hdf5::types::VarLenUnicode;

use super::OutputError;
use super::checkpoint::CheckpointInfo;
use super::writer::h5;

/// One snapshot of a run file.
#[derive(Clone, Debug, PartialEq)]
pub struct SnapshotSummary {
    /// Index k.
    pub index: usize,
    /// Simulated time [s].
    pub time: f64,
    /// Fluid particles (0 when absent).
    pub fluid: usize,
    /// Grains (0 when absent).
    pub grains: usize,
}

/// One body of a run file.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshSummary {
    /// Body name.
    pub name: String,
    /// Vertex count.
    pub vertices: usize,
    /// Triangle count.
    pub triangles: usize,
    /// Final per-triangle datasets (paths below `/mesh/<body>/`, sorted).
    pub fields: Vec<String>,
}

/// What a run file holds.
#[derive(Clone, Debug, PartialEq)]
pub struct FileSummary {
    /// `grit_version` attribute.
    pub version: String,
    /// `scene_name` attribute.
    pub scene_name: String,
    /// `scene` attribute (the scene file's text).
    pub scene_text: String,
    /// Snapshots in index order.
    pub snapshots: Vec<SnapshotSummary>,
    /// Bodies, sorted by name.
    pub meshes: Vec<MeshSummary>,
    /// Series columns (sorted) and the row count.
    pub series_columns: Vec<String>,
    /// Rows of the series.
    pub series_rows: usize,
    /// Checkpoints by snapshot index (complete or not).
    pub checkpoints: Vec<CheckpointInfo>,
    /// `scene_dir` attribute: the folder the scene's relative paths start from, if recorded.
    pub scene_dir: Option<String>,
}

fn text_attr(file: &hdf5::File, name: &str, path: &Path) -> Result<String, OutputError> {
    let attr = file.attr(name).map_err(|_| OutputError::NotARunFile {
        path: path.display().to_string(),
        missing: format!("attribute {name}"),
    })?;
    let value: VarLenUnicode = attr.read_scalar().map_err(h5(path, name))?;
    Ok(value.as_str().to_string())
}

fn group(parent: &hdf5::Group, name: &str, path: &Path) -> Result<hdf5::Group, OutputError> {
    parent.group(name).map_err(|_| OutputError::NotARunFile {
        path: path.display().to_string(),
        missing: format!("group {name}"),
    })
}

/// Dataset paths below `g` (recursively), sorted.
fn datasets_below(g: &hdf5::Group, prefix: &str, out: &mut Vec<String>) {
    for name in g.member_names().unwrap_or_default() {
        let full = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}/{name}")
        };
        if let Ok(sub) = g.group(&name) {
            datasets_below(&sub, &full, out);
        } else {
            out.push(full);
        }
    }
}

fn rows(g: &hdf5::Group, name: &str) -> usize {
    g.dataset(name)
        .map(|d| d.shape().first().copied().unwrap_or(0))
        .unwrap_or(0)
}

impl FileSummary {
    /// Reads the summary of the run file at `path`.
    pub fn read(path: &Path) -> Result<Self, OutputError> {
        let file = hdf5::File::open(path).map_err(h5(path, "/"))?;
        let version = text_attr(&file, "grit_version", path)?;
        let scene_name = text_attr(&file, "scene_name", path)?;
        let scene_text = text_attr(&file, "scene", path)?;
        let snaps = group(&file, "snapshots", path)?;
        let mut snapshots = Vec::new();
        for name in snaps.member_names().map_err(h5(path, "snapshots"))? {
            let Ok(index) = name.parse::<usize>() else {
                continue;
            };
            let g = snaps.group(&name).map_err(h5(path, &name))?;
            let time = g
                .attr("time")
                .and_then(|a| a.read_scalar::<f64>())
                .map_err(h5(path, "time"))?;
            let count = |set: &str| g.group(set).map(|s| rows(&s, "position")).unwrap_or(0);
            snapshots.push(SnapshotSummary {
                index,
                time,
                fluid: count("fluid"),
                grains: count("grains"),
            });
        }
        snapshots.sort_by_key(|s| s.index);
        let mesh = group(&file, "mesh", path)?;
        let mut meshes = Vec::new();
        for name in mesh.member_names().map_err(h5(path, "mesh"))? {
            let g = mesh.group(&name).map_err(h5(path, &name))?;
            let mut fields = Vec::new();
            datasets_below(&g, "", &mut fields);
            fields.retain(|f| f != "vertices" && f != "triangles");
            fields.sort();
            meshes.push(MeshSummary {
                vertices: rows(&g, "vertices"),
                triangles: rows(&g, "triangles"),
                name,
                fields,
            });
        }
        let series = group(&file, "series", path)?;
        let mut series_columns = series.member_names().map_err(h5(path, "series"))?;
        series_columns.sort();
        let series_rows = rows(&series, "time");
        let checkpoints = super::checkpoint::list(&file, path)?;
        let scene_dir = text_attr(&file, "scene_dir", path).ok();
        Ok(Self {
            version,
            scene_name,
            scene_text,
            snapshots,
            meshes,
            series_columns,
            series_rows,
            checkpoints,
            scene_dir,
        })
    }
}

/// Reads an (n, 3) dataset at `object` (e.g. `snapshots/0/fluid/position`) as vectors.
pub fn read_vectors(path: &Path, object: &str) -> Result<Vec<DVec3>, OutputError> {
    let file = hdf5::File::open(path).map_err(h5(path, "/"))?;
    let data: Vec<f64> = file
        .dataset(object)
        .and_then(|d| d.read_raw())
        .map_err(h5(path, object))?;
    Ok(data
        .chunks_exact(3)
        .map(|c| DVec3::new(c[0], c[1], c[2]))
        .collect())
}
