//! The bound vortex lattice on the beam's deformed mid-surface: material stations,
//! spanwise coordinates, and the ring geometry built from the beam's curve.
//!
//! The surface is a chordwise curve r(s) = (x(s), z(s)) in the x–z plane,
//! s ∈ [0, c] the material coordinate (leading edge s = 0), extruded over the span
//! y ∈ [−b/2, b/2]. With M chordwise panels of material length Δs = c/M, panel k
//! spans [kΔs, (k+1)Δs] and (Katz & Plotkin §12.3, §13.11)
//!
//! - ring k's leading segment lies on the panel's quarter-chord line s = kΔs + Δs/4
//!   (the load application point), its trailing segment on ring k+1's leading line;
//! - the last ring's trailing line lies Δs/4 behind the trailing edge, on the linear
//!   extrapolation of the curve through s = c − 3Δs/4 and s = c:
//!   r = r(c) + (r(c) − r(c − 3Δs/4))/3 (same for the velocity). The wake is shed
//!   from that line;
//! - the collocation point of ring k is its centre, s = kΔs + 3Δs/4;
//! - the normal of ring k is the ring's own (P₃ − P₁) × (P₂ − P₄), normalised; for the
//!   extruded surface it is the chord normal (−Δz, 0, Δx)/|Δ| of the ring.
//!
//! Station layout ([`Lattice::stations`]): indices 0..M are the ring lines (quarter
//! chords), index M is the trailing edge s = c, indices M+1..=2M the collocation
//! points. The caller passes positions (x, z) and velocities (ẋ, ż) at these stations
//! as a [`Kinematics`].

use crate::config::{AeroConfig, SpanwiseSpacing};

use super::AeroError;

/// The lattice's fixed data: panel counts, material stations, spanwise corners.
#[derive(Clone, Debug, PartialEq)]
pub struct Lattice {
    m: usize,
    n: usize,
    chord: f64,
    span: f64,
    y: Vec<f64>,
    stations: Vec<f64>,
    uniform: bool,
    core_radius: f64,
    wake_core_radius: f64,
}

impl Lattice {
    /// The lattice of `aero` on a surface of chord `chord` \[m\] (the beam length) and
    /// span `span` \[m\] (the beam width).
    pub fn new(aero: &AeroConfig, chord: f64, span: f64) -> Result<Self, AeroError> {
        let (m, n) = (aero.panels_chordwise, aero.panels_spanwise);
        if m == 0 || n == 0 {
            return Err(AeroError::Config("panels_chordwise and panels_spanwise must be ≥ 1".into()));
        }
        if !(chord > 0.0 && span > 0.0 && chord.is_finite() && span.is_finite()) {
            return Err(AeroError::Config(format!("chord {chord} and span {span} must be positive")));
        }
        if !(aero.core_radius >= 0.0 && aero.core_radius.is_finite()) {
            return Err(AeroError::Config(format!("core_radius {} must be ≥ 0", aero.core_radius)));
        }
        if !(aero.wake_core_radius >= 0.0 && aero.wake_core_radius.is_finite()) {
            return Err(AeroError::Config(format!("wake_core_radius {} must be ≥ 0", aero.wake_core_radius)));
        }
        let ds = chord / m as f64;
        // Spanwise corners, exactly antisymmetric: y_j = −y_{N−j}.
        let mut y = vec![0.0; n + 1];
        for (j, yj) in y.iter_mut().enumerate() {
            let jj = j.max(n - j); // compute the y ≥ 0 half, mirror the rest
            let v = match aero.spanwise_spacing {
                SpanwiseSpacing::Uniform => span * ((jj as f64) / n as f64 - 0.5),
                SpanwiseSpacing::Cosine => -0.5 * span * (std::f64::consts::PI * jj as f64 / n as f64).cos(),
            };
            *yj = if jj == j { v } else { -v };
        }
        if n % 2 == 0 {
            y[n / 2] = 0.0;
        }
        let mut stations = Vec::with_capacity(2 * m + 1);
        for k in 0..m {
            stations.push((k as f64 + 0.25) * ds);
        }
        stations.push(chord);
        for k in 0..m {
            stations.push((k as f64 + 0.75) * ds);
        }
        Ok(Self {
            m,
            n,
            chord,
            span,
            y,
            stations,
            uniform: aero.spanwise_spacing == SpanwiseSpacing::Uniform,
            core_radius: aero.core_radius * ds,
            wake_core_radius: aero.wake_core_radius * chord,
        })
    }

