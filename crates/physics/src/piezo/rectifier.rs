//! A full-bridge rectifier charging a storage capacitor, fed by the patch's Norton
//! equivalent (the source current `i_s` in parallel with `C^S` and the leakage `r`),
//! with a resistive or a threshold-switched load on the storage.
//!
//! # Circuit and conventions
//!
//! ```text
//!            P ──┬──────┬──── D1 ▶ ──┬── + ──┬──────┬──
//!        i_s ↑   C^S    r   D3 ◀ ──┘       C_st   load
//!            M ──┴──────┴──── D2 ▶ ──┐       │      │
//!                                D4 ◀ ──┴── − ──┴──────┴──
//! ```
//!
//! The patch terminal voltage is `V = V_P − V_M`; `i_s` flows out of the positive
//! terminal P (the sign of the harvester's `source_current`). D1: P → +, D2: M → +,
//! D3: − → P, D4: − → M; the storage voltage is `V_st = V_+ − V_−`. Every diode is
//! the same Shockley junction with the model's parallel resistance `R_p`
//! ([`Diode`]): `I(u) = I_S (exp(u / (n V_T)) − 1) + u / R_p`.
//!
//! # The exact reduction of the common-mode node
//! The bridge floats: with the storage's − node as reference, the unknowns are `V_P`,
//! `V_M` and `V_st`. Write `V_P = c + V/2`, `V_M = c − V/2`. Kirchhoff's current law
//! on the cut around the patch (nothing else connects P and M to the storage) gives
//! the common-mode equation
//!
//! ```text
//! f(c) = I(c + V/2 − V_st) + I(c − V/2 − V_st) − I(−c − V/2) − I(−c + V/2) = 0.
//! ```
//!
//! At `c = V_st/2` the first term equals the fourth and the second the third for
//! *any* diode law `I`, so `f(V_st/2) = 0`; `f` is strictly increasing in `c` (each `I`
//! is), so `c = V_st/2` is the only root. With `x = V/2`, `s = V_st/2` the junction
//! voltages are `u₁ = x − s` (D1 and D4) and `u₂ = −x − s` (D2 and D3), and the
//! circuit reduces exactly to two unknowns:
//!
//! ```text
//! C^S  dV/dt   = i_s − V/r − i_b,    i_b = I(u₁) − I(u₂)    (current into the bridge)
//! C_st dV_st/dt = i_dc − G_L V_st,   i_dc = I(u₁) + I(u₂)   (current out of the bridge)
//! ```
//!
//! with `G_L` the load conductance (`1/R_L`; `1/R_on` or 0 for the threshold load).
//! Power: `V i_b − V_st i_dc = 2 u₁ I(u₁) + 2 u₂ I(u₂)` is what the four diodes
//! dissipate.
//!
//! # Time step (backward Euler, Newton)
//! Over a step `h` with `i_s` held, backward Euler's residual at `(V, V_st)`:
//!
//! ```text
//! R₁ = C^S (V − V_n)/h + V/r + i_b − i_s,    R₂ = C_st (V_st − V_st,n)/h − i_dc + G_L V_st.
//! ```
//!
//! Its Jacobian (from `∂u₁/∂V = ½, ∂u₂/∂V = −½, ∂u/∂V_st = −½`, `g_k = I'(u_k)`)
//!
//! ```text
//! J = [ C^S/h + 1/r + (g₁+g₂)/2      (g₂−g₁)/2            ]
//!     [ (g₂−g₁)/2                    C_st/h + G_L + (g₁+g₂)/2 ]
//! ```
//!
//! is symmetric positive definite (a positive diagonal plus a matrix with the
//! eigenvalues `g₁, g₂ > 0`): the step is the unique minimiser of a strictly convex
//! function (the residual is its gradient), so Newton's method with a backtracking
//! line search converges from any start. The line search is on the residual norm
//! in volts (`R₁ h/C^S`, `R₂ h/C_st`), for which the Newton direction is a descent
//! direction; trial points where an exponential overflows count as failures and
//! halve the step, and a junction voltage may rise by at most [`MAX_JUNCTION_RISE`]
//! thermal voltages per iteration (SPICE's junction limiting, in its simplest form).
//!
//! # The threshold-switched load
//! The hysteretic load of a power manager's undervoltage lockout: `R_on` connects
//! when `V_st` rises above `V_on` and disconnects when it falls below `V_off < V_on`.
//! The switch state is event-like: it is held over a step and decided at the step's
//! end from the new `V_st` ([`Rectifier::step`]), so the switching instant is
//! resolved to one internal step.
//!
//! # Energy
//! Backward Euler's discrete energy identity: with `ΔV = V − V_n`,
//! `C (V − V_n) V = ½C(V² − V_n²) + ½C ΔV²`, so over a step the source work
//! `h i_s V` equals the change of the stored energies `½C^S V² + ½C_st V_st²`, the
//! dissipation `h (V²/r + 2u₁I(u₁) + 2u₂I(u₂) + G_L V_st²)`, and the scheme's own
//! dissipation `½C^S ΔV² + ½C_st ΔV_st²` (first order in `h`), to the Newton
//! tolerance ([`StepEnergy`]).
//!
//! # Series resistance
//! The diode model below has a series resistance (RS = 0.69 Ω); it is left out: the
//! bridge current is bounded by the source current and `C^S` discharging, micro-
//! amperes for the patch, so `RS·i` is microvolts against `n V_T` ≈ 26 mV.
//!
//! # References
//! - Diode: Nexperia, SPICE model of the RB520S30 (200 mA low-VF MEGA Schottky
//!   barrier rectifier, SOD523, "Simulator: SPICE3"): `IS = 7.409E-8`, `N = 1.01`,
//!   `RS = 0.6919`, with `R1 = 1.26E+8` Ω across the junction ("improves modeling in
//!   the reverse mode of operation"). Nexperia distributes its models as
//!   `assets.nexperia.com/documents/spice-model/<part>.txt`; the copy read here is
//!   in github.com/M4a1x/nmr-spectrometer, `workspace/rp_input_protection/RB520S30.mod`.
//!   The datasheet bounds it reproduces: see the tests.
//! - Norton equivalent of a piezoelectric patch, full-bridge rectifier to a storage
//!   capacitor: e.g. Guyomar et al., IEEE TUFFC 52 (2005) 584, Fig. 1 (standard
//!   interface).

