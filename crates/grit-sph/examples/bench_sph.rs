//! Speed benchmark of grit-sph.
//!
//! 1. SPHERIC test 2 (Kleefsman et al. 2005 dam break with a box; the scene of the regression
//!    case `sph_spheric2`) at dx = 0.04 m to t = 1 s on 1 and 2 rayon threads: fluid
//!    particle-steps per wall second and per CPU second, wall and process CPU time, per-phase
//!    times. Peer: PySPH 1.0b2's `dam_break_3d` at the same spacing, 219.6 s on one core.
//! 2. The same fused pass on a periodic cube of water (random velocities, no walls) at 1e4, 1e5
//!    and 1e6 particles, to show the cost per particle-step stays flat.
//!
//! `cargo run --release -p grit-sph --example bench_sph [-- --dx 0.04 --end-time 1.0
//! --h-over-dx 1.5 --cfl 0.4 --threads 1,2 --max 1000000 --skip-spheric --skip-cube]`
//!
//! `--h-over-dx` sets the smoothing ratio of the SPHERIC-2 scene only (as `h_over_dx` in
//! `data/cases/sph_spheric2.ron`; at most 1.5, the 3 wall layers' reach); the cube keeps 1.5.
//! `--cfl` sets the SPHERIC-2 scene's CFL coefficient (as `cfl` there; default 0.4, the
//! regression case's; `--cfl 0.25`, grit-sph's default, reproduces the runs before session 9).
//!
//! CPU time is the process's utime + stime from /proc/self/stat (clock ticks of 1/100 s).

use glam::DVec3;
use grit_sph::*;
use std::time::Instant;

/// Process CPU time (user + system, all threads), s; 0 where /proc is unavailable.
fn cpu_time() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // Fields after the ")" of the command name: state is field 3; utime 14, stime 15.
    let Some(rest) = s.rsplit_once(')').map(|x| x.1) else {
        return 0.0;
    };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |k: usize| f.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_default()
}

fn water(c0: f64, alpha: f64) -> FluidPhase {
    FluidPhase {
        rest_density: 1000.0,
        eos: Eos::Tait {
            gamma: 7.0,
            sound_speed: SoundSpeed::Given(c0),
        },
        viscosity: Viscosity {
            dynamic: 1e-3,
            artificial_alpha: alpha,
        },
        pressure_floor: None,
    }
}

/// FNV-1a hash of the bits of the fluid's positions, velocities and densities, printed so
/// that A/B runs of bit-identical changes can be checked as such.
fn state_hash(fluid: &Fluid) -> u64 {
    let mut h = 0xcbf29ce484222325u64;
    let mut eat = |x: f64| {
        for b in x.to_bits().to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x100000001b3);
        }
    };
    for i in 0..fluid.len() {
        let (p, v) = (fluid.position[i], fluid.velocity[i]);
        for x in [p.x, p.y, p.z, v.x, v.y, v.z, fluid.density[i]] {
            eat(x);
        }
    }
    h
}

fn print_phases(t: &PhaseTimings) -> String {
    let tot = t.total().max(1e-300);
    format!(
        "grid {:.2} s ({:.0} %), eos+walls {:.2} s ({:.0} %), forces {:.2} s ({:.0} %), wall forces {:.2} s ({:.0} %), integrate {:.2} s ({:.0} %)",
        t.neighbours,
        100.0 * t.neighbours / tot,
        t.eos_and_walls,
        100.0 * t.eos_and_walls / tot,
        t.forces,
        100.0 * t.forces / tot,
        t.wall_forces,
        100.0 * t.wall_forces / tot,
        t.integrate,
        100.0 * t.integrate / tot
    )
}

/// Wall layers of the SPHERIC-2 tank and box (as in tests/src/cases/sph_spheric2.rs).
const WALL_LAYERS: usize = 3;

