//! The FMI 3.0 co-simulation calls of a fixed-step run ([`crate::run`]): loads an
//! FMU's shared library with libloading and wraps the functions that run needs
//! (FMI 3.0 §4.2.1 and §4.3, the co-simulation state machine from Instantiated through
//! Initialization Mode and Step Mode to Terminated) in checked methods; used by
//! `cargo xtask test` to run the FMI 3.0 FMU's x86_64-windows library under Wine.
//!
//! The FMI 3.0 logger is not variadic (FMI 3.0 §2.3.1, `fmi3LogMessageCallback`): the
//! instance calls the sink of [`crate::logger::LogSink`] directly.

use std::ffi::{CStr, CString, c_char};
use std::path::Path;

use libloading::Library;

use fmi3_slave::types::*;

use crate::logger::LogSink;

type Vr = fmi3ValueReference;

fn_table! {
    Api3,
    get_version: b"fmi3GetVersion" fn() -> *const c_char;
    instantiate: b"fmi3InstantiateCoSimulation" fn(
        fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean, fmi3Boolean, fmi3Boolean,
        *const Vr, usize, fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3IntermediateUpdateCallback
    ) -> fmi3Instance;
    free_instance: b"fmi3FreeInstance" fn(fmi3Instance);
    enter_init: b"fmi3EnterInitializationMode" fn(fmi3Instance, fmi3Boolean, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Float64) -> fmi3Status;
    exit_init: b"fmi3ExitInitializationMode" fn(fmi3Instance) -> fmi3Status;
    terminate: b"fmi3Terminate" fn(fmi3Instance) -> fmi3Status;
    get_float64: b"fmi3GetFloat64" fn(fmi3Instance, *const Vr, usize, *mut fmi3Float64, usize) -> fmi3Status;
    set_float64: b"fmi3SetFloat64" fn(fmi3Instance, *const Vr, usize, *const fmi3Float64, usize) -> fmi3Status;
    do_step: b"fmi3DoStep" fn(fmi3Instance, fmi3Float64, fmi3Float64, fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Boolean, *mut fmi3Float64) -> fmi3Status;
}

/// The loaded FMI 3.0 shared library of an FMU.
pub struct Fmu3 {
    api: Api3,
    _lib: Library,
}

impl Fmu3 {
    /// Loads the shared library at `path`; fails unless fmi3GetVersion says 3.x.
    pub fn load(path: &Path) -> Result<Self, String> {
        // SAFETY: loading runs the library's initialisers; this project's FMUs have no
        // side effects beyond the Rust runtime's.
        let lib =
            unsafe { Library::new(path) }.map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        let api = Api3::load(&lib)?;
        // SAFETY: fmi3GetVersion returns a static NUL-terminated string.
        let version = unsafe { CStr::from_ptr((api.get_version)()) }.to_string_lossy().into_owned();
        if !version.starts_with("3.") {
            return Err(format!("{}: fmi3GetVersion is {version}, not 3.x", path.display()));
        }
        Ok(Self { api, _lib: lib })
    }

    /// fmi3InstantiateCoSimulation (not visible, no logging, no event mode, no early
    /// return, no resources): `Err` with the log when it returns null.
    pub fn instantiate(&self, name: &str, token: &str) -> Result<Instance3<'_>, String> {
        let name = CString::new(name).map_err(|e| e.to_string())?;
        let token = CString::new(token).map_err(|e| e.to_string())?;
        let sink = LogSink::new();
        let (env, logger) = sink.fmi3_logger();
        // SAFETY: valid strings; no required intermediate variables; the sink outlives
        // the instance (the instance owns it and is freed first).
        let c = unsafe {
            (self.api.instantiate)(
                name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                env,
                Some(logger),
                None,
            )
        };
        if c.is_null() {
            let log: Vec<String> = sink.lines().into_iter().map(|l| l.2).collect();
            return Err(format!("fmi3InstantiateCoSimulation failed: {}", log.join("; ")));
        }
        Ok(Instance3 { fmu: self, c, sink })
    }
}

/// An FMI 3.0 co-simulation instance; freed on drop.
pub struct Instance3<'a> {
    fmu: &'a Fmu3,
    c: fmi3Instance,
    sink: Box<LogSink>,
}

impl Instance3<'_> {
    /// `Err` with the log for a status above fmi3Warning.
    fn check(&self, what: &str, status: fmi3Status) -> Result<(), String> {
        if status <= FMI3_WARNING {
            return Ok(());
        }
        let log: Vec<String> = self.sink.lines().iter().map(|l| format!("[{}] {}", l.1, l.2)).collect();
        Err(format!("{what} returned status {status}: {}", log.join("; ")))
    }

    /// fmi3EnterInitializationMode without tolerance, with a stop time.
    pub fn enter_initialization_mode(&mut self, start: f64, stop: f64) -> Result<(), String> {
        // SAFETY: live instance.
        let s = unsafe { (self.fmu.api.enter_init)(self.c, false, 0.0, start, true, stop) };
        self.check("fmi3EnterInitializationMode", s)
    }

    /// fmi3ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> Result<(), String> {
        // SAFETY: live instance.
        let s = unsafe { (self.fmu.api.exit_init)(self.c) };
        self.check("fmi3ExitInitializationMode", s)
    }

    /// fmi3Terminate.
    pub fn terminate(&mut self) -> Result<(), String> {
        // SAFETY: live instance.
        let s = unsafe { (self.fmu.api.terminate)(self.c) };
        self.check("fmi3Terminate", s)
    }

    /// fmi3GetFloat64 of scalar variables (`nValues` = the number of value references).
    pub fn get_float64(&mut self, vrs: &[Vr], values: &mut [f64]) -> Result<(), String> {
        assert_eq!(vrs.len(), values.len(), "importer: one value per scalar value reference");
        // SAFETY: live instance; both arrays hold `vrs.len()` elements.
        let s = unsafe {
            (self.fmu.api.get_float64)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), values.len())
        };
        self.check("fmi3GetFloat64", s)
    }

    /// fmi3SetFloat64 of scalar variables.
    pub fn set_float64(&mut self, vrs: &[Vr], values: &[f64]) -> Result<(), String> {
        assert_eq!(vrs.len(), values.len(), "importer: one value per scalar value reference");
        // SAFETY: live instance; both arrays hold `vrs.len()` elements.
        let s = unsafe {
            (self.fmu.api.set_float64)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len())
        };
        self.check("fmi3SetFloat64", s)
    }

    /// fmi3DoStep from `t` over `h`; `Err` unless the whole step was done (status
    /// fmi3OK, no terminateSimulation, no early return, FMI 3.0 §4.2.1), as the FMI 2.0
    /// run of [`crate::run`] accepts fmi2OK only.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, f64::NAN);
        // SAFETY: live instance; valid out pointers.
        let s = unsafe {
            (self.fmu.api.do_step)(self.c, t, h, true, &mut event, &mut terminate, &mut early, &mut last)
        };
        self.check("fmi3DoStep", s)?;
        if s != FMI3_OK || terminate || early {
            return Err(format!(
                "fmi3DoStep at t = {t} s: status {s}, terminateSimulation {terminate}, earlyReturn {early}, \
                 lastSuccessfulTime {last}"
            ));
        }
        Ok(())
    }
}

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        // SAFETY: live instance, freed once.
        unsafe { (self.fmu.api.free_instance)(self.c) };
    }
}
