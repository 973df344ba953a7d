//! The reduced-order harvester: one flutter mode whose frequency and
//! (mechanical + aerodynamic) growth rate depend on its amplitude and the flow
//! speed, identified from the full model's transients ([`identify`], from the
//! histories of [`record`]), coupled to the full model's own patch capacitance and
//! circuit code ([`crate::piezo::circuit`], [`crate::piezo::rectifier`]).
//!
//! # The model
//! The modal coordinate is the patch's mechanically induced voltage x = V_p(e)
//! \[V\] (paper Eq. 12): the patch's voltage functional evaluated on the flutter mode,
//! so the source of the circuit is exactly x. Its generalised force is the patch
//! charge Q (the electric force F_elec = Q ∂V_p/∂e does the work Q dV_p/dt on the
//! beam, [`crate::coupled`]), so the mode obeys
//!
//! ```text
//! m (ẍ − 2σ(A, U) ẋ + ω(A, U)² x) = Q,        A = √(x² + (ẋ/ω̄(U))²),
//! Q = C^S (V + x)                              (paper Eq. 12, V the terminal voltage)
//! ```
//!
//! with σ and ω the open-circuit growth rate and frequency (Q = 0), tabulated on an
//! (A, U) grid, linear in A between the amplitude nodes and polynomial in U through
//! the nearest speed nodes ([`speed_weights`]; taken from a fine table in U, "The
//! speed table" below), m(U) the modal mass and ω̄(U) the
//! limit-cycle frequency of the identification run at U (the same weights in U). For
//! constant σ, ω the solution is A e^{σt} cos(√(ω² − σ²) t).
//!
//! Above the onset the tables are interpolated in U along the limit cycles, not at
//! a fixed amplitude: where every node of the polynomial's stencil has a limit
//! cycle a_i (its open-circuit σ crosses zero, [`limit_amplitude`]), σ(A, U) =
//! Σ w_i σ_i(A a_i/ā) and ω²(A, U) = Σ w_i ω_i(A a_i/ā)² with ā² = Σ w_i a_i², so
//! that the limit cycle between the nodes is the polynomial through theirs. At a
//! fixed amplitude the nodes' σ near a limit cycle differ by several 1/s (their
//! crossings lie tens of volts apart) and the outer nodes enter with amplitudes they
//! were not identified at: the limit cycle between the nodes bulged. Measured on the
//! data identified on 2026-12-24 (the data of commit 23f165a, `paper`, 1 MΩ, RMS
//! tip), 18 m/s predicted from the other nodes: +8.2 % at a fixed amplitude, +2.2 %
//! along the limit cycles. On the shipped data, the report's table "The
//! interpolation in U" (`cargo xtask reduce`, docs/rom_paper_report.md). Below the
//! onset (a node of the stencil without a limit cycle) the tables are interpolated
//! at a fixed amplitude.
//!
//! The circuit sees the Norton source i_s = −C^S Δx/h of each step (held over the
//! step: its charge is exact) and is advanced over the step by the full model's own
//! code: for the load R ∥ r its exact response to the held current
//! ([`relaxation_over_step`], so no sub-steps at any h); for the rectifier and storage
//! one backward-Euler step ([`Rectifier::step`]): with i_s held the patch voltage is
//! monotone over the step, the bridge starts conducting at most once, and the step
//! conserves the source's charge h i_s, only its split between C^S and the bridge
//! being taken from the step's end. Against 100 sub-steps per 1 ms step, one step
//! moves the energy delivered to the storage in 5 s from rest by −0.02 … −0.10 %
//! and, with the 10 MΩ storage load, the stored energy at 5 s by −0.06 … −0.12 %
//! (15 and 17 m/s, 10 and 100 µF; with the threshold load cycling, the stored
//! energy at an instant by −0.17 … +0.24 %, a shift of the switching phase;
//! `cargo run --release -p flutter_physics --example rom_rectifier_steps`); for
//! the Norton port the terminal voltage is imposed. The mode is advanced by the
//! classical Runge–Kutta scheme with the charge Q = C^S (V + x) at each stage from
//! the stage's x and the circuit's response to it (`StageCharge`: exact for the
//! load R ∥ r and the Norton port's imposed V; held over the step for the
//! rectifier, whose bridge acts back a step late; the electric energy is ~1e-3 of
//! the mode's). With Q held for every circuit the limit cycle's error was first
//! order in h: at 17 m/s and 1 MΩ the RMS voltage −0.063 % at 1 ms and −0.0055 % at
//! 0.1 ms from its h → 0 value.
//!
//! The tip displacement, the beam shape at 21 stations (probe positions between them
//! linearly interpolated) and the lift are a x + b ẋ/ω̄ with gains (a, b) fitted on
//! the identification run's limit cycle at each speed: a complex (travelling) mode
//! shape relative to the induced voltage.
//!
//! # The speed table
//! The tables above (the exact rows) are computed once, at construction, at the
//! speeds U₀ + k ΔU from the first node's speed U₀ to past the last node's
//! ([`SPEED_TABLE_STEP`] ΔU = 0.02 m/s, 401 rows on 12–20 m/s), and the model takes
//! them linearly between those speeds: σ and ω² bilinear in (A, U), the modal mass,
//! ω̄, the gains and the identified range linear in U. A flow speed that changes at
//! every step (a wind record) then costs a lookup and the mix of two rows instead of
//! the polynomial's weights and the stencil's tables at every step; at the table's
//! speeds (15, 17 and 19 m/s among them) the tables are the exact rows bit for bit.
//! Between them, on the committed data, σ is within 5.5e-3 1/s and ω within
//! 1.5e-5 of the exact rows' (over 401 speeds and 51 amplitudes up to the last
//! amplitude node; this module's test, bounds 1e-2 1/s and 5e-5), the interpolation's
//! second-order error in ΔU, largest where the stencil's weights change interval.
//!
//! # Range
//! Outside the identified speeds (the first and last node) the end node's tables
//! are used; above a node's largest identified amplitude, the tables' straight
//! extrapolation. Either is reported once per model ([`Reduced::step`]). Parameters
//! that change the structure, the fluid, the lattice, the starting force or the
//! initial condition cannot be represented: [`Reduced::new`] refuses them by name.

pub mod identify;
pub mod record;

use serde::{Deserialize, Serialize};

use crate::HarvesterConfig;
use crate::piezo::circuit::{Circuit, CircuitOutputs, parallel_conductance, relaxation_over_step};
use crate::piezo::rectifier::{Rectifier, RectifierState};
use crate::rom::record::SHAPE_STATIONS;

