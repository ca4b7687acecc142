//! Bad input gives errors that name the grain or material and the value; a fixed step above
//! the contact-time limit is rejected with the limit and leaves the grains untouched.

use glam::DVec3;
use grit_dem::{
    ContactModel, Damping, DemConfig, DemError, DemMaterial, DemSolver, Grains, PlaneWall,
    RadiusDistribution, WallRef,
};

#[test]
fn bad_materials_are_named() {
    let ok = DemMaterial::elastic(2650.0, 9.4e10, 0.17);
    let cases = [
        (DemMaterial { density: 0.0, ..ok }, "density"),
        (
            DemMaterial {
                youngs_modulus: -1.0,
                ..ok
            },
            "youngs_modulus",
        ),
        (DemMaterial { poisson: 0.5, ..ok }, "poisson"),
        (
            DemMaterial {
                poisson: -1.0,
                ..ok
            },
            "poisson",
        ),
        (
            DemMaterial {
                yield_pressure: Some(0.0),
                ..ok
            },
            "yield_pressure",
        ),
    ];
    for (m, field) in cases {
        let e = DemSolver::new(DemConfig::default(), vec![ok, m]).unwrap_err();
        match e {
            DemError::Material {
                index, field: f, ..
            } => {
                assert_eq!(index, 1);
                assert_eq!(f, field);
            }
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().contains(field));
    }
}

#[test]
fn bad_grains_and_laws_are_named() {
    let mut g = Grains::new();
    let e = g.push(DVec3::ZERO, DVec3::ZERO, -1e-3, 1.0, 0).unwrap_err();
    assert!(matches!(e, DemError::Grain { field: "radius", value, .. } if value == -1e-3));
    let e = g.push(DVec3::ZERO, DVec3::ZERO, 1e-3, 0.0, 0).unwrap_err();
    assert!(matches!(e, DemError::Grain { field: "mass", .. }));
    for d in [
        Damping::Viscoelastic { restitution: 1.5 },
        Damping::LankaraniNikravesh { restitution: -0.1 },
        Damping::Flores { restitution: 0.0 },
    ] {
        let c = DemConfig {
            contact: ContactModel {
                damping: d,
                ..Default::default()
            },
            ..Default::default()
        };
        let e = DemSolver::new(c, vec![DemMaterial::elastic(1.0, 1.0, 0.2)]).unwrap_err();
        assert!(
            matches!(
                e,
                DemError::ContactLaw {
                    field: "restitution",
                    ..
                }
            ),
            "{e:?}"
        );
    }
    let e = RadiusDistribution::Uniform {
        min_radius: 2e-3,
        max_radius: 1e-3,
    }
    .validate()
    .unwrap_err();
    assert!(matches!(e, DemError::Distribution { .. }));
}

#[test]
fn unknown_material_and_initial_overlap() {
    let m = DemMaterial::elastic(2650.0, 5e7, 0.25);
    let mut s = DemSolver::new(DemConfig::default(), vec![m]).unwrap();
    let mut g = Grains::new();
    g.push(DVec3::ZERO, DVec3::ZERO, 1e-3, 1e-5, 3).unwrap();
    let e = s.step(&mut g, &[], &[], 0.0, 1e-6).unwrap_err();
    assert!(
        matches!(
            e,
            DemError::UnknownMaterial {
                index: 0,
                material: 3,
                available: 1,
                ..
            }
        ),
        "{e:?}"
    );

    let mut s = DemSolver::new(DemConfig::default(), vec![m]).unwrap();
    let mut g = Grains::new();
    let a = g
        .push_sphere(DVec3::ZERO, DVec3::ZERO, 1e-3, 0, &[m])
        .unwrap();
    let b = g
        .push_sphere(DVec3::X * 1.8e-3, DVec3::ZERO, 1e-3, 0, &[m])
        .unwrap();
    match s.step(&mut g, &[], &[], 0.0, 1e-6).unwrap_err() {
        DemError::InitialOverlap {
            id_a,
            id_b,
            fraction,
            allowed,
        } => {
            assert_eq!((id_a, id_b), (a, b));
            assert!((fraction - 0.2).abs() < 1e-9 && allowed == 0.05);
        }
        other => panic!("{other:?}"),
    }
    let wall = [WallRef::Plane(PlaneWall::half_space(
        DVec3::ZERO,
        DVec3::ZERO,
        0,
    ))];
    let mut g = Grains::new();
    g.push_sphere(DVec3::Z, DVec3::ZERO, 1e-3, 0, &[m]).unwrap();
    let mut s = DemSolver::new(DemConfig::default(), vec![m]).unwrap();
    assert!(matches!(
        s.step(&mut g, &wall, &[], 0.0, 1e-6),
        Err(DemError::Wall {
            index: 0,
            field: "normal",
            ..
        })
    ));
    assert!(matches!(
        s.step(&mut g, &[], &[DVec3::ZERO; 2], 0.0, 1e-6),
        Err(DemError::ExternalForceLength { len: 2, grains: 1 })
    ));
    assert!(matches!(
        s.step(&mut g, &[], &[], 0.0, -1.0),
        Err(DemError::BadStep { .. })
    ));
}

