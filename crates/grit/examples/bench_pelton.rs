//! `cargo xtask bench pelton`: speed against error of the Pelton case (issue 10) over three
//! resolutions of the same physical scene (coarse = `pelton_quick.ron`, default = `pelton.ron`,
//! fine = `pelton_finer.ron`: fluid spacing 1.5, 1.0 and 0.667 mm, a constant refinement ratio
//! of 1.5, bucket grids refined by the same ratio), all run to one common end time.
//!
//! Usage: `bench_pelton [--end-time SECONDS] [--out DIR] [--threads N] [--trace-entries] [SCENE.ron ...]`
//! (default end time 2 ms, default folder `target/bench/pelton`, default scenes the ladder above).
//!
//! For every resolution it prints and writes the particle count, steps, wall and process CPU
//! time (user + system of all threads, from /proc/self/stat), particle-steps per wall and per
//! CPU second, the machine's load, the mean fluid force along the jet over the second half of
//! the run, the removed volume per model, the impacts, the share of the jet's grains that hit
//! the bucket, and the stability checks (no NaN, nothing through the bucket, exact mass
//! bookkeeping; "through" = inside the steel, plus behind the back wall for a fixed bucket);
//! then the change from each resolution to the next finer one as its error
//! estimate; and where the wear sits on the bucket (share per model within 0.3 d0 of the
//! splitter tip, on the cut-out lips, on the splitter ridge; grit::report::bucket_zones).
//! Each run also prints its time windows (`grit::report::time_windows`): per 0.5 ms, the
//! time-weighted mean fluid force on the first body, the impacts on it (count, distinct grains,
//! mean speed and normal speed) and the volume each model removed (written as
//! `<scene>_force_series.csv`).
//! Files: `resolution.md`, `resolution.svg` and `zones.md` in the output folder, and each run's
//! wear report (`<scene>_summary.md`, maps, ...).

use std::path::{Path, PathBuf};
use std::time::Instant;

use glam::DVec3;
use grit::report::bucket_zones::{ZoneShares, zone_shares, zones_markdown};
use grit::report::resolution::{ResolutionRow, resolution_markdown, resolution_svg};
use grit::report::time_windows::{TimeWindows, windows_csv};
use grit::report::{CaseRecorder, report_case};
use grit_couple::scene::MeshSpec;
use grit_couple::world::World;
use grit_mesh::Motion;
use grit_mesh::bucket::BucketParams;

/// The ladder, coarse to fine: (label, scene file stem).
const LADDER: [(&str, &str); 3] = [
    ("coarse", "pelton_quick"),
    ("default", "pelton"),
    ("fine", "pelton_finer"),
];

/// Process CPU time [s] (user + system, all threads): fields 14 and 15 of /proc/self/stat, in
/// USER_HZ = 100 ticks per second (fixed by the Linux ABI for /proc). NaN where unreadable.
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    // The command name (field 2) may contain spaces: count from the closing parenthesis.
    let Some(rest) = stat.rfind(')').map(|i| &stat[i + 1..]) else {
        return f64::NAN;
    };
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |k: usize| f.get(k).and_then(|s| s.parse::<f64>().ok());
    match (tick(11), tick(12)) {
        (Some(u), Some(s)) => (u + s) / 100.0,
        _ => f64::NAN,
    }
}

/// One-minute load average (NaN where unreadable).
fn load_average() -> f64 {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(f64::NAN)
}

/// Whether `p` [m, bucket frame] lies behind the bucket's back wall within its planform (the
/// same test as the `pelton` regression case).
fn behind_bucket(p: DVec3, b: &BucketParams) -> bool {
    p.z.abs() <= 0.5 * b.width()
        && p.y >= -0.5 * b.length()
        && p.y <= b.tip_y(p.z)
        && p.x > b.cup_depth(p.y, p.z) + b.thickness()
}

struct Options {
    end_time: f64,
    out: PathBuf,
    threads: Option<usize>,
    trace_entries: bool,
    scenes: Vec<(String, PathBuf)>,
}