use serde::{Deserialize, Serialize};

/// Boltzmann constant \[J/K\] (SI, exact).
pub const BOLTZMANN: f64 = 1.380_649e-23;
/// Elementary charge \[C\] (SI, exact).
pub const ELEMENTARY_CHARGE: f64 = 1.602_176_634e-19;
/// Thermal voltage k T / q \[V\] at SPICE's nominal temperature 27 °C (TNOM), the
/// temperature the diode parameters were extracted at.
pub const THERMAL_VOLTAGE_27C: f64 = BOLTZMANN * 300.15 / ELEMENTARY_CHARGE;

/// Largest rise of a forward-biased junction voltage per Newton iteration, in
/// thermal voltages `n V_T`: `exp` grows by at most e^10 per iteration.
pub const MAX_JUNCTION_RISE: f64 = 10.0;
/// Newton iterations per step before giving up.
pub const MAX_NEWTON_ITERATIONS: usize = 200;
/// Relative Newton tolerance on the update of V and V_st (absolute: this times n V_T).
pub const NEWTON_TOLERANCE: f64 = 1e-12;

/// One Shockley junction with a parallel resistance: the SPICE diode without series
/// resistance and capacitance, `I(u) = I_S (exp(u / (n V_T)) − 1) + u / R_p`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Diode {
    /// Saturation current I_S \[A\] (SPICE IS).
    pub saturation_current: f64,
    /// Emission coefficient n \[-\] (SPICE N).
    pub emission_coefficient: f64,
    /// Resistance across the junction R_p \[Ω\] (`f64::INFINITY`: none).
    pub parallel_resistance: f64,
    /// Thermal voltage V_T \[V\].
    pub thermal_voltage: f64,
}

impl Diode {
    /// Nexperia's RB520S30 (see the module's references).
    pub const RB520S30: Diode = Diode {
        saturation_current: 7.409e-8,
        emission_coefficient: 1.01,
        parallel_resistance: 1.26e8,
        thermal_voltage: THERMAL_VOLTAGE_27C,
    };

    /// `n V_T` \[V\].
    pub fn phi(&self) -> f64 {
        self.emission_coefficient * self.thermal_voltage
    }

    /// The current `I(u)` \[A\] and the conductance `I'(u)` \[S\] at the junction
    /// voltage `u` \[V\] (anode minus cathode).
    pub fn current(&self, u: f64) -> (f64, f64) {
        let phi = self.phi();
        let e = junction_exp(u / phi);
        let i = self.saturation_current * (e - 1.0) + u / self.parallel_resistance;
        let g = self.saturation_current * e / phi + 1.0 / self.parallel_resistance;
        (i, g)
    }
}

