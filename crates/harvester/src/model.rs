//! The safe model API the FMI layer talks to: parameters, inputs and outputs by value
//! reference, a co-simulation step that lands exactly on t + h, running output
//! statistics, and the whole state as a checked byte blob.
//!
//! The physics sits behind the [`Physics`] trait; the FMU uses one concrete type,
//! [`ActivePhysics`]: the coupled ANCF + UVLM + piezo harvester
//! ([`flutter_physics::coupled::harvester::Harvester`]) or, with `solver.model =
//! reduced`, its reduced-order model ([`flutter_physics::rom`], [`crate::ReducedHarvester`]).
//!
//! # Time stepping
//! `do_step(t, h)` takes `n = ceil(h / Δt)` equal sub-steps of `h / n`
//! (Δt = `solver.time_step`), inputs held over the step, and sets the clock to
//! `t + h` exactly. `t` must equal the current time within
//! [`COMMUNICATION_POINT_TOLERANCE`] (relative, at least absolute 1e-9 s near 0);
//! `h` must be at least [`MIN_STEP_FRACTION`] × Δt and advance the clock.
//!
//! A `do_step` that fails ([`ModelError::Discard`] from the physics or for
//! non-finite outputs, or an error) leaves the whole model as it was at `t`: the
//! physics is put back from a checkpoint taken at the step's start
//! ([`Physics::checkpoint`]), and the statistics, the `source_current` output, the
//! output snapshot and the clock are the step start's. So
//! [`Model::last_successful_time`] is `t`, the model never asks to terminate, and a
//! `do_step(t, h')` with a smaller `h'` continues exactly as if the failed step had
//! never been tried.
//!
//! # Parameters and presets
//! A model is one FMU variant ([`Variant`]: the preset whose values its model
//! description holds as start values), chosen by the GUID at fmi2Instantiate. The
//! effective configuration is the `preset`'s base with every override applied on top,
//! in value-reference order, so the order of the importer's calls (fmpy sets Reals
//! before Strings) does not matter.
//!
//! The rule that keeps presets unambiguous when an importer writes every start
//! value: **a parameter written with exactly its start value** (the same double,
//! integer or boolean as in this variant's model description) **is not an override**:
//! it leaves the selected preset's value in place (and withdraws an earlier override
//! of it). Any other value overrides the preset's. So writing every start value and
//! then `preset = fast` gives `fast`, whatever the order; to run a preset with a
//! parameter at the value that is this FMU's start value, use that preset's FMU
//! (`FlutterHarvester_fast.fmu`, …) and change the parameter there.
//!
//! # State
//! [`Model::save`] returns parameters, inputs, clock, statistics and the physics'
//! own blob ([`Physics::save`]) behind a header with magic, format version, payload
//! length and an FNV-1a checksum ([`state`]); [`Model::restore`] checks it all and
//! changes nothing unless the whole blob is valid. A restored model continues
//! bit-identically.
//!
//! # Threads
//! The physics is built, stepped and restored on the instance's own worker threads
//! ([`workers`], `solver.threads`), never on the importer's thread and never on a
//! pool that outlives the instance; the instantaneous outputs are read on the
//! caller's thread. Results are bit-identical for any thread count.
//!
//! One exception, the steps of the reduced model (`solver.model = reduced`,
//! [`Physics::on_caller_thread`]): a few hundred floating-point operations per step,
//! no linear algebra, no thread-locals, no threads, where the hand-off to a worker
//! and back would cost more than the step itself. They run on the caller's thread;
//! building and restoring it still run on the workers.

use crate::variables::{self, Access, Parameters, ValueReference, Variable, Variant};
use flutter_physics::config::HarvesterConfig;
use flutter_physics::coupled::monitor::WindowMonitor;
pub use fmi2_slave::{ModelError, Note, Phase};

/// The state blob's encoding, shared by every FMU of the project.
pub use fmi2_slave::state;
pub mod workers;

use state::{Reader, Writer};
use workers::Workers;

/// The physics the FMU exports: the coupled harvester or its reduced-order model, as
/// `solver.model` selects (behind [`Physics`] in `crate::adapter`).
pub type ActivePhysics = crate::HarvesterPhysics;

/// The inputs whose values at initialization are part of the physics' configuration
/// ([`Physics::new`] takes them as `fluid.flow_speed` and
/// `circuit.load_resistance`): in initialization mode every output depends on them.
pub const BUILD_INPUTS: &[&str] = &["flow_speed", "load_resistance"];

/// Relative tolerance on the communication point of `do_step`.
pub const COMMUNICATION_POINT_TOLERANCE: f64 = 1e-9;

/// Smallest communication step, as a fraction of `solver.time_step`: the implicit
/// integrator scales with 1/Δt², which underflows or overflows for steps many orders
/// below the internal one (a subnormal h reached the physics as a zero step).
pub const MIN_STEP_FRACTION: f64 = 1e-9;

/// The inputs, held constant over a communication step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    /// Flow speed U \[m/s\] (≥ 0).
    pub flow_speed: f64,
    /// Load resistance R \[Ω\] (> 0); unused when `circuit.external`.
    pub load_resistance: f64,
    /// Terminal voltage \[V\] imposed by the external circuit on the Norton port, held
    /// over the step; used when `circuit.external`.
    pub terminal_voltage: f64,
}

impl Inputs {
    /// The start values: `fluid.flow_speed`, `circuit.load_resistance`, 0 V.
    pub fn from_config(config: &HarvesterConfig) -> Self {
        Self {
            flow_speed: config.fluid.flow_speed,
            load_resistance: config.circuit.load_resistance,
            terminal_voltage: 0.0,
        }
    }
}

/// Number of stations of the `beam_shape` output (FMI 3.0 only): s_i = L·i/20,
/// i = 0..=20, L = `beam.length`, from the root to the tip.
pub const BEAM_SHAPE_STATIONS: usize = 21;

/// The station s_i = L·(i/20) \[m\] of `beam_shape` element i on a beam of length
/// `length` (the last one is `length` itself, bit for bit; the physics takes the
/// last value where it takes `tip_displacement`).
pub fn beam_shape_station(length: f64, i: usize) -> f64 {
    length * (i as f64 / (BEAM_SHAPE_STATIONS - 1) as f64)
}

/// The `beam_shape` output from the physics' displacement at a station: `w(Some(s))`
/// at the interior stations, `w(None)` (the tip, where the physics takes
/// `tip_displacement`) at the last.
pub(crate) fn beam_shape(length: f64, w: impl Fn(Option<f64>) -> f64) -> [f64; BEAM_SHAPE_STATIONS] {
    std::array::from_fn(|i| w((i + 1 < BEAM_SHAPE_STATIONS).then(|| beam_shape_station(length, i))))
}

