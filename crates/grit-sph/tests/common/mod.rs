//! Set-ups shared by the guard tests (`sliver_corner_guard.rs`, `sliver_triangle_guard.rs`).
#![allow(dead_code)]

use glam::DVec3;
use grit_sph::*;

/// A solver for one lone particle at spacing `dx` (m): Tait water with sound speed `c` (m/s), no
/// viscosity, no gravity, in the box [-`half`, `half`]^3 (m).
pub fn lone_particle_solver(dx: f64, c: f64, half: f64) -> SphSolver {
    let phase = FluidPhase::tait_water(c, 0.0, 0.0);
    let domain = Domain {
        min: DVec3::splat(-half),
        max: DVec3::splat(half),
        periodic: [false; 3],
    };
    let mut settings = SphSettings::new(dx, phase, domain);
    settings.gravity = DVec3::ZERO;
    SphSolver::new(settings).unwrap()
}

/// Triangle 2671 of the three-bucket Pelton runner's bucket (edges 1.45 / 1.52 / 2.46 mm;
/// body frame, copied in mm), shifted so its centroid is the origin, in metres.
pub fn sliver_2671() -> Vec<DVec3> {
    let c = [
        DVec3::new(1.8235537190082645, 11.781818181818183, 11.0),
        DVec3::new(0.7735537190082634, 11.781818181818183, 12.0),
        DVec3::new(0.0, 13.090909090909092, 12.0),
    ];
    let centre = (c[0] + c[1] + c[2]) / 3.0;
    c.iter().map(|p| (*p - centre) * 1e-3).collect()
}

/// That triangle as a Monaghan-Kajtar wall of negligible strength (1e-30 m^2/s^2: the guard is
/// the only wall force) at spacing `dx`, with its unit normal; checks it gets one sample.
pub fn sliver_wall(dx: f64) -> (Vec<WallSet>, Vec<DVec3>, DVec3) {
    let v = sliver_2671();
    let model = WallModel::MonaghanKajtar { strength: 1e-30 };
    let walls = vec![WallSet::from_triangles(&v, &[[0, 1, 2]], dx, 1, model).unwrap()];
    let n = walls[0].normal[0];
    let samples = walls[0].depth.iter().filter(|d| **d <= 0.5 * dx).count();
    assert_eq!(samples, 1, "a sliver below dx^2 gets one surface sample");
    (walls, v, n)
}

/// Barycentric start points on a triangle: its centroid and one point near each corner (0.97 of
/// the way to it, 0.015 towards each other corner), labelled.
pub fn centroid_and_corners() -> [(&'static str, [f64; 3]); 4] {
    let near = |k: usize| {
        let mut b = [0.015; 3];
        b[k] = 0.97;
        b
    };
    [
        ("centroid", [1.0 / 3.0; 3]),
        ("corner 0", near(0)),
        ("corner 1", near(1)),
        ("corner 2", near(2)),
    ]
}
