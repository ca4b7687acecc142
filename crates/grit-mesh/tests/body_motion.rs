//! Bodies: prescribed motions evaluated exactly, point velocities equal to the time derivative
//! of material-point positions, and a free rigid body that obeys Newton-Euler.

use glam::{DQuat, DVec3};
use grit_mesh::{Body, Motion, Pose, primitives};

fn cube() -> grit_mesh::SurfaceMesh {
    primitives::box_mesh(DVec3::new(0.1, 0.2, 0.3), 1).unwrap()
}

/// Central difference of a material point's world position equals point_velocity.
fn check_point_velocity(mut body: Body, t: f64) {
    let p_body = DVec3::new(0.05, -0.1, 0.2);
    let h = 1e-6;
    body.advance(0.0, t - h, DVec3::ZERO, DVec3::ZERO);
    let before = body.to_world(p_body);
    body.advance(t - h, 2.0 * h, DVec3::ZERO, DVec3::ZERO);
    let after = body.to_world(p_body);
    body.advance(t + h, -h, DVec3::ZERO, DVec3::ZERO); // negative dt is ignored
    let mut mid = body.clone();
    mid.advance(0.0, t, DVec3::ZERO, DVec3::ZERO);
    let fd = (after - before) / (2.0 * h);
    let v = mid.point_velocity(mid.to_world(p_body));
    assert!(
        (fd - v).length() < 1e-6 * v.length().max(1.0),
        "{fd} vs {v}"
    );
}

#[test]
fn rotating_body_matches_the_rotation_about_its_axis() {
    // Runner-like rotation: 50 rad/s about z through (0, -0.5, 0).
    let motion = Motion::Rotating {
        axis_point: DVec3::new(0.0, -0.5, 0.0),
        axis: DVec3::new(0.0, 0.0, 2.0),
        angular_velocity: 50.0,
        initial_angle: 0.0,
    };
    let mut body = Body::new("runner", cube(), motion.clone()).unwrap();
    let t = 0.01;
    body.advance(0.0, t, DVec3::ZERO, DVec3::ZERO);
    // The body origin (0,0,0) at radius 0.5 has turned by 0.5 rad.
    let o = body.to_world(DVec3::ZERO);
    let want = DVec3::new(-0.5 * (0.5f64).sin(), -0.5 + 0.5 * (0.5f64).cos(), 0.0);
    assert!((o - want).length() < 1e-14, "{o} vs {want}");
    assert!((body.to_body(o)).length() < 1e-14);
    assert!((body.angular_velocity - DVec3::Z * 50.0).length() < 1e-14);
    // Surface speed omega r at the origin.
    assert!((body.point_velocity(o).length() - 25.0).abs() < 1e-12);
    check_point_velocity(Body::new("r", cube(), motion).unwrap(), 0.013);
}

#[test]
fn constant_velocity_and_tabulated_motions() {
    let v = DVec3::new(1.0, -2.0, 0.5);
    let mut body = Body::new("slider", cube(), Motion::ConstantVelocity { velocity: v })
        .unwrap()
        .with_pose(Pose {
            position: DVec3::X,
            rotation: DQuat::IDENTITY,
        });
    body.advance(0.0, 0.2, DVec3::ZERO, DVec3::ZERO);
    assert!((body.pose.position - (DVec3::X + v * 0.2)).length() < 1e-15);
    assert_eq!(body.point_velocity(DVec3::new(5.0, 5.0, 5.0)), v);
    let table = Motion::Tabulated {
        times: vec![0.0, 1.0, 3.0],
        positions: vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 2.0, 0.0)],
        rotations: vec![
            DQuat::IDENTITY,
            DQuat::from_rotation_z(0.4),
            DQuat::from_rotation_z(1.0),
        ],
    };
    let mut body = Body::new("table", cube(), table.clone()).unwrap();
    body.advance(0.0, 2.0, DVec3::ZERO, DVec3::ZERO);
    assert!((body.pose.position - DVec3::new(1.0, 1.0, 0.0)).length() < 1e-14);
    let angle = body.pose.rotation.to_axis_angle();
    assert!((angle.1 - 0.7).abs() < 1e-12 && (angle.0 - DVec3::Z).length() < 1e-9);
    assert!((body.angular_velocity - DVec3::Z * 0.3).length() < 1e-12);
    check_point_velocity(Body::new("t", cube(), table.clone()).unwrap(), 0.5);
    // Bad tables are refused.
    let bad = Motion::Tabulated {
        times: vec![0.0, 0.0],
        positions: vec![DVec3::ZERO; 2],
        rotations: vec![DQuat::IDENTITY; 2],
    };
    assert!(Body::new("bad", cube(), bad).is_err());
    let bad_axis = Motion::Rotating {
        axis_point: DVec3::ZERO,
        axis: DVec3::ZERO,
        angular_velocity: 1.0,
        initial_angle: 0.0,
    };
    assert!(Body::new("bad", cube(), bad_axis).is_err());
}

