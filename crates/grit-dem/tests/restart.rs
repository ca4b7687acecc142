//! Save and restore of the solver state through the narrow pair histories: a compressed,
//! settling bed with friction (many sticking and sliding contacts, tangential springs live) is
//! stepped, saved, stepped on; a second solver restored from the saved columns must take the
//! same steps bit for bit, for the viscoelastic law (only the spring kept) and for the
//! Lankarani-Nikravesh law (the onset speed kept too), on 1 and 2 threads.

use glam::DVec3;
use grit_dem::lattice::fill_box_lattice;
use grit_dem::{
    ContactModel, Damping, DemConfig, DemMaterial, DemSolver, Grains, PlaneWall,
    RadiusDistribution, Tangential, WallRef,
};

const DT: f64 = 2e-6;

fn config(damping: Damping) -> DemConfig {
    DemConfig {
        contact: ContactModel {
            damping,
            tangential: Some(Tangential { friction: 0.5 }),
            ..Default::default()
        },
        gravity: DVec3::new(0.0, 0.0, -9.81),
        rotation: true,
        ..Default::default()
    }
}

fn walls() -> Vec<WallRef<'static>> {
    let (lo, hi) = (DVec3::ZERO, DVec3::new(0.012, 0.012, 0.03));
    [
        (lo, DVec3::Z),
        (lo, DVec3::X),
        (lo, DVec3::Y),
        (hi, -DVec3::X),
        (hi, -DVec3::Y),
    ]
    .into_iter()
    .map(|(p, n)| WallRef::Plane(PlaneWall::half_space(p, n, 0)))
    .collect()
}

fn run(solver: &mut DemSolver, grains: &mut Grains, walls: &[WallRef], t0: f64, steps: usize) {
    let mut t = t0;
    for _ in 0..steps {
        solver.step(grains, walls, &[], t, DT).unwrap();
        t += DT;
    }
}

fn check(damping: Damping, threads: usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mat = DemMaterial::elastic(2650.0, 5e7, 0.25);
        let r = 5e-4;
        let mut grains = Grains::with_rotation();
        // Spacing 1.98 r: every lattice neighbour overlaps by 1 % of a radius at the start.
        let placed = fill_box_lattice(
            &mut grains,
            DVec3::ZERO,
            DVec3::new(0.012, 0.012, 0.03),
            1.98 * r,
            0.0,
            1500,
            &RadiusDistribution::Constant { radius: r },
            0,
            &[mat],
            7,
        )
        .unwrap();
        assert_eq!(placed, 1500);
        let walls = walls();
        let mut solver = DemSolver::new(config(damping), vec![mat]).unwrap();
        run(&mut solver, &mut grains, &walls, 0.0, 60);
        let saved = solver.save_state(&grains);
        let t_saved = 60.0 * DT;
        run(&mut solver, &mut grains, &walls, t_saved, 40);

        let mut fresh = DemSolver::new(config(damping), vec![mat]).unwrap();
        let mut restored = Grains::new();
        fresh.restore_state(&mut restored, &saved).unwrap();
        run(&mut fresh, &mut restored, &walls, t_saved, 40);

        // The bed must have live sticking contacts for the test to mean anything.
        let rep = fresh
            .step(&mut restored, &walls, &[], 100.0 * DT, DT)
            .unwrap();
        let rep0 = solver
            .step(&mut grains, &walls, &[], 100.0 * DT, DT)
            .unwrap();
        assert!(rep.grain_contacts > 1000, "{} contacts", rep.grain_contacts);
        assert_eq!(rep.grain_contacts, rep0.grain_contacts);
        for k in 0..grains.len() {
            assert_eq!(grains.position[k], restored.position[k], "grain {k}");
            assert_eq!(grains.velocity[k], restored.velocity[k], "grain {k}");
        }
        assert_eq!(grains.angular_velocity, restored.angular_velocity);
        // Saving both again gives the same columns, bit for bit.
        assert!(
            solver
                .save_state(&grains)
                .bit_equal(&fresh.save_state(&restored))
        );
    });
}

#[test]
fn restart_is_bit_identical_with_the_spring_only_history() {
    for threads in [1, 2] {
        check(Damping::Viscoelastic { restitution: 0.5 }, threads);
    }
}

#[test]
fn restart_is_bit_identical_with_the_onset_speed_kept() {
    for threads in [1, 2] {
        check(Damping::LankaraniNikravesh { restitution: 0.9 }, threads);
    }
}
