//! `grit check SCENE`: parse and validate without running; the derived numbers an engineer
//! wants before a long run.

use std::fmt::Write;
use std::path::Path;

use super::CliError;
use crate::scene_file;

/// Validates the scene at `path`; returns the report text, or every problem.
pub fn check(path: &Path) -> Result<String, CliError> {
    let loaded = scene_file::load(path)?;
    loaded
        .scene
        .validate(&loaded.base_dir)
        .map_err(CliError::Invalid)?;
    let d = loaded.scene.derived();
    let s = &loaded.scene;
    let mut out = String::new();
    let _ = writeln!(out, "scene `{}` ({}): valid", s.name, path.display());
    let _ = writeln!(
        out,
        "  end time              {:.6e} s, output every {:.3e} s",
        s.end_time, s.output.every
    );
    let _ = writeln!(out, "  reference speed       {:.4} m/s", d.reference_speed);
    if let Some(h) = d.smoothing_length {
        let _ = writeln!(out, "  smoothing length h    {h:.4e} m");
    }
    if let (Some(c), Some(m)) = (d.sound_speed, d.mach) {
        let _ = writeln!(out, "  sound speed           {c:.4} m/s (Mach {m:.4})");
    }
    let _ = writeln!(
        out,
        "  fluid particles       {} at t = 0, {} emitted",
        d.fluid_initial, d.fluid_emitted
    );
    let _ = writeln!(
        out,
        "  grains (parcels)      {} at t = 0, {} emitted",
        d.grains_initial, d.grains_emitted
    );
    let _ = writeln!(out, "  peak particles        {}", d.peak_particles);
    for (k, f) in d.jet_flow.iter().enumerate() {
        let _ = writeln!(
            out,
            "  jet {k} flow            {f:.4} of rho (pi d^2/4) V (the nozzle's ring packing at this spacing)"
        );
    }
    for limit in &d.dt_limits {
        let _ = writeln!(
            out,
            "  dt limit {:<12} {:.4e} s",
            format!("{:?}", limit.kind),
            limit.dt
        );
    }
    if let Some(kind) = d.binding {
        let _ = writeln!(out, "  binding limit         {kind:?}");
    }
    let _ = writeln!(
        out,
        "  grain sub-steps       {} per fluid step",
        d.grain_substeps
    );
    let dt = d
        .fluid_dt
        .or(d.grain_dt)
        .or_else(|| d.smallest_limit().map(|l| l.dt));
    if let Some(dt) = dt.filter(|dt| *dt > 0.0) {
        let _ = writeln!(
            out,
            "  estimated steps       {:.0}",
            (s.end_time / dt).ceil()
        );
    }
    let _ = writeln!(
        out,
        "  estimated memory      {:.1} MiB",
        d.memory_bytes as f64 / (1024.0 * 1024.0)
    );
    Ok(out)
}
