//! **A stand-in for the real harvester**, just enough physics to exercise the FMI
//! layer: NOT the paper's model, and none of its numbers are validated.
//!
//! One bending mode of the cantilever, its coordinate `q` the tip displacement, with
//! a van der Pol-type aerodynamic damping that turns negative above an onset speed
//! (a caricature of flutter with a limit cycle), a starting force, and the piezo
//! patch as a capacitor with a resistive load:
//!
//! ```text
//! m q'' + [c_s − c_a(U) (1 − (q/a)²)] q' + k q + θ V = F(t)
//! C_p V' + V / R_p = θ q'            (R_p = R ‖ r; or V imposed by the external port)
//! ```
//!
//! m = ρA L / 4 (tip-normalised first mode), k = m ω₁², ω₁ = 1.8751² √(EI/(ρA L⁴));
//! c_s from the Rayleigh coefficients at ω₁ (or 2 m ζ ω₁);
//! c_a = c_s (ρ_f / 1.2 kg/m³) (U / 10 m/s)²: onset at 10 m/s in air;
//! a = 0.15 L; C_p = ε^S w_p l_p / h_p; θ = √(k² k C_p) with
//! k² = b_p² ε^S / c^D · l_p / L; F = 0.4 × `excitation.force` for t < duration.
//! Integrated with the trapezoidal rule, the bracketed damping frozen over a step
//! (A-stable for the stiff RC circuit). A step that would leave |q| ≤ L or produce
//! non-finite values is refused with [`ModelError::Discard`].
//!
//! The lead replaces it by the coupled ANCF + UVLM + piezo model
//! ([`crate::model::ActivePhysics`]).

use super::state::{Reader, Writer};
use super::{Inputs, Instant, ModelError, Physics};
use crate::config::{DampingConfig, HarvesterConfig};

/// The stand-in physics (see the module docs).
#[derive(Clone, Debug)]
pub struct StandIn {
    m: f64,
    k: f64,
    c_s: f64,
    /// c_a(U) / U² [N s/m / (m/s)²].
    c_a_per_u2: f64,
    a: f64,
    theta: f64,
    c_p: f64,
    r_internal: f64,
    external: bool,
    force: f64,
    duration: f64,
    length: f64,
    thickness: f64,
    // ---- dynamic state ----
    q: f64,
    v: f64,
    volt: f64,
    /// C_p dV/dt over the last step, for the current into an external circuit.
    i_cap: f64,
}

impl StandIn {
    const ONSET_SPEED: f64 = 10.0;

    fn has_patch(&self) -> bool {
        self.c_p > 0.0
    }

    fn damping(&self, u: f64) -> f64 {
        self.c_s - self.c_a_per_u2 * u * u * (1.0 - (self.q / self.a).powi(2))
    }
}

