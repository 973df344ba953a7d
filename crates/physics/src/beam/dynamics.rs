//! Implicit time integration: the generalised-α method (Chung–Hulbert) with Newton
//! iterations on the analytic tangent, for any [`SecondOrderSystem`].
//!
//! The system is M q̈ + f(q, q̇) = g(t, q, q̇) for a state vector q of any size; M may
//! be singular (first-order unknowns such as the patch charge Q have a zero mass row
//! and their "damping" R in ∂f/∂q̇). The integrator knows nothing about beams.
//!
//! Generalised-α (Chung & Hulbert 1993), for the spectral radius ρ∞ ∈ [0, 1]:
//! α_m = (2ρ∞ − 1)/(ρ∞ + 1), α_f = ρ∞/(ρ∞ + 1), γ = ½ − α_m + α_f,
//! β = ¼(1 − α_m + α_f)²; the balance
//!
//! M a_{n+1−α_m} + f(q_{n+1−α_f}, v_{n+1−α_f}) = g(t_{n+1−α_f}, q_{n+1−α_f}, v_{n+1−α_f}),
//! x_{n+1−α} = (1 − α)x_{n+1} + α xₙ,
//!
//! with the Newmark relations q_{n+1} = qₙ + h vₙ + h²((½ − β)aₙ + β a_{n+1}),
//! v_{n+1} = vₙ + h((1 − γ)aₙ + γ a_{n+1}). Forces are evaluated at the
//! intermediate state: for ρ∞ = 1 (α_m = α_f = ½, γ = ½, β = ¼) the scheme is the
//! implicit midpoint rule, which is symplectic (bounded energy error, no drift).
//! The unknown of Newton is q_{n+1}: ∂r/∂q_{n+1} = c_m M + c_c C + c_k K with
//! c_m = (1 − α_m)/(βh²), c_c = (1 − α_f)γ/(βh), c_k = 1 − α_f, where
//! K = ∂(f − g)/∂q and C = ∂(f − g)/∂q̇.
//!
//! A Newton iteration reuses the previous iteration's factorised matrix when the
//! residual has already dropped by more than 20× and is small (the tangent has
//! hardly changed), and undoes a reused step that does not reduce the residual;
//! otherwise it rebuilds the tangent: full Newton far from the solution, one
//! assembly and factorisation per step near it.
//!
//! Convergence: ‖r‖ ≤ tol·(‖M a_{n+1−α_m}‖ + ‖g‖) + floor, with the system's
//! absolute floor ([`SecondOrderSystem::force_floor`], at the round-off level of its
//! internal forces) so that the test is relative and always reachable.
//!
//! # Coupling (retryable steps)
//!
//! [`GeneralizedAlpha::trial_step`] computes the new state from a committed state
//! without modifying it; [`Trial::commit`] makes it the current state. A strong
//! aero–structure coupling loop calls `trial_step` repeatedly (from the same
//! committed state, optionally warm-started with the previous trial through
//! [`GeneralizedAlpha::trial_step_from`]), updating its load between calls, and
//! commits once converged. External loads depending on (t, q, q̇) with optional
//! Jacobians plug in through [`ExternalLoad`] and [`WithLoad`]; extra unknowns (the
//! charge Q) by a system that wraps the beam and uses a
//! [`super::linalg::BorderedBandMatrix`].
//!
//! # References
//! - J. Chung, G. M. Hulbert, "A time integration algorithm for structural dynamics
//!   with improved numerical dissipation: the generalized-α method", J. Appl. Mech.
//!   60 (1993) 371–375.
//! - M. Arnold, O. Brüls, "Convergence of the generalized-α scheme for constrained
//!   mechanical systems", Multibody Syst. Dyn. 18 (2007) 185–202 (forces at the
//!   intermediate state; singular M).

// Index loops mirror the Newmark / generalised-α formulas component-wise.
#![allow(clippy::needless_range_loop)]

use serde::{Deserialize, Serialize};

use super::linalg::{MatrixAdd, SingularMatrix, SystemMatrix};

