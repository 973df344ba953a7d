//! Tests of the C ABI: exact signatures against the `fmi-sys` typedefs (at compile
//! time), and the entry guard — illegal call sequences, null pointers, unknown value
//! references, invalid values, discard, panic — driven through the C functions.
//! They rely only on the [`Physics`] contract, not on particular numbers of the physics.

use std::ffi::{CStr, CString, c_char};
use std::marker::PhantomData;
use std::mem::{align_of, offset_of, size_of};
use std::ptr::{null, null_mut};

use fmi_sys::fmi2 as sys;

use fmi2_host::LogSink;
use fmi2_slave::functions as imp;
use fmi2_slave::states::Func;
use fmi2_slave::types::*;

use crate::fmi2_exports::*;
use flutter_harvester::model::{ActivePhysics, Inputs, Model, ModelError, Physics, Snapshot};
use flutter_harvester::variables::{self, vr};
use flutter_physics::config::HarvesterConfig;

/// Every export has exactly the type of the fmi-sys (bindgen from the FMI headers)
/// typedef: this only compiles if the signatures match.
#[test]
fn exports_have_the_exact_c_signatures() {
    let _: sys::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
    let _: sys::fmi2GetVersionTYPE = Some(fmi2GetVersion);
    let _: sys::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
    let _: sys::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
    let _: sys::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
    let _: sys::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
    let _: sys::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
    let _: sys::fmi2TerminateTYPE = Some(fmi2Terminate);
    let _: sys::fmi2ResetTYPE = Some(fmi2Reset);
    let _: sys::fmi2GetRealTYPE = Some(fmi2GetReal);
    let _: sys::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
    let _: sys::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
    let _: sys::fmi2GetStringTYPE = Some(fmi2GetString);
    let _: sys::fmi2SetRealTYPE = Some(fmi2SetReal);
    let _: sys::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
    let _: sys::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
    let _: sys::fmi2SetStringTYPE = Some(fmi2SetString);
    let _: sys::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
    let _: sys::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
    let _: sys::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
    let _: sys::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
    let _: sys::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
    let _: sys::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
    let _: sys::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
    let _: sys::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
    let _: sys::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
    let _: sys::fmi2DoStepTYPE = Some(fmi2DoStep);
    let _: sys::fmi2CancelStepTYPE = Some(fmi2CancelStep);
    let _: sys::fmi2GetStatusTYPE = Some(fmi2GetStatus);
    let _: sys::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
    let _: sys::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
    let _: sys::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
    let _: sys::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
    let _: sys::fmi2EnterEventModeTYPE = Some(fmi2EnterEventMode);
    let _: sys::fmi2EnterContinuousTimeModeTYPE = Some(fmi2EnterContinuousTimeMode);
    let _: sys::fmi2CompletedIntegratorStepTYPE = Some(fmi2CompletedIntegratorStep);
    let _: sys::fmi2SetTimeTYPE = Some(fmi2SetTime);
    let _: sys::fmi2SetContinuousStatesTYPE = Some(fmi2SetContinuousStates);
    let _: sys::fmi2GetDerivativesTYPE = Some(fmi2GetDerivatives);
    let _: sys::fmi2GetEventIndicatorsTYPE = Some(fmi2GetEventIndicators);
    let _: sys::fmi2GetContinuousStatesTYPE = Some(fmi2GetContinuousStates);
    let _: sys::fmi2GetNominalsOfContinuousStatesTYPE = Some(fmi2GetNominalsOfContinuousStates);
    // The two functions taking a struct pointer: the same signature with the
    // fmi-sys struct, and the structs are layout-identical field by field.
    let _: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component = fmi2Instantiate;
    let _: sys::fmi2InstantiateTYPE = None::<
        unsafe extern "C" fn(
            sys::fmi2String,
            sys::fmi2Type,
            sys::fmi2String,
            sys::fmi2String,
            *const sys::fmi2CallbackFunctions,
            sys::fmi2Boolean,
            sys::fmi2Boolean,
        ) -> sys::fmi2Component,
    >;
    let _: unsafe extern "C" fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status = fmi2NewDiscreteStates;
    let _: sys::fmi2NewDiscreteStatesTYPE =
        None::<unsafe extern "C" fn(sys::fmi2Component, *mut sys::fmi2EventInfo) -> sys::fmi2Status>;
    let ours = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let _: sys::fmi2CallbackLogger = ours.logger;
    let _: sys::fmi2CallbackAllocateMemory = ours.allocateMemory;
    let _: sys::fmi2CallbackFreeMemory = ours.freeMemory;
    let _: sys::fmi2StepFinished = ours.stepFinished;
    let _: sys::fmi2ComponentEnvironment = ours.componentEnvironment;
    assert_eq!(size_of::<fmi2CallbackFunctions>(), size_of::<sys::fmi2CallbackFunctions>());
    assert_eq!(align_of::<fmi2CallbackFunctions>(), align_of::<sys::fmi2CallbackFunctions>());
    assert_eq!(offset_of!(fmi2CallbackFunctions, logger), offset_of!(sys::fmi2CallbackFunctions, logger));
    assert_eq!(
        offset_of!(fmi2CallbackFunctions, allocateMemory),
        offset_of!(sys::fmi2CallbackFunctions, allocateMemory)
    );
    assert_eq!(
        offset_of!(fmi2CallbackFunctions, freeMemory),
        offset_of!(sys::fmi2CallbackFunctions, freeMemory)
    );
    assert_eq!(
        offset_of!(fmi2CallbackFunctions, stepFinished),
        offset_of!(sys::fmi2CallbackFunctions, stepFinished)
    );
    assert_eq!(
        offset_of!(fmi2CallbackFunctions, componentEnvironment),
        offset_of!(sys::fmi2CallbackFunctions, componentEnvironment)
    );
    assert_eq!(size_of::<fmi2EventInfo>(), size_of::<sys::fmi2EventInfo>());
    assert_eq!(offset_of!(fmi2EventInfo, nextEventTime), offset_of!(sys::fmi2EventInfo, nextEventTime));
    assert_eq!(
        [FMI2_OK, FMI2_WARNING, FMI2_DISCARD, FMI2_ERROR, FMI2_FATAL, FMI2_PENDING],
        [
            sys::fmi2Status_fmi2OK,
            sys::fmi2Status_fmi2Warning,
            sys::fmi2Status_fmi2Discard,
            sys::fmi2Status_fmi2Error,
            sys::fmi2Status_fmi2Fatal,
            sys::fmi2Status_fmi2Pending
        ]
    );
    assert_eq!(FMI2_CO_SIMULATION, sys::fmi2Type_fmi2CoSimulation);
    assert_eq!(FMI2_LAST_SUCCESSFUL_TIME, sys::fmi2StatusKind_fmi2LastSuccessfulTime);
    assert_eq!(FMI2_TERMINATED, sys::fmi2StatusKind_fmi2Terminated);
}

