//! A small safe FMI 2.0 co-simulation importer for this project's FMU libraries, used by `cargo xtask run`, the FMU packager and the
//! robustness tests: it loads `binaries/linux64/flutter_harvester.so` from an
//! unpacked FMU with libloading and calls the exported C functions, so a run goes
//! through the real FMI interface.
//!
//! Two layers:
//! - checked convenience calls ([`Slave::set_real`], [`Slave::do_step`], …) that turn
//!   a status above fmi2Warning into an `Err` carrying the FMU's log;
//! - raw calls (`*_raw`, the state functions, the status queries) that return the
//!   fmi2Status as it is, and may pass null pointers where the standard lets the FMU
//!   check them (an argument `None`), so that tests can attack the FMU. They are safe:
//!   a `Some` slice always holds at least the stated number of elements (asserted).
//!
//! The logger is the C variadic function of [`crate::logger`], so any format is
//! handled and the call is well defined.
//!
//! What no safe wrapper can offer, and this one does not: calling a function on an
//! instance after fmi2FreeInstance (a dangling pointer: undefined behaviour on the
//! caller's side, which no FMU can detect reliably). A [`Slave`] frees its instance
//! exactly once, on drop. FMU states are different: the FMU keeps a per-instance
//! registry and checks a handle against it without dereferencing it, so a stale,
//! freed or foreign [`FmuState`] is an fmi2Error, never a crash.

use std::ffi::{CStr, CString, c_char};
use std::path::Path;

use libloading::Library;

use fmi2_slave::types::*;

pub use crate::logger::LogLine;
use crate::logger::LogSink;

type Vr = fmi2ValueReference;

fn_table! {
    Api,
    get_types_platform: b"fmi2GetTypesPlatform" fn() -> *const c_char;
    get_version: b"fmi2GetVersion" fn() -> *const c_char;
    set_debug_logging: b"fmi2SetDebugLogging" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status;
    instantiate: b"fmi2Instantiate" fn(fmi2String, fmi2Type, fmi2String, fmi2String, *const fmi2CallbackFunctions, fmi2Boolean, fmi2Boolean) -> fmi2Component;
    free_instance: b"fmi2FreeInstance" fn(fmi2Component);
    setup_experiment: b"fmi2SetupExperiment" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status;
    enter_init: b"fmi2EnterInitializationMode" fn(fmi2Component) -> fmi2Status;
    exit_init: b"fmi2ExitInitializationMode" fn(fmi2Component) -> fmi2Status;
    terminate: b"fmi2Terminate" fn(fmi2Component) -> fmi2Status;
    reset: b"fmi2Reset" fn(fmi2Component) -> fmi2Status;
    get_real: b"fmi2GetReal" fn(fmi2Component, *const Vr, usize, *mut fmi2Real) -> fmi2Status;
    get_integer: b"fmi2GetInteger" fn(fmi2Component, *const Vr, usize, *mut fmi2Integer) -> fmi2Status;
    get_boolean: b"fmi2GetBoolean" fn(fmi2Component, *const Vr, usize, *mut fmi2Boolean) -> fmi2Status;
    get_string: b"fmi2GetString" fn(fmi2Component, *const Vr, usize, *mut fmi2String) -> fmi2Status;
    set_real: b"fmi2SetReal" fn(fmi2Component, *const Vr, usize, *const fmi2Real) -> fmi2Status;
    set_integer: b"fmi2SetInteger" fn(fmi2Component, *const Vr, usize, *const fmi2Integer) -> fmi2Status;
    set_boolean: b"fmi2SetBoolean" fn(fmi2Component, *const Vr, usize, *const fmi2Boolean) -> fmi2Status;
    set_string: b"fmi2SetString" fn(fmi2Component, *const Vr, usize, *const fmi2String) -> fmi2Status;
    get_fmu_state: b"fmi2GetFMUstate" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    set_fmu_state: b"fmi2SetFMUstate" fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
    free_fmu_state: b"fmi2FreeFMUstate" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    serialized_size: b"fmi2SerializedFMUstateSize" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
    serialize: b"fmi2SerializeFMUstate" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status;
    deserialize: b"fmi2DeSerializeFMUstate" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status;
    get_directional_derivative: b"fmi2GetDirectionalDerivative" fn(fmi2Component, *const Vr, usize, *const Vr, usize, *const fmi2Real, *mut fmi2Real) -> fmi2Status;
    set_real_input_derivatives: b"fmi2SetRealInputDerivatives" fn(fmi2Component, *const Vr, usize, *const fmi2Integer, *const fmi2Real) -> fmi2Status;
    get_real_output_derivatives: b"fmi2GetRealOutputDerivatives" fn(fmi2Component, *const Vr, usize, *const fmi2Integer, *mut fmi2Real) -> fmi2Status;
    do_step: b"fmi2DoStep" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
    cancel_step: b"fmi2CancelStep" fn(fmi2Component) -> fmi2Status;
    get_status: b"fmi2GetStatus" fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status;
    get_real_status: b"fmi2GetRealStatus" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status;
    get_integer_status: b"fmi2GetIntegerStatus" fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status;
    get_boolean_status: b"fmi2GetBooleanStatus" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status;
    get_string_status: b"fmi2GetStringStatus" fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status;
}