/// The coefficients of the Newton matrix c_m M + c_c C + c_k K.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentCoefficients {
    /// Mass coefficient c_m.
    pub mass: f64,
    /// Damping coefficient c_c (multiplies C = ∂(f − g)/∂q̇).
    pub damping: f64,
    /// Stiffness coefficient c_k (multiplies K = ∂(f − g)/∂q).
    pub stiffness: f64,
}

/// A second-order system M q̈ + f(q, q̇) = g(t, q, q̇): what the integrator needs.
///
/// The beam implements it ([`super::model::BeamModel`]); the coupled harvester
/// implements it by wrapping the beam and appending the charge Q (zero mass row,
/// C_QQ = R, f_Q = Q/C^S − V_p(e), beam rows f_e −= Q ∂V_p/∂e), with a
/// [`super::linalg::BorderedBandMatrix`] as its [`SecondOrderSystem::Matrix`].
pub trait SecondOrderSystem {
    /// The Newton matrix type (band, bordered band, dense).
    type Matrix: SystemMatrix;

    /// Size of q.
    fn dim(&self) -> usize;

    /// A zero Newton matrix with the system's structure.
    fn new_matrix(&self) -> Self::Matrix;

    /// `out = M a`.
    fn mass_times(&self, a: &[f64], out: &mut [f64]);

    /// Internal forces `f_int = f(q, v)` (elastic, damping, coupling) and external
    /// forces `f_ext = g(t, q, v)`, both overwritten. With `tangent`, also adds
    /// c_m M + c_c ∂(f − g)/∂v + c_k ∂(f − g)/∂q into the matrix (which the caller
    /// has zeroed).
    fn forces(
        &self,
        t: f64,
        q: &[f64],
        v: &[f64],
        f_int: &mut [f64],
        f_ext: &mut [f64],
        tangent: Option<(TangentCoefficients, &mut Self::Matrix)>,
    );

    /// Absolute residual floor [force units]: the round-off level of `f_int`.
    fn force_floor(&self) -> f64;

    /// The fraction α ∈ (0, 1] of the Newton update `dq` of the intermediate state
    /// `q` (where the forces are evaluated) to take: a system with exponential
    /// forces (diodes) limits the update so that Newton stays where they are
    /// representable. The default takes the whole update.
    fn update_fraction(&self, _q: &[f64], _dq: &[f64]) -> f64 {
        1.0
    }
}

/// A load g(t, q, v) added to a system, with an optional Jacobian (an aerodynamic
/// load evaluated by a callback; a charge-dependent force).
pub trait ExternalLoad {
    /// Adds g(t, q, v) into `f`.
    fn add_force(&self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]);

    /// Adds −(c_k ∂g/∂q + c_c ∂g/∂v) into the Newton matrix. The default adds
    /// nothing (the load is treated explicitly within a Newton iteration; a strong
    /// coupling loop then converges it by sub-iterations).
    fn add_jacobian(&self, _t: f64, _q: &[f64], _v: &[f64], _c: TangentCoefficients, _m: &mut dyn MatrixAdd) {
    }
}

/// A system with an extra external load.
pub struct WithLoad<'a, S: ?Sized, L: ?Sized> {
    /// The system.
    pub system: &'a S,
    /// The added load.
    pub load: &'a L,
}

impl<S: SecondOrderSystem + ?Sized, L: ExternalLoad + ?Sized> SecondOrderSystem for WithLoad<'_, S, L> {
    type Matrix = S::Matrix;

    fn dim(&self) -> usize {
        self.system.dim()
    }

    fn new_matrix(&self) -> Self::Matrix {
        self.system.new_matrix()
    }

    fn mass_times(&self, a: &[f64], out: &mut [f64]) {
        self.system.mass_times(a, out)
    }

    fn forces(
        &self,
        t: f64,
        q: &[f64],
        v: &[f64],
        f_int: &mut [f64],
        f_ext: &mut [f64],
        tangent: Option<(TangentCoefficients, &mut Self::Matrix)>,
    ) {
        match tangent {
            Some((c, m)) => {
                self.system.forces(t, q, v, f_int, f_ext, Some((c, &mut *m)));
                self.load.add_jacobian(t, q, v, c, m);
            }
            None => self.system.forces(t, q, v, f_int, f_ext, None),
        }
        self.load.add_force(t, q, v, f_ext);
    }

    fn force_floor(&self) -> f64 {
        self.system.force_floor()
    }

    fn update_fraction(&self, q: &[f64], dq: &[f64]) -> f64 {
        self.system.update_fraction(q, dq)
    }
}