    /// Chordwise panel count M.
    pub fn m(&self) -> usize {
        self.m
    }

    /// Spanwise panel count N.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Chord c \[m\].
    pub fn chord(&self) -> f64 {
        self.chord
    }

    /// Span b \[m\].
    pub fn span(&self) -> f64 {
        self.span
    }

    /// Material length Δs = c/M of a chordwise panel \[m\].
    pub fn panel_length(&self) -> f64 {
        self.chord / self.m as f64
    }

    /// Absolute vortex core radius r_c \[m\] = `core_radius` × Δs.
    pub fn core_radius(&self) -> f64 {
        self.core_radius
    }

    /// Absolute vortex core radius of the committed wake \[m\] =
    /// `wake_core_radius` × c.
    pub fn wake_core_radius(&self) -> f64 {
        self.wake_core_radius
    }

    /// True for uniform spanwise spacing (the AIC is then block-Toeplitz in the span).
    pub fn is_uniform(&self) -> bool {
        self.uniform
    }

    /// Spanwise corner coordinates y₀ < … < y_N (exactly antisymmetric).
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Material coordinates \[m\] at which the caller supplies positions and velocities:
    /// the M ring lines (quarter chords), the trailing edge, the M collocation points.
    pub fn stations(&self) -> &[f64] {
        &self.stations
    }

    /// Material coordinates of the load application points (quarter chords), one per
    /// chordwise panel.
    pub fn load_stations(&self) -> &[f64] {
        &self.stations[..self.m]
    }

    /// Material coordinates of the ring centres (the collocation points, s = kΔs +
    /// 3Δs/4), one per chordwise panel: where the ring's uniform potential jump
    /// Δφ = Γ_k, and so its non-circulatory pressure ρ ∂Γ_k/∂t, is centred
    /// ([`super::loads`]).
    pub fn ring_centre_stations(&self) -> &[f64] {
        &self.stations[self.m + 1..]
    }

    /// Builds the ring geometry from the caller's kinematics.
    pub(crate) fn geometry(&self, kin: &Kinematics, g: &mut Geometry) -> Result<(), AeroError> {
        let ns = self.stations.len();
        if kin.position.len() != ns || kin.velocity.len() != ns {
            return Err(AeroError::Kinematics(format!(
                "expected {ns} stations, got {} positions and {} velocities",
                kin.position.len(),
                kin.velocity.len()
            )));
        }
        if kin.position.iter().chain(&kin.velocity).any(|p| !(p[0].is_finite() && p[1].is_finite())) {
            return Err(AeroError::Kinematics("non-finite position or velocity".into()));
        }
        let m = self.m;
        g.line.clear();
        g.line.extend_from_slice(&kin.position[..m]);
        let te = kin.position[m];
        let last = kin.position[m - 1];
        g.line.push([te[0] + (te[0] - last[0]) / 3.0, te[1] + (te[1] - last[1]) / 3.0]);
        g.te = te;
        g.colloc.clear();
        g.colloc_vel.clear();
        g.normal.clear();
        g.tangent.clear();
        g.dc.clear();
        for k in 0..m {
            g.colloc.push(kin.position[m + 1 + k]);
            g.colloc_vel.push(kin.velocity[m + 1 + k]);
            let dx = g.line[k + 1][0] - g.line[k][0];
            let dz = g.line[k + 1][1] - g.line[k][1];
            let l = (dx * dx + dz * dz).sqrt();
            if l.is_nan() || l <= 0.0 {
                return Err(AeroError::Kinematics(format!("ring {k} has zero chord")));
            }
            g.normal.push([-dz / l, dx / l]);
            g.tangent.push([dx / l, dz / l]);
            g.dc.push(l);
        }
        Ok(())
    }
}

/// Positions (x, z) \[m\] and velocities (ẋ, ż) [m/s] of the surface at
/// [`Lattice::stations`], at the time of the evaluation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Kinematics {
    /// (x, z) at each station.
    pub position: Vec<[f64; 2]>,
    /// (ẋ, ż) at each station.
    pub velocity: Vec<[f64; 2]>,
}

