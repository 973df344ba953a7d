//! The Biot–Savart kernel of a straight vortex segment, regularised with a Vatistas
//! n = 2 core, in a structure-of-arrays layout evaluated lane-wise (SIMD-friendly).
//!
//! A segment from A to B of circulation Γ induces at P (r₁ = P − A, r₂ = P − B,
//! r₀ = B − A)
//!
//! v = Γ/(4π) · (r₁ × r₂) · r₀·(r₁/|r₁| − r₂/|r₂|) / |r₁ × r₂|²      (singular form)
//!
//! which is the classical formula (Katz & Plotkin Eq. 10.115). Its tangential speed
//! at distance h from an infinite line is Γ/(2πh). The Vatistas n = 2 core replaces
//! Γ/(2πh) by Γh/(2π√(h⁴ + r_c⁴)); with |r₁ × r₂| = |r₀| h that is
//!
//! v = Γ/(4π) · (r₁ × r₂) · r₀·(r₁/|r₁| − r₂/|r₂|) / √(|r₁ × r₂|⁴ + (|r₀|² r_c²)²).
//!
//! The core radius r_c is absolute (the lattice sets it to `AeroConfig::core_radius`
//! times the chordwise panel length). The regularised velocity is finite everywhere:
//! it vanishes on the segment's line and at its end points, and since
//! |v| = Γ/(4π) · h (cos θ₁ − cos θ₂)/√(h⁴ + r_c⁴) ≤ Γ/(2π) · h/√(h⁴ + r_c⁴), it never
//! exceeds the infinite line's maximum Γ/(2√2 π r_c), reached at h = r_c (see
//! [`vatistas_line_speed`]). With r_c = 0.05 Δc the induced velocity at a
//! collocation point (Δc/4 from the nearest bound segment) differs from the singular
//! kernel by 0.08 %.
//!
//! # Numerical layout
//! Segments are stored as [`Segments`] (one array per component, padded to a
//! multiple of [`LANES`] with zero-strength segments). A target point accumulates
//! [`LANES`] independent partial sums (segment k goes to lane k mod [`LANES`]), which
//! the compiler maps to SIMD registers, and reduces them in a fixed order at the end.
//! The sum order depends only on the data layout: results are bit-identical for any
//! thread count and any instruction set (no fused multiply–add is generated:
//! Rust never contracts float operations). The hot loop runs inside
//! [`pulp::Arch::dispatch`], which enables AVX2/FMA/AVX-512 instructions when the CPU
//! has them (runtime detection, no `unsafe` here).
//!
//! # References
//! - J. Katz, A. Plotkin, *Low-Speed Aerodynamics*, 2nd ed., 2001, §10.4.5 (straight
//!   vortex segment).
//! - G. H. Vatistas, V. Kozel, W. C. Mih, "A simpler model for concentrated vortices",
//!   Exp. Fluids 11 (1991) 73–76 (the n-family of cores; n = 2 is close to
//!   Lamb–Oseen).

use rayon::prelude::*;

/// Number of independent lanes (partial sums) per target.
pub const LANES: usize = 8;

/// 1/(4π).
pub const INV_4PI: f64 = 0.25 / std::f64::consts::PI;

/// Guards 0/0 at a segment's end points (the numerator is exactly 0 there); far below
/// any physical value of the denominator, so it never changes a non-degenerate result.
const TINY: f64 = 1e-300;

/// Straight vortex segments in structure-of-arrays layout.
///
/// `gamma` holds Γ/(4π); `core4` holds (|r₀|² r_c²)². Arrays are padded to a multiple
/// of [`LANES`] with far-away zero-strength segments; [`Segments::len`] is the
/// unpadded count.
#[derive(Clone, Debug, Default)]
pub struct Segments {
    ax: Vec<f64>,
    ay: Vec<f64>,
    az: Vec<f64>,
    bx: Vec<f64>,
    by: Vec<f64>,
    bz: Vec<f64>,
    dx: Vec<f64>,
    dy: Vec<f64>,
    dz: Vec<f64>,
    core4: Vec<f64>,
    gamma: Vec<f64>,
    len: usize,
    rc2: f64,
}