/// The loaded shared library of the FMU.
pub struct Fmu {
    api: Api,
    _lib: Library,
}

/// What fmi2Instantiate is called with (see [`Fmu::instantiate_with`]); `None`
/// passes a null pointer.
#[derive(Clone, Debug)]
pub struct InstantiateArgs<'a> {
    /// instanceName.
    pub name: Option<&'a CStr>,
    /// fmuType.
    pub fmu_type: fmi2Type,
    /// fmuGUID.
    pub guid: Option<&'a CStr>,
    /// fmuResourceLocation.
    pub resource_location: Option<&'a CStr>,
    /// False passes a null callbacks pointer.
    pub with_callbacks: bool,
    /// loggingOn.
    pub logging_on: bool,
}

/// Null for `None`; else the slice's pointer, which must hold at least `n` elements.
fn ptr<T>(s: Option<&[T]>, n: usize) -> *const T {
    s.map_or(std::ptr::null(), |s| {
        assert!(s.len() >= n, "importer: {n} elements requested, the slice holds {}", s.len());
        s.as_ptr()
    })
}

fn ptr_mut<T>(s: Option<&mut [T]>, n: usize) -> *mut T {
    s.map_or(std::ptr::null_mut(), |s| {
        assert!(s.len() >= n, "importer: {n} elements requested, the slice holds {}", s.len());
        s.as_mut_ptr()
    })
}

fn opt_mut<T>(p: Option<&mut T>) -> *mut T {
    p.map_or(std::ptr::null_mut(), |p| p as *mut T)
}