/// What the physics reports about its current state (given the current inputs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Snapshot {
    /// Tip displacement in z \[m\].
    pub tip_displacement: f64,
    /// Transverse (z) displacement of the beam's neutral axis at `probe.position`
    /// \[m\] (the tip when it is not set: then `tip_displacement` bit for bit).
    pub probe_displacement: f64,
    /// Transverse (z) displacement \[m\] at the stations
    /// [`beam_shape_station`]`(L, i)`, root to tip.
    pub beam_shape: [f64; BEAM_SHAPE_STATIONS],
    /// Tip velocity in z \[m/s\].
    pub tip_velocity: f64,
    /// Voltage across the patch \[V\] (the terminal voltage when `circuit.external`).
    pub voltage: f64,
    /// Current through the load R, or (`circuit.external`) the Norton source current
    /// of the last internal step \[A\].
    pub current: f64,
    /// Mean source current of the patch's Norton equivalent over the last internal
    /// step, −C^S ΔV_p/Δt \[A\] (any circuit; 0 before the first step).
    pub source_current: f64,
    /// Resultant aerodynamic force in z \[N\].
    pub lift: f64,
    /// Largest absolute axial strain in the piezoelectric layer \[-\].
    pub piezo_strain_max: f64,
    /// The rectifier's storage voltage V_st \[V\] (`circuit.kind = rectifier`; else 0).
    pub storage_voltage: f64,
    /// The rectifier's stored energy C_st V_st²/2 \[J\] (else 0).
    pub stored_energy: f64,
    /// The energy the rectifier's bridge delivered to the storage node since the
    /// start, ∫ V_st i_dc dt \[J\] (else 0).
    pub rectified_energy: f64,
}

/// The FMU's outputs: the physics' [`Snapshot`] plus what the model derives from it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    /// See [`Snapshot::tip_displacement`].
    pub tip_displacement: f64,
    /// See [`Snapshot::probe_displacement`].
    pub probe_displacement: f64,
    /// See [`Snapshot::beam_shape`] (an FMI 3.0 array output only).
    pub beam_shape: [f64; BEAM_SHAPE_STATIONS],
    /// See [`Snapshot::tip_velocity`].
    pub tip_velocity: f64,
    /// See [`Snapshot::voltage`].
    pub voltage: f64,
    /// Current through the load R; with the Norton port (`circuit.external`) the
    /// source current, as `source_current` \[A\].
    pub current: f64,
    /// The Norton source current averaged over the last communication step,
    /// −C^S (V_p(t + h) − V_p(t))/h \[A\]: its integral over the steps is the source
    /// charge, for any number of internal steps (0 before the first step).
    pub source_current: f64,
    /// voltage × current \[W\].
    pub power: f64,
    /// ∫ power dt since the start \[J\]: trapezoidal over the internal sub-steps; with
    /// the Norton port the source's exact work at the held voltage, Σ h V i_s.
    pub harvested_energy: f64,
    /// RMS voltage \[V\] over the whole periods of the tip displacement in the
    /// trailing `statistics.window` (the whole window before two periods fit), from
    /// the internal sub-steps' samples.
    pub rms_voltage: f64,
    /// Mean power \[W\], over the same interval as `rms_voltage`.
    pub mean_power: f64,
    /// Oscillation frequency \[Hz\] of the tip displacement: its whole periods in the
    /// trailing `statistics.window` over their duration ([`flutter_physics::signal`]);
    /// 0 before two periods fit.
    pub frequency: f64,
    /// See [`Snapshot::lift`].
    pub lift: f64,
    /// See [`Snapshot::piezo_strain_max`].
    pub piezo_strain_max: f64,
    /// RMS tip displacement \[m\], over the same interval as `rms_voltage`.
    pub rms_tip_displacement: f64,
    /// See [`Snapshot::storage_voltage`].
    pub storage_voltage: f64,
    /// See [`Snapshot::stored_energy`].
    pub stored_energy: f64,
    /// See [`Snapshot::rectified_energy`].
    pub rectified_energy: f64,
}

impl Outputs {
    /// The outputs of the instantaneous state `s` with the harvested `energy`, the
    /// trailing-window statistics `window` and the Norton port's step-mean
    /// `source_current` (which is also the `current` when `norton`: the port's
    /// current for the whole communication step).
    fn of(s: &Snapshot, energy: f64, window: WindowStatistics, source_current: f64, norton: bool) -> Self {
        let current = if norton { source_current } else { s.current };
        Outputs {
            tip_displacement: s.tip_displacement,
            probe_displacement: s.probe_displacement,
            beam_shape: s.beam_shape,
            tip_velocity: s.tip_velocity,
            voltage: s.voltage,
            current,
            source_current,
            power: s.voltage * current,
            harvested_energy: energy,
            rms_voltage: window.rms_voltage,
            mean_power: window.mean_power,
            frequency: window.frequency,
            lift: s.lift,
            piezo_strain_max: s.piezo_strain_max,
            rms_tip_displacement: window.rms_tip_displacement,
            storage_voltage: s.storage_voltage,
            stored_energy: s.stored_energy,
            rectified_energy: s.rectified_energy,
        }
    }

    /// Whether every output is finite: [`Outputs::non_finite`] is empty. Checked after
    /// every internal step, so without the variables table; the destructuring names
    /// every field (a new output does not compile until it is checked here too).
    fn all_finite(&self) -> bool {
        let Outputs {
            tip_displacement,
            probe_displacement,
            beam_shape,
            tip_velocity,
            voltage,
            current,
            source_current,
            power,
            harvested_energy,
            rms_voltage,
            mean_power,
            frequency,
            lift,
            piezo_strain_max,
            rms_tip_displacement,
            storage_voltage,
            stored_energy,
            rectified_energy,
        } = *self;
        [
            tip_displacement,
            probe_displacement,
            tip_velocity,
            voltage,
            current,
            source_current,
            power,
            harvested_energy,
            rms_voltage,
            mean_power,
            frequency,
            lift,
            piezo_strain_max,
            rms_tip_displacement,
            storage_voltage,
            stored_energy,
            rectified_energy,
        ]
        .iter()
        .chain(beam_shape.iter())
        .all(|x| x.is_finite())
    }

    /// The names of the outputs that are not finite numbers (empty: all finite),
    /// the array outputs included.
    pub fn non_finite(&self) -> Vec<&'static str> {
        let scalars = variables::VARIABLES.iter().filter_map(|v| match v.access {
            Access::Output(get, _) if !get(self).is_finite() => Some(v.name),
            _ => None,
        });
        let arrays =
            variables::ARRAYS.iter().filter(|a| !(a.get)(self).iter().all(|x| x.is_finite())).map(|a| a.name);
        scalars.chain(arrays).collect()
    }
}

