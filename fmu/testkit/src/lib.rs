//! A test host for our FMU binaries: loads a built cdylib with the importer's
//! dlopen binding (the same code the `cosim` master uses) and drives it through its
//! exported C functions, with statuses in the export layer's terms.

pub mod conformance;
pub mod dependencies;

use fmi_export::fmi2::types::*;
pub use fmi_import::binary::Binary as Fmu;
use fmi_import::binary::CallbackFunctions;
use fmi_import::instance::Instance as ImportedInstance;
pub use fmi_import::instance::LogRecord;
use std::ffi::CString;
use std::os::raw::{c_char, c_int};
use std::path::{Path, PathBuf};

/// A status code from an FMU as the export layer's enum (the codes are the
/// standard's, so an unknown one is a test failure).
pub fn status(code: c_int) -> Fmi2Status {
    Fmi2Status::from_code(code)
        .unwrap_or_else(|| panic!("the FMU returned status {code}, outside the standard's enumeration"))
}

/// Loads a built library.
pub fn load(path: &std::path::Path) -> Fmu {
    Fmu::load(path).unwrap_or_else(|e| panic!("{e}"))
}

/// The cdylib cargo built next to the running test executable
/// (target/<profile>/lib<crate>.so, the test itself lives in target/<profile>/deps).
pub fn built_library(crate_name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let file = format!("lib{}.so", crate_name.replace('-', "_"));
    let deps = exe.parent().expect("deps folder");
    [deps.join(&file), deps.parent().expect("profile folder").join(&file)]
        .into_iter()
        .find(|p| p.exists())
        .unwrap_or_else(|| panic!("{file} not built next to {}", exe.display()))
}

/// Callbacks whose logger (the importer's C shim) records every message.
pub struct Callbacks(fmi_import::instance::Callbacks);

impl Default for Callbacks {
    fn default() -> Self {
        Self::new()
    }
}

impl Callbacks {
    pub fn new() -> Callbacks {
        Callbacks(fmi_import::instance::Callbacks::new("", false))
    }

    pub fn functions(&self) -> &CallbackFunctions {
        self.0.functions()
    }

    pub fn messages(&self) -> Vec<LogRecord> {
        self.0.log().messages()
    }

    pub fn clear(&self) {
        self.0.log().clear()
    }

    /// True when some logged message contains every one of `needles`.
    pub fn logged(&self, needles: &[&str]) -> bool {
        self.0.log().contains(needles)
    }
}

/// An instance with its own callbacks; freed on drop.
/// An instance of a built FMU. The component and the library it came from are private
/// (a raw call takes them through `c()` and `fmu()` in the caller's own unsafe block),
/// so no safe method can be pointed at another component.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    c: Fmi2Component,
    pub callbacks: Callbacks,
}

/// An FMU state an instance got from its FMU: made only by `get_state` and
/// `deserialize`, so the safe methods hand the FMU only pointers it gave (a freed one
/// included: our FMUs must refuse it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State(Fmi2FmuState);

// SAFETY: an FMI instance may move between threads if used from one at a time, which `&mut self` (or the test) ensures.
unsafe impl Send for Instance<'_> {}

impl<'a> Instance<'a> {
    /// The component, for raw calls in tests.
    pub fn c(&self) -> Fmi2Component {
        self.c
    }