fn parse_args(root: &Path) -> Result<Options, String> {
    let mut o = Options {
        end_time: 2.0e-3,
        out: root.join("target/bench/pelton"),
        threads: None,
        trace_entries: false,
        scenes: Vec::new(),
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match a.as_str() {
            "--end-time" => {
                let v = value("--end-time")?;
                o.end_time = v
                    .parse()
                    .ok()
                    .filter(|t: &f64| t.is_finite() && *t > 0.0)
                    .ok_or(format!("--end-time {v}: give a time > 0 in seconds"))?;
            }
            "--out" => o.out = PathBuf::from(value("--out")?),
            "--trace-entries" => o.trace_entries = true,
            "--threads" => {
                let v = value("--threads")?;
                o.threads = Some(
                    v.parse()
                        .ok()
                        .filter(|n: &usize| *n > 0)
                        .ok_or(format!("--threads {v}: give at least 1"))?,
                );
            }
            "--help" | "-h" => {
                println!(
                    "usage: bench_pelton [--end-time SECONDS (0.002)] [--out DIR \
                     (target/bench/pelton)] [--threads N] [--trace-entries] [SCENE.ron ...]"
                );
                std::process::exit(0);
            }
            other if other.starts_with('-') => {
                return Err(format!(
                    "unknown option {other}: see --help (scene files are given by path)"
                ));
            }
            other => {
                let p = PathBuf::from(other);
                let stem = p
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| other.to_string());
                o.scenes.push((stem, p));
            }
        }
    }
    if o.scenes.is_empty() {
        o.scenes = LADDER
            .iter()
            .map(|(label, stem)| {
                (
                    (*label).to_string(),
                    root.join(format!("data/cases/{stem}.ron")),
                )
            })
            .collect();
    }
    Ok(o)
}

/// Steps between two progress lines.
const PROGRESS_STEPS: u64 = 2000;

/// Window of the printed force series [s]: the time-weighted mean fluid force on the first body
/// and the impacts on all bodies over each window (is the force still rising at the end?).
const FORCE_WINDOW: f64 = 0.5e-3;

/// How many inside-the-steel sightings per run are printed with their position and face.
const MAX_NAMED_SIGHTINGS: u64 = 20;

/// Prints one inside-the-steel sighting: particle set and index, time [s], body-frame
/// position [mm], speed [m/s], the nearest triangle with its depth below it [mm] and its edge
/// lengths [mm] (the guard's sample patches depend on the triangle's shape).
fn report_inside(
    mesh: &grit_mesh::SurfaceMesh,
    set: usize,
    index: usize,
    time: f64,
    q: DVec3,
    v: DVec3,
) {
    let kind = ["fluid", "grain"][set.min(1)];
    let face = mesh.closest_within(q, 0.05).map(|h| {
        let c = mesh.triangle_corners(h.triangle);
        let e = [
            (c[1] - c[0]).length(),
            (c[2] - c[1]).length(),
            (c[0] - c[2]).length(),
        ];
        format!(
            "triangle {} at depth {:.3} mm, edges {:.2} / {:.2} / {:.2} mm, normal {:.3}",
            h.triangle,
            h.distance * 1e3,
            e[0] * 1e3,
            e[1] * 1e3,
            e[2] * 1e3,
            h.normal
        )
    });
    println!(
        "inside the steel: {kind} {index} at t = {:.4} ms, x = {:.3} mm, |v| = {:.3} m/s, {}",
        time * 1e3,
        q * 1e3,
        v.length(),
        face.unwrap_or_else(|| "no triangle within 50 mm".to_string())
    );
}

/// `--trace-entries`: every step, each fluid particle (by id) that lies inside the steel of
/// `body` and did not at the previous step is counted in `entries` and (the first
/// [`MAX_NAMED_SIGHTINGS`]) printed with its previous and present body-frame position [mm]
/// and the triangles nearest to both: the crossing the no-penetration guard missed.
fn trace_entries(
    body: &grit_couple::world::BodyState,
    ids: &[u64],
    pos: &[DVec3],
    vel: &[DVec3],
    time: f64,
    seen: &mut std::collections::HashMap<u64, (DVec3, bool)>,
    entries: &mut u64,
) {
    let mesh = &body.body.mesh;
    let mut now = std::collections::HashMap::with_capacity(ids.len());
    for ((&id, p), v) in ids.iter().zip(pos).zip(vel) {
        let q = body.body.to_body(*p);
        let inside = mesh.contains(q);
        if let Some(&(q0, was_inside)) = seen.get(&id)
            && inside
            && !was_inside
        {
            *entries += 1;
            if *entries <= MAX_NAMED_SIGHTINGS {
                let tri = |x: DVec3| {
                    mesh.closest_within(x, 0.05)
                        .map(|h| (h.triangle, h.distance * 1e3))
                };
                println!(
                    "entry: fluid id {id} at t = {:.5} ms from {:.4} to {:.4} mm (|v| = {:.3} m/s), nearest triangle before {:?}, after {:?} (id, mm)",
                    time * 1e3,
                    q0 * 1e3,
                    q * 1e3,
                    v.length(),
                    tri(q0),
                    tri(q)
                );
            }
        }
        now.insert(id, (q, inside));
    }
    *seen = now;
}

