//! Turning a [`World`] into the output layer's data model: the run header (bodies' meshes,
//! series columns), snapshot frames, per-triangle fields and per-step series rows.

use glam::DVec3;
use grit_couple::world::{BodyState, StepStats, World};
use grit_mesh::Motion;

use crate::output::{
    MeshFields, MeshGeometry, NamedScalars, NamedVectors, OutputFrame, PointSet, RunHeader,
    SeriesColumn, SeriesRow,
};
use crate::report::SeriesPoint;

/// The header of a run file for `world` (scene text stored verbatim).
pub fn header(world: &World, scene_text: &str) -> RunHeader {
    let meshes = world
        .bodies()
        .iter()
        .map(|b| MeshGeometry {
            name: b.name.clone(),
            vertices: world_vertices(b),
            triangles: b.body.mesh.triangles().to_vec(),
        })
        .collect();
    RunHeader {
        scene_name: world.scene().name.clone(),
        scene_text: scene_text.to_string(),
        meshes,
        series: series_columns(world),
    }
}

/// The body's vertices in the world frame [m].
fn world_vertices(b: &BodyState) -> Vec<DVec3> {
    b.body
        .mesh
        .vertices()
        .iter()
        .map(|v| b.body.to_world(*v))
        .collect()
}

/// Series columns besides time and dt: counts, interactions and the fluid force on each body.
fn series_columns(world: &World) -> Vec<SeriesColumn> {
    let mut c = vec![
        SeriesColumn::new("fluid_count", "1"),
        SeriesColumn::new("grain_count", "1"),
        SeriesColumn::new("fluid_interactions", "1"),
        SeriesColumn::new("fluid_grain_interactions", "1"),
        SeriesColumn::new("grain_contacts", "1"),
        SeriesColumn::new("grain_wall_contacts", "1"),
        SeriesColumn::new("impacts", "1"),
        SeriesColumn::new("wall_seconds", "s"),
    ];
    for b in world.bodies() {
        for axis in ["x", "y", "z"] {
            c.push(SeriesColumn::new(&format!("force_{}_{axis}", b.name), "N"));
        }
    }
    c
}

/// The series row of one step, matching [`series_columns`].
pub fn series_row(world: &World, s: &StepStats) -> SeriesRow {
    let mut values = vec![
        s.fluid_count as f64,
        s.grain_count as f64,
        s.fluid_interactions as f64,
        s.fluid_grain_interactions as f64,
        s.grain_contacts as f64,
        s.grain_wall_contacts as f64,
        s.impacts as f64,
        s.phase_seconds.iter().sum(),
    ];
    for k in 0..world.bodies().len() {
        let f = s.body_fluid_force.get(k).copied().unwrap_or(DVec3::ZERO);
        values.extend([f.x, f.y, f.z]);
    }
    SeriesRow {
        time: s.time,
        dt: s.dt,
        values,
    }
}

/// Values of a [`series_row`] before the body forces (the columns of [`series_columns`] up to
/// `wall_seconds`).
const COUNT_COLUMNS: usize = 8;

/// What a report recorder saw in the step of `row` (a row written by [`series_row`], e.g. read
/// back from a file): the series point and the fluid force on body `body` [N]. `None` when the
/// row is too short for that body.
pub fn recorded_step(row: &SeriesRow, body: usize) -> Option<(SeriesPoint, DVec3)> {
    let v = &row.values;
    let f = COUNT_COLUMNS + 3 * body;
    if v.len() < f + 3 {
        return None;
    }
    // Counts are stored as f64, exact below 2^53.
    let point = SeriesPoint {
        time: row.time,
        dt: row.dt,
        fluid_count: v[0] as u64,
        grain_count: v[1] as u64,
        fluid_interactions: v[2] as u64,
        fluid_grain_interactions: v[3] as u64,
        grain_contacts: v[4] as u64,
        grain_wall_contacts: v[5] as u64,
    };
    Some((point, DVec3::new(v[f], v[f + 1], v[f + 2])))
}

/// Per-triangle fields of a body: `wear/<model>` volume [m^3], `depth/<model>` [m], `impacts`,
/// and `fluid_force` [N] of the last step.
pub fn mesh_fields(b: &BodyState, with_vertices: bool) -> MeshFields {
    let mut scalars = Vec::new();
    if let Some(ledger) = &b.ledger {
        for (m, label) in ledger.model_labels().iter().enumerate() {
            if let Some(v) = ledger.volume(m) {
                scalars.push(NamedScalars::new(
                    &format!("wear/{label}"),
                    "m^3",
                    v.to_vec(),
                ));
            }
            if let Some(d) = ledger.depth(m) {
                scalars.push(NamedScalars::new(&format!("depth/{label}"), "m", d));
            }
        }
        let impacts = ledger
            .impacts_per_triangle()
            .iter()
            .map(|&n| n as f64)
            .collect();
        scalars.push(NamedScalars::new("impacts", "1", impacts));
    }
    let n = b.body.mesh.triangle_count();
    let mut force = b.triangle_fluid_force.clone();
    force.resize(n, DVec3::ZERO);
    let moving = !matches!(b.body.motion, Motion::Fixed);
    MeshFields {
        name: b.name.clone(),
        vertices: (with_vertices && moving).then(|| world_vertices(b)),
        scalars,
        vectors: vec![NamedVectors::new("fluid_force", "N", force)],
    }
}

/// The snapshot frame of the world now.
pub fn frame(world: &World) -> OutputFrame {
    let fluid = world.fluid().map(|f| PointSet {
        position: f.position.clone(),
        velocity: f.velocity.clone(),
        scalars: vec![
            NamedScalars::new("density", "kg/m^3", f.density.clone()),
            NamedScalars::new("pressure", "Pa", f.pressure.clone()),
        ],
    });
    let grains = world.grains().map(|g| PointSet {
        position: g.position.clone(),
        velocity: g.velocity.clone(),
        scalars: vec![
            NamedScalars::new("radius", "m", g.radius.clone()),
            NamedScalars::new("parcel_weight", "1", world.parcel_weights().to_vec()),
        ],
    });
    OutputFrame {
        time: world.time(),
        fluid,
        grains,
        meshes: world
            .bodies()
            .iter()
            .map(|b| mesh_fields(b, true))
            .collect(),
    }
}