/// The coupled physics behind the FMU.
///
/// Contract (what the FMI layer and its tests rely on):
/// - deterministic: the same config, inputs and steps give bit-identical states;
/// - `save`/`restore` round-trip the whole dynamic state bit-exactly (a restored
///   object continues exactly as the saved one would), and `restore` rejects bytes
///   it did not write with [`ModelError::Invalid`], never panics;
/// - `step` returns [`ModelError::Discard`] when it cannot go on (solver failure,
///   leaving its validity range);
/// - `rollback` of a `checkpoint` puts the dynamic state back exactly: continuing
///   from it is bit-identical to continuing from where the checkpoint was taken;
/// - `Clone + Send`: instances live on any thread; no global mutable state.
pub trait Physics: Clone + Send + 'static {
    /// Builds mesh, lattice and the initial state at t = 0. `config.fluid.flow_speed`
    /// and `config.circuit.load_resistance` hold the inputs' values at initialization.
    /// Invalid parameter combinations are [`ModelError::Invalid`].
    fn new(config: &HarvesterConfig) -> Result<Self, ModelError>;
    /// One internal step from `t` to `t + dt`, inputs held.
    fn step(&mut self, inputs: &Inputs, t: f64, dt: f64) -> Result<(), ModelError>;
    /// The instantaneous outputs of the current state, with the current inputs, the
    /// beam's displacement at station `probe` \[m along the undeformed beam\]
    /// (`None`: the tip; the model checked that it lies on the beam). Called after
    /// every internal step (for the running statistics): keep it cheap, e.g. return
    /// quantities computed during `step`.
    fn snapshot(&self, inputs: &Inputs, probe: Option<f64>) -> Snapshot;
    /// What [`Physics::rollback`] needs to put the dynamic state back: the state,
    /// not the caches derived from it.
    type Checkpoint: Send;
    /// The dynamic state now. Taken at the start of every communication step (so
    /// that a failed step can be undone): keep it cheap, e.g. a clone of the state
    /// without serialising it.
    fn checkpoint(&self) -> Self::Checkpoint;
    /// Puts back a checkpoint taken from this object (of this configuration).
    fn rollback(&mut self, checkpoint: Self::Checkpoint) -> Result<(), ModelError>;
    /// The whole dynamic state, bit-exact.
    fn save(&self) -> Vec<u8>;
    /// Restores a state written by [`Physics::save`] of an object built with the same
    /// config.
    fn restore(&mut self, bytes: &[u8]) -> Result<(), ModelError>;
    /// Messages for the importer's log since the last call (e.g. the reduced model's
    /// provenance and its range messages); the model forwards them
    /// ([`Model::take_notes`]). None by default.
    fn take_notes(&mut self) -> Vec<Note> {
        Vec::new()
    }
    /// Whether the steps run on the caller's thread instead of the instance's workers
    /// (see the module docs, "Threads"): only for physics that does no linear algebra
    /// with thread-local scratch and starts no threads. False by default.
    fn on_caller_thread(&self) -> bool {
        false
    }
}

/// Most samples a statistics monitor stores (per signal): the window is sampled at
/// least every `statistics.window / MAX_WINDOW_SAMPLES`, so memory and the state
/// blob stay bounded (~480 kB for the three monitors) whatever the window and step.
/// At the default window (0.5 s) that spacing is 50 µs: every internal step of
/// Δt ≥ 50 µs is kept.
pub const MAX_WINDOW_SAMPLES: usize = 10_000;

/// The model at the start of a communication step (`C`: the physics' checkpoint),
/// put back when the step fails. The statistics' monitors are not copied: they are
/// marked and their changes undone ([`WindowMonitor::mark`]), O(1) per internal step
/// whatever the window holds.
struct StepStart<C> {
    physics: C,
    energy: f64,
    last_power: f64,
    snapshot: Option<Snapshot>,
}

/// The outputs derived from the statistics' monitors (the trailing-window statistics), computed
/// only when one of them is read.
pub const WINDOW_OUTPUTS: &[&str] = &["frequency", "rms_tip_displacement", "rms_voltage", "mean_power"];

/// Running statistics over the internal sub-steps (part of the state).
///
/// `frequency`, `rms_tip_displacement`, `rms_voltage` and `mean_power` are taken over
/// the whole periods of the tip displacement in the trailing `statistics.window`
/// ([`flutter_physics::signal`]: upward crossings of its window mean through a
/// hysteresis band), or over the whole window before two periods fit, from
/// trailing-window monitors ([`WindowMonitor`]) of the three signals. They are a pure
/// function of the monitors, derived when read ([`Statistics::window`]) and cached
/// until the next sample: a window of 10 000 samples is scanned once per read, not
/// at every internal step.
#[derive(Clone, Debug)]
struct Statistics {
    energy: f64,
    last_power: f64,
    tip: WindowMonitor,
    voltage: WindowMonitor,
    power: WindowMonitor,
    /// [`Statistics::window`] of the current samples, once computed (derived: not
    /// saved, not compared).
    window: Option<WindowStatistics>,
}

impl PartialEq for Statistics {
    fn eq(&self, other: &Self) -> bool {
        (self.energy, self.last_power) == (other.energy, other.last_power)
            && (&self.tip, &self.voltage, &self.power) == (&other.tip, &other.voltage, &other.power)
    }
}

/// The trailing-window outputs (see [`Statistics`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct WindowStatistics {
    frequency: f64,
    rms_tip_displacement: f64,
    rms_voltage: f64,
    mean_power: f64,
}

/// Largest magnitude of a monitored sample's square (tip displacement, voltage) and
/// of the power: below it every [`WindowStatistics`] value is finite (a time mean
/// of values of at most this magnitude, its square root, or whole periods over
/// their finite duration), so they need no check of their own after each step.
const SAMPLE_BOUND: f64 = 1e300;

impl Statistics {
    fn new(window: f64) -> Self {
        let monitor = || WindowMonitor::bounded(window, MAX_WINDOW_SAMPLES);
        Self {
            energy: 0.0,
            last_power: 0.0,
            tip: monitor(),
            voltage: monitor(),
            power: monitor(),
            window: None,
        }
    }

    /// The first sample, at the start time.
    fn start(&mut self, t: f64, s: &Snapshot) {
        self.last_power = s.voltage * s.current;
        self.push(t, s);
    }

    /// Adds the internal step ending at `t_end`. `norton`: the power is the Norton
    /// source's at the voltage held over the step with the step's mean current, so
    /// power·dt is its work exactly; otherwise the energy is integrated by the
    /// trapezoidal rule between the step's ends.
    fn update(&mut self, t_end: f64, dt: f64, s: &Snapshot, norton: bool) {
        let power = s.voltage * s.current;
        self.energy += if norton { power * dt } else { 0.5 * (self.last_power + power) * dt };
        self.last_power = power;
        self.push(t_end, s);
    }

    /// Whether the samples of `s` keep the window statistics finite ([`SAMPLE_BOUND`]).
    fn bounded(s: &Snapshot) -> bool {
        let b = |x: f64| x.abs() < SAMPLE_BOUND;
        b(s.tip_displacement * s.tip_displacement) && b(s.voltage * s.voltage) && b(s.voltage * s.current)
    }

    fn push(&mut self, t: f64, s: &Snapshot) {
        self.tip.push(t, s.tip_displacement);
        self.voltage.push(t, s.voltage);
        self.power.push(t, s.voltage * s.current);
        self.window = None;
    }

    /// Marks the monitors (the start of a communication step) and returns what else
    /// [`Statistics::undo`] needs.
    fn mark(&mut self) -> (f64, f64) {
        for m in [&mut self.tip, &mut self.voltage, &mut self.power] {
            m.mark();
        }
        (self.energy, self.last_power)
    }

    /// Back to the last [`Statistics::mark`], whose values it returned.
    fn undo(&mut self, (energy, last_power): (f64, f64)) {
        for m in [&mut self.tip, &mut self.voltage, &mut self.power] {
            m.undo();
        }
        self.energy = energy;
        self.last_power = last_power;
        self.window = None;
    }

