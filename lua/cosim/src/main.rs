//! The `cosim` command line (clap): a Lua script by default, or one verb.

use clap::{Args, Parser, Subcommand};
use cosim::check::{self, report, Options, Outcome};
use cosim::engine::simulate::{self, Setting, Simulation};
use cosim::engine::unit::{Integration, Tolerance};
use cosim::script::{run_file, Output};
use cosim::task::{self, Task};
use fmi_import::description::Validation;
use fmi_import::instance::CoSimulationModes;
use std::path::PathBuf;
use std::process::ExitCode;

const EXIT_CODES: &str = "Exit codes: 0 the script ran to its end; 1 it failed (its error is printed with \
file and line); 2 the command line is wrong.";
const RUN_EXIT_CODES: &str = "Exit codes: 0 the task is done (now or before: nothing was rerun); 1 it failed (its \
error and stderr are in meta.json); 2 the command line is wrong; 3 (--dry-run) it is not done.";
const CHECK_EXIT_CODES: &str =
    "Exit codes: 0 every check passed or was skipped; 1 a check failed; 2 the command line is wrong.";

/// A Lua-scripted FMI 2.0 co-simulation master for any Co-Simulation FMU.
#[derive(Parser)]
#[command(
    name = "cosim",
    version,
    override_usage = "cosim [--output DIR] SCRIPT.lua [ARGS]...\n       cosim run SCRIPT.lua [--params JSON] [--param NAME=VALUE]... --output DIR [ARGS]...\n       cosim simulate [OPTIONS] FMU\n       cosim describe [--variant V] SSP\n       cosim check [--json] [--junit FILE] [--no-policy] FMU...",
    after_help = EXIT_CODES,
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true
)]
struct Cli {
    #[command(subcommand)]
    verb: Option<Verb>,
    #[command(flatten)]
    script: ScriptArgs,
}

#[derive(Subcommand)]
enum Verb {
    /// Run a script as a task: with params (cosim.params), its results in
    /// DIR/<content hash> with meta.json and _SUCCESS; a done task is not rerun
    #[command(after_help = RUN_EXIT_CODES)]
    Run(RunArgs),
    /// Simulate one FMU from start to stop and write its outputs as CSV, with fmpy
    /// simulate's defaults (DefaultExperiment start, stop and step; every output)
    #[command(after_help = EXIT_CODES)]
    Simulate(SimulateArgs),
    /// Print what cosim reads from an SSP (an .ssp archive, an unpacked folder, an
    /// .ssd) as JSON: grid, components and connectors, connections as run (traced and
    /// with their transformations), the values set, the outputs recorded by default
    #[command(after_help = EXIT_CODES)]
    Describe(DescribeArgs),
    /// Check FMUs for compliance with FMI 2.0 or 3.0, Co-Simulation and Model Exchange
    /// (each runtime scenario in its own process)
    #[command(after_help = CHECK_EXIT_CODES)]
    Check(CheckArgs),
    /// A scenario child of `check` (internal)
    #[command(name = "__check-scenario", hide = true)]
    CheckScenario { version: String, scenario: String, fmu: PathBuf },
    /// Restores a serialized state in a fresh process for `check` (internal)
    #[command(name = "__check-restore", hide = true)]
    CheckRestore { fmu: PathBuf, state: PathBuf },
}

/// `cosim [--output DIR] SCRIPT.lua [ARGS]...`: runs a Lua script.
#[derive(Args)]
struct ScriptArgs {
    /// Folder for the script's results (cosim.output) [default: out/<script name>]
    #[arg(long, value_name = "DIR")]
    output: Option<PathBuf>,
    /// The Lua script to run
    #[arg(value_name = "SCRIPT.lua", required = true)]
    script: Option<PathBuf>,
    /// The script's arguments, in `arg` and `cosim.args`
    #[arg(trailing_var_arg = true, allow_hyphen_values = true, value_name = "ARGS")]
    args: Vec<String>,
}

