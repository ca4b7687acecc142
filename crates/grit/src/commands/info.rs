//! `grit info FILE`: what a run file holds.

use std::fmt::Write;
use std::path::Path;

use super::CliError;
use crate::output::FileSummary;

/// The summary text of the run file at `path`.
pub fn info(path: &Path) -> Result<String, CliError> {
    let s = FileSummary::read(path)?;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: grit {} run of scene `{}`",
        path.display(),
        s.version,
        s.scene_name
    );
    let _ = writeln!(
        out,
        "  series: {} rows of {}",
        s.series_rows,
        s.series_columns.join(", ")
    );
    for m in &s.meshes {
        let _ = writeln!(
            out,
            "  mesh {}: {} vertices, {} triangles; fields: {}",
            m.name,
            m.vertices,
            m.triangles,
            if m.fields.is_empty() {
                "none".to_string()
            } else {
                m.fields.join(", ")
            }
        );
    }
    let _ = writeln!(out, "  snapshots: {}", s.snapshots.len());
    for snap in &s.snapshots {
        let _ = writeln!(
            out,
            "    {:>4}  t = {:.6e} s  fluid {:>9}  grains {:>9}",
            snap.index, snap.time, snap.fluid, snap.grains
        );
    }
    let complete = s.checkpoints.iter().filter(|c| c.complete).count();
    let _ = writeln!(
        out,
        "  checkpoints: {complete} complete{}",
        if complete > 0 {
            " (continue with `grit resume FILE [--end-time T]`)"
        } else {
            ""
        }
    );
    for c in &s.checkpoints {
        let _ = writeln!(
            out,
            "    snapshot {:>4}  t = {:.6e} s  step {:>9}{}",
            c.snapshot,
            c.time,
            c.steps,
            if c.complete {
                ""
            } else {
                "  (incomplete: ignored)"
            }
        );
    }
    Ok(out)
}
