//! The generic fmi3 functions driven with a toy model: the entry guard's answers to a
//! panic (fmi3Fatal, then only fmi3FreeInstance), a discard (fmi3Discard, Step Mode
//! kept, `terminateSimulation` from the model), null pointers and logging, without
//! any physics.

use std::ffi::{CStr, c_void};
use std::ptr::{null, null_mut};

use super::functions as f;
use super::states::Func;
use super::types::*;
use crate::{Fmi3Slave, ModelError, Phase, Slave, ValueType};

/// A model with one Float64 output `x` (vr 1) that grows by h per step: a step of
/// h > 1 is discarded (and ends the run when h > 2), a step of h < 0 panics.
struct Toy {
    phase: Phase,
    t: f64,
    x: f64,
    stopped: bool,
}

impl Slave for Toy {
    fn guids() -> Vec<String> {
        vec!["{toy}".into()]
    }
    fn instantiate(guid: &str) -> Option<Self> {
        (guid == "{toy}").then_some(Toy { phase: Phase::Configuration, t: 0.0, x: 0.0, stopped: false })
    }
    fn reset(&mut self) {
        *self = Toy { phase: Phase::Configuration, t: 0.0, x: 0.0, stopped: false };
    }
    fn phase(&self) -> Phase {
        self.phase
    }
    fn time(&self) -> f64 {
        self.t
    }
    fn last_successful_time(&self) -> f64 {
        self.t
    }
    fn terminated(&self) -> bool {
        self.stopped
    }
    fn setup_experiment(&mut self, start: f64, _stop: Option<f64>) -> Result<(), ModelError> {
        self.t = start;
        Ok(())
    }
    fn enter_initialization(&mut self) -> Result<(), ModelError> {
        self.phase = Phase::Initialization;
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<(), ModelError> {
        self.phase = Phase::Simulation;
        Ok(())
    }
    fn get_real(&mut self, vr: u32) -> Result<f64, ModelError> {
        match vr {
            1 => Ok(self.x),
            _ => Err(ModelError::Invalid(format!("no Real {vr}"))),
        }
    }
    fn set_real(&mut self, vr: u32, _x: f64) -> Result<(), ModelError> {
        Err(ModelError::Invalid(format!("{vr} is read-only")))
    }
    fn get_integer(&mut self, vr: u32) -> Result<i32, ModelError> {
        Err(ModelError::Invalid(format!("no Integer {vr}")))
    }
    fn set_integer(&mut self, vr: u32, _x: i32) -> Result<(), ModelError> {
        Err(ModelError::Invalid(format!("no Integer {vr}")))
    }
    fn get_boolean(&mut self, vr: u32) -> Result<bool, ModelError> {
        Err(ModelError::Invalid(format!("no Boolean {vr}")))
    }
    fn set_boolean(&mut self, vr: u32, _x: bool) -> Result<(), ModelError> {
        Err(ModelError::Invalid(format!("no Boolean {vr}")))
    }
    fn get_string(&mut self, vr: u32) -> Result<String, ModelError> {
        Err(ModelError::Invalid(format!("no String {vr}")))
    }
    fn set_string(&mut self, vr: u32, _x: &str) -> Result<(), ModelError> {
        Err(ModelError::Invalid(format!("no String {vr}")))
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        assert!(h >= 0.0, "negative step {h}");
        if h > 1.0 {
            self.stopped = h > 2.0;
            return Err(ModelError::Discard(format!("step {h} too long")));
        }
        self.t = t + h;
        self.x += h;
        Ok(())
    }
    fn save(&self) -> Vec<u8> {
        fmi2_slave::state::seal(&self.x.to_le_bytes())
    }
    fn check_blob(blob: &[u8]) -> Result<(), ModelError> {
        fmi2_slave::state::unseal(blob).map(drop)
    }
    fn restore(&mut self, blob: &[u8]) -> Result<(), ModelError> {
        let p = fmi2_slave::state::unseal(blob)?;
        self.x = f64::from_le_bytes(p.try_into().map_err(|_| ModelError::Invalid("length".into()))?);
        Ok(())
    }
}

/// The toy's array output (vr 2): [x, 2x, 3x].
const TOY_ARRAY: u32 = 2;

impl Fmi3Slave for Toy {
    const TIME: u32 = 0;
    fn value_type(vr: u32) -> Option<ValueType> {
        (vr == 1 || vr == TOY_ARRAY).then_some(ValueType::Float64)
    }
    fn value_count(vr: u32) -> usize {
        if vr == TOY_ARRAY { 3 } else { 1 }
    }
    fn get_float64_array(&mut self, vr: u32, out: &mut [f64]) -> Result<(), ModelError> {
        if vr != TOY_ARRAY || out.len() != 3 {
            return Err(ModelError::Invalid(format!("no array {vr} of {} values", out.len())));
        }
        for (k, o) in out.iter_mut().enumerate() {
            *o = (k + 1) as f64 * self.x;
        }
        Ok(())
    }
}

type Log = Vec<(fmi3Status, String, String)>;

unsafe extern "C" fn logger(env: *mut c_void, status: fmi3Status, category: fmi3String, message: fmi3String) {
    // SAFETY: the tests pass a live `Log` and valid C strings.
    let log = unsafe { &mut *(env as *mut Log) };
    let s = |p| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    log.push((status, s(category), s(message)));
}

fn toy(log: &mut Log, logging_on: bool) -> fmi3Instance {
    let c = unsafe {
        f::instantiate_co_simulation::<Toy>(
            c"toy".as_ptr(),
            c"{toy}".as_ptr(),
            null(),
            false,
            logging_on,
            false,
            false,
            null(),
            0,
            log as *mut Log as *mut c_void,
            Some(logger),
            None,
        )
    };
    assert!(!c.is_null());
    unsafe {
        assert_eq!(f::enter_initialization_mode::<Toy>(c, false, 0.0, 0.0, false, 0.0), FMI3_OK);
        assert_eq!(f::exit_initialization_mode::<Toy>(c), FMI3_OK);
    }
    c
}

fn step(c: fmi3Instance, t: f64, h: f64) -> (fmi3Status, bool, f64) {
    let (mut e, mut term, mut early, mut last) = (true, true, true, f64::NAN);
    let s = unsafe { f::do_step::<Toy>(c, t, h, false, &mut e, &mut term, &mut early, &mut last) };
    (s, term, last)
}

#[test]
fn a_panic_is_fatal_and_leaves_only_free_instance() {
    let mut log = Log::new();
    let c = toy(&mut log, false);
    assert_eq!(step(c, 0.0, 0.5), (FMI3_OK, false, 0.5));
    assert_eq!(step(c, 0.5, -1.0).0, FMI3_FATAL);
    let last = log.last().unwrap();
    assert_eq!((last.0, last.1.as_str()), (FMI3_FATAL, "logStatusFatal"));
    assert!(last.2.contains("fmi3DoStep: internal error (panic): negative step -1"), "{}", last.2);
    assert_eq!(unsafe { f::reset::<Toy>(c) }, FMI3_ERROR);
    assert!(log.last().unwrap().2.contains("unusable after a fatal error"));
    let (vr, mut x) = ([1u32], [0.0]);
    assert_eq!(unsafe { f::get_float64::<Toy>(c, vr.as_ptr(), 1, x.as_mut_ptr(), 1) }, FMI3_ERROR);
    unsafe { f::free_instance::<Toy>(c) };
}

#[test]
fn a_discard_keeps_step_mode_and_reports_whether_the_model_can_go_on() {
    let mut log = Log::new();
    let c = toy(&mut log, false);
    assert_eq!(step(c, 0.0, 0.5), (FMI3_OK, false, 0.5));
    assert_eq!(step(c, 0.5, 1.5), (FMI3_DISCARD, false, 0.5));
    assert_eq!(log.last().unwrap().1, "logStatusDiscard", "a discard always comes with its reason");
    assert_eq!(step(c, 0.5, 0.25), (FMI3_OK, false, 0.75), "a shorter step goes on");
    assert_eq!(step(c, 0.75, 3.0), (FMI3_DISCARD, true, 0.75), "the model asks to stop");
    assert_eq!(unsafe { f::terminate::<Toy>(c) }, FMI3_OK);
    unsafe { f::free_instance::<Toy>(c) };
}

#[test]
fn null_pointers_are_errors_not_crashes() {
    let mut log = Log::new();
    let c = toy(&mut log, false);
    let (mut e, mut t, mut r) = (false, false, false);
    let s = unsafe { f::do_step::<Toy>(c, 0.0, 0.1, false, &mut e, &mut t, &mut r, null_mut()) };
    assert_eq!(s, FMI3_ERROR);
    assert!(log.last().unwrap().2.contains("lastSuccessfulTime is a null pointer"));
    assert_eq!(unsafe { f::reset::<Toy>(c) }, FMI3_OK);
    assert_eq!(unsafe { f::get_fmu_state::<Toy>(c, null_mut()) }, FMI3_ERROR);
    assert_eq!(unsafe { f::reset::<Toy>(null_mut()) }, FMI3_ERROR);
    unsafe { f::free_instance::<Toy>(c) };
}

#[test]
fn calls_are_logged_only_when_asked_for() {
    let mut log = Log::new();
    let c = toy(&mut log, false);
    step(c, 0.0, 0.1);
    assert!(log.is_empty(), "{log:?}");
    let cats = [c"logCalls".as_ptr()];
    assert_eq!(unsafe { f::set_debug_logging::<Toy>(c, true, 1, cats.as_ptr()) }, FMI3_OK);
    step(c, 0.1, 0.1);
    assert!(log.iter().any(|(_, cat, m)| cat == "logCalls" && m == "toy: fmi3DoStep"), "{log:?}");
    let bad = [c"logNothing".as_ptr()];
    assert_eq!(unsafe { f::set_debug_logging::<Toy>(c, true, 1, bad.as_ptr()) }, FMI3_ERROR);
    assert!(log.last().unwrap().2.contains("unknown log category `logNothing`"));
    unsafe { f::free_instance::<Toy>(c) };
}

#[test]
fn refused_functions_name_their_reason() {
    let mut log = Log::new();
    let c = toy(&mut log, false);
    assert_eq!(unsafe { f::refused::<Toy>(c, Func::SetTime) }, FMI3_ERROR);
    assert!(log.last().unwrap().2.contains("fmi3SetTime: not supported: this is a co-simulation FMU"));
    unsafe { f::free_instance::<Toy>(c) };
}

#[test]
fn get_float64_serializes_arrays_in_place_and_counts_their_values() {
    let mut log = Log::new();
    let c = toy(&mut log, false);
    assert_eq!(step(c, 0.0, 0.5), (FMI3_OK, false, 0.5));
    // time, the array, the scalar: 1 + 3 + 1 values, each array in its place.
    let vrs = [0u32, TOY_ARRAY, 1];
    let mut x = [f64::NAN; 5];
    assert_eq!(unsafe { f::get_float64::<Toy>(c, vrs.as_ptr(), 3, x.as_mut_ptr(), 5) }, FMI3_OK);
    assert_eq!(x, [0.5, 0.5, 1.0, 1.5, 0.5]);
    // nValues = nValueReferences is wrong with an array among them.
    assert_eq!(unsafe { f::get_float64::<Toy>(c, vrs.as_ptr(), 3, x.as_mut_ptr(), 3) }, FMI3_ERROR);
    assert!(log.last().unwrap().2.contains("hold 5 value(s) in all"), "{}", log.last().unwrap().2);
    assert_eq!(unsafe { f::reset::<Toy>(c) }, FMI3_OK);
    // An array is no settable scalar.
    let (a, v) = ([TOY_ARRAY], [1.0, 2.0, 3.0]);
    assert_eq!(unsafe { f::set_float64::<Toy>(c, a.as_ptr(), 1, v.as_ptr(), 3) }, FMI3_ERROR);
    assert!(log.last().unwrap().2.contains("is an array of 3 values"), "{}", log.last().unwrap().2);
    unsafe { f::free_instance::<Toy>(c) };
}