/// One identified flow speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeedNode {
    /// U \[m/s\].
    pub flow_speed: f64,
    /// Modal mass m \[C/V · s² = J s²/V²\] (energy per squared amplitude rate).
    pub modal_mass: f64,
    /// ω̄ \[rad/s\]: the frequency near the largest identified amplitude.
    pub reference_frequency: f64,
    /// The identified amplitudes \[V\]: smallest and largest envelope amplitude.
    pub amplitude_range: [f64; 2],
    /// Open-circuit growth rate σ at [`RomData::amplitudes`] \[1/s\].
    pub growth: Vec<f64>,
    /// Open-circuit ω at [`RomData::amplitudes`] \[rad/s\].
    pub frequency: Vec<f64>,
    /// Amplitude at t = 0 of a run from rest with the starting force \[V\], from the
    /// first windows after the force, taken back to t = 0 at their growth rate.
    pub start_amplitude: Option<f64>,
    /// Tip displacement gains (a, b) \[m/V\].
    pub tip: [f64; 2],
    /// Displacement gains at the stations L·i/20 \[m/V\].
    pub shape: Vec<[f64; 2]>,
    /// Lift gains \[N/V\].
    pub lift: [f64; 2],
}

/// The reduced model's data (the file `cargo xtask reduce` writes).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RomData {
    /// The command, git revision and date that made it.
    pub provenance: String,
    /// The full model's configuration it was identified with (the flow speed and
    /// the circuit aside).
    pub config: HarvesterConfig,
    /// C^S of the patch \[F\] ([`crate::piezo::patch::capacitance`]).
    pub capacitance: f64,
    /// The amplitude nodes \[V\], uniform from 0.
    pub amplitudes: Vec<f64>,
    /// The speed nodes, by increasing U.
    pub nodes: Vec<SpeedNode>,
}

/// The committed data of `paper`'s reduced model, `data/rom_paper.json` (written by
/// `cargo xtask reduce --preset paper`; its `provenance` says how), compiled into the
/// library so that the FMU ships it.
pub const PAPER_DATA_JSON: &str = include_str!("../../data/rom_paper.json");

/// [`PAPER_DATA_JSON`] parsed.
pub fn paper_data() -> Result<RomData, String> {
    serde_json::from_str(PAPER_DATA_JSON)
        .map_err(|e| format!("the reduced model's data (rom_paper.json): {e}"))
}

/// Configuration paths the reduced model represents: everything else must equal the
/// identified configuration's.
pub const REPRESENTED: &[&str] = &["circuit", "fluid.flow_speed", "solver"];

/// The configuration leaves of `config` that differ from the identified one, other
/// than [`REPRESENTED`] (dotted paths).
pub fn unrepresentable(data: &RomData, config: &HarvesterConfig) -> Vec<String> {
    fn walk(prefix: &str, a: &serde_json::Value, b: &serde_json::Value, out: &mut Vec<String>) {
        if REPRESENTED.iter().any(|r| prefix == *r || prefix.starts_with(&format!("{r}."))) {
            return;
        }
        match (a, b) {
            (serde_json::Value::Object(x), serde_json::Value::Object(y)) => {
                for (k, va) in x {
                    let p = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                    match y.get(k) {
                        Some(vb) => walk(&p, va, vb, out),
                        None => out.push(p),
                    }
                }
            }
            _ if a != b => out.push(prefix.to_string()),
            _ => {}
        }
    }
    let (Ok(a), Ok(b)) = (serde_json::to_value(&data.config), serde_json::to_value(config)) else {
        return vec!["(configuration not serialisable)".into()];
    };
    let mut out = Vec::new();
    walk("", &a, &b, &mut out);
    out
}

/// The reduced model's dynamic state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RomState {
    /// Time \[s\].
    pub t: f64,
    /// x = V_p \[V\].
    pub x: f64,
    /// ẋ \[V/s\].
    pub x_dot: f64,
    /// The circuit: terminal voltage, storage voltage, load switch.
    pub circuit: RectifierState,
    /// Mean Norton source current of the last step \[A\].
    pub source_current: f64,
    /// ∫ V_st i_dc dt \[J\] (rectifier).
    pub rectified_energy: f64,
    /// Whether the speed range was reported.
    pub speed_reported: bool,
    /// Whether the amplitude range was reported.
    pub amplitude_reported: bool,
}

/// The step ΔU of the speed table \[m/s\] (module docs, "The speed table").
pub const SPEED_TABLE_STEP: f64 = 0.02;

/// Bounds on the speed table's departure from the exact tables between its speeds,
/// on the committed data (module docs): |Δσ| \[1/s\] and |Δω|/ω.
#[cfg(test)]
const SPEED_TABLE_SIGMA_BOUND: f64 = 1e-2;
#[cfg(test)]
const SPEED_TABLE_OMEGA_BOUND: f64 = 5e-5;

/// The tables at one flow speed other than (σ, ω²): a row of the speed table, or
/// two rows mixed at the current speed.
#[derive(Clone, Debug, PartialEq)]
struct Row {
    mass: f64,
    reference_frequency: f64,
    /// The largest identified amplitude (linear between the bracketing nodes).
    top: f64,
    lift: [f64; 2],
    /// Displacement gains at the stations L·i/20 of [`Reduced::shape`], the last
    /// one the tip's.
    shape: [[f64; 2]; SHAPE_STATIONS],
}

impl Row {
    /// Row `a` mixed with row `b` at weight `t` (each quantity linear in U).
    fn mix(a: &Row, b: &Row, t: f64) -> Row {
        Row {
            mass: lerp(a.mass, b.mass, t),
            reference_frequency: lerp(a.reference_frequency, b.reference_frequency, t),
            top: lerp(a.top, b.top, t),
            lift: [lerp(a.lift[0], b.lift[0], t), lerp(a.lift[1], b.lift[1], t)],
            shape: std::array::from_fn(|i| {
                [lerp(a.shape[i][0], b.shape[i][0], t), lerp(a.shape[i][1], b.shape[i][1], t)]
            }),
        }
    }
}

/// The exact tables at the speeds U₀ + k ΔU (module docs, "The speed table").
#[derive(Clone, Debug, PartialEq)]
struct SpeedTable {
    /// U₀ \[m/s\]: the first node's speed.
    u0: f64,
    /// 1/ΔU \[s/m\].
    step_inverse: f64,
    rows: Vec<Row>,
    /// (σ, ω²) of row k at amplitude node m, at `k · amplitudes + m`.
    grid: Vec<(f64, f64)>,
}