    /// The window statistics of the current samples (computed on the first read
    /// after a sample).
    fn window(&mut self) -> WindowStatistics {
        if let Some(w) = self.window {
            return w;
        }
        let periods = self.tip.whole_periods();
        let interval = self.tip.interval_of(periods);
        let w = WindowStatistics {
            frequency: periods.map_or(0.0, |p| p.frequency()),
            rms_tip_displacement: self.tip.rms_over(interval),
            rms_voltage: self.voltage.rms_over(interval),
            mean_power: self.power.mean_over(interval),
        };
        self.window = Some(w);
        w
    }

    fn write(&self, w: &mut Writer) {
        w.f64(self.energy).f64(self.last_power);
        // postcard stores every f64 as its little-endian bit pattern: bit-exact.
        for m in [&self.tip, &self.voltage, &self.power] {
            w.bytes(&postcard::to_allocvec(m).expect("postcard serialises plain data"));
        }
    }

    fn read(r: &mut Reader<'_>) -> Result<Self, ModelError> {
        let monitor = |r: &mut Reader<'_>| -> Result<WindowMonitor, ModelError> {
            postcard::from_bytes(r.bytes()?)
                .map_err(|e| ModelError::Invalid(format!("corrupted FMU state: statistics monitor: {e}")))
        };
        Ok(Self {
            energy: r.f64()?,
            last_power: r.f64()?,
            tip: monitor(r)?,
            voltage: monitor(r)?,
            power: monitor(r)?,
            window: None,
        })
    }
}

/// A value of any FMI base type.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// fmi2Real.
    Real(f64),
    /// fmi2Integer (and enumerations).
    Integer(i32),
    /// fmi2Boolean.
    Boolean(bool),
    /// fmi2String.
    String(String),
}

/// The model: parameters, inputs, clock, statistics and the physics.
#[derive(Clone, Debug)]
pub struct Model<P: Physics = ActivePhysics> {
    /// The FMU this model is: its start values and GUID.
    variant: &'static Variant,
    params: Parameters,
    /// Parameters set to values other than their start values, sorted by value
    /// reference (the `preset` excluded).
    overrides: Vec<(ValueReference, Value)>,
    inputs: Inputs,
    /// The inputs when the physics was built (part of its configuration).
    init_inputs: Inputs,
    phase: Phase,
    start_time: f64,
    stop_time: Option<f64>,
    time: f64,
    last_successful_time: f64,
    stats: Statistics,
    /// The `source_current` output: the Norton source current averaged over the last
    /// communication step \[A\] (part of the state).
    source_current: f64,
    physics: Option<P>,
    /// The physics' [`Snapshot`] for the current state and inputs (not part of the
    /// state: recomputed on demand after a step, an input change or a restore).
    snapshot: Option<Snapshot>,
    /// The worker threads the physics runs on (not part of the state).
    workers: Workers,
}

impl<P: Physics> Default for Model<P> {
    fn default() -> Self {
        Self::new()
    }
}

impl<P: Physics> Model<P> {
    /// The generic FMU's model (the paper's start values), in [`Phase::Configuration`].
    pub fn new() -> Self {
        Self::of(variables::generic())
    }

    /// The model of FMU `variant` with all its start values, in [`Phase::Configuration`].
    pub fn of(variant: &'static Variant) -> Self {
        let params = variant.parameters();
        let inputs = variant.inputs();
        let stats = Statistics::new(params.statistics_window);
        Self {
            variant,
            params,
            overrides: Vec::new(),
            inputs,
            init_inputs: inputs,
            phase: Phase::Configuration,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            last_successful_time: 0.0,
            stats,
            source_current: 0.0,
            physics: None,
            snapshot: None,
            workers: Workers::default(),
        }
    }

    /// Back to the start values (fmi2Reset); the worker threads are kept.
    pub fn reset(&mut self) {
        let workers = std::mem::take(&mut self.workers);
        *self = Self::of(self.variant);
        self.workers = workers;
    }

