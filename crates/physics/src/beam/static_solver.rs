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
use super::linalg::{BandMatrix, SingularMatrix, SystemMatrix};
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
    pub reason: StaticFailure,
}

impl std::fmt::Display for StaticError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "beam::static_solver: stopped at λ = {}: {}", self.lambda, self.reason)
    }
}

impl std::error::Error for StaticError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.reason)
    }
}

/// Why the static solver stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum StaticFailure {
    /// The Newton residual became non-finite.
    NonFiniteResidual,
    /// The tangent stiffness (or, for the consistent initial acceleration, the mass
    /// matrix) could not be factorised.
    Singular(SingularMatrix),
    /// Newton did not converge within its iteration limit at the smallest load
    /// increment.
    NotConverged {
        /// The iteration limit.
        iterations: usize,
        /// ‖g(λ)‖ of the increment.
        load: f64,
    },
    /// The secant on the point load stagnated: z(P) did not change.
    SecantStagnated {
        /// The height z \[m\] it stagnated at.
        z: f64,
    },
    /// The secant on the point load did not reach the height in 50 iterations.
    SecantNotConverged,
}

impl std::fmt::Display for StaticFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StaticFailure::NonFiniteResidual => f.write_str("non-finite residual"),
            StaticFailure::Singular(e) => write!(f, "{e}"),
            StaticFailure::NotConverged { iterations, load } => {
                write!(f, "no convergence in {iterations} iterations (load {load:e})")
            }
            StaticFailure::SecantStagnated { z } => write!(f, "secant stagnated at z = {z}"),
            StaticFailure::SecantNotConverged => f.write_str("secant on the point load did not converge"),
        }
    }
}

impl std::error::Error for StaticFailure {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            StaticFailure::Singular(e) => Some(e),
            _ => None,
        }
    }
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// The residual F(q) − g into `r` and the tangent ∂F/∂q into `k`.
fn assemble(model: &BeamModel, q: &[f64], g: &[f64], k: &mut BandMatrix, r: &mut [f64]) {
    k.set_zero();
    r.fill(0.0);
    model.add_elastic_force_tangent(q, r, Some((1.0, k)));
    for (ri, gi) in r.iter_mut().zip(g) {
        *ri -= gi;
    }
}

/// The Newton correction q ← q − K⁻¹ r (`r` is overwritten).
fn correct(k: &mut BandMatrix, r: &mut [f64], q: &mut [f64]) -> Result<(), StaticFailure> {
    k.factor().map_err(StaticFailure::Singular)?;
    k.solve_in_place(r);
    for (qi, d) in q.iter_mut().zip(r.iter()) {
        *qi -= d;
    }
    Ok(())
}

/// Newton at a fixed load; Ok(iterations) or Err(reason). `q` is updated in place.
fn newton(model: &BeamModel, q: &mut [f64], g: &[f64], s: &StaticSettings) -> Result<usize, StaticFailure> {
    let mut k = model.new_matrix();
    let floor = model.force_floor();
    let gn = norm(g);
    let mut r = vec![0.0; q.len()];
    for it in 0..=s.max_iterations {
        assemble(model, q, g, &mut k, &mut r);
        let res = norm(&r);
        if !res.is_finite() {
            return Err(StaticFailure::NonFiniteResidual);
        }
        if res <= s.tolerance * gn + floor {
            return Ok(it);
        }
        if it == s.max_iterations {
            break;
        }
        correct(&mut k, &mut r, q)?;
    }
    Err(StaticFailure::NotConverged { iterations: s.max_iterations, load: gn })
}

