//! [`RunFile`]: creates a run's HDF5 file, appends snapshots and series rows, flushes after each
//! snapshot and keeps the XDMF sidecar up to date.

use std::path::{Path, PathBuf};

use glam::DVec3;
use hdf5::types::VarLenUnicode;

use grit_couple::world::WorldCheckpoint;

use crate::report::RecorderState;

use super::checkpoint::{self, CheckpointInfo};
use super::xdmf::{self, GridRecord, MeshRecord, SnapshotRecord};
use super::{
    MeshFields, NamedScalars, NamedVectors, OutputError, OutputFrame, PointSet, RunHeader,
    SeriesRow,
};

/// Rows per chunk of a per-particle or per-triangle dataset.
const CHUNK_ROWS: usize = 16 * 1024;
/// Rows per chunk of a series dataset.
const SERIES_CHUNK: usize = 1024;
/// Deflate level (1 fast .. 9 small).
const DEFLATE_LEVEL: u8 = 4;

/// An open run file. Create with [`RunFile::create`], then [`RunFile::append_series`] every step
/// and [`RunFile::write_snapshot`] at every output instant; [`RunFile::finish`] writes the final
/// per-triangle fields and closes it.
pub struct RunFile {
    file: hdf5::File,
    path: PathBuf,
    header: RunHeader,
    snapshots: Vec<SnapshotRecord>,
    series_rows: usize,
    pending: Vec<SeriesRow>,
}

/// Maps an HDF5 error at `object` of `path` to an [`OutputError`].
pub(crate) fn h5(path: &Path, object: &str) -> impl Fn(hdf5::Error) -> OutputError {
    let path = path.display().to_string();
    let object = object.to_string();
    move |e| OutputError::Hdf5 {
        path: path.clone(),
        object: object.clone(),
        message: e.to_string(),
    }
}

/// Checks a group or dataset name: not empty, no NUL; `/` allowed only when `nested`.
fn check_name(field: &str, name: &str, nested: bool) -> Result<(), OutputError> {
    let bad = name.is_empty()
        || name.contains('\0')
        || (!nested && name.contains('/'))
        || name
            .split('/')
            .any(|part| part.is_empty() || part == "." || part == "..");
    if bad {
        return Err(OutputError::Invalid {
            field: field.to_string(),
            message: format!("`{name}` is not a valid name (empty part, NUL, `.`/`..`, or `/`)"),
        });
    }
    Ok(())
}

/// The group that holds dataset `name` (creating `a/b` for `a/b/c`) and the last part of it.
pub(crate) fn parent_group<'a>(
    root: &hdf5::Group,
    name: &'a str,
    path: &Path,
) -> Result<(hdf5::Group, &'a str), OutputError> {
    let mut group = root.clone();
    let mut parts: Vec<&str> = name.split('/').collect();
    let last = parts.pop().unwrap_or(name);
    for part in parts {
        group = if group.link_exists(part) {
            group.group(part).map_err(h5(path, part))?
        } else {
            group.create_group(part).map_err(h5(path, part))?
        };
    }
    Ok((group, last))
}

/// Writes a string attribute.
pub(crate) fn write_text_attr(
    location: &hdf5::Location,
    name: &str,
    text: &str,
    path: &Path,
) -> Result<(), OutputError> {
    let value: VarLenUnicode = text.parse().map_err(|_| OutputError::Invalid {
        field: name.to_string(),
        message: "text contains a NUL character".to_string(),
    })?;
    location
        .new_attr::<VarLenUnicode>()
        .create(name)
        .and_then(|a| a.write_scalar(&value))
        .map_err(h5(path, name))
}

/// Writes a scalar f64 attribute.
pub(crate) fn write_f64_attr(
    location: &hdf5::Location,
    name: &str,
    value: f64,
    path: &Path,
) -> Result<(), OutputError> {
    location
        .new_attr::<f64>()
        .create(name)
        .and_then(|a| a.write_scalar(&value))
        .map_err(h5(path, name))
}