#[test]
fn log_categories_match_the_model_description() {
    let declared: Vec<&str> = variables::LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
    let ours: Vec<&str> = fmi2_slave::instance::CATEGORY_NAMES.iter().map(|c| c.to_str().unwrap()).collect();
    assert_eq!(declared, ours);
}

// ---- a test host -----------------------------------------------------------------

/// The host side: the shared logger sink of [`fmi2_host::logger`] (a C variadic logger that
/// formats the message, as any C importer would).
fn host_callbacks(log: &LogSink) -> fmi2CallbackFunctions {
    log.callbacks()
}

struct Host<P: Physics> {
    c: fmi2Component,
    log: Box<LogSink>,
    _cb: Box<fmi2CallbackFunctions>,
    _p: PhantomData<P>,
}

fn guid() -> CString {
    CString::new(variables::generic().guid()).unwrap()
}

impl<P: Physics> Host<P> {
    fn new() -> Self {
        let log = LogSink::new();
        let cb = Box::new(host_callbacks(&log));
        let c = unsafe {
            imp::instantiate::<Model<P>>(
                c"test".as_ptr(),
                FMI2_CO_SIMULATION,
                guid().as_ptr(),
                null(),
                &*cb,
                0,
                1,
            )
        };
        assert!(!c.is_null(), "{:?}", log.lines());
        Host { c, log, _cb: cb, _p: PhantomData }
    }
    fn initialized() -> Self {
        let h = Self::new();
        h.set_string("preset", "coarse");
        assert_eq!(unsafe { imp::enter_initialization_mode::<Model<P>>(h.c) }, FMI2_OK);
        assert_eq!(unsafe { imp::exit_initialization_mode::<Model<P>>(h.c) }, FMI2_OK);
        h
    }
    fn last(&self) -> String {
        self.log.last()
    }
    fn errors(&self) -> Vec<String> {
        self.log.lines().into_iter().filter(|l| l.0 >= FMI2_ERROR).map(|l| l.2.clone()).collect()
    }
    fn set_real(&self, name: &str, x: f64) -> fmi2Status {
        let r = vr(name);
        unsafe { imp::set_real::<Model<P>>(self.c, &r, 1, &x) }
    }
    fn get_real(&self, name: &str) -> (fmi2Status, f64) {
        let r = vr(name);
        let mut x = f64::NAN;
        let s = unsafe { imp::get_real::<Model<P>>(self.c, &r, 1, &mut x) };
        (s, x)
    }
    fn set_string(&self, name: &str, v: &str) -> fmi2Status {
        let r = vr(name);
        let v = CString::new(v).unwrap();
        let p = v.as_ptr();
        unsafe { imp::set_string::<Model<P>>(self.c, &r, 1, &p) }
    }
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { imp::do_step::<Model<P>>(self.c, t, h, FMI2_TRUE) }
    }
    fn reset(&self) -> fmi2Status {
        unsafe { imp::reset::<Model<P>>(self.c) }
    }
}

