//! Wind records that drive the flow speed U(t): turbulence from the Kaimal spectrum
//! of IEC 61400-1 and calm–gust schedules, each generated deterministically (a fixed
//! seed gives the same record on every machine).
//!
//! **Turbulence.** The longitudinal component of the normal turbulence model of
//! IEC 61400-1 (ed. 3, 2005: §6.3 and Annex B, Eq. B.1), the Kaimal spectrum
//!
//! ```text
//! S_1(f) = 4 σ_1² (L_1/V) / (1 + 6 f L_1/V)^(5/3),   L_1 = 8.1 Λ_1,
//! Λ_1 = 0.7 z (z ≤ 60 m), 42 m above,
//! ```
//!
//! one-sided, with ∫₀^∞ S_1 df = σ_1². σ_1 = I V for a given turbulence intensity I
//! (the standard's normal turbulence model writes σ_1 = I_ref (0.75 V + 5.6 m/s); a
//! record here states I directly). The standard is written for a hub height z; for a
//! harvester near the ground z is the height of the plate (default 10 m, the
//! meteorological reference height: Λ_1 = 7 m, L_1 = 56.7 m).
//!
//! The record is a sum of harmonics with deterministic amplitudes and random phases
//! (Shinozuka & Deodatis 1991, Appl. Mech. Rev. 44(4), Eq. 45): on the period
//! T = N Δt (N a power of two),
//!
//! ```text
//! U(t_j) = V + Σ_{k=1}^{N/2−1} a_k cos(2π f_k t_j + φ_k),  f_k = k/T,  a_k = √(2 S_1(f_k)/T),
//! ```
//!
//! evaluated by one inverse FFT. Its variance over the period is exactly
//! Σ a_k²/2 = Σ S_1(f_k)/T, the spectrum's Riemann sum between 1/T and the Nyquist
//! frequency; the phases are uniform on [0, 2π) from SplitMix64 (Steele, Lea & Flood
//! 2014, OOPSLA) seeded with the record's seed. Speeds below 0 m/s (a 5σ dip at
//! I = 20 %) are clipped to 0 and counted.
//!
//! **Calm–gust.** Piecewise linear: 5 s at 0 m/s, a ramp to 30 m/s in 2 s, 10 s at
//! 30 m/s, a ramp back to 0 m/s in 2 s, repeated; and a step from 0 to 25 m/s after
//! 5 s of calm.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// A wind record: U at t = j Δt, j = 0 … n−1.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// Sample interval Δt \[s\].
    pub dt: f64,
    /// U(j Δt) \[m/s\].
    pub speed: Vec<f64>,
    /// How many samples were clipped to 0 m/s.
    pub clipped: usize,
}

impl Record {
    /// U(t) \[m/s\], linear between samples, held after the last one.
    pub fn at(&self, t: f64) -> f64 {
        let x = (t / self.dt).max(0.0);
        let j = x.floor() as usize;
        match (self.speed.get(j), self.speed.get(j + 1)) {
            (Some(a), Some(b)) => a + (b - a) * (x - j as f64),
            (Some(a), None) => *a,
            _ => self.speed.last().copied().unwrap_or(0.0),
        }
    }

    /// Its length (n Δt) \[s\].
    pub fn duration(&self) -> f64 {
        self.speed.len() as f64 * self.dt
    }

    /// Mean and standard deviation of the samples \[m/s\].
    pub fn mean_and_std(&self) -> (f64, f64) {
        let n = self.speed.len() as f64;
        let mean = self.speed.iter().sum::<f64>() / n;
        let var = self.speed.iter().map(|u| (u - mean).powi(2)).sum::<f64>() / n;
        (mean, var.sqrt())
    }
}

/// The Kaimal spectrum of the longitudinal turbulence (IEC 61400-1 ed. 3, Eq. B.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kaimal {
    /// Mean speed V \[m/s\].
    pub mean_speed: f64,
    /// Turbulence intensity I = σ_1/V \[-\].
    pub turbulence_intensity: f64,
    /// Height z above the ground \[m\], which sets the length scale.
    pub height: f64,
}

/// The height of [`Kaimal::at_reference_height`] \[m\].
pub const REFERENCE_HEIGHT: f64 = 10.0;

impl Kaimal {
    /// V and I at [`REFERENCE_HEIGHT`].
    pub fn at_reference_height(mean_speed: f64, turbulence_intensity: f64) -> Self {
        Self { mean_speed, turbulence_intensity, height: REFERENCE_HEIGHT }
    }

    /// σ_1 = I V \[m/s\].
    pub fn sigma(&self) -> f64 {
        self.turbulence_intensity * self.mean_speed
    }

    /// The integral length scale L_1 = 8.1 Λ_1 \[m\], Λ_1 = 0.7 z up to 60 m and 42 m
    /// above (IEC 61400-1 ed. 3, §6.3 Eq. 5 and Table B.1).
    pub fn length_scale(&self) -> f64 {
        8.1 * if self.height <= 60.0 { 0.7 * self.height } else { 42.0 }
    }