/// `exp(x)`, with 0 for `x` < [`REVERSE_EXPONENT_CUTOFF`] (see there why).
///
/// `exp` is evaluated at `max(x, cutoff)`, never below the cutoff: the optimiser
/// computes both arms of the select (`exp` has no side effects for it), and with the
/// argument selected as `x` in the kept arm it folds that back into `exp(x)`, so both
/// `if x < cutoff { 0 } else { x.exp() }` and that form still called `exp(−1024)` in
/// the release build (seen in gdb). `max` is not `x` for a NaN `x` (it returns the
/// cutoff), which keeps the fold from applying; a NaN junction voltage still gives a
/// NaN current through its `u/R_p` term.
fn junction_exp(x: f64) -> f64 {
    let e = x.max(REVERSE_EXPONENT_CUTOFF).exp();
    if x < REVERSE_EXPONENT_CUTOFF { 0.0 } else { e }
}

/// Below this `u/(n V_T)` the junction's exponential `e^x` is taken as 0: a junction
/// reverse-biased by more than 40 n V_T (1.05 V at 27 °C). There `e^x` < 4.3e-18, so
/// `I_S (e − 1)` is −I_S to the last bit (e is below half an ulp of 1) and the
/// exponential conductance `I_S e/(n V_T)` is 4.3e-18 of `I_S/(n V_T)`: 1.2e-23 S for
/// the RB520S30, against its 7.9e-9 S of `1/R_p` and the capacitors' `C/h` in the
/// same Jacobian entries. Skipping it matters for speed: one pair of the bridge
/// blocks the patch's tens of volts at every step (and both while the bridge is off),
/// and below x ≈ −708 glibc computes `exp`'s underflow through a slow error path; it
/// was the largest single cost of the reduced model's rectifier step.
pub const REVERSE_EXPONENT_CUTOFF: f64 = -40.0;

/// What loads the storage capacitor.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Load {
    /// A resistor R_L \[Ω\] (`f64::INFINITY`: none).
    Resistive {
        /// R_L \[Ω\].
        resistance: f64,
    },
    /// R_on \[Ω\], connected while the storage voltage is above `v_on` and kept until it
    /// falls below `v_off`.
    Threshold {
        /// R_on \[Ω\].
        on_resistance: f64,
        /// Turn-on storage voltage V_on \[V\].
        v_on: f64,
        /// Turn-off storage voltage V_off \[V\] (< V_on).
        v_off: f64,
    },
}

impl Load {
    /// The load conductance \[S\] in switch state `on`.
    pub fn conductance(&self, on: bool) -> f64 {
        match *self {
            Load::Resistive { resistance } => 1.0 / resistance,
            Load::Threshold { on_resistance, .. } if on => 1.0 / on_resistance,
            Load::Threshold { .. } => 0.0,
        }
    }

    /// The switch state after a step that ended at the storage voltage `v_st`, from
    /// the state `on` it was taken in.
    pub fn switch(&self, on: bool, v_st: f64) -> bool {
        match *self {
            Load::Resistive { .. } => true,
            Load::Threshold { v_on, v_off, .. } => {
                if on {
                    v_st >= v_off
                } else {
                    v_st > v_on
                }
            }
        }
    }
}

/// The rectifier circuit's parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rectifier {
    /// Patch capacitance C^S \[F\].
    pub patch_capacitance: f64,
    /// Patch leakage r \[Ω\].
    pub internal_resistance: f64,
    /// Storage capacitance C_st \[F\].
    pub storage_capacitance: f64,
    /// The four (identical) bridge diodes.
    pub diode: Diode,
    /// The load on the storage.
    pub load: Load,
}

/// The circuit's state: the two capacitor voltages and the load switch.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RectifierState {
    /// Patch terminal voltage V \[V\].
    pub v: f64,
    /// Storage voltage V_st \[V\].
    pub v_st: f64,
    /// Whether the load is connected (always true for a resistive load).
    pub load_on: bool,
}

/// Where each joule of one step went (backward Euler's discrete balance, see the
/// module documentation): `source_work = Δstored + dissipated + numerical` to the
/// Newton tolerance.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepEnergy {
    /// Work of the source `h i_s V` \[J\].
    pub source_work: f64,
    /// Dissipated in the leakage r \[J\].
    pub leakage: f64,
    /// Dissipated in the four diodes \[J\].
    pub diodes: f64,
    /// Dissipated in the load \[J\].
    pub load: f64,
    /// Change of `½C^S V² + ½C_st V_st²` \[J\].
    pub stored: f64,
    /// Backward Euler's own dissipation `½C^S ΔV² + ½C_st ΔV_st²` \[J\].
    pub numerical: f64,
    /// Delivered by the bridge to the storage node, `h V_st i_dc` \[J\].
    pub rectified: f64,
}