/// The exact tables at U (module docs): the weights of the speed nodes and, along
/// the limit cycles, their amplitude scales; (σ, ω²) at the amplitude nodes are
/// appended to `grid`.
fn exact_row(data: &RomData, limits: &[Option<f64>], u: f64, grid: &mut Vec<(f64, f64)>) -> Row {
    let n = &data.nodes;
    let (w, k) = speed_weights(n, u);
    let w = &w[..k];
    // along the limit cycles node i's tables at A a_i/ā; else at A
    let scale = scale_along_limit_cycles(w, limits).unwrap_or([1.0; 4]);
    let amplitudes = &data.amplitudes;
    let step_inverse = 1.0 / (amplitudes[1] - amplitudes[0]);
    let last = amplitudes.len() - 2;
    for (m, &a) in amplitudes.iter().enumerate() {
        let (mut sigma, mut omega_sq) = (0.0, 0.0);
        for (&(i, c), &r) in w.iter().zip(&scale) {
            let (g, o) = (&n[i].growth, &n[i].frequency);
            if r == 1.0 {
                sigma += c * g[m];
                omega_sq += c * (o[m] * o[m]);
            } else {
                let z = a * r * step_inverse;
                let j = (z as usize).min(last);
                let t = z - j as f64;
                sigma += c * lerp(g[j], g[j + 1], t);
                omega_sq += c * lerp(o[j] * o[j], o[j + 1] * o[j + 1], t);
            }
        }
        grid.push((sigma, omega_sq));
    }
    let mut row = Row {
        mass: 0.0,
        reference_frequency: 0.0,
        top: 0.0,
        lift: [0.0; 2],
        shape: [[0.0; 2]; SHAPE_STATIONS],
    };
    for &(i, c) in w {
        let s = &n[i];
        row.mass += c * s.modal_mass;
        row.reference_frequency += c * s.reference_frequency;
        for j in 0..2 {
            row.lift[j] += c * s.lift[j];
        }
        // the stations' own gains, the tip's at the tip
        let gains = s.shape[..SHAPE_STATIONS - 1].iter().chain(std::iter::once(&s.tip));
        for (acc, g) in row.shape.iter_mut().zip(gains) {
            acc[0] += c * g[0];
            acc[1] += c * g[1];
        }
    }
    // the identified range: linear between the bracketing nodes
    let j = n.partition_point(|s| s.flow_speed <= u);
    row.top = if j == 0 || j == n.len() {
        n[j.min(n.len() - 1)].amplitude_range[1]
    } else {
        let (a, b) = (&n[j - 1], &n[j]);
        lerp(a.amplitude_range[1], b.amplitude_range[1], (u - a.flow_speed) / (b.flow_speed - a.flow_speed))
    };
    row
}

impl SpeedTable {
    /// The exact rows from the first node's speed to past the last one's, at least two.
    fn new(data: &RomData, limits: &[Option<f64>]) -> Self {
        let n = &data.nodes;
        let u0 = n[0].flow_speed;
        let span = n[n.len() - 1].flow_speed - u0;
        let count = ((span / SPEED_TABLE_STEP).ceil() as usize + 1).max(2);
        let mut grid = Vec::with_capacity(count * data.amplitudes.len());
        let rows = (0..count)
            .map(|k| exact_row(data, limits, u0 + k as f64 * SPEED_TABLE_STEP, &mut grid))
            .collect();
        Self { u0, step_inverse: 1.0 / SPEED_TABLE_STEP, rows, grid }
    }

    /// The row k below U and the weight θ of row k + 1 (the end rows outside).
    fn position(&self, u: f64) -> (usize, f64) {
        let last = (self.rows.len() - 1) as f64;
        let z = ((u - self.u0) * self.step_inverse).clamp(0.0, last);
        let k = (z as usize).min(self.rows.len() - 2);
        (k, z - k as f64)
    }
}

/// The current flow speed's place in the speed table and its row.
#[derive(Clone, Debug, PartialEq)]
struct AtSpeed {
    flow_speed: f64,
    k: usize,
    theta: f64,
    row: Row,
}

/// The instantaneous outputs of the reduced model.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RomSnapshot {
    /// Time \[s\].
    pub time: f64,
    /// Tip displacement \[m\].
    pub tip_displacement: f64,
    /// Tip velocity \[m/s\].
    pub tip_velocity: f64,
    /// V_p \[V\].
    pub induced_voltage: f64,
    /// The circuit's outputs ([`Circuit::outputs`]).
    pub circuit: CircuitOutputs,
    /// Mean Norton source current of the last step \[A\].
    pub source_current: f64,
    /// Storage voltage \[V\] (rectifier; else 0).
    pub storage_voltage: f64,
    /// Stored energy C_st V_st²/2 \[J\] (rectifier; else 0).
    pub stored_energy: f64,
    /// ∫ V_st i_dc dt \[J\].
    pub rectified_energy: f64,
    /// Lift \[N\].
    pub lift: f64,
}

/// The reduced harvester.
#[derive(Clone, Debug)]
pub struct Reduced {
    data: std::sync::Arc<RomData>,
    /// The exact tables on the speed grid (shared by clones).
    table: std::sync::Arc<SpeedTable>,
    /// 1/(A₁ − A₀) of the uniform amplitude nodes.
    amplitude_step_inverse: f64,
    /// [`relaxation_over_step`]'s factors over h/2 and h for (h, G), kept: both
    /// change only when the master changes the step or the load.
    relaxation: (f64, f64, [(f64, f64); 2]),
    c_s: f64,
    length: f64,
    state: RomState,
    /// The tables at the current flow speed.
    at: AtSpeed,
}

/// The patch charge Q at a Runge–Kutta stage of a step from (x₀, V₀):
/// Q(x) = Q₀ + C^S [(1 − φ)(x − x₀) + (d − 1) V₀], the circuit's response over the
/// stage's time to x moving linearly from x₀ ([`relaxation_over_step`]: V = d V₀ −
/// φ (x − x₀)). Exact for the load R ∥ r; for the Norton port V is imposed (d = 1,
/// φ = 0: Q = C^S (V + x)); for the rectifier Q is held (d = φ = 1), its bridge
/// being advanced after the step. Holding Q for every circuit made the limit cycle's
/// error first order in h (module docs).
struct StageCharge {
    c_s: f64,
    x0: f64,
    v0: f64,
    q0: f64,
    /// (d, φ) over h/2 and h.
    half: (f64, f64),
    full: (f64, f64),
}

impl StageCharge {
    /// From the factors (d, φ) over [h/2, h] (for the load: [`relaxation_over_step`]'s).
    fn new(c_s: f64, [half, full]: [(f64, f64); 2], x0: f64, v0: f64) -> Self {
        Self { c_s, x0, v0, q0: c_s * (v0 + x0), half, full }
    }

    fn at(&self, (d, phi): (f64, f64), x: f64) -> f64 {
        self.q0 + self.c_s * ((1.0 - phi) * (x - self.x0) + (d - 1.0) * self.v0)
    }
}

fn lerp(a: f64, b: f64, w: f64) -> f64 {
    a + (b - a) * w
}

/// The displacement a x + b y of the gains (a, b) at x = V_p and y = ẋ/ω̄ (module
/// docs), in one place so that the tip, the probe and the shape round alike.
fn displacement([a, b]: [f64; 2], x: f64, y: f64) -> f64 {
    a * x + b * y
}

/// The station L·i/20 of the shape's element `i` on a beam of `length` (the last one
/// L itself).
fn shape_station(length: f64, i: usize) -> f64 {
    length * (i as f64 / (SHAPE_STATIONS - 1) as f64)
}

