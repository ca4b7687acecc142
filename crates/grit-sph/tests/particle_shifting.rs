//! Particle shifting (Lind et al. 2012, J. Comput. Phys. 231:1499; coefficient of Sun et al.
//! 2017, Comput. Phys. Commun. 211:30): a disordered slab moving at 150 m/s (water, physical
//! sound speed 1480 m/s) must regain a uniform distribution with shifting and keep it disordered
//! without; masses are untouched and the free surfaces do not move normal to themselves.

use glam::DVec3;
use grit_sph::*;

const DX: f64 = 5.0e-4;

fn water() -> FluidPhase {
    FluidPhase::tait_water(1480.0, 1e-3, 0.02)
}

/// Deterministic pseudo-random numbers in [-1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// Uniformity of the distribution: smallest pair distance over dx, and the number of interior
/// particles (more than a support from the free surfaces) whose kernel sum `sum_j V_j W_ij`
/// (self included) is below 0.9 (holes) or above 1.1 (clumps), and the RMS deviation of
/// their kernel sum from its mean.
fn uniformity(fluid: &Fluid, h: f64, lxy: f64, z_lo: f64, z_hi: f64) -> (f64, usize, f64) {
    let k = WendlandC2::new(h);
    let mut dmin = f64::INFINITY;
    let mut bad = 0;
    let mut sums = Vec::new();
    for i in 0..fluid.len() {
        let mut sum = 0.0;
        for j in 0..fluid.len() {
            let mut d = fluid.position[i] - fluid.position[j];
            d.x -= lxy * (d.x / lxy).round();
            d.y -= lxy * (d.y / lxy).round();
            let r = d.length();
            if j != i {
                dmin = dmin.min(r);
            }
            sum += fluid.mass[j] / fluid.density[j] * k.value(r);
        }
        let z = fluid.position[i].z;
        if z > z_lo + 2.0 * h && z < z_hi - 2.0 * h {
            sums.push(sum);
            if !(0.9..=1.1).contains(&sum) {
                bad += 1;
            }
        }
    }
    let mean = sums.iter().sum::<f64>() / sums.len() as f64;
    let rms = (sums.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / sums.len() as f64).sqrt();
    (dmin / DX, bad, rms)
}

struct Run {
    mass: f64,
    min_distance: f64,
    holes: usize,
    kernel_sum_rms: f64,
    /// Largest normal (z) displacement of a surface particle relative to the slab's motion, m.
    surface_normal_shift: f64,
    /// Largest tangential displacement of a surface particle relative to the slab's motion, m.
    surface_tangential_shift: f64,
}

fn slab(shifting: ParticleShifting, steps: usize) -> (Run, Run) {
    let (n, nz) = (10usize, 10usize);
    let lxy = n as f64 * DX;
    let lz = nz as f64 * DX;
    let domain = Domain {
        min: DVec3::new(0.0, 0.0, -lz),
        max: DVec3::new(lxy, lxy, 2.0 * lz),
        periodic: [true, true, false],
    };
    let mut settings = SphSettings::new(DX, water(), domain);
    settings.gravity = DVec3::ZERO;
    settings.shifting = shifting;
    let h = settings.smoothing_length();
    let mut solver = SphSolver::new(settings).unwrap();
    let mut fluid = Fluid::new();
    let u = DVec3::new(150.0, 0.0, 0.0);
    fluid.push_block(DVec3::ZERO, [n, n, nz], DX, 0, u, |_| 1000.0);
    // Disorder: random displacements of 0.2 dx, in x and y only for the two surface layers
    // (which keep their planes z = dx/2 and z = lz - dx/2).
    let mut rng = Lcg(7);
    for i in 0..fluid.len() {
        let z = fluid.position[i].z;
        let surface = !(1.0 * DX..=lz - DX).contains(&z);
        let mut d = DVec3::new(rng.next(), rng.next(), rng.next()) * (0.2 * DX);
        if surface {
            d.z = 0.0;
        }
        fluid.position[i] += d;
    }
    let measure = |fluid: &Fluid, start: &[DVec3], t: f64| {
        let (min_distance, holes, kernel_sum_rms) = uniformity(fluid, h, lxy, 0.0, lz);
        let (mut normal, mut tangential) = (0.0f64, 0.0f64);
        for i in 0..fluid.len() {
            let z0 = start[i].z;
            if (1.0 * DX..=lz - DX).contains(&z0) {
                continue;
            }
            let mut d = fluid.position[i] - start[i] - u * t;
            d.x -= lxy * (d.x / lxy).round();
            d.y -= lxy * (d.y / lxy).round();
            normal = normal.max(d.z.abs());
            tangential = tangential.max(d.truncate().length());
        }
        Run {
            mass: fluid.mass.iter().sum(),
            min_distance,
            holes,
            kernel_sum_rms,
            surface_normal_shift: normal,
            surface_tangential_shift: tangential,
        }
    };
    let start = fluid.position.clone();
    let before = measure(&fluid, &start, 0.0);
    for _ in 0..steps {
        solver
            .step_adaptive(&mut fluid, &mut [], None, 1.0)
            .unwrap();
    }
    let after = measure(&fluid, &start, fluid.time);
    (before, after)
}

#[test]
fn shifting_restores_a_uniform_distribution_in_a_fast_slab_and_keeps_its_surfaces() {
    let steps = 100;
    let (before, off) = slab(ParticleShifting::Off, steps);
    let (_, on) = slab(ParticleShifting::fickian(), steps);
    println!(
        "min distance / dx: start {:.3}, off {:.3}, on {:.3}; interior kernel sum outside [0.9, 1.1]: start {}, off {}, on {}",
        before.min_distance, off.min_distance, on.min_distance, before.holes, off.holes, on.holes
    );
    println!(
        "interior kernel-sum RMS deviation: start {:.4}, off {:.4}, on {:.4}",
        before.kernel_sum_rms, off.kernel_sum_rms, on.kernel_sum_rms
    );
    println!(
        "surface particles, normal shift / dx: off {:.2e}, on {:.2e}; tangential / dx: on {:.3}",
        off.surface_normal_shift / DX,
        on.surface_normal_shift / DX,
        on.surface_tangential_shift / DX
    );
    // Mass: shifting moves particles, never mass (exact).
    assert_eq!(on.mass, before.mass);
    // Uniformity: clearly better with shifting than without.
    assert!(
        on.min_distance > off.min_distance + 0.1,
        "{} vs {}",
        on.min_distance,
        off.min_distance
    );
    assert!(on.holes <= off.holes, "{} vs {}", on.holes, off.holes);
    assert!(on.kernel_sum_rms < 0.5 * off.kernel_sum_rms);
    // Free surface: surface particles move along the surface but hardly normal to it (normal
    // displacement below 0.03 dx and below 1/10 of the tangential one; the renormalised
    // normal of a disordered surface layer is not exactly the plane's).
    assert!(on.surface_tangential_shift > 0.1 * DX);
    assert!(
        on.surface_normal_shift < 0.03 * DX
            && on.surface_normal_shift < 0.1 * on.surface_tangential_shift,
        "{}",
        on.surface_normal_shift / DX
    );
}
