//! The FMI 2.0 co-simulation call-state table, as data: for each function, the
//! instance states in which it may be called (FMI 2.0.4 §4.2.4, "Calling sequence").

/// An instance's state in the FMI 2.0 co-simulation state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated = 0,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// After a successful fmi2DoStep (or fmi2ExitInitializationMode).
    StepComplete,
    /// Asynchronous step running (never entered: steps are synchronous).
    StepInProgress,
    /// fmi2DoStep returned fmi2Discard and the model asked to terminate (a model that
    /// stays at its communication point stays in `StepComplete`: `functions::do_step`).
    StepFailed,
    /// fmi2CancelStep was called (never entered).
    StepCanceled,
    /// After fmi2Terminate.
    Terminated,
    /// A function returned fmi2Error: only getters, state restore, reset and free.
    Error,
    /// A function returned fmi2Fatal: the instance is unusable (only free).
    Fatal,
}

/// A set of states.
pub type Mask = u16;

const fn bit(s: State) -> Mask {
    1 << s as u16
}

const INST: Mask = bit(State::Instantiated);
const INIT: Mask = bit(State::InitializationMode);
const DONE: Mask = bit(State::StepComplete);
const PROG: Mask = bit(State::StepInProgress);
const FAIL: Mask = bit(State::StepFailed);
const CANC: Mask = bit(State::StepCanceled);
const TERM: Mask = bit(State::Terminated);
const ERR: Mask = bit(State::Error);
const FATAL: Mask = bit(State::Fatal);

/// Every state but fatal and step-in-progress: where an FMU state may be saved/restored.
const SETTABLE: Mask = INST | INIT | DONE | FAIL | CANC | TERM | ERR;
/// Where values may be read.
const GETTABLE: Mask = INIT | DONE | FAIL | CANC | TERM | ERR;

/// The fmi2 functions that take an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Func {
    FreeInstance,
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    // model exchange only: never allowed in a co-simulation FMU
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

/// The table: function, its C name, the states it may be called in. Row `i` is
/// `Func` number `i` (checked by a test).
pub const TABLE: &[(Func, &str, Mask)] = &[
    (Func::FreeInstance, "fmi2FreeInstance", SETTABLE | PROG | FATAL),
    (Func::SetDebugLogging, "fmi2SetDebugLogging", SETTABLE | PROG),
    (Func::SetupExperiment, "fmi2SetupExperiment", INST),
    (Func::EnterInitializationMode, "fmi2EnterInitializationMode", INST),
    (Func::ExitInitializationMode, "fmi2ExitInitializationMode", INIT),
    (Func::Terminate, "fmi2Terminate", DONE | FAIL | CANC),
    (Func::Reset, "fmi2Reset", SETTABLE),
    (Func::GetReal, "fmi2GetReal", GETTABLE),
    (Func::GetInteger, "fmi2GetInteger", GETTABLE),
    (Func::GetBoolean, "fmi2GetBoolean", GETTABLE),
    (Func::GetString, "fmi2GetString", GETTABLE),
    (Func::SetReal, "fmi2SetReal", INST | INIT | DONE),
    (Func::SetInteger, "fmi2SetInteger", INST | INIT | DONE),
    (Func::SetBoolean, "fmi2SetBoolean", INST | INIT | DONE),
    (Func::SetString, "fmi2SetString", INST | INIT | DONE),
    (Func::GetFMUstate, "fmi2GetFMUstate", SETTABLE),
    (Func::SetFMUstate, "fmi2SetFMUstate", SETTABLE),
    (Func::FreeFMUstate, "fmi2FreeFMUstate", SETTABLE),
    (Func::SerializedFMUstateSize, "fmi2SerializedFMUstateSize", SETTABLE),
    (Func::SerializeFMUstate, "fmi2SerializeFMUstate", SETTABLE),
    (Func::DeSerializeFMUstate, "fmi2DeSerializeFMUstate", SETTABLE),
    (Func::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", GETTABLE),
    (Func::SetRealInputDerivatives, "fmi2SetRealInputDerivatives", INST | INIT | DONE),
    (Func::GetRealOutputDerivatives, "fmi2GetRealOutputDerivatives", DONE | FAIL | CANC | TERM | ERR),
    (Func::DoStep, "fmi2DoStep", DONE),
    (Func::CancelStep, "fmi2CancelStep", PROG),
    (Func::GetStatus, "fmi2GetStatus", DONE | PROG | FAIL | CANC | TERM),
    (Func::GetRealStatus, "fmi2GetRealStatus", DONE | PROG | FAIL | CANC | TERM),
    (Func::GetIntegerStatus, "fmi2GetIntegerStatus", DONE | PROG | FAIL | CANC | TERM),
    (Func::GetBooleanStatus, "fmi2GetBooleanStatus", DONE | PROG | FAIL | CANC | TERM),
    (Func::GetStringStatus, "fmi2GetStringStatus", DONE | PROG | FAIL | CANC | TERM),
    (Func::EnterEventMode, "fmi2EnterEventMode", 0),
    (Func::NewDiscreteStates, "fmi2NewDiscreteStates", 0),
    (Func::EnterContinuousTimeMode, "fmi2EnterContinuousTimeMode", 0),
    (Func::CompletedIntegratorStep, "fmi2CompletedIntegratorStep", 0),
    (Func::SetTime, "fmi2SetTime", 0),
    (Func::SetContinuousStates, "fmi2SetContinuousStates", 0),
    (Func::GetDerivatives, "fmi2GetDerivatives", 0),
    (Func::GetEventIndicators, "fmi2GetEventIndicators", 0),
    (Func::GetContinuousStates, "fmi2GetContinuousStates", 0),
    (Func::GetNominalsOfContinuousStates, "fmi2GetNominalsOfContinuousStates", 0),
];

impl Func {
    /// The C name.
    pub fn name(self) -> &'static str {
        TABLE[self as usize].1
    }
    /// The states it may be called in.
    pub fn allowed(self) -> Mask {
        TABLE[self as usize].2
    }
    /// True for the model-exchange-only functions.
    pub fn model_exchange_only(self) -> bool {
        self as usize >= Func::EnterEventMode as usize
    }
}

impl State {
    /// True if `f` may be called in this state.
    pub fn allows(self, f: Func) -> bool {
        f.allowed() & bit(self) != 0
    }
}

/// The names of the states in `mask` (for messages).
pub fn describe(mask: Mask) -> String {
    let all = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];
    let names: Vec<String> = all.iter().filter(|s| mask & bit(**s) != 0).map(|s| format!("{s:?}")).collect();
    if names.is_empty() { "none".into() } else { names.join(", ") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_rows_are_in_enum_order() {
        for (i, (f, name, _)) in TABLE.iter().enumerate() {
            assert_eq!(*f as usize, i, "row {i} ({name}) out of order");
            assert!(name.starts_with("fmi2"));
        }
        assert_eq!(TABLE.len(), Func::GetNominalsOfContinuousStates as usize + 1);
    }

    #[test]
    fn only_free_instance_is_allowed_when_fatal() {
        for (f, name, _) in TABLE {
            assert_eq!(State::Fatal.allows(*f), *f == Func::FreeInstance, "{name}");
        }
    }
}