#[derive(Args)]
struct RunArgs {
    /// The Lua script of the task
    #[arg(value_name = "SCRIPT.lua")]
    script: PathBuf,
    /// The params as a JSON object of numbers, strings and booleans
    #[arg(long, value_name = "JSON")]
    params: Option<String>,
    /// One param (repeatable; the value is read as JSON, or else as a string)
    #[arg(long = "param", value_name = "NAME=VALUE", value_parser = name_value)]
    param: Vec<(String, String)>,
    /// The folder that holds every task's results folder
    #[arg(long, value_name = "DIR")]
    output: PathBuf,
    /// Only say whether the task is done (exit 0, "done: DIR") or not (exit 3)
    #[arg(long)]
    dry_run: bool,
    /// End with the process that started this one (Linux): a sweep worker that is
    /// killed takes its running task along instead of leaving it to finish unseen
    #[arg(long)]
    exit_with_parent: bool,
    /// The script's arguments, in `arg` and `cosim.args`
    #[arg(trailing_var_arg = true, allow_hyphen_values = true, value_name = "ARGS")]
    args: Vec<String>,
}

#[derive(Args)]
struct SimulateArgs {
    /// The FMU to simulate, or an SSP (an .ssp archive, an unpacked folder, an .ssd)
    fmu: PathBuf,
    /// SSP: the variant to run (an SSD beside SystemStructure.ssd, by file or name)
    #[arg(long)]
    variant: Option<String>,
    /// SSP: step the components in parallel (Jacobi), every input from the outputs
    /// before the step, so feedthrough both ways is no algebraic loop (libcosim's way)
    #[arg(long)]
    jacobi: bool,
    /// Start time, s [default: DefaultExperiment startTime, or 0]
    #[arg(long)]
    start: Option<f64>,
    /// Stop time, s [default: DefaultExperiment stopTime, or start + 1]
    #[arg(long)]
    stop: Option<f64>,
    /// Communication step, s [default: DefaultExperiment stepSize, doubled until at most
    /// 1000 steps remain; without one, a round interval giving 500 to 1000 steps; for
    /// Model Exchange, fmpy's 10^(round(log10(stop - start)) - 3), doubled likewise]
    #[arg(long)]
    step: Option<f64>,
    /// The FMU's interface to run: cs (Co-Simulation) or me (Model Exchange,
    /// integrated by cosim with --solver)
    #[arg(long, value_name = "cs|me", default_value = "cs")]
    interface: String,
    /// The solver for --interface me: euler (fmpy's forward Euler, one step per
    /// communication step)
    #[arg(long, value_name = "NAME")]
    solver: Option<String>,
    /// FMI 3.0 Co-Simulation: instantiate with eventModeUsed and handle the events the
    /// FMU signals (a row before each and one after), as fmpy's use_event_mode
    #[arg(long)]
    event_mode: bool,
    /// FMI 3.0 Co-Simulation: allow the FMU to return early from fmi3DoStep (a row where
    /// it got to, and on from there), as fmpy's early_return_allowed
    #[arg(long)]
    early_return: bool,
    /// Tolerance for fmi2SetupExperiment [default: DefaultExperiment tolerance]
    #[arg(long, conflicts_with = "no_tolerance")]
    tolerance: Option<f64>,
    /// Pass no tolerance to fmi2SetupExperiment
    #[arg(long)]
    no_tolerance: bool,
    /// CSV with time first; the columns that name inputs drive them
    #[arg(long, value_name = "CSV")]
    input: Option<PathBuf>,
    /// Where to write the results [default: <FMU name>_out.csv]
    #[arg(long, value_name = "CSV")]
    output: Option<PathBuf>,
    /// A parameter or start value, read in the variable's type (repeatable)
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = name_value)]
    settings: Vec<(String, String)>,
    /// A variable to record instead of every output (repeatable)
    #[arg(long = "record", value_name = "NAME")]
    record: Vec<String>,
    /// Run an FMU whose modelDescription breaks harmless rules (a start value with
    /// initial="calculated", an Integer marked continuous, ...), with a warning for each,
    /// as fmpy's validate=False; the archive's and the binary's rules still hold
    #[arg(long)]
    no_validate: bool,
    /// Do not add communication points where an input jumps (fmpy adds them for FMUs
    /// that can vary their step, and so does cosim simulate by default)
    #[arg(long)]
    no_input_events: bool,
    /// Record every output before the inputs at each point are set, as fmpy does (by
    /// default outputs that depend on inputs are recorded after them)
    #[arg(long)]
    record_before_inputs: bool,
}

#[derive(Args)]
struct DescribeArgs {
    /// The SSP
    ssp: PathBuf,
    /// The variant to read (an SSD beside SystemStructure.ssd, by file or name)
    #[arg(long)]
    variant: Option<String>,
    /// Read components whose modelDescription breaks harmless rules, with a warning
    #[arg(long)]
    no_validate: bool,
}