/// Zone distance of the wear-location table, over the jet diameter [-].
const ZONE_DISTANCE_OVER_JET: f64 = 0.3;

/// Runs one scene and fills its row; writes its wear report into `out`. Also gives the wear
/// shares by bucket zone (body frame) when the first body is the procedural bucket.
fn run_one(
    label: &str,
    path: &Path,
    o: &Options,
) -> Result<(ResolutionRow, Option<Vec<ZoneShares>>), String> {
    let (end_time, out) = (o.end_time, o.out.as_path());
    let mut loaded = grit::scene_file::load(path).map_err(|e| e.to_string())?;
    loaded.scene.end_time = end_time;
    let scene = &loaded.scene;
    let spacing = scene.fluid.as_ref().map_or(f64::NAN, |f| f.spacing);
    let buckets: Vec<Option<BucketParams>> = scene
        .bodies
        .iter()
        .map(|b| match &b.mesh {
            MeshSpec::Bucket { params, offset } => Some((*params, *offset)),
            _ => None,
        })
        .map(|o| o.filter(|(_, off)| *off == DVec3::ZERO).map(|(p, _)| p))
        .collect();
    let mut world = World::from_scene(scene, &loaded.base_dir).map_err(|e| e.to_string())?;
    let mut recorder = CaseRecorder::new(0, end_time);
    let mut particles = 0u64;
    let mut particle_steps = 0.0;
    // Sightings [inside the steel (every 20 steps), behind the back wall (every step)].
    let mut through = [0u64; 2];
    // Inside-the-steel sightings of [fluid, grains].
    let mut inside_by_set = [0u64; 2];
    let mut error: Option<String> = None;
    // --trace-entries: fluid id -> (body-frame position, inside) per body at the last step.
    let mut last: Vec<std::collections::HashMap<u64, (DVec3, bool)>> =
        vec![Default::default(); buckets.len()];
    let mut entries = 0u64;
    let mut series = TimeWindows::new(FORCE_WINDOW).ok_or("FORCE_WINDOW must be > 0")?;
    let volumes = |w: &World| -> Vec<f64> {
        w.bodies()
            .first()
            .and_then(|b| b.ledger.as_ref())
            .map(|l| {
                (0..l.models().len())
                    .map(|m| l.total_volume(m).unwrap_or(0.0))
                    .collect()
            })
            .unwrap_or_default()
    };
    // Removed volume per model at the end of the previous step [m^3].
    let mut before = volumes(&world);
    let cpu0 = cpu_seconds();
    let t0 = Instant::now();
    world
        .run_until(end_time, |w, s| {
            recorder.observe(w, s);
            let f = s.body_fluid_force.first().copied().unwrap_or(DVec3::ZERO);
            let hits = w.last_impacts().iter().filter(|(b, _)| *b == 0).map(|(_, i)| i);
            // A window opens with the volumes before its first step (the ledger has booked
            // this step's wear already; summing ~10^4 triangles per step is cheap).
            let now = volumes(w);
            series.observe(s.time, s.dt, f, hits, || std::mem::take(&mut before));
            before = now;
            let n = (s.fluid_count + s.grain_count) as u64;
            particles = particles.max(n);
            particle_steps += n as f64;
            // A progress line every PROGRESS_STEPS steps (long runs: how far they got, clean).
            if s.step % PROGRESS_STEPS == 0 {
                println!(
                    "progress: {label} t = {:.4} ms, step {}, {} fluid + {} grains, inside-the-steel sightings {}, behind {}, non-finite {}, CPU {:.0} s",
                    s.time * 1e3,
                    s.step,
                    s.fluid_count,
                    s.grain_count,
                    through[0],
                    through[1],
                    error.is_some(),
                    cpu_seconds() - cpu0
                );
            }
            let sets = [
                w.fluid().map(|f| (&f.position, &f.velocity)),
                w.grains().map(|g| (&g.position, &g.velocity)),
            ];
            for (set, (pos, vel)) in sets
                .into_iter()
                .enumerate()
                .filter_map(|(k, x)| x.map(|x| (k, x)))
            {
                for (i, (p, v)) in pos.iter().zip(vel.iter()).enumerate() {
                    if !(p.is_finite() && v.is_finite()) && error.is_none() {
                        error = Some(format!("particle {i} not finite at t = {:.4e} s", s.time));
                    }
                }
                if o.trace_entries && set == 0 {
                    let ids = w.fluid().map(|f| f.id.as_slice()).unwrap_or(&[]);
                    for (b, seen) in w.bodies().iter().zip(last.iter_mut()) {
                        trace_entries(b, ids, pos, vel, s.time, seen, &mut entries);
                    }
                }
                for (b, params) in w.bodies().iter().zip(&buckets) {
                    // Behind the back wall: the signature of tunnelling on a FIXED bucket.
                    // A runner bucket entering the jet has fluid behind it legitimately
                    // (the jet passes its back before the bucket cuts in), so for a moving
                    // body only the inside-the-steel test counts.
                    if let Some(params) = params.filter(|_| matches!(b.body.motion, Motion::Fixed))
                    {
                        through[1] += pos
                            .iter()
                            .filter(|p| behind_bucket(b.body.to_body(**p), &params))
                            .count() as u64;
                    }
                    // Inside the steel: the full containment test every 20 steps (a ray cast).
                    if s.step % 20 == 0 {
                        let mut n = 0u64;
                        for (i, (p, v)) in pos.iter().zip(vel.iter()).enumerate() {
                            let q = b.body.to_body(*p);
                            if !b.body.mesh.contains(q) {
                                continue;
                            }
                            n += 1;
                            // Name the first sightings: where, how fast, which face.
                            if through[0] + n <= MAX_NAMED_SIGHTINGS {
                                report_inside(&b.body.mesh, set, i, s.time, q, *v);
                            }
                        }
                        through[0] += n;
                        inside_by_set[set] += n;
                    }
                }
            }
        })
        .map_err(|e| e.to_string())?;
    let wall_s = t0.elapsed().as_secs_f64();
    let cpu_s = cpu_seconds() - cpu0;
    println!(
        "{label}: through-bucket sightings: {} inside the steel ({} fluid, {} grains), {} behind the back wall",
        through[0], inside_by_set[0], inside_by_set[1], through[1]
    );
    if o.trace_entries {
        println!("{label}: {entries} fluid entries into the steel (every step)");
    }
    let labels: Vec<String> = world
        .bodies()
        .first()
        .and_then(|b| b.ledger.as_ref())
        .map(|l| l.model_labels())
        .unwrap_or_default();
    let rows = series.rows(&volumes(&world));
    for r in &rows {
        let vols: Vec<String> = labels
            .iter()
            .zip(&r.volume)
            .map(|(l, v)| format!("{l} {v:.3e}"))
            .collect();
        println!(
            "{label}: window {:.2}-{:.2} ms: mean fluid force {:.2} N on the first body, {} impacts by {} grains, mean speed {:.2} m/s (normal {:.2}), removed m^3: {}",
            r.start * 1e3,
            r.end * 1e3,
            r.force,
            r.impacts,
            r.grains,
            r.mean_speed,
            r.mean_normal_speed,
            vols.join(", ")
        );
    }
    let csv = windows_csv(&rows, &labels);
    if let Some(e) = error {
        return Err(e);
    }
    if !world.mass_balances() {
        return Err(format!(
            "mass bookkeeping broken: fluid {:?}, grains {:?}",
            world.fluid_ledger(),
            world.grain_ledger()
        ));
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| label.to_string());
    std::fs::write(out.join(format!("{stem}_force_series.csv")), csv)
        .map_err(|e| format!("{stem}_force_series.csv: {e}"))?;
    let case = recorder
        .case_data(&world, &stem)
        .map_err(|e| e.to_string())?;
    let report = report_case(&case, out).map_err(|e| e.to_string())?;
    let wear = report
        .summary
        .rows
        .iter()
        .map(|r| (r.label.clone(), r.removed_volume))
        .collect();
    let zones = match (
        &scene.bodies.first().map(|b| &b.mesh),
        world.bodies().first(),
    ) {
        (Some(MeshSpec::Bucket { params, offset }), Some(b)) => {
            let mesh = &b.body.mesh;
            let centroids: Vec<DVec3> = (0..mesh.triangles().len())
                .map(|t| {
                    let c = mesh.triangle_corners(t as u32);
                    (c[0] + c[1] + c[2]) / 3.0 - *offset
                })
                .collect();
            let models: Vec<(String, Vec<f64>)> = case
                .models
                .iter()
                .map(|m| (m.label.clone(), m.volume.clone()))
                .collect();
            Some(zone_shares(
                &centroids,
                &models,
                params,
                ZONE_DISTANCE_OVER_JET * params.jet_diameter,
            ))
        }
        _ => None,
    };
    let row = ResolutionRow {
        label: label.to_string(),
        scene: stem,
        spacing,
        triangles: case.mesh.triangles.len(),
        particles,
        steps: world.steps(),
        end_time,
        wall_s,
        cpu_s,
        particle_steps,
        load: load_average(),
        force_x: report.summary.body_force.x,
        jet_flow: world.jets().first().map_or(1.0, |j| j.flow_fraction()),
        wear,
        impacts: report.summary.impacts,
        hit_share: report.summary.hit_share,
        through_body: through[0] + through[1],
    };
    Ok((row, zones))
}

