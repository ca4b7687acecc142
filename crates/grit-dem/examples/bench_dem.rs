//! Settling-bed benchmark (issue 6): grains of 1 mm radius (density 2650, E = 5e7 Pa,
//! nu = 0.25) on a jittered lattice in a 0.1 x 0.1 x 0.3 m box, Hertz + viscoelastic damping
//! (e = 0.5) + Mindlin tangential history with mu = 0.5, gravity, dt = 0.2 Rayleigh time.
//! Prints grain-steps per second for 1 and 2 rayon threads and the contacts per grain.
//!
//! `cargo run --release -p grit-dem --example bench_dem [-- --grains N --steps S --threads T
//! --first-threads F --spacing-centi-r 220]` (runs F..=T rayon threads, F = 1 by default;
//! lattice spacing in hundredths of a radius).

use glam::DVec3;
use grit_dem::hertz::rayleigh_time;
use grit_dem::lattice::fill_box_lattice;
use grit_dem::{
    ContactModel, Damping, DemConfig, DemMaterial, DemSolver, Grains, PlaneWall,
    RadiusDistribution, Tangential, WallRef,
};
use std::time::Instant;

/// Command-line usage, printed by `--help` and after a bad argument.
const USAGE: &str = "usage: bench_dem [--grains N (100000)] [--steps S (1000)] [--threads T (2)] \
[--first-threads F (1)] [--spacing-centi-r C (220)]";

/// The options this bench takes; each needs a whole number >= 1.
const OPTIONS: [&str; 5] = [
    "--grains",
    "--steps",
    "--threads",
    "--first-threads",
    "--spacing-centi-r",
];

/// Refuses unknown arguments and values that are not whole numbers >= 1 (naming them), so a
/// typo does not silently run the default set-up; prints the usage for `--help`.
fn check_args() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        std::process::exit(0);
    }
    let mut k = 0;
    while k < args.len() {
        let a = args[k].as_str();
        if !OPTIONS.contains(&a) {
            return Err(format!("unknown argument {a}\n{USAGE}"));
        }
        let v = args
            .get(k + 1)
            .ok_or(format!("{a} needs a value\n{USAGE}"))?;
        if v.parse::<usize>().map_or(true, |n| n == 0) {
            return Err(format!("{a} {v}: give a whole number >= 1\n{USAGE}"));
        }
        k += 2;
    }
    Ok(())
}

/// The value of option `name` (checked by [`check_args`]), or `default`.
fn arg(name: &str, default: usize) -> usize {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|k| args.get(k + 1))
        .and_then(|v| v.parse::<usize>().ok())
        .unwrap_or(default)
}

