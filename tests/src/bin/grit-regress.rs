//! `grit-regress [CASE...] [--bless] [--json PATH] [--quick] [--data DIR] [--list]`: runs the
//! registered regression cases (all, or those named), compares every observable with
//! `data/cases/<case>.reference.ron`, prints a table, optionally writes the JSON report, and exits
//! non-zero when a case fails. `--bless` rewrites the reference values (of the quick list with
//! `--quick`) from this run, keeping the tolerances and sources already reviewed.
//! Called by `cargo xtask regress`.

use std::path::PathBuf;
use std::process::ExitCode;

use grit_tests::cases;
use grit_tests::regress::{
    CaseContext, CaseReference, Report, bless, compare_case, default_data_dir, run_case,
};

/// Parsed command line.
struct Options {
    names: Vec<String>,
    bless: bool,
    quick: bool,
    list: bool,
    json: Option<PathBuf>,
    data_dir: PathBuf,
}

const USAGE: &str =
    "usage: grit-regress [CASE...] [--bless] [--json PATH] [--quick] [--data DIR] [--list]";

fn parse(args: &[String]) -> Result<Options, String> {
    let mut options = Options {
        names: Vec::new(),
        bless: false,
        quick: false,
        list: false,
        json: None,
        data_dir: default_data_dir(),
    };
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--bless" => options.bless = true,
            "--quick" => options.quick = true,
            "--list" => options.list = true,
            "--json" => {
                let path = it.next().ok_or("--json needs a file path")?;
                options.json = Some(PathBuf::from(path));
            }
            "--data" => {
                let path = it.next().ok_or("--data needs a folder")?;
                options.data_dir = PathBuf::from(path);
            }
            "-h" | "--help" => return Err(USAGE.to_string()),
            flag if flag.starts_with('-') => {
                return Err(format!("unknown option `{flag}`\n{USAGE}"));
            }
            name => options.names.push(name.to_string()),
        }
    }
    Ok(options)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let options = match parse(&args) {
        Ok(options) => options,
        Err(message) => {
            eprintln!("{message}");
            return ExitCode::from(2);
        }
    };
    let all = cases::all();
    if options.list {
        for case in &all {
            println!("{:<28} {}", case.name(), case.description());
        }
        return ExitCode::SUCCESS;
    }
    for name in &options.names {
        if !all.iter().any(|c| c.name() == name) {
            let known: Vec<_> = all.iter().map(|c| c.name()).collect();
            eprintln!(
                "no regression case `{name}`; registered: {}",
                known.join(", ")
            );
            return ExitCode::from(2);
        }
    }
    let ctx = CaseContext {
        data_dir: options.data_dir.clone(),
        quick: options.quick,
    };
    let mut report = Report::default();
    let mut problems = 0;
    for case in all
        .iter()
        .filter(|c| options.names.is_empty() || options.names.iter().any(|n| n == c.name()))
    {
        eprintln!(
            "grit-regress: running {} ({})",
            case.name(),
            case.description()
        );
        let path = ctx.reference_path(case.name());
        let mut reference = match CaseReference::load(&path) {
            Ok(reference) => reference,
            Err(e) => {
                eprintln!("grit-regress: {e}");
                problems += 1;
                None
            }
        };
        // A reviewed reference with an empty quick list marks a full-only case (as in
        // `cargo test`'s quick subset): `--quick` skips it unless it is being blessed.
        if options.quick && !options.bless && reference.as_ref().is_some_and(|r| r.quick.is_empty())
        {
            eprintln!(
                "grit-regress: {} is full-only (empty quick list in {}): skipped",
                case.name(),
                path.display()
            );
            continue;
        }
        let (result, wall_s) = run_case(case.as_ref(), &ctx);
        if options.bless {
            match &result {
                Ok(observables) => {
                    let blessed = bless(reference.as_ref(), observables, options.quick);
                    match blessed.save(&path, case.name()) {
                        Ok(()) => eprintln!("grit-regress: blessed {}", path.display()),
                        Err(e) => {
                            eprintln!("grit-regress: {e}");
                            problems += 1;
                        }
                    }
                    reference = Some(blessed);
                }
                Err(message) => eprintln!("grit-regress: {} not blessed: {message}", case.name()),
            }
        }
        report.cases.push(compare_case(
            case.name(),
            &result,
            wall_s,
            reference.as_ref(),
            options.quick,
        ));
    }
    print!("{}", report.table());
    if let Some(path) = &options.json {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            let _ = std::fs::create_dir_all(dir);
        }
        match std::fs::write(path, report.to_json()) {
            Ok(()) => eprintln!("grit-regress: wrote {}", path.display()),
            Err(e) => {
                eprintln!("grit-regress: cannot write {}: {e}", path.display());
                problems += 1;
            }
        }
    }
    if report.pass() && problems == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
