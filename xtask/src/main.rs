//! `cargo xtask <command>`: fmu (build and pack the FMUs), xml (refresh the shipped
//! modelDescription/ files), test (everything CI runs), bench (benchmarks).

mod bench;
mod package;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") => package::build_fmus().map(|_| ()),
        Some("xml") => package::write_shipped_xml(),
        Some("test") => test(),
        Some("bench") => bench::run(&args[1..]),
        _ => Err("usage: cargo xtask <fmu | xml | test | bench [--quick] [--tolerance X]>".to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask sits in the workspace root").to_path_buf()
}

/// Runs a command in the workspace root, failing with its name if it fails.
pub fn run(program: &str, args: &[&str]) -> Result<(), String> {
    eprintln!("xtask: {program} {}", args.join(" "));
    let status = Command::new(program)
        .args(args)
        .current_dir(root())
        .status()
        .map_err(|e| format!("cannot start {program}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`{program} {}` failed ({status})", args.join(" ")))
    }
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())
}

/// Everything CI runs: the FMUs are built and packed first, then every Rust test
/// (release, so the physics tests run at full speed), then a short benchmark pass so
/// the benchmark code cannot rot.
fn test() -> Result<(), String> {
    package::build_fmus()?;
    run(&cargo(), &["test", "--workspace", "--release"])?;
    bench::run(&["--quick".to_string()])
}