/// A constant generalised force vector as an [`ExternalLoad`] (e.g. a frozen
/// aerodynamic load during one sub-iteration).
impl ExternalLoad for [f64] {
    fn add_force(&self, _t: f64, _q: &[f64], _v: &[f64], f: &mut [f64]) {
        for (fi, gi) in f.iter_mut().zip(self) {
            *fi += gi;
        }
    }
}

/// The state (t, q, q̇, q̈) of a second-order system. The acceleration is part of the
/// state (generalised-α needs it); saving and restoring the whole struct restores
/// the integration bit-identically.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Time t \[s\].
    pub t: f64,
    /// Coordinates q.
    pub q: Vec<f64>,
    /// Velocities q̇.
    pub v: Vec<f64>,
    /// Accelerations q̈.
    pub a: Vec<f64>,
}

impl State {
    /// A state at rest at (t, q) with the consistent acceleration M a = g − f(q, 0)
    /// (solved with the Newton matrix of coefficients (1, 0, 0), i.e. M).
    ///
    /// For a singular M (first-order unknowns) the wrapping system should build the
    /// state itself.
    pub fn at_rest<S: SecondOrderSystem>(system: &S, t: f64, q: Vec<f64>) -> Result<Self, SingularMatrix> {
        let n = system.dim();
        let v = vec![0.0; n];
        let (mut fi, mut fe) = (vec![0.0; n], vec![0.0; n]);
        let mut m = system.new_matrix();
        m.set_zero();
        let c = TangentCoefficients { mass: 1.0, damping: 0.0, stiffness: 0.0 };
        system.forces(t, &q, &v, &mut fi, &mut fe, Some((c, &mut m)));
        m.factor()?;
        let mut a: Vec<f64> = fe.iter().zip(&fi).map(|(g, f)| g - f).collect();
        m.solve_in_place(&mut a);
        Ok(Self { t, q, v, a })
    }
}

/// Newton settings of the integrator.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct NewtonSettings {
    /// Relative residual tolerance [-].
    pub tolerance: f64,
    /// Maximum iterations per step [-].
    pub max_iterations: usize,
}

/// What a converged step cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// Newton iterations (linear solves) taken.
    pub iterations: usize,
    /// Tangent assemblies + factorisations among them (the others reused the
    /// factorised matrix).
    pub factorisations: usize,
    /// Final residual norm.
    pub residual: f64,
    /// The residual scale ‖M a‖ + ‖g‖ of the convergence test.
    pub scale: f64,
}

/// Why a step failed.
#[derive(Clone, Debug, PartialEq)]
pub enum StepError {
    /// The Newton matrix was singular.
    Singular(SingularMatrix),
    /// No convergence within the iteration limit (last residual and scale).
    NotConverged {
        /// Residual norm at the last iteration.
        residual: f64,
        /// Residual scale.
        scale: f64,
    },
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepError::Singular(s) => write!(f, "generalised-α: {s}"),
            StepError::NotConverged { residual, scale } => {
                write!(f, "generalised-α: Newton did not converge (residual {residual:e}, scale {scale:e})")
            }
        }
    }
}

impl std::error::Error for StepError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            StepError::Singular(e) => Some(e),
            StepError::NotConverged { .. } => None,
        }
    }
}

/// A computed, not yet committed step.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    /// The state at t + h.
    pub state: State,
    /// Its cost.
    pub report: StepReport,
}

impl Trial {
    /// Makes the trial the current state.
    pub fn commit(self, state: &mut State) {
        *state = self.state;
    }
}

/// Work arrays of the integrator (reused between steps to avoid allocation).
#[derive(Clone, Debug)]
pub struct Workspace<M> {
    matrix: M,
    f_int: Vec<f64>,
    f_ext: Vec<f64>,
    ma: Vec<f64>,
    r: Vec<f64>,
    qf: Vec<f64>,
    vf: Vec<f64>,
    am: Vec<f64>,
    /// The Newton update of the intermediate coordinates q_{n+1−α_f}.
    dqf: Vec<f64>,
}