/// The weights of the speed nodes in the tables at U: the Lagrange polynomial through
/// the two nodes that bracket U and one more on each side where there is one (a
/// cubic inside, a quadratic in the end intervals), the end node's tables outside.
/// σ(A, U) at a fixed amplitude is smooth in U but not straight: on the committed
/// data at A ≈ 98.5 V its second difference over 14–16–18 m/s is +2.9 1/s, so a
/// chord between 14 and 16 m/s would overestimate σ at 15 m/s by ≈ 2.9/8 = 0.37 1/s,
/// which moves the limit cycle there by several percent; the polynomial's error is
/// of the third difference instead. Returns (node, weight) pairs and their count.
pub fn speed_weights(nodes: &[SpeedNode], u: f64) -> ([(usize, f64); 4], usize) {
    let mut out = [(0, 0.0); 4];
    let n = nodes.len();
    let j = nodes.partition_point(|s| s.flow_speed <= u);
    if j == 0 || j == n {
        out[0] = (j.min(n - 1), 1.0);
        return (out, 1);
    }
    let (lo, hi) = (j.saturating_sub(2), (j + 2).min(n));
    for (slot, i) in (lo..hi).enumerate() {
        let ui = nodes[i].flow_speed;
        let c = (lo..hi)
            .filter(|&m| m != i)
            .map(|m| (u - nodes[m].flow_speed) / (ui - nodes[m].flow_speed))
            .product::<f64>();
        out[slot] = (i, c);
    }
    (out, hi - lo)
}

/// The limit-cycle amplitude of a growth table on `amplitudes`: its first downward
/// zero crossing (linear between the nodes), `None` where σ does not cross zero
/// downward (below the onset, every amplitude decays).
pub fn limit_amplitude(amplitudes: &[f64], growth: &[f64]) -> Option<f64> {
    (1..amplitudes.len().min(growth.len())).find(|&k| growth[k - 1] > 0.0 && growth[k] <= 0.0).map(|k| {
        let (g0, g1) = (growth[k - 1], growth[k]);
        amplitudes[k - 1] + (amplitudes[k] - amplitudes[k - 1]) * g0 / (g0 - g1)
    })
}

/// The amplitude scales a_i/ā of the interpolation along the limit cycles, one per
/// entry of the weights `w` of [`speed_weights`] (node i, weight w_i):
/// ā² = Σ w_i a_i², a_i the nodes' [`limit_amplitude`]s. `None` (interpolate at a
/// fixed amplitude) where a node of the stencil has no limit cycle.
fn scale_along_limit_cycles(w: &[(usize, f64)], limits: &[Option<f64>]) -> Option<[f64; 4]> {
    let mut a = [0.0; 4];
    let mut a_sq = 0.0;
    for (slot, &(i, c)) in w.iter().enumerate().take(4) {
        a[slot] = limits.get(i).copied().flatten()?;
        a_sq += c * a[slot] * a[slot];
    }
    if a_sq.is_nan() || a_sq <= 0.0 {
        return None;
    }
    let a_bar = a_sq.sqrt();
    Some(a.map(|a_i| a_i / a_bar))
}

impl Reduced {
    /// The reduced model of `config` (its `fluid.flow_speed` the speed at t = 0) from
    /// `data`; refuses parameters it cannot represent, naming them.
    pub fn new(data: std::sync::Arc<RomData>, config: &HarvesterConfig) -> Result<Self, String> {
        let bad = unrepresentable(&data, config);
        if !bad.is_empty() {
            return Err(format!(
                "the reduced model was identified for other values of {}; it represents only the circuit, the flow speed and the solver settings",
                bad.join(", ")
            ));
        }
        if data.nodes.is_empty() || data.amplitudes.len() < 2 {
            return Err("the reduced model's data holds no tables".into());
        }
        if let Some(n) = data.nodes.iter().find(|n| n.shape.len() != SHAPE_STATIONS) {
            return Err(format!(
                "the reduced model's data at {} m/s has {} shape stations, not {SHAPE_STATIONS}",
                n.flow_speed,
                n.shape.len()
            ));
        }
        let c_s = crate::piezo::patch::capacitance(config);
        let limits: Vec<Option<f64>> =
            data.nodes.iter().map(|n| limit_amplitude(&data.amplitudes, &n.growth)).collect();
        let table = std::sync::Arc::new(SpeedTable::new(&data, &limits));
        let at = Self::at_speed(&table, config.fluid.flow_speed);
        // starting amplitude: log-linear in U between the nodes that have one
        let starts: Vec<(f64, f64)> =
            data.nodes.iter().filter_map(|n| n.start_amplitude.map(|a| (n.flow_speed, a.ln()))).collect();
        let u = config.fluid.flow_speed;
        let x0 = if config.excitation.force == 0.0 || starts.is_empty() {
            0.0
        } else {
            let j = starts.partition_point(|s| s.0 <= u);
            let ln = if j == 0 {
                starts[0].1
            } else if j == starts.len() {
                starts[j - 1].1
            } else {
                let (a, b) = (starts[j - 1], starts[j]);
                lerp(a.1, b.1, (u - a.0) / (b.0 - a.0))
            };
            ln.exp()
        };
        let v_st = config.circuit.rectifier.storage.initial_voltage;
        let load_on = Self::rectifier_of(config).load.switch(false, v_st);
        let state =
            RomState { x: x0, circuit: RectifierState { v: 0.0, v_st, load_on }, ..Default::default() };
        let amplitude_step_inverse = 1.0 / (data.amplitudes[1] - data.amplitudes[0]);
        Ok(Self {
            data,
            table,
            amplitude_step_inverse,
            relaxation: (f64::NAN, f64::NAN, [(1.0, 1.0); 2]),
            c_s,
            length: config.beam.length,
            state,
            at,
        })
    }

    /// The data.
    pub fn data(&self) -> &RomData {
        &self.data
    }

    /// The state.
    pub fn state(&self) -> &RomState {
        &self.state
    }

    /// Puts back a state.
    pub fn set_state(&mut self, state: RomState) {
        self.state = state;
    }

    /// The table's place and row at U.
    fn at_speed(table: &SpeedTable, u: f64) -> AtSpeed {
        let (k, theta) = table.position(u);
        AtSpeed { flow_speed: u, k, theta, row: Row::mix(&table.rows[k], &table.rows[k + 1], theta) }
    }

    /// σ and ω² at amplitude `amp`: bilinear between the amplitude nodes and the
    /// table's speeds (straight extrapolation past the last amplitude node).
    fn tables(&self, amp: f64) -> (f64, f64) {
        let na = self.data.amplitudes.len();
        let z = amp * self.amplitude_step_inverse;
        let m = (z as usize).min(na - 2);
        let w = z - m as f64;
        let g = &self.table.grid[self.at.k * na + m..];
        let (a0, a1, b0, b1) = (g[0], g[1], g[na], g[na + 1]);
        let theta = self.at.theta;
        (
            lerp(lerp(a0.0, a1.0, w), lerp(b0.0, b1.0, w), theta),
            lerp(lerp(a0.1, a1.1, w), lerp(b0.1, b1.1, w), theta),
        )
    }