/// A C string pointer (from the FMU, valid until its next call) copied out.
///
/// # Safety
/// `p` is null or NUL-terminated.
unsafe fn copy_str(p: *const c_char) -> Option<String> {
    // SAFETY: forwarded contract.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

impl Fmu {
    /// Loads the shared library at `path`.
    pub fn load(path: &Path) -> Result<Self, String> {
        // SAFETY: loading runs the library's initialisers; this FMU's have no side
        // effects beyond the Rust runtime's.
        let lib =
            unsafe { Library::new(path) }.map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        let api = Api::load(&lib)?;
        Ok(Self { api, _lib: lib })
    }

    /// fmi2GetVersion and fmi2GetTypesPlatform.
    pub fn version_and_platform(&self) -> (String, String) {
        // SAFETY: both return static NUL-terminated strings.
        unsafe {
            (
                copy_str((self.api.get_version)()).unwrap_or_default(),
                copy_str((self.api.get_types_platform)()).unwrap_or_default(),
            )
        }
    }

    /// A co-simulation instance.
    pub fn instantiate(&self, name: &str, guid: &str, logging_on: bool) -> Result<Slave<'_>, String> {
        let name_c = CString::new(name).map_err(|e| e.to_string())?;
        let guid_c = CString::new(guid).map_err(|e| e.to_string())?;
        self.instantiate_with(&InstantiateArgs {
            name: Some(&name_c),
            fmu_type: FMI2_CO_SIMULATION,
            guid: Some(&guid_c),
            resource_location: None,
            with_callbacks: true,
            logging_on,
        })
    }

    /// fmi2Instantiate with any arguments: `Err` with the log when it returns null.
    pub fn instantiate_with(&self, args: &InstantiateArgs<'_>) -> Result<Slave<'_>, String> {
        let sink = LogSink::new();
        let callbacks = Box::new(sink.callbacks());
        let p = |s: Option<&CStr>| s.map_or(std::ptr::null(), CStr::as_ptr);
        // SAFETY: strings are null or valid; the callbacks and their sink outlive the
        // instance (the slave owns them and frees the instance first).
        let c = unsafe {
            (self.api.instantiate)(
                p(args.name),
                args.fmu_type,
                p(args.guid),
                p(args.resource_location),
                if args.with_callbacks { &*callbacks } else { std::ptr::null() },
                FMI2_FALSE,
                if args.logging_on { FMI2_TRUE } else { FMI2_FALSE },
            )
        };
        if c.is_null() {
            let log: Vec<String> = sink.lines().into_iter().map(|l| l.2).collect();
            return Err(format!("fmi2Instantiate failed: {}", log.join("; ")));
        }
        Ok(Slave { fmu: self, c, _callbacks: callbacks, sink })
    }
}

/// A saved FMU state handle (fmi2FMUstate), null until fmi2GetFMUstate or
/// fmi2DeSerializeFMUstate fills it. The FMU owns the memory: free it with
/// [`Slave::free_fmu_state`], or the instance frees it with itself.
#[derive(Debug, PartialEq, Eq)]
pub struct FmuState(fmi2FMUstate);

impl FmuState {
    /// A null handle.
    pub fn null() -> Self {
        Self(std::ptr::null_mut())
    }
    /// True for a null handle.
    pub fn is_null(&self) -> bool {
        self.0.is_null()
    }
    /// A copy of the handle value. Using it after the original is freed is an error the
    /// FMU detects (its registry no longer holds it); see the module docs.
    pub fn alias(&self) -> Self {
        Self(self.0)
    }
}

/// A co-simulation instance; freed on drop.
pub struct Slave<'a> {
    fmu: &'a Fmu,
    c: fmi2Component,
    _callbacks: Box<fmi2CallbackFunctions>,
    sink: Box<LogSink>,
}