impl<M: SystemMatrix> Workspace<M> {
    /// Work arrays for a system.
    pub fn new<S: SecondOrderSystem<Matrix = M>>(system: &S) -> Self {
        let n = system.dim();
        Self {
            matrix: system.new_matrix(),
            f_int: vec![0.0; n],
            f_ext: vec![0.0; n],
            ma: vec![0.0; n],
            r: vec![0.0; n],
            qf: vec![0.0; n],
            vf: vec![0.0; n],
            am: vec![0.0; n],
            dqf: vec![0.0; n],
        }
    }

    /// The forces f_int, f_ext at (t, q_f, v_f); with `tangent`, also the Newton
    /// matrix of these coefficients (zeroed first).
    fn forces<S: SecondOrderSystem<Matrix = M>>(
        &mut self,
        system: &S,
        t: f64,
        tangent: Option<TangentCoefficients>,
    ) {
        match tangent {
            Some(c) => {
                self.matrix.set_zero();
                system.forces(
                    t,
                    &self.qf,
                    &self.vf,
                    &mut self.f_int,
                    &mut self.f_ext,
                    Some((c, &mut self.matrix)),
                );
            }
            None => system.forces(t, &self.qf, &self.vf, &mut self.f_int, &mut self.f_ext, None),
        }
    }

    /// The residual r = M a_m + f_int − f_ext of the forces last computed, with its
    /// norm and the scale ‖M a_m‖ + ‖f_ext‖ of the convergence test.
    fn residual<S: SecondOrderSystem<Matrix = M>>(&mut self, system: &S) -> (f64, f64) {
        system.mass_times(&self.am, &mut self.ma);
        for i in 0..system.dim() {
            self.r[i] = self.ma[i] + self.f_int[i] - self.f_ext[i];
        }
        (norm(&self.r), norm(&self.ma) + norm(&self.f_ext))
    }
}

/// The generalised-α integrator.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GeneralizedAlpha {
    /// Spectral radius at infinite frequency ρ∞.
    pub rho_inf: f64,
    /// α_m = (2ρ∞ − 1)/(ρ∞ + 1).
    pub alpha_m: f64,
    /// α_f = ρ∞/(ρ∞ + 1).
    pub alpha_f: f64,
    /// γ = ½ − α_m + α_f.
    pub gamma: f64,
    /// β = ¼(1 − α_m + α_f)².
    pub beta: f64,
    /// Newton settings.
    pub newton: NewtonSettings,
}

/// A Newton iteration reuses the factorised matrix of the previous one when that
/// iteration reduced the residual by more than this factor and the residual is
/// below this fraction of the residual scale (quadratic convergence well under
/// way: the tangent has hardly changed, and the reused matrix still contracts by
/// ≪ 1 per iteration). Otherwise — or if a reused step fails to reduce the
/// residual, which is then undone — the tangent is rebuilt. Measured: with stiff
/// axial oscillations of large amplitude in the state, reuse on the contraction
/// test alone diverged.
const REUSE_CONTRACTION: f64 = 0.05;

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

impl GeneralizedAlpha {
    /// The scheme of spectral radius `rho_inf` ∈ [0, 1] (Chung & Hulbert 1993, Eq. 25).
    ///
    /// # Panics
    /// If ρ∞ is outside [0, 1].
    pub fn new(rho_inf: f64, newton: NewtonSettings) -> Self {
        assert!((0.0..=1.0).contains(&rho_inf), "generalised-α: ρ∞ = {rho_inf} outside [0, 1]");
        let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let alpha_f = rho_inf / (rho_inf + 1.0);
        let gamma = 0.5 - alpha_m + alpha_f;
        let beta = 0.25 * (1.0 - alpha_m + alpha_f).powi(2);
        Self { rho_inf, alpha_m, alpha_f, gamma, beta, newton }
    }