#[derive(Args)]
struct CheckArgs {
    /// Print the findings as JSON: one object per FMU, one per line (JSON Lines)
    #[arg(long)]
    json: bool,
    /// Also write the findings as JUnit XML to FILE (one <testsuite> per FMU)
    #[arg(long, value_name = "FILE")]
    junit: Option<PathBuf>,
    /// Skip the checks that are policy beyond the standard
    #[arg(long)]
    no_policy: bool,
    /// The FMUs to check
    #[arg(required = true, value_name = "FMU")]
    fmus: Vec<PathBuf>,
}

fn main() -> ExitCode {
    // Before any thread starts: Ctrl-C or a kill leaves no extracted FMU behind.
    fmi_import::archive::remove_folders_on_stop_signals();
    let cli = Cli::parse();
    match cli.verb {
        Some(Verb::Run(args)) => run_task(args),
        Some(Verb::Simulate(args)) => simulate(args),
        Some(Verb::Describe(args)) => describe(args),
        Some(Verb::Check(args)) => check_fmus(&args),
        Some(Verb::CheckScenario { version, scenario, fmu }) => {
            ExitCode::from(check::child(&version, &scenario, &fmu) as u8)
        }
        Some(Verb::CheckRestore { fmu, state }) => ExitCode::from(check::restore_child(&fmu, &state) as u8),
        None => run_script(cli.script),
    }
}

fn run_script(args: ScriptArgs) -> ExitCode {
    let script = args.script.expect("clap requires the script");
    let stem = script.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "script".into());
    let output = Output::new(args.output.unwrap_or_else(|| PathBuf::from("out").join(stem)));
    match run_file(&script, output, &args.args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("cosim: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run_task(args: RunArgs) -> ExitCode {
    let mut params = match args.params.as_deref().map(serde_json::from_str::<serde_json::Value>) {
        None => serde_json::Map::new(),
        Some(Ok(serde_json::Value::Object(map))) => map,
        Some(Ok(_)) => return usage("--params takes a JSON object, e.g. '{\"gamma\": 10}'"),
        Some(Err(e)) => return usage(&format!("--params is not JSON: {e}")),
    };
    for (name, value) in args.param {
        let value = serde_json::from_str(&value).unwrap_or(serde_json::Value::String(value));
        params.insert(name, value);
    }
    let task = Task { script: args.script, params, output: args.output, args: args.args };
    if args.exit_with_parent {
        task::exit_with_parent();
    }
    if args.dry_run {
        return match task::find_done(&task) {
            Ok(Some(dir)) => {
                println!("done: {}", dir.display());
                ExitCode::SUCCESS
            }
            Ok(None) => {
                println!("not done");
                ExitCode::from(3)
            }
            Err(e) => {
                eprintln!("cosim: {e}");
                ExitCode::FAILURE
            }
        };
    }
    let outcome = task::run(&task);
    // What the script wrote with io.write sits in C's stdout buffer: out before the
    // contract line, which must be the last.
    // SAFETY: fflush(NULL) flushes every C stream.
    unsafe { libc::fflush(std::ptr::null_mut()) };
    match outcome {
        Ok(task::Outcome::Done(dir)) => {
            println!("done: {}", dir.display());
            ExitCode::SUCCESS
        }
        Ok(task::Outcome::AlreadyDone(dir)) => {
            println!("done before, not rerun: {}", dir.display());
            ExitCode::SUCCESS
        }
        Ok(task::Outcome::Failed(error, dir)) => {
            println!("failed: {}", dir.display());
            eprintln!("cosim: {error}");
            eprintln!("cosim: the task failed; its record: {}", dir.join("meta.json").display());
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("cosim: {e}");
            ExitCode::FAILURE
        }
    }
}

/// `NAME=VALUE` from the command line.
fn name_value(text: &str) -> Result<(String, String), String> {
    text.split_once('=').map(|(n, v)| (n.to_string(), v.to_string())).ok_or_else(|| "give NAME=VALUE".to_string())
}

fn usage(message: &str) -> ExitCode {
    eprintln!("cosim: {message}");
    ExitCode::from(2)
}

fn simulate(args: SimulateArgs) -> ExitCode {
    let tolerance = match (args.tolerance, args.no_tolerance) {
        (Some(x), _) => Tolerance::Given(x),
        (None, true) => Tolerance::Off,
        (None, false) => Tolerance::FromModel,
    };
    let output = args.output.clone().unwrap_or_else(|| {
        let stem = args.fmu.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "fmu".into());
        PathBuf::from(format!("{stem}_out.csv"))
    });
    let is_ssp = args.fmu.is_dir() || args.fmu.extension().is_some_and(|e| e == "ssp" || e == "ssd");
    if is_ssp {
        return simulate_ssp(args, tolerance, &output);
    }
    if args.variant.is_some() || args.jacobi {
        return usage("--variant and --jacobi are for an SSP, not one FMU");
    }
    let settings = args.settings.into_iter().map(|(name, value)| (name, Setting::Text(value))).collect();
    let modes = CoSimulationModes { event_mode: args.event_mode, early_return: args.early_return };
    let integration = match Integration::parse(Some(&args.interface), args.solver.as_deref(), modes) {
        Ok(integration) => integration,
        Err(e) => {
            eprintln!("cosim: {e}");
            return ExitCode::from(2);
        }
    };
    let simulation = Simulation {
        integration,
        fmu: args.fmu,
        start: args.start,
        stop: args.stop,
        step: args.step,
        tolerance,
        inputs: args.input,
        record: (!args.record.is_empty()).then_some(args.record),
        settings,
        validation: if args.no_validate { Validation::Lenient } else { Validation::Strict },
        input_events: !args.no_input_events,
        record_before_inputs: args.record_before_inputs,
    };
    write_trial(simulate::simulate(&simulation), &output)
}

