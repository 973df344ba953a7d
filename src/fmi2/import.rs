//! A small safe FMI 2.0 co-simulation importer for this FMU's shared library
//! (feature `importer`), used by `cargo xtask run` and the FMU packager: it loads
//! `binaries/linux64/flutter_harvester.so` from an unpacked FMU with libloading and
//! calls the exported C functions, so a run goes through the real FMI interface.
//!
//! The logger it passes is declared non-variadic and reads the first variadic
//! argument as a string: this FMU always logs with the format `"%s"` and one string
//! argument (see [`super::instance::log_to`]), and on the x86-64 System V and
//! AArch64 Linux ABIs the first variadic pointer argument is passed exactly like a
//! sixth fixed one. It is therefore only for this FMU, not a general importer.

use std::cell::RefCell;
use std::ffi::{CStr, CString, c_char, c_void};
use std::path::Path;

use libloading::Library;

use super::types::*;

/// One log line from the FMU: status, category, message.
pub type LogLine = (fmi2Status, String, String);

struct Api {
    instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    free_instance: unsafe extern "C" fn(fmi2Component),
    setup_experiment: unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Real,
        fmi2Boolean,
        fmi2Real,
    ) -> fmi2Status,
    enter_init: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    exit_init: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    terminate: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    get_real:
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status,
    set_real:
        unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status,
    set_string: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2String,
    ) -> fmi2Status,
    do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
}

/// The loaded shared library of the FMU.
pub struct Fmu {
    api: Api,
    _lib: Library,
}

macro_rules! sym {
    ($lib:expr, $name:literal) => {
        // SAFETY: the symbol is an fmi2 function with the signature of the field it
        // is stored in (the FMI 2.0 header's).
        *unsafe { $lib.get($name) }.map_err(|e| format!("symbol {}: {e}", String::from_utf8_lossy($name)))?
    };
}

impl Fmu {
    /// Loads the shared library at `path`.
    pub fn load(path: &Path) -> Result<Self, String> {
        // SAFETY: loading runs the library's initialisers; this FMU's have no side
        // effects beyond the Rust runtime's.
        let lib =
            unsafe { Library::new(path) }.map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        let api = Api {
            instantiate: sym!(lib, b"fmi2Instantiate"),
            free_instance: sym!(lib, b"fmi2FreeInstance"),
            setup_experiment: sym!(lib, b"fmi2SetupExperiment"),
            enter_init: sym!(lib, b"fmi2EnterInitializationMode"),
            exit_init: sym!(lib, b"fmi2ExitInitializationMode"),
            terminate: sym!(lib, b"fmi2Terminate"),
            get_real: sym!(lib, b"fmi2GetReal"),
            set_real: sym!(lib, b"fmi2SetReal"),
            set_string: sym!(lib, b"fmi2SetString"),
            do_step: sym!(lib, b"fmi2DoStep"),
        };
        Ok(Self { api, _lib: lib })
    }

    /// A co-simulation instance.
    pub fn instantiate(&self, name: &str, guid: &str, logging_on: bool) -> Result<Slave<'_>, String> {
        let sink = Box::new(Sink { lines: RefCell::new(Vec::new()) });
        // SAFETY: a non-variadic function whose first six arguments have the
        // logger's types; see the module docs on why this is sound for this FMU.
        let logger: fmi2CallbackLogger = Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(
                    fmi2ComponentEnvironment,
                    fmi2String,
                    fmi2Status,
                    fmi2String,
                    fmi2String,
                    *const c_char,
                ),
                unsafe extern "C" fn(
                    fmi2ComponentEnvironment,
                    fmi2String,
                    fmi2Status,
                    fmi2String,
                    fmi2String,
                    ...
                ),
            >(logger)
        });
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*sink as *const Sink as *mut c_void,
        });
        let name_c = CString::new(name).map_err(|e| e.to_string())?;
        let guid_c = CString::new(guid).map_err(|e| e.to_string())?;
        // SAFETY: valid strings and callbacks that outlive the instance (owned by it).
        let c = unsafe {
            (self.api.instantiate)(
                name_c.as_ptr(),
                FMI2_CO_SIMULATION,
                guid_c.as_ptr(),
                std::ptr::null(),
                &*callbacks,
                FMI2_FALSE,
                if logging_on { FMI2_TRUE } else { FMI2_FALSE },
            )
        };
        if c.is_null() {
            let log: Vec<String> = sink.lines.borrow().iter().map(|l| l.2.clone()).collect();
            return Err(format!("fmi2Instantiate failed: {}", log.join("; ")));
        }
        Ok(Slave { fmu: self, c, _callbacks: callbacks, sink })
    }
}