    /// From the solver configuration (ρ∞, Newton tolerance and iteration limit).
    pub fn from_config(c: &crate::config::SolverConfig) -> Self {
        Self::new(
            c.rho_inf,
            NewtonSettings { tolerance: c.newton_tolerance, max_iterations: c.newton_max_iterations },
        )
    }

    /// The Newton matrix coefficients for step h.
    pub fn coefficients(&self, h: f64) -> TangentCoefficients {
        TangentCoefficients {
            mass: (1.0 - self.alpha_m) / (self.beta * h * h),
            damping: (1.0 - self.alpha_f) * self.gamma / (self.beta * h),
            stiffness: 1.0 - self.alpha_f,
        }
    }

    /// One step of size h from `state` (not modified), predicted with
    /// q_{n+1} = qₙ + h vₙ, i.e. a_{n+1} = −((½ − β)/β) aₙ.
    ///
    /// Not the constant-acceleration predictor a_{n+1} = aₙ: with little numerical
    /// dissipation the stiff axial modes (ωh ~ 40 at Δt = 1e-4 s) keep a small,
    /// step-to-step alternating motion whose accelerations are huge; repeating them
    /// displaces the predictor by βh²·2aₙ, far outside Newton's convergence region
    /// (measured: Newton diverged after 0.23 s of the large-amplitude free vibration
    /// at ρ∞ = 1). The displacement predictor is off by O(h²a) in q for every mode.
    pub fn trial_step<S: SecondOrderSystem>(
        &self,
        system: &S,
        state: &State,
        h: f64,
        ws: &mut Workspace<S::Matrix>,
    ) -> Result<Trial, StepError> {
        let c = -(0.5 - self.beta) / self.beta;
        let guess = state.a.iter().map(|a| c * a).collect();
        self.trial_step_from(system, state, h, guess, ws)
    }

    /// One step of size h from `state` (not modified), starting Newton at
    /// a_{n+1} = `guess` (e.g. the previous sub-iteration's trial acceleration).
    ///
    /// Newton iterates on a_{n+1} (q_{n+1}, v_{n+1} follow from the Newmark
    /// relations): computing a from q would divide round-off in q by βh².
    pub fn trial_step_from<S: SecondOrderSystem>(
        &self,
        system: &S,
        state: &State,
        h: f64,
        guess: Vec<f64>,
        ws: &mut Workspace<S::Matrix>,
    ) -> Result<Trial, StepError> {
        let n = system.dim();
        assert_eq!(guess.len(), n, "generalised-α: guess has the wrong size");
        let c = self.coefficients(h);
        let tf = state.t + (1.0 - self.alpha_f) * h;
        let mut a = guess;
        let mut q = vec![0.0; n];
        let mut v = vec![0.0; n];
        let floor = system.force_floor();
        let bh2 = self.beta * h * h;
        let mut last = (f64::INFINITY, 0.0);
        let (mut factorised, mut factorisations, mut previous) = (false, 0, f64::INFINITY);
        // Iteration 0 (the predictor) never converges in practice: it builds the
        // tangent with the forces. Later iterations first check the residual with
        // forces only, and then either reuse the factorised matrix (see
        // `REUSE_CONTRACTION`) or rebuild it. A reused step that does not reduce the
        // residual is undone and redone with a fresh tangent.
        let mut rebuild = true;
        let mut undo: Option<Vec<f64>> = None;
        for it in 0..=self.newton.max_iterations {
            self.newmark_update(state, h, &a, &mut q, &mut v, ws);
            let has_more = it < self.newton.max_iterations;
            let tangent_built = rebuild && has_more;
            ws.forces(system, tf, tangent_built.then_some(c));
            let (res, scale) = ws.residual(system);
            last = (res, scale);
            if let Some(before) = undo.take() {
                if res >= previous || res.is_nan() {
                    a = before;
                    rebuild = true;
                    continue;
                }
            }
            if res <= self.newton.tolerance * scale + floor {
                let state = State { t: state.t + h, q, v, a };
                let report = StepReport { iterations: it, factorisations, residual: res, scale };
                return Ok(Trial { state, report });
            }
            if !has_more || !res.is_finite() {
                break;
            }
            let reuse = !tangent_built
                && factorised
                && res < REUSE_CONTRACTION * previous
                && res < REUSE_CONTRACTION * scale;
            if reuse {
                undo = Some(a.clone());
            } else {
                if !tangent_built {
                    ws.forces(system, tf, Some(c));
                }
                ws.matrix.factor().map_err(StepError::Singular)?;
                factorised = true;
                factorisations += 1;
            }
            previous = res;
            rebuild = false;
            // ∂r/∂a_{n+1} = βh²(c_m M + c_c C + c_k K): Δq = −S⁻¹r, Δa = Δq/(βh²),
            // limited by the system (Δq_{n+1−α_f} = (1 − α_f)Δq).
            ws.matrix.solve_in_place(&mut ws.r);
            for i in 0..n {
                ws.dqf[i] = -(1.0 - self.alpha_f) * ws.r[i];
            }
            let fraction = system.update_fraction(&ws.qf, &ws.dqf);
            for i in 0..n {
                a[i] -= fraction * ws.r[i] / bh2;
            }
        }
        Err(StepError::NotConverged { residual: last.0, scale: last.1 })
    }