impl<P: Physics> Drop for Host<P> {
    fn drop(&mut self) {
        unsafe { imp::free_instance::<Model<P>>(self.c) };
    }
}

type A = ActivePhysics;

/// Asserts `status` is fmi2Error and the last log line contains `needle`.
#[track_caller]
fn assert_error<P: Physics>(h: &Host<P>, status: fmi2Status, needle: &str) {
    assert_eq!(status, FMI2_ERROR, "expected fmi2Error; log: {:?}", h.log.lines());
    assert!(h.last().contains(needle), "log {:?} lacks {needle:?}", h.last());
    assert_eq!(h.reset(), FMI2_OK, "reset must recover from the error state");
}

#[test]
fn versions() {
    assert_eq!(unsafe { CStr::from_ptr(fmi2GetVersion()) }, c"2.0");
    assert_eq!(unsafe { CStr::from_ptr(fmi2GetTypesPlatform()) }, c"default");
}

#[test]
fn instantiate_rejects_bad_arguments_with_a_message() {
    let log = LogSink::new();
    let cb = host_callbacks(&log);
    let g = guid();
    let mk = |name: *const c_char, ty, guid: *const c_char, cb: *const fmi2CallbackFunctions| unsafe {
        fmi2Instantiate(name, ty, guid, null(), cb, 0, 0)
    };
    assert!(mk(c"x".as_ptr(), FMI2_CO_SIMULATION, g.as_ptr(), null()).is_null(), "null callbacks");
    assert!(mk(c"x".as_ptr(), FMI2_MODEL_EXCHANGE, g.as_ptr(), &cb).is_null());
    assert!(log.lines().last().unwrap().2.contains("co-simulation only"));
    assert!(mk(c"x".as_ptr(), FMI2_CO_SIMULATION, c"{wrong}".as_ptr(), &cb).is_null());
    assert!(log.lines().last().unwrap().2.contains("GUID"));
    assert!(mk(null(), FMI2_CO_SIMULATION, g.as_ptr(), &cb).is_null());
    assert!(log.lines().last().unwrap().2.contains("instanceName"));
    assert!(mk(c"x".as_ptr(), FMI2_CO_SIMULATION, null(), &cb).is_null());
    assert!(log.lines().iter().all(|l| l.0 == FMI2_ERROR && l.1 == "logStatusError"));
    // A logger is optional: a good call without one works.
    let quiet = fmi2CallbackFunctions { logger: None, ..cb };
    let c = mk(c"x".as_ptr(), FMI2_CO_SIMULATION, g.as_ptr(), &quiet);
    assert!(!c.is_null());
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn null_component_is_an_error_everywhere() {
    let c = null_mut();
    let mut x = 0.0;
    let mut st = null_mut();
    unsafe {
        fmi2FreeInstance(c);
        for s in [
            fmi2SetDebugLogging(c, 1, 0, null()),
            fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2EnterInitializationMode(c),
            fmi2ExitInitializationMode(c),
            fmi2Terminate(c),
            fmi2Reset(c),
            fmi2GetReal(c, null(), 0, null_mut()),
            fmi2SetReal(c, null(), 0, null()),
            fmi2GetFMUstate(c, &mut st),
            fmi2SetFMUstate(c, st),
            fmi2DoStep(c, 0.0, 1e-3, 1),
            fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut x),
            fmi2GetDerivatives(c, null_mut(), 0),
        ] {
            assert_eq!(s, FMI2_ERROR);
        }
    }
}

