//! Time of impact between grains (issue 6): two 0.1 mm quartz grains approaching head-on at
//! 150 m/s each, stepped at 10 times their Hertz contact time (Johnson 1985, Contact Mechanics,
//! eq. 11.24: t_c = 2.868 (m*^2/(R* E*^2 v))^(1/5)), must collide and rebound with the requested
//! restitution (viscoelastic law, within 1 %), whether the contact falls inside one step or spans
//! a step boundary; momentum is conserved to round-off, and only the two grains are sub-stepped
//! while a resting lattice of other grains takes single steps.

use glam::DVec3;
use grit_dem::{ContactModel, Damping, DemConfig, DemMaterial, DemSolver, Grains};

fn quartz() -> DemMaterial {
    DemMaterial::elastic(2650.0, 9.4e10, 0.17)
}

struct Outcome {
    positions: Vec<DVec3>,
    restitution: f64,
    impact_grains_max: usize,
    impact_substeps: usize,
    grains: usize,
    momentum_error: f64,
}

/// Two grains of radius 50 um at +-150 m/s along x whose surfaces meet `meet` steps after the
/// start, among `bystanders` resting grains far away; steps of 10 contact times.
fn head_on(e: f64, meet: f64, bystanders: usize) -> Outcome {
    let mat = quartz();
    let r = 5e-5;
    let v = 150.0;
    let config = DemConfig {
        contact: ContactModel {
            damping: Damping::Viscoelastic { restitution: e },
            ..Default::default()
        },
        // Sub-steps of 1/50 of the contact time: restitution within 1 % (docs/VALIDATION.md).
        contact_time_fraction: 0.02,
        ..Default::default()
    };
    let mut solver = DemSolver::new(config, vec![mat]).unwrap();
    let mut grains = Grains::new();
    let m = 4.0 / 3.0 * std::f64::consts::PI * r * r * r * mat.density;
    let es = grit_dem::material::effective_modulus(&mat, &mat);
    let tc = grit_dem::hertz::contact_time(0.5 * m, 0.5 * r, es, 2.0 * v);
    let dt = 10.0 * tc;
    let gap = 2.0 * v * dt * meet;
    grains
        .push_sphere(
            DVec3::new(-r - 0.5 * gap, 0.0, 0.0),
            DVec3::X * v,
            r,
            0,
            &[mat],
        )
        .unwrap();
    grains
        .push_sphere(
            DVec3::new(r + 0.5 * gap, 0.0, 0.0),
            -DVec3::X * v,
            r,
            0,
            &[mat],
        )
        .unwrap();
    // Resting bystanders on a lattice 1 cm away (never touched by the pair).
    let side = (bystanders as f64).cbrt().ceil() as usize;
    for k in 0..bystanders {
        let (a, b, c) = (k % side, (k / side) % side, k / (side * side));
        let p = DVec3::new(0.01, 0.0, 0.0) + 3.0 * r * DVec3::new(a as f64, b as f64, c as f64);
        grains.push_sphere(p, DVec3::ZERO, r, 0, &[mat]).unwrap();
    }
    let p0 = grains.momentum();
    let (mut t, mut imax, mut subs) = (0.0, 0, 0);
    let steps = meet.ceil() as usize + 3;
    for _ in 0..steps {
        let rep = solver.step(&mut grains, &[], &[], t, dt).unwrap();
        imax = imax.max(rep.impact_grains);
        subs += rep.impact_substeps;
        t += dt;
    }
    let rel_after = grains.velocity[1].x - grains.velocity[0].x;
    Outcome {
        positions: grains.position.clone(),
        restitution: rel_after / (2.0 * v),
        impact_grains_max: imax,
        impact_substeps: subs,
        grains: grains.len(),
        momentum_error: (grains.momentum() - p0).length() / (2.0 * m * v),
    }
}

#[test]
fn fast_head_on_grains_collide_with_the_requested_restitution() {
    for e in [0.2, 0.5, 0.9, 1.0] {
        // Contact inside a step (meet 2.3 steps in) and across a step boundary (2.97).
        for meet in [2.3, 2.97] {
            let o = head_on(e, meet, 0);
            println!(
                "e = {e}: meet at {meet} steps: delivered {:.5}, {} impact sub-steps",
                o.restitution, o.impact_substeps
            );
            assert!(
                (o.restitution - e).abs() < 0.01 * e,
                "e {e}, meet {meet}: got {}",
                o.restitution
            );
            assert!(o.momentum_error < 1e-14, "momentum {}", o.momentum_error);
        }
    }
}

#[test]
fn only_the_impacting_grains_are_substepped() {
    let o = head_on(0.5, 2.5, 125);
    println!(
        "{} grains, at most {} sub-stepped in a step ({} sub-steps in all); e = {:.5}",
        o.grains, o.impact_grains_max, o.impact_substeps, o.restitution
    );
    assert_eq!(o.grains, 127);
    assert_eq!(o.impact_grains_max, 2);
    assert!(o.impact_substeps > 20, "{} sub-steps", o.impact_substeps);
    assert!((o.restitution - 0.5).abs() < 0.005);
}

#[test]
fn impact_substepping_is_the_same_for_any_thread_count() {
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| head_on(0.5, 2.97, 2000).positions)
    };
    assert_eq!(run(1), run(2));
}