struct Sink {
    lines: RefCell<Vec<LogLine>>,
}

unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    _instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    _format: fmi2String,
    message: *const c_char,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: the FMU passes NUL-terminated strings.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    // SAFETY: `env` is the `Sink` owned by the slave that this instance belongs to.
    if let Some(sink) = unsafe { (env as *const Sink).as_ref() } {
        sink.lines.borrow_mut().push((status, text(category), text(message)));
    }
}

/// A co-simulation instance; freed on drop.
pub struct Slave<'a> {
    fmu: &'a Fmu,
    c: fmi2Component,
    _callbacks: Box<fmi2CallbackFunctions>,
    sink: Box<Sink>,
}

impl Slave<'_> {
    fn check(&self, what: &str, status: fmi2Status) -> Result<fmi2Status, String> {
        if status <= FMI2_WARNING {
            return Ok(status);
        }
        let log: Vec<String> =
            self.sink.lines.borrow().iter().map(|l| format!("[{}] {}", l.1, l.2)).collect();
        Err(format!("{what} returned status {status}: {}", log.join("; ")))
    }

    /// The log lines so far (drained).
    pub fn take_log(&self) -> Vec<LogLine> {
        std::mem::take(&mut *self.sink.lines.borrow_mut())
    }

    /// fmi2SetupExperiment without tolerance.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), String> {
        // SAFETY: live instance.
        let s = unsafe {
            (self.fmu.api.setup_experiment)(
                self.c,
                FMI2_FALSE,
                0.0,
                start,
                if stop.is_some() { FMI2_TRUE } else { FMI2_FALSE },
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s).map(drop)
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Result<(), String> {
        // SAFETY: live instance.
        let s = unsafe { (self.fmu.api.enter_init)(self.c) };
        self.check("fmi2EnterInitializationMode", s).map(drop)
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> Result<(), String> {
        // SAFETY: live instance.
        let s = unsafe { (self.fmu.api.exit_init)(self.c) };
        self.check("fmi2ExitInitializationMode", s).map(drop)
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Result<(), String> {
        // SAFETY: live instance.
        let s = unsafe { (self.fmu.api.terminate)(self.c) };
        self.check("fmi2Terminate", s).map(drop)
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[fmi2ValueReference], values: &mut [f64]) -> Result<(), String> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: live instance; both arrays have `vrs.len()` elements.
        let s = unsafe { (self.fmu.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.check("fmi2GetReal", s).map(drop)
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[fmi2ValueReference], values: &[f64]) -> Result<(), String> {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: live instance; both arrays have `vrs.len()` elements.
        let s = unsafe { (self.fmu.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check("fmi2SetReal", s).map(drop)
    }

    /// fmi2SetString for one variable.
    pub fn set_string(&mut self, vr: fmi2ValueReference, value: &str) -> Result<(), String> {
        let v = CString::new(value).map_err(|e| e.to_string())?;
        let p = v.as_ptr();
        // SAFETY: live instance; one value reference, one string.
        let s = unsafe { (self.fmu.api.set_string)(self.c, &vr, 1, &p) };
        self.check("fmi2SetString", s).map(drop)
    }

    /// fmi2DoStep; `Ok(FMI2_DISCARD)` when the physics cannot go on.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<fmi2Status, String> {
        // SAFETY: live instance.
        let s = unsafe { (self.fmu.api.do_step)(self.c, t, h, FMI2_TRUE) };
        if s == FMI2_DISCARD { Ok(s) } else { self.check("fmi2DoStep", s) }
    }
}

impl Drop for Slave<'_> {
    fn drop(&mut self) {
        // SAFETY: live instance, freed once.
        unsafe { (self.fmu.api.free_instance)(self.c) };
    }
}
