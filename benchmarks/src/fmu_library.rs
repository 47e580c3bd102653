//! The packaged FMU as an importer sees it: `binaries/linux64/*.so` taken out
//! of the .fmu and loaded with dlopen, its fmi2 functions looked up by name,
//! and its modelDescription.xml. Nothing of the crate's own code is called.

use crate::configurations::StartValues;
use crate::error::Error;
use crate::model_description_xml::ModelDescription;
use crate::results::target_dir;
use libloading::Library;
use std::ffi::{c_int, CString};
use std::io::Read;
use std::path::{Path, PathBuf};
use MRBDHalfCar::fmi2::types::*;

type Instantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
type SetupExperiment =
    unsafe extern "C" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status;
type Lifecycle = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
type SetReal = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status;
type SetInteger =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> fmi2Status;
type GetReal = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status;
type DoStep = unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
type FreeInstance = unsafe extern "C" fn(fmi2Component);
type NewDiscreteStates = unsafe extern "C" fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status;
type SetTime = unsafe extern "C" fn(fmi2Component, fmi2Real) -> fmi2Status;
type States = unsafe extern "C" fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
type SetStates = unsafe extern "C" fn(fmi2Component, *const fmi2Real, usize) -> fmi2Status;

#[derive(Clone, Copy)]
struct ModelExchangeFunctions {
    new_discrete_states: NewDiscreteStates,
    enter_continuous_time_mode: Lifecycle,
    set_time: SetTime,
    set_continuous_states: SetStates,
    get_continuous_states: States,
    get_derivatives: States,
}

/// `$MRBD_FMU`, or `target/fmu/MRBDHalfCar.fmu`.
pub fn default_fmu_path() -> PathBuf {
    std::env::var_os("MRBD_FMU")
        .map(PathBuf::from)
        .unwrap_or_else(|| target_dir().join("fmu").join("MRBDHalfCar.fmu"))
}

pub struct Fmu {
    pub path: PathBuf,
    pub description: ModelDescription,
    /// Real outputs, all read after every step.
    pub outputs: Vec<u32>,
    instantiate: Instantiate,
    setup_experiment: SetupExperiment,
    enter_initialization: Lifecycle,
    exit_initialization: Lifecycle,
    terminate: Lifecycle,
    free_instance: FreeInstance,
    set_real: SetReal,
    set_integer: SetInteger,
    get_real: GetReal,
    do_step: DoStep,
    /// Model Exchange (None for an FMU built before it).
    model_exchange: Option<ModelExchangeFunctions>,
    /// Keeps the functions above mapped; dropped last.
    library: Library,
}

fn entry(archive: &mut zip::ZipArchive<std::fs::File>, name: &str) -> Result<Vec<u8>, Error> {
    let mut file = archive.by_name(name).map_err(|e| Error::at(name, e))?;
    let mut bytes = Vec::new();
    file.read_to_end(&mut bytes).map_err(|e| Error::at(name, e))?;
    Ok(bytes)
}

/// A function of the library by its C name.
pub(crate) fn symbol<T: Copy>(library: &Library, name: &str) -> Result<T, Error> {
    // SAFETY: each caller names an fmi2 function with the type of fmi2FunctionTypes.h.
    unsafe {
        library
            .get::<T>(name.as_bytes())
            .map(|s| *s)
            .map_err(|e| Error::at(name, e))
    }
}