    /// The FMU variant this model is.
    pub fn variant(&self) -> &'static Variant {
        self.variant
    }

    /// The life-cycle phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The current time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The last communication point a `do_step` reached \[s\] (a failed step
    /// leaves the model at its start: see the module docs).
    pub fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    /// Whether the model asks to stop: never, since a failed step leaves it at its
    /// last communication point, from which a smaller step can go on.
    pub fn terminated(&self) -> bool {
        false
    }

    /// The effective parameters.
    pub fn parameters(&self) -> &Parameters {
        &self.params
    }

    /// The current inputs.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// fmi2SetupExperiment: start time and optional stop time.
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<(), ModelError> {
        if self.phase != Phase::Configuration {
            return Err(ModelError::Invalid("the experiment is set up before initialization".into()));
        }
        if !start_time.is_finite() {
            return Err(ModelError::Invalid(format!("start time {start_time} is not finite")));
        }
        if let Some(stop) = stop_time {
            if stop.is_nan() || stop < start_time {
                return Err(ModelError::Invalid(format!(
                    "stop time {stop} is before the start time {start_time}"
                )));
            }
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.time = start_time;
        self.last_successful_time = start_time;
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization(&mut self) -> Result<(), ModelError> {
        if self.phase != Phase::Configuration {
            return Err(ModelError::Invalid("already initialized".into()));
        }
        self.phase = Phase::Initialization;
        self.time = self.start_time;
        Ok(())
    }

    /// fmi2ExitInitializationMode: builds the physics from the final parameters.
    pub fn exit_initialization(&mut self) -> Result<(), ModelError> {
        if self.phase != Phase::Initialization {
            return Err(ModelError::Invalid("not in initialization mode".into()));
        }
        self.ensure_physics()?;
        self.phase = Phase::Simulation;
        Ok(())
    }

    fn physics_config(&self, inputs: &Inputs) -> HarvesterConfig {
        let mut c = self.params.config.clone();
        c.fluid.flow_speed = inputs.flow_speed;
        c.circuit.load_resistance = inputs.load_resistance;
        c
    }

    /// Runs `f` on the instance's worker threads ([`workers`]), `solver.threads` of them.
    fn on_workers<R: Send>(&mut self, f: impl FnOnce(&mut Self) -> R + Send) -> Result<R, ModelError> {
        let mut workers = std::mem::take(&mut self.workers);
        let result = workers.run(workers::thread_count(self.params.threads), || f(self));
        self.workers = workers;
        result
    }

    fn ensure_physics(&mut self) -> Result<&mut P, ModelError> {
        if self.physics.is_none() {
            validate_config(&self.params.config)?;
            validate_probe(&self.params)?;
            let config = self.physics_config(&self.inputs);
            let p = self.on_workers(|_| P::new(&config))??;
            self.init_inputs = self.inputs;
            let s = p.snapshot(&self.inputs, self.params.probe_position);
            let mut stats = Statistics::new(self.params.statistics_window);
            stats.start(self.time, &s);
            let window = stats.window();
            let bad = Outputs::of(&s, stats.energy, window, 0.0, false).non_finite();
            if !bad.is_empty() {
                return Err(ModelError::Invalid(format!(
                    "the initial state has non-finite outputs ({}): check the parameters of the initial condition \
                     and the geometry",
                    bad.join(", ")
                )));
            }
            self.stats = stats;
            self.source_current = 0.0;
            self.physics = Some(p);
        }
        Ok(self.physics.as_mut().expect("just built"))
    }

    fn variable(vr: ValueReference) -> Result<&'static Variable, ModelError> {
        variables::by_vr(vr).ok_or_else(|| ModelError::Invalid(format!("unknown value reference {vr}")))
    }

    fn type_error(v: &Variable, wanted: &str) -> ModelError {
        ModelError::Invalid(format!("`{}` (vr {}) is not {wanted} but {:?}", v.name, v.vr, v.base_type()))
    }

    fn check_settable(&self, v: &Variable) -> Result<(), ModelError> {
        match v.access {
            Access::Output(..) => {
                Err(ModelError::Invalid(format!("`{}` is an output: it cannot be set", v.name)))
            }
            Access::Input(..) => Ok(()),
            Access::Calculated(_) => Err(ModelError::Invalid(format!(
                "`{}` is a calculated parameter (a function of the parameters): it cannot be set",
                v.name
            ))),
            _ if self.phase == Phase::Simulation => Err(ModelError::Invalid(format!(
                "`{}` is a fixed parameter: it can be set only before or during initialization",
                v.name
            ))),
            _ => Ok(()),
        }
    }

    fn check_range(v: &Variable, x: f64) -> Result<(), ModelError> {
        // formatted only for a message: set_real calls this at every communication step
        let unit = || v.unit.map(|u| format!(" {u}")).unwrap_or_default();
        if !x.is_finite() {
            return Err(ModelError::Invalid(format!("`{}` = {x}: not a finite number", v.name)));
        }
        if let Some(min) = v.min.filter(|m| x < *m) {
            let unit = unit();
            return Err(ModelError::Invalid(format!(
                "`{}` = {x}{unit} is below its minimum {min}{unit}",
                v.name
            )));
        }
        if let Some(max) = v.max.filter(|m| x > *m) {
            let unit = unit();
            return Err(ModelError::Invalid(format!(
                "`{}` = {x}{unit} is above its maximum {max}{unit}",
                v.name
            )));
        }
        Ok(())
    }

    /// Records a set parameter (an override unless it is the start value: see the
    /// module docs) and rebuilds the effective parameters.
    fn set_parameter(&mut self, vr: ValueReference, value: Value) -> Result<(), ModelError> {
        let start = self.start_value(Self::variable(vr)?);
        let is_start = match (&start, &value) {
            (Some(Value::Real(a)), Value::Real(b)) => a.to_bits() == b.to_bits(),
            (Some(a), b) => a == b,
            (None, _) => false,
        };
        match (self.overrides.binary_search_by_key(&vr, |(k, _)| *k), is_start) {
            (Ok(i), true) => drop(self.overrides.remove(i)),
            (Ok(i), false) => self.overrides[i].1 = value,
            (Err(_), true) => {}
            (Err(i), false) => self.overrides.insert(i, (vr, value)),
        }
        self.rebuild_parameters()
    }

    /// The start value of parameter `v` in this model's variant.
    fn start_value(&self, v: &Variable) -> Option<Value> {
        let p = self.variant.parameters();
        match v.access {
            Access::Real(get, _) => Some(Value::Real(get(&p))),
            Access::Integer(get, _) | Access::Enum(_, get, _) => Some(Value::Integer(get(&p))),
            Access::Boolean(get, _) => Some(Value::Boolean(get(&p))),
            Access::Preset | Access::Input(..) | Access::Output(..) | Access::Calculated(..) => None,
        }
    }

    fn rebuild_parameters(&mut self) -> Result<(), ModelError> {
        let mut p = Parameters::from_preset(&self.params.preset).ok_or_else(|| {
            ModelError::Invalid(format!(
                "unknown preset `{}`; known: {}",
                self.params.preset,
                flutter_physics::presets::names()
            ))
        })?;
        for (vr, value) in &self.overrides {
            let v = Self::variable(*vr)?;
            match (&v.access, value) {
                (Access::Real(_, set), Value::Real(x)) => set(&mut p, *x),
                (Access::Integer(_, set), Value::Integer(x))
                | (Access::Enum(_, _, set), Value::Integer(x)) => set(&mut p, *x),
                (Access::Boolean(_, set), Value::Boolean(x)) => set(&mut p, *x),
                _ => return Err(ModelError::Invalid(format!("override of `{}` has the wrong type", v.name))),
            }
        }
        self.params = p;
        self.physics = None; // rebuilt from the new parameters when next needed
        self.snapshot = None;
        Ok(())
    }

    /// The current outputs (builds the physics first if needed, in initialization).
    pub fn outputs(&mut self) -> Result<Outputs, ModelError> {
        self.outputs_with(true)
    }

    /// [`Model::outputs`]; without `window`, those of [`WINDOW_OUTPUTS`] are left at
    /// 0 (not computed: the caller reads another output).
    fn outputs_with(&mut self, window: bool) -> Result<Outputs, ModelError> {
        let inputs = self.inputs;
        if self.snapshot.is_none() {
            let probe = self.params.probe_position;
            let s = self.ensure_physics()?.snapshot(&inputs, probe);
            self.snapshot = Some(s);
        }
        let w = if window { self.stats.window() } else { WindowStatistics::default() };
        let s = self.snapshot.as_ref().expect("set above");
        Ok(Outputs::of(s, self.stats.energy, w, self.source_current, self.params.config.circuit.external))
    }

    /// fmi2GetReal for one value reference.
    pub fn get_real(&mut self, vr: ValueReference) -> Result<f64, ModelError> {
        let v = Self::variable(vr)?;
        match v.access {
            Access::Real(get, _) => Ok(get(&self.params)),
            Access::Input(get, _) => Ok(get(&self.inputs)),
            Access::Output(get, _) => Ok(get(&self.outputs_with(WINDOW_OUTPUTS.contains(&v.name))?)),
            Access::Calculated(get) => Ok(get(&self.params)),
            _ => Err(Self::type_error(v, "a Real")),
        }
    }

    /// fmi2SetReal for one value reference (range-checked: NaN, ±∞ and values outside
    /// [min, max] — e.g. a negative resistance — are [`ModelError::Invalid`]).
    pub fn set_real(&mut self, vr: ValueReference, x: f64) -> Result<(), ModelError> {
        let v = Self::variable(vr)?;
        if !matches!(
            v.access,
            Access::Real(..) | Access::Input(..) | Access::Output(..) | Access::Calculated(..)
        ) {
            return Err(Self::type_error(v, "a Real"));
        }
        self.check_settable(v)?;
        Self::check_range(v, x)?;
        match v.access {
            Access::Input(_, set) => {
                set(&mut self.inputs, x);
                self.snapshot = None;
                if self.phase != Phase::Simulation {
                    // the physics is built with the inputs' values at initialization
                    self.physics = None;
                }
                Ok(())
            }
            _ => self.set_parameter(vr, Value::Real(x)),
        }
    }

    /// fmi2GetInteger (counts and enumerations).
    pub fn get_integer(&mut self, vr: ValueReference) -> Result<i32, ModelError> {
        let v = Self::variable(vr)?;
        match v.access {
            Access::Integer(get, _) | Access::Enum(_, get, _) => Ok(get(&self.params)),
            _ => Err(Self::type_error(v, "an Integer")),
        }
    }

    /// fmi2SetInteger (range-checked; enumerations accept their item values only).
    pub fn set_integer(&mut self, vr: ValueReference, x: i32) -> Result<(), ModelError> {
        let v = Self::variable(vr)?;
        match v.access {
            Access::Integer(..) => Self::check_range(v, f64::from(x))?,
            Access::Enum(t, ..) => {
                if x < 1 || x as usize > t.items.len() {
                    let items: Vec<String> =
                        t.items.iter().enumerate().map(|(i, (n, _))| format!("{}={n}", i + 1)).collect();
                    return Err(ModelError::Invalid(format!(
                        "`{}` = {x} is not a {} ({})",
                        v.name,
                        t.name,
                        items.join(", ")
                    )));
                }
            }
            _ => return Err(Self::type_error(v, "an Integer")),
        }
        self.check_settable(v)?;
        self.set_parameter(vr, Value::Integer(x))
    }

    /// fmi2GetBoolean.
    pub fn get_boolean(&mut self, vr: ValueReference) -> Result<bool, ModelError> {
        let v = Self::variable(vr)?;
        match v.access {
            Access::Boolean(get, _) => Ok(get(&self.params)),
            _ => Err(Self::type_error(v, "a Boolean")),
        }
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vr: ValueReference, x: bool) -> Result<(), ModelError> {
        let v = Self::variable(vr)?;
        if !matches!(v.access, Access::Boolean(..)) {
            return Err(Self::type_error(v, "a Boolean"));
        }
        self.check_settable(v)?;
        self.set_parameter(vr, Value::Boolean(x))
    }

    /// fmi2GetString.
    pub fn get_string(&mut self, vr: ValueReference) -> Result<String, ModelError> {
        let v = Self::variable(vr)?;
        match v.access {
            Access::Preset => Ok(self.params.preset.clone()),
            _ => Err(Self::type_error(v, "a String")),
        }
    }

    /// fmi2SetString (`preset` only; unknown presets are rejected).
    pub fn set_string(&mut self, vr: ValueReference, x: &str) -> Result<(), ModelError> {
        let v = Self::variable(vr)?;
        if !matches!(v.access, Access::Preset) {
            return Err(Self::type_error(v, "a String"));
        }
        self.check_settable(v)?;
        if flutter_physics::presets::preset(x).is_none() {
            return Err(ModelError::Invalid(format!(
                "unknown preset `{x}`; known: {}",
                flutter_physics::presets::names()
            )));
        }
        let old = std::mem::replace(&mut self.params.preset, x.to_owned());
        self.rebuild_parameters().inspect_err(|_| self.params.preset = old)
    }

    /// One communication step from `t` to `t + h` (see the module docs).
    ///
    /// On any failure (a [`ModelError::Discard`] says where and why) the model is
    /// left exactly as it was at `t`; retry with a smaller `h`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        if self.phase != Phase::Simulation {
            return Err(ModelError::Invalid("do_step before initialization is complete".into()));
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(ModelError::Invalid(format!(
                "communication step size h = {h}: must be finite and > 0"
            )));
        }
        if !t.is_finite() || (t - self.time).abs() > COMMUNICATION_POINT_TOLERANCE * self.time.abs().max(1.0)
        {
            return Err(ModelError::Invalid(format!(
                "communication point t = {t} s does not match the model time {} s",
                self.time
            )));
        }
        let t_end = t + h;
        if let Some(stop) = self.stop_time {
            if t_end > stop + COMMUNICATION_POINT_TOLERANCE * stop.abs().max(1.0) {
                return Err(ModelError::Invalid(format!(
                    "step to t = {t_end} s goes past the stop time {stop} s"
                )));
            }
        }
        let dt_max = self.params.config.solver.time_step;
        if h < MIN_STEP_FRACTION * dt_max || t + h <= t {
            return Err(ModelError::Invalid(format!(
                "communication step size h = {h:e} s is too small: at least {:e} s ({MIN_STEP_FRACTION:e} × \
                 solver.time_step), and large enough to advance the time t = {t} s",
                MIN_STEP_FRACTION * dt_max
            )));
        }
        let n = ((h / dt_max) - 1e-9).ceil().max(1.0);
        if n > 1e12 {
            return Err(ModelError::Invalid(format!("h = {h} s needs {n:e} internal steps of {dt_max} s")));
        }
        if self.physics.as_ref().is_some_and(P::on_caller_thread) {
            self.substeps(t, h, n as u64)
        } else {
            self.on_workers(|m| m.substeps(t, h, n as u64))?
        }
    }

    /// The physics' messages for the importer's log since the last call
    /// ([`Physics::take_notes`]; those of a failed step are dropped with it).
    pub fn take_notes(&mut self) -> Vec<Note> {
        self.physics.as_mut().map_or_else(Vec::new, P::take_notes)
    }

    /// The `n` internal steps of `do_step(t, h)` (arguments checked); on a failure
    /// the model as it was at `t` ([`StepStart`]).
    fn substeps(&mut self, t: f64, h: f64, n: u64) -> Result<(), ModelError> {
        let physics = self.physics.as_ref().expect("built at initialization");
        let (energy, last_power) = self.stats.mark();
        let start =
            StepStart { physics: physics.checkpoint(), energy, last_power, snapshot: self.snapshot.take() };
        match self.advance(t, h, n) {
            Ok(charge) => {
                self.source_current = charge / h;
                self.time = t + h;
                self.last_successful_time = t + h;
                Ok(())
            }
            Err(e) => {
                let physics = self.physics.as_mut().expect("built at initialization");
                physics.rollback(start.physics)?;
                // the messages of the undone steps come again if they are redone
                drop(physics.take_notes());
                self.stats.undo((start.energy, start.last_power));
                self.snapshot = start.snapshot;
                Err(e)
            }
        }
    }

    /// Advances the physics and the statistics by the `n` internal steps of
    /// `do_step(t, h)`; returns the source charge they delivered, Σ i_s Δt (the Norton
    /// port's `source_current` is it over h). On an error the physics and the
    /// statistics are part-way: [`Model::substeps`] puts them back.
    fn advance(&mut self, t: f64, h: f64, n: u64) -> Result<f64, ModelError> {
        let t_end = t + h;
        let dt = h / n as f64;
        let inputs = self.inputs;
        let norton = self.params.config.circuit.external;
        let probe = self.params.probe_position;
        let mut charge = 0.0;
        let physics = self.physics.as_mut().expect("built at initialization");
        for k in 0..n {
            let tk = t + k as f64 * dt;
            let end = if k + 1 == n { t_end } else { t + (k + 1) as f64 * dt };
            let fail = |m: String| {
                ModelError::Discard(format!(
                    "at t = {tk} s (step of {dt} s within doStep({t}, {h})): {m}. The model is left at t = {t} s, \
                     from where doStep can be retried (e.g. with a smaller communication step)"
                ))
            };
            match physics.step(&inputs, tk, dt) {
                Ok(()) => {}
                Err(ModelError::Discard(m)) => return Err(fail(m)),
                Err(e) => return Err(e),
            }
            // Every output must be a finite number, also those the model derives
            // (power, energy, statistics): never NaN or ±∞ to the importer. The
            // samples the window monitors take are checked before they enter them
            // (bounded, so finite), every output after; a failed step's statistics
            // are undone with it (`Model::substeps`).
            let s = physics.snapshot(&inputs, probe);
            // The window statistics stay finite while the samples are bounded
            // (`SAMPLE_BOUND`): they are derived only when read.
            let outputs = |st: &Statistics| {
                Outputs::of(&s, st.energy, WindowStatistics::default(), s.source_current, norton)
            };
            let mut finite = Statistics::bounded(&s);
            if finite {
                self.stats.update(end, dt, &s, norton);
                finite = outputs(&self.stats).all_finite();
            }
            if !finite {
                let mut bad = outputs(&self.stats).non_finite();
                if bad.is_empty() {
                    bad = WINDOW_OUTPUTS.to_vec();
                }
                return Err(fail(crate::advice::non_finite_outputs(&bad, &s)));
            }
            charge += s.source_current * dt;
            self.snapshot = Some(s);
        }
        Ok(charge)
    }

    /// The whole state as a checked blob (see [`state`]).
    pub fn save(&self) -> Vec<u8> {
        let mut w = Writer::new();
        w.str(&self.variant.guid());
        w.u8(match self.phase {
            Phase::Configuration => 0,
            Phase::Initialization => 1,
            Phase::Simulation => 2,
        });
        w.str(&self.params.preset);
        w.u64(self.overrides.len() as u64);
        for (vr, value) in &self.overrides {
            w.u32(*vr);
            match value {
                Value::Real(x) => w.u8(0).f64(*x),
                Value::Integer(x) => w.u8(1).i64(i64::from(*x)),
                Value::Boolean(x) => w.u8(2).bool(*x),
                Value::String(s) => w.u8(3).str(s),
            };
        }
        for i in [&self.inputs, &self.init_inputs] {
            w.f64(i.flow_speed).f64(i.load_resistance).f64(i.terminal_voltage);
        }
        w.f64(self.start_time).bool(self.stop_time.is_some()).f64(self.stop_time.unwrap_or(0.0));
        // The flag after the times is "asked to terminate" (the layer of the format's
        // blobs): always false, a failed step leaves the model where it can go on.
        w.f64(self.time).f64(self.last_successful_time).bool(false);
        self.stats.write(&mut w);
        w.f64(self.source_current);
        match &self.physics {
            Some(p) => w.bool(true).bytes(&p.save()),
            None => w.bool(false),
        };
        state::seal(&w.buf)
    }

    /// Checks a blob's header (format version, length, checksum) without restoring it.
    pub fn check_blob(blob: &[u8]) -> Result<(), ModelError> {
        state::unseal(blob).map(|_| ())
    }

    /// Restores a blob written by [`Model::save`]; on any error nothing changes.
    pub fn restore(&mut self, blob: &[u8]) -> Result<(), ModelError> {
        let payload = state::unseal(blob)?;
        let mut r = Reader::new(payload);
        let guid = r.str()?;
        if guid != self.variant.guid() {
            return Err(ModelError::Invalid(format!(
                "FMU state from another FMU or model version (GUID {guid}, this is {}: {})",
                self.variant.guid(),
                self.variant.model_name
            )));
        }
        let mut m = Self::of(self.variant);
        m.phase = match r.u8()? {
            0 => Phase::Configuration,
            1 => Phase::Initialization,
            2 => Phase::Simulation,
            b => return Err(ModelError::Invalid(format!("corrupted FMU state: phase {b}"))),
        };
        m.params.preset = r.str()?.to_owned();
        let n = r.u64()?;
        for _ in 0..n {
            let vr = r.u32()?;
            let value =
                match r.u8()? {
                    0 => Value::Real(r.f64()?),
                    1 => Value::Integer(i32::try_from(r.i64()?).map_err(|_| {
                        ModelError::Invalid("corrupted FMU state: integer out of range".into())
                    })?),
                    2 => Value::Boolean(r.bool()?),
                    3 => Value::String(r.str()?.to_owned()),
                    b => return Err(ModelError::Invalid(format!("corrupted FMU state: value tag {b}"))),
                };
            m.overrides.push((vr, value));
        }
        m.rebuild_parameters()?;
        let read_inputs = |r: &mut Reader<'_>| -> Result<Inputs, ModelError> {
            Ok(Inputs { flow_speed: r.f64()?, load_resistance: r.f64()?, terminal_voltage: r.f64()? })
        };
        m.inputs = read_inputs(&mut r)?;
        m.init_inputs = read_inputs(&mut r)?;
        m.start_time = r.f64()?;
        let has_stop = r.bool()?;
        let stop = r.f64()?;
        m.stop_time = has_stop.then_some(stop);
        m.time = r.f64()?;
        m.last_successful_time = r.f64()?;
        r.bool()?; // "asked to terminate": never (see `save`)
        m.stats = Statistics::read(&mut r)?;
        m.source_current = r.f64()?;
        if r.bool()? {
            let bytes = r.bytes()?;
            validate_probe(&m.params)?;
            let config = m.physics_config(&m.init_inputs);
            // Reuse the existing physics when it was built from the same configuration.
            let reusable = self.params == m.params && self.init_inputs == m.init_inputs;
            let base = self.physics.as_ref().filter(|_| reusable).cloned();
            let threads = workers::thread_count(m.params.threads);
            let p = self.workers.run(threads, || {
                let mut p = match base {
                    Some(p) => p,
                    None => {
                        validate_config(&config)?;
                        P::new(&config)?
                    }
                };
                p.restore(bytes).map(|()| p)
            })??;
            m.physics = Some(p);
        }
        r.finish()?;
        m.workers = std::mem::take(&mut self.workers);
        *self = m;
        Ok(())
    }
}