#[test]
fn illegal_call_sequences_are_errors_with_a_message() {
    let h = Host::<A>::new();
    // Instantiated: no getters, no doStep, no exit.
    assert_error(&h, h.get_real("voltage").0, "illegal call sequence");
    assert_error(&h, h.step(0.0, 1e-3), "fmi2DoStep: illegal call sequence");
    assert_error(&h, unsafe { fmi2ExitInitializationMode(h.c) }, "fmi2ExitInitializationMode");
    assert_error(&h, unsafe { fmi2Terminate(h.c) }, "fmi2Terminate");
    // The error state only allows getters, state handling, reset and free.
    assert_eq!(h.get_real("voltage").0, FMI2_ERROR);
    assert_eq!(unsafe { fmi2EnterInitializationMode(h.c) }, FMI2_ERROR);
    assert_eq!(h.reset(), FMI2_OK);
    // Initialization mode: no doStep, no setupExperiment.
    assert_eq!(unsafe { fmi2EnterInitializationMode(h.c) }, FMI2_OK);
    assert_error(&h, h.step(0.0, 1e-3), "in state InitializationMode");
    assert_eq!(unsafe { fmi2EnterInitializationMode(h.c) }, FMI2_OK);
    assert_error(&h, unsafe { fmi2SetupExperiment(h.c, 0, 0.0, 0.0, 0, 0.0) }, "fmi2SetupExperiment");
    // Step mode: no re-initialization, no fixed parameters.
    let h = Host::<A>::initialized();
    assert_error(&h, unsafe { fmi2EnterInitializationMode(h.c) }, "fmi2EnterInitializationMode");
    let h = Host::<A>::initialized();
    assert_error(&h, h.set_real("beam.length", 0.2), "fixed parameter");
    // Terminated: no doStep, no set.
    let h = Host::<A>::initialized();
    assert_eq!(unsafe { fmi2Terminate(h.c) }, FMI2_OK);
    assert_eq!(h.get_real("voltage").0, FMI2_OK, "outputs can be read after terminate");
    assert_error(&h, h.step(0.0, 1e-3), "in state Terminated");
}

#[test]
fn unsupported_functions_log_and_return_error() {
    let h = Host::<A>::initialized();
    let (mut b, mut x, mut info) = (0, 0.0, fmi2EventInfo::default());
    let (b, x, info): (*mut fmi2Boolean, *mut f64, *mut fmi2EventInfo) = (&mut b, &mut x, &mut info);
    type Call<'a> = (&'a str, Box<dyn Fn() -> fmi2Status + 'a>);
    let calls: Vec<Call> = vec![
        ("fmi2EnterEventMode", Box::new(|| unsafe { fmi2EnterEventMode(h.c) })),
        ("fmi2NewDiscreteStates", Box::new(|| unsafe { fmi2NewDiscreteStates(h.c, info) })),
        ("fmi2EnterContinuousTimeMode", Box::new(|| unsafe { fmi2EnterContinuousTimeMode(h.c) })),
        ("fmi2CompletedIntegratorStep", Box::new(|| unsafe { fmi2CompletedIntegratorStep(h.c, 1, b, b) })),
        ("fmi2SetTime", Box::new(|| unsafe { fmi2SetTime(h.c, 0.0) })),
        ("fmi2SetContinuousStates", Box::new(|| unsafe { fmi2SetContinuousStates(h.c, x, 1) })),
        ("fmi2GetDerivatives", Box::new(|| unsafe { fmi2GetDerivatives(h.c, x, 1) })),
        ("fmi2GetEventIndicators", Box::new(|| unsafe { fmi2GetEventIndicators(h.c, null_mut(), 0) })),
        ("fmi2GetContinuousStates", Box::new(|| unsafe { fmi2GetContinuousStates(h.c, null_mut(), 0) })),
        (
            "fmi2GetNominalsOfContinuousStates",
            Box::new(|| unsafe { fmi2GetNominalsOfContinuousStates(h.c, null_mut(), 0) }),
        ),
        (
            "fmi2GetDirectionalDerivative",
            Box::new(|| unsafe {
                fmi2GetDirectionalDerivative(h.c, null(), 0, null(), 0, null(), null_mut())
            }),
        ),
        (
            "fmi2SetRealInputDerivatives",
            Box::new(|| unsafe { fmi2SetRealInputDerivatives(h.c, null(), 0, null(), null()) }),
        ),
        (
            "fmi2GetRealOutputDerivatives",
            Box::new(|| unsafe { fmi2GetRealOutputDerivatives(h.c, null(), 0, null(), null_mut()) }),
        ),
        ("fmi2CancelStep", Box::new(|| unsafe { fmi2CancelStep(h.c) })),
    ];
    for (name, call) in calls {
        // every call starts from step mode
        h.reset();
        h.set_string("preset", "coarse");
        unsafe {
            fmi2EnterInitializationMode(h.c);
            fmi2ExitInitializationMode(h.c);
        }
        assert_eq!(call(), FMI2_ERROR, "{name}");
        assert!(h.last().starts_with(name), "{name}: {}", h.last());
        assert!(h.last().contains("not supported") || h.last().contains("illegal"), "{}", h.last());
    }
}

