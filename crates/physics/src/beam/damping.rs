//! Natural frequencies of the constrained beam and Rayleigh damping (paper §2.1,
//! Eq. 14).
//!
//! The linear modes solve the generalised symmetric eigenproblem K₀φ = ω²Mφ in the
//! free coordinates, K₀ the tangent at the straight reference configuration. With
//! the Cholesky factor M = LLᵀ it becomes the standard problem (L⁻¹K₀L⁻ᵀ)y = ω²y,
//! φ = L⁻ᵀy (mass-normalised: φᵀMφ = 1).
//!
//! Rayleigh damping C = αM + βK₀ (K₀ restricted to its bending part, see
//! [`BeamModel::set_rayleigh`]) gives bending mode i the ratio ζᵢ = α/(2ωᵢ) + βωᵢ/2. Equal
//! ratios ζ₁, ζ₂ on the first two modes give Eq. 14:
//! α = 2ω₁ω₂(ζ₁ω₂ − ζ₂ω₁)/(ω₂² − ω₁²), β = 2(ζ₂ω₂ − ζ₁ω₁)/(ω₂² − ω₁²).
//!
//! # References
//! - Paper Eq. 14 and §3 (ζ₂ = ζ₁ after Dong et al.).
//! - K.-J. Bathe, *Finite Element Procedures*, 2nd ed., §9.3.3 (Rayleigh damping),
//!   §10.2.5 (reduction of the generalised eigenproblem by Cholesky).

use nalgebra::{DMatrix, SymmetricEigen};

use crate::config::DampingConfig;

use super::model::BeamModel;

/// Linear modes of the constrained beam.
#[derive(Clone, Debug)]
pub struct Modes {
    /// Circular frequencies ω [rad/s], ascending.
    pub omega: Vec<f64>,
    /// Mass-normalised mode shapes (columns, free coordinates), same order.
    pub shapes: DMatrix<f64>,
}

impl Modes {
    /// Frequencies f = ω/2π \[Hz\].
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.omega.iter().map(|w| w / (2.0 * std::f64::consts::PI)).collect()
    }

    /// The energy ½(ẏᵢ² + ωᵢ²yᵢ²) of each mode in the state (q, v) of `model`, with
    /// the modal coordinates yᵢ = φᵢᵀM(q − q_ref), ẏᵢ = φᵢᵀMv (the mass-normalised
    /// shapes: Σᵢ of them is the linearised energy ½vᵀMv + ½ΔqᵀK₀Δq).
    pub fn energies(&self, model: &BeamModel, q: &[f64], v: &[f64]) -> Vec<f64> {
        let q_ref = model.reference();
        let dq: Vec<f64> = q.iter().zip(&q_ref).map(|(a, b)| a - b).collect();
        let (mut mdq, mut mv) = (vec![0.0; dq.len()], vec![0.0; v.len()]);
        model.mass_matrix().mul_add(1.0, &dq, &mut mdq);
        model.mass_matrix().mul_add(1.0, v, &mut mv);
        (0..self.omega.len())
            .map(|i| {
                let phi = self.shapes.column(i);
                let y: f64 = phi.iter().zip(&mdq).map(|(p, m)| p * m).sum();
                let yd: f64 = phi.iter().zip(&mv).map(|(p, m)| p * m).sum();
                0.5 * (yd * yd + self.omega[i] * self.omega[i] * y * y)
            })
            .collect()
    }
}

/// The linear modes about the reference configuration (K₀, M).
///
/// # Panics
/// If M is not positive definite (a mesh with no mass on a free coordinate).
pub fn modes(model: &BeamModel) -> Modes {
    let k0 = model.tangent_stiffness(&model.reference()).to_dense();
    modes_of(&k0, &model.mass_matrix().to_dense())
}