    /// S_1(f) \[m²/s\], one-sided (Eq. B.1).
    pub fn spectrum(&self, f: f64) -> f64 {
        let l_over_v = self.length_scale() / self.mean_speed;
        4.0 * self.sigma().powi(2) * l_over_v / (1.0 + 6.0 * f * l_over_v).powf(5.0 / 3.0)
    }

    /// A record of at least `duration` \[s\] sampled every `dt` \[s\], from `seed` (module
    /// docs). Its length is the power of two of samples at or above `duration/dt`, the
    /// period of the harmonic sum.
    pub fn record(&self, duration: f64, dt: f64, seed: u64) -> Record {
        let n = ((duration / dt).ceil() as usize).max(4).next_power_of_two();
        let period = n as f64 * dt;
        let mut rng = SplitMix64(seed);
        let mut x = vec![Complex::new(0.0, 0.0); n];
        for (k, xk) in x.iter_mut().enumerate().take(n / 2).skip(1) {
            let a = (2.0 * self.spectrum(k as f64 / period) / period).sqrt();
            let phi = 2.0 * std::f64::consts::PI * rng.uniform();
            // Σ a cos(θ + φ) = Re Σ a e^{iφ} e^{iθ}: one inverse transform.
            *xk = Complex::from_polar(a, phi);
        }
        FftPlanner::new().plan_fft_inverse(n).process(&mut x);
        let mut clipped = 0;
        let speed = x
            .iter()
            .map(|z| {
                let u = self.mean_speed + z.re;
                if u < 0.0 {
                    clipped += 1;
                }
                u.max(0.0)
            })
            .collect();
        Record { dt, speed, clipped }
    }

    /// The variance the record of [`Kaimal::record`] has over its period: the
    /// spectrum's Riemann sum Σ_{k=1}^{N/2−1} S_1(k/T)/T \[m²/s²\].
    pub fn resolved_variance(&self, n: usize, dt: f64) -> f64 {
        let period = n as f64 * dt;
        (1..n / 2).map(|k| self.spectrum(k as f64 / period) / period).sum()
    }
}

/// The calm–gust schedule (module docs): `cycles` repetitions of 5 s at 0 m/s, 2 s up
/// to 30 m/s, 10 s at 30 m/s and 2 s down, sampled every `dt` \[s\].
pub fn calm_gust(cycles: usize, dt: f64) -> Record {
    const CYCLE: [(f64, f64); 5] = [(0.0, 0.0), (5.0, 0.0), (7.0, 30.0), (17.0, 30.0), (19.0, 0.0)];
    piecewise_linear(&CYCLE, cycles, dt)
}

/// A step from 0 to 25 m/s at t = 5 s, held to `duration` \[s\].
pub fn step(duration: f64, dt: f64) -> Record {
    piecewise_linear(&[(0.0, 0.0), (5.0, 0.0), (5.0, 25.0), (duration, 25.0)], 1, dt)
}

