//! Panel loads from the unsteady Bernoulli equation (Katz & Plotkin §13.8.1,
//! Eq. 13.37) and their reduction to chordwise point forces for the beam (paper Eq. 5).
//!
//! Δp_kj = ρ [ (Q·τ_i) (Γ_kj − Γ_{k−1,j})/Δc + (Q·τ_j) (Γ_{k,j+1} − Γ_{k,j−1})/(2Δb)
//!            + ∂Γ_kj/∂t ],        F_kj = Δp_kj Δc Δb n_kj,
//!
//! with Q the local velocity at the ring's collocation point (free stream + velocity
//! induced by the wake, including the newly shed row, − surface velocity; the bound
//! lattice's own induced velocity is excluded, as in Katz & Plotkin), τ_i the ring's
//! chordwise unit tangent, τ_j = ŷ, Δc and Δb the ring's chord and width, n its unit
//! normal. Γ outside the lattice (k = −1, j = −1, j = N) is 0.
//!
//! The spanwise term uses the mean of the two streamwise side-segment strengths
//! (a central difference) instead of Katz & Plotkin's backward difference
//! (Γ_kj − Γ_{k,j−1})/Δb: the backward difference is not mirror-symmetric in y, so a
//! symmetric flow would get asymmetric loads; the central one makes the half model
//! exact.
//!
//! ∂Γ/∂t is the variable-step BDF2 difference of the bound strengths (first order,
//! backward Euler, on the first step).
//!
//! # Where the force acts
//! By default the whole panel force acts at the quarter chord (the ring's leading
//! segment). With `aero.added_mass_at_ring_centre` it is split by the two terms of
//! Δp, each applied where its part of the lattice's vorticity sits (the beam maps
//! both with Eq. 5, [`Loads::for_each_point_force`]):
//!
//! - the vortex (Kutta–Joukowski) part ρ Q·τ γ, the first two terms, at the ring's
//!   leading segment, the panel's quarter chord: the bound vortex of strength
//!   Γ_kj − Γ_{k−1,j} lies there (the ¼–¾ rule, exact for the steady flat plate);
//! - the non-circulatory part ρ ∂Γ_kj/∂t at the ring's centre, the collocation point
//!   s = kΔs + 3Δs/4: a ring of strength Γ_kj is a doublet sheet of uniform strength,
//!   a potential jump Δφ = Γ_kj over the ring (Katz & Plotkin ch. 10: a
//!   constant-strength doublet panel is the vortex ring on its edges), from its
//!   leading segment to the next ring's, so ρ ∂Δφ/∂t is
//!   centred on the ring, where the boundary condition that determines Γ_kj is
//!   imposed.
//!
//! The second point matters for the flexible plate. Linearised about the flat plate
//! in a stream U, Δp = ρ(∂_t + U∂_x)Δφ with Δφ set by the normal wash ż + U z_x, so
//! ρ ∂Δφ/∂t has a term in ∂_t∂_x z (the convective derivative of the wash and the
//! time derivative of the pressure together) that is gyroscopic: it does no net
//! work on a bending wave. Applied a distance δ upstream of the point where its
//! kinematics are sampled, it gains δ ∂_x of itself, a force along ż of order
//! ρ U δ |k| per unit area on a wave of wavenumber k: a negative damping,
//! independent of the time step, growing with k and with the panel length. With the
//! whole force at the quarter chord (δ = Δs/2) the bare undamped plate grew its
//! bending modes above ~150 Hz below the flutter onset at up to 18 s⁻¹ (issue 15,
//! item 3); at the ring centre (δ = 0) the motion is sampled and the pressure applied
//! at the same points, and every bending mode above the flutter band decays
//! (measurements and the eliminated alternatives: `docs/robustness.md`, High bending
//! modes without damping). The price, measured there: the flutter limit cycle on a
//! given lattice moves (at 17 m/s, 26 × 14 panels: RMS voltage −16 %); both
//! placements converge to the same limit with the panel count, the quarter chord
//! faster. That is why the ring centre is an option and not yet the default: the
//! presets' accuracy against `paper` was found with the quarter chord, and with the
//! default their high bending modes are held down only by the Rayleigh β.

/// The loads of one evaluation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Loads {
    /// Chordwise panels M.
    pub m: usize,
    /// Spanwise panels N.
    pub n: usize,
    /// Force \[N\] on each bound panel, row-major (chordwise k, spanwise j), full span.
    pub force: Vec<[f64; 3]>,
    /// The non-circulatory part ρ (∂Γ/∂t) ΔA n of each panel's force \[N\] (included
    /// in `force`), same layout; it acts at [`Loads::ring_centre`]. Empty without
    /// `aero.added_mass_at_ring_centre` (then the whole force acts at `station`).
    pub rate_force: Vec<[f64; 3]>,
    /// Pressure jump Δp \[Pa\] (positive: force along the ring normal), same layout.
    pub pressure_jump: Vec<f64>,
    /// Bound ring strengths Γ [m²/s], same layout.
    pub gamma: Vec<f64>,
    /// ∂Γ/∂t [m²/s²], same layout.
    pub gamma_rate: Vec<f64>,
    /// Material coordinate \[m\] of the application point of chordwise panel k's
    /// vortex force `force − rate_force` (its quarter chord).
    pub station: Vec<f64>,
    /// Material coordinate \[m\] of the application point of chordwise panel k's
    /// non-circulatory force `rate_force` (its ring centre, the collocation point)
    /// with `aero.added_mass_at_ring_centre`; empty without it (the whole force at
    /// `station`).
    pub ring_centre: Vec<f64>,
    /// Sum of all panel forces \[N\].
    pub total: [f64; 3],
}