impl Segments {
    /// An empty set with core radius `core_radius` [m].
    pub fn new(core_radius: f64) -> Self {
        Self { rc2: core_radius * core_radius, ..Default::default() }
    }

    /// Removes all segments, keeping the allocation and the core radius.
    pub fn clear(&mut self) {
        for v in self.arrays_mut() {
            v.clear();
        }
        self.len = 0;
    }

    fn arrays_mut(&mut self) -> [&mut Vec<f64>; 11] {
        [
            &mut self.ax,
            &mut self.ay,
            &mut self.az,
            &mut self.bx,
            &mut self.by,
            &mut self.bz,
            &mut self.dx,
            &mut self.dy,
            &mut self.dz,
            &mut self.core4,
            &mut self.gamma,
        ]
    }

    /// Number of segments (without padding).
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there is no segment.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Appends the segment A → B of circulation Γ (right-handed about A → B).
    ///
    /// Must not be called after [`Segments::pad`] unless [`Segments::clear`] was.
    pub fn push(&mut self, a: [f64; 3], b: [f64; 3], gamma: f64) {
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let l2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let c = l2 * self.rc2;
        self.ax.push(a[0]);
        self.ay.push(a[1]);
        self.az.push(a[2]);
        self.bx.push(b[0]);
        self.by.push(b[1]);
        self.bz.push(b[2]);
        self.dx.push(d[0]);
        self.dy.push(d[1]);
        self.dz.push(d[2]);
        self.core4.push(c * c);
        self.gamma.push(gamma * INV_4PI);
        self.len += 1;
    }

    /// Pads to a multiple of [`LANES`] with zero-strength unit segments far away
    /// (they contribute exactly zero).
    pub fn pad(&mut self) {
        while self.ax.len() % LANES != 0 {
            let n = self.ax.len();
            let len = self.len;
            self.push([1e6, 0.0, 0.0], [1e6 + 1.0, 0.0, 0.0], 0.0);
            self.len = len;
            debug_assert_eq!(self.ax.len(), n + 1);
        }
    }

    /// Start point of segment `k`.
    pub fn a(&self, k: usize) -> [f64; 3] {
        [self.ax[k], self.ay[k], self.az[k]]
    }

    /// End point of segment `k`.
    pub fn b(&self, k: usize) -> [f64; 3] {
        [self.bx[k], self.by[k], self.bz[k]]
    }

    /// Sets the circulation Γ of segment `k`.
    pub fn set_gamma(&mut self, k: usize, gamma: f64) {
        self.gamma[k] = gamma * INV_4PI;
    }

    /// Velocity induced at `p` by all segments (see [`induced_velocities`] for many
    /// points).
    pub fn velocity_at(&self, p: [f64; 3]) -> [f64; 3] {
        assert!(self.ax.len() % LANES == 0, "aero::kernel: segments not padded");
        pulp::Arch::new().dispatch(
            #[inline(always)]
            || accumulate(self, p),
        )
    }
}

/// One lane of the kernel: the velocity per unit Γ/(4π) of segment `k` at `p`,
/// returned as (f, r₁ × r₂) with v = Γ/(4π) f (r₁ × r₂).
#[inline(always)]
fn lane(s: &Segments, k: usize, p: [f64; 3]) -> (f64, [f64; 3]) {
    let r1x = p[0] - s.ax[k];
    let r1y = p[1] - s.ay[k];
    let r1z = p[2] - s.az[k];
    let r2x = p[0] - s.bx[k];
    let r2y = p[1] - s.by[k];
    let r2z = p[2] - s.bz[k];
    let cx = r1y * r2z - r1z * r2y;
    let cy = r1z * r2x - r1x * r2z;
    let cz = r1x * r2y - r1y * r2x;
    let x2 = cx * cx + cy * cy + cz * cz;
    let n1 = r1x * r1x + r1y * r1y + r1z * r1z;
    let n2 = r2x * r2x + r2y * r2y + r2z * r2z;
    let s1 = n1.sqrt();
    let s2 = n2.sqrt();
    let d1 = s.dx[k] * r1x + s.dy[k] * r1y + s.dz[k] * r1z;
    let d2 = s.dx[k] * r2x + s.dy[k] * r2y + s.dz[k] * r2z;
    let s3 = (x2 * x2 + s.core4[k]).sqrt();
    let num = d1 * s2 - d2 * s1;
    let den = s1 * s2 * s3 + TINY;
    (num / den, [cx, cy, cz])
}

