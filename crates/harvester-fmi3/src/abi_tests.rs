//! Tests of the FMI 3.0 C ABI of the harvester: exact signatures against the
//! `fmi-sys` typedefs (at compile time), the call-state table and argument checks
//! driven through the C functions, and the same numbers as the FMI 2.0 exports of the
//! same model in the same process (bit for bit: same model code, same inputs).

use std::ffi::{CStr, CString, c_void};
use std::ptr::{null, null_mut};

use fmi_sys::fmi3 as sys;
use fmi3_slave::types::*;

use flutter_harvester::variables::{self, Causality, Variant, vr};
use flutter_harvester_fmi2::fmi2_exports as f2;

use crate::fmi3_exports::*;

/// Every export has exactly the type of the fmi-sys (bindgen from the FMI 3.0
/// headers) typedef: this only compiles if the signatures match.
#[test]
fn exports_have_the_exact_c_signatures() {
    let _: sys::fmi3GetVersionTYPE = Some(fmi3GetVersion);
    let _: sys::fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
    let _: sys::fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
    let _: sys::fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
    let _: sys::fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
    let _: sys::fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
    let _: sys::fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
    let _: sys::fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
    let _: sys::fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
    let _: sys::fmi3TerminateTYPE = Some(fmi3Terminate);
    let _: sys::fmi3ResetTYPE = Some(fmi3Reset);
    let _: sys::fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
    let _: sys::fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
    let _: sys::fmi3GetInt8TYPE = Some(fmi3GetInt8);
    let _: sys::fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
    let _: sys::fmi3GetInt16TYPE = Some(fmi3GetInt16);
    let _: sys::fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
    let _: sys::fmi3GetInt32TYPE = Some(fmi3GetInt32);
    let _: sys::fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
    let _: sys::fmi3GetInt64TYPE = Some(fmi3GetInt64);
    let _: sys::fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
    let _: sys::fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
    let _: sys::fmi3GetStringTYPE = Some(fmi3GetString);
    let _: sys::fmi3GetBinaryTYPE = Some(fmi3GetBinary);
    let _: sys::fmi3GetClockTYPE = Some(fmi3GetClock);
    let _: sys::fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
    let _: sys::fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
    let _: sys::fmi3SetInt8TYPE = Some(fmi3SetInt8);
    let _: sys::fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
    let _: sys::fmi3SetInt16TYPE = Some(fmi3SetInt16);
    let _: sys::fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
    let _: sys::fmi3SetInt32TYPE = Some(fmi3SetInt32);
    let _: sys::fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
    let _: sys::fmi3SetInt64TYPE = Some(fmi3SetInt64);
    let _: sys::fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
    let _: sys::fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
    let _: sys::fmi3SetStringTYPE = Some(fmi3SetString);
    let _: sys::fmi3SetBinaryTYPE = Some(fmi3SetBinary);
    let _: sys::fmi3SetClockTYPE = Some(fmi3SetClock);
    let _: sys::fmi3GetNumberOfVariableDependenciesTYPE = Some(fmi3GetNumberOfVariableDependencies);
    let _: sys::fmi3GetVariableDependenciesTYPE = Some(fmi3GetVariableDependencies);
    let _: sys::fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
    let _: sys::fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
    let _: sys::fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
    let _: sys::fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
    let _: sys::fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
    let _: sys::fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
    let _: sys::fmi3GetDirectionalDerivativeTYPE = Some(fmi3GetDirectionalDerivative);
    let _: sys::fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
    let _: sys::fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
    let _: sys::fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
    let _: sys::fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
    let _: sys::fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
    let _: sys::fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
    let _: sys::fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
    let _: sys::fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
    let _: sys::fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
    let _: sys::fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
    let _: sys::fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
    let _: sys::fmi3EvaluateDiscreteStatesTYPE = Some(fmi3EvaluateDiscreteStates);
    let _: sys::fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
    let _: sys::fmi3EnterContinuousTimeModeTYPE = Some(fmi3EnterContinuousTimeMode);
    let _: sys::fmi3CompletedIntegratorStepTYPE = Some(fmi3CompletedIntegratorStep);
    let _: sys::fmi3SetTimeTYPE = Some(fmi3SetTime);
    let _: sys::fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
    let _: sys::fmi3GetContinuousStateDerivativesTYPE = Some(fmi3GetContinuousStateDerivatives);
    let _: sys::fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
    let _: sys::fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
    let _: sys::fmi3GetNominalsOfContinuousStatesTYPE = Some(fmi3GetNominalsOfContinuousStates);
    let _: sys::fmi3GetNumberOfEventIndicatorsTYPE = Some(fmi3GetNumberOfEventIndicators);
    let _: sys::fmi3GetNumberOfContinuousStatesTYPE = Some(fmi3GetNumberOfContinuousStates);
    let _: sys::fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
    let _: sys::fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
    let _: sys::fmi3DoStepTYPE = Some(fmi3DoStep);
    let _: sys::fmi3ActivateModelPartitionTYPE = Some(fmi3ActivateModelPartition);
}