impl Slave<'_> {
    fn check(&self, what: &str, status: fmi2Status) -> Result<fmi2Status, String> {
        if status <= FMI2_WARNING {
            return Ok(status);
        }
        let log: Vec<String> = self.sink.lines().iter().map(|l| format!("[{}] {}", l.1, l.2)).collect();
        Err(format!("{what} returned status {status}: {}", log.join("; ")))
    }

    /// The log lines so far (drained).
    pub fn take_log(&self) -> Vec<LogLine> {
        self.sink.take()
    }

    /// The log lines so far (not drained).
    pub fn log(&self) -> Vec<LogLine> {
        self.sink.lines()
    }

    /// fmi2SetupExperiment without tolerance.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), String> {
        let s = self.setup_experiment_raw(None, start, stop);
        self.check("fmi2SetupExperiment", s).map(drop)
    }

    /// fmi2SetupExperiment, status as returned.
    pub fn setup_experiment_raw(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> fmi2Status {
        let b = |x: bool| if x { FMI2_TRUE } else { FMI2_FALSE };
        // SAFETY: live instance.
        unsafe {
            (self.fmu.api.setup_experiment)(
                self.c,
                b(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                b(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    /// fmi2SetDebugLogging, status as returned.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&CStr]) -> fmi2Status {
        let ptrs: Vec<fmi2String> = categories.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: live instance; `ptrs` holds `categories.len()` valid strings.
        unsafe {
            (self.fmu.api.set_debug_logging)(
                self.c,
                if on { FMI2_TRUE } else { FMI2_FALSE },
                ptrs.len(),
                if ptrs.is_empty() { std::ptr::null() } else { ptrs.as_ptr() },
            )
        }
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Result<(), String> {
        let s = self.enter_initialization_mode_raw();
        self.check("fmi2EnterInitializationMode", s).map(drop)
    }

    /// fmi2EnterInitializationMode, status as returned.
    pub fn enter_initialization_mode_raw(&mut self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.api.enter_init)(self.c) }
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization_mode(&mut self) -> Result<(), String> {
        let s = self.exit_initialization_mode_raw();
        self.check("fmi2ExitInitializationMode", s).map(drop)
    }

    /// fmi2ExitInitializationMode, status as returned.
    pub fn exit_initialization_mode_raw(&mut self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.api.exit_init)(self.c) }
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Result<(), String> {
        let s = self.terminate_raw();
        self.check("fmi2Terminate", s).map(drop)
    }

    /// fmi2Terminate, status as returned.
    pub fn terminate_raw(&mut self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.api.terminate)(self.c) }
    }

    /// fmi2Reset, status as returned.
    pub fn reset_raw(&mut self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.api.reset)(self.c) }
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[Vr], values: &mut [f64]) -> Result<(), String> {
        assert_eq!(vrs.len(), values.len());
        let s = self.get_real_raw(Some(vrs), Some(values), vrs.len());
        self.check("fmi2GetReal", s).map(drop)
    }

    /// fmi2GetReal of `n` values, status as returned (`None`: a null pointer).
    pub fn get_real_raw(&mut self, vrs: Option<&[Vr]>, values: Option<&mut [f64]>, n: usize) -> fmi2Status {
        // SAFETY: live instance; each pointer is null or holds `n` elements.
        unsafe { (self.fmu.api.get_real)(self.c, ptr(vrs, n), n, ptr_mut(values, n)) }
    }

    /// fmi2GetInteger of `n` values, status as returned.
    pub fn get_integer_raw(
        &mut self,
        vrs: Option<&[Vr]>,
        values: Option<&mut [i32]>,
        n: usize,
    ) -> fmi2Status {
        // SAFETY: as `get_real_raw`.
        unsafe { (self.fmu.api.get_integer)(self.c, ptr(vrs, n), n, ptr_mut(values, n)) }
    }

    /// fmi2GetBoolean of `n` values, status as returned.
    pub fn get_boolean_raw(
        &mut self,
        vrs: Option<&[Vr]>,
        values: Option<&mut [i32]>,
        n: usize,
    ) -> fmi2Status {
        // SAFETY: as `get_real_raw`.
        unsafe { (self.fmu.api.get_boolean)(self.c, ptr(vrs, n), n, ptr_mut(values, n)) }
    }

    /// fmi2GetString of `vrs` (null value array when `null_values`), the strings copied.
    pub fn get_string_raw(
        &mut self,
        vrs: Option<&[Vr]>,
        n: usize,
        null_values: bool,
    ) -> (fmi2Status, Vec<Option<String>>) {
        let mut out: Vec<fmi2String> = vec![std::ptr::null(); n];
        let values = if null_values { None } else { Some(&mut out[..]) };
        // SAFETY: as `get_real_raw`.
        let s = unsafe { (self.fmu.api.get_string)(self.c, ptr(vrs, n), n, ptr_mut(values, n)) };
        // SAFETY: the FMU returns null or NUL-terminated strings, valid until its next call.
        let strings = out.iter().map(|p| unsafe { copy_str(*p) }).collect();
        (s, strings)
    }

    /// fmi2SetReal.
    pub fn set_real(&mut self, vrs: &[Vr], values: &[f64]) -> Result<(), String> {
        assert_eq!(vrs.len(), values.len());
        let s = self.set_real_raw(Some(vrs), Some(values), vrs.len());
        self.check("fmi2SetReal", s).map(drop)
    }

    /// fmi2SetReal of `n` values, status as returned.
    pub fn set_real_raw(&mut self, vrs: Option<&[Vr]>, values: Option<&[f64]>, n: usize) -> fmi2Status {
        // SAFETY: as `get_real_raw`.
        unsafe { (self.fmu.api.set_real)(self.c, ptr(vrs, n), n, ptr(values, n)) }
    }

    /// fmi2SetInteger of `n` values, status as returned.
    pub fn set_integer_raw(&mut self, vrs: Option<&[Vr]>, values: Option<&[i32]>, n: usize) -> fmi2Status {
        // SAFETY: as `get_real_raw`.
        unsafe { (self.fmu.api.set_integer)(self.c, ptr(vrs, n), n, ptr(values, n)) }
    }

    /// fmi2SetBoolean of `n` values, status as returned.
    pub fn set_boolean_raw(&mut self, vrs: Option<&[Vr]>, values: Option<&[i32]>, n: usize) -> fmi2Status {
        // SAFETY: as `get_real_raw`.
        unsafe { (self.fmu.api.set_boolean)(self.c, ptr(vrs, n), n, ptr(values, n)) }
    }

    /// fmi2SetString for one variable.
    pub fn set_string(&mut self, vr: Vr, value: &str) -> Result<(), String> {
        let v = CString::new(value).map_err(|e| e.to_string())?;
        let s = self.set_string_raw(Some(&[vr]), Some(&[Some(&v)]), 1);
        self.check("fmi2SetString", s).map(drop)
    }

    /// fmi2SetString of `n` values (a `None` string is a null pointer), status as returned.
    pub fn set_string_raw(
        &mut self,
        vrs: Option<&[Vr]>,
        values: Option<&[Option<&CStr>]>,
        n: usize,
    ) -> fmi2Status {
        let ptrs: Option<Vec<fmi2String>> =
            values.map(|v| v.iter().map(|s| s.map_or(std::ptr::null(), CStr::as_ptr)).collect());
        // SAFETY: as `get_real_raw`; the strings outlive the call.
        unsafe { (self.fmu.api.set_string)(self.c, ptr(vrs, n), n, ptr(ptrs.as_deref(), n)) }
    }

    /// fmi2GetFMUstate into `state` (a new state when null, else updated in place);
    /// `None` passes a null pointer.
    pub fn get_fmu_state(&mut self, state: Option<&mut FmuState>) -> fmi2Status {
        // SAFETY: live instance; the slot is null or a valid `fmi2FMUstate`.
        unsafe { (self.fmu.api.get_fmu_state)(self.c, opt_mut(state.map(|s| &mut s.0))) }
    }

    /// fmi2SetFMUstate.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> fmi2Status {
        // SAFETY: live instance; the FMU checks the handle against its registry.
        unsafe { (self.fmu.api.set_fmu_state)(self.c, state.0) }
    }

    /// fmi2FreeFMUstate (sets `state` to null on success); `None` passes a null pointer.
    pub fn free_fmu_state(&mut self, state: Option<&mut FmuState>) -> fmi2Status {
        // SAFETY: as `get_fmu_state`.
        unsafe { (self.fmu.api.free_fmu_state)(self.c, opt_mut(state.map(|s| &mut s.0))) }
    }

    /// fmi2SerializedFMUstateSize; `None` passes a null size pointer.
    pub fn serialized_size(&mut self, state: &FmuState, size: Option<&mut usize>) -> fmi2Status {
        // SAFETY: live instance; the size pointer is null or valid.
        unsafe { (self.fmu.api.serialized_size)(self.c, state.0, opt_mut(size)) }
    }

    /// fmi2SerializeFMUstate into `bytes` (`None`: a null buffer) declared `size` long
    /// (at most the buffer's length).
    pub fn serialize_raw(&mut self, state: &FmuState, bytes: Option<&mut [u8]>, size: usize) -> fmi2Status {
        // SAFETY: live instance; the buffer is null or holds `size` bytes.
        unsafe { (self.fmu.api.serialize)(self.c, state.0, ptr_mut(bytes, size) as *mut fmi2Byte, size) }
    }

    /// The serialized bytes of `state`, or the failing status.
    pub fn serialize(&mut self, state: &FmuState) -> Result<Vec<u8>, fmi2Status> {
        let mut n = 0;
        match self.serialized_size(state, Some(&mut n)) {
            FMI2_OK => {}
            s => return Err(s),
        }
        let mut bytes = vec![0; n];
        match self.serialize_raw(state, Some(&mut bytes), n) {
            FMI2_OK => Ok(bytes),
            s => Err(s),
        }
    }

    /// fmi2DeSerializeFMUstate of the first `size` bytes (`None`: a null buffer).
    pub fn deserialize_raw(
        &mut self,
        bytes: Option<&[u8]>,
        size: usize,
        state: Option<&mut FmuState>,
    ) -> fmi2Status {
        // SAFETY: live instance; the buffer is null or holds `size` bytes.
        unsafe {
            (self.fmu.api.deserialize)(
                self.c,
                ptr(bytes, size) as *const fmi2Byte,
                size,
                opt_mut(state.map(|s| &mut s.0)),
            )
        }
    }

    /// fmi2DoStep; `Ok(FMI2_DISCARD)` when the physics cannot go on.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<fmi2Status, String> {
        let s = self.do_step_raw(t, h, true);
        if s == FMI2_DISCARD { Ok(s) } else { self.check("fmi2DoStep", s) }
    }

    /// fmi2DoStep, status as returned.
    pub fn do_step_raw(&mut self, t: f64, h: f64, no_set_prior_state: bool) -> fmi2Status {
        // SAFETY: live instance.
        unsafe {
            (self.fmu.api.do_step)(self.c, t, h, if no_set_prior_state { FMI2_TRUE } else { FMI2_FALSE })
        }
    }

    /// fmi2CancelStep, status as returned.
    pub fn cancel_step_raw(&mut self) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.api.cancel_step)(self.c) }
    }

    /// fmi2GetStatus; `None` passes a null pointer.
    pub fn get_status(&mut self, kind: fmi2StatusKind, value: Option<&mut fmi2Status>) -> fmi2Status {
        // SAFETY: live instance; null or valid out pointer.
        unsafe { (self.fmu.api.get_status)(self.c, kind, opt_mut(value)) }
    }

    /// fmi2GetRealStatus; `None` passes a null pointer.
    pub fn get_real_status(&mut self, kind: fmi2StatusKind, value: Option<&mut f64>) -> fmi2Status {
        // SAFETY: as `get_status`.
        unsafe { (self.fmu.api.get_real_status)(self.c, kind, opt_mut(value)) }
    }

    /// fmi2GetIntegerStatus; `None` passes a null pointer.
    pub fn get_integer_status(&mut self, kind: fmi2StatusKind, value: Option<&mut i32>) -> fmi2Status {
        // SAFETY: as `get_status`.
        unsafe { (self.fmu.api.get_integer_status)(self.c, kind, opt_mut(value)) }
    }

    /// fmi2GetBooleanStatus; `None` passes a null pointer.
    pub fn get_boolean_status(&mut self, kind: fmi2StatusKind, value: Option<&mut i32>) -> fmi2Status {
        // SAFETY: as `get_status`.
        unsafe { (self.fmu.api.get_boolean_status)(self.c, kind, opt_mut(value)) }
    }

    /// fmi2GetStringStatus (the string copied); `null_value` passes a null pointer.
    pub fn get_string_status(
        &mut self,
        kind: fmi2StatusKind,
        null_value: bool,
    ) -> (fmi2Status, Option<String>) {
        let mut p: fmi2String = std::ptr::null();
        let out = if null_value { std::ptr::null_mut() } else { &mut p as *mut fmi2String };
        // SAFETY: as `get_status`; the FMU returns null or a NUL-terminated string.
        unsafe {
            let s = (self.fmu.api.get_string_status)(self.c, kind, out);
            (s, copy_str(p))
        }
    }

    /// The three derivative functions this FMU does not provide, called with empty
    /// arrays: fmi2GetDirectionalDerivative (0), fmi2SetRealInputDerivatives (1),
    /// fmi2GetRealOutputDerivatives (2).
    pub fn derivative_raw(&mut self, which: u8) -> fmi2Status {
        let (n, vr, order, mut x) = (0, std::ptr::null(), std::ptr::null(), 0.0);
        // SAFETY: live instance; zero-length arrays.
        unsafe {
            match which {
                0 => (self.fmu.api.get_directional_derivative)(self.c, vr, n, vr, n, &x, &mut x),
                1 => (self.fmu.api.set_real_input_derivatives)(self.c, vr, n, order, &x),
                _ => (self.fmu.api.get_real_output_derivatives)(self.c, vr, n, order, &mut x),
            }
        }
    }
}

impl Drop for Slave<'_> {
    fn drop(&mut self) {
        // SAFETY: live instance, freed once.
        unsafe { (self.fmu.api.free_instance)(self.c) };
    }
}