/// SPHERIC test 2 scene (geometry as in tests/src/cases/sph_spheric2.rs).
fn spheric2(dx: f64, h_over_dx: f64, cfl: f64) -> (SphSolver, Fluid, Vec<WallSet>) {
    let g: f64 = 9.81;
    let depth: f64 = 0.55;
    let c0 = 10.0 * (2.0 * g * depth).sqrt();
    let tank = DVec3::new(3.22, 1.0, 1.0);
    let domain = Domain {
        min: DVec3::splat(-0.2),
        max: tank + 0.2,
        periodic: [false; 3],
    };
    let mut settings = SphSettings::new(dx, water(c0, 0.02), domain);
    settings.h_over_dx = h_over_dx;
    settings.cfl = cfl;
    let solver = SphSolver::new(settings).expect("settings");
    let model = WallModel::Adami {
        slip: Slip::FreeSlip,
    };
    let (lo, s) = (
        DVec3::new(0.6635, 0.2985, 0.0),
        DVec3::new(0.161, 0.403, 0.161),
    );
    let v: Vec<DVec3> = (0..8)
        .map(|k| lo + s * DVec3::new((k & 1) as f64, ((k >> 1) & 1) as f64, (k >> 2) as f64))
        .collect();
    let centre = lo + 0.5 * s;
    let mut tris = Vec::new();
    for q in [
        [0u32, 4, 6, 2],
        [1, 3, 7, 5],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [4, 5, 7, 6],
    ] {
        for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
            let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
            let outward = (b - a).cross(c - a).dot((a + b + c) / 3.0 - centre) > 0.0;
            tris.push(if outward { t } else { [t[0], t[2], t[1]] });
        }
    }
    let walls = vec![
        WallSet::box_tank(DVec3::ZERO, tank, dx, WALL_LAYERS, false, [false; 3], model)
            .expect("tank"),
        WallSet::from_triangles(&v, &tris, dx, WALL_LAYERS, model).expect("box"),
    ];
    let ext = DVec3::new(3.22 - 1.992, 1.0, depth);
    let n: Vec<usize> = (0..3)
        .map(|a| ((ext[a] / dx).round() as usize).max(1))
        .collect();
    let cell = DVec3::new(
        ext.x / n[0] as f64,
        ext.y / n[1] as f64,
        ext.z / n[2] as f64,
    );
    let mut fluid = Fluid::new();
    for k in 0..n[2] {
        for j in 0..n[1] {
            for i in 0..n[0] {
                let x = DVec3::new(1.992, 0.0, 0.0)
                    + (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * cell;
                let rho = solver.hydrostatic_density(0, depth - x.z);
                fluid.push(x, DVec3::ZERO, rho, rho * cell.x * cell.y * cell.z, 0);
            }
        }
    }
    (solver, fluid, walls)
}

fn bench_spheric2(o: &Options, threads: usize) {
    let (dx, h_over_dx, cfl, end_time) = (o.dx, o.h_over_dx, o.cfl, o.end_time);
    let (mut solver, mut fluid, mut walls) = spheric2(dx, h_over_dx, cfl);
    let nw: usize = walls.iter().map(|w| w.len()).sum();
    let (w0, c0) = (Instant::now(), cpu_time());
    let mut t = PhaseTimings::default();
    let mut steps = 0usize;
    let mut particle_steps = 0usize;
    while fluid.time < end_time - 1e-12 {
        if steps.is_multiple_of(64) {
            let order = solver.locality_order(&fluid);
            fluid.permute(&order);
        }
        let max_dt = end_time - fluid.time;
        let r = solver
            .step_adaptive(&mut fluid, &mut walls, None, max_dt)
            .expect("step");
        t.add(&r.timings);
        steps += 1;
        particle_steps += fluid.len();
    }
    let (wall, cpu) = (w0.elapsed().as_secs_f64(), cpu_time() - c0);
    println!(
        "SPHERIC-2 dx = {dx}, h/dx = {h_over_dx}, CFL {cfl} to t = {end_time} s, {threads} thread(s): {} fluid + {nw} wall particles, {steps} steps, \
         wall {wall:.1} s, CPU {cpu:.1} s, {:.3} M fluid particle-steps per wall s, {:.3} M per CPU s \
         (PySPH 1.0b2: 219.6 s on one core, 0.096 M/s); load {}",
        fluid.len(),
        particle_steps as f64 / wall / 1e6,
        particle_steps as f64 / cpu.max(1e-9) / 1e6,
        load()
    );
    println!(
        "  phases: {}; state hash {:016x}",
        print_phases(&t),
        state_hash(&fluid)
    );
}