/// User + system CPU time of this process [s] from /proc/self/stat (Linux; 0 elsewhere), so a
/// run on a loaded machine can be judged by the CPU it actually got.
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    let Some(tail) = stat.rsplit(')').next() else {
        return 0.0;
    };
    let f: Vec<&str> = tail.split_whitespace().collect();
    let ticks = |k: usize| f.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    // Fields 14 and 15 of stat (utime, stime) are at 11 and 12 after the command name.
    (ticks(11) + ticks(12)) / 100.0
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    check_args()?;
    let n = arg("--grains", 100_000);
    let steps = arg("--steps", 1000);
    let threads_max = arg("--threads", 2);
    let threads_min = arg("--first-threads", 1).max(1);
    // Lattice spacing in hundredths of a radius (default 220: 2.2 r).
    let spacing_r = arg("--spacing-centi-r", 220) as f64 / 100.0;
    let mat = DemMaterial::elastic(2650.0, 5e7, 0.25);
    let r = 1e-3;
    let dt = 0.2 * rayleigh_time(r, &mat);
    let config = DemConfig {
        contact: ContactModel {
            damping: Damping::Viscoelastic { restitution: 0.5 },
            tangential: Some(Tangential { friction: 0.5 }),
            ..Default::default()
        },
        gravity: DVec3::new(0.0, 0.0, -9.81),
        // LIGGGHTS' nve/sphere integrates rotation; do the same for a like-for-like comparison.
        rotation: true,
        ..Default::default()
    };
    let (lo, hi) = (DVec3::ZERO, DVec3::new(0.1, 0.1, 0.3));
    let walls: Vec<WallRef> = PlaneWall::box_inside(lo, hi, 0)
        .map(WallRef::Plane)
        .to_vec();
    println!("settling bed: {n} grains, {steps} steps, dt = {dt:.4e} s (0.2 Rayleigh time)");
    let mut results = Vec::new();
    for threads in threads_min..=threads_max {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()?;
        let (rate, cpg, rebuilds, state) = pool.install(|| -> Result<_, grit_dem::DemError> {
            let mut grains = Grains::with_rotation();
                    let spacing = spacing_r * r;
            let placed = fill_box_lattice(
                &mut grains,
                lo,
                hi,
                spacing,
                (0.25 * (spacing - 2.0 * r)).max(0.0),
                n,
                &RadiusDistribution::Constant { radius: r },
                0,
                &[mat],
                42,
            )?;
            let mut solver = DemSolver::new(config, vec![mat])?;
            let mut t = 0.0;
            let mut rebuilds = 0;
            let start = Instant::now();
            let cpu0 = cpu_seconds();
            let mut contacts = 0;
            let mut rebuild_secs = 0.0;
            let (mut events, mut wall_contacts, mut substepped) = (0usize, 0usize, 0usize);
            let (mut candidates, mut touching) = (0usize, 0usize);
            for _ in 0..steps {
                let t0 = Instant::now();
                let rep = solver.step(&mut grains, &walls, &[], t, dt)?;
                if rep.rebuilt {
                    rebuild_secs += t0.elapsed().as_secs_f64();
                }
                t += dt;
                rebuilds += rep.rebuilt as usize;
                contacts = rep.grain_contacts;
                events += rep.events.len();
                wall_contacts += rep.wall_contacts;
                substepped += rep.substepped_grains;
                candidates += rep.candidate_pairs;
                touching += rep.grain_contacts;
            }
            let secs = start.elapsed().as_secs_f64();
            let cpu = cpu_seconds() - cpu0;
            let rate = placed as f64 * steps as f64 / secs;
            println!("  steps with a Verlet rebuild took {rebuild_secs:.2} s of wall time in all");
            let per = |c: usize| c as f64 / steps.max(1) as f64;
            println!(
                "  per step: {:.0} wall contacts, {:.0} wall contact events, {:.0} wall-sub-stepped grains",
                per(wall_contacts),
                per(events),
                per(substepped)
            );
            println!(
                "  per step: {:.0} candidate pairs, {:.0} touching ({:.1} % of the candidates)",
                per(candidates),
                per(touching),
                100.0 * touching as f64 / candidates.max(1) as f64
            );
            println!(
                "  {placed} grains: wall {secs:.2} s, process CPU {cpu:.2} s ({:.3} M grain-steps per CPU-second)",
                placed as f64 * steps as f64 / cpu * 1e-6
            );
            Ok((rate, 2.0 * contacts as f64 / placed as f64, rebuilds, grains.position.clone()))
        })?;
        println!(
            "threads {threads}: {:.3} M grain-steps/s, contacts per grain at end {cpg:.2}, Verlet rebuilds {rebuilds}",
            rate * 1e-6
        );
        results.push(state);
    }
    // FNV-1a of the final positions' bits: equal across code versions means bit-identical.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in results.iter().take(1).flatten() {
        for c in [p.x, p.y, p.z] {
            h = (h ^ c.to_bits()).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    println!("final positions hash {h:016x}");
    if results.len() > 1 {
        println!(
            "1-thread and {}-thread final positions identical: {}",
            results.len(),
            results.windows(2).all(|w| w[0] == w[1])
        );
    }
    Ok(())
}