/// One Newton step at the load `g` whatever the residual: q ← q − K(q)⁻¹ (F(q) − g).
fn newton_step(model: &BeamModel, q: &mut [f64], g: &[f64]) -> Result<(), StaticFailure> {
    let mut k = model.new_matrix();
    let mut r = vec![0.0; q.len()];
    assemble(model, q, g, &mut k, &mut r);
    correct(&mut k, &mut r, q)?;
    if q.iter().all(|v| v.is_finite()) { Ok(()) } else { Err(StaticFailure::NonFiniteResidual) }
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
    k0.factor().map_err(|e| StaticError { lambda: 0.0, reason: StaticFailure::Singular(e) })?;
    let mut dq = unit.clone();
    k0.solve_in_place(&mut dq);
    let q_lin: Vec<f64> = model.reference().iter().zip(&dq).map(|(a, b)| a + b).collect();
    let dzdp = model.position(&q_lin, x)[1] - z0;
    // The static residual tolerance (1e-10) limits z to ~1e-10 relative (through a
    // soft joint more: the Newton step past the test below).
    let tol = 1e-8 * model.length();
    let (mut p_prev, mut z_prev) = (0.0, z0);
    let mut q = model.reference();
    let mut p = (z_target - z0) / dzdp;
    for it in 1..=50 {
        let mut sol = solve_from(model, &q, &scaled(p_prev), &scaled(p), s)?;
        let mut z = model.position(&sol.q, x)[1];
        if z == z_prev {
            // The change of P was inside the solve's convergence test (the residual
            // tolerance and the round-off floor `force_floor`), so it kept the shape:
            // a soft joint (`beam.hinge`) moves z far per newton of residual. One
            // Newton step past the test resolves it.
            newton_step(model, &mut sol.q, &scaled(p))
                .map_err(|reason| StaticError { lambda: 1.0, reason })?;
            z = model.position(&sol.q, x)[1];
        }
        if (z - z_target).abs() <= tol {
            return Ok(PointDeflection { q: sol.q, load: p, z, iterations: it });
        }
        if z == z_prev {
            return Err(StaticError { lambda: 1.0, reason: StaticFailure::SecantStagnated { z } });
        }
        let p_next = p + (z_target - z) * (p - p_prev) / (z - z_prev);
        (p_prev, z_prev, q) = (p, z, sol.q);
        p = p_next;
    }
    Err(StaticError { lambda: 1.0, reason: StaticFailure::SecantNotConverged })
}