/// The bending modes about the reference configuration, ascending: the modes of
/// (K₀ᵇ, M) with K₀ᵇ the bending part of the tangent
/// ([`BeamModel::bending_stiffness_reference`]) whose shapes move the tip across the
/// beam.
///
/// At the straight reference K₀ᵇφ = K₀φ for every bending mode, so these are the
/// bending modes of [`modes`]; but there a bending mode and an axial mode of nearly
/// equal frequency (on 6 elements: both near 3.8 kHz) can come out of the eigensolver
/// mixed, while under K₀ᵇ the axial coordinates have no stiffness: the axial modes
/// form a cluster at ω = 0, apart from every bending mode, whose shapes (any basis
/// of the axial coordinates) move the tip across the beam by round-off only. The
/// test: with the shape scaled to a largest coordinate of 1, the tip moves across by
/// more than 1e-8 (the highest bending mode of 13 elements: ~1e-4; the axial
/// cluster: ≤ 1e-14).
///
/// # Panics
/// If M is not positive definite.
pub fn bending_modes(model: &BeamModel) -> Modes {
    let all = modes_of(&model.bending_stiffness_reference().to_dense(), &model.mass_matrix().to_dense());
    let len = model.length();
    // The reference is straight along x (z = 0) and r(X) is linear in the
    // coordinates: the tip's z at q_ref + φ/max|φ| is the shape's.
    let q_ref = model.reference();
    let bending: Vec<usize> = (0..all.omega.len())
        .filter(|&i| {
            let phi = all.shapes.column(i);
            let scale = 1.0 / phi.amax().max(f64::MIN_POSITIVE);
            let q: Vec<f64> = q_ref.iter().zip(phi.iter()).map(|(r, p)| r + scale * p).collect();
            model.position(&q, len)[1].abs() > 1e-8
        })
        .collect();
    Modes {
        omega: bending.iter().map(|&i| all.omega[i]).collect(),
        shapes: all.shapes.select_columns(&bending),
    }
}