/// The messages an instance sent to its logger (the environment points to one).
type Log = Vec<(fmi3Status, String, String)>;

unsafe extern "C" fn logger(env: *mut c_void, status: fmi3Status, category: fmi3String, message: fmi3String) {
    // SAFETY: the tests pass a live `Log` as the environment and valid C strings.
    let log = unsafe { &mut *(env as *mut Log) };
    let s = |p| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    log.push((status, s(category), s(message)));
}

/// An FMI 3.0 instance of `variant` with its own log (boxed: the instance keeps its address).
struct Fmu3 {
    c: fmi3Instance,
    log: Box<Log>,
}

impl Fmu3 {
    fn try_new(token: &str, event_mode: bool) -> (fmi3Instance, Box<Log>) {
        let mut log = Box::new(Log::new());
        let token = CString::new(token).unwrap();
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                c"test".as_ptr(),
                token.as_ptr(),
                null(),
                false,
                false,
                event_mode,
                false,
                null(),
                0,
                &mut *log as *mut Log as *mut c_void,
                Some(logger),
                None,
            )
        };
        (c, log)
    }

    fn new(variant: &Variant) -> Self {
        let (c, log) = Self::try_new(&variant.guid(), false);
        assert!(!c.is_null(), "{log:?}");
        Self { c, log }
    }

    fn initialize(&self, start: f64) {
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(self.c, false, 0.0, start, false, 0.0),
                FMI3_OK,
                "{:?}",
                self.log
            );
            assert_eq!(fmi3ExitInitializationMode(self.c), FMI3_OK, "{:?}", self.log);
        }
    }

    fn step(&self, t: f64, h: f64) -> (fmi3Status, bool, f64) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        let s = unsafe { fmi3DoStep(self.c, t, h, false, &mut event, &mut terminate, &mut early, &mut last) };
        assert!(!event && !early, "no events, no early return");
        (s, terminate, last)
    }

    fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![f64::NAN; vrs.len()];
        let s = unsafe { fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        assert_eq!(s, FMI3_OK, "{:?}", self.log);
        out
    }

    fn last_error(&self) -> String {
        self.log.iter().rev().find(|(s, _, _)| *s == FMI3_ERROR).map(|e| e.2.clone()).unwrap_or_default()
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        unsafe { fmi3FreeInstance(self.c) };
    }
}

/// The FMI 2.0 exports of the same model in this process.
struct Fmu2(*mut c_void);

impl Fmu2 {
    fn new(variant: &Variant) -> Self {
        let guid = CString::new(variant.guid()).unwrap();
        let callbacks = fmi2_slave::types::fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: null_mut(),
        };
        let c = unsafe { f2::fmi2Instantiate(c"test2".as_ptr(), 1, guid.as_ptr(), null(), &callbacks, 0, 0) };
        assert!(!c.is_null());
        unsafe {
            assert_eq!(f2::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(f2::fmi2EnterInitializationMode(c), 0);
            assert_eq!(f2::fmi2ExitInitializationMode(c), 0);
        }
        Self(c)
    }

    fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![f64::NAN; vrs.len()];
        assert_eq!(unsafe { f2::fmi2GetReal(self.0, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }, 0);
        out
    }
}

impl Drop for Fmu2 {
    fn drop(&mut self) {
        unsafe { f2::fmi2FreeInstance(self.0) };
    }
}

