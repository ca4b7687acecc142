//! `cargo xtask bench [CASE]`: runs the benchmark programs, which print their own figures
//! (particle counts, steps, wall time, particle-steps per second, error against the reference).
//! Without CASE every benchmark that exists runs; a missing one is reported, not fatal.

use crate::cargo::{cargo, cargo_with_hdf5, run as run_command, workspace_root};
use crate::hdf5_setup::Hdf5Setup;

/// A benchmark: its name on the command line, the crate and the example that implement it.
struct Bench {
    name: &'static str,
    package: &'static str,
    example: &'static str,
}

/// The benchmarks implemented as examples of the physics crates.
const BENCHES: &[Bench] = &[
    Bench {
        name: "neighbours",
        package: "grit-kernels",
        example: "bench_neighbours",
    },
    Bench {
        name: "mesh",
        package: "grit-mesh",
        example: "bench_mesh",
    },
    Bench {
        name: "sph",
        package: "grit-sph",
        example: "bench_sph",
    },
    Bench {
        name: "dem",
        package: "grit-dem",
        example: "bench_dem",
    },
];

/// Runs one benchmark by name, or all of them.
pub fn run(args: &[String]) -> Result<(), String> {
    match args {
        [] => {
            let mut failed = Vec::new();
            for name in BENCHES.iter().map(|b| b.name).chain(["pelton"]) {
                if let Err(message) = run_one(name) {
                    eprintln!("xtask: bench {name}: {message}");
                    failed.push(name);
                }
            }
            if failed.is_empty() {
                Ok(())
            } else {
                Err(format!(
                    "benchmarks that did not run: {}",
                    failed.join(", ")
                ))
            }
        }
        [name] => run_one(name),
        [name, rest @ ..] if name == "pelton" => bench_pelton(rest),
        _ => Err("usage: cargo xtask bench [neighbours|mesh|sph|dem|pelton [--end-time S] [--out DIR] [--threads N] [SCENE.ron ...]]".to_string()),
    }
}

/// Runs the benchmark `name`.
fn run_one(name: &str) -> Result<(), String> {
    if name == "pelton" {
        return bench_pelton(&[]);
    }
    let Some(bench) = BENCHES.iter().find(|b| b.name == name) else {
        return Err(format!(
            "unknown benchmark `{name}`: choose one of neighbours, mesh, sph, dem, pelton"
        ));
    };
    let crate_dir = workspace_root().join("crates").join(bench.package);
    let file = crate_dir
        .join("examples")
        .join(format!("{}.rs", bench.example));
    let folder = crate_dir
        .join("examples")
        .join(bench.example)
        .join("main.rs");
    if !file.is_file() && !folder.is_file() {
        return Err(format!(
            "benchmark `{name}` is the example `{}` of {}, which does not exist yet ({} is missing)",
            bench.example,
            bench.package,
            file.display()
        ));
    }
    run_command(cargo().args([
        "run",
        "--release",
        "-p",
        bench.package,
        "--example",
        bench.example,
    ]))
}

/// `bench pelton [ARGS]`: the example `bench_pelton` of the runner crate (it links HDF5), in
/// release: three resolutions of the Pelton case to a common end time, speed (wall and CPU time,
/// particle-steps per second, load) against the change of force, wear, impacts and hit share from
/// one resolution to the next; writes target/bench/pelton/resolution.{md,svg}. `ARGS` go to the
/// example (`--end-time S`, `--out DIR`, `--threads N`, scene files instead of the ladder).
fn bench_pelton(args: &[String]) -> Result<(), String> {
    let example = workspace_root().join("crates/grit/examples/bench_pelton.rs");
    if !example.is_file() {
        return Err(format!(
            "the pelton benchmark is the example {}, which does not exist",
            example.display()
        ));
    }
    let setup = Hdf5Setup::detect()?;
    let mut command = cargo_with_hdf5(
        &setup,
        &[
            "run",
            "--release",
            "-p",
            "grit",
            "--example",
            "bench_pelton",
        ],
    );
    command.arg("--").args(args);
    run_command(&mut command)
}
