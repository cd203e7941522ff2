//! `cosim [--output DIR] SCRIPT.lua [ARGS...]`: runs a Lua co-simulation script.

use cosim::script::{run_file, Output};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage: cosim [--output DIR] SCRIPT.lua [ARGS...]";

fn main() -> ExitCode {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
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