impl Kinematics {
    /// Kinematics from a function of the material coordinate returning
    /// (position, velocity).
    pub fn from_fn(stations: &[f64], f: impl Fn(f64) -> ([f64; 2], [f64; 2])) -> Self {
        let (position, velocity) = stations.iter().map(|&s| f(s)).unzip();
        Self { position, velocity }
    }

    /// A rigid flat plate: leading edge at (0, h), pitched nose-up by θ \[rad\] about
    /// the material point `pivot` \[m\], plunge rate ḣ [m/s] and pitch rate θ̇ [rad/s].
    /// The material point s is at x = x_p + (s − s_p) cos θ, z = z_p − (s − s_p) sin θ,
    /// with the pivot at (x_p, z_p) = (s_p, h).
    pub fn rigid_plate(stations: &[f64], h: f64, h_dot: f64, theta: f64, theta_dot: f64, pivot: f64) -> Self {
        let (st, ct) = theta.sin_cos();
        Self::from_fn(stations, |s| {
            let d = s - pivot;
            ([pivot + d * ct, h - d * st], [-d * st * theta_dot, h_dot - d * ct * theta_dot])
        })
    }
}

/// The deformed ring geometry of one evaluation (2D data; the surface is extruded).
#[derive(Clone, Debug, Default)]
pub(crate) struct Geometry {
    /// Ring lines k = 0..=M: (x, z); line M is the extrapolated trailing line.
    pub line: Vec<[f64; 2]>,
    /// Collocation points (x, z).
    pub colloc: Vec<[f64; 2]>,
    /// Surface velocity (ẋ, ż) at the collocation points.
    pub colloc_vel: Vec<[f64; 2]>,
    /// Ring normals (n_x, n_z).
    pub normal: Vec<[f64; 2]>,
    /// Ring chordwise tangents τ_i (x, z).
    pub tangent: Vec<[f64; 2]>,
    /// Ring chord lengths Δc.
    pub dc: Vec<f64>,
    /// The trailing edge (x, z) (material point s = c).
    pub te: [f64; 2],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stations_and_spanwise_corners() {
        let mut a = AeroConfig::paper_default();
        a.panels_chordwise = 4;
        a.panels_spanwise = 5;
        let l = Lattice::new(&a, 0.13, 0.06).unwrap();
        let st = l.stations();
        assert_eq!(st.len(), 9);
        assert!((st[0] - 0.13 / 16.0).abs() < 1e-15 && (st[4] - 0.13).abs() < 1e-15);
        assert!((st[5] - 0.75 * 0.13 / 4.0).abs() < 1e-15);
        let y = l.y();
        for j in 0..=5 {
            assert_eq!(y[j], -y[5 - j], "aero::lattice: spanwise corners not antisymmetric");
        }
        assert!((y[0] + 0.03).abs() < 1e-15);
        a.spanwise_spacing = SpanwiseSpacing::Cosine;
        a.panels_spanwise = 6;
        let l = Lattice::new(&a, 0.13, 0.06).unwrap();
        assert_eq!(l.y()[3], 0.0);
        assert!(l.y().windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn geometry_of_a_flat_plate() {
        let mut a = AeroConfig::paper_default();
        a.panels_chordwise = 4;
        let l = Lattice::new(&a, 1.0, 1.0).unwrap();
        let kin = Kinematics::rigid_plate(l.stations(), 0.0, 0.0, 0.0, 0.0, 0.0);
        let mut g = Geometry::default();
        l.geometry(&kin, &mut g).unwrap();
        assert!((g.line[4][0] - 1.0625).abs() < 1e-15, "aero::lattice: trailing line {:?}", g.line[4]);
        for k in 0..4 {
            assert!((g.dc[k] - 0.25).abs() < 1e-15 && g.normal[k] == [0.0, 1.0]);
            let mid = 0.5 * (g.line[k][0] + g.line[k + 1][0]);
            assert!((mid - g.colloc[k][0]).abs() < 1e-15, "aero::lattice: collocation not at ring centre");
        }
        assert!(l.geometry(&Kinematics::default(), &mut g).is_err());
    }
}