/// Modes of K φ = ω² M φ (dense, symmetric, M positive definite).
///
/// # Panics
/// If M is not positive definite.
pub fn modes_of(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Modes {
    let chol = m.clone().cholesky().expect("beam::damping: mass matrix not positive definite");
    let l = chol.l();
    let linv = l.clone().try_inverse().expect("beam::damping: singular Cholesky factor");
    let mut a = &linv * k * linv.transpose();
    a = 0.5 * (&a + a.transpose());
    let eig = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let omega = order.iter().map(|&i| eig.eigenvalues[i].max(0.0).sqrt()).collect();
    let y = DMatrix::from_fn(k.nrows(), order.len(), |r, c| eig.eigenvectors[(r, order[c])]);
    let shapes = linv.transpose() * y;
    Modes { omega, shapes }
}

/// Rayleigh coefficients (α, β) of Eq. 14 from two modes' ω and ζ.
pub fn rayleigh_from_ratios(omega1: f64, omega2: f64, zeta1: f64, zeta2: f64) -> (f64, f64) {
    let d = omega2 * omega2 - omega1 * omega1;
    let alpha = 2.0 * omega1 * omega2 * (zeta1 * omega2 - zeta2 * omega1) / d;
    let beta = 2.0 * (zeta2 * omega2 - zeta1 * omega1) / d;
    (alpha, beta)
}

/// (α, β) for a damping configuration: given directly (Table 2), or from
/// ζ₁ = ζ₂ = ζ and the model's first two natural frequencies (Eq. 14).
pub fn rayleigh_coefficients(config: &DampingConfig, model: &BeamModel) -> (f64, f64) {
    match *config {
        DampingConfig::Rayleigh { alpha, beta } => (alpha, beta),
        DampingConfig::ModalRatio { zeta } => {
            let m = modes(model);
            rayleigh_from_ratios(m.omega[0], m.omega[1], zeta, zeta)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{BeamConfig, PatchConfig};

    #[test]
    fn eq14_gives_the_requested_ratios() {
        let (w1, w2) = (29.5, 184.8);
        let (a, b) = rayleigh_from_ratios(w1, w2, 0.02, 0.03);
        let zeta = |w: f64| a / (2.0 * w) + b * w / 2.0;
        assert!((zeta(w1) - 0.02).abs() < 1e-15, "beam::damping: ζ₁ = {}", zeta(w1));
        assert!((zeta(w2) - 0.03).abs() < 1e-15, "beam::damping: ζ₂ = {}", zeta(w2));
    }

    #[test]
    fn modes_are_mass_orthonormal() {
        let beam = BeamConfig { elements: 6, ..BeamConfig::paper_default() };
        let model = BeamModel::new(&beam, &PatchConfig::paper_default()).unwrap();
        let md = modes(&model);
        let m = model.mass_matrix().to_dense();
        let k = model.tangent_stiffness(&model.reference()).to_dense();
        let pmp = md.shapes.transpose() * &m * &md.shapes;
        let pkp = md.shapes.transpose() * &k * &md.shapes;
        for i in 0..model.dim() {
            for j in 0..model.dim() {
                let id = if i == j { 1.0 } else { 0.0 };
                assert!((pmp[(i, j)] - id).abs() < 1e-9, "beam::damping: ΦᵀMΦ[{i}][{j}] = {}", pmp[(i, j)]);
                let kij = if i == j { md.omega[i].powi(2) } else { 0.0 };
                assert!(
                    (pkp[(i, j)] - kij).abs() < 1e-9 * md.omega.last().unwrap().powi(2),
                    "beam::damping: ΦᵀKΦ[{i}][{j}]"
                );
            }
        }
    }

    /// The bending modes of a 6-element clamped-free beam: 12 (one per bending
    /// coordinate), ascending, the first Euler–Bernoulli's (4.6932 Hz within 0.1 %,
    /// as below), and each of frequency ω under the full K₀ too (its Rayleigh quotient
    /// φᵀK₀φ/φᵀMφ = ω² to 1e-9). The
    /// modal energies of a bending state (the static deflections under a tip force and
    /// under a uniform load, as displacement and velocity) sum to its linearised
    /// energy ½vᵀMv + ½ΔqᵀK₀Δq (reference: the quadratic forms of the assembled
    /// matrices).
    #[test]
    fn bending_modes_and_their_energies() {
        let beam = BeamConfig { elements: 6, ..BeamConfig::paper_default() };
        let model =
            BeamModel::new(&beam, &PatchConfig { length: 0.0, ..PatchConfig::paper_default() }).unwrap();
        let md = bending_modes(&model);
        assert_eq!(md.omega.len(), 12, "beam::damping: bending modes of 6 elements");
        assert!(md.omega.windows(2).all(|w| w[0] <= w[1]), "beam::damping: not ascending");
        let f1 = md.frequencies_hz()[0];
        assert!(((f1 - 4.6932) / 4.6932).abs() < 1e-3, "beam::damping: f₁ = {f1} Hz");
        let q_ref = model.reference();
        let m = model.mass_matrix().to_dense();
        let k = model.tangent_stiffness(&q_ref).to_dense();
        for (i, w) in md.omega.iter().enumerate() {
            let phi = md.shapes.column(i);
            let rayleigh = phi.dot(&(&k * phi)) / phi.dot(&(&m * phi));
            assert!(
                (rayleigh / (w * w) - 1.0).abs() < 1e-9,
                "beam::damping: bending mode {i}: φᵀK₀φ/φᵀMφ = {rayleigh:e}, ω² = {:e}",
                w * w
            );
        }
        let solve = |f: Vec<f64>| k.clone().lu().solve(&nalgebra::DVector::from_vec(f)).unwrap();
        let dq = 1e-3 * solve(model.tip_load([0.0, 1.0]));
        let v = 1e-1 * solve(model.distributed_load([0.0, 1.0]));
        let q: Vec<f64> = q_ref.iter().zip(dq.iter()).map(|(a, b)| a + b).collect();
        let expected = 0.5 * v.dot(&(&m * &v)) + 0.5 * dq.dot(&(&k * &dq));
        let sum: f64 = md.energies(&model, &q, v.as_slice()).iter().sum();
        assert!(
            (sum / expected - 1.0).abs() < 1e-9,
            "beam::damping: Σ modal energies {sum:e} against {expected:e}"
        );
    }

    #[test]
    fn fundamental_frequency_is_euler_bernoulli_on_a_coarse_mesh() {
        // docs/reference/validation-data.md "Beam": f₁ = 4.6932 Hz; 4 cubic elements are within 0.1 %.
        let beam = BeamConfig { elements: 4, ..BeamConfig::paper_default() };
        let model =
            BeamModel::new(&beam, &PatchConfig { length: 0.0, ..PatchConfig::paper_default() }).unwrap();
        let f1 = modes(&model).frequencies_hz()[0];
        assert!(((f1 - 4.6932) / 4.6932).abs() < 1e-3, "beam::damping/element: f₁ = {f1} Hz");
    }

    #[test]
    fn modal_ratio_config_uses_eq14() {
        let beam = BeamConfig { elements: 6, ..BeamConfig::paper_default() };
        let model = BeamModel::new(&beam, &PatchConfig::paper_default()).unwrap();
        let (a, b) = rayleigh_coefficients(&DampingConfig::ModalRatio { zeta: 0.02 }, &model);
        let w = modes(&model).omega;
        for wi in &w[..2] {
            let z = a / (2.0 * wi) + b * wi / 2.0;
            assert!((z - 0.02).abs() < 1e-14, "beam::damping: ζ = {z}");
        }
        assert_eq!(
            rayleigh_coefficients(&DampingConfig::Rayleigh { alpha: 4.5, beta: 1.3e-4 }, &model),
            (4.5, 1.3e-4)
        );
    }
}