impl Loads {
    /// Force on panel (k, j).
    pub fn panel_force(&self, k: usize, j: usize) -> [f64; 3] {
        self.force[k * self.n + j]
    }

    /// The 2D point forces (F_x, F_z) \[N\] on the beam, summed over the span: for
    /// each chordwise panel k, `f(station[k], whole force)`, or with the ring centres
    /// `f(station[k], vortex part)` then `f(ring_centre[k], non-circulatory part)`
    /// (module docs, Where the force acts).
    /// The beam maps them to generalised forces with paper Eq. (5),
    /// F = Σ Sᵀ(s) F(s).
    pub fn for_each_point_force(&self, mut f: impl FnMut(f64, [f64; 2])) {
        if self.ring_centre.is_empty() {
            for (k, x) in self.station.iter().enumerate() {
                let (fx, fz) = (0..self.n).fold((0.0, 0.0), |(a, b), j| {
                    let p = self.panel_force(k, j);
                    (a + p[0], b + p[2])
                });
                f(*x, [fx, fz]);
            }
            return;
        }
        for k in 0..self.m {
            let (mut vortex, mut rate) = ([0.0; 2], [0.0; 2]);
            for j in 0..self.n {
                let (p, r) = (self.force[k * self.n + j], self.rate_force[k * self.n + j]);
                vortex[0] += p[0] - r[0];
                vortex[1] += p[2] - r[2];
                rate[0] += r[0];
                rate[1] += r[2];
            }
            f(self.station[k], vortex);
            f(self.ring_centre[k], rate);
        }
    }

    /// The panel forces summed over the span per chordwise row k: 2D forces
    /// (F_x, F_z) \[N\] (their application points: [`Loads::for_each_point_force`]).
    pub fn section_forces(&self) -> Vec<[f64; 2]> {
        let mut out = vec![[0.0; 2]; self.m];
        self.section_forces_into(&mut out);
        out
    }

    /// [`Loads::section_forces`] into a caller's buffer of length M.
    pub fn section_forces_into(&self, out: &mut [[f64; 2]]) {
        assert_eq!(out.len(), self.m, "aero::loads: section force buffer length");
        for (k, o) in out.iter_mut().enumerate() {
            let mut f = [0.0; 2];
            for j in 0..self.n {
                let p = self.force[k * self.n + j];
                f[0] += p[0];
                f[1] += p[2];
            }
            *o = f;
        }
    }

    /// Sum of the forces on spanwise strip j \[N\] (all chordwise panels).
    pub fn strip_force(&self, j: usize) -> [f64; 3] {
        let mut f = [0.0; 3];
        for k in 0..self.m {
            let p = self.force[k * self.n + j];
            for c in 0..3 {
                f[c] += p[c];
            }
        }
        f
    }
}

/// Inputs of the pressure computation for one panel.
pub(crate) struct PanelInput {
    /// Local velocity Q (3D).
    pub q: [f64; 3],
    /// Chordwise tangent (x, z), normal (x, z), chord Δc, width Δb.
    pub tangent: [f64; 2],
    pub normal: [f64; 2],
    pub dc: f64,
    pub db: f64,
}

/// Δp and the force of panel (k, j) given the full-span strengths `gamma` and rates,
/// and the non-circulatory part ρ (∂Γ/∂t) ΔA n of that force.
#[inline]
pub(crate) fn panel(
    rho: f64,
    p: &PanelInput,
    gamma: &[f64],
    rate: &[f64],
    n: usize,
    k: usize,
    j: usize,
) -> (f64, [f64; 3], [f64; 3]) {
    let g = |kk: usize, jj: usize| gamma[kk * n + jj];
    let gij = g(k, j);
    let d_i = gij - if k > 0 { g(k - 1, j) } else { 0.0 };
    let right = if j + 1 < n { g(k, j + 1) } else { 0.0 };
    let left = if j > 0 { g(k, j - 1) } else { 0.0 };
    let d_j = 0.5 * (right - left);
    let q_i = p.q[0] * p.tangent[0] + p.q[2] * p.tangent[1];
    let q_j = p.q[1];
    let dp = rho * (q_i * d_i / p.dc + q_j * d_j / p.db + rate[k * n + j]);
    let area = p.dc * p.db;
    let (f, fr) = (dp * area, rho * rate[k * n + j] * area);
    (dp, [f * p.normal[0], 0.0, f * p.normal[1]], [fr * p.normal[0], 0.0, fr * p.normal[1]])
}