/// `cosim simulate` of an SSP: the options that make sense for a system of FMUs.
fn simulate_ssp(args: SimulateArgs, tolerance: Tolerance, output: &std::path::Path) -> ExitCode {
    let not_for_ssp = [
        (args.interface != "cs", "--interface (a component's implementation attribute chooses)"),
        (args.solver.is_some(), "--solver"),
        (args.event_mode || args.early_return, "--event-mode and --early-return"),
        (args.input.is_some(), "--input"),
        (args.no_input_events || args.record_before_inputs, "--no-input-events and --record-before-inputs"),
    ];
    if let Some((_, option)) = not_for_ssp.iter().find(|(given, _)| *given) {
        return usage(&format!("{option} is for one FMU, not an SSP"));
    }
    let options = cosim::ssp::Options {
        variant: args.variant.clone(),
        start: args.start,
        stop: args.stop,
        step: args.step,
        validation: if args.no_validate { Validation::Lenient } else { Validation::Strict },
    };
    let record = (!args.record.is_empty()).then_some(args.record.as_slice());
    write_trial(cosim::ssp::simulate(&args.fmu, &options, &args.settings, record, (tolerance, args.jacobi)), output)
}

fn describe(args: DescribeArgs) -> ExitCode {
    let options = cosim::ssp::Options {
        variant: args.variant,
        start: None,
        stop: None,
        step: None,
        validation: if args.no_validate { Validation::Lenient } else { Validation::Strict },
    };
    match cosim::ssp::load(&args.ssp, &options) {
        Ok(loaded) => {
            println!("{:#}", cosim::ssp::structure(&loaded));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("cosim: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The run's rows as CSV at `output` (a run that ended early says why).
fn write_trial(result: fmi_import::Result<cosim::engine::Trial>, output: &std::path::Path) -> ExitCode {
    let written = result.and_then(|trial| {
        if let Some(why) = &trial.ended_early {
            eprintln!("cosim: the run ended early: {why}");
        }
        std::fs::write(output, trial.to_csv()).map_err(|e| fmi_import::Error::new(format!("{}: {e}", output.display())))
    });
    match written {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("cosim: {e}");
            ExitCode::FAILURE
        }
    }
}

fn check_fmus(args: &CheckArgs) -> ExitCode {
    let options = Options { policy: !args.no_policy };
    let mut failed = false;
    let mut suites = Vec::new();
    for fmu in &args.fmus {
        let findings = check::check(fmu, &options);
        failed |= findings.iter().any(|f| f.outcome == Outcome::Fail);
        if args.json {
            print!("{}", report::json(fmu, &findings));
        } else {
            println!("{}", fmu.display());
            print!("{}", report::text(&findings));
        }
        suites.push(report::junit_suite(fmu, &findings));
    }
    if let Some(path) = &args.junit {
        if let Err(e) = std::fs::write(path, report::junit(&suites)) {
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