fn periodic_cube(n_side: usize, dx: f64) -> (SphSolver, Fluid) {
    let l = n_side as f64 * dx;
    let domain = Domain {
        min: DVec3::ZERO,
        max: DVec3::splat(l),
        periodic: [true; 3],
    };
    let mut s = SphSettings::new(dx, water(20.0, 0.02), domain);
    s.gravity = DVec3::ZERO;
    let solver = SphSolver::new(s).expect("settings");
    let mut fluid = Fluid::new();
    let m = solver.particle_mass(0);
    let mut seed = 1u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for k in 0..n_side {
        for j in 0..n_side {
            for i in 0..n_side {
                let p = (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * dx;
                let v = DVec3::new(rnd(), rnd(), rnd()) * 0.2;
                fluid.push(p, v, 1000.0, m, 0);
            }
        }
    }
    (solver, fluid)
}

fn bench_cube(n_side: usize, steps: usize, threads: usize) {
    let (mut solver, mut fluid) = periodic_cube(n_side, 0.01);
    let order = solver.locality_order(&fluid);
    fluid.permute(&order);
    let (dt, _) = solver.stable_dt(&fluid);
    solver.step(&mut fluid, &mut [], None, dt).expect("step");
    let mut t = PhaseTimings::default();
    let mut inter = 0;
    let (w0, c0) = (Instant::now(), cpu_time());
    for _ in 0..steps {
        let r = solver
            .step_adaptive(&mut fluid, &mut [], None, 1.0)
            .expect("step");
        t.add(&r.timings);
        inter = r.interactions;
    }
    let (wall, cpu) = (w0.elapsed().as_secs_f64(), cpu_time() - c0);
    let ps = (fluid.len() * steps) as f64;
    println!(
        "periodic cube n = {:>8}, {threads} thread(s), {steps} steps: wall {wall:.2} s, CPU {cpu:.2} s, \
         {:.3} M particle-steps per wall s, {:.3} M per CPU s, {:.0} neighbours/particle; load {}",
        fluid.len(),
        ps / wall / 1e6,
        ps / cpu.max(1e-9) / 1e6,
        inter as f64 / fluid.len() as f64,
        load()
    );
    println!("  phases: {}", print_phases(&t));
}

/// Command-line usage, printed by `--help` and after a bad argument.
const USAGE: &str = "usage: bench_sph [--dx METRES (0.04)] [--end-time SECONDS (1.0)] \
[--h-over-dx RATIO in (0, 1.5] (1.5)] [--cfl COEFFICIENT (0.4)] [--threads N[,N...] (1,2)] [--max PARTICLES (1000000)] [--skip-spheric] [--skip-cube]";

/// The value after `name` parsed as `T` and accepted by `ok`, the default when `name` is
/// absent, or an error naming the argument and the value.
fn parsed<T: std::str::FromStr>(
    args: &[String],
    name: &str,
    default: T,
    ok: impl Fn(&T) -> bool,
) -> Result<T, String> {
    match args.iter().position(|a| a == name) {
        None => Ok(default),
        Some(k) => {
            let v = args.get(k + 1).ok_or(format!("{name} needs a value"))?;
            v.parse()
                .ok()
                .filter(|x| ok(x))
                .ok_or(format!("{name} {v}: not a valid value"))
        }
    }
}

/// The command-line options.
struct Options {
    /// SPHERIC-2 particle spacing, m.
    dx: f64,
    /// SPHERIC-2 smoothing ratio h/dx.
    h_over_dx: f64,
    /// SPHERIC-2 CFL coefficient.
    cfl: f64,
    /// SPHERIC-2 end time, s.
    end_time: f64,
    /// Rayon thread counts to run.
    threads: Vec<usize>,
    /// Largest periodic-cube particle count.
    max: usize,
}

/// Checks every argument (unknown ones are refused, not ignored) and reads the options.
fn options(args: &[String]) -> Result<Options, String> {
    let valued = [
        "--dx",
        "--h-over-dx",
        "--cfl",
        "--end-time",
        "--threads",
        "--max",
    ];
    let mut k = 1;
    while k < args.len() {
        match args[k].as_str() {
            a if valued.contains(&a) => k += 2,
            "--skip-spheric" | "--skip-cube" => k += 1,
            other => return Err(format!("unknown argument {other}")),
        }
    }
    let dx = parsed(args, "--dx", 0.04, |x: &f64| x.is_finite() && *x > 0.0)?;
    // The wall layers hold the kernel support 2h only up to h/dx = WALL_LAYERS / 2.
    let most = WALL_LAYERS as f64 / 2.0;
    let h_over_dx = parsed(args, "--h-over-dx", 1.5, |x: &f64| *x > 0.0 && *x <= most)?;
    let cfl = parsed(args, "--cfl", 0.4, |x: &f64| x.is_finite() && *x > 0.0)?;
    let end_time = parsed(args, "--end-time", 1.0, |x: &f64| x.is_finite() && *x > 0.0)?;
    let max = parsed(args, "--max", 1_000_000usize, |_| true)?;
    let threads = match args.iter().position(|a| a == "--threads") {
        None => vec![1, 2],
        Some(k) => {
            let v = args.get(k + 1).ok_or("--threads needs a value")?;
            v.split(',')
                .map(|t| t.parse::<usize>().ok().filter(|n| *n > 0))
                .collect::<Option<Vec<_>>>()
                .ok_or(format!("--threads {v}: give counts >= 1, comma-separated"))?
        }
    };
    Ok(Options {
        dx,
        h_over_dx,
        cfl,
        end_time,
        threads,
        max,
    })
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return;
    }
    let o = match options(&args) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("bench_sph: {e}\n{USAGE}");
            std::process::exit(2);
        }
    };
    let flag = |name: &str| args.iter().any(|a| a == name);
    println!(
        "grit-sph bench (Wendland C2, h/dx = {} for SPHERIC-2 and 1.5 for the cube, Tait, continuity + Fourtakas diffusion, AV + Morris, Adami walls)",
        o.h_over_dx
    );
    for &n in &o.threads {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .expect("pool");
        pool.install(|| {
            if !flag("--skip-spheric") {
                bench_spheric2(&o, n);
            }
            if !flag("--skip-cube") {
                for (n_side, steps) in [(22usize, 40usize), (47, 8), (100, 2)] {
                    if n_side * n_side * n_side <= o.max {
                        bench_cube(n_side, steps, n);
                    }
                }
            }
        });
    }
}