/// Sum over all segments at one target, [`LANES`] partial sums, fixed reduction order.
#[inline(always)]
fn accumulate(s: &Segments, p: [f64; 3]) -> [f64; 3] {
    let mut ux = [0.0; LANES];
    let mut uy = [0.0; LANES];
    let mut uz = [0.0; LANES];
    let n = s.ax.len();
    let mut base = 0;
    while base < n {
        for l in 0..LANES {
            let k = base + l;
            let (f, c) = lane(s, k, p);
            let g = s.gamma[k] * f;
            ux[l] += g * c[0];
            uy[l] += g * c[1];
            uz[l] += g * c[2];
        }
        base += LANES;
    }
    [reduce(&ux), reduce(&uy), reduce(&uz)]
}

/// Pairwise reduction of the lanes in a fixed order.
#[inline(always)]
fn reduce(v: &[f64; LANES]) -> f64 {
    let a = [v[0] + v[4], v[1] + v[5], v[2] + v[6], v[3] + v[7]];
    let b = [a[0] + a[2], a[1] + a[3]];
    b[0] + b[1]
}

/// Targets per rayon task (small enough for load balance on 2 cores, large enough
/// to amortise scheduling).
const CHUNK: usize = 8;

/// Velocities induced by `segs` at every point of `targets`, written to `out`
/// (overwritten). Parallel over targets (rayon, current pool); bit-identical for any
/// thread count.
pub fn induced_velocities(segs: &Segments, targets: &[[f64; 3]], out: &mut [[f64; 3]]) {
    assert_eq!(targets.len(), out.len(), "aero::kernel: targets/out length mismatch");
    assert!(segs.ax.len() % LANES == 0, "aero::kernel: segments not padded");
    if segs.is_empty() {
        out.iter_mut().for_each(|o| *o = [0.0; 3]);
        return;
    }
    out.par_chunks_mut(CHUNK).zip(targets.par_chunks(CHUNK)).for_each(|(o, t)| {
        pulp::Arch::new().dispatch(
            #[inline(always)]
            || {
                for (oi, &p) in o.iter_mut().zip(t) {
                    *oi = accumulate(segs, p);
                }
            },
        )
    });
}

/// Velocity at `p` per unit circulation of every segment separately, projected on
/// `normal` (a row of an influence matrix). `row` has one entry per segment
/// (unpadded). The strengths stored in `segs` are ignored.
pub fn unit_normal_influences(segs: &Segments, p: [f64; 3], normal: [f64; 3], row: &mut [f64]) {
    assert_eq!(row.len(), segs.len(), "aero::kernel: row length mismatch");
    pulp::Arch::new().dispatch(
        #[inline(always)]
        || {
            for (k, r) in row.iter_mut().enumerate() {
                let (f, c) = lane(segs, k, p);
                *r = INV_4PI * f * (c[0] * normal[0] + c[1] * normal[1] + c[2] * normal[2]);
            }
        },
    )
}

/// Velocity vector at `p` per unit circulation of every segment separately
/// (`out[k]` for segment k, unpadded). The strengths stored in `segs` are ignored.
pub fn unit_velocities(segs: &Segments, p: [f64; 3], out: &mut [[f64; 3]]) {
    assert_eq!(out.len(), segs.len(), "aero::kernel: out length mismatch");
    pulp::Arch::new().dispatch(
        #[inline(always)]
        || {
            for (k, o) in out.iter_mut().enumerate() {
                let (f, c) = lane(segs, k, p);
                let g = INV_4PI * f;
                *o = [g * c[0], g * c[1], g * c[2]];
            }
        },
    )
}