impl Fmu {
    /// Opens the .fmu at `path`: reads its model description and loads its linux64 binary.
    pub fn open(path: &Path) -> Result<Self, Error> {
        let file = std::fs::File::open(path).map_err(|e| Error::NoFmu {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let mut archive = zip::ZipArchive::new(file).map_err(|e| Error::at(path.display(), e))?;
        let xml = String::from_utf8(entry(&mut archive, "modelDescription.xml")?)
            .map_err(|e| Error::NotUtf8(e.to_string()))?;
        let description = ModelDescription::parse(&xml)?;
        // The model identifier is the archive's name (MRBDHalfCar.fmu, MRBDFullCar.fmu).
        let identifier = path.file_stem().and_then(|s| s.to_str()).unwrap_or("MRBDHalfCar");
        // $MRBD_SO replaces the packaged binary (an unstripped build, for profiles).
        let so = match std::env::var_os("MRBD_SO") {
            Some(p) => std::fs::read(&p).map_err(|e| Error::at(PathBuf::from(&p).display(), e))?,
            None => entry(&mut archive, &format!("binaries/linux64/{identifier}.so"))?,
        };
        // dlopen needs a file; one per process, removed once mapped.
        let dir = target_dir().join("bench");
        std::fs::create_dir_all(&dir).map_err(|e| Error::at(dir.display(), e))?;
        let so_path = dir.join(format!("{identifier}-{}.so", std::process::id()));
        std::fs::write(&so_path, so).map_err(|e| Error::at(so_path.display(), e))?;
        // SAFETY: the FMU's binary; its initialisers are those of a Rust cdylib.
        let library = unsafe { Library::new(&so_path) }.map_err(|e| Error::at(so_path.display(), e));
        std::fs::remove_file(&so_path).ok();
        let library = library?;
        Ok(Self {
            path: path.to_path_buf(),
            outputs: description.real_outputs(),
            description,
            instantiate: symbol(&library, "fmi2Instantiate")?,
            setup_experiment: symbol(&library, "fmi2SetupExperiment")?,
            enter_initialization: symbol(&library, "fmi2EnterInitializationMode")?,
            exit_initialization: symbol(&library, "fmi2ExitInitializationMode")?,
            terminate: symbol(&library, "fmi2Terminate")?,
            free_instance: symbol(&library, "fmi2FreeInstance")?,
            set_real: symbol(&library, "fmi2SetReal")?,
            set_integer: symbol(&library, "fmi2SetInteger")?,
            get_real: symbol(&library, "fmi2GetReal")?,
            do_step: symbol(&library, "fmi2DoStep")?,
            model_exchange: Self::model_exchange_functions(&library).ok(),
            library,
        })
    }

    fn model_exchange_functions(library: &Library) -> Result<ModelExchangeFunctions, Error> {
        Ok(ModelExchangeFunctions {
            new_discrete_states: symbol(library, "fmi2NewDiscreteStates")?,
            enter_continuous_time_mode: symbol(library, "fmi2EnterContinuousTimeMode")?,
            set_time: symbol(library, "fmi2SetTime")?,
            set_continuous_states: symbol(library, "fmi2SetContinuousStates")?,
            get_continuous_states: symbol(library, "fmi2GetContinuousStates")?,
            get_derivatives: symbol(library, "fmi2GetDerivatives")?,
        })
    }

    /// The loaded binary, for the FMI 3.0 functions it also exports (fmu3_library.rs).
    pub(crate) fn library(&self) -> &Library {
        &self.library
    }

    /// Whether the binary exports the Model Exchange functions.
    pub fn has_model_exchange(&self) -> bool {
        self.model_exchange.is_some()
    }

    /// The value references of the named Real variables.
    pub fn references(&self, names: &[&str]) -> Result<Vec<u32>, Error> {
        names
            .iter()
            .map(|n| {
                self.description
                    .find(n)
                    .map(|v| v.vr)
                    .ok_or_else(|| Error::UnknownName(n.to_string()))
            })
            .collect()
    }

    /// fmi2Instantiate then fmi2FreeInstance, as Co-Simulation (the cost of a bare instance).
    pub fn instantiate_and_free(&self, guid: &CString) {
        let callbacks = no_logger();
        // SAFETY: arguments as fmi2Functions.h prescribes; every pointer lives across its call.
        unsafe {
            let c = (self.instantiate)(
                c"bench".as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            );
            assert!(!c.is_null(), "fmi2Instantiate failed");
            (self.free_instance)(c);
        }
    }

    /// The GUID as the C string fmi2Instantiate takes.
    pub fn guid(&self) -> CString {
        CString::new(self.description.guid.as_str()).expect("GUID with a NUL")
    }

    /// An instance initialised with `starts` for a run of `stop_time` seconds
    /// from 0, without a logger (errors then go to stderr).
    pub fn start(&self, starts: &StartValues, stop_time: f64) -> Instance<'_> {
        self.start_as(fmi2CoSimulation, starts, stop_time)
    }

    /// The same for Model Exchange, in continuous-time mode at t = 0.
    pub fn start_model_exchange(&self, starts: &StartValues, stop_time: f64) -> Instance<'_> {
        let instance = self.start_as(fmi2ModelExchange, starts, stop_time);
        let me = self.model_exchange.expect("the binary has no Model Exchange functions");
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: 0,
            terminateSimulation: 0,
            nominalsOfContinuousStatesChanged: 0,
            valuesOfContinuousStatesChanged: 0,
            nextEventTimeDefined: 0,
            nextEventTime: 0.0,
        };
        // SAFETY: a live instance in event mode.
        unsafe {
            assert_eq!((me.new_discrete_states)(instance.c, &mut info), fmi2Status::OK);
            assert_eq!((me.enter_continuous_time_mode)(instance.c), fmi2Status::OK);
        }
        instance
    }

    fn start_as(&self, kind: fmi2Type, starts: &StartValues, stop_time: f64) -> Instance<'_> {
        let callbacks = no_logger();
        let guid = self.guid();
        // SAFETY: arguments as fmi2Functions.h prescribes; every pointer lives across its call.
        unsafe {
            let c = (self.instantiate)(
                c"bench".as_ptr(),
                kind,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            );
            assert!(!c.is_null(), "fmi2Instantiate failed");
            let ok = |status: fmi2Status, what: &str| assert_eq!(status, fmi2Status::OK, "{what}");
            ok(
                (self.setup_experiment)(c, 0, 0.0, 0.0, 1, stop_time),
                "fmi2SetupExperiment",
            );
            for &(vr, value) in &starts.integers {
                ok((self.set_integer)(c, &vr, 1, &value as *const c_int), "fmi2SetInteger");
            }
            for &(vr, value) in &starts.reals {
                ok((self.set_real)(c, &vr, 1, &value), "fmi2SetReal");
            }
            ok((self.enter_initialization)(c), "fmi2EnterInitializationMode");
            ok((self.exit_initialization)(c), "fmi2ExitInitializationMode");
            Instance { fmu: self, c }
        }
    }
}