fn fast() -> &'static Variant {
    Variant::by_preset("fast").expect("the fast variant exists")
}

fn outputs() -> Vec<u32> {
    variables::VARIABLES.iter().filter(|v| v.causality() == Causality::Output).map(|v| v.vr).collect()
}

#[test]
fn the_same_numbers_as_the_fmi2_exports_bit_for_bit() {
    let (a, b) = (Fmu3::new(fast()), Fmu2::new(fast()));
    a.initialize(0.0);
    let vrs = outputs();
    let bits = |x: Vec<f64>| x.into_iter().map(f64::to_bits).collect::<Vec<_>>();
    assert_eq!(bits(a.reals(&vrs)), bits(b.reals(&vrs)), "initial outputs");
    let h = 1e-3;
    for k in 0..20 {
        let t = k as f64 * h;
        assert_eq!(a.step(t, h), (FMI3_OK, false, t + h));
        assert_eq!(a.reals(&[variables::TIME_VR]), [t + h], "the independent variable");
        assert_eq!(unsafe { f2::fmi2DoStep(b.0, t, h, 1) }, 0);
        assert_eq!(bits(a.reals(&vrs)), bits(b.reals(&vrs)), "outputs after step {k}");
    }
    assert_ne!(a.reals(&[vr("tip_displacement")])[0], 0.0, "the beam moves");
}

#[test]
fn fmu_state_round_trip_and_serialization_are_bit_identical() {
    let a = Fmu3::new(fast());
    a.initialize(0.0);
    let h = 1e-3;
    for k in 0..3 {
        assert_eq!(a.step(k as f64 * h, h).0, FMI3_OK);
    }
    let mut state: fmi3FMUState = null_mut();
    assert_eq!(unsafe { fmi3GetFMUState(a.c, &mut state) }, FMI3_OK);
    let vrs = outputs();
    let run = |from: usize| {
        for k in from..from + 3 {
            assert_eq!(a.step(k as f64 * h, h).0, FMI3_OK);
        }
        a.reals(&vrs).into_iter().map(f64::to_bits).collect::<Vec<_>>()
    };
    let first = run(3);
    assert_eq!(unsafe { fmi3SetFMUState(a.c, state) }, FMI3_OK);
    assert_eq!(run(3), first, "after fmi3SetFMUState");
    let mut size = 0usize;
    assert_eq!(unsafe { fmi3SerializedFMUStateSize(a.c, state, &mut size) }, FMI3_OK);
    let mut bytes = vec![0u8; size];
    assert_eq!(unsafe { fmi3SerializeFMUState(a.c, state, bytes.as_mut_ptr(), size) }, FMI3_OK);
    let mut copy: fmi3FMUState = null_mut();
    assert_eq!(unsafe { fmi3DeserializeFMUState(a.c, bytes.as_ptr(), size, &mut copy) }, FMI3_OK);
    assert_eq!(unsafe { fmi3SetFMUState(a.c, copy) }, FMI3_OK);
    assert_eq!(run(3), first, "after a serialization round trip");
    bytes[40] ^= 1;
    let mut bad: fmi3FMUState = null_mut();
    assert_eq!(unsafe { fmi3DeserializeFMUState(a.c, bytes.as_ptr(), size, &mut bad) }, FMI3_ERROR);
    assert!(a.last_error().contains("corrupted FMU state"), "{}", a.last_error());
    for mut s in [state, copy] {
        assert_eq!(unsafe { fmi3FreeFMUState(a.c, &mut s) }, FMI3_OK);
        assert!(s.is_null());
    }
}