    pub fn fmu(&self) -> &'a Fmu {
        self.fmu
    }

    /// A Co-Simulation instance.
    pub fn new(fmu: &'a Fmu, name: &str, guid: &str) -> Option<Instance<'a>> {
        Self::new_as(fmu, name, guid, FMI2_CO_SIMULATION)
    }

    /// A Model Exchange instance.
    pub fn new_model_exchange(fmu: &'a Fmu, name: &str, guid: &str) -> Option<Instance<'a>> {
        Self::new_as(fmu, name, guid, FMI2_MODEL_EXCHANGE)
    }

    pub fn new_as(fmu: &'a Fmu, name: &str, guid: &str, fmu_type: Fmi2Type) -> Option<Instance<'a>> {
        let callbacks = Callbacks::new();
        let (name, guid) = (CString::new(name).unwrap(), CString::new(guid).unwrap());
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        let c = unsafe {
            (fmu.functions().fmi2Instantiate)(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                std::ptr::null(),
                callbacks.functions(),
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        (!c.is_null()).then_some(Instance { fmu, c, callbacks })
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> Fmi2Status {
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        status(unsafe {
            (self.fmu.functions().fmi2SetupExperiment)(
                self.c,
                FMI2_FALSE,
                0.0,
                start,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        })
    }

    pub fn enter_init(&self) -> Fmi2Status {
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        status(unsafe { (self.fmu.functions().fmi2EnterInitializationMode)(self.c) })
    }

    pub fn exit_init(&self) -> Fmi2Status {
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        status(unsafe { (self.fmu.functions().fmi2ExitInitializationMode)(self.c) })
    }

    /// SetupExperiment, enter and exit initialization: every status must be OK.
    pub fn initialize(&self, start: f64, stop: Option<f64>) {
        assert_eq!(self.setup(start, stop), Fmi2Status::Ok);
        assert_eq!(self.enter_init(), Fmi2Status::Ok);
        assert_eq!(self.exit_init(), Fmi2Status::Ok, "{:?}", self.callbacks.messages());
    }

    pub fn do_step(&self, t: f64, h: f64) -> Fmi2Status {
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        status(unsafe { (self.fmu.co_simulation().unwrap().fmi2DoStep)(self.c, t, h, FMI2_TRUE) })
    }

    pub fn set_real(&self, vr: &[u32], values: &[f64]) -> Fmi2Status {
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        status(unsafe { (self.fmu.functions().fmi2SetReal)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) })
    }

    pub fn get_real(&self, vr: &[u32]) -> Result<Vec<f64>, Fmi2Status> {
        let mut out = vec![0.0; vr.len()];
        self.get_real_into(vr, &mut out).map(|()| out)
    }

    /// fmi2GetReal into `out` (as long as `vr`), without allocating: for benchmarks.
    pub fn get_real_into(&self, vr: &[u32], out: &mut [f64]) -> Result<(), Fmi2Status> {
        assert_eq!(vr.len(), out.len(), "one output per value reference");
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        match status(unsafe { (self.fmu.functions().fmi2GetReal)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) }) {
            Fmi2Status::Ok => Ok(()),
            s => Err(s),
        }
    }

    pub fn set_integer(&self, vr: &[u32], values: &[i32]) -> Fmi2Status {
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        status(unsafe { (self.fmu.functions().fmi2SetInteger)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) })
    }

    pub fn get_integer(&self, vr: &[u32]) -> Result<Vec<i32>, Fmi2Status> {
        let mut out = vec![0; vr.len()];
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        match status(unsafe { (self.fmu.functions().fmi2GetInteger)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) })
        {
            Fmi2Status::Ok => Ok(out),
            s => Err(s),
        }
    }

    pub fn set_boolean(&self, vr: &[u32], values: &[bool]) -> Fmi2Status {
        let values: Vec<i32> = values.iter().map(|&b| b as i32).collect();
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        status(unsafe { (self.fmu.functions().fmi2SetBoolean)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) })
    }

    pub fn set_string(&self, vr: &[u32], values: &[CString]) -> Fmi2Status {
        let pointers: Vec<*const c_char> = values.iter().map(|v| v.as_ptr()).collect();
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        status(unsafe { (self.fmu.functions().fmi2SetString)(self.c, vr.as_ptr(), vr.len(), pointers.as_ptr()) })
    }

    pub fn terminate(&self) -> Fmi2Status {
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        status(unsafe { (self.fmu.functions().fmi2Terminate)(self.c) })
    }

    pub fn reset(&self) -> Fmi2Status {
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        status(unsafe { (self.fmu.functions().fmi2Reset)(self.c) })
    }

    pub fn get_state(&self) -> State {
        let mut s: Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: a live component; a NULL *s asks for a new state.
        assert_eq!(status(unsafe { (self.fmu.functions().fmi2GetFMUstate)(self.c, &mut s) }), Fmi2Status::Ok);
        State(s)
    }

    pub fn set_state(&self, s: State) -> Fmi2Status {
        // SAFETY: a live component and a state its FMU made (possibly freed, which our
        // FMUs detect).
        status(unsafe { (self.fmu.functions().fmi2SetFMUstate)(self.c, s.0) })
    }

    pub fn free_state(&self, s: State) -> Fmi2Status {
        let mut raw = s.0;
        // SAFETY: as for set_state.
        status(unsafe { (self.fmu.functions().fmi2FreeFMUstate)(self.c, &mut raw) })
    }

    pub fn serialize(&self, s: State) -> Vec<u8> {
        let mut size = 0usize;
        assert_eq!(
            // SAFETY: as for set_state; `size` is a local.
            status(unsafe { (self.fmu.functions().fmi2SerializedFMUstateSize)(self.c, s.0, &mut size) }),
            Fmi2Status::Ok
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            // SAFETY: the buffer holds the `size` bytes the FMU asked for.
            status(unsafe {
                (self.fmu.functions().fmi2SerializeFMUstate)(self.c, s.0, bytes.as_mut_ptr() as *mut c_char, size)
            }),
            Fmi2Status::Ok
        );
        bytes
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<State, Fmi2Status> {
        let mut s: Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: the FMU reads bytes.len() bytes and writes a new state to `s`.
        match status(unsafe {
            (self.fmu.functions().fmi2DeSerializeFMUstate)(self.c, bytes.as_ptr() as *const c_char, bytes.len(), &mut s)
        }) {
            Fmi2Status::Ok => Ok(State(s)),
            status => Err(status),
        }
    }

    fn me(&self) -> &fmi_import::binary::ModelExchangeFunctions {
        self.fmu.model_exchange().expect("the FMU exports the Model Exchange functions")
    }

    pub fn enter_event_mode(&self) -> Fmi2Status {
        // SAFETY: a live component of this instance's FMU.
        status(unsafe { (self.me().fmi2EnterEventMode)(self.c) })
    }

    pub fn new_discrete_states(&self) -> (Fmi2Status, Fmi2EventInfo) {
        // Every field set, so the test sees which ones the FMU writes.
        let mut info = Fmi2EventInfo {
            new_discrete_states_needed: 7,
            terminate_simulation: 7,
            nominals_of_continuous_states_changed: 7,
            values_of_continuous_states_changed: 7,
            next_event_time_defined: 7,
            next_event_time: f64::NAN,
        };
        // SAFETY: a live component; `info` is a local.
        (status(unsafe { (self.me().fmi2NewDiscreteStates)(self.c, &mut info) }), info)
    }

    pub fn enter_continuous_time_mode(&self) -> Fmi2Status {
        // SAFETY: a live component of this instance's FMU.
        status(unsafe { (self.me().fmi2EnterContinuousTimeMode)(self.c) })
    }

    /// fmi2CompletedIntegratorStep: the status and (enterEventMode, terminateSimulation).
    pub fn completed_integrator_step(&self) -> (Fmi2Status, (Fmi2Boolean, Fmi2Boolean)) {
        let (mut enter, mut terminate) = (7, 7);
        // SAFETY: a live component; the out-arguments are locals.
        let s = unsafe { (self.me().fmi2CompletedIntegratorStep)(self.c, FMI2_TRUE, &mut enter, &mut terminate) };
        (status(s), (enter, terminate))
    }

    pub fn set_time(&self, t: f64) -> Fmi2Status {
        // SAFETY: a live component of this instance's FMU.
        status(unsafe { (self.me().fmi2SetTime)(self.c, t) })
    }

    pub fn set_continuous_states(&self, x: &[f64]) -> Fmi2Status {
        // SAFETY: a live component; the slice holds the length passed.
        status(unsafe { (self.me().fmi2SetContinuousStates)(self.c, x.as_ptr(), x.len()) })
    }

    /// One of the state-vector getters (states, derivatives, nominals, event
    /// indicators) into `n` values.
    fn vector(
        &self,
        get: unsafe extern "C" fn(Fmi2Component, *mut f64, usize) -> c_int,
        n: usize,
    ) -> Result<Vec<f64>, Fmi2Status> {
        let mut out = vec![f64::NAN; n];
        // SAFETY: a live component; the buffer holds the length passed.
        match status(unsafe { get(self.c, out.as_mut_ptr(), n) }) {
            Fmi2Status::Ok => Ok(out),
            s => Err(s),
        }
    }

    pub fn continuous_states(&self, n: usize) -> Result<Vec<f64>, Fmi2Status> {
        self.vector(self.me().fmi2GetContinuousStates, n)
    }

    pub fn derivatives(&self, n: usize) -> Result<Vec<f64>, Fmi2Status> {
        self.vector(self.me().fmi2GetDerivatives, n)
    }

    pub fn nominals(&self, n: usize) -> Result<Vec<f64>, Fmi2Status> {
        self.vector(self.me().fmi2GetNominalsOfContinuousStates, n)
    }

    pub fn event_indicators(&self, n: usize) -> Result<Vec<f64>, Fmi2Status> {
        self.vector(self.me().fmi2GetEventIndicators, n)
    }

    /// Steps `steps` communication steps of size `h` from step `first` (t = i·h),
    /// calling `drive(i, self)` before step i and recording `outputs` after it.
    pub fn trajectory(
        &self,
        first: usize,
        h: f64,
        steps: usize,
        outputs: &[u32],
        drive: &dyn Fn(usize, &Instance),
    ) -> Vec<Vec<f64>> {
        let mut rows = Vec::with_capacity(steps);
        for i in first..first + steps {
            drive(i, self);
            let status = self.do_step(i as f64 * h, h);
            assert_eq!(status, Fmi2Status::Ok, "step {i}: {:?}", self.callbacks.messages());
            rows.push(self.get_real(outputs).unwrap());
        }
        rows
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: a live component of this instance's FMU; the pointers are to locals or to slices of the length passed.
        unsafe { (self.fmu.functions().fmi2FreeInstance)(self.c) };
    }
}

/// Resident memory of this process, bytes (from /proc/self/statm).
pub fn resident_bytes() -> usize {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: usize = statm.split_whitespace().nth(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    // SAFETY: sysconf has no preconditions.
    pages * unsafe { libc::sysconf(libc::_SC_PAGESIZE) } as usize
}

/// Checks of a model's shipped modelDescription.xml against its variable table.
pub mod description {
    use fmi_export::fmi2::xml::{guid, model_description};
    use fmi_export::variables::{Causality, Kind};
    use fmi_export::Model;

    /// The shipped copy is exactly what the code generates, with a content GUID.
    pub fn assert_shipped_matches<M: Model>(shipped: &str) {
        assert!(
            model_description::<M>() == shipped,
            "modelDescription/{}.xml is stale: run `cargo xtask xml` and commit it",
            M::INFO.model_identifier
        );
        assert!(shipped.contains(&format!("guid=\"{}\"", guid::<M>())));
    }

    /// The shipped FMI 3.0 copy is what the code generates, with the FMI 2.0 GUID as its token.
    pub fn assert_shipped_matches_fmi3<M: Model>(shipped: &str) {
        assert!(
            fmi_export::fmi3::xml::model_description::<M>() == shipped,
            "modelDescription/fmi3/{}.xml is stale: run `cargo xtask xml` and commit it",
            M::INFO.model_identifier
        );
        assert!(shipped.contains(&format!("instantiationToken=\"{}\"", guid::<M>())));
    }

    /// Every public name is present with its causality.
    pub fn assert_interface<M: Model>(shipped: &str, names: &[&str], causality: Causality) {
        for name in names {
            let v = M::variables().iter().find(|v| v.name == *name).unwrap_or_else(|| panic!("{name} missing"));
            assert_eq!(v.causality, causality, "{name}");
            assert!(shipped.contains(&format!("name=\"{name}\"")), "{name} not in the shipped XML");
        }
    }

    /// Names are unique and every unit used is declared.
    pub fn assert_well_formed<M: Model>() {
        let vars = M::variables();
        for (i, v) in vars.iter().enumerate() {
            assert!(vars[..i].iter().all(|w| w.name != v.name), "duplicate {}", v.name);
            if let Kind::Real { unit: Some(u), .. } = v.kind {
                assert!(M::INFO.units.iter().any(|d| d.name == u), "{}: unit {u} undeclared", v.name);
            }
        }
    }

    /// The ModelStructure output lines that declare a direct dependency on inputs.
    pub fn feedthrough_lines<M: Model>(shipped: &str) -> Vec<&str> {
        let inputs: Vec<String> = M::variables()
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Input)
            .map(|(i, _)| (i + 1).to_string())
            .collect();
        let outputs = shipped.split("<Outputs>").nth(1).and_then(|rest| rest.split("</Outputs>").next()).unwrap_or("");
        outputs
            .lines()
            .filter(|l| {
                let dependencies = l.split("dependencies=\"").nth(1).and_then(|rest| rest.split('"').next());
                dependencies.is_some_and(|list| list.split_whitespace().any(|i| inputs.iter().any(|input| input == i)))
            })
            .map(str::trim)
            .collect()
    }
}

/// Packs one of our FMUs from the cdylib cargo built for this test run into `dir`, as FMI 2.0.
pub fn pack_built<M: fmi_export::Model>(crate_name: &str, dir: &std::path::Path) -> PathBuf {
    let model_description = fmi_export::fmi2::xml::model_description::<M>();
    pack::<M>(
        crate_name,
        &dir.join(format!("{}.fmu", M::INFO.model_identifier)),
        &model_description,
        fmu_pack::FMI2_LINUX,
    )
}

/// The same library packed as FMI 3.0, into `dir`/fmi3/.
pub fn pack_built_fmi3<M: fmi_export::Model>(crate_name: &str, dir: &std::path::Path) -> PathBuf {
    let folder = dir.join("fmi3");
    std::fs::create_dir_all(&folder).expect("a folder for the FMI 3.0 archive");
    let model_description = fmi_export::fmi3::xml::model_description::<M>();
    let path = folder.join(format!("{}.fmu", M::INFO.model_identifier));
    pack::<M>(crate_name, &path, &model_description, fmu_pack::FMI3_LINUX)
}

fn pack<M: fmi_export::Model>(
    crate_name: &str,
    path: &std::path::Path,
    model_description: &str,
    platform: &str,
) -> PathBuf {
    let binary = std::fs::read(built_library(crate_name)).expect("built library");
    let contents = fmu_pack::Contents {
        model_identifier: M::INFO.model_identifier,
        model_description,
        binary: &binary,
        platform,
        documentation: "<p>test build</p>",
    };
    fmu_pack::write_fmu(path, &contents).expect("packs");
    path.to_path_buf()
}

/// The paper's disturbances d1..d3 (Section 4).
pub fn disturbance(i: usize, t: f64) -> f64 {
    use std::f64::consts::PI;
    [
        0.24 * (0.3 * (PI * t).sin()) + (5.0 * PI * t).cos(),
        0.32 * (0.5 * (PI * t).sin()) + (2.0 * PI * t).cos(),
        0.28 * (0.3 * (PI * t).sin()) + (4.0 * PI * t).cos(),
    ][i]
}

/// The plant's test input (fmu/rigid-flex-manipulator/tests/data/torque_table.csv):
/// commanded torques tau1..tau3 in rows of `TORQUE_TABLE_STEP`, each held until the next.
pub fn torque_table() -> Vec<[f64; 3]> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../rigid-flex-manipulator/tests/data/torque_table.csv");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .filter(|line| !line.starts_with('#') && !line.starts_with("time"))
        .map(|line| {
            let fields: Vec<f64> = line.split(',').map(|v| v.parse().expect("a number")).collect();
            [fields[1], fields[2], fields[3]]
        })
        .collect()
}

/// The spacing of the torque table's rows, s.
pub const TORQUE_TABLE_STEP: f64 = 1e-3;

/// The test input at communication point `i` of steps `h`: the torque table's row then
/// in force and the paper's disturbances at that time, as a master holds them over the
/// step.
pub fn test_input(table: &[[f64; 3]], i: usize, h: f64) -> ([f64; 3], [f64; 3]) {
    let t = i as f64 * h;
    let row = ((t / TORQUE_TABLE_STEP) * (1.0 + 1e-12)).floor() as usize;
    (table[row.min(table.len() - 1)], [0, 1, 2].map(|k| disturbance(k, t)))
}

/// What a plain loop records: "plant.<name>" and "ctrl.<name>" outputs (Real), in this
/// order after the time, at the start and at every `decimation`-th communication point
/// and the last.
pub struct Recording<'a> {
    pub variables: &'a [&'a str],
    pub decimation: usize,
}