fn no_logger() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

/// An initialised instance; terminated and freed on drop.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    c: fmi2Component,
}

impl Instance<'_> {
    /// One communication step from `t`, then every output into `values`.
    #[inline]
    pub fn step(&mut self, t: f64, h: f64, values: &mut [f64]) {
        let outputs = &self.fmu.outputs;
        assert_eq!(values.len(), outputs.len());
        // SAFETY: a live instance and arrays of the announced length.
        unsafe {
            let status = (self.fmu.do_step)(self.c, t, h, 1);
            assert_eq!(status, fmi2Status::OK, "fmi2DoStep at t = {t}");
            let status = (self.fmu.get_real)(self.c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr());
            assert_eq!(status, fmi2Status::OK, "fmi2GetReal at t = {t}");
        }
    }

    /// `n` steps of `h` from t = 0, reading all outputs after each.
    pub fn run(&mut self, n: u32, h: f64, values: &mut [f64]) {
        for k in 0..n {
            self.step(f64::from(k) * h, h, values);
        }
    }

    /// One communication step from `t`, reading nothing.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) {
        // SAFETY: a live instance.
        let status = unsafe { (self.fmu.do_step)(self.c, t, h, 1) };
        assert_eq!(status, fmi2Status::OK, "fmi2DoStep at t = {t}");
    }

    /// fmi2GetReal of `refs` into `values`.
    #[inline]
    pub fn get(&mut self, refs: &[u32], values: &mut [f64]) {
        assert_eq!(refs.len(), values.len());
        // SAFETY: a live instance and arrays of the announced length.
        let status = unsafe { (self.fmu.get_real)(self.c, refs.as_ptr(), refs.len(), values.as_mut_ptr()) };
        assert_eq!(status, fmi2Status::OK, "fmi2GetReal");
    }

    /// By reference: copying the table of function pointers per call was a
    /// cost of this harness, not of the FMU.
    fn me(&self) -> &ModelExchangeFunctions {
        self.fmu
            .model_exchange
            .as_ref()
            .expect("the binary has no Model Exchange functions")
    }

    /// Model Exchange: the continuous states now.
    pub fn states(&mut self, x: &mut [f64]) {
        // SAFETY: a live instance and an array of the announced length.
        assert_eq!(
            unsafe { (self.me().get_continuous_states)(self.c, x.as_mut_ptr(), x.len()) },
            fmi2Status::OK
        );
    }

    /// Model Exchange: fmi2SetTime.
    #[inline]
    pub fn set_time(&mut self, t: f64) {
        // SAFETY: a live instance.
        assert_eq!(unsafe { (self.me().set_time)(self.c, t) }, fmi2Status::OK);
    }

    /// Model Exchange: fmi2SetContinuousStates.
    #[inline]
    pub fn set_states(&mut self, x: &[f64]) {
        // SAFETY: a live instance and an array of the announced length.
        assert_eq!(
            unsafe { (self.me().set_continuous_states)(self.c, x.as_ptr(), x.len()) },
            fmi2Status::OK
        );
    }

    /// Model Exchange: fmi2GetDerivatives.
    #[inline]
    pub fn derivatives(&mut self, dx: &mut [f64]) {
        // SAFETY: a live instance and an array of the announced length.
        assert_eq!(
            unsafe { (self.me().get_derivatives)(self.c, dx.as_mut_ptr(), dx.len()) },
            fmi2Status::OK
        );
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the instance came from fmi2Instantiate and is freed once.
        unsafe {
            (self.fmu.terminate)(self.c);
            (self.fmu.free_instance)(self.c);
        }
    }
}
