//! The circuit FMU's safe model API: parameters, the input and the outputs by value
//! reference, a step that lands exactly on t + h, and the whole state as a checked
//! byte blob ([`fmi2_slave::state`]).
//!
//! # Time stepping
//! `do_step(t, h)` takes `n = ceil(h / Δt)` equal backward-Euler sub-steps of `h / n`
//! (Δt = `solver.time_step`) with `source_current` held, and sets the clock to
//! `t + h` exactly ([`flutter_physics::piezo::rectifier::Rectifier::step`]). `t` must
//! be the current time within [`COMMUNICATION_POINT_TOLERANCE`] (relative, at least
//! absolute near 0). The threshold load's switch is decided at the end of each
//! sub-step from the new storage voltage.
//!
//! # Bad input
//! Every Real is checked when it is set (finite, within its bounds, see
//! [`crate::variables::check_real`]); a rejected value is [`ModelError::Invalid`]
//! (fmi2Error) and changes nothing. Parameters are settable only before
//! `fmi2ExitInitializationMode`; `load.v_off < load.v_on` is checked there. A Newton
//! failure inside a step is [`ModelError::Discard`]: the state stays at the last
//! sub-step that converged and the model asks to terminate.
//!
//! # State
//! [`Model::save`] writes GUID, phase, parameters, input, clock, circuit state and
//! the energy counter as bit patterns; [`Model::restore`] builds a fresh model from
//! the blob, checks every value as a setter would, and replaces `self` only when
//! all of it is valid. A restored model continues bit-identically.

use crate::variables::{self, Access, Inputs, Outputs, Parameters, ValueReference, Variable};
use flutter_physics::config::StorageLoadKind;
use flutter_physics::piezo::rectifier::{Rectifier, RectifierState};
use fmi2_slave::state::{self, Reader, Writer};
pub use fmi2_slave::{ModelError, Phase};

/// Relative tolerance on the communication point of `do_step`.
pub const COMMUNICATION_POINT_TOLERANCE: f64 = 1e-9;
/// Most internal sub-steps one `do_step` may take.
pub const MAX_SUBSTEPS: f64 = 1e9;

/// The circuit model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    params: Parameters,
    inputs: Inputs,
    phase: Phase,
    start_time: f64,
    stop_time: Option<f64>,
    time: f64,
    last_successful_time: f64,
    terminated: bool,
    /// The circuit state (meaningful in [`Phase::Simulation`]; before, the initial
    /// state of the parameters is reported).
    state: RectifierState,
    /// ∫ V_st i_dc dt since the start \[J\].
    harvested_energy: f64,
}

impl Default for Model {
    fn default() -> Self {
        Self::new()
    }
}

fn invalid<T>(m: String) -> Result<T, ModelError> {
    Err(ModelError::Invalid(m))
}

impl Model {
    /// A model with every start value, in [`Phase::Configuration`].
    pub fn new() -> Self {
        Self {
            params: Parameters::default(),
            inputs: Inputs::default(),
            phase: Phase::Configuration,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            last_successful_time: 0.0,
            terminated: false,
            state: RectifierState::default(),
            harvested_energy: 0.0,
        }
    }

    /// The parameters.
    pub fn parameters(&self) -> &Parameters {
        &self.params
    }

    /// The circuit of the parameters.
    pub fn rectifier(&self) -> Rectifier {
        let p = &self.params;
        Rectifier {
            patch_capacitance: p.patch_capacitance,
            internal_resistance: p.internal_resistance,
            storage_capacitance: p.storage_capacitance,
            diode: p.diode(),
            load: p.load(),
        }
    }

    /// The state the parameters start from: V = 0, V_st = `storage.initial_voltage`,
    /// a threshold load on iff V_st starts above `load.v_on`.
    fn initial_state(&self) -> RectifierState {
        let v_st = self.params.initial_storage_voltage;
        let load_on = match self.params.load_kind {
            StorageLoadKind::Resistive => true,
            StorageLoadKind::Threshold => v_st > self.params.v_on,
        };
        RectifierState { v: 0.0, v_st, load_on }
    }

    /// The state the outputs report.
    fn current_state(&self) -> RectifierState {
        if self.phase == Phase::Simulation { self.state } else { self.initial_state() }
    }