#[test]
fn illegal_call_sequences_are_errors_with_a_message_and_leave_only_recovery() {
    let a = Fmu3::new(fast());
    let (mut e, mut t, mut r, mut l) = (false, false, false, 0.0);
    assert_eq!(unsafe { fmi3DoStep(a.c, 0.0, 1e-3, false, &mut e, &mut t, &mut r, &mut l) }, FMI3_ERROR);
    let msg = a.last_error();
    assert!(msg.contains("fmi3DoStep: illegal call sequence: called in state Instantiated"), "{msg}");
    // in the error state: no step, no initialization, but reset
    assert_eq!(unsafe { fmi3EnterInitializationMode(a.c, false, 0.0, 0.0, false, 0.0) }, FMI3_ERROR);
    assert_eq!(unsafe { fmi3Reset(a.c) }, FMI3_OK);
    a.initialize(0.0);
    assert_eq!(a.step(0.0, 1e-3).0, FMI3_OK);
    for (f, name) in [
        (fmi3EnterStepMode as unsafe extern "C" fn(fmi3Instance) -> fmi3Status, "no event mode"),
        (fmi3EnterEventMode, "no event mode"),
        (fmi3EnterContinuousTimeMode, "no model exchange"),
        (fmi3EvaluateDiscreteStates, "no event mode"),
    ] {
        assert_eq!(unsafe { fmi3Reset(a.c) }, FMI3_OK);
        assert_eq!(unsafe { f(a.c) }, FMI3_ERROR);
        assert!(a.last_error().contains(name), "{}", a.last_error());
    }
    assert_eq!(unsafe { fmi3Terminate(a.c) }, FMI3_ERROR, "terminate from Error");
    unsafe { fmi3FreeInstance(null_mut()) };
}

#[test]
fn values_are_checked_against_their_fmi3_type_and_count() {
    let a = Fmu3::new(fast());
    a.initialize(0.0);
    let damping = [vr("damping.model")];
    let mut i64s = [0i64];
    assert_eq!(unsafe { fmi3GetInt64(a.c, damping.as_ptr(), 1, i64s.as_mut_ptr(), 1) }, FMI3_OK);
    assert!(i64s[0] >= 1, "an enumeration item is 1-based: {}", i64s[0]);
    let mut i32s = [0i32];
    assert_eq!(unsafe { fmi3GetInt32(a.c, damping.as_ptr(), 1, i32s.as_mut_ptr(), 1) }, FMI3_ERROR);
    let want = format!("value reference {} is of type Enumeration, not Int32", damping[0]);
    assert!(a.last_error().contains(&want), "{}", a.last_error());
    assert_eq!(unsafe { fmi3Reset(a.c) }, FMI3_OK);
    a.initialize(0.0);
    let elements = [vr("beam.elements")];
    assert_eq!(unsafe { fmi3GetInt32(a.c, elements.as_ptr(), 1, i32s.as_mut_ptr(), 1) }, FMI3_OK);
    assert!(i32s[0] >= 1);
    let tip = [vr("tip_displacement")];
    let mut x = [0.0f64; 2];
    assert_eq!(unsafe { fmi3GetFloat64(a.c, tip.as_ptr(), 1, x.as_mut_ptr(), 2) }, FMI3_ERROR);
    let want = format!("nValues = 2, but value references [{}] hold 1 value(s) in all", tip[0]);
    assert!(a.last_error().contains(&want), "{}", a.last_error());
    assert_eq!(unsafe { fmi3Reset(a.c) }, FMI3_OK);
    a.initialize(0.0);
    let mut f = [0f32];
    assert_eq!(unsafe { fmi3GetFloat32(a.c, tip.as_ptr(), 1, f.as_mut_ptr(), 1) }, FMI3_ERROR);
    let want = format!("no Float32 variables (value reference {} is of type Float64)", tip[0]);
    assert!(a.last_error().contains(&want), "{}", a.last_error());
    assert_eq!(unsafe { fmi3Reset(a.c) }, FMI3_OK);
    assert_eq!(
        unsafe { fmi3GetFloat32(a.c, null(), 0, null_mut(), 0) },
        FMI3_ERROR,
        "no getters before initialization"
    );
    assert_eq!(unsafe { fmi3Reset(a.c) }, FMI3_OK);
    a.initialize(0.0);
    assert_eq!(
        unsafe { fmi3GetFloat32(a.c, null(), 0, null_mut(), 0) },
        FMI3_OK,
        "no value references: nothing to refuse"
    );
    let preset = [vr("preset")];
    let mut s: [fmi3String; 1] = [null()];
    assert_eq!(unsafe { fmi3GetString(a.c, preset.as_ptr(), 1, s.as_mut_ptr(), 1) }, FMI3_OK);
    assert_eq!(unsafe { CStr::from_ptr(s[0]) }.to_str().unwrap(), "fast");
}

