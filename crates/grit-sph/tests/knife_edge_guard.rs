//! The no-penetration guard must never put a particle back INTO the wall (issue 5 "zero
//! particles through the wall", issue 10 Pelton stability).
//!
//! Measured cause of the last leak of the stationary quick Pelton preset (1 fluid particle
//! inside the steel from 2.566 ms, `bench_pelton --trace-entries`): at the bucket's side rim
//! the cup surface meets the side wall z = +B/2 in a knife edge (34 deg of steel). The particle
//! sat OUTSIDE the steel, 0.04 mm in front of the side wall, and crossed the extended plane of
//! a cup triangle (grit-mesh bucket triangle 1022) 1.10 mm (0.74 dx) from that triangle's
//! sample, i.e. inside the sample's disc patch (0.75 dx) but beyond the triangle itself. The
//! guard put it back 0.05 dx along that triangle's normal (-0.683, 0.290, -0.670), and that
//! step carried it through the side wall into the steel, where no wall force acts.
//!
//! The geometry below is that corner, in units of dx, copied from the bucket (pelton_quick:
//! dx = 1.5 mm; vertices from grit_mesh::bucket with jet diameter 10 mm, cells 32 x 22): the
//! side wall S is the plane z = 0 (normal +z, steel below), the cup triangle T1 = (P, R2, R)
//! and its neighbour T2 = (P, Q, R2) meet S along the y axis. Expected: after the guard acts
//! the particle is still on the wet side of S (z > 0), exactly (no tolerance: a geometric
//! test), for a wall at rest (`wall_guard.rs`; the moving-wall guard does not check its
//! put-back, see `moving_wall_guard.rs`).
//!
//! Since the guard's patch on a mesh is the sample's own sub-triangle (session 5, issue 10:
//! the disc left sliver corners uncovered, `tests/sliver_corner_guard.rs`), these crossings,
//! which lie beside T1 and outside the steel, no longer engage the guard at all: the test now
//! also asserts that (with the disc it stopped all four and relied on the put-back check).

use glam::DVec3;
use grit_sph::*;

/// Water with a given sound speed (m/s), no viscosity: the lone particle has no neighbours.
fn water() -> FluidPhase {
    FluidPhase::tait_water(100.0, 0.0, 0.0)
}

/// Runs one step of a lone particle that starts `gap` (in dx) on the wet side of T1's plane
/// at the point `on_plane` (in dx, on T1's extended plane, above S) and drifts into that
/// plane at `speed` (m/s); the walls are at rest.
/// Returns the particle's end position (in dx), T1's unit normal and the guard count.
fn corner_step(on_plane: DVec3, gap: f64, speed: f64) -> (DVec3, DVec3, usize) {
    let dx = 1e-3;
    let domain = Domain {
        min: DVec3::splat(-0.01),
        max: DVec3::splat(0.01),
        periodic: [false; 3],
    };
    let mut settings = SphSettings::new(dx, water(), domain);
    settings.gravity = DVec3::ZERO;
    let mut solver = SphSolver::new(settings).unwrap();
    // P, Q on the rim edge (the y axis); R, R2 one cup row in (z = -2/3 dx): the bucket's
    // vertices (x, y, z) = (0, -5.236, 16), (0, -3.927, 16), (0.981, -5.236, 15),
    // (1.536, -3.927, 15) mm, shifted by (0, 5.236, 16) mm and divided by dx = 1.5 mm.
    let p = DVec3::ZERO;
    let q = DVec3::new(0.0, 0.873, 0.0);
    let r = DVec3::new(0.654, 0.0, -0.667);
    let r2 = DVec3::new(1.024, 0.873, -0.667);
    let v = [
        p,
        q,
        r,
        r2,
        // S: the side wall z = 0, x in [0, 3] dx (steel below it, between S and the cup).
        DVec3::new(0.0, -2.0, 0.0),
        DVec3::new(3.0, -2.0, 0.0),
        DVec3::new(3.0, 3.0, 0.0),
        DVec3::new(0.0, 3.0, 0.0),
    ]
    .map(|x| x * dx);
    // Counter-clockwise seen from the fluid: T1, T2 face -x (the cup), S faces +z.
    let tri = [[0, 3, 2], [0, 1, 3], [4, 5, 6], [4, 6, 7]];
    // Monaghan-Kajtar walls of negligible strength (1e-30 m^2/s^2): the guard is the only
    // wall force, so the test sees the guard alone.
    let model = WallModel::MonaghanKajtar { strength: 1e-30 };
    let mut walls = vec![WallSet::from_triangles(&v, &tri, dx, 1, model).unwrap()];
    let n1 = (r2 - p).cross(r - p).normalize();
    let mut fluid = Fluid::new();
    let m = solver.particle_mass(0);
    let x0 = (on_plane + n1 * gap) * dx;
    fluid.push(x0, -n1 * speed, 1000.0, m, 0);
    let (dt, _) = solver.stable_dt(&fluid);
    assert!(
        speed * dt > gap * dx,
        "the drift ({} dx) must cross T1's plane ({gap} dx away)",
        speed * dt / dx
    );
    let report = solver.step(&mut fluid, &mut walls, None, dt).unwrap();
    (fluid.position[0] / dx, n1, report.guarded)
}

/// The point of T1's extended plane at height `z` (dx) above S and `y` (dx) along the edge.
fn on_t1_plane(n1: DVec3, y: f64, z: f64) -> DVec3 {
    // n1 . (x, y, z) = 0 through P = 0.
    DVec3::new(-(n1.y * y + n1.z * z) / n1.x, y, z)
}

#[test]
fn put_back_at_a_knife_edge_stays_out_of_the_steel() {
    // T1's unit normal from the same vertices (checked against the bucket's triangle 1022).
    let (_, n1, _) = corner_step(DVec3::new(0.0, 0.6, 1.0), 0.001, 1.0);
    assert!(
        (n1 - DVec3::new(-0.683, 0.290, -0.670)).length() < 2e-3,
        "T1 normal {n1}"
    );
    let mut guarded = 0;
    // Crossing points on T1's plane above S (z > 0, x > 0): outside the steel but within
    // 0.75 dx of T1's sample (beside T1 itself); the bucket's particle crossed at
    // (0.31, 0.80, 0.027) dx.
    for (y, z) in [(0.6, 0.015), (0.8, 0.027), (0.5, 0.01), (0.7, 0.04)] {
        let c = on_t1_plane(n1, y, z);
        assert!(c.x > 0.0 && c.x < 3.0, "above S: {c}");
        // Driven slowly: 1 m/s = 0.01 of the sound speed, 0.001 dx from the plane.
        let (x, _, g) = corner_step(c, 0.001, 1.0);
        guarded += g;
        assert!(
            x.z > 0.0,
            "put back through the side wall into the steel: crossing {c} dx, end {x} dx"
        );
    }
    // Beside T1 there is no steel behind its plane: the sub-triangle patch lets these drifts
    // pass (the disc patch stopped all four, guarded = 4).
    assert_eq!(guarded, 0, "guard stops beside the triangle: {guarded}");
}