    /// The Newmark relations q_{n+1} = qₙ + h vₙ + h²((½ − β)aₙ + β a_{n+1}),
    /// v_{n+1} = vₙ + h((1 − γ)aₙ + γ a_{n+1}) into `q`, `v`, and the generalised-α
    /// intermediate values q_{n+1−α_f}, v_{n+1−α_f}, a_{n+1−α_m} into `ws`.
    fn newmark_update<M>(
        &self,
        state: &State,
        h: f64,
        a: &[f64],
        q: &mut [f64],
        v: &mut [f64],
        ws: &mut Workspace<M>,
    ) {
        let (am_, af, gamma, beta) = (self.alpha_m, self.alpha_f, self.gamma, self.beta);
        let bh2 = beta * h * h;
        for i in 0..q.len() {
            q[i] = state.q[i] + h * state.v[i] + h * h * (0.5 - beta) * state.a[i] + bh2 * a[i];
            v[i] = state.v[i] + h * ((1.0 - gamma) * state.a[i] + gamma * a[i]);
            ws.qf[i] = (1.0 - af) * q[i] + af * state.q[i];
            ws.vf[i] = (1.0 - af) * v[i] + af * state.v[i];
            ws.am[i] = (1.0 - am_) * a[i] + am_ * state.a[i];
        }
    }