#[test]
fn free_body_falls_and_spins_as_newton_euler_says() {
    // Drop under gravity: z = z0 - g t^2 / 2. Semi-implicit Euler is exact in velocity and
    // first order in position: error g dt t / 2.
    let rho = 2540.0;
    let mut body = Body::new("cylinder-ish", cube(), Motion::Free { density: rho }).unwrap();
    let m = body.mass_properties().unwrap().mass;
    assert!((m - rho * 0.2 * 0.4 * 0.6).abs() < 1e-10);
    let g = DVec3::new(0.0, 0.0, -9.81);
    let dt = 1e-4;
    let steps = 5000;
    for k in 0..steps {
        body.advance(k as f64 * dt, dt, g * m, DVec3::ZERO);
    }
    let t = steps as f64 * dt;
    let z = body.centre_world().z;
    assert!(
        (z - (-0.5 * 9.81 * t * t)).abs() < 0.5 * 9.81 * dt * t * 1.01 + 1e-12,
        "{z}"
    );
    assert!((body.velocity.z + 9.81 * t).abs() < 1e-9);
    // Torque-free spin about the principal axis of largest moment (z, a stable axis):
    // angular momentum is conserved exactly and the spin stays about z.
    let w0 = DVec3::new(0.0, 0.0, 20.0);
    let mut spin = Body::new("spin", cube(), Motion::Free { density: rho })
        .unwrap()
        .with_free_velocity(DVec3::ZERO, w0);
    let l0 = spin.angular_momentum();
    let e0 = 0.5 * w0.dot(l0);
    for k in 0..2000 {
        spin.advance(k as f64 * 1e-4, 1e-4, DVec3::ZERO, DVec3::ZERO);
    }
    assert_eq!(spin.angular_momentum(), l0);
    assert!((spin.angular_velocity - w0).length() < 1e-9 * w0.length());
    let e = 0.5 * spin.angular_velocity.dot(spin.angular_momentum());
    assert!((e / e0 - 1.0).abs() < 1e-9);
    // The centre of mass does not move when only spinning.
    assert!(spin.centre_world().length() < 1e-12);
    // A torque tau about z for time T adds tau T of angular momentum.
    let mut driven = Body::new("driven", cube(), Motion::Free { density: rho }).unwrap();
    for k in 0..100 {
        driven.advance(k as f64 * 1e-3, 1e-3, DVec3::ZERO, DVec3::Z * 2.0);
    }
    assert!((driven.angular_momentum() - DVec3::Z * 0.2).length() < 1e-12);
    let izz = driven.mass_properties().unwrap().inertia.z_axis.z;
    assert!((driven.angular_velocity.z - 0.2 / izz).abs() < 1e-9 * 0.2 / izz);
}

#[test]
fn motions_round_trip_through_ron() {
    // The scene loader reads Motion and Pose through serde (RON).
    for m in [
        Motion::Fixed,
        Motion::Free { density: 2540.0 },
        Motion::Rotating {
            axis_point: DVec3::new(0.0, -0.3, 0.0),
            axis: DVec3::Z,
            angular_velocity: -30.0,
            initial_angle: 0.3,
        },
        Motion::Tabulated {
            times: vec![0.0, 1.0],
            positions: vec![DVec3::ZERO, DVec3::X],
            rotations: vec![DQuat::IDENTITY, DQuat::from_rotation_x(0.5)],
        },
    ] {
        let text = ron::to_string(&m).unwrap();
        let back: Motion = ron::from_str(&text).unwrap();
        assert_eq!(back, m, "{text}");
    }
    let t: Motion = ron::from_str(
        "Tabulated(times: [0.0], positions: [(0.0, 0.0, 1.0)], rotations: [(0.0, 0.0, 0.0, 1.0)])",
    )
    .unwrap();
    assert!(
        matches!(t, Motion::Tabulated { ref rotations, .. } if rotations[0] == DQuat::IDENTITY)
    );
    let m: Motion = ron::from_str("ConstantVelocity(velocity: (1.0, 0.0, -2.0))").unwrap();
    assert_eq!(
        m,
        Motion::ConstantVelocity {
            velocity: DVec3::new(1.0, 0.0, -2.0)
        }
    );
    assert!(ron::from_str::<Motion>("Free(density: 1.0, colour: 3)").is_err());
}

#[test]
fn world_frame_queries_follow_the_pose() {
    // Box of half-extents (0.1, 0.2, 0.3) turned 90 deg about z and moved to (1, 2, 3): its
    // body +x face (x = 0.1) now faces world +y at y = 2.1.
    let body = Body::new("box", cube(), Motion::Fixed)
        .unwrap()
        .with_pose(Pose {
            position: DVec3::new(1.0, 2.0, 3.0),
            rotation: DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2),
        });
    let p = DVec3::new(1.0, 2.15, 3.0);
    let h = body.closest_within_world(p, 0.1).unwrap();
    assert!(
        (h.point - DVec3::new(1.0, 2.1, 3.0)).length() < 1e-14,
        "{}",
        h.point
    );
    assert!((h.normal - DVec3::Y).length() < 1e-14);
    assert!((h.distance - 0.05).abs() < 1e-14);
    let k = body.sphere_contact_world(p, 0.06).unwrap();
    assert!((k.depth - 0.01).abs() < 1e-14 && (k.normal - DVec3::Y).length() < 1e-14);
    assert!(body.sphere_contact_world(p, 0.04).is_none());
    let batch = body.closest_within_world_batch(&[p, DVec3::new(9.0, 9.0, 9.0)], 0.1);
    assert_eq!(batch, vec![Some(h), None]);
}