/// The FMI 3.0 type of each variable, from the variables table: enumerations are
/// read and written as Int64 in FMI 3.0 (as Integer in FMI 2.0); the array outputs
/// ([`variables::ARRAYS`], FMI 3.0 only) are Float64.
impl<P: Physics> fmi3_slave::Fmi3Slave for Model<P> {
    const TIME: ValueReference = variables::TIME_VR;
    fn value_type(vr: ValueReference) -> Option<fmi3_slave::ValueType> {
        use fmi3_slave::ValueType as T;
        if variables::array_by_vr(vr).is_some() {
            return Some(T::Float64);
        }
        variables::by_vr(vr).map(|v| match v.access {
            variables::Access::Enum(..) => T::Enumeration,
            _ => match v.base_type() {
                variables::BaseType::Real => T::Float64,
                variables::BaseType::Integer => T::Int32,
                variables::BaseType::Boolean => T::Boolean,
                variables::BaseType::String => T::String,
            },
        })
    }
    fn value_count(vr: ValueReference) -> usize {
        variables::array_by_vr(vr).map_or(1, |a| (a.get)(&Outputs::default()).len())
    }
    fn get_float64_array(&mut self, vr: ValueReference, out: &mut [f64]) -> Result<(), ModelError> {
        let a = variables::array_by_vr(vr)
            .ok_or_else(|| ModelError::Invalid(format!("value reference {vr} is no array")))?;
        let outputs = self.outputs()?;
        let values = (a.get)(&outputs);
        if values.len() != out.len() {
            return Err(ModelError::Invalid(format!(
                "`{}` has {} values, not {}",
                a.name,
                values.len(),
                out.len()
            )));
        }
        out.copy_from_slice(values);
        Ok(())
    }
}