#[test]
fn step_above_contact_limit_is_rejected_with_the_limit() {
    let m = DemMaterial::elastic(2650.0, 5e7, 0.25);
    let mut s = DemSolver::new(
        DemConfig {
            rayleigh_fraction: None,
            ..Default::default()
        },
        vec![m],
    )
    .unwrap();
    let mut g = Grains::new();
    g.push_sphere(DVec3::ZERO, DVec3::X, 1e-3, 0, &[m]).unwrap();
    // Touching (overlap 1e-8 m, a contact that exists at the start of the step: approaching
    // pairs not yet touching are sub-stepped as predicted impacts instead, test `grain_impacts`).
    g.push_sphere(DVec3::X * (2e-3 - 1e-8), -DVec3::X, 1e-3, 0, &[m])
        .unwrap();
    let limit = s.stable_dt(&mut g).unwrap();
    // The limit is 0.1 of the Hertz contact time at the 2 m/s approach speed (the overlap's
    // elastic energy changes v_eq by 1e-10 relative).
    let mstar = 0.5 * g.mass[0];
    let es = 0.5 * 5e7 / (1.0 - 0.0625);
    let tc = grit_dem::hertz::contact_time(mstar, 5e-4, es, 2.0);
    assert!(
        (limit - 0.1 * tc).abs() < 1e-9 * tc,
        "{limit} vs {}",
        0.1 * tc
    );
    let before = g.clone();
    match s.step(&mut g, &[], &[], 0.0, 2.0 * limit).unwrap_err() {
        DemError::StepTooLarge { dt, limit: l } => {
            assert_eq!(dt, 2.0 * limit);
            assert_eq!(l, limit);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(g, before);
    s.step(&mut g, &[], &[], 0.0, limit).unwrap();
}

#[test]
fn values_changed_in_place_are_caught() {
    // The arrays are public: a NaN from a coupling force or an edited material index must give an
    // error naming the grain, not a panic.
    let m = DemMaterial::elastic(2650.0, 5e7, 0.25);
    let mut s = DemSolver::new(DemConfig::default(), vec![m]).unwrap();
    let mut g = Grains::new();
    g.push_sphere(DVec3::ZERO, DVec3::ZERO, 1e-3, 0, &[m])
        .unwrap();
    let id = g
        .push_sphere(DVec3::X * 0.01, DVec3::ZERO, 1e-3, 0, &[m])
        .unwrap();
    s.step(&mut g, &[], &[], 0.0, 1e-6).unwrap();
    g.material[1] = 7;
    assert!(matches!(
        s.step(&mut g, &[], &[], 0.0, 1e-6),
        Err(DemError::UnknownMaterial {
            index: 1,
            material: 7,
            ..
        })
    ));
    g.material[1] = 0;
    g.velocity[1].y = f64::NAN;
    match s.step(&mut g, &[], &[], 0.0, 1e-6).unwrap_err() {
        DemError::Grain {
            index,
            id: gid,
            field,
            ..
        } => assert_eq!((index, gid, field), (1, id, "velocity")),
        other => panic!("{other:?}"),
    }
}