/// The paper's closed loop as cosim runs it (examples/lib/manipulator.lua), as a plain
/// loop of FMI calls through the importer: per trial, the recorded columns, time first.
pub fn paper_loop(
    plant_fmu: &Path,
    ctrl_fmu: &Path,
    trials: usize,
    stop: f64,
    step: f64,
    memory: &Path,
    recording: &Recording,
) -> Vec<Vec<Vec<f64>>> {
    let plant_fmu = fmi_import::Fmu::open(plant_fmu).unwrap();
    let ctrl_fmu = fmi_import::Fmu::open(ctrl_fmu).unwrap();
    let vr = |md: &fmi_import::description::ModelDescription, n: &str| md.variable(n).unwrap().value_reference;
    let (pm, cm) = (&plant_fmu.description, &ctrl_fmu.description);
    let mut plant = ImportedInstance::of_fmu(&plant_fmu, "plant", false, false).unwrap();
    let mut ctrl = ImportedInstance::of_fmu(&ctrl_fmu, "ctrl", false, false).unwrap();
    let measured: Vec<u32> =
        ["theta1", "theta2", "theta3", "dtheta1", "dtheta2", "dtheta3"].iter().map(|n| vr(pm, n)).collect();
    let ctrl_in: Vec<u32> =
        ["theta1", "theta2", "theta3", "dtheta1", "dtheta2", "dtheta3"].iter().map(|n| vr(cm, n)).collect();
    let tau_out: Vec<u32> = ["tau1", "tau2", "tau3"].iter().map(|n| vr(cm, n)).collect();
    // τ1..3 and d1..3 in one call, as cosim sets a unit's inputs.
    let plant_in: Vec<u32> = ["tau1", "tau2", "tau3", "d1", "d2", "d3"].iter().map(|n| vr(pm, n)).collect();
    // Recorded variables per unit, with the column each lands in.
    let (mut rec_plant, mut rec_ctrl) = ((Vec::new(), Vec::new()), (Vec::new(), Vec::new()));
    for (column, name) in recording.variables.iter().enumerate() {
        match name.split_once('.') {
            Some(("plant", n)) => (rec_plant.0.push(vr(pm, n)), rec_plant.1.push(column + 1)),
            Some(("ctrl", n)) => (rec_ctrl.0.push(vr(cm, n)), rec_ctrl.1.push(column + 1)),
            _ => panic!("recorded variables are plant.<name> or ctrl.<name>, not {name}"),
        };
    }
    let steps = (stop / step).round() as usize;
    let mut results = Vec::new();
    for k in 0..trials {
        if k > 0 {
            plant.reset().unwrap();
            ctrl.reset().unwrap();
        }
        plant.set_boolean(&[vr(pm, "saturation")], &[false]).unwrap();
        ctrl.set_boolean(&[vr(cm, "learning")], &[true]).unwrap();
        ctrl.set_string(&[vr(cm, "memory_file")], &[memory.to_str().unwrap()]).unwrap();
        for inst in [&mut plant, &mut ctrl] {
            inst.setup_experiment(None, 0.0, Some(stop)).unwrap();
            inst.enter_initialization_mode().unwrap();
        }
        let (mut y, mut u) = ([0.0; 6], [0.0; 6]);
        let mut exchange = |t: f64, plant: &mut ImportedInstance, ctrl: &mut ImportedInstance| {
            plant.get_real(&measured, &mut y).unwrap();
            ctrl.set_real(&ctrl_in, &y).unwrap();
            ctrl.get_real(&tau_out, &mut u[..3]).unwrap();
            u[3..].copy_from_slice(&[disturbance(0, t), disturbance(1, t), disturbance(2, t)]);
            plant.set_real(&plant_in, &u).unwrap();
        };
        exchange(0.0, &mut plant, &mut ctrl);
        ctrl.exit_initialization_mode().unwrap();
        plant.exit_initialization_mode().unwrap();
        let rows = steps / recording.decimation.max(1) + 2;
        let mut columns = vec![Vec::with_capacity(rows); recording.variables.len() + 1];
        let mut buffer = vec![0.0; recording.variables.len()];
        for i in 0..=steps {
            let t = if i == steps { stop } else { i as f64 * step };
            if i > 0 {
                let t0 = (i - 1) as f64 * step;
                let h = if i == steps { stop - t0 } else { step };
                ctrl.do_step(t0, h).unwrap();
                plant.do_step(t0, h).unwrap();
            }
            exchange(t, &mut plant, &mut ctrl);
            if i % recording.decimation.max(1) != 0 && i != steps {
                continue;
            }
            columns[0].push(t);
            for (inst, (vrs, at)) in [(&mut plant, &rec_plant), (&mut ctrl, &rec_ctrl)] {
                let values = &mut buffer[..vrs.len()];
                inst.get_real(vrs, values).unwrap();
                for (&column, &x) in at.iter().zip(values.iter()) {
                    columns[column].push(x);
                }
            }
        }
        ctrl.terminate().unwrap();
        plant.terminate().unwrap();
        results.push(columns);
    }
    results
}