/// `cycles` repetitions of the breakpoints (t, U) (t ascending from 0; equal times
/// are a jump, taken by the later point), sampled every `dt`.
fn piecewise_linear(points: &[(f64, f64)], cycles: usize, dt: f64) -> Record {
    let cycle = points.last().map_or(0.0, |p| p.0);
    let n = (cycles as f64 * cycle / dt).round() as usize;
    let value = |t: f64| {
        let i = points.partition_point(|p| p.0 <= t).clamp(1, points.len() - 1);
        let ((t0, u0), (t1, u1)) = (points[i - 1], points[i]);
        if t1 > t0 { u0 + (u1 - u0) * ((t - t0) / (t1 - t0)).clamp(0.0, 1.0) } else { u1 }
    };
    let speed = (0..n).map(|j| value((j as f64 * dt) % cycle)).collect();
    Record { dt, speed, clipped: 0 }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a small generator whose sequence for a
/// seed is fixed by its definition, so records (and the tests' seeded schedules) do
/// not change with a library version. The seed is the generator's initial state.
#[derive(Clone, Debug)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform on [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_matches_its_published_sequence() {
        // The first outputs for seed 0 of the reference implementation
        // (prng.di.unimi.it/splitmix64.c, Vigna).
        let mut r = SplitMix64(0);
        assert_eq!(r.next_u64(), 0xe220_a839_7b1d_cdaf);
        assert_eq!(r.next_u64(), 0x6e78_9e6a_a1b9_65f4);
        assert_eq!(r.next_u64(), 0x06c4_5d18_8009_454f);
    }

    #[test]
    fn length_scale_follows_the_standard() {
        // IEC 61400-1 ed. 3: L_1 = 8.1 × 0.7 z below 60 m, 8.1 × 42 m above.
        assert!(
            (Kaimal { mean_speed: 10.0, turbulence_intensity: 0.2, height: 10.0 }.length_scale() - 56.7)
                .abs()
                < 1e-12
        );
        assert!(
            (Kaimal { mean_speed: 10.0, turbulence_intensity: 0.2, height: 90.0 }.length_scale() - 340.2)
                .abs()
                < 1e-12
        );
    }

    #[test]
    fn spectrum_integrates_to_the_variance() {
        // ∫₀^∞ S_1 df = σ²: substitute x = 6 f L/V, ∫ 4σ²/6 (1+x)^(-5/3) dx = σ².
        // Trapezoid on a logarithmic grid to 1e5 Hz; the tail beyond is
        // 4σ²(L/V)·(3/2)/(6 L/V)·(6 f L/V)^(-2/3) ≈ 2e-4 σ², so tolerance 1e-3.
        let k = Kaimal::at_reference_height(15.0, 0.2);
        let f: Vec<f64> = (0..=20_000).map(|i| 1e-6 * 10f64.powf(11.0 * i as f64 / 20_000.0)).collect();
        let integral: f64 =
            f.windows(2).map(|w| 0.5 * (k.spectrum(w[0]) + k.spectrum(w[1])) * (w[1] - w[0])).sum();
        let rel = integral / k.sigma().powi(2) - 1.0;
        assert!(rel.abs() < 1e-3, "∫S df / σ² − 1 = {rel:e} (wind::Kaimal::spectrum)");
    }

    #[test]
    fn a_record_has_the_mean_and_the_resolved_variance_exactly() {
        // Parseval: over its period the record's variance is Σ a_k²/2; its mean is V.
        let k = Kaimal::at_reference_height(15.0, 0.2);
        let r = k.record(60.0, 1e-3, 7);
        assert_eq!(r.speed.len(), 65_536);
        assert_eq!(r.clipped, 0, "a 15 m/s record at 20 % should not dip below 0");
        let (mean, std) = r.mean_and_std();
        assert!((mean - 15.0).abs() < 1e-9, "mean {mean} (wind::Kaimal::record)");
        let var = k.resolved_variance(r.speed.len(), r.dt);
        assert!(
            (std * std / var - 1.0).abs() < 1e-9,
            "variance {} against {var} (wind::Kaimal::record)",
            std * std
        );
        // The period resolves down to 1/65.5 s: most of σ² (the rest is below that).
        assert!(var / k.sigma().powi(2) > 0.8, "resolved {var} of σ² = {}", k.sigma().powi(2));
    }

    #[test]
    fn a_records_spectrum_is_kaimals() {
        // Band energies of the record's periodogram against ∫S over the same bands:
        // with random phases and fixed amplitudes they agree exactly (to rounding).
        let k = Kaimal::at_reference_height(8.0, 0.2);
        let r = k.record(60.0, 1e-2, 3);
        let n = r.speed.len();
        let mut x: Vec<Complex<f64>> = r.speed.iter().map(|u| Complex::new(u - 8.0, 0.0)).collect();
        FftPlanner::new().plan_fft_forward(n).process(&mut x);
        let period = n as f64 * r.dt;
        for band in [(1, 8), (8, 64), (64, 512), (512, n / 2)] {
            let record: f64 = (band.0..band.1).map(|j| 2.0 * x[j].norm_sqr() / (n * n) as f64).sum();
            let kaimal: f64 = (band.0..band.1).map(|j| k.spectrum(j as f64 / period) / period).sum();
            assert!((record / kaimal - 1.0).abs() < 1e-9, "band {band:?}: {record} against {kaimal}");
        }
    }

    #[test]
    fn records_are_fixed_by_their_seed() {
        let k = Kaimal::at_reference_height(22.0, 0.2);
        assert_eq!(k.record(10.0, 1e-3, 1), k.record(10.0, 1e-3, 1));
        assert_ne!(k.record(10.0, 1e-3, 1), k.record(10.0, 1e-3, 2));
    }

    #[test]
    fn calm_gust_and_step_follow_their_schedules() {
        let r = calm_gust(3, 1e-3);
        assert!((r.duration() - 57.0).abs() < 1e-9);
        for (t, u) in [
            (0.0, 0.0),
            (4.999, 0.0),
            (6.0, 15.0),
            (7.0, 30.0),
            (12.0, 30.0),
            (18.0, 15.0),
            (19.0, 0.0),
            (26.0, 30.0),
        ] {
            assert!((r.at(t) - u).abs() < 1e-9, "calm_gust at {t} s: {} against {u}", r.at(t));
        }
        let s = step(60.0, 1e-3);
        assert_eq!(s.at(4.999), 0.0);
        assert_eq!(s.at(5.0), 25.0);
        assert_eq!(s.at(59.0), 25.0);
    }
}