/// Tangential speed of an infinite straight Vatistas n = 2 vortex at distance `h`:
/// Γ h / (2π √(h⁴ + r_c⁴)). Its maximum, Γ/(2π r_c √2), is at h = r_c.
pub fn vatistas_line_speed(gamma: f64, h: f64, rc: f64) -> f64 {
    gamma * h / (2.0 * std::f64::consts::PI * (h.powi(4) + rc.powi(4)).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn one(a: [f64; 3], b: [f64; 3], g: f64, rc: f64) -> Segments {
        let mut s = Segments::new(rc);
        s.push(a, b, g);
        s.pad();
        s
    }

    fn norm(v: [f64; 3]) -> f64 {
        (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
    }

    #[test]
    fn long_segment_equals_infinite_line() {
        // A segment of half-length 1e4 at distance 1: Γ/(2πh) to 5e-9 relative.
        let s = one([0.0, -1e4, 0.0], [0.0, 1e4, 0.0], 1.0, 0.0);
        let v = s.velocity_at([1.0, 0.0, 0.0]);
        let exact = 1.0 / (2.0 * PI);
        // Direction: ŷ × x̂ = −ẑ.
        assert!(v[0].abs() < 1e-15 && v[1].abs() < 1e-15, "aero::kernel: off-axis {v:?}");
        let err = (-v[2] - exact).abs() / exact;
        assert!(err < 1e-8, "aero::kernel: infinite line error {err:e}");
    }

    #[test]
    fn semi_infinite_line_is_half() {
        // Point abreast of the end of a semi-infinite line: Γ/(4πh).
        let s = one([0.0, 0.0, 0.0], [0.0, 1e5, 0.0], 2.0, 0.0);
        let v = s.velocity_at([0.0, 0.0, 0.5]);
        let exact = 2.0 / (4.0 * PI * 0.5);
        let err = (norm(v) - exact).abs() / exact;
        assert!(err < 1e-9, "aero::kernel: semi-infinite line error {err:e}");
        // ŷ × (−ẑ)... r = P − A = +ẑ; dl × r = ŷ × ẑ = x̂.
        assert!(v[0] > 0.0, "aero::kernel: wrong sense {v:?}");
    }

    #[test]
    fn square_ring_centre() {
        // Square ring of side a: |v| = 2√2 Γ/(π a) at the centre (4 segments, each
        // Γ/(4π h)(2 cos 45°), h = a/2).
        let a = 0.3;
        let g = 1.7;
        let p = [[0.0, 0.0, 0.0], [0.0, a, 0.0], [a, a, 0.0], [a, 0.0, 0.0]];
        let mut s = Segments::new(0.0);
        for i in 0..4 {
            s.push(p[i], p[(i + 1) % 4], g);
        }
        s.pad();
        let v = s.velocity_at([a / 2.0, a / 2.0, 0.0]);
        let exact = 2.0 * 2f64.sqrt() * g / (PI * a);
        let err = (norm(v) - exact).abs() / exact;
        assert!(err < 1e-14, "aero::kernel: square ring centre error {err:e}");
        // Clockwise seen from +z (the lattice's ring orientation) induces −z.
        assert!(v[2] < 0.0, "aero::kernel: square ring sense {v:?}");
    }

    #[test]
    fn polygon_converges_to_circular_ring() {
        // A regular 4096-gon of radius R: Γ/(2R) at the centre; the polygon's exact value
        // is Γ/(2R) · tan(π/n)/(π/n).
        let n = 4096;
        let r = 0.2;
        let mut s = Segments::new(0.0);
        for i in 0..n {
            let t0 = 2.0 * PI * i as f64 / n as f64;
            let t1 = 2.0 * PI * (i + 1) as f64 / n as f64;
            s.push([r * t0.cos(), r * t0.sin(), 0.0], [r * t1.cos(), r * t1.sin(), 0.0], 1.0);
        }
        s.pad();
        let v = s.velocity_at([0.0, 0.0, 0.0]);
        let x = PI / n as f64;
        let exact = 1.0 / (2.0 * r) * x.tan() / x;
        let err = (v[2] - exact).abs() / exact;
        assert!(err < 1e-12, "aero::kernel: circular ring (polygon) error {err:e}");
        let circ = 1.0 / (2.0 * r);
        assert!((v[2] - circ).abs() / circ < 1e-6, "aero::kernel: circular ring limit");
    }

    #[test]
    fn core_is_finite_on_and_near_the_segment() {
        let rc = 0.01;
        let g = 1.0;
        let s = one([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], g, rc);
        // On the segment, on its line outside, and at both end points: exactly zero.
        for p in [[0.3, 0.0, 0.0], [1.5, 0.0, 0.0], [-0.5, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]] {
            let v = s.velocity_at(p);
            assert!(v.iter().all(|c| c.is_finite() && *c == 0.0), "aero::kernel: core at {p:?}: {v:?}");
        }
        // Near the segment: bounded by the infinite line's maximum Γ/(2π r_c √2).
        let vmax = g / (2.0 * PI * rc * 2f64.sqrt());
        let mut peak: f64 = 0.0;
        for i in 0..200 {
            let h = 1e-6 * 1.1f64.powi(i);
            let v = s.velocity_at([0.5, 0.0, h]);
            peak = peak.max(norm(v));
            assert!(norm(v) <= vmax * (1.0 + 1e-12), "aero::kernel: core exceeds bound at h = {h}");
        }
        // At mid-segment (length 100 r_c) the peak is the infinite line's to 1e-3.
        assert!((peak - vmax).abs() / vmax < 2e-3, "aero::kernel: core peak {peak} vs {vmax}");
        // Away from the core the regularised kernel is the singular one times
        // h²/√(h⁴ + r_c⁴) exactly (1 − 8e-8 at h = 50 r_c).
        let h: f64 = 0.5;
        let v = s.velocity_at([0.5, 0.0, h]);
        let s0 = one([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], g, 0.0);
        let v0 = s0.velocity_at([0.5, 0.0, h]);
        let ratio = h * h / (h.powi(4) + rc.powi(4)).sqrt();
        assert!((norm(v) / norm(v0) - ratio).abs() < 1e-13, "aero::kernel: core far field");
        // Matches the Vatistas line profile at h = r_c on a long segment.
        let l = one([-1e3, 0.0, 0.0], [1e3, 0.0, 0.0], g, rc);
        let v = l.velocity_at([0.0, rc, 0.0]);
        let e = vatistas_line_speed(g, rc, rc);
        assert!((norm(v) - e).abs() / e < 1e-9, "aero::kernel: Vatistas profile");
    }

    #[test]
    fn batch_equals_single_and_unit_rows() {
        let mut s = Segments::new(0.001);
        for i in 0..13 {
            let f = i as f64;
            s.push([0.1 * f, 0.02 * f, 0.0], [0.1 * f + 0.05, 0.03 * f, 0.01], 0.3 + f);
        }
        s.pad();
        let t: Vec<[f64; 3]> = (0..21).map(|i| [0.05 * i as f64, 0.4, -0.1]).collect();
        let mut out = vec![[0.0; 3]; t.len()];
        induced_velocities(&s, &t, &mut out);
        for (p, o) in t.iter().zip(&out) {
            assert_eq!(*o, s.velocity_at(*p), "aero::kernel: batch differs from single");
        }
        // Unit rows times strengths reproduce the sum (to rounding).
        let mut row = vec![[0.0; 3]; s.len()];
        unit_velocities(&s, t[3], &mut row);
        let mut sum = [0.0; 3];
        for (k, r) in row.iter().enumerate() {
            for c in 0..3 {
                sum[c] += r[c] * (0.3 + k as f64);
            }
        }
        for c in 0..3 {
            assert!((sum[c] - out[3][c]).abs() < 1e-13 * norm(out[3]), "aero::kernel: unit rows");
        }
    }
}