#[test]
fn bad_pointers_value_references_and_values_are_errors() {
    let h = Host::<A>::initialized();
    let r = [vr("voltage")];
    assert_error(&h, unsafe { fmi2GetReal(h.c, null(), 1, &mut 0.0) }, "vr is a null pointer");
    let h = Host::<A>::initialized();
    assert_error(&h, unsafe { fmi2GetReal(h.c, r.as_ptr(), 1, null_mut()) }, "value is a null pointer");
    let h = Host::<A>::initialized();
    assert_error(&h, unsafe { fmi2GetReal(h.c, &12345, 1, &mut 0.0) }, "unknown value reference 12345");
    let h = Host::<A>::initialized();
    assert_error(&h, unsafe { fmi2GetInteger(h.c, r.as_ptr(), 1, &mut 0) }, "is not an Integer");
    let h = Host::<A>::initialized();
    assert_error(&h, h.set_real("flow_speed", f64::NAN), "not a finite number");
    let h = Host::<A>::initialized();
    assert_error(&h, h.set_real("load_resistance", -10.0), "below its minimum");
    let h = Host::<A>::initialized();
    assert_error(&h, h.set_real("flow_speed", f64::INFINITY), "flow_speed");
    let h = Host::<A>::initialized();
    assert_error(&h, h.set_real("voltage", 1.0), "is an output");
    let h = Host::<A>::new();
    assert_error(&h, h.set_string("preset", "warp_drive"), "unknown preset");
    let h = Host::<A>::new();
    let bad = [0xffu8 as c_char, 0];
    let p = bad.as_ptr();
    assert_error(&h, unsafe { fmi2SetString(h.c, &vr("preset"), 1, &p) }, "not UTF-8");
    let h = Host::<A>::new();
    assert_error(&h, unsafe { fmi2SetString(h.c, &vr("preset"), 1, &null()) }, "null pointer");
    let h = Host::<A>::new();
    let e = 4;
    assert_error(&h, unsafe { fmi2SetInteger(h.c, &vr("beam.root"), 1, &e) }, "is not a EndCondition");
    let h = Host::<A>::new();
    let cats = [c"logNothing".as_ptr()];
    assert_error(&h, unsafe { fmi2SetDebugLogging(h.c, 1, 1, cats.as_ptr()) }, "unknown log category");
    // A patch longer than the beam is caught at initialization.
    let h = Host::<A>::new();
    assert_eq!(h.set_real("patch.length", 0.5), FMI2_OK);
    unsafe { fmi2EnterInitializationMode(h.c) };
    assert_error(&h, unsafe { fmi2ExitInitializationMode(h.c) }, "does not fit");
    // Zero-length arrays with null pointers are fine.
    let h = Host::<A>::initialized();
    assert_eq!(unsafe { fmi2GetReal(h.c, null(), 0, null_mut()) }, FMI2_OK);
    assert_eq!(unsafe { fmi2SetReal(h.c, null(), 0, null()) }, FMI2_OK);
}

#[test]
fn communication_points_and_step_sizes_are_checked() {
    let h = Host::<A>::initialized();
    assert_eq!(h.step(0.0, 1e-3), FMI2_OK);
    assert_error(&h, h.step(0.5, 1e-3), "does not match the model time");
    let h = Host::<A>::initialized();
    assert_error(&h, h.step(0.0, 0.0), "must be finite and > 0");
    let h = Host::<A>::initialized();
    assert_error(&h, h.step(0.0, -1e-3), "must be finite and > 0");
    let h = Host::<A>::initialized();
    assert_error(&h, h.step(0.0, f64::NAN), "must be finite and > 0");
    // Past the stop time.
    let h = Host::<A>::new();
    unsafe {
        assert_eq!(fmi2SetupExperiment(h.c, 0, 0.0, 0.0, 1, 0.01), FMI2_OK);
        fmi2EnterInitializationMode(h.c);
        fmi2ExitInitializationMode(h.c);
    }
    assert_error(&h, h.step(0.0, 0.02), "past the stop time");
}

#[test]
fn status_queries() {
    let h = Host::<A>::initialized();
    assert_eq!(h.step(0.0, 0.01), FMI2_OK);
    let (mut t, mut b, mut s, mut i) = (0.0, 1, FMI2_ERROR, 0);
    let mut p: fmi2String = null();
    unsafe {
        assert_eq!(fmi2GetRealStatus(h.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t), FMI2_OK);
        assert_eq!(t, 0.01);
        assert_eq!(fmi2GetBooleanStatus(h.c, FMI2_TERMINATED, &mut b), FMI2_OK);
        assert_eq!(b, FMI2_FALSE);
        assert_eq!(fmi2GetStatus(h.c, FMI2_DO_STEP_STATUS, &mut s), FMI2_OK);
        assert_eq!(s, FMI2_OK);
        assert_eq!(fmi2GetIntegerStatus(h.c, FMI2_DO_STEP_STATUS, &mut i), FMI2_DISCARD);
        assert_eq!(fmi2GetStringStatus(h.c, FMI2_PENDING_STATUS, &mut p), FMI2_DISCARD);
        assert_eq!(fmi2GetRealStatus(h.c, FMI2_LAST_SUCCESSFUL_TIME, null_mut()), FMI2_ERROR);
    }
}

