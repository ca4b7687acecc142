//! Contact forces on wall bodies (`DemStepReport::wall_loads`): grains resting on a plate put
//! exactly their weight on it (static equilibrium, Newton's third law), with no moment about the
//! point under them; checked for an analytic plane and a triangle-mesh plate, one grain and a
//! stack of two (grain-grain forces must not leak into the wall load).

use glam::DVec3;
use grit_dem::{
    ContactModel, Damping, DemConfig, DemMaterial, DemSolver, Grains, PlaneWall, WallRef,
};
use grit_mesh::{Body, Motion, SurfaceMesh};

fn plate_mesh() -> Body {
    // A closed, outward box 8 x 8 mm wide, 1 mm thick, top face at z = 0.
    let (a, b) = (4e-3, -1e-3);
    let v = vec![
        DVec3::new(-a, -a, b),
        DVec3::new(a, -a, b),
        DVec3::new(a, a, b),
        DVec3::new(-a, a, b),
        DVec3::new(-a, -a, 0.0),
        DVec3::new(a, -a, 0.0),
        DVec3::new(a, a, 0.0),
        DVec3::new(-a, a, 0.0),
    ];
    let tri = vec![
        [0, 2, 1],
        [0, 3, 2],
        [4, 5, 6],
        [4, 6, 7],
        [0, 1, 5],
        [0, 5, 4],
        [1, 2, 6],
        [1, 6, 5],
        [2, 3, 7],
        [2, 7, 6],
        [3, 0, 4],
        [3, 4, 7],
    ];
    Body::new(
        "plate",
        SurfaceMesh::from_triangles(v, tri).unwrap(),
        Motion::Fixed,
    )
    .unwrap()
}

/// Settles `count` stacked glass grains (radius 1 mm) at (x0, y0) on the wall and returns the
/// load on it with the total weight.
fn settled_load(walls: &[WallRef], count: usize, x0: f64, y0: f64) -> (grit_dem::WallLoad, f64) {
    let glass = DemMaterial::elastic(2500.0, 6.3e10, 0.23);
    let g = 9.81;
    let config = DemConfig {
        contact: ContactModel {
            damping: Damping::Viscoelastic { restitution: 0.3 },
            ..Default::default()
        },
        gravity: DVec3::new(0.0, 0.0, -g),
        ..Default::default()
    };
    let mut solver = DemSolver::new(config, vec![glass]).unwrap();
    let mut grains = Grains::new();
    let r = 1e-3;
    for k in 0..count {
        let z = r + k as f64 * 2.0 * r;
        grains
            .push_sphere(DVec3::new(x0, y0, z), DVec3::ZERO, r, 0, &[glass])
            .unwrap();
    }
    let weight: f64 = grains.mass.iter().map(|m| m * g).sum();
    let dt = 2.5e-7; // below 0.25 Rayleigh times of the grain pair (0.27 us)
    let mut t = 0.0;
    let mut load = grit_dem::WallLoad::default();
    // 0.02 s: a few hundred periods of the contact oscillation (about 80 us), damped out.
    for _ in 0..80_000 {
        let rep = solver.step(&mut grains, walls, &[], t, dt).unwrap();
        load = rep.wall_loads[0];
        t += dt;
    }
    (load, weight)
}

#[test]
fn resting_grains_put_their_weight_on_the_plate() {
    let plane = [WallRef::Plane(PlaneWall::half_space(
        DVec3::ZERO,
        DVec3::Z,
        0,
    ))];
    let body = plate_mesh();
    let mesh = [WallRef::Mesh {
        body: &body,
        material: 0,
    }];
    for (name, walls) in [("plane", &plane[..]), ("mesh", &mesh[..])] {
        for count in [1, 2] {
            let (x0, y0) = (1.5e-3, -0.5e-3);
            let (load, weight) = settled_load(walls, count, x0, y0);
            let err = (load.force - DVec3::new(0.0, 0.0, -weight)).length() / weight;
            // Moment about the point under the stack (on the plate surface).
            let moment = load.torque_about(DVec3::new(x0, y0, 0.0)).length() / (weight * 1e-3);
            println!(
                "{name}, {count} grain(s): load {:?} N, weight {weight:.6e} N, relative error {err:.2e}, moment/(W r) {moment:.2e}",
                load.force
            );
            assert!(err < 1e-9, "{name} {count}: {err}");
            assert!(moment < 1e-9, "{name} {count}: moment {moment}");
        }
    }
}
