//! `cargo xtask <command>`: fmu (build and pack the FMUs), xml (refresh the shipped
//! modelDescription/ files and the tables of docs/interface.md), paper (the paper's campaign), test (everything CI runs),
//! bench (benchmarks).

mod bench;
mod memcheck;
mod package;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result =
        match args.first().map(String::as_str) {
            Some("fmu") => package::build_fmus().map(|_| ()),
            Some("xml") => package::write_shipped_xml(),
            Some("test") => test(),
            Some("memcheck") => memcheck::run(),
            Some("bench") => bench::run(&args[1..]),
            Some("paper") => paper(&args[1..]),
            Some("ssp") => ssp(),
            _ => Err("usage: cargo xtask <fmu | xml | test | memcheck | paper [TRIALS] [T] | ssp | bench [--quick] [--max-step X] [plant | fmi | campaign | sweep]>"
                .to_string()),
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

/// Everything CI runs: the FMUs are built and packed first, clippy (every warning an
/// error, every unsafe block with its SAFETY comment), then every Rust test
/// (release, so the physics tests run at full speed), `cosim check` on both FMUs,
/// the fmpy suite in a venv,
/// every example script in a short mode, and a short benchmark pass so the benchmark
/// code cannot rot.
fn test() -> Result<(), String> {
    package::build_fmus()?;
    run(&cargo(), &["clippy", "--workspace", "--all-targets", "--release", "--", "-D", "warnings"])?;
    run(&cargo(), &["test", "--workspace", "--release"])?;
    memcheck::run()?;
    run(&cargo(), &["build", "--release", "-p", "cosim"])?;
    let cosim = root().join("target/release/cosim");
    // The FMI 3.0 archives too: their static and runtime checks.
    let fmus = [
        "target/fmu/RigidFlexManipulator3D.fmu",
        "target/fmu/AILCController.fmu",
        "target/fmu/fmi3/RigidFlexManipulator3D.fmu",
        "target/fmu/fmi3/AILCController.fmu",
    ];
    let mut check = vec!["check"];
    check.extend(fmus);
    run(cosim.to_str().unwrap(), &check)?;
    fmpy_suite()?;
    for &(script, short) in EXAMPLES {
        let mut args = vec![script];
        args.extend_from_slice(short);
        run_example(&args, &format!("out/test/{}", script.trim_start_matches("examples/").trim_end_matches(".lua")))?;
    }
    bench::run(&["--quick".to_string()])
}

/// The Python packages of the fmpy suite and the sweeps (python/, editable, with its
/// Dask, pandas and pyarrow dependencies and matplotlib for figures; polars reads the
/// Parquet results back in the tests); the venv is created when missing.
/// websocket-client and pillow drive the browser of the 3D view's tests and read its
/// screenshots.
const PYTHON_PACKAGES: &[&str] = &[
    "fmpy>=0.3.20,<0.4",
    "pytest>=7",
    "pythonfmu>=0.6,<0.8",
    "polars>=0.20",
    "websocket-client>=1.6",
    "pillow>=9",
    "-e",
    "./python[plot]",
];
const PYTHON_IMPORTS: &str =
    "import fmpy, pytest, pythonfmu, polars, matplotlib, cosim_sweep, dask.distributed, dask_jobqueue, websocket, PIL";

pub fn venv_python() -> Result<PathBuf, String> {
    let venv = root().join(".venv");
    let python = venv.join("bin/python");
    if !python.exists() {
        run("python3", &["-m", "venv", venv.to_str().unwrap()])?;
    }
    let python_str = python.to_str().unwrap();
    let check = Command::new(&python).args(["-c", PYTHON_IMPORTS]).current_dir(root()).output();
    if !check.is_ok_and(|o| o.status.success()) {
        let mut args = vec!["-m", "pip", "install", "--quiet", "--disable-pip-version-check"];
        args.extend_from_slice(PYTHON_PACKAGES);
        run(python_str, &args)?;
    }
    Ok(python)
}

/// The browser of the 3D view's tests: the distribution's Chromium, installed with
/// apt-get when no chromium is on the PATH (as root, else through `sudo -n`).
fn ensure_chromium() -> Result<(), String> {
    let found = || {
        let path = std::env::var_os("PATH").unwrap_or_default();
        std::env::split_paths(&path)
            .any(|dir| ["chromium", "chromium-browser", "google-chrome"].iter().any(|n| dir.join(n).is_file()))
    };
    if found() {
        return Ok(());
    }
    eprintln!("xtask: no chromium on the PATH: installing the distribution's");
    let root_user = Command::new("id").arg("-u").output().is_ok_and(|o| o.stdout.starts_with(b"0\n"));
    let apt = |args: &[&str]| {
        let (program, mut full) = if root_user { ("apt-get", vec![]) } else { ("sudo", vec!["-n", "apt-get"]) };
        full.extend_from_slice(args);
        eprintln!("xtask: {program} {}", full.join(" "));
        Command::new(program).args(&full).env("DEBIAN_FRONTEND", "noninteractive").status().is_ok_and(|s| s.success())
    };
    let install = ["install", "-y", "--no-install-recommends", "chromium"];
    // Package lists may be missing on a fresh machine: update once if the first try fails.
    let installed = apt(&install) || (apt(&["update"]) && apt(&install));
    if !installed {
        return Err("cannot install chromium (apt-get install chromium): the 3D view's tests need it".into());
    }
    if found() {
        Ok(())
    } else {
        Err("chromium installed but not on the PATH".into())
    }
}

/// tests/python: the FMUs in fmpy, the closed loop against cosim, the 3D view in a browser.
fn fmpy_suite() -> Result<(), String> {
    ensure_chromium()?;
    let python = venv_python()?;
    eprintln!("xtask: pytest tests/python");
    let status = Command::new(&python)
        .args(["-m", "pytest", "-q", "tests/python"])
        .current_dir(root())
        .env("COSIM_FMU_DIR", root().join("target/fmu"))
        .env("COSIM_BIN", root().join("target/release/cosim"))
        .status()
        .map_err(|e| format!("cannot start pytest: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("the fmpy suite failed ({status})"))
    }
}

/// Every example script with the arguments of its short mode.
const EXAMPLES: &[(&str, &[&str])] = &[
    ("examples/paper.lua", &["2", "0.5"]),
    ("examples/trials.lua", &["2", "0.5"]),
    ("examples/smooth.lua", &["2", "0.5"]),
    ("examples/gravity.lua", &["2", "0.5"]),
    ("examples/saturation.lua", &["2", "0.5"]),
    ("examples/robust.lua", &["3", "0.3"]),
    ("examples/sweep.lua", &["0.1"]),
    ("examples/goal.lua", &["2", "0.5"]),
    ("examples/goal_steps.lua", &["2", "0.3"]),
    ("examples/sweep_gains_parallel.lua", &["2", "0.2", "0.5,2", "1", "2"]),
    ("examples/model_exchange.lua", &["1e-6", "0.5"]),
    ("examples/ssp.lua", &["0.5"]),
];

/// Builds the FMUs and the master, then runs `cosim` on a script with the packed FMUs.
fn run_example(args: &[&str], output: &str) -> Result<(), String> {
    run(&cargo(), &["build", "--release", "-p", "cosim"])?;
    let cosim = root().join("target/release/cosim");
    let mut full = vec!["--output", output];
    full.extend_from_slice(args);
    eprintln!("xtask: cosim {}", full.join(" "));
    let status = Command::new(&cosim)
        .args(&full)
        .current_dir(root())
        .env("COSIM_FMU_DIR", root().join("target/fmu"))
        .status()
        .map_err(|e| format!("cannot start {}: {e}", cosim.display()))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`cosim {}` failed ({status})", full.join(" ")))
    }
}

/// The paper's closed loop as SSP, target/ssp/paper_loop.ssp (examples/ssp.lua: written,
/// read back and run against the loop wired in Lua, 0 to 10 s).
fn ssp() -> Result<(), String> {
    package::build_fmus()?;
    run_example(&["examples/ssp.lua"], "target/ssp")
}

/// The paper's 15-trial campaign end to end: FMUs, master, CSVs and figures in out/paper;
/// the full campaign also refreshes the README's animation, docs/arm.gif (the same bytes
/// from the same build).
fn paper(extra: &[String]) -> Result<(), String> {
    package::build_fmus()?;
    let mut args = vec!["examples/paper.lua"];
    args.extend(extra.iter().map(String::as_str));
    run_example(&args, "out/paper")?;
    if extra.is_empty() {
        let (from, to) = (root().join("out/paper/arm.gif"), root().join("docs/arm.gif"));
        std::fs::copy(&from, &to).map_err(|e| format!("{} → {}: {e}", from.display(), to.display()))?;
        eprintln!("xtask: wrote {}", to.display());
    }
    Ok(())
}