#[test]
fn debug_logging_switches_categories() {
    let h = Host::<A>::initialized();
    unsafe { assert_eq!(fmi2SetDebugLogging(h.c, 0, 0, null()), FMI2_OK) };
    let n0 = h.log.lines().len();
    h.step(0.0, 1e-3);
    assert_eq!(h.log.lines().len(), n0, "nothing logged with logging off");
    h.step(0.5, 1e-3);
    assert_eq!(h.errors().len(), 1, "errors are logged even with logging off");
    h.reset();
    let cats = [c"logCalls".as_ptr()];
    unsafe { assert_eq!(fmi2SetDebugLogging(h.c, 1, 1, cats.as_ptr()), FMI2_OK) };
    h.set_real("flow_speed", 10.0);
    assert_eq!(h.log.lines().last().unwrap().1, "logCalls");
    assert_eq!(h.last(), "fmi2SetReal");
}

#[test]
fn fmu_state_round_trip_through_the_c_api_is_bit_identical() {
    let h = Host::<A>::initialized();
    for k in 0..20 {
        assert_eq!(h.step(k as f64 * 2e-3, 2e-3), FMI2_OK);
    }
    let mut st: fmi2FMUstate = null_mut();
    let mut size = 0usize;
    unsafe {
        assert_eq!(fmi2GetFMUstate(h.c, &mut st), FMI2_OK);
        assert_eq!(fmi2SerializedFMUstateSize(h.c, st, &mut size), FMI2_OK);
    }
    let mut bytes = vec![0 as c_char; size];
    unsafe {
        assert_eq!(fmi2SerializeFMUstate(h.c, st, bytes.as_mut_ptr(), size - 1), FMI2_ERROR);
        h.reset();
        h.set_string("preset", "coarse");
        fmi2EnterInitializationMode(h.c);
        fmi2ExitInitializationMode(h.c);
        assert_eq!(fmi2SerializeFMUstate(h.c, st, bytes.as_mut_ptr(), size), FMI2_OK);
    }
    let run = |h: &Host<A>, t0: f64| -> Vec<u64> {
        (0..20)
            .flat_map(|k| {
                assert_eq!(h.step(t0 + k as f64 * 2e-3, 2e-3), FMI2_OK);
                ["tip_displacement", "voltage", "harvested_energy"].map(|n| h.get_real(n).1.to_bits())
            })
            .collect()
    };
    unsafe { assert_eq!(fmi2SetFMUstate(h.c, st), FMI2_OK) };
    let expected = run(&h, 0.04);
    // Another instance restores the deserialized copy and continues identically.
    let other = Host::<A>::new();
    let mut st2: fmi2FMUstate = null_mut();
    unsafe {
        assert_eq!(fmi2DeSerializeFMUstate(other.c, bytes.as_ptr(), size, &mut st2), FMI2_OK);
        assert_eq!(fmi2SetFMUstate(other.c, st2), FMI2_OK);
    }
    assert_eq!(run(&other, 0.04), expected);
    // Corrupted blobs are errors, never crashes.
    for i in [0, 9, 13, 21, 40, size / 2, size - 1] {
        let mut bad = bytes.clone();
        bad[i] ^= 0x10;
        let mut s3 = null_mut();
        let o = Host::<A>::new();
        assert_error(
            &o,
            unsafe { fmi2DeSerializeFMUstate(o.c, bad.as_ptr(), size, &mut s3) },
            "corrupted FMU state",
        );
        assert!(s3.is_null());
    }
    let o = Host::<A>::new();
    let mut s3 = null_mut();
    assert_error(&o, unsafe { fmi2DeSerializeFMUstate(o.c, bytes.as_ptr(), size / 2, &mut s3) }, "corrupted");
    assert_error(&o, unsafe { fmi2DeSerializeFMUstate(o.c, bytes.as_ptr(), 0, &mut s3) }, "empty");
    assert_error(&o, unsafe { fmi2SetFMUstate(o.c, null_mut()) }, "null pointer");
    unsafe {
        assert_eq!(fmi2FreeFMUstate(h.c, &mut st), FMI2_OK);
        assert!(st.is_null());
        assert_eq!(fmi2FreeFMUstate(h.c, &mut st), FMI2_OK, "freeing a null state is a no-op");
        assert_eq!(fmi2FreeFMUstate(other.c, &mut st2), FMI2_OK);
    }
}