    /// A committed step: `state` advances by h on success and is unchanged on failure.
    pub fn step<S: SecondOrderSystem>(
        &self,
        system: &S,
        state: &mut State,
        h: f64,
        ws: &mut Workspace<S::Matrix>,
    ) -> Result<StepReport, StepError> {
        let trial = self.trial_step(system, state, h, ws)?;
        let report = trial.report;
        trial.commit(state);
        Ok(report)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::linalg::DenseMatrix;

    /// A Duffing oscillator m ẍ + c ẋ + k x + k₃ x³ = F₀ cos(ω t) plus a first-order
    /// unknown y: R ẏ + y − x = 0 (zero mass row), to exercise singular M.
    struct Duffing {
        m: f64,
        c: f64,
        k: f64,
        k3: f64,
        r: f64,
    }

    impl SecondOrderSystem for Duffing {
        type Matrix = DenseMatrix;
        fn dim(&self) -> usize {
            2
        }
        fn new_matrix(&self) -> DenseMatrix {
            DenseMatrix::zeros(2)
        }
        fn mass_times(&self, a: &[f64], out: &mut [f64]) {
            out[0] = self.m * a[0];
            out[1] = 0.0;
        }
        fn forces(
            &self,
            t: f64,
            q: &[f64],
            v: &[f64],
            fi: &mut [f64],
            fe: &mut [f64],
            tangent: Option<(TangentCoefficients, &mut DenseMatrix)>,
        ) {
            fi[0] = self.c * v[0] + self.k * q[0] + self.k3 * q[0].powi(3);
            fi[1] = self.r * v[1] + q[1] - q[0];
            fe[0] = 0.3 * (7.0 * t).cos();
            fe[1] = 0.0;
            if let Some((c, m)) = tangent {
                m.add(
                    0,
                    0,
                    c.mass * self.m
                        + c.damping * self.c
                        + c.stiffness * (self.k + 3.0 * self.k3 * q[0] * q[0]),
                );
                m.add(1, 1, c.damping * self.r + c.stiffness);
                m.add(1, 0, -c.stiffness);
            }
        }
        fn force_floor(&self) -> f64 {
            1e-14
        }
    }

    fn run(rho: f64, h: f64, t_end: f64) -> State {
        let sys = Duffing { m: 1.0, c: 0.1, k: 4.0, k3: 2.0, r: 0.5 };
        let ga = GeneralizedAlpha::new(rho, NewtonSettings { tolerance: 1e-12, max_iterations: 20 });
        // x(0) = 1, ẋ(0) = 0, y(0) = 0. Consistent initial values: m ẍ = F(0) − k x − k₃x³
        // = 0.3 − 4 − 2; R ẏ = x − y → ẏ = 2; ÿ = (ẋ − ẏ)/R = −4.
        let s0 = State { t: 0.0, q: vec![1.0, 0.0], v: vec![0.0, 2.0], a: vec![0.3 - 6.0, -4.0] };
        let mut s = s0;
        let mut ws = Workspace::new(&sys);
        let steps = (t_end / h).round() as usize;
        for _ in 0..steps {
            ga.step(&sys, &mut s, h, &mut ws).expect("generalised-α: Duffing step");
        }
        s
    }

    #[test]
    fn second_order_convergence_in_time() {
        // Self-convergence: halving h divides the error by ~4 (second order), for
        // ρ∞ = 1 and ρ∞ = 0.6, including the massless first-order row.
        for rho in [1.0, 0.6] {
            let reference = run(rho, 1.0 / 3200.0, 2.0);
            let e1 = run(rho, 1.0 / 100.0, 2.0);
            let e2 = run(rho, 1.0 / 200.0, 2.0);
            for k in 0..2 {
                let (d1, d2) = ((e1.q[k] - reference.q[k]).abs(), (e2.q[k] - reference.q[k]).abs());
                let order = (d1 / d2).log2();
                assert!(order > 1.8 && order < 2.3, "beam::dynamics: ρ∞ = {rho}, unknown {k}: order {order}");
            }
        }
    }

    #[test]
    fn trial_does_not_modify_state_and_commit_does() {
        let sys = Duffing { m: 1.0, c: 0.0, k: 1.0, k3: 0.0, r: 1.0 };
        let ga = GeneralizedAlpha::new(0.8, NewtonSettings { tolerance: 1e-12, max_iterations: 10 });
        let s0 = State { t: 0.0, q: vec![1.0, 1.0], v: vec![0.0, 0.0], a: vec![-0.7, 0.0] };
        let mut s = s0.clone();
        let mut ws = Workspace::new(&sys);
        let t1 = ga.trial_step(&sys, &s, 0.01, &mut ws).unwrap();
        let t2 = ga.trial_step(&sys, &s, 0.01, &mut ws).unwrap();
        assert_eq!(s, s0, "beam::dynamics: trial_step modified the state");
        assert_eq!(t1, t2, "beam::dynamics: trials from the same state differ");
        t1.clone().commit(&mut s);
        assert_eq!(s, t1.state);
        let json = serde_json::to_string(&s).unwrap();
        let back: State = serde_json::from_str(&json).unwrap();
        assert_eq!(back, s, "beam::dynamics: State JSON round trip");
    }

    #[test]
    fn coefficients_match_chung_hulbert() {
        let ga = GeneralizedAlpha::new(1.0, NewtonSettings { tolerance: 1e-8, max_iterations: 5 });
        assert_eq!((ga.alpha_m, ga.alpha_f, ga.gamma, ga.beta), (0.5, 0.5, 0.5, 0.25));
        let ga = GeneralizedAlpha::new(0.0, NewtonSettings { tolerance: 1e-8, max_iterations: 5 });
        assert_eq!((ga.alpha_m, ga.alpha_f, ga.gamma, ga.beta), (-1.0, 0.0, 1.5, 1.0));
    }
}