fn main() -> Result<(), String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let o = parse_args(&root)?;
    std::fs::create_dir_all(&o.out).map_err(|e| format!("{}: {e}", o.out.display()))?;
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = o.threads {
        builder = builder.num_threads(n);
    }
    let pool = builder.build().map_err(|e| e.to_string())?;
    println!(
        "bench pelton: {} resolutions to t = {:.2} ms on {} threads, load {:.2} at start",
        o.scenes.len(),
        o.end_time * 1e3,
        pool.current_num_threads(),
        load_average()
    );
    let mut rows = Vec::new();
    let mut zones = Vec::new();
    let mut jet = f64::NAN;
    for (label, path) in &o.scenes {
        let (row, z) = pool.install(|| run_one(label, path, &o))?;
        if let Some(z) = z {
            zones.push((row.scene.clone(), z));
        }
        if jet.is_nan() {
            jet = grit::scene_file::load(path)
                .ok()
                .and_then(|l| match l.scene.bodies.first().map(|b| b.mesh.clone()) {
                    Some(MeshSpec::Bucket { params, .. }) => Some(params.jet_diameter),
                    _ => None,
                })
                .unwrap_or(f64::NAN);
        }
        println!(
            "{label}: {} particles, {} steps, wall {:.1} s, CPU {:.1} s, {:.3e} particle-steps per CPU s, load {:.2}, force {:.2} N, jet flow {:.4} of nominal, impacts {}, through bucket {}",
            row.particles,
            row.steps,
            row.wall_s,
            row.cpu_s,
            row.rate_cpu(),
            row.load,
            row.force_x,
            row.jet_flow,
            row.impacts,
            row.through_body
        );
        rows.push(row);
        // Write after every run so an interrupted ladder leaves its finished rows.
        let md = resolution_markdown(&rows);
        std::fs::write(o.out.join("resolution.md"), &md)
            .map_err(|e| format!("resolution.md: {e}"))?;
        let svg = resolution_svg("pelton", &rows).map_err(|e| e.to_string())?;
        std::fs::write(o.out.join("resolution.svg"), svg)
            .map_err(|e| format!("resolution.svg: {e}"))?;
        let zmd = zones_markdown(ZONE_DISTANCE_OVER_JET * jet, &zones);
        std::fs::write(o.out.join("zones.md"), zmd).map_err(|e| format!("zones.md: {e}"))?;
    }
    println!("\n{}", resolution_markdown(&rows));
    println!("{}", zones_markdown(ZONE_DISTANCE_OVER_JET * jet, &zones));
    println!(
        "written: {}",
        o.out.join("resolution.{md,svg} and zones.md").display()
    );
    let bad: u64 = rows.iter().map(|r| r.through_body).sum();
    if bad > 0 {
        return Err(format!("{bad} particle sightings through the bucket"));
    }
    Ok(())
}