    /// [`relaxation_over_step`] over h/2 and h with the conductance `g` (kept).
    fn relaxation(&mut self, h: f64, g: f64) -> [(f64, f64); 2] {
        if (self.relaxation.0, self.relaxation.1) != (h, g) {
            let f = [relaxation_over_step(0.5 * h, self.c_s, g), relaxation_over_step(h, self.c_s, g)];
            self.relaxation = (h, g, f);
        }
        self.relaxation.2
    }

    /// ẍ at (x, ẋ) with the charge `q`.
    fn accel(&self, x: f64, v: f64, q: f64) -> f64 {
        let amp = (x * x + (v / self.at.row.reference_frequency).powi(2)).sqrt();
        let (s, w2) = self.tables(amp);
        2.0 * s * v - w2 * x + q / self.at.row.mass
    }

    /// One step of `h` at the flow speed `u` with the circuit `circuit` (for the
    /// rectifier its `load_on` is the state's). Returns a message the first time the
    /// model leaves the range it was identified over.
    pub fn step(&mut self, u: f64, circuit: &Circuit, h: f64) -> Result<Option<String>, String> {
        self.step_with_rectifier_substeps(u, circuit, h, 1)
    }

    /// [`Reduced::step`] with the rectifier advanced in `n` equal backward-Euler
    /// sub-steps instead of one (the other circuits are exact at any `h`): the
    /// reference for the one-step error (module docs).
    pub fn step_with_rectifier_substeps(
        &mut self,
        u: f64,
        circuit: &Circuit,
        h: f64,
        n: usize,
    ) -> Result<Option<String>, String> {
        if u != self.at.flow_speed {
            self.at = Self::at_speed(&self.table, u);
        }
        let s = self.state;
        let v_terminal = match circuit {
            Circuit::Norton { terminal_voltage } => *terminal_voltage,
            _ => s.circuit.v,
        };
        // classical Runge–Kutta on (x, ẋ), the charge at each stage from its x
        let (x, v) = (s.x, s.x_dot);
        let factors = match circuit {
            Circuit::Resistive { load, leakage } => self.relaxation(h, parallel_conductance(*load, *leakage)),
            Circuit::Norton { .. } => [(1.0, 0.0); 2],
            Circuit::Rectifier { .. } => [(1.0, 1.0); 2],
        };
        let charge = StageCharge::new(self.c_s, factors, x, v_terminal);
        let k1 = (v, self.accel(x, v, charge.q0));
        let xa = x + 0.5 * h * k1.0;
        let k2 = (v + 0.5 * h * k1.1, self.accel(xa, v + 0.5 * h * k1.1, charge.at(charge.half, xa)));
        let xb = x + 0.5 * h * k2.0;
        let k3 = (v + 0.5 * h * k2.1, self.accel(xb, v + 0.5 * h * k2.1, charge.at(charge.half, xb)));
        let xc = x + h * k3.0;
        let k4 = (v + h * k3.1, self.accel(xc, v + h * k3.1, charge.at(charge.full, xc)));
        let x1 = x + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        let v1 = v + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        let i_s = -self.c_s * (x1 - x) / h;
        let mut next = RomState { t: s.t + h, x: x1, x_dot: v1, source_current: i_s, ..s };
        // the circuit over the step with the source current held (its charge over
        // the step is exact)
        match circuit {
            Circuit::Resistive { .. } => {
                // C^S ∥ G's exact response to the held source current (its charge
                // −C^S Δx is the mode's): no sub-steps at any h
                let (decay, phi) = factors[1];
                next.circuit.v = decay * s.circuit.v - phi * (x1 - x);
            }
            Circuit::Norton { terminal_voltage } => next.circuit.v = *terminal_voltage,
            Circuit::Rectifier { bridge, .. } => {
                // with i_s held the bridge starts conducting at most once in the step:
                // one backward-Euler step is enough (module docs)
                let hs = h / n.max(1) as f64;
                for _ in 0..n.max(1) {
                    let (c, e, _) =
                        bridge.step(&next.circuit, i_s, hs).map_err(|e| format!("rectifier: {e}"))?;
                    next.circuit = c;
                    next.rectified_energy += e.rectified;
                }
            }
        }
        if !(x1.is_finite() && v1.is_finite() && next.circuit.v.is_finite()) {
            return Err(format!("the reduced model's state is not finite at t = {} s", next.t));
        }
        let mut note = None;
        let (lo, hi) = (self.data.nodes[0].flow_speed, self.data.nodes[self.data.nodes.len() - 1].flow_speed);
        if !next.speed_reported && (u < lo || u > hi) {
            next.speed_reported = true;
            note = Some(format!(
                "flow speed {u} m/s at t = {:.4} s is outside the range the reduced model was identified over, {lo}–{hi} m/s: it continues with the tables of the nearest identified speed",
                s.t
            ));
        }
        let row = &self.at.row;
        let amp = (x1 * x1 + (v1 / row.reference_frequency).powi(2)).sqrt();
        if !next.amplitude_reported && amp > 1.05 * row.top {
            next.amplitude_reported = true;
            let tip_gains = row.shape[SHAPE_STATIONS - 1];
            let tip = amp * tip_gains[0].hypot(tip_gains[1]);
            let tip_top = row.top * tip_gains[0].hypot(tip_gains[1]);
            note = Some(format!(
                "amplitude {amp:.4} V (tip {:.2} mm) at {u} m/s, t = {:.4} s, is above the largest the reduced model was identified over at this speed, {:.4} V (tip {:.2} mm): it continues with its tables extrapolated",
                1e3 * tip,
                s.t,
                row.top,
                1e3 * tip_top
            ));
        }
        self.state = next;
        Ok(note)
    }

    /// The station L·i/20 of [`Reduced::shape`] element `i` (the last one L itself).
    pub fn shape_station(&self, i: usize) -> f64 {
        shape_station(self.length, i)
    }

    /// The gains of [`Reduced::displacement_at`] at station `s`: the row's at the
    /// stations of [`Reduced::shape`] (bit for bit, so that the shape is the probe
    /// there), linear between them, the tip's at and past the tip.
    fn gains_at(&self, s: f64) -> [f64; 2] {
        let g = &self.at.row.shape;
        let n = SHAPE_STATIONS - 1;
        let z = (s / self.length * n as f64).clamp(0.0, n as f64);
        let i = z.round() as usize;
        if s >= self.length || shape_station(self.length, i) == s {
            return g[i];
        }
        let k = (z as usize).min(n - 1);
        let w = z - k as f64;
        [lerp(g[k][0], g[k + 1][0], w), lerp(g[k][1], g[k + 1][1], w)]
    }

    /// The displacement of the gains `g` in the current state.
    fn displacement_of(&self, g: [f64; 2]) -> f64 {
        displacement(g, self.state.x, self.state.x_dot / self.at.row.reference_frequency)
    }

    /// The transverse displacement at station `s` \[m\] (the tip's gains at the tip).
    pub fn displacement_at(&self, s: f64) -> f64 {
        self.displacement_of(self.gains_at(s))
    }