/// Creates a chunked, compressed dataset of `rows` x `cols` (`cols` = 1: one-dimensional) and
/// writes `data` (row-major) into it.
pub(crate) fn write_array<T: hdf5::H5Type>(
    group: &hdf5::Group,
    name: &str,
    data: &[T],
    rows: usize,
    cols: usize,
    unit: Option<&str>,
    path: &Path,
) -> Result<(), OutputError> {
    let chunk = rows.clamp(1, CHUNK_ROWS);
    let mut builder = group.new_dataset::<T>();
    if cols == 1 {
        builder = builder.chunk(chunk);
    } else {
        builder = builder.chunk((chunk, cols));
    }
    if hdf5::filters::deflate_available() {
        builder = builder.deflate(DEFLATE_LEVEL);
    }
    let dataset = if cols == 1 {
        builder.shape(rows).create(name)
    } else {
        builder.shape((rows, cols)).create(name)
    }
    .map_err(h5(path, name))?;
    if !data.is_empty() {
        dataset.write_raw(data).map_err(h5(path, name))?;
    }
    if let Some(unit) = unit {
        write_text_attr(&dataset, "unit", unit, path)?;
    }
    Ok(())
}

/// Flattens vectors into (n, 3) row-major f64.
fn flatten(values: &[DVec3]) -> Vec<f64> {
    values.iter().flat_map(|v| [v.x, v.y, v.z]).collect()
}

/// Checks one array's length.
fn check_len(field: &str, expected: usize, got: usize) -> Result<(), OutputError> {
    if expected == got {
        Ok(())
    } else {
        Err(OutputError::Length {
            field: field.to_string(),
            expected,
            got,
        })
    }
}

fn write_scalars(
    group: &hdf5::Group,
    prefix: &str,
    fields: &[NamedScalars],
    expected: usize,
    path: &Path,
) -> Result<Vec<String>, OutputError> {
    let mut names = Vec::new();
    for s in fields {
        let field = format!("{prefix}/{}", s.name);
        check_name(&field, &s.name, true)?;
        check_len(&field, expected, s.values.len())?;
        let (parent, last) = parent_group(group, &s.name, path)?;
        write_array(&parent, last, &s.values, expected, 1, Some(&s.unit), path)?;
        names.push(s.name.clone());
    }
    Ok(names)
}

fn write_vectors(
    group: &hdf5::Group,
    prefix: &str,
    fields: &[NamedVectors],
    expected: usize,
    path: &Path,
) -> Result<Vec<String>, OutputError> {
    let mut names = Vec::new();
    for v in fields {
        let field = format!("{prefix}/{}", v.name);
        check_name(&field, &v.name, true)?;
        check_len(&field, expected, v.values.len())?;
        let (parent, last) = parent_group(group, &v.name, path)?;
        write_array(
            &parent,
            last,
            &flatten(&v.values),
            expected,
            3,
            Some(&v.unit),
            path,
        )?;
        names.push(v.name.clone());
    }
    Ok(names)
}

