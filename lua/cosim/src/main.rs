//! `cosim [--output DIR] SCRIPT.lua [ARGS...]`: runs a Lua co-simulation script.
//! `cosim check [--json] [--junit FILE] [--no-policy] FMU...`: checks FMUs.

use cosim::script::{run_file, Output};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str =
    "usage: cosim [--output DIR] SCRIPT.lua [ARGS...]\n       cosim check [--json] [--junit FILE] [--no-policy] FMU...";

fn main() -> ExitCode {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("check") => return check(&args[1..]),
        Some("__check-restore") if args.len() == 3 => {
            let (fmu, state) = (std::path::Path::new(&args[1]), std::path::Path::new(&args[2]));
            return ExitCode::from(cosim::check::restore_child(fmu, state) as u8);
        }
        Some("__check-scenario") if args.len() == 3 => {
            return ExitCode::from(cosim::check::child(&args[1], std::path::Path::new(&args[2])) as u8)
        }
        _ => {}
    }
    let mut output: Option<PathBuf> = None;
    while let Some(first) = args.first() {
        match first.as_str() {
            "--output" if args.len() > 1 => {
                output = Some(PathBuf::from(&args[1]));
                args.drain(..2);
            }
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            _ => break,
        }
    }
    let Some(script) = args.first().cloned() else {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    };
    let script = PathBuf::from(script);
    let stem = script.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "script".into());
    let output = Output { dir: output.unwrap_or_else(|| PathBuf::from("out").join(stem)) };
    match run_file(&script, output, &args[1..]) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("cosim: {message}");
            ExitCode::FAILURE
        }
    }
}

fn check(args: &[String]) -> ExitCode {
    let (mut as_json, mut junit, mut policy, mut fmus) = (false, None, true, Vec::new());
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--json" => as_json = true,
            "--no-policy" => policy = false,
            "--junit" if i + 1 < args.len() => {
                junit = Some(PathBuf::from(&args[i + 1]));
                i += 1;
            }
            other => fmus.push(PathBuf::from(other)),
        }
        i += 1;
    }
    if fmus.is_empty() {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    }
    let mut failed = false;
    let mut suites = Vec::new();
    for fmu in &fmus {
        let findings = cosim::check::check(fmu, &cosim::check::Options { policy });
        failed |= findings.iter().any(|f| f.outcome == cosim::check::Outcome::Fail);
        if as_json {
            print!("{}", cosim::check::json(fmu, &findings));
        } else {
            println!("{}", fmu.display());
            print!("{}", cosim::check::text(&findings));
        }
        suites.push(cosim::check::junit(fmu, &findings));
    }
    if let Some(path) = junit {
        if let Err(e) = std::fs::write(&path, suites.join("")) {
            eprintln!("cosim: {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
    }
    if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