    /// [`Reduced::displacement_at`] at the stations [`Reduced::shape_station`]`(i)`,
    /// root to tip, bit for bit, from gains kept for the current flow speed.
    pub fn shape(&self) -> [f64; SHAPE_STATIONS] {
        let (x, y) = (self.state.x, self.state.x_dot / self.at.row.reference_frequency);
        self.at.row.shape.map(|g| displacement(g, x, y))
    }

    /// The outputs with the circuit `circuit`.
    pub fn snapshot(&self, circuit: &Circuit) -> RomSnapshot {
        let s = &self.state;
        let w = self.at.row.reference_frequency;
        let v_terminal = match circuit {
            Circuit::Norton { terminal_voltage } => *terminal_voltage,
            _ => s.circuit.v,
        };
        let q = self.c_s * (v_terminal + s.x);
        let circuit_eval = match circuit {
            Circuit::Rectifier { bridge, .. } => {
                Circuit::Rectifier { bridge: *bridge, load_on: s.circuit.load_on }
            }
            c => *c,
        };
        let c_st = match circuit {
            Circuit::Rectifier { bridge, .. } => bridge.storage_capacitance,
            _ => 0.0,
        };
        let v_st = s.circuit.v_st;
        let acc = self.accel(s.x, s.x_dot, q);
        let g = |g: [f64; 2]| (displacement(g, s.x, s.x_dot / w), displacement(g, s.x_dot, acc / w));
        let (tip, tip_v) = g(self.at.row.shape[SHAPE_STATIONS - 1]);
        RomSnapshot {
            time: s.t,
            tip_displacement: tip,
            tip_velocity: tip_v,
            induced_voltage: s.x,
            circuit: circuit_eval.outputs(q, s.x, self.c_s, s.source_current, v_st),
            source_current: s.source_current,
            storage_voltage: if c_st > 0.0 { v_st } else { 0.0 },
            stored_energy: 0.5 * c_st * v_st * v_st,
            rectified_energy: s.rectified_energy,
            lift: g(self.at.row.lift).0,
        }
    }

    /// The rectifier the configuration selects (its C^S the patch's), as the full
    /// model builds it.
    pub fn rectifier_of(config: &HarvesterConfig) -> Rectifier {
        config
            .circuit
            .rectifier
            .rectifier(crate::piezo::patch::capacitance(config), config.circuit.internal_resistance)
    }
}

/// Runs the reduced model of `config` (its circuit: the load R ∥ r, or the
/// rectifier) from t = 0 under `schedule` with steps of `h`, calling `each` after
/// every step; returns the range messages.
pub fn simulate(
    data: std::sync::Arc<RomData>,
    config: &HarvesterConfig,
    schedule: &record::Schedule,
    h: f64,
    mut each: impl FnMut(&RomSnapshot),
) -> Result<Vec<String>, String> {
    let mut cfg = config.clone();
    cfg.fluid.flow_speed = schedule.at(0.0);
    let mut rom = Reduced::new(data, &cfg)?;
    let circuit = if cfg.circuit.kind == crate::config::CircuitKind::Rectifier {
        let bridge = Reduced::rectifier_of(&cfg);
        Circuit::Rectifier { bridge, load_on: rom.state.circuit.load_on }
    } else {
        Circuit::Resistive { load: cfg.circuit.load_resistance, leakage: cfg.circuit.internal_resistance }
    };
    let steps = (schedule.end() / h).round() as usize;
    let mut notes = Vec::new();
    for k in 0..steps {
        let u = schedule.at((k as f64 + 0.5) * h);
        if let Some(n) = rom.step(u, &circuit, h)? {
            notes.push(n);
        }
        each(&rom.snapshot(&circuit));
    }
    Ok(notes)
}

/// What a validation compares over the trailing `window` of a run at constant
/// speed: frequency, RMS tip displacement, RMS voltage, mean power, and the time
/// from t = 0 until a one-period RMS of the tip displacement first reaches 90 % of
/// the final window's.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LimitCycle {
    /// Frequency over the window's whole periods \[Hz\].
    pub frequency: f64,
    /// RMS tip displacement \[m\].
    pub rms_tip: f64,
    /// RMS terminal voltage \[V\].
    pub rms_voltage: f64,
    /// Mean power into the load \[W\].
    pub mean_power: f64,
    /// Rise time to 90 % \[s\].
    pub rise_time: f64,
}