#[test]
fn get_fmu_state_updates_an_existing_state_in_place() {
    let h = Host::<A>::initialized();
    let mut st: fmi2FMUstate = null_mut();
    unsafe { assert_eq!(fmi2GetFMUstate(h.c, &mut st), FMI2_OK) };
    let first = st;
    h.step(0.0, 0.01);
    unsafe { assert_eq!(fmi2GetFMUstate(h.c, &mut st), FMI2_OK) };
    assert_eq!(st, first);
    h.step(0.01, 0.01);
    unsafe { assert_eq!(fmi2SetFMUstate(h.c, st), FMI2_OK) };
    assert_eq!(h.step(0.01, 0.01), FMI2_OK, "restored to t = 0.01");
    unsafe { fmi2FreeFMUstate(h.c, &mut st) };
}

#[test]
fn reset_restores_start_values() {
    let h = Host::<A>::initialized();
    h.set_real("flow_speed", 3.0);
    h.step(0.0, 0.01);
    assert_eq!(h.reset(), FMI2_OK);
    unsafe {
        fmi2EnterInitializationMode(h.c);
    }
    let start = HarvesterConfig::paper_default();
    assert_eq!(h.get_real("flow_speed").1, start.fluid.flow_speed);
    assert_eq!(h.get_real("beam.length").1, start.beam.length);
    let mut p: fmi2String = null();
    unsafe { assert_eq!(fmi2GetString(h.c, &vr("preset"), 1, &mut p), FMI2_OK) };
    assert_eq!(unsafe { CStr::from_ptr(p) }, c"paper");
}

// ---- physics doubles: discard and panic --------------------------------------------

#[derive(Clone, Debug)]
struct Discards(f64);

impl Physics for Discards {
    type Checkpoint = Self;
    fn checkpoint(&self) -> Self {
        self.clone()
    }
    fn rollback(&mut self, c: Self) -> Result<(), ModelError> {
        *self = c;
        Ok(())
    }
    fn new(_: &HarvesterConfig) -> Result<Self, ModelError> {
        Ok(Discards(0.0))
    }
    fn step(&mut self, _: &Inputs, t: f64, dt: f64) -> Result<(), ModelError> {
        if t + dt > 0.05 + 1e-12 {
            return Err(ModelError::Discard("the Newton iteration diverged".into()));
        }
        self.0 = t + dt;
        Ok(())
    }
    fn snapshot(&self, _: &Inputs, _: Option<f64>) -> Snapshot {
        Snapshot::default()
    }
    fn save(&self) -> Vec<u8> {
        self.0.to_le_bytes().to_vec()
    }
    fn restore(&mut self, b: &[u8]) -> Result<(), ModelError> {
        self.0 = f64::from_le_bytes(b.try_into().map_err(|_| ModelError::Invalid("bad".into()))?);
        Ok(())
    }
}

/// After a discard the instance is at its last communication point (it used to report
/// the failed sub-step's time, ask to terminate and refuse fmi2DoStep):
/// fmi2LastSuccessfulTime is that point, fmi2Terminated is false, the outputs are
/// readable, and fmi2DoStep from there with a smaller step is OK, as is the
/// standard's fmi2SetFMUstate + fmi2DoStep route.
#[test]
fn discard_reports_the_communication_point_and_a_smaller_step_goes_on() {
    let h = Host::<Discards>::initialized();
    assert_eq!(h.step(0.0, 0.04), FMI2_OK);
    assert_eq!(h.step(0.04, 0.04), FMI2_DISCARD);
    assert!(h.last().contains("the Newton iteration diverged"), "{}", h.last());
    let (mut t, mut b) = (0.0, 0);
    unsafe {
        assert_eq!(imp::get_real_status::<Model<Discards>>(h.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t), FMI2_OK);
        assert_eq!(imp::get_boolean_status::<Model<Discards>>(h.c, FMI2_TERMINATED, &mut b), FMI2_OK);
    }
    assert_eq!(t, 0.04, "fmi2LastSuccessfulTime after a discard");
    assert_eq!(b, FMI2_FALSE, "fmi2Terminated after a discard");
    assert_eq!(h.get_real("tip_displacement").0, FMI2_OK, "outputs readable after a discard");
    assert_eq!(h.step(0.04, 0.04), FMI2_DISCARD, "the same step again");
    assert_eq!(h.step(0.04, 0.01), FMI2_OK, "a smaller step from the communication point");
    assert_eq!(h.step(0.05, 0.01), FMI2_DISCARD);
    // The standard's route: restore the state of the step's start, then step.
    let h = Host::<Discards>::initialized();
    let mut st = null_mut();
    unsafe { fmi2_get_state::<Discards>(h.c, &mut st) };
    assert_eq!(h.step(0.0, 0.06), FMI2_DISCARD);
    unsafe {
        assert_eq!(imp::set_fmu_state::<Model<Discards>>(h.c, st), FMI2_OK);
        assert_eq!(imp::do_step::<Model<Discards>>(h.c, 0.0, 0.05, 1), FMI2_OK);
        assert_eq!(imp::terminate::<Model<Discards>>(h.c), FMI2_OK);
        imp::free_fmu_state::<Model<Discards>>(h.c, &mut st);
    }
}