/// The rectifier's step could not be solved.
#[derive(Clone, Debug, PartialEq)]
pub enum RectifierError {
    /// Newton did not converge in [`MAX_NEWTON_ITERATIONS`] iterations.
    NoConvergence {
        /// The last update of (V, V_st) \[V\].
        last_update: [f64; 2],
    },
}

impl std::fmt::Display for RectifierError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RectifierError::NoConvergence { last_update } => write!(
                f,
                "rectifier: Newton did not converge in {MAX_NEWTON_ITERATIONS} iterations (last update {:e} V, \
                 {:e} V); take a smaller internal time step",
                last_update[0], last_update[1]
            ),
        }
    }
}

impl std::error::Error for RectifierError {}

/// The junction voltages `u₁ = (V − V_st)/2` (D1, D4) and `u₂ = (−V − V_st)/2` (D2, D3).
pub fn junction_voltages(v: f64, v_st: f64) -> [f64; 2] {
    [0.5 * (v - v_st), 0.5 * (-v - v_st)]
}

/// Backward Euler's residual and Jacobian of one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residual {
    /// `[R₁, R₂]` \[A\].
    pub r: [f64; 2],
    /// `∂R/∂(V, V_st)` \[S\].
    pub jacobian: [[f64; 2]; 2],
}

impl Rectifier {
    /// The bridge currents at `(V, V_st)`: `i_b` into the bridge from the patch and
    /// `i_dc` out of it into the storage node, with the conductances `g₁, g₂` \[A, A, S, S\].
    pub fn bridge(&self, v: f64, v_st: f64) -> (f64, f64, f64, f64) {
        let [u1, u2] = junction_voltages(v, v_st);
        let (i1, g1) = self.diode.current(u1);
        let (i2, g2) = self.diode.current(u2);
        (i1 - i2, i1 + i2, g1, g2)
    }

    /// The residual of the step from `old` over `h` with the source current `i_s`
    /// held and the load in switch state `old.load_on`, at `(V, V_st)`.
    pub fn residual(&self, old: &RectifierState, i_s: f64, h: f64, v: f64, v_st: f64) -> Residual {
        let (cs, cst) = (self.patch_capacitance, self.storage_capacitance);
        let g_r = 1.0 / self.internal_resistance;
        let g_l = self.load.conductance(old.load_on);
        let (i_b, i_dc, g1, g2) = self.bridge(v, v_st);
        let r1 = cs * (v - old.v) / h + g_r * v + i_b - i_s;
        let r2 = cst * (v_st - old.v_st) / h - i_dc + g_l * v_st;
        let off = 0.5 * (g2 - g1);
        let jacobian = [[cs / h + g_r + 0.5 * (g1 + g2), off], [off, cst / h + g_l + 0.5 * (g1 + g2)]];
        Residual { r: [r1, r2], jacobian }
    }

    /// The residual in volts (`R₁ h/C^S`, `R₂ h/C_st`): the line search's merit.
    fn merit(&self, r: &[f64; 2], h: f64) -> f64 {
        let a = r[0] * h / self.patch_capacitance;
        let b = r[1] * h / self.storage_capacitance;
        a * a + b * b
    }

    /// One backward-Euler step of length `h` \[s\] with the source current `i_s` \[A\]
    /// held: the new state (the load switch decided from the new `V_st`), what the
    /// step did with the energy, and the Newton iterations it took.
    pub fn step(
        &self,
        old: &RectifierState,
        i_s: f64,
        h: f64,
    ) -> Result<(RectifierState, StepEnergy, usize), RectifierError> {
        let (v, v_st, iterations) = self.solve(old, i_s, h)?;
        let energy = self.energy(old, i_s, h, v, v_st);
        let new = RectifierState { v, v_st, load_on: self.load.switch(old.load_on, v_st) };
        Ok((new, energy, iterations))
    }

