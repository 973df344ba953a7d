//! Static equilibrium F_elastic(q) = g by Newton's method with adaptive load
//! stepping (for the elastica and for the paper's initial static deflection).
//!
//! The load is followed along the straight path g(λ) = (1 − λ)g₀ + λg₁ from a known
//! equilibrium (q₀ under g₀) to the target g₁; each increment is a full Newton solve
//! with the analytic tangent. An increment that fails (no convergence, singular
//! tangent) is halved and retried from the last equilibrium; easy increments grow.
//! Convergence: ‖F(q) − g(λ)‖ ≤ tol·‖g(λ)‖ + floor.
//!
//! [`deflect_point_to`] finds the static shape that puts a material point at a given
//! height z by a vertical dead point load P there, P found by the secant method on
//! z(P) (paper §3.1: the beam released from a static deflection).
//!
//! # References
//! - K.-J. Bathe, *Finite Element Procedures*, 2nd ed., §8.4 (incremental Newton).
//! - Paper §3.1.

use super::dynamics::SecondOrderSystem;
use super::linalg::SystemMatrix;
use super::model::BeamModel;

/// Settings of the static solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticSettings {
    /// Relative residual tolerance [-].
    pub tolerance: f64,
    /// Maximum Newton iterations per increment.
    pub max_iterations: usize,
    /// Number of load increments to start with.
    pub increments: usize,
    /// Smallest increment of λ before giving up.
    pub min_increment: f64,
}

impl Default for StaticSettings {
    fn default() -> Self {
        Self { tolerance: 1e-10, max_iterations: 25, increments: 4, min_increment: 1e-4 }
    }
}

/// A static equilibrium.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticSolution {
    /// Free coordinates.
    pub q: Vec<f64>,
    /// Accepted load increments.
    pub increments: usize,
    /// Total Newton iterations.
    pub iterations: usize,
}

/// The static solver failed.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticError {
    /// Load factor λ reached.
    pub lambda: f64,
    /// Why.
    pub reason: String,
}

impl std::fmt::Display for StaticError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "beam::static_solver: stopped at λ = {}: {}", self.lambda, self.reason)
    }
}

impl std::error::Error for StaticError {}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// Newton at a fixed load; Ok(iterations) or Err(reason). `q` is updated in place.
fn newton(model: &BeamModel, q: &mut [f64], g: &[f64], s: &StaticSettings) -> Result<usize, String> {
    let mut k = model.new_matrix();
    let floor = model.force_floor();
    let gn = norm(g);
    let mut r = vec![0.0; q.len()];
    for it in 0..=s.max_iterations {
        k.set_zero();
        r.fill(0.0);
        model.add_elastic_force_tangent(q, &mut r, Some((1.0, &mut k)));
        for (ri, gi) in r.iter_mut().zip(g) {
            *ri -= gi;
        }
        let res = norm(&r);
        if !res.is_finite() {
            return Err("non-finite residual".into());
        }
        if res <= s.tolerance * gn + floor {
            return Ok(it);
        }
        if it == s.max_iterations {
            break;
        }
        k.factor().map_err(|e| e.to_string())?;
        k.solve_in_place(&mut r);
        for (qi, d) in q.iter_mut().zip(&r) {
            *qi -= d;
        }
    }
    Err(format!("no convergence in {} iterations (load {gn:e})", s.max_iterations))
}

/// Equilibrium under `g1`, following the load from `g0` (under which `q0` is in
/// equilibrium).
pub fn solve_from(
    model: &BeamModel,
    q0: &[f64],
    g0: &[f64],
    g1: &[f64],
    s: &StaticSettings,
) -> Result<StaticSolution, StaticError> {
    let mut q = q0.to_vec();
    let mut lambda = 0.0;
    let mut dl = 1.0 / s.increments.max(1) as f64;
    let (mut increments, mut iterations) = (0, 0);
    while lambda < 1.0 {
        let target = (lambda + dl).min(1.0);
        let g: Vec<f64> = g0.iter().zip(g1).map(|(a, b)| (1.0 - target) * a + target * b).collect();
        let mut trial = q.clone();
        match newton(model, &mut trial, &g, s) {
            Ok(it) => {
                q = trial;
                lambda = target;
                increments += 1;
                iterations += it;
                if it <= 4 {
                    dl *= 1.5;
                }
            }
            Err(reason) => {
                dl *= 0.5;
                if dl < s.min_increment {
                    return Err(StaticError { lambda, reason });
                }
            }
        }
    }
    Ok(StaticSolution { q, increments, iterations })
}

/// Equilibrium under `g`, from the straight reference configuration.
pub fn solve(model: &BeamModel, g: &[f64], s: &StaticSettings) -> Result<StaticSolution, StaticError> {
    let zero = vec![0.0; g.len()];
    solve_from(model, &model.reference(), &zero, g, s)
}

/// A static deflection reached by a vertical dead load at a material point.
#[derive(Clone, Debug, PartialEq)]
pub struct PointDeflection {
    /// The equilibrium.
    pub q: Vec<f64>,
    /// The vertical load P \[N\] at the point.
    pub load: f64,
    /// The point's height z reached \[m\].
    pub z: f64,
    /// Secant iterations.
    pub iterations: usize,
}

/// The static shape under a vertical dead load P at material point X that puts
/// the point at height `z_target` (|z − z_target| ≤ 1e-8·L), P by the secant
/// method started from the linear estimate.
pub fn deflect_point_to(
    model: &BeamModel,
    x: f64,
    z_target: f64,
    s: &StaticSettings,
) -> Result<PointDeflection, StaticError> {
    let unit = model.point_load(x, [0.0, 1.0]);
    let scaled = |p: f64| unit.iter().map(|u| u * p).collect::<Vec<f64>>();
    let z0 = model.position(&model.reference(), x)[1];
    // Linear estimate: K₀ δq = unit → dz/dP.
    let mut k0 = model.tangent_stiffness(&model.reference());
    k0.factor().map_err(|e| StaticError { lambda: 0.0, reason: e.to_string() })?;
    let mut dq = unit.clone();
    k0.solve_in_place(&mut dq);
    let q_lin: Vec<f64> = model.reference().iter().zip(&dq).map(|(a, b)| a + b).collect();
    let dzdp = model.position(&q_lin, x)[1] - z0;
    // The static residual tolerance (1e-10) limits z to ~1e-10 relative.
    let tol = 1e-8 * model.length();
    let (mut p_prev, mut z_prev) = (0.0, z0);
    let mut q = model.reference();
    let mut p = (z_target - z0) / dzdp;
    for it in 1..=50 {
        let sol = solve_from(model, &q, &scaled(p_prev), &scaled(p), s)?;
        let z = model.position(&sol.q, x)[1];
        if (z - z_target).abs() <= tol {
            return Ok(PointDeflection { q: sol.q, load: p, z, iterations: it });
        }
        if z == z_prev {
            return Err(StaticError { lambda: 1.0, reason: format!("secant stagnated at z = {z}") });
        }
        let p_next = p + (z_target - z) * (p - p_prev) / (z - z_prev);
        (p_prev, z_prev, q) = (p, z, sol.q);
        p = p_next;
    }
    Err(StaticError { lambda: 1.0, reason: "secant on the point load did not converge".into() })
}