/// The initial state of the configuration (paper §3.1): at rest, straight, or in
/// the static shape under a vertical point load at `deflection_position` (default
/// the tip) that puts that point at `tip_deflection`; the acceleration is
/// consistent with the model's loads at t = 0.
pub fn initial_state(
    model: &BeamModel,
    initial: &crate::config::InitialConfig,
    s: &StaticSettings,
) -> Result<super::dynamics::State, StaticError> {
    let q = if initial.tip_deflection == 0.0 {
        model.reference()
    } else {
        let x = initial.deflection_position.unwrap_or(model.length());
        deflect_point_to(model, x, initial.tip_deflection, s)?.q
    };
    super::dynamics::State::at_rest(model, 0.0, q)
        .map_err(|e| StaticError { lambda: 0.0, reason: StaticFailure::Singular(e) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::beam::mesh::Mesh;
    use crate::beam::model::Discretisation;
    use crate::beam::section::SectionField;
    use crate::config::{BeamConfig, Curvature, EndCondition, PatchConfig};

    /// docs/reference/validation-data.md "Beam" (EI = 4.21875e-4 N m², L = 0.13 m).
    const EI: f64 = 4.21875e-4;
    const L: f64 = 0.13;

    fn bare() -> PatchConfig {
        PatchConfig { length: 0.0, ..PatchConfig::paper_default() }
    }

    #[test]
    fn initial_state_puts_the_tip_at_the_configured_height() {
        let m = BeamModel::new(&BeamConfig { elements: 6, ..BeamConfig::paper_default() }, &bare()).unwrap();
        let init = crate::config::InitialConfig { tip_deflection: 0.01, deflection_position: None };
        let s = initial_state(&m, &init, &StaticSettings::default()).unwrap();
        assert!((m.position(&s.q, L)[1] - 0.01).abs() <= 1e-8 * L, "beam::static_solver: initial tip z");
        assert!(s.v.iter().all(|v| *v == 0.0));
        // At rest in static equilibrium under the (removed) tip load: M a = −F(q) ≠ 0.
        assert!(s.a.iter().any(|a| a.abs() > 0.0));
        let straight = initial_state(
            &m,
            &crate::config::InitialConfig { tip_deflection: 0.0, deflection_position: None },
            &StaticSettings::default(),
        )
        .unwrap();
        assert_eq!(straight.q, m.reference());
    }

    /// Released from the beam's centre (paper §3.1): the centre reaches the
    /// configured height, and in the linear range the tip follows the
    /// Euler–Bernoulli cantilever under a point load at a = L/2:
    /// w(L)/w(a) = (3L − a)/(2a) = 2.5 (Gere & Timoshenko, Mechanics of Materials,
    /// Table D-1, case 5). Nonlinear correction O((w/L)²) ~ 1e-6 at w = 1e-4 m:
    /// tolerance 1e-5 relative.
    #[test]
    fn initial_state_deflects_the_configured_point() {
        let m = BeamModel::new(&BeamConfig { elements: 6, ..BeamConfig::paper_default() }, &bare()).unwrap();
        let init = crate::config::InitialConfig { tip_deflection: 1e-4, deflection_position: Some(L / 2.0) };
        let s = initial_state(&m, &init, &StaticSettings::default()).unwrap();
        let (centre, tip) = (m.position(&s.q, L / 2.0)[1], m.position(&s.q, L)[1]);
        assert!((centre - 1e-4).abs() <= 1e-8 * L, "beam::static_solver: centre z {centre}");
        let ratio = tip / centre;
        assert!((ratio / 2.5 - 1.0).abs() <= 1e-5, "beam::static_solver: tip/centre {ratio}, EB 2.5");
    }

    /// A Newton that may not iterate fails at the smallest increment; the error
    /// keeps its cause (the typed failure, as `source`) and says it in the message.
    #[test]
    fn a_failure_carries_its_typed_cause() {
        let m = BeamModel::new(&BeamConfig { elements: 4, ..BeamConfig::paper_default() }, &bare()).unwrap();
        let settings = StaticSettings { max_iterations: 0, ..StaticSettings::default() };
        let e = solve(&m, &m.tip_load([0.0, 1e-3]), &settings).unwrap_err();
        assert!(
            matches!(e.reason, StaticFailure::NotConverged { iterations: 0, .. }),
            "beam::static_solver: {e:?}"
        );
        let source = std::error::Error::source(&e).expect("beam::static_solver: StaticError has a source");
        assert_eq!(source.to_string(), e.reason.to_string(), "beam::static_solver: source");
        assert!(
            e.to_string()
                .starts_with("beam::static_solver: stopped at λ = 0: no convergence in 0 iterations"),
            "beam::static_solver: message {e}"
        );
    }

    #[test]
    fn small_tip_load_gives_linear_cantilever_deflection() {
        // Euler–Bernoulli: δ = PL³/(3EI); P = 1e-5 N → δ = 1.7e-5 m (linear range:
        // the nonlinear correction is O((δ/L)²) ~ 1e-8). Tolerance 1e-6 relative.
        let m = BeamModel::new(&BeamConfig::paper_default(), &bare()).unwrap();
        let p = 1e-5;
        let s = solve(&m, &m.tip_load([0.0, p]), &StaticSettings::default()).unwrap();
        let d = m.position(&s.q, L)[1];
        let exact = p * L.powi(3) / (3.0 * EI);
        assert!((d / exact - 1.0).abs() < 1e-6, "beam::static_solver/element: δ = {d} vs {exact}");
    }

    #[test]
    fn stepped_section_with_unaligned_patch_matches_hand_calculation() {
        // Tip load P, linear: δ = P ∫₀ᴸ (L − x)²/EI(x) dx = P Σ ((L − a)³ − (L − b)³)/(3 EIᵢ)
        // over the bare / patched / bare segments.
        let seg = |a: f64, b: f64, ei: f64| ((L - a).powi(3) - (L - b).powi(3)) / (3.0 * ei);
        let p = 1e-5;
        let deflection_of = |m: BeamModel, offset: f64, length: f64| {
            let (eb, ep) = (m.sections.bare.ei, m.sections.patched.ei);
            let exact =
                p * (seg(0.0, offset, eb) + seg(offset, offset + length, ep) + seg(offset + length, L, eb));
            let s = solve(&m, &m.tip_load([0.0, p]), &StaticSettings::default()).unwrap();
            (m.position(&s.q, L)[1], exact, m)
        };
        let deflection = |elements: usize, offset: f64, length: f64| {
            let beam = BeamConfig { elements, ..BeamConfig::paper_default() };
            let patch = PatchConfig { offset, length, ..PatchConfig::paper_default() };
            deflection_of(BeamModel::new(&beam, &patch).unwrap(), offset, length)
        };
        // Patch edges on nodes (0.01, 0.06 with 13 elements): the exact solution is
        // piecewise cubic, so the Hermite elements reproduce it (1e-6).
        let (d, exact, _) = deflection(13, 0.01, 0.05);
        assert!((d / exact - 1.0).abs() < 1e-6, "beam::section/element: aligned stepped δ = {d} vs {exact}");
        // Patch [0.013, 0.06): an edge inside element 2. The curvature jump inside an
        // element is not representable by the cubic: a first-order error (measured
        // 2.3 %, 0.77 %, 0.51 % with 13, 26, 52 elements; the constant depends on
        // where the edge falls in its element). It must decrease, and by at least 3×
        // from 13 to 52 elements.
        let mut errors = Vec::new();
        for n in [13, 26, 52] {
            let (d, exact, m) = deflection(n, 0.013, 0.047);
            errors.push((d / exact - 1.0).abs());
            if n == 13 {
                // The mass is integrated exactly: ρA_b L + (ρA_p − ρA_b)·0.047.
                let mass =
                    m.sections.bare.rho_a * L + (m.sections.patched.rho_a - m.sections.bare.rho_a) * 0.047;
                let total: f64 = m
                    .elements
                    .iter()
                    .map(|el| {
                        let mi = el.mass_integrals();
                        mi[0][0] + mi[0][2] + mi[2][0] + mi[2][2]
                    })
                    .sum();
                assert!((total / mass - 1.0).abs() < 1e-13, "beam::element: patched mass {total} vs {mass}");
            }
        }
        assert!(
            errors[1] < errors[0] && errors[2] < errors[1] && errors[2] < errors[0] / 3.0,
            "beam::element: stepped errors {errors:?}"
        );
        // With the nodes snapped onto the patch edges the solution is exact again.
        let beam = BeamConfig::paper_default();
        let patch = PatchConfig { offset: 0.013, length: 0.047, ..PatchConfig::paper_default() };
        let mesh = Mesh::chain_snapped(L, 13, &[0.013, 0.06]);
        let sections = SectionField::new(&beam, &patch).unwrap();
        let m = BeamModel::with_mesh(mesh, sections, beam.root, beam.tip, Discretisation::from_config(&beam));
        let (d, exact, _) = deflection_of(m, 0.013, 0.047);
        assert!((d / exact - 1.0).abs() < 1e-6, "beam::mesh: snapped stepped δ = {d} vs {exact}");
    }

    #[test]
    fn hinge_transmits_force_but_no_moment() {
        // Clamped–clamped beam with a hinge at mid-span and a small load P there:
        // each half is a cantilever carrying P/2 at its tip, δ = (P/2)(L/2)³/(3EI).
        let mesh = Mesh::chain_with_hinges(L, 8, &[4]);
        let sections = SectionField::new(&BeamConfig::paper_default(), &bare()).unwrap();
        let disc = Discretisation::from_config(&BeamConfig {
            curvature: Curvature::Exact,
            ..BeamConfig::paper_default()
        });
        let m = BeamModel::with_mesh(mesh, sections, EndCondition::Clamped, EndCondition::Clamped, disc);
        // P small enough that membrane stiffening, ~(N L²/EI) ∝ P², is < 1e-8.
        let p = 1e-7;
        let s = solve(&m, &m.point_load(L / 2.0, [0.0, p]), &StaticSettings::default()).unwrap();
        let d = m.position(&s.q, L / 2.0)[1];
        let exact = 0.5 * p * (L / 2.0).powi(3) / (3.0 * EI);
        assert!((d / exact - 1.0).abs() < 1e-6, "beam::mesh (hinge): δ = {d} vs {exact}");
        // The slopes on the two sides of the hinge differ (a kink), ±3δ/(L/2)·½.
        let node = &m.mesh.nodes[4];
        let e = m.expand(&s.q);
        let (left, right) = (e[node.slope_left + 1], e[node.slope_right + 1]);
        assert!(
            left > 0.0 && right < 0.0 && (left + right).abs() < 1e-9 * left,
            "beam::mesh: hinge slopes {left}, {right}"
        );
    }

    #[test]
    fn pinned_pinned_has_no_spurious_axial_mode() {
        // Euler–Bernoulli pinned–pinned: f_n = n²π/(2L²)·√(EI/ρA) = 13.1723, 52.689 Hz.
        // The 2-point axial rule alone has a zero-energy mode (no slope prescribed);
        // the default stabilisation removes it (beam::element docs).
        use crate::beam::damping::modes;
        let eb = |n: f64| n * n * std::f64::consts::PI / (2.0 * L * L) * (EI / 0.021f64).sqrt();
        let pp = BeamConfig {
            root: EndCondition::Pinned,
            tip: EndCondition::Pinned,
            ..BeamConfig::paper_default()
        };
        let f = modes(&BeamModel::new(&pp, &bare()).unwrap()).frequencies_hz();
        for (i, fi) in f[..2].iter().enumerate() {
            let e = eb(i as f64 + 1.0);
            assert!((fi / e - 1.0).abs() < 1e-3, "beam::element: pinned–pinned f{} = {fi} vs {e}", i + 1);
        }
        let unstabilised = BeamConfig { axial_stabilisation: 0.0, ..pp };
        let f0 = modes(&BeamModel::new(&unstabilised, &bare()).unwrap()).frequencies_hz()[0];
        assert!(f0 < 0.1, "beam::element: expected the 2-point rule's zero-energy mode, got f = {f0}");
    }
}

#[cfg(test)]
mod hinged_tests {
    use super::*;

    /// The `hinged_flag` preset's beam (a soft joint, k_θ = 1e-3 N m/rad, at L/6)
    /// released from a 0.04 m tip deflection (Fig. 8's `free_vibration` setting, as
    /// `cargo xtask paper --preset hinged_flag` runs it). Through the soft joint the
    /// tip moves far more per newton of residual than the cantilever's, so the solve's
    /// convergence test (its tolerance relative to the load, its round-off floor) no
    /// longer resolves z to 1e-8 L: the secant's correction of P was inside it and the
    /// solve returned the same shape (z = 0.03999996 m on `hinged_flag` before).
    #[test]
    fn the_hinged_flag_is_deflected_to_its_height() {
        for preset in ["hinged_flag", "root_hinged"] {
            let c = crate::presets::preset(preset).unwrap();
            let m = BeamModel::new(&c.beam, &c.patch).unwrap();
            let d = deflect_point_to(&m, c.beam.length, 0.04, &StaticSettings::default())
                .unwrap_or_else(|e| panic!("beam::static_solver: {preset}: {e}"));
            assert!(
                (d.z - 0.04).abs() <= 1e-8 * c.beam.length,
                "beam::static_solver: {preset}: z = {} after {} secant iterations",
                d.z,
                d.iterations
            );
        }
    }
}
