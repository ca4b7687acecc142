//! Reading back what a resumed run needs to keep the XDMF sidecar whole: the record of each
//! snapshot already in the file (time, point-set sizes and field names, mesh fields).

use std::path::Path;

use super::OutputError;
use super::writer::h5;
use super::xdmf::{GridRecord, MeshRecord, SnapshotRecord};

/// Dataset paths below `g` with their rank, sorted.
fn datasets(g: &hdf5::Group, prefix: &str, out: &mut Vec<(String, usize)>) {
    for name in g.member_names().unwrap_or_default() {
        let full = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}/{name}")
        };
        if let Ok(sub) = g.group(&name) {
            datasets(&sub, &full, out);
        } else if let Ok(d) = g.dataset(&name) {
            out.push((full, d.ndim()));
        }
    }
    out.sort();
}

fn grid(g: &hdf5::Group) -> GridRecord {
    let count = g
        .dataset("position")
        .map(|d| d.shape().first().copied().unwrap_or(0))
        .unwrap_or(0);
    let mut all = Vec::new();
    datasets(g, "", &mut all);
    GridRecord {
        count,
        scalars: all
            .into_iter()
            .filter(|(n, rank)| *rank == 1 && n != "connectivity")
            .map(|(n, _)| n)
            .collect(),
        vectors: vec!["velocity".to_string()],
    }
}

/// The record of `/snapshots/<k>/` as the writer made it.
pub fn snapshot_record(
    snaps: &hdf5::Group,
    k: usize,
    path: &Path,
) -> Result<SnapshotRecord, OutputError> {
    let name = k.to_string();
    let g = snaps.group(&name).map_err(|_| OutputError::NotARunFile {
        path: path.display().to_string(),
        missing: format!("group snapshots/{k} (a checkpoint refers to it)"),
    })?;
    let time = g
        .attr("time")
        .and_then(|a| a.read_scalar::<f64>())
        .map_err(h5(path, &format!("snapshots/{k}/time")))?;
    let mut meshes = Vec::new();
    if let Ok(mg) = g.group("mesh") {
        for body in mg.member_names().unwrap_or_default() {
            let Ok(bg) = mg.group(&body) else {
                continue;
            };
            let mut all = Vec::new();
            datasets(&bg, "", &mut all);
            let moved = all.iter().any(|(n, _)| n == "vertices");
            let (mut scalars, mut vectors) = (Vec::new(), Vec::new());
            for (n, rank) in all {
                if n == "vertices" {
                    continue;
                }
                if rank == 1 {
                    scalars.push(n);
                } else {
                    vectors.push(n);
                }
            }
            meshes.push(MeshRecord {
                name: body,
                moved,
                scalars,
                vectors,
            });
        }
    }
    Ok(SnapshotRecord {
        index: k,
        time,
        fluid: g.group("fluid").ok().map(|f| grid(&f)),
        grains: g.group("grains").ok().map(|f| grid(&f)),
        meshes,
    })
}