    /// The outputs now.
    pub fn outputs(&self) -> Outputs {
        let s = self.current_state();
        let load = self.params.load();
        Outputs {
            terminal_voltage: s.v,
            storage_voltage: s.v_st,
            stored_energy: 0.5 * self.params.storage_capacitance * s.v_st * s.v_st,
            load_power: load.conductance(s.load_on) * s.v_st * s.v_st,
            load_on: s.load_on,
            harvested_energy: self.harvested_energy,
        }
    }

    fn variable(vr: ValueReference) -> Result<&'static Variable, ModelError> {
        variables::by_vr(vr).ok_or_else(|| ModelError::Invalid(format!("unknown value reference {vr}")))
    }

    fn check_parameter_phase(&self, v: &Variable) -> Result<(), ModelError> {
        if self.phase == Phase::Simulation {
            return invalid(format!(
                "`{}` is a fixed parameter: set it before fmi2ExitInitializationMode (or reset)",
                v.name
            ));
        }
        Ok(())
    }

    /// One Real by value reference.
    pub fn get_real(&self, vr: ValueReference) -> Result<f64, ModelError> {
        let v = Self::variable(vr)?;
        match v.access {
            Access::Real(get, _) => Ok(get(&self.params)),
            Access::Input(get, _) => Ok(get(&self.inputs)),
            Access::Output(get) => Ok(get(&self.outputs())),
            _ => invalid(format!("`{}` (value reference {vr}) is not a Real", v.name)),
        }
    }

    /// Sets one Real parameter or the input; a rejected value changes nothing.
    pub fn set_real(&mut self, vr: ValueReference, x: f64) -> Result<(), ModelError> {
        let v = Self::variable(vr)?;
        match v.access {
            Access::Real(_, set) => {
                self.check_parameter_phase(v)?;
                variables::check_real(v, x).map_err(ModelError::Invalid)?;
                set(&mut self.params, x);
                Ok(())
            }
            Access::Input(_, set) => {
                variables::check_real(v, x).map_err(ModelError::Invalid)?;
                set(&mut self.inputs, x);
                Ok(())
            }
            Access::Output(_) => invalid(format!("`{}` is an output: it cannot be set", v.name)),
            _ => invalid(format!("`{}` (value reference {vr}) is not a Real", v.name)),
        }
    }

    /// One Integer (the enumeration).
    pub fn get_integer(&self, vr: ValueReference) -> Result<i32, ModelError> {
        let v = Self::variable(vr)?;
        match v.access {
            Access::Enum(_, get, _) => Ok(get(&self.params)),
            _ => invalid(format!("`{}` (value reference {vr}) is not an Integer or Enumeration", v.name)),
        }
    }

    /// Sets the enumeration; values outside its items are rejected.
    pub fn set_integer(&mut self, vr: ValueReference, x: i32) -> Result<(), ModelError> {
        let v = Self::variable(vr)?;
        match v.access {
            Access::Enum(t, _, set) => {
                self.check_parameter_phase(v)?;
                if x < 1 || x > t.items.len() as i32 {
                    let items: Vec<String> =
                        t.items.iter().enumerate().map(|(i, (n, _))| format!("{} = {n}", i + 1)).collect();
                    return invalid(format!("`{}` = {x}: must be one of {}", v.name, items.join(", ")));
                }
                set(&mut self.params, x);
                Ok(())
            }
            _ => invalid(format!("`{}` (value reference {vr}) is not an Integer or Enumeration", v.name)),
        }
    }

    /// One Boolean (`load_on`).
    pub fn get_boolean(&self, vr: ValueReference) -> Result<bool, ModelError> {
        let v = Self::variable(vr)?;
        match v.access {
            Access::BooleanOutput(get) => Ok(get(&self.outputs())),
            _ => invalid(format!("`{}` (value reference {vr}) is not a Boolean", v.name)),
        }
    }

    /// Cross-checks the parameters cannot express singly.
    fn validate(&self) -> Result<(), ModelError> {
        let p = &self.params;
        for v in variables::VARIABLES {
            if let Access::Real(get, _) = v.access {
                variables::check_real(v, get(p)).map_err(ModelError::Invalid)?;
            }
        }
        if p.load_kind == StorageLoadKind::Threshold && p.v_off >= p.v_on {
            return invalid(format!(
                "load.v_off = {} V must be below load.v_on = {} V (the threshold load's hysteresis)",
                p.v_off, p.v_on
            ));
        }
        Ok(())
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<(), ModelError> {
        if !start_time.is_finite() || stop_time.is_some_and(|s| !(s.is_finite() && s >= start_time)) {
            return invalid(format!(
                "setup experiment: start time {start_time} s and stop time {stop_time:?} s must be finite, stop >= start"
            ));
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.time = start_time;
        self.last_successful_time = start_time;
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization(&mut self) -> Result<(), ModelError> {
        self.phase = Phase::Initialization;
        Ok(())
    }

    /// fmi2ExitInitializationMode: checks the parameters and sets the initial state.
    pub fn exit_initialization(&mut self) -> Result<(), ModelError> {
        self.validate()?;
        self.state = self.initial_state();
        self.time = self.start_time;
        self.last_successful_time = self.start_time;
        self.phase = Phase::Simulation;
        Ok(())
    }

    /// fmi2DoStep from `t` to `t + h`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        let n = self.check_step(t, h)?;
        let rectifier = self.rectifier();
        let dt = h / n as f64;
        let i_s = self.inputs.source_current;
        for k in 0..n {
            let tk = t + k as f64 * dt;
            match rectifier.step(&self.state, i_s, dt) {
                Ok((s, e, _)) => {
                    self.state = s;
                    self.harvested_energy += e.rectified;
                }
                Err(e) => {
                    self.time = tk;
                    self.last_successful_time = tk;
                    self.terminated = true;
                    return Err(ModelError::Discard(format!("at t = {tk} s (step of {dt} s): {e}")));
                }
            }
        }
        self.time = t + h;
        self.last_successful_time = self.time;
        Ok(())
    }

    /// The number of sub-steps of `do_step(t, h)`, once the arguments are checked.
    fn check_step(&self, t: f64, h: f64) -> Result<u64, ModelError> {
        if self.phase != Phase::Simulation {
            return invalid("do_step before initialization is complete".into());
        }
        if self.terminated {
            return invalid(format!(
                "the model asked to terminate at t = {} s; reset it or restore a saved state",
                self.time
            ));
        }
        if !(h.is_finite() && h > 0.0 && t + h > t) {
            return invalid(format!(
                "communication step size h = {h}: must be finite, > 0 and advance t = {t} s"
            ));
        }
        let tol = COMMUNICATION_POINT_TOLERANCE * self.time.abs().max(1.0);
        if !t.is_finite() || (t - self.time).abs() > tol {
            return invalid(format!(
                "communication point t = {t} s does not match the model time {} s",
                self.time
            ));
        }
        if let Some(stop) = self.stop_time
            && t + h > stop + COMMUNICATION_POINT_TOLERANCE * stop.abs().max(1.0)
        {
            return invalid(format!("step to t = {} s goes past the stop time {stop} s", t + h));
        }
        let n = ((h / self.params.time_step) - 1e-9).ceil().max(1.0);
        if n > MAX_SUBSTEPS {
            return invalid(format!(
                "h = {h} s needs {n:e} internal steps of solver.time_step = {} s (at most {MAX_SUBSTEPS:e})",
                self.params.time_step
            ));
        }
        Ok(n as u64)
    }

    /// The whole state as a checked blob.
    pub fn save(&self) -> Vec<u8> {
        let mut w = Writer::new();
        w.str(&variables::guid());
        w.u8(match self.phase {
            Phase::Configuration => 0,
            Phase::Initialization => 1,
            Phase::Simulation => 2,
        });
        for v in variables::VARIABLES {
            match v.access {
                Access::Real(get, _) => w.f64(get(&self.params)),
                Access::Enum(_, get, _) => w.i64(i64::from(get(&self.params))),
                Access::Input(get, _) => w.f64(get(&self.inputs)),
                Access::Output(_) | Access::BooleanOutput(_) => &mut w,
            };
        }
        w.f64(self.start_time).bool(self.stop_time.is_some()).f64(self.stop_time.unwrap_or(0.0));
        w.f64(self.time).f64(self.last_successful_time).bool(self.terminated);
        w.f64(self.state.v).f64(self.state.v_st).bool(self.state.load_on);
        w.f64(self.harvested_energy);
        state::seal(&w.buf)
    }

    /// Restores a blob of [`Model::save`]; on any error nothing changes.
    pub fn restore(&mut self, blob: &[u8]) -> Result<(), ModelError> {
        let mut r = Reader::new(state::unseal(blob)?);
        let guid = r.str()?;
        if guid != variables::guid() {
            return invalid(format!(
                "FMU state from another model (GUID {guid}, this is {})",
                variables::guid()
            ));
        }
        let mut m = Self::new();
        let phase = match r.u8()? {
            0 => Phase::Configuration,
            1 => Phase::Initialization,
            2 => Phase::Simulation,
            b => return invalid(format!("corrupted FMU state: phase {b}")),
        };
        for v in variables::VARIABLES {
            match v.access {
                Access::Real(..) | Access::Input(..) => m.set_real(v.vr, r.f64()?)?,
                Access::Enum(..) => {
                    let x = i32::try_from(r.i64()?).map_err(|_| {
                        ModelError::Invalid("corrupted FMU state: integer out of range".into())
                    })?;
                    m.set_integer(v.vr, x)?;
                }
                Access::Output(_) | Access::BooleanOutput(_) => {}
            }
        }
        m.start_time = r.f64()?;
        let has_stop = r.bool()?;
        let stop = r.f64()?;
        m.stop_time = has_stop.then_some(stop);
        m.time = r.f64()?;
        m.last_successful_time = r.f64()?;
        m.terminated = r.bool()?;
        m.state = RectifierState { v: r.f64()?, v_st: r.f64()?, load_on: r.bool()? };
        m.harvested_energy = r.f64()?;
        r.finish()?;
        let finite =
            [m.start_time, stop, m.time, m.last_successful_time, m.state.v, m.state.v_st, m.harvested_energy];
        if finite.iter().any(|x| !x.is_finite()) {
            return invalid("corrupted FMU state: a clock or circuit value is not finite".into());
        }
        if phase == Phase::Simulation {
            m.validate()?;
        }
        m.phase = phase;
        *self = m;
        Ok(())
    }
}

/// The FMI layer's view of the model.
impl fmi2_slave::Slave for Model {
    fn guids() -> Vec<String> {
        vec![variables::guid()]
    }
    fn instantiate(guid: &str) -> Option<Self> {
        (guid == variables::guid()).then(Model::new)
    }
    fn reset(&mut self) {
        *self = Model::new();
    }
    fn phase(&self) -> Phase {
        self.phase
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }
    fn terminated(&self) -> bool {
        self.terminated
    }
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<(), ModelError> {
        Model::setup_experiment(self, start_time, stop_time)
    }
    fn enter_initialization(&mut self) -> Result<(), ModelError> {
        Model::enter_initialization(self)
    }
    fn exit_initialization(&mut self) -> Result<(), ModelError> {
        Model::exit_initialization(self)
    }
    fn get_real(&mut self, vr: ValueReference) -> Result<f64, ModelError> {
        Model::get_real(self, vr)
    }
    fn set_real(&mut self, vr: ValueReference, x: f64) -> Result<(), ModelError> {
        Model::set_real(self, vr, x)
    }
    fn get_integer(&mut self, vr: ValueReference) -> Result<i32, ModelError> {
        Model::get_integer(self, vr)
    }
    fn set_integer(&mut self, vr: ValueReference, x: i32) -> Result<(), ModelError> {
        Model::set_integer(self, vr, x)
    }
    fn get_boolean(&mut self, vr: ValueReference) -> Result<bool, ModelError> {
        Model::get_boolean(self, vr)
    }
    fn set_boolean(&mut self, vr: ValueReference, _x: bool) -> Result<(), ModelError> {
        invalid(format!("value reference {vr}: the circuit has no settable Boolean"))
    }
    fn get_string(&mut self, vr: ValueReference) -> Result<String, ModelError> {
        invalid(format!("value reference {vr}: the circuit has no String variables"))
    }
    fn set_string(&mut self, vr: ValueReference, _x: &str) -> Result<(), ModelError> {
        invalid(format!("value reference {vr}: the circuit has no String variables"))
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        Model::do_step(self, t, h)
    }
    fn save(&self) -> Vec<u8> {
        Model::save(self)
    }
    fn check_blob(blob: &[u8]) -> Result<(), ModelError> {
        state::unseal(blob).map(|_| ())
    }
    fn restore(&mut self, blob: &[u8]) -> Result<(), ModelError> {
        Model::restore(self, blob)
    }
}

#[cfg(test)]
mod tests;