unsafe fn fmi2_get_state<P: Physics>(c: fmi2Component, st: &mut fmi2FMUstate) {
    assert_eq!(unsafe { imp::get_fmu_state::<Model<P>>(c, st) }, FMI2_OK);
}

#[derive(Clone, Debug)]
struct Panics;

impl Physics for Panics {
    type Checkpoint = Self;
    fn checkpoint(&self) -> Self {
        self.clone()
    }
    fn rollback(&mut self, c: Self) -> Result<(), ModelError> {
        *self = c;
        Ok(())
    }
    fn new(_: &HarvesterConfig) -> Result<Self, ModelError> {
        Ok(Panics)
    }
    fn step(&mut self, _: &Inputs, _: f64, _: f64) -> Result<(), ModelError> {
        panic!("index out of bounds in the wake")
    }
    fn snapshot(&self, _: &Inputs, _: Option<f64>) -> Snapshot {
        Snapshot::default()
    }
    fn save(&self) -> Vec<u8> {
        Vec::new()
    }
    fn restore(&mut self, _: &[u8]) -> Result<(), ModelError> {
        Ok(())
    }
}

#[test]
fn a_panic_is_fatal_and_leaves_the_instance_unusable() {
    let h = Host::<Panics>::initialized();
    assert_eq!(h.step(0.0, 1e-3), FMI2_FATAL);
    let lines = h.log.lines().clone();
    let fatal = lines.iter().find(|l| l.0 == FMI2_FATAL).expect("fatal logged");
    assert_eq!(fatal.1, "logStatusFatal");
    assert!(fatal.2.contains("index out of bounds in the wake"));
    assert_eq!(h.get_real("voltage").0, FMI2_ERROR);
    assert_eq!(h.reset(), FMI2_ERROR);
    assert!(h.last().contains("unusable"));
    // Drop frees it: freeing is still allowed.
}

#[test]
fn table_drives_every_guarded_function() {
    // Each model-exchange function is never allowed; each co-simulation one somewhere.
    for (f, name, mask) in fmi2_slave::states::TABLE {
        assert_eq!(*mask == 0, f.model_exchange_only(), "{name}");
    }
    assert_eq!(Func::DoStep.name(), "fmi2DoStep");
}

/// The host logger formats like printf: a message that reached it as the format
/// would turn `%n` into a write through a garbage pointer.
#[test]
fn regression_log_messages_with_percent_signs_are_passed_verbatim() {
    let h = Host::<A>::new();
    assert_error(&h, h.set_string("preset", "%s%n%d%%"), "unknown preset `%s%n%d%%`");
}

/// FMU state handles are looked up in the instance's registry, never dereferenced:
/// a freed, stale or foreign handle is an fmi2Error with a message.
#[test]
fn regression_stale_and_foreign_fmu_state_handles_are_errors() {
    let h = Host::<A>::initialized();
    let other = Host::<A>::initialized();
    let (mut st, mut size) = (null_mut(), 0usize);
    unsafe {
        assert_eq!(fmi2GetFMUstate(h.c, &mut st), FMI2_OK);
        let stale = st;
        assert_error(&other, fmi2SetFMUstate(other.c, stale), "not a live state of this instance");
        assert_eq!(fmi2FreeFMUstate(h.c, &mut st), FMI2_OK);
        assert_error(&h, fmi2SetFMUstate(h.c, stale), "not a live state of this instance");
        let mut again = stale;
        assert_error(&h, fmi2FreeFMUstate(h.c, &mut again), "not a live state");
        assert_error(&h, fmi2SerializedFMUstateSize(h.c, stale, &mut size), "not a live state");
        let mut garbage = 0x1234usize as fmi2FMUstate;
        assert_error(&h, fmi2GetFMUstate(h.c, &mut garbage), "not a live state");
        // States not freed by the importer are freed with their instance (valgrind
        // checks that nothing leaks).
        let mut kept = null_mut();
        assert_eq!(fmi2GetFMUstate(h.c, &mut kept), FMI2_OK);
    }
}