#[test]
fn what_the_model_description_does_not_declare_is_refused_at_instantiation() {
    let (c, log) = Fmu3::try_new(&fast().guid(), true);
    assert!(c.is_null());
    assert!(log.iter().any(|(_, _, m)| m.contains("hasEventMode = false")), "{log:?}");
    let (c, log) = Fmu3::try_new("{00000000-0000-0000-0000-000000000000}", false);
    assert!(c.is_null());
    assert!(log.iter().any(|(_, _, m)| m.contains("none of this binary's model descriptions")), "{log:?}");
    let mut log = Log::new();
    let env = &mut log as *mut Log as *mut c_void;
    let token = CString::new(fast().guid()).unwrap();
    let me = unsafe {
        fmi3InstantiateModelExchange(c"me".as_ptr(), token.as_ptr(), null(), false, false, env, Some(logger))
    };
    assert!(me.is_null());
    assert!(log[0].2.contains("co-simulation only"), "{log:?}");
}

/// `beam_shape` (FMI 3.0 only) through fmi3GetFloat64: nValues = 21 for its one value
/// reference, each value the `probe_displacement` of an instance whose
/// `probe.position` is that station (the probe changes no state: the same motion bit
/// for bit), the last one `tip_displacement`; in a call with scalars it takes its 21
/// places among them.
#[test]
fn beam_shape_is_the_probe_at_its_stations() {
    use flutter_harvester::model::{BEAM_SHAPE_STATIONS as N, beam_shape_station};
    let shape = [variables::ARRAYS.iter().find(|a| a.name == "beam_shape").expect("beam_shape").vr];
    let a = Fmu3::new(fast());
    a.initialize(0.0);
    let length = a.reals(&[vr("beam.length")])[0];
    let stations = [0, 7, 10, N - 1];
    let probes: Vec<Fmu3> = stations
        .iter()
        .map(|&i| {
            let p = Fmu3::new(fast());
            let (position, x) = ([vr("probe.position")], [beam_shape_station(length, i)]);
            assert_eq!(
                unsafe { fmi3SetFloat64(p.c, position.as_ptr(), 1, x.as_ptr(), 1) },
                FMI3_OK,
                "{:?}",
                p.log
            );
            p.initialize(0.0);
            p
        })
        .collect();
    let h = 1e-3;
    for k in 0..5 {
        let t = k as f64 * h;
        for f in std::iter::once(&a).chain(&probes) {
            assert_eq!(f.step(t, h), (FMI3_OK, false, t + h));
        }
        let mut w = vec![f64::NAN; N];
        assert_eq!(
            unsafe { fmi3GetFloat64(a.c, shape.as_ptr(), 1, w.as_mut_ptr(), N) },
            FMI3_OK,
            "{:?}",
            a.log
        );
        for (p, &i) in probes.iter().zip(&stations) {
            let probe = p.reals(&[vr("probe_displacement")])[0];
            assert_eq!(w[i].to_bits(), probe.to_bits(), "station {i} after step {k}");
        }
        let tip = a.reals(&[vr("tip_displacement")])[0];
        assert_eq!(w[N - 1].to_bits(), tip.to_bits());
        assert_eq!(w[0], 0.0, "the clamped root");
        let mixed = [variables::TIME_VR, shape[0], vr("tip_displacement")];
        let mut all = vec![f64::NAN; N + 2];
        let s = unsafe { fmi3GetFloat64(a.c, mixed.as_ptr(), 3, all.as_mut_ptr(), N + 2) };
        assert_eq!(s, FMI3_OK, "{:?}", a.log);
        assert_eq!(all[0], t + h);
        assert_eq!(all[1..=N], w[..]);
        assert_eq!(all[N + 1].to_bits(), tip.to_bits());
    }
    assert_ne!(a.reals(&[vr("tip_displacement")])[0], 0.0, "the beam moves");
    let mut one = [0.0];
    assert_eq!(unsafe { fmi3GetFloat64(a.c, shape.as_ptr(), 1, one.as_mut_ptr(), 1) }, FMI3_ERROR);
    assert!(a.last_error().contains("hold 21 value(s) in all"), "{}", a.last_error());
}