impl RunFile {
    /// Creates (truncating) the file at `path` with its attributes, the bodies' meshes and the
    /// empty series, and writes the XDMF sidecar next to it (`.xdmf`).
    pub fn create(path: &Path, header: &RunHeader) -> Result<Self, OutputError> {
        for m in &header.meshes {
            check_name("meshes[].name", &m.name, false)?;
            let n = m.vertices.len();
            if let Some((t, tri)) = m
                .triangles
                .iter()
                .enumerate()
                .find(|(_, t)| t.iter().any(|&v| v as usize >= n))
            {
                return Err(OutputError::Invalid {
                    field: format!("mesh/{}/triangles[{t}]", m.name),
                    message: format!("vertex index in {tri:?} is >= the vertex count {n}"),
                });
            }
        }
        for c in &header.series {
            check_name("series[].name", &c.name, false)?;
            if c.name == "time" || c.name == "dt" {
                return Err(OutputError::Invalid {
                    field: format!("series/{}", c.name),
                    message: "`time` and `dt` are always written; rename the column".to_string(),
                });
            }
        }
        let file = hdf5::File::create(path).map_err(h5(path, "/"))?;
        write_text_attr(&file, "grit_version", env!("CARGO_PKG_VERSION"), path)?;
        write_text_attr(&file, "scene_name", &header.scene_name, path)?;
        write_text_attr(&file, "scene", &header.scene_text, path)?;
        let now = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_secs_f64())
            .unwrap_or(0.0);
        write_f64_attr(&file, "start_time_unix", now, path)?;
        let meshes = file.create_group("mesh").map_err(h5(path, "mesh"))?;
        for m in &header.meshes {
            let g = meshes.create_group(&m.name).map_err(h5(path, &m.name))?;
            write_array(
                &g,
                "vertices",
                &flatten(&m.vertices),
                m.vertices.len(),
                3,
                Some("m"),
                path,
            )?;
            let tris: Vec<u32> = m.triangles.iter().flatten().copied().collect();
            write_array(&g, "triangles", &tris, m.triangles.len(), 3, None, path)?;
        }
        file.create_group("snapshots")
            .map_err(h5(path, "snapshots"))?;
        let series = file.create_group("series").map_err(h5(path, "series"))?;
        let mut columns = vec![
            ("time".to_string(), "s".to_string()),
            ("dt".to_string(), "s".to_string()),
        ];
        columns.extend(
            header
                .series
                .iter()
                .map(|c| (c.name.clone(), c.unit.clone())),
        );
        for (name, unit) in &columns {
            let mut builder = series.new_dataset::<f64>().chunk(SERIES_CHUNK);
            if hdf5::filters::deflate_available() {
                builder = builder.deflate(DEFLATE_LEVEL);
            }
            let ds = builder
                .shape(0..)
                .create(name.as_str())
                .map_err(h5(path, name))?;
            write_text_attr(&ds, "unit", unit, path)?;
        }
        let run = Self {
            file,
            path: path.to_path_buf(),
            header: header.clone(),
            snapshots: Vec::new(),
            series_rows: 0,
            pending: Vec::new(),
        };
        run.flush()?;
        Ok(run)
    }

    /// The path of the HDF5 file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The path of the XDMF sidecar (`<file>.xdmf`).
    pub fn xdmf_path(&self) -> PathBuf {
        self.path.with_extension("xdmf")
    }

    /// Number of snapshots written.
    pub fn snapshot_count(&self) -> usize {
        self.snapshots.len()
    }

    /// Queues one row of the series; rows reach the file at the next snapshot, flush or finish.
    pub fn append_series(&mut self, row: SeriesRow) -> Result<(), OutputError> {
        check_len("series row", self.header.series.len(), row.values.len())?;
        self.pending.push(row);
        Ok(())
    }

    /// Writes the queued series rows.
    fn write_pending_series(&mut self) -> Result<(), OutputError> {
        if self.pending.is_empty() {
            return Ok(());
        }
        let path = self.path.clone();
        let start = self.series_rows;
        let end = start + self.pending.len();
        let series = self.file.group("series").map_err(h5(&path, "series"))?;
        let mut columns: Vec<(String, Vec<f64>)> = vec![
            ("time".into(), self.pending.iter().map(|r| r.time).collect()),
            ("dt".into(), self.pending.iter().map(|r| r.dt).collect()),
        ];
        for (i, c) in self.header.series.iter().enumerate() {
            columns.push((
                c.name.clone(),
                self.pending.iter().map(|r| r.values[i]).collect(),
            ));
        }
        for (name, values) in &columns {
            let ds = series.dataset(name).map_err(h5(&path, name))?;
            ds.resize(end).map_err(h5(&path, name))?;
            ds.write_slice(values.as_slice(), start..end)
                .map_err(h5(&path, name))?;
        }
        self.series_rows = end;
        self.pending.clear();
        Ok(())
    }

    fn write_points(
        &self,
        parent: &hdf5::Group,
        name: &str,
        prefix: &str,
        set: &PointSet,
    ) -> Result<GridRecord, OutputError> {
        let path = &self.path;
        let n = set.position.len();
        let field = format!("{prefix}/{name}");
        check_len(&format!("{field}/velocity"), n, set.velocity.len())?;
        let g = parent.create_group(name).map_err(h5(path, name))?;
        write_array(
            &g,
            "position",
            &flatten(&set.position),
            n,
            3,
            Some("m"),
            path,
        )?;
        write_array(
            &g,
            "velocity",
            &flatten(&set.velocity),
            n,
            3,
            Some("m/s"),
            path,
        )?;
        let ids: Vec<u32> = (0..n as u32).collect();
        write_array(&g, "connectivity", &ids, n, 1, None, path)?;
        let scalars = write_scalars(&g, &field, &set.scalars, n, path)?;
        Ok(GridRecord {
            count: n,
            scalars,
            vectors: vec!["velocity".to_string()],
        })
    }

    /// Writes snapshot number [`RunFile::snapshot_count`] (groups `/snapshots/<k>/`), the queued
    /// series rows, flushes the file and rewrites the XDMF sidecar. Returns the snapshot index.
    /// A frame with a wrong array length is refused before anything of it is written.
    pub fn write_snapshot(&mut self, frame: &OutputFrame) -> Result<usize, OutputError> {
        let k = self.snapshots.len();
        let prefix = format!("snapshots/{k}");
        self.check_frame(frame, &prefix)?;
        let path = self.path.clone();
        let snaps = self
            .file
            .group("snapshots")
            .map_err(h5(&path, "snapshots"))?;
        let g = snaps
            .create_group(&k.to_string())
            .map_err(h5(&path, &prefix))?;
        write_f64_attr(&g, "time", frame.time, &path)?;
        let mut record = SnapshotRecord {
            index: k,
            time: frame.time,
            fluid: None,
            grains: None,
            meshes: Vec::new(),
        };
        if let Some(fluid) = &frame.fluid {
            record.fluid = Some(self.write_points(&g, "fluid", &prefix, fluid)?);
        }
        if let Some(grains) = &frame.grains {
            record.grains = Some(self.write_points(&g, "grains", &prefix, grains)?);
        }
        if !frame.meshes.is_empty() {
            let mg = g.create_group("mesh").map_err(h5(&path, "mesh"))?;
            for fields in &frame.meshes {
                record.meshes.push(self.write_mesh_fields(
                    &mg,
                    &format!("{prefix}/mesh"),
                    fields,
                )?);
            }
        }
        self.write_pending_series()?;
        self.snapshots.push(record);
        self.flush()?;
        self.write_xdmf()?;
        Ok(k)
    }

    /// Checks every length of a frame against the particle and triangle counts.
    fn check_frame(&self, frame: &OutputFrame, prefix: &str) -> Result<(), OutputError> {
        for (name, set) in [("fluid", &frame.fluid), ("grains", &frame.grains)] {
            if let Some(set) = set {
                let n = set.position.len();
                check_len(&format!("{prefix}/{name}/velocity"), n, set.velocity.len())?;
                for s in &set.scalars {
                    check_len(&format!("{prefix}/{name}/{}", s.name), n, s.values.len())?;
                }
            }
        }
        for m in &frame.meshes {
            self.check_mesh_fields(m, &format!("{prefix}/mesh"))?;
        }
        Ok(())
    }

    fn check_mesh_fields(&self, m: &MeshFields, prefix: &str) -> Result<(), OutputError> {
        let geometry = self
            .header
            .meshes
            .iter()
            .find(|g| g.name == m.name)
            .ok_or_else(|| OutputError::UnknownBody {
                name: m.name.clone(),
            })?;
        let nt = geometry.triangles.len();
        if let Some(v) = &m.vertices {
            check_len(
                &format!("{prefix}/{}/vertices", m.name),
                geometry.vertices.len(),
                v.len(),
            )?;
        }
        for s in &m.scalars {
            check_len(
                &format!("{prefix}/{}/{}", m.name, s.name),
                nt,
                s.values.len(),
            )?;
        }
        for v in &m.vectors {
            check_len(
                &format!("{prefix}/{}/{}", m.name, v.name),
                nt,
                v.values.len(),
            )?;
        }
        Ok(())
    }

    fn write_mesh_fields(
        &self,
        parent: &hdf5::Group,
        prefix: &str,
        m: &MeshFields,
    ) -> Result<MeshRecord, OutputError> {
        let path = &self.path;
        self.check_mesh_fields(m, prefix)?;
        let nt = self
            .header
            .meshes
            .iter()
            .find(|g| g.name == m.name)
            .map_or(0, |g| g.triangles.len());
        let g = parent.create_group(&m.name).map_err(h5(path, &m.name))?;
        let field = format!("{prefix}/{}", m.name);
        if let Some(v) = &m.vertices {
            write_array(&g, "vertices", &flatten(v), v.len(), 3, Some("m"), path)?;
        }
        let scalars = write_scalars(&g, &field, &m.scalars, nt, path)?;
        let vectors = write_vectors(&g, &field, &m.vectors, nt, path)?;
        Ok(MeshRecord {
            name: m.name.clone(),
            moved: m.vertices.is_some(),
            scalars,
            vectors,
        })
    }

    /// Writes `checkpoint` and the report recorders' states `recorders` as `/checkpoint/<k>/`
    /// for the last snapshot k written (see [`super::checkpoint`]), with `next_output` the
    /// output counter of the next regular snapshot, keeping the newest `keep` checkpoints;
    /// flushes.
    pub fn write_checkpoint(
        &mut self,
        checkpoint: &WorldCheckpoint,
        recorders: &[RecorderState],
        next_output: u64,
        keep: usize,
    ) -> Result<(), OutputError> {
        self.write_pending_series()?;
        let snapshot = self.snapshots.len().saturating_sub(1);
        checkpoint::write(
            &self.file,
            &self.path,
            snapshot,
            next_output,
            checkpoint,
            recorders,
            keep,
        )
    }

    /// The series rows in the file (those written; queued rows not yet), in the layout of the
    /// header's columns. After [`RunFile::resume`] these are the steps before the checkpoint.
    pub fn read_series(&self) -> Result<Vec<SeriesRow>, OutputError> {
        let path = &self.path;
        let series = self.file.group("series").map_err(h5(path, "series"))?;
        let read = |name: &str| -> Result<Vec<f64>, OutputError> {
            let mut v = series
                .dataset(name)
                .and_then(|d| d.read_raw::<f64>())
                .map_err(h5(path, &format!("series/{name}")))?;
            if v.len() < self.series_rows {
                return Err(OutputError::Length {
                    field: format!("series/{name}"),
                    expected: self.series_rows,
                    got: v.len(),
                });
            }
            v.truncate(self.series_rows);
            Ok(v)
        };
        let time = read("time")?;
        let dt = read("dt")?;
        let columns = self
            .header
            .series
            .iter()
            .map(|c| read(&c.name))
            .collect::<Result<Vec<_>, _>>()?;
        Ok((0..self.series_rows)
            .map(|i| SeriesRow {
                time: time[i],
                dt: dt[i],
                values: columns.iter().map(|c| c[i]).collect(),
            })
            .collect())
    }

    /// The report recorders' states stored with checkpoint `snapshot` (see
    /// [`super::checkpoint::read_recorders`]; `None` for a checkpoint without them).
    pub fn read_recorders(
        &self,
        snapshot: usize,
    ) -> Result<Option<Vec<RecorderState>>, OutputError> {
        checkpoint::read_recorders(&self.file, &self.path, snapshot)
    }

    /// Writes a text attribute on the file's root (e.g. `scene_dir`).
    pub fn write_root_text(&self, name: &str, text: &str) -> Result<(), OutputError> {
        if self.file.attr(name).is_ok() {
            self.file.delete_attr(name).map_err(h5(&self.path, name))?;
        }
        write_text_attr(&self.file, name, text, &self.path)
    }

    /// Reopens the run file at `path` to continue from its checkpoint `at` (a complete one of
    /// [`super::checkpoint::list`]): removes the snapshots and checkpoints after it, cuts the
    /// series to the checkpoint's step count and removes the final per-triangle fields (the
    /// resumed run writes them again), and returns the file with the checkpoint.
    pub fn resume(
        path: &Path,
        header: &RunHeader,
        at: &CheckpointInfo,
    ) -> Result<(Self, WorldCheckpoint), OutputError> {
        let file = hdf5::File::open_rw(path).map_err(h5(path, "/"))?;
        let cp = checkpoint::read(&file, path, at.snapshot)?;
        let snaps = file.group("snapshots").map_err(h5(path, "snapshots"))?;
        let later = |g: &hdf5::Group, what: &str| -> Result<(), OutputError> {
            for name in g.member_names().map_err(h5(path, what))? {
                if name.parse::<usize>().is_ok_and(|k| k > at.snapshot) {
                    g.unlink(&name).map_err(h5(path, &name))?;
                }
            }
            Ok(())
        };
        later(&snaps, "snapshots")?;
        if file.link_exists(checkpoint::CHECKPOINT_GROUP) {
            let g = file
                .group(checkpoint::CHECKPOINT_GROUP)
                .map_err(h5(path, checkpoint::CHECKPOINT_GROUP))?;
            later(&g, checkpoint::CHECKPOINT_GROUP)?;
        }
        let rows = at.steps as usize;
        let series = file.group("series").map_err(h5(path, "series"))?;
        for name in series.member_names().map_err(h5(path, "series"))? {
            let ds = series.dataset(&name).map_err(h5(path, &name))?;
            let have = ds.shape().first().copied().unwrap_or(0);
            if have < rows {
                return Err(OutputError::Invalid {
                    field: format!("series/{name}"),
                    message: format!(
                        "{have} rows but the checkpoint is at step {rows}: the file is damaged"
                    ),
                });
            }
            ds.resize(rows).map_err(h5(path, &name))?;
        }
        let meshes = file.group("mesh").map_err(h5(path, "mesh"))?;
        for body in meshes.member_names().map_err(h5(path, "mesh"))? {
            let g = meshes.group(&body).map_err(h5(path, &body))?;
            for m in g.member_names().map_err(h5(path, &body))? {
                if m != "vertices" && m != "triangles" {
                    g.unlink(&m).map_err(h5(path, &m))?;
                }
            }
        }
        let mut snapshots = Vec::with_capacity(at.snapshot + 1);
        for k in 0..=at.snapshot {
            snapshots.push(super::resume::snapshot_record(&snaps, k, path)?);
        }
        let run = Self {
            file,
            path: path.to_path_buf(),
            header: header.clone(),
            snapshots,
            series_rows: rows,
            pending: Vec::new(),
        };
        run.flush()?;
        run.write_xdmf()?;
        Ok((run, cp))
    }

    /// Orders the field names of the snapshot records read back by [`RunFile::resume`] like
    /// those of `frame` (the order the writer used), so the XDMF sidecar of a resumed run is the
    /// straight run's; names `frame` lacks keep their (sorted) place at the end.
    pub fn align_records(&mut self, frame: &OutputFrame) -> Result<(), OutputError> {
        fn order(names: &mut [String], like: &[String]) {
            names.sort_by_key(|n| like.iter().position(|l| l == n).unwrap_or(usize::MAX));
        }
        let names = |p: &Option<PointSet>| -> Vec<String> {
            p.as_ref()
                .map(|p| p.scalars.iter().map(|s| s.name.clone()).collect())
                .unwrap_or_default()
        };
        let (fluid, grains) = (names(&frame.fluid), names(&frame.grains));
        for r in &mut self.snapshots {
            if let Some(g) = &mut r.fluid {
                order(&mut g.scalars, &fluid);
            }
            if let Some(g) = &mut r.grains {
                order(&mut g.scalars, &grains);
            }
            let mut meshes = Vec::with_capacity(r.meshes.len());
            for m in &frame.meshes {
                if let Some(k) = r.meshes.iter().position(|x| x.name == m.name) {
                    let mut rec = r.meshes.remove(k);
                    let s: Vec<String> = m.scalars.iter().map(|x| x.name.clone()).collect();
                    let v: Vec<String> = m.vectors.iter().map(|x| x.name.clone()).collect();
                    order(&mut rec.scalars, &s);
                    order(&mut rec.vectors, &v);
                    meshes.push(rec);
                }
            }
            meshes.append(&mut r.meshes);
            r.meshes = meshes;
        }
        self.write_xdmf()
    }

    /// Flushes the queued series rows and the HDF5 file to disk.
    pub fn flush(&self) -> Result<(), OutputError> {
        self.file.flush().map_err(h5(&self.path, "/"))
    }

    /// Rewrites the XDMF sidecar for the snapshots written so far.
    fn write_xdmf(&self) -> Result<(), OutputError> {
        let h5_name = self
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let text = xdmf::document(&h5_name, &self.header.meshes, &self.snapshots);
        let xdmf_path = self.xdmf_path();
        std::fs::write(&xdmf_path, text).map_err(|e| OutputError::Io {
            path: xdmf_path.display().to_string(),
            message: e.to_string(),
        })
    }

    /// Writes the final per-triangle fields under `/mesh/<body>/`, the queued series rows, and
    /// closes the file.
    pub fn finish(mut self, final_fields: &[MeshFields]) -> Result<(), OutputError> {
        for m in final_fields {
            self.check_mesh_fields(m, "mesh")?;
        }
        let path = self.path.clone();
        let meshes = self.file.group("mesh").map_err(h5(&path, "mesh"))?;
        for m in final_fields {
            let g = meshes.group(&m.name).map_err(h5(&path, &m.name))?;
            let nt = self
                .header
                .meshes
                .iter()
                .find(|h| h.name == m.name)
                .map_or(0, |h| h.triangles.len());
            let field = format!("mesh/{}", m.name);
            write_scalars(&g, &field, &m.scalars, nt, &path)?;
            write_vectors(&g, &field, &m.vectors, nt, &path)?;
        }
        self.write_pending_series()?;
        self.flush()
    }
}