/// The FMI layer's view of the model: every call forwards to the inherent method of
/// the same name.
impl<P: Physics> fmi2_slave::Slave for Model<P> {
    fn guids() -> Vec<String> {
        variables::VARIANTS.iter().map(Variant::guid).collect()
    }
    fn instantiate(guid: &str) -> Option<Self> {
        Variant::by_guid(guid).map(Model::of)
    }
    fn reset(&mut self) {
        Model::reset(self)
    }
    fn phase(&self) -> Phase {
        Model::phase(self)
    }
    fn time(&self) -> f64 {
        Model::time(self)
    }
    fn last_successful_time(&self) -> f64 {
        Model::last_successful_time(self)
    }
    fn terminated(&self) -> bool {
        Model::terminated(self)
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
    fn set_boolean(&mut self, vr: ValueReference, x: bool) -> Result<(), ModelError> {
        Model::set_boolean(self, vr, x)
    }
    fn get_string(&mut self, vr: ValueReference) -> Result<String, ModelError> {
        Model::get_string(self, vr)
    }
    fn set_string(&mut self, vr: ValueReference, x: &str) -> Result<(), ModelError> {
        Model::set_string(self, vr, x)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        Model::do_step(self, t, h)
    }
    fn save(&self) -> Vec<u8> {
        Model::save(self)
    }
    fn check_blob(blob: &[u8]) -> Result<(), ModelError> {
        Model::<P>::check_blob(blob)
    }
    fn restore(&mut self, blob: &[u8]) -> Result<(), ModelError> {
        Model::restore(self, blob)
    }
    fn take_notes(&mut self) -> Vec<Note> {
        Model::take_notes(self)
    }
}

/// Most bound panels of the vortex lattice: its dense influence matrix (and the copy
/// its LU factorisation works on) grows with the square of the count, 16 384 panels
/// need 2 × 2.1 GB (half with `aero.symmetric`). The paper's lattice has 728.
pub const MAX_BOUND_PANELS: usize = 16_384;

/// Most wake panels (`aero.max_wake_rows` × `aero.panels_spanwise`): bounds the
/// wake's memory and the cost of a step (each wake panel acts on every bound one).
/// The paper's wake has 130 × 14 = 1820.
pub const MAX_WAKE_PANELS: usize = 1_000_000;

/// `probe.position` must lie on the beam, in \[0, `beam.length`\] (unset: the tip).
pub fn validate_probe(p: &Parameters) -> Result<(), ModelError> {
    match p.probe_position {
        Some(s) if !(0.0..=p.config.beam.length).contains(&s) => Err(ModelError::Invalid(format!(
            "`probe.position` = {s} m is not on the beam: it must lie in [0, beam.length = {} m] (measured along \
             the undeformed beam from the root)",
            p.config.beam.length
        ))),
        _ => Ok(()),
    }
}

/// Cross-checks of the parameters that single min/max bounds cannot express: every
/// rule names the parameters and what to change. The single values were already
/// range-checked when they were set; this also rejects NaN or ±∞ that reached the
/// configuration by another path (a restored state).
pub fn validate_config(c: &HarvesterConfig) -> Result<(), ModelError> {
    let bad = |m: String| Err(ModelError::Invalid(m));
    let p = Parameters { config: c.clone(), ..Parameters::default() };
    if let Some(v) = variables::VARIABLES.iter().find(|v| match v.access {
        Access::Real(get, _) => !get(&p).is_finite(),
        _ => false,
    }) {
        return bad(format!("`{}` is not a finite number", v.name));
    }
    // without a deflection the position is unused
    if let Some(x) = c.initial.deflection_position
        && c.initial.tip_deflection != 0.0
        && !(x > 0.0 && x <= c.beam.length)
    {
        return bad(format!(
            "`initial.deflection_position` = {x} m is not on the free part of the beam: it must lie in (0, \
             beam.length = {} m] (measured along the undeformed beam from the root)",
            c.beam.length
        ));
    }
    if c.initial.tip_deflection != 0.0
        && c.beam.tip != flutter_physics::config::EndCondition::Free
        && c.initial.deflection_position.is_none_or(|x| x >= c.beam.length)
    {
        return bad(format!(
            "`initial.deflection_position` is the tip (beam.length = {} m), which `beam.tip` holds fixed: with \
             initial.tip_deflection = {} m set initial.deflection_position inside the beam (e.g. its centre, {} m)",
            c.beam.length,
            c.initial.tip_deflection,
            0.5 * c.beam.length
        ));
    }
    if c.patch.offset + c.patch.length > c.beam.length * (1.0 + 1e-12) {
        return bad(format!(
            "the patch (patch.offset {} m + patch.length {} m) does not fit on the beam (beam.length {} m)",
            c.patch.offset, c.patch.length, c.beam.length
        ));
    }
    if c.patch.width > c.beam.width * (1.0 + 1e-12) {
        return bad(format!("patch.width {} m is wider than beam.width {} m", c.patch.width, c.beam.width));
    }
    if c.patch.length > 0.0 && c.patch.width <= 0.0 {
        return bad(format!(
            "patch.width = {} m: a patch of patch.length {} m needs a positive width (or set patch.length = 0 \
             for the bare beam)",
            c.patch.width, c.patch.length
        ));
    }
    if c.initial.tip_deflection.abs() >= c.beam.length {
        return bad(format!(
            "initial.tip_deflection = {} m: the tip of a beam of beam.length {} m cannot be deflected by its length \
             or more; use |initial.tip_deflection| < beam.length (the paper: 0.04 m on 0.13 m)",
            c.initial.tip_deflection, c.beam.length
        ));
    }
    if c.fluid.density > 0.0 && c.aero.core_radius <= 0.0 {
        return bad(format!(
            "aero.core_radius = {}: the vortex core must be positive (a zero core makes the Biot–Savart kernel \
             singular and the solution NaN); the default is 0.05",
            c.aero.core_radius
        ));
    }
    let bound = c.aero.panels_chordwise.saturating_mul(c.aero.panels_spanwise);
    if c.fluid.density > 0.0 && bound > MAX_BOUND_PANELS {
        let n = if c.aero.symmetric { bound.div_ceil(2) } else { bound } as f64;
        return bad(format!(
            "aero.panels_chordwise × aero.panels_spanwise = {} × {} = {bound} bound panels: the influence matrix \
             alone would need {:.1} GB; at most {MAX_BOUND_PANELS} panels (the paper: 52 × 14)",
            c.aero.panels_chordwise,
            c.aero.panels_spanwise,
            8.0 * n * n / 1e9
        ));
    }
    let wake = c.aero.max_wake_rows.saturating_mul(c.aero.panels_spanwise);
    if c.fluid.density > 0.0 && wake > MAX_WAKE_PANELS {
        return bad(format!(
            "aero.max_wake_rows × aero.panels_spanwise = {} × {} = {wake} wake panels: at most {MAX_WAKE_PANELS}; \
             lower aero.max_wake_rows",
            c.aero.max_wake_rows, c.aero.panels_spanwise
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests;
