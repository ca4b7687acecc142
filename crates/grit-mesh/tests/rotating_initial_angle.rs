//! `Motion::Rotating` with a starting angle (several buckets on one wheel): the pose at t = 0 is
//! the initial pose turned by `initial_angle` about the axis, surface points move with
//! omega x (p - axis point) (rigid rotation about a fixed axis), a bucket started at angle
//! phi0 has at t the pose the bucket started at 0 has at t + phi0 / omega, the angle defaults to 0 in RON,
//! and bad angles are refused naming the field.

use std::f64::consts::PI;

use glam::{DQuat, DVec3};
use grit_mesh::{Body, MeshError, Motion, primitives};

fn cube() -> grit_mesh::SurfaceMesh {
    primitives::box_mesh(DVec3::new(0.01, 0.02, 0.03), 1).unwrap()
}

/// The wheel of the Pelton preset: axis -z through (0, -R, 0), R = 0.1 m, 141 rad/s.
fn wheel(initial_angle: f64) -> Motion {
    Motion::Rotating {
        axis_point: DVec3::new(0.0, -0.1, 0.0),
        axis: DVec3::new(0.0, 0.0, -1.0),
        angular_velocity: 141.0,
        initial_angle,
    }
}

#[test]
fn pose_at_t0_is_turned_by_the_initial_angle() {
    let phi = 2.0 * PI / 20.0; // one bucket pitch of a 20-bucket runner
    let body = Body::new("b1", cube(), wheel(phi)).unwrap();
    // Turning by phi about -z through C = (0, -R, 0) takes the origin (at radius R above C)
    // to C + R (sin phi, cos phi, 0) (clockwise seen from +z).
    let r = 0.1;
    let want = DVec3::new(r * phi.sin(), -r + r * phi.cos(), 0.0);
    let o = body.to_world(DVec3::ZERO);
    assert!((o - want).length() < 1e-15, "{o} vs {want}");
    let q = DQuat::from_axis_angle(DVec3::NEG_Z, phi);
    assert!(
        body.pose.rotation.abs_diff_eq(q, 1e-15),
        "{:?}",
        body.pose.rotation
    );
    // A body-frame direction turns with it: +x becomes (cos phi, -sin phi, 0).
    let x = body.vector_to_world(DVec3::X);
    assert!((x - DVec3::new(phi.cos(), -phi.sin(), 0.0)).length() < 1e-15);
}

#[test]
fn surface_velocity_is_omega_cross_r_about_the_axis() {
    let c = DVec3::new(0.0, -0.1, 0.0);
    let omega = DVec3::new(0.0, 0.0, -141.0);
    for phi in [-1.0, 0.0, 0.3, 2.0 * PI] {
        let mut body = Body::new("b", cube(), wheel(phi)).unwrap();
        body.advance(0.0, 1.3e-3, DVec3::ZERO, DVec3::ZERO);
        for p_body in [DVec3::ZERO, DVec3::new(0.01, -0.02, 0.03), DVec3::Y * 0.02] {
            let p = body.to_world(p_body);
            let v = body.point_velocity(p);
            let want = omega.cross(p - c);
            assert!(
                (v - want).length() < 1e-12 * want.length().max(1.0),
                "phi {phi}: {v} vs {want}"
            );
            // The speed of a point at radius r is |omega| r.
            let radius = (p - c).truncate().length();
            assert!((v.length() - 141.0 * radius).abs() < 1e-12);
        }
        // And the finite difference of a material point's position agrees (O(h^2)).
        let h = 1e-7;
        let at = |t: f64| {
            let mut b = Body::new("b", cube(), wheel(phi)).unwrap();
            b.advance(0.0, t, DVec3::ZERO, DVec3::ZERO);
            b.to_world(DVec3::new(0.01, 0.02, 0.0))
        };
        let fd = (at(1.3e-3 + h) - at(1.3e-3 - h)) / (2.0 * h);
        let v = body.point_velocity(body.to_world(DVec3::new(0.01, 0.02, 0.0)));
        assert!((fd - v).length() < 1e-6 * v.length(), "{fd} vs {v}");
    }
}

#[test]
fn a_bucket_started_behind_is_the_same_bucket_earlier() {
    // Bucket at phi0 at time t has the pose of the bucket at 0 at time t + phi0 / omega.
    let phi0 = -2.0 * 2.0 * PI / 20.0;
    let mut ahead = Body::new("a", cube(), wheel(phi0)).unwrap();
    let mut zero = Body::new("z", cube(), wheel(0.0)).unwrap();
    // phi0 < 0: the bucket started behind reaches the zero bucket's pose of t + phi0 / omega
    // (4.46 ms earlier) at t.
    let t = 6.0e-3;
    ahead.advance(0.0, t, DVec3::ZERO, DVec3::ZERO);
    let later = t + phi0 / 141.0;
    assert!(later > 1e-3);
    zero.advance(0.0, later, DVec3::ZERO, DVec3::ZERO);
    // Round-off of the two angle sums only (positions ~ 0.1 m).
    let d = (ahead.pose.position - zero.pose.position).length();
    assert!(d < 1e-15 * 100.0, "{d}");
    assert!(ahead.pose.rotation.abs_diff_eq(zero.pose.rotation, 1e-14));
    assert!((ahead.velocity - zero.velocity).length() < 1e-12);
    assert_eq!(ahead.angular_velocity, zero.angular_velocity);
}

#[test]
fn initial_angle_defaults_to_zero_in_ron_and_is_validated() {
    let m: Motion = ron::from_str(
        "Rotating(axis_point: (0.0, -0.1, 0.0), axis: (0.0, 0.0, -1.0), angular_velocity: 141.0)",
    )
    .unwrap();
    assert_eq!(m, wheel(0.0));
    let m: Motion = ron::from_str(
        "Rotating(axis_point: (0.0, -0.1, 0.0), axis: (0.0, 0.0, -1.0), angular_velocity: 141.0, initial_angle: -0.314159)",
    )
    .unwrap();
    assert_eq!(m, wheel(-0.314159));
    for bad in [f64::NAN, f64::INFINITY, 7.0, -18.0] {
        match Body::new("b", cube(), wheel(bad)) {
            Err(MeshError::BadParameter { name, .. }) => assert_eq!(name, "initial_angle"),
            other => panic!("initial_angle {bad} accepted: {:?}", other.map(|b| b.pose)),
        }
    }
    // One turn either way is allowed.
    assert!(Body::new("b", cube(), wheel(-2.0 * PI)).is_ok());
}