/// [`LimitCycle`] of the samples (t, tip, voltage, power), all through
/// [`crate::signal`].
pub fn limit_cycle(
    t: &[f64],
    tip: &[f64],
    voltage: &[f64],
    power: &[f64],
    window: f64,
) -> Option<LimitCycle> {
    use crate::signal::{time_mean, whole_periods};
    let end = *t.last()?;
    let s = |y: &[f64]| t.iter().copied().zip(y.iter().copied()).collect::<Vec<_>>();
    let (st, sv, sp) = (s(tip), s(voltage), s(power));
    let wp = whole_periods(st.iter().copied(), (end - window, end))?;
    let iv = wp.interval();
    let rms_tip = time_mean(st.iter().copied(), |v| v * v, iv).sqrt();
    let period = 1.0 / wp.frequency();
    // one-period RMS on a grid of quarter periods
    let mut rise = f64::NAN;
    let mut ta = t[0];
    while ta + period <= end {
        let i0 = st.partition_point(|p| p.0 < ta).saturating_sub(1);
        let i1 = (st.partition_point(|p| p.0 < ta + period) + 1).min(st.len());
        let r = time_mean(st[i0..i1].iter().copied(), |v| v * v, (ta, ta + period)).sqrt();
        if r >= 0.9 * rms_tip {
            rise = ta + period;
            break;
        }
        ta += 0.25 * period;
    }
    Some(LimitCycle {
        frequency: wp.frequency(),
        rms_tip,
        rms_voltage: time_mean(sv.iter().copied(), |v| v * v, iv).sqrt(),
        mean_power: time_mean(sp.iter().copied(), |v| v, iv),
        rise_time: rise,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;
    use std::sync::Arc;

    /// One speed node at 15 m/s with constant σ and ω (at every amplitude).
    fn constant(sigma: f64, omega: f64, mass: f64) -> (Arc<RomData>, HarvesterConfig) {
        let mut cfg = crate::presets::preset("paper").expect("preset");
        cfg.fluid.flow_speed = 15.0;
        cfg.excitation.force = 0.0;
        let node = SpeedNode {
            flow_speed: 15.0,
            modal_mass: mass,
            reference_frequency: omega,
            amplitude_range: [0.0, 1e3],
            growth: vec![sigma; 3],
            frequency: vec![omega; 3],
            start_amplitude: None,
            tip: [1e-3, 0.0],
            shape: vec![[0.0, 0.0]; 21],
            lift: [0.0, 0.0],
        };
        let data = RomData {
            provenance: String::new(),
            config: cfg.clone(),
            capacitance: crate::piezo::patch::capacitance(&cfg),
            amplitudes: vec![0.0, 500.0, 1000.0],
            nodes: vec![node],
        };
        (Arc::new(data), cfg)
    }

    /// The speed weights are the Lagrange polynomial: a cubic in U is reproduced
    /// exactly (within 1e-12) between the inner nodes, a quadratic in the end
    /// intervals, the nodes' own values at the nodes; the end node's outside.
    #[test]
    fn speed_weights_reproduce_polynomials() {
        let (data, _) = constant(0.0, 1.0, 1.0);
        let nodes: Vec<SpeedNode> = [12.0, 14.0, 16.0, 18.0, 20.0]
            .iter()
            .map(|&u| SpeedNode { flow_speed: u, ..data.nodes[0].clone() })
            .collect();
        let eval = |u: f64, p: &dyn Fn(f64) -> f64| {
            let (w, k) = speed_weights(&nodes, u);
            w[..k].iter().map(|&(i, c)| c * p(nodes[i].flow_speed)).sum::<f64>()
        };
        let cubic = |u: f64| 0.3 * u * u * u - 2.0 * u * u + u - 7.0;
        let quadratic = |u: f64| 0.7 * u * u - 3.0 * u + 1.0;
        for u in [14.0, 14.3, 15.0, 15.9, 16.0, 17.5] {
            assert!((eval(u, &cubic) - cubic(u)).abs() < 1e-12 * cubic(u).abs().max(1.0), "cubic at {u}");
        }
        for u in [12.0, 12.5, 13.7, 18.2, 19.0, 20.0] {
            assert!((eval(u, &quadratic) - quadratic(u)).abs() < 1e-10, "quadratic at {u}");
        }
        assert_eq!(speed_weights(&nodes, 25.0).1, 1);
        assert_eq!(speed_weights(&nodes, 25.0).0[0], (4, 1.0));
        assert_eq!(speed_weights(&nodes, 10.0).0[0], (0, 1.0));
    }

    /// Nodes at 12–20 m/s whose σ falls linearly to zero at the limit cycles `a`
    /// (σ = 5 (1 − A/a_i) 1/s; `None`: σ = −6 1/s at every amplitude), ω constant.
    fn fan(a: &[Option<f64>]) -> Reduced {
        let (data, cfg) = constant(0.0, 160.0, 3e-11);
        let amplitudes: Vec<f64> = (0..33).map(|k| 10.0 * k as f64).collect();
        let nodes = a
            .iter()
            .enumerate()
            .map(|(i, a_i)| SpeedNode {
                flow_speed: 12.0 + 2.0 * i as f64,
                growth: amplitudes.iter().map(|&x| a_i.map_or(-6.0, |a_i| 5.0 * (1.0 - x / a_i))).collect(),
                frequency: vec![160.0; amplitudes.len()],
                ..data.nodes[0].clone()
            })
            .collect();
        let data = RomData { amplitudes, nodes, ..(*data).clone() };
        Reduced::new(Arc::new(data), &cfg).expect("representable")
    }

    /// Above the onset the limit cycle between the nodes is the polynomial through
    /// theirs (ā² = Σ w_i a_i², module docs): here within 1e-9 V at 16–20 m/s,
    /// while at a fixed amplitude it would bulge; below the onset (a node without a
    /// limit cycle in the stencil) the row is the polynomial at a fixed amplitude.
    #[test]
    fn tables_are_interpolated_along_the_limit_cycles() {
        let a = [None, Some(40.0), Some(130.0), Some(175.0), Some(205.0)];
        let rom = fan(&a);
        let data = &rom.data;
        let limits: Vec<Option<f64>> =
            data.nodes.iter().map(|n| limit_amplitude(&data.amplitudes, &n.growth)).collect();
        let growth_at = |u: f64| {
            let mut grid = Vec::new();
            exact_row(data, &limits, u, &mut grid);
            grid.iter().map(|g| g.0).collect::<Vec<f64>>()
        };
        for u in [16.0, 16.5, 17.0, 18.6, 19.0, 20.0] {
            let (w, k) = speed_weights(&data.nodes, u);
            let a_bar = w[..k].iter().map(|&(i, c)| c * a[i].unwrap().powi(2)).sum::<f64>().sqrt();
            let crossing = limit_amplitude(&data.amplitudes, &growth_at(u)).expect("a limit cycle");
            assert!(
                (crossing - a_bar).abs() < 1e-9,
                "at {u} m/s: σ crosses 0 at {crossing} V, not {a_bar} V"
            );
            // at a fixed amplitude the crossing would be another one
            let fixed: Vec<f64> =
                (0..33).map(|m| w[..k].iter().map(|&(i, c)| c * data.nodes[i].growth[m]).sum()).collect();
            let at_fixed = limit_amplitude(&data.amplitudes, &fixed).expect("a limit cycle");
            if data.nodes.iter().all(|n| n.flow_speed != u) {
                assert!((at_fixed - a_bar).abs() > 1.0, "at {u} m/s the test does not tell the two apart");
            }
        }
        // 14–16 m/s: the stencil holds the 12 m/s node (no limit cycle)
        for u in [14.5, 15.0, 15.9] {
            let (w, k) = speed_weights(&data.nodes, u);
            assert!(w[..k].iter().any(|&(i, _)| i == 0), "at {u} m/s");
            let growth = growth_at(u);
            for (m, g) in growth.iter().enumerate() {
                let fixed: f64 = w[..k].iter().map(|&(i, c)| c * data.nodes[i].growth[m]).sum();
                assert!((g - fixed).abs() < 1e-12, "at {u} m/s, amplitude node {m}");
            }
        }
    }

    /// The speed table (module docs): at its speeds the tables are the exact rows bit
    /// for bit; between them, on the committed data, σ and ω² differ from the exact
    /// rows' by at most the bounds the module docs give.
    #[test]
    fn the_speed_table_is_the_exact_tables_at_its_speeds_and_close_between() {
        let data = Arc::new(paper_data().expect("committed data parses"));
        let cfg = crate::presets::preset("reduced").expect("preset");
        let mut rom = Reduced::new(data.clone(), &cfg).expect("representable");
        let limits: Vec<Option<f64>> =
            data.nodes.iter().map(|n| limit_amplitude(&data.amplitudes, &n.growth)).collect();
        let top = data.amplitudes[data.amplitudes.len() - 1];
        let rom_step_inverse = rom.amplitude_step_inverse;
        let exact = |u: f64, amp: f64| {
            let mut grid = Vec::new();
            exact_row(&data, &limits, u, &mut grid);
            let z = amp * rom_step_inverse;
            let m = (z as usize).min(data.amplitudes.len() - 2);
            let w = z - m as f64;
            (lerp(grid[m].0, grid[m + 1].0, w), lerp(grid[m].1, grid[m + 1].1, w))
        };
        let (mut d_sigma, mut d_omega) = (0.0f64, 0.0f64);
        let (u_lo, u_hi) = (data.nodes[0].flow_speed, data.nodes[data.nodes.len() - 1].flow_speed);
        let samples = 400;
        for j in 0..=samples {
            let u = u_lo + (u_hi - u_lo) * (j as f64 + 0.37) / samples as f64;
            rom.at = Reduced::at_speed(&rom.table, u);
            for amp in (0..=50).map(|i| top * i as f64 / 50.0) {
                let (s, o) = rom.tables(amp);
                let (se, oe) = exact(u, amp);
                d_sigma = d_sigma.max((s - se).abs());
                d_omega = d_omega.max((o.sqrt() - oe.sqrt()).abs() / oe.sqrt());
            }
        }
        for u in [12.0, 14.5, 15.0, 17.0, 19.0] {
            rom.at = Reduced::at_speed(&rom.table, u);
            assert_eq!(rom.at.theta, 0.0, "{u} m/s is a speed of the table");
            for amp in [0.0, 3.7, 41.0, 99.5, 150.0] {
                let (s, o) = rom.tables(amp);
                let (se, oe) = exact(u, amp);
                assert_eq!((s.to_bits(), o.to_bits()), (se.to_bits(), oe.to_bits()), "at {u} m/s, {amp} V");
            }
        }
        eprintln!("largest |Δσ| {d_sigma:.3e} 1/s, |Δω|/ω {d_omega:.3e}");
        assert!(d_sigma < SPEED_TABLE_SIGMA_BOUND, "σ off the exact rows by {d_sigma} 1/s");
        assert!(d_omega < SPEED_TABLE_OMEGA_BOUND, "ω off the exact rows by {d_omega}");
    }

    /// The first downward crossing, linear between the nodes; none for a table that
    /// only decays or only grows.
    #[test]
    fn limit_amplitude_is_the_first_downward_crossing() {
        let a = [0.0, 10.0, 20.0, 30.0];
        assert_eq!(limit_amplitude(&a, &[3.0, 1.0, -1.0, 2.0]), Some(15.0));
        assert_eq!(limit_amplitude(&a, &[-3.0, -1.0, -1.0, -2.0]), None);
        assert_eq!(limit_amplitude(&a, &[3.0, 1.0, 1.0, 2.0]), None);
    }

    /// Open circuit (no leakage, Q = 0 from the start): x = A e^{σt} cos(√(ω² − σ²) t)
    /// from x(0) = A, ẋ(0) = σA; after 0.5 s (13 periods) within 1e-6 of A at the
    /// RK4 step of 1e-4 s.
    #[test]
    fn open_circuit_mode_is_the_damped_oscillator() {
        let (sigma, omega) = (-2.0, TAU * 26.0);
        let (data, cfg) = constant(sigma, omega, 3e-11);
        let mut rom = Reduced::new(data, &cfg).expect("representable");
        let a = 10.0;
        // Q = C^S (V + x) = 0 at the start: V = −x
        let s0 = *rom.state();
        rom.set_state(RomState {
            x: a,
            x_dot: sigma * a,
            circuit: RectifierState { v: -a, ..s0.circuit },
            ..s0
        });
        let open = Circuit::Resistive { load: f64::INFINITY, leakage: f64::INFINITY };
        let h = 1e-4;
        for _ in 0..5000 {
            rom.step(15.0, &open, h).expect("step");
        }
        let t = rom.state().t;
        let wd = (omega * omega - sigma * sigma).sqrt();
        let want = a * (sigma * t).exp() * (wd * t).cos();
        assert!((rom.state().x - want).abs() < 1e-6 * a, "x {} vs {want}", rom.state().x);
    }

    /// The electrical damping the identification subtracts (module `identify`):
    /// with σ = 0 and the load R ∥ r, the amplitude decays at
    /// σ_e = C^S τ/(2m(1 + ω²τ²)), τ = C^S/G. Measured over 1 s within 2 % of it.
    #[test]
    fn load_damps_the_mode_as_the_identification_assumes() {
        let omega = TAU * 26.0;
        let mass = 3e-11;
        let (data, cfg) = constant(0.0, omega, mass);
        let c = data.capacitance;
        let mut rom = Reduced::new(data, &cfg).expect("representable");
        rom.set_state(RomState { x: 100.0, ..*rom.state() });
        let (load, leakage) = (7e6, 4e8);
        let circuit = Circuit::Resistive { load, leakage };
        let tau = c / parallel_conductance(load, leakage);
        let sigma_e = c * tau / (2.0 * mass * (1.0 + omega * omega * tau * tau));
        let amp = |r: &Reduced| (r.state().x.powi(2) + (r.state().x_dot / omega).powi(2)).sqrt();
        for _ in 0..2000 {
            rom.step(15.0, &circuit, 1e-4).expect("step");
        }
        let a0 = amp(&rom);
        for _ in 0..10_000 {
            rom.step(15.0, &circuit, 1e-4).expect("step");
        }
        let measured = -(amp(&rom) / a0).ln() / 1.0;
        assert!((measured / sigma_e - 1.0).abs() < 0.02, "σ_e {measured} vs {sigma_e}");
    }

    /// The `reduced` preset steps the mode once per 1 ms (`solver.time_step`): on the
    /// committed data at 17 m/s and 1 MΩ, 2 s from rest, its limit cycle over the last
    /// 0.5 s is that of the validated step 1e-4 s within 0.05 % in frequency and RMS
    /// voltage and 0.1 % in mean power (measured: −0.0005 %, −0.0086 %, −0.016 %).
    #[test]
    fn the_presets_step_gives_the_limit_cycle_of_the_validated_step() {
        let data = Arc::new(paper_data().expect("committed data parses"));
        let cfg = crate::presets::preset("reduced").expect("preset");
        assert_eq!(cfg.solver.time_step, 1e-3);
        assert!(unrepresentable(&data, &cfg).is_empty(), "the preset is the identified configuration");
        let schedule = record::Schedule(vec![(0.0, 17.0), (2.0, 17.0)]);
        let cycle = |h: f64| {
            let (mut t, mut tip, mut v, mut p) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            simulate(data.clone(), &cfg, &schedule, h, |s| {
                t.push(s.time);
                tip.push(s.tip_displacement);
                v.push(s.circuit.voltage);
                p.push(s.circuit.power);
            })
            .expect("runs");
            limit_cycle(&t, &tip, &v, &p, 0.5).expect("a limit cycle")
        };
        let (coarse, fine) = (cycle(1e-3), cycle(1e-4));
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        eprintln!("h = 1e-3 s: {coarse:?}\nh = 1e-4 s: {fine:?}");
        assert!(fine.rms_voltage > 1.0, "no limit cycle: {fine:?}");
        assert!(rel(coarse.frequency, fine.frequency) < 5e-4, "{coarse:?} vs {fine:?}");
        assert!(rel(coarse.rms_voltage, fine.rms_voltage) < 5e-4, "{coarse:?} vs {fine:?}");
        assert!(rel(coarse.mean_power, fine.mean_power) < 1e-3, "{coarse:?} vs {fine:?}");
    }
}