    /// Newton's method with junction limiting and a backtracking line search.
    fn solve(&self, old: &RectifierState, i_s: f64, h: f64) -> Result<(f64, f64, usize), RectifierError> {
        let phi = self.diode.phi();
        let (mut v, mut w) = (old.v, old.v_st);
        let mut res = self.residual(old, i_s, h, v, w);
        let mut m = self.merit(&res.r, h);
        let mut last = [f64::NAN; 2];
        for k in 1..=MAX_NEWTON_ITERATIONS {
            let d = newton_direction(&res);
            last = d;
            if d[0].abs() <= NEWTON_TOLERANCE * v.abs().max(phi)
                && d[1].abs() <= NEWTON_TOLERANCE * w.abs().max(phi)
            {
                return Ok((v + d[0], w + d[1], k));
            }
            let mut alpha = junction_limit(v, w, d, phi);
            loop {
                let (vt, wt) = (v + alpha * d[0], w + alpha * d[1]);
                let rt = self.residual(old, i_s, h, vt, wt);
                let mt = self.merit(&rt.r, h);
                // Armijo on ½‖SR‖², whose slope along the Newton direction is −‖SR‖²;
                // at round-off level no decrease is measurable: take the step.
                let decreased = mt <= m * (1.0 - 1e-4 * alpha);
                if mt.is_finite() && (decreased || alpha < 1e-10) {
                    (v, w, res, m) = (vt, wt, rt, mt);
                    break;
                }
                if alpha < 1e-10 {
                    return Err(RectifierError::NoConvergence { last_update: d });
                }
                alpha *= 0.5;
            }
            if m == 0.0 {
                return Ok((v, w, k));
            }
        }
        Err(RectifierError::NoConvergence { last_update: last })
    }

    /// The energy balance of the step from `old` to `(V, V_st)` (see [`StepEnergy`]).
    pub fn energy(&self, old: &RectifierState, i_s: f64, h: f64, v: f64, v_st: f64) -> StepEnergy {
        let (cs, cst) = (self.patch_capacitance, self.storage_capacitance);
        let [u1, u2] = junction_voltages(v, v_st);
        let (i1, _) = self.diode.current(u1);
        let (i2, _) = self.diode.current(u2);
        let (dv, dw) = (v - old.v, v_st - old.v_st);
        StepEnergy {
            source_work: h * i_s * v,
            leakage: h * v * v / self.internal_resistance,
            diodes: h * 2.0 * (u1 * i1 + u2 * i2),
            load: h * self.load.conductance(old.load_on) * v_st * v_st,
            stored: 0.5 * cs * (v * v - old.v * old.v) + 0.5 * cst * (v_st * v_st - old.v_st * old.v_st),
            numerical: 0.5 * cs * dv * dv + 0.5 * cst * dw * dw,
            rectified: h * v_st * (i1 + i2),
        }
    }

    /// The right-hand side `(dV/dt, dV_st/dt)` of the circuit's ODE with the load
    /// in switch state `on` (for explicit reference integrators).
    pub fn rate(&self, v: f64, v_st: f64, i_s: f64, on: bool) -> [f64; 2] {
        let (i_b, i_dc, _, _) = self.bridge(v, v_st);
        [
            (i_s - v / self.internal_resistance - i_b) / self.patch_capacitance,
            (i_dc - self.load.conductance(on) * v_st) / self.storage_capacitance,
        ]
    }
}

/// `−J⁻¹ R` for the 2×2 Jacobian (symmetric positive definite, see the module docs).
fn newton_direction(res: &Residual) -> [f64; 2] {
    let [[a, b], [c, d]] = res.jacobian;
    let det = a * d - b * c;
    let [r1, r2] = res.r;
    [-(d * r1 - b * r2) / det, -(a * r2 - c * r1) / det]
}

/// The largest step fraction ≤ 1 along `d` that raises no junction voltage more than
/// [`MAX_JUNCTION_RISE`] `n V_T` above `max(u, 0)`.
/// Used by this module's Newton and by the monolithic harvester's
/// ([`crate::coupled::system`]), with `(V, V_st)` and the update `d` of both.
pub fn junction_limit(v: f64, w: f64, d: [f64; 2], phi: f64) -> f64 {
    let u = junction_voltages(v, w);
    let du = [0.5 * (d[0] - d[1]), 0.5 * (-d[0] - d[1])];
    let mut alpha: f64 = 1.0;
    for k in 0..2 {
        // Up to forward bias freely, then at most MAX_JUNCTION_RISE n V_T beyond.
        let allowed = (-u[k]).max(0.0) + MAX_JUNCTION_RISE * phi;
        if du[k] > allowed {
            alpha = alpha.min(allowed / du[k]);
        }
    }
    alpha
}

#[cfg(test)]
mod tests;