/// Solves the 3×3 system `a x = b` by Gaussian elimination with partial pivoting.
fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> [f64; 3] {
    for col in 0..3 {
        let piv = (col..3).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs())).unwrap_or(col);
        a.swap(col, piv);
        b.swap(col, piv);
        let pivot_row = a[col];
        for row in col + 1..3 {
            let f = a[row][col] / pivot_row[col];
            for (x, p) in a[row].iter_mut().zip(pivot_row).skip(col) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 3];
    for row in (0..3).rev() {
        let s: f64 = (row + 1..3).map(|c| a[row][c] * x[c]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    x
}

impl Physics for StandIn {
    fn new(c: &HarvesterConfig) -> Result<Self, ModelError> {
        let b = c.beam.width;
        let h = c.beam.thickness;
        let l = c.beam.length;
        let rho_a = c.beam.density * b * h;
        let ei = c.beam.youngs_modulus * b * h.powi(3) / 12.0;
        let omega = 1.8751f64.powi(2) * (ei / (rho_a * l.powi(4))).sqrt();
        let m = 0.25 * rho_a * l;
        let k = m * omega * omega;
        let c_s = match c.damping {
            DampingConfig::Rayleigh { alpha, beta } => m * (alpha + beta * omega * omega),
            DampingConfig::ModalRatio { zeta } => 2.0 * m * zeta * omega,
        };
        let c_a_per_u2 = c_s.max(1e-3 * m * omega) * (c.fluid.density / 1.2) / Self::ONSET_SPEED.powi(2);
        let c_p = if c.patch.length > 0.0 && c.patch.width > 0.0 {
            c.piezo.permittivity * c.patch.width * c.patch.length / c.patch.pvdf_thickness
        } else {
            0.0
        };
        let k2 = c.piezo.constant.powi(2) * c.piezo.permittivity / c.patch.pvdf_youngs_modulus
            * c.patch.length
            / l;
        let theta = (k2 * k * c_p).sqrt();
        let s = Self {
            m,
            k,
            c_s,
            c_a_per_u2,
            a: 0.15 * l,
            theta,
            c_p,
            r_internal: c.circuit.internal_resistance,
            external: c.circuit.external,
            force: 0.4 * c.excitation.force,
            duration: c.excitation.duration,
            length: l,
            thickness: h,
            q: c.initial.tip_deflection,
            v: 0.0,
            volt: 0.0,
            i_cap: 0.0,
        };
        if [s.m, s.k, s.c_s, s.theta, s.c_p].iter().any(|x| !x.is_finite()) {
            return Err(ModelError::Invalid("the parameters give a non-finite stand-in model".into()));
        }
        if s.q.abs() > l {
            return Err(ModelError::Invalid(format!(
                "initial.tip_deflection {} m exceeds the beam length {l} m",
                s.q
            )));
        }
        Ok(s)
    }

    fn step(&mut self, inputs: &Inputs, t: f64, dt: f64) -> Result<(), ModelError> {
        let f = if t + 0.5 * dt < self.duration { self.force / self.m } else { 0.0 };
        let c = self.damping(inputs.flow_speed) / self.m;
        let km = self.k / self.m;
        let tm = self.theta / self.m;
        let h = 0.5 * dt;
        let (q, v, volt, i_cap);
        if self.external || !self.has_patch() {
            // V imposed (external port) or absent: 2x2 trapezoidal step.
            let v_new = if self.has_patch() { inputs.terminal_voltage } else { 0.0 };
            let v_mid = 0.5 * (self.volt + v_new);
            let a = [[1.0, -h, 0.0], [h * km, 1.0 + h * c, 0.0], [0.0, 0.0, 1.0]];
            let rhs =
                [self.q + h * self.v, self.v - h * (km * self.q + c * self.v) + dt * (f - tm * v_mid), 0.0];
            let x = solve3(a, rhs);
            (q, v, volt, i_cap) = (x[0], x[1], v_new, self.c_p * (v_new - self.volt) / dt);
        } else {
            let r_load = inputs.load_resistance;
            let r_p = r_load * self.r_internal / (r_load + self.r_internal);
            let g = 1.0 / (r_p * self.c_p);
            let tc = self.theta / self.c_p;
            let a = [[1.0, -h, 0.0], [h * km, 1.0 + h * c, h * tm], [0.0, -h * tc, 1.0 + h * g]];
            let rhs = [
                self.q + h * self.v,
                self.v - h * (km * self.q + c * self.v + tm * self.volt) + dt * f,
                self.volt + h * (tc * self.v - g * self.volt),
            ];
            let x = solve3(a, rhs);
            (q, v, volt, i_cap) = (x[0], x[1], x[2], 0.0);
        }
        if ![q, v, volt, i_cap].iter().all(|x| x.is_finite()) {
            return Err(ModelError::Discard("the stand-in integrator produced non-finite values".into()));
        }
        if q.abs() > self.length {
            return Err(ModelError::Discard(format!(
                "tip displacement {q} m would exceed the beam length {} m: outside the model's validity",
                self.length
            )));
        }
        (self.q, self.v, self.volt, self.i_cap) = (q, v, volt, i_cap);
        Ok(())
    }

    fn instant(&self, inputs: &Inputs) -> Instant {
        let current = if !self.has_patch() {
            0.0
        } else if self.external {
            self.theta * self.v - self.volt / self.r_internal - self.i_cap
        } else {
            self.volt / inputs.load_resistance
        };
        Instant {
            tip_displacement: self.q,
            tip_velocity: self.v,
            voltage: self.volt,
            current,
            lift: -(self.damping(inputs.flow_speed) - self.c_s) * self.v,
            piezo_strain_max: 1.5 * self.thickness * self.q.abs() / self.length.powi(2),
        }
    }

    fn save(&self) -> Vec<u8> {
        let mut w = Writer::new();
        w.str("stand-in 1").f64(self.q).f64(self.v).f64(self.volt).f64(self.i_cap);
        w.buf
    }

    fn restore(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let mut r = Reader::new(bytes);
        if r.str()? != "stand-in 1" {
            return Err(ModelError::Invalid("physics state is not a stand-in state".into()));
        }
        let (q, v, volt, i_cap) = (r.f64()?, r.f64()?, r.f64()?, r.f64()?);
        r.finish()?;
        (self.q, self.v, self.volt, self.i_cap) = (q, v, volt, i_cap);
        Ok(())
    }
}
