//! Identification of the reduced model ([`super::RomData`]) from full-model time
//! histories ([`super::record`]).
//!
//! # The envelope
//! The modal coordinate is the patch's induced voltage x = V_p(e) (paper Eq. 12).
//! Its slow content (the first bending mode the §3.2 starting force leaves ringing at
//! ~7 Hz, a mean) is removed by subtracting twice a centred moving average over one
//! flutter period T (each pass keeps the flutter harmonic and leaves a fraction
//! 1 − sinc(f₁T) of a component at f₁). On windows of 2.3 T of the result, advanced
//! by one period, the whole periods (the one estimator,
//! [`crate::signal::whole_periods`]; one or two: a window any longer would lose the
//! first periods of a fast growth below the hysteresis band) give the frequency
//! f_k, the amplitude A_k = √2 · RMS over the whole periods, divided by
//! √(sinh(σT_w)/(σT_w)) (the RMS of e^{σt} cos ωt over whole periods T_w centred
//! on t_k is that factor times its amplitude at t_k), and the growth rate
//! σ_k = ln(A_{k+1}/A_{k−1})/(t_{k+1} − t_{k−1}).
//!
//! # Separating the electrical part
//! The identification runs load the patch with R₀ ∥ r (conductance G₀, time constant
//! τ₀ = C^S/G₀). For a harmonic x the circuit's charge is
//! Q = C^S/(1 + ω²τ₀²) (x − τ₀ ẋ) (Kirchhoff, [`crate::piezo::circuit`]); in the
//! modal equation m(ẍ − 2σẋ + ω²x) = Q ([`super`]) it lowers ω² by
//! C^S/(m(1 + ω²τ₀²)) and σ by C^S τ₀/(2m(1 + ω²τ₀²)). The tables hold the
//! open-circuit σ and ω (those shifts added back), so the reduced model's circuit,
//! solved by the full model's circuit code, adds the electrical part for any load.
//! The modal mass m = 2Ē/(ω²A²) is the beam's mean kinetic + strain energy over a
//! window near the limit cycle per squared amplitude (the air's share of the
//! oscillation energy is not in it).

use super::record::{SHAPE_STATIONS, Sample};
use super::{RomData, SpeedNode};
use crate::signal::{time_mean, whole_periods};

/// One window of the envelope.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvelopePoint {
    /// Window centre \[s\].
    pub t: f64,
    /// Amplitude of x at `t` \[V\].
    pub amplitude: f64,
    /// Frequency \[Hz\].
    pub frequency: f64,
    /// Growth rate d ln A/dt \[1/s\] (central difference; 0 at the ends).
    pub growth: f64,
    /// Mean of the sample's beam energy over the window \[J\].
    pub energy: f64,
    /// The window's whole periods' duration \[s\].
    pub window: f64,
    /// The growth g \[1/s\] the window was flattened by before its periods were
    /// found (0: not flattened).
    pub detrend: f64,
}

/// x minus its centred moving average over `n` samples (shorter at the ends).
fn minus_moving_average(x: &[f64], n: usize) -> Vec<f64> {
    let half = n / 2;
    let mut prefix = vec![0.0; x.len() + 1];
    for (i, v) in x.iter().enumerate() {
        prefix[i + 1] = prefix[i] + v;
    }
    (0..x.len())
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(x.len()));
            x[i] - (prefix[b] - prefix[a]) / (b - a) as f64
        })
        .collect()
}

/// The envelope of the induced voltage over the samples `leg` (one flow speed),
/// beginning `skip` seconds after the leg's start, without the windows near
/// `release` (the end of the starting force, in a leg from rest). `None` when it
/// holds fewer than three windows.
pub fn envelope(leg: &[Sample], skip: f64, release: Option<f64>) -> Option<Vec<EnvelopePoint>> {
    if leg.len() < 10 {
        return None;
    }
    let dt = (leg[leg.len() - 1].t - leg[0].t) / (leg.len() - 1) as f64;
    let raw: Vec<(f64, f64)> = leg.iter().map(|s| (s.t, s.induced_voltage)).collect();
    // the flutter period from the last third of the leg (where it dominates)
    let tail = (leg[0].t + 2.0 * (leg[leg.len() - 1].t - leg[0].t) / 3.0, leg[leg.len() - 1].t);
    let f0 = whole_periods(raw.iter().copied(), tail)?.frequency();
    let n = ((1.0 / f0) / dt).round() as usize | 1;
    let x = minus_moving_average(
        &minus_moving_average(&leg.iter().map(|s| s.induced_voltage).collect::<Vec<_>>(), n),
        n,
    );
    let sig: Vec<(f64, f64)> = leg.iter().zip(&x).map(|(s, &v)| (s.t, v)).collect();
    let energy: Vec<(f64, f64)> = leg.iter().map(|s| (s.t, s.mechanical_energy)).collect();
    let mut out: Vec<EnvelopePoint> = Vec::new();
    let (t_end, mut ta) = (leg[leg.len() - 1].t, leg[0].t + skip);
    let mut period = 1.0 / f0;
    // the moving averages are one-sided in the leg's last half period
    while ta + 2.8 * period < t_end {
        let i0 = sig.partition_point(|p| p.0 < ta).saturating_sub(1);
        let i1 = (sig.partition_point(|p| p.0 < ta + 2.3 * period) + 1).min(sig.len());
        let slice = &sig[i0..i1];
        let plain = whole_periods(slice.iter().copied(), (ta, ta + 2.3 * period))
            .filter(|w| (w.frequency() / f0 - 1.0).abs() < 0.15)
            .map(|w| (w, 0.0, slice.to_vec()));
        // a growth so fast that the window's first periods lie inside the hysteresis
        // band (e^{σ·2.3T} > 1/HYSTERESIS: σ ≳ 26/s at 26 Hz) leaves one crossing:
        // then the window is taken on x e^{−g(t − t_c)}, g = the growth of the RMS
        // from the window's first half to its second (the crossings of a signal
        // about a zero mean are those of x), and its amplitude at t taken back by e^{g(t − t_c)}
        let wp = plain.or_else(|| {
            let tc = ta + 1.15 * period;
            let rms = |a: f64, b: f64| time_mean(slice.iter().copied(), |v| v * v, (a, b)).sqrt();
            let g = (rms(tc, ta + 2.3 * period) / rms(ta, tc)).ln() / (1.15 * period);
            if !g.is_finite() || g <= 0.0 {
                return None;
            }
            let flat: Vec<(f64, f64)> = slice.iter().map(|&(t, v)| (t, v * (-g * (t - tc)).exp())).collect();
            whole_periods(flat.iter().copied(), (ta, ta + 2.3 * period))
                .filter(|w| (w.frequency() / f0 - 1.0).abs() < 0.15)
                .map(|w| (w, g, flat))
        });
        if let Some((wp, g, y)) = wp {
            let f = wp.frequency();
            let iv = wp.interval();
            let mean = time_mean(y.iter().copied(), |v| v, iv);
            let ms = time_mean(y.iter().copied(), |v| v * v, iv);
            let e = &energy[i0..i1];
            let t = 0.5 * (iv.0 + iv.1);
            let tc = ta + 1.15 * period;
            out.push(EnvelopePoint {
                t,
                amplitude: (2.0 * (ms - mean * mean).max(0.0)).sqrt() * (g * (t - tc)).exp(),
                frequency: f,
                growth: 0.0,
                energy: time_mean(e.iter().copied(), |v| v, iv),
                window: iv.1 - iv.0,
                detrend: g,
            });
            period = 1.0 / f;
            ta = wp.start + 0.5 * period;
        } else {
            ta += period;
        }
    }
    if out.len() < 3 {
        return None;
    }
    for k in 1..out.len() - 1 {
        let (a, b) = (out[k - 1], out[k + 1]);
        out[k].growth = (b.amplitude / a.amplitude).ln() / (b.t - a.t);
    }
    // the window's RMS bias for a growing signal (module docs)
    for p in out.iter_mut() {
        let z = (p.growth - p.detrend) * p.window;
        if z.abs() > 1e-9 {
            p.amplitude /= (z.sinh() / z).sqrt();
        }
    }
    // flattened windows' biases differ from window to window (each its own g): the
    // growth again from the corrected amplitudes
    if out.iter().any(|p| p.detrend != 0.0) {
        let a: Vec<f64> = out.iter().map(|p| p.amplitude).collect();
        for k in 1..out.len() - 1 {
            out[k].growth = (a[k + 1] / a[k - 1]).ln() / (out[k + 1].t - out[k - 1].t);
        }
    }
    // the end points have no central difference
    out.remove(0);
    out.pop();
    // no window within 1.5 periods of the release of the starting force (a second
    // kick; the moving averages spread it over a period either side)
    if let Some(r) = release {
        out.retain(|p| (p.t - r).abs() * p.frequency > 1.5);
    }
    Some(out)
}

/// The legs of constant flow speed of a trace: (U, samples).
pub fn legs(trace: &[Sample]) -> Vec<(f64, &[Sample])> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=trace.len() {
        if i == trace.len() || trace[i].flow_speed != trace[start].flow_speed {
            out.push((trace[start].flow_speed, &trace[start..i]));
            start = i;
        }
    }
    out
}

/// An identification run.
pub struct Run<'a> {
    /// Name (for messages).
    pub name: &'a str,
    /// The samples.
    pub samples: &'a [Sample],
    /// Whether it starts with the configuration's starting force (then its leg
    /// from rest gives the starting amplitude); a run with a weaker force shows the
    /// growth from small amplitudes after the force.
    pub standard_start: bool,
}

/// Settings of [`identify`].
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Seconds skipped after a leg's start (and after the starting force) \[s\].
    pub skip: f64,
    /// Amplitude nodes of the tables.
    pub amplitude_nodes: usize,
    /// Kernel half-width of the local linear fits, as a fraction of the top amplitude.
    pub bandwidth: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self { skip: 0.04, amplitude_nodes: 33, bandwidth: 0.04 }
    }
}

/// Weighted local linear fit y ≈ α + β(a − a₀) at a₀ with Gaussian weights of
/// half-width `b`, centred at the nearest point inside the data's range
/// `[lo, hi]`: a straight extrapolation above `hi` (a limit cycle's restoring
/// slope), the value at `lo` below it (no growth rate is guessed for amplitudes the
/// runs did not reach). The slope has a ridge penalty (b/3)² Σw β² (a prior spread
/// of b/3), so that points bunched much closer than that give their mean.
fn local_linear(points: &[(f64, f64)], a0: f64, b: f64, (lo, hi): (f64, f64)) -> f64 {
    let c = a0.clamp(lo, hi);
    let a0 = a0.max(lo);
    let (mut s0, mut s1, mut s2, mut t0, mut t1) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(a, y) in points {
        let d = a - c;
        let w = (-0.5 * (d / b) * (d / b)).exp();
        s0 += w;
        s1 += w * d;
        s2 += w * d * d;
        t0 += w * y;
        t1 += w * d * y;
    }
    if s0 < 1e-9 {
        return 0.0;
    }
    // ridge on the slope (λ = (b/3)² per unit weight): points bunched within much
    // less than b/3 (a run that stayed on its limit cycle) give a mean, not a slope
    let s2 = s2 + b * b / 9.0 * s0;
    let det = s0 * s2 - s1 * s1;
    let alpha = (s2 * t0 - s1 * t1) / det;
    let beta = (s0 * t1 - s1 * t0) / det;
    alpha + beta * (a0 - c)
}

/// Least-squares gains (a, b) of y ≈ a x + b ẋ/ω̄ over samples.
fn gains(x: &[f64], xd: &[f64], y: &[f64]) -> [f64; 2] {
    let (mut sxx, mut sxd, mut sdd, mut sxy, mut sdy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..x.len() {
        sxx += x[i] * x[i];
        sxd += x[i] * xd[i];
        sdd += xd[i] * xd[i];
        sxy += x[i] * y[i];
        sdy += xd[i] * y[i];
    }
    let det = sxx * sdd - sxd * sxd;
    [(sdd * sxy - sxd * sdy) / det, (sxx * sdy - sxd * sxy) / det]
}

/// Builds the reduced model's data from the runs at the load `r0` ∥ `leakage` with
/// the patch capacitance `c_s`. Every constant-speed leg contributes its envelope
/// to the speed node of its U; the starting amplitude of a node comes from its run
/// from rest (a leg starting at t = 0).
pub fn identify(
    runs: &[Run<'_>],
    c_s: f64,
    r0: f64,
    leakage: f64,
    excitation_end: f64,
    settings: Settings,
) -> Result<(Vec<f64>, Vec<SpeedNode>), String> {
    let tau0 = c_s / crate::piezo::circuit::parallel_conductance(r0, leakage);
    // group envelope points by speed
    struct Acc<'a> {
        u: f64,
        points: Vec<EnvelopePoint>,
        rest: Option<(f64, f64)>,
        top_leg: Option<(&'a [Sample], f64)>,
    }
    let mut accs: Vec<Acc<'_>> = Vec::new();
    for run in runs {
        for (u, leg) in legs(run.samples) {
            let from_rest = leg[0].t < 1e-3;
            // from rest: the windows inside the starting force too (its static
            // deflection is slow content, removed with the 7 Hz mode), but none
            // within 1.5 periods of its release, a second kick
            let Some(env) = envelope(leg, settings.skip, from_rest.then_some(excitation_end)) else {
                return Err(format!("{}: the leg at {u} m/s has too few periods for an envelope", run.name));
            };
            let acc = match accs.iter_mut().position(|a| a.u == u) {
                Some(i) => &mut accs[i],
                None => {
                    accs.push(Acc { u, points: Vec::new(), rest: None, top_leg: None });
                    accs.last_mut().expect("just pushed")
                }
            };
            if from_rest && run.standard_start {
                // the first window after the force's release
                acc.rest = env.iter().find(|p| p.t > excitation_end).map(|p| (p.t, p.amplitude));
            }
            let top = env.iter().map(|p| p.amplitude).fold(0.0, f64::max);
            if acc.top_leg.is_none_or(|(_, a)| top > a) {
                acc.top_leg = Some((leg, top));
            }
            acc.points.extend(env);
        }
    }
    accs.sort_by(|a, b| a.u.total_cmp(&b.u));
    let a_top = accs.iter().flat_map(|a| a.points.iter().map(|p| p.amplitude)).fold(0.0, f64::max) * 1.1;
    let na = settings.amplitude_nodes;
    let amplitudes: Vec<f64> = (0..na).map(|i| a_top * i as f64 / (na - 1) as f64).collect();
    let b = settings.bandwidth * a_top;
    // per node: the tables at the identification load (σ, ω of the envelope)
    struct Total {
        lo: f64,
        hi: f64,
        mass: f64,
        growth: Vec<f64>,
        omega: Vec<f64>,
        mean_omega: f64,
    }
    let tau = std::f64::consts::TAU;
    let mut totals: Vec<Total> = accs
        .iter()
        .map(|acc| {
            let (lo, hi) = acc
                .points
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(lo, hi), p| (lo.min(p.amplitude), hi.max(p.amplitude)));
            // modal mass from the windows in the top fifth of the amplitudes
            let mut masses: Vec<f64> = acc
                .points
                .iter()
                .filter(|p| p.amplitude > 0.8 * hi)
                .map(|p| {
                    let w = tau * p.frequency;
                    2.0 * p.energy / (w * w * p.amplitude * p.amplitude)
                })
                .collect();
            masses.sort_by(f64::total_cmp);
            let sig: Vec<(f64, f64)> = acc.points.iter().map(|p| (p.amplitude, p.growth)).collect();
            let omg: Vec<(f64, f64)> = acc.points.iter().map(|p| (p.amplitude, tau * p.frequency)).collect();
            Total {
                lo,
                hi,
                mass: masses[masses.len() / 2],
                growth: amplitudes.iter().map(|&a| local_linear(&sig, a, b, (lo, hi))).collect(),
                omega: amplitudes.iter().map(|&a| local_linear(&omg, a, b, (lo, hi))).collect(),
                mean_omega: omg.iter().map(|p| p.1).sum::<f64>() / omg.len() as f64,
            }
        })
        .collect();
    // a node whose amplitudes span less than three kernel widths and that was on its
    // limit cycle most of the time takes the amplitude dependence of the nearest node that spans
    // more, scaled to put the limit cycles (σ = 0) at the same place:
    // σ_n(A) = σ_w(A A_w/A_n), ω_n(A) = ω_w(A A_w/A_n) + ω̄_n − ω_w(A_w)
    let table = |v: &[f64], a: f64| {
        let da = amplitudes[1] - amplitudes[0];
        let k = ((a / da) as usize).min(na - 2);
        v[k] + (v[k + 1] - v[k]) * (a / da - k as f64)
    };
    let wide = |t: &Total| t.hi - t.lo >= 3.0 * b;
    // on its limit cycle: the median |σ| of its windows below 1/s
    let on_limit_cycle = |acc: &Acc<'_>| {
        let mut g: Vec<f64> = acc.points.iter().map(|p| p.growth.abs()).collect();
        g.sort_by(f64::total_cmp);
        g.get(g.len() / 2).is_some_and(|m| *m < 1.0)
    };
    let limit = |t: &Total| super::limit_amplitude(&amplitudes, &t.growth).unwrap_or(t.hi);
    for i in 0..totals.len() {
        if wide(&totals[i]) || !on_limit_cycle(&accs[i]) {
            continue;
        }
        let Some(j) = (0..totals.len())
            .filter(|&j| wide(&totals[j]))
            .min_by(|&x, &y| (accs[x].u - accs[i].u).abs().total_cmp(&(accs[y].u - accs[i].u).abs()))
        else {
            return Err("no identified speed spans a range of amplitudes".into());
        };
        let (a_w, a_n) = (limit(&totals[j]), 0.5 * (totals[i].lo + totals[i].hi));
        let r = a_w / a_n;
        let shift = totals[i].mean_omega - table(&totals[j].omega, a_w);
        let growth = amplitudes.iter().map(|&a| table(&totals[j].growth, a * r)).collect();
        let omega = amplitudes.iter().map(|&a| table(&totals[j].omega, a * r) + shift).collect();
        totals[i].growth = growth;
        totals[i].omega = omega;
    }
    let mut nodes = Vec::new();
    for (acc, tot) in accs.iter().zip(&totals) {
        let (hi, m) = (tot.hi, tot.mass);
        let mut growth = Vec::with_capacity(na);
        let mut frequency = Vec::with_capacity(na);
        for k in 0..na {
            let (s_tot, w_tot) = (tot.growth[k], tot.omega[k]);
            let d = 1.0 + w_tot * w_tot * tau0 * tau0;
            growth.push(s_tot + c_s * tau0 / (2.0 * m * d));
            // ω² of the modal equation: the damped frequency's square plus σ²
            frequency.push((w_tot * w_tot + s_tot * s_tot + c_s / (m * d)).sqrt());
        }
        // the starting amplitude: back from the first window after the start along
        // dA/dt = σ(A) A of the identification load's table
        let start_amplitude = acc.rest.map(|(t1, a1)| {
            let steps = (t1 / 1e-4).ceil().max(1.0) as usize;
            let h = t1 / steps as f64;
            (0..steps).fold(a1, |a, _| a * (-table(&tot.growth, a) * h).exp())
        });
        // the shape gains from the last four periods of the leg of largest amplitude
        let (leg, _) = acc.top_leg.expect("a node has a leg");
        let w_ref = tau
            * acc
                .points
                .iter()
                .rev()
                .find(|p| p.amplitude > 0.8 * hi)
                .map_or(acc.points[0].frequency, |p| p.frequency);
        let n = leg.len();
        let span = ((4.0 * tau / w_ref) / (leg[1].t - leg[0].t)) as usize;
        let (i0, i1) = (n.saturating_sub(span + 1).max(1), n - 1);
        let x: Vec<f64> = (i0..i1).map(|i| leg[i].induced_voltage).collect();
        let xd: Vec<f64> = (i0..i1)
            .map(|i| {
                (leg[i + 1].induced_voltage - leg[i - 1].induced_voltage)
                    / (leg[i + 1].t - leg[i - 1].t)
                    / w_ref
            })
            .collect();
        let fit =
            |y: &dyn Fn(&Sample) -> f64| gains(&x, &xd, &(i0..i1).map(|i| y(&leg[i])).collect::<Vec<_>>());
        nodes.push(SpeedNode {
            flow_speed: acc.u,
            modal_mass: m,
            reference_frequency: w_ref,
            amplitude_range: [tot.lo, hi],
            growth,
            frequency,
            start_amplitude,
            tip: fit(&|s| s.tip),
            shape: (0..SHAPE_STATIONS).map(|k| fit(&|s| s.shape[k])).collect(),
            lift: fit(&|s| s.lift),
        });
    }
    Ok((amplitudes, nodes))
}

/// Reads a CSV written by [`Sample::csv_header`]/[`Sample::csv_row`].
pub fn read_csv(text: &str) -> Result<Vec<Sample>, String> {
    text.lines().skip(1).filter(|l| !l.trim().is_empty()).map(Sample::parse_row).collect()
}

/// The data of `nodes` as a [`RomData`] (the provenance fields empty).
pub fn data((amplitudes, nodes): (Vec<f64>, Vec<SpeedNode>), config: &crate::HarvesterConfig) -> RomData {
    RomData {
        provenance: String::new(),
        config: config.clone(),
        capacitance: crate::piezo::patch::capacitance(config),
        amplitudes,
        nodes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// A leg of x = A₀ e^{σt} sin(2π f t) sampled every 1e-4 s (the other fields 0).
    fn leg(a0: f64, sigma: f64, f: f64, t_end: f64) -> Vec<Sample> {
        (1..=(t_end / 1e-4).round() as usize)
            .map(|i| {
                let t = i as f64 * 1e-4;
                Sample {
                    t,
                    flow_speed: 20.0,
                    tip: 0.0,
                    tip_velocity: 0.0,
                    induced_voltage: a0 * (sigma * t).exp() * (TAU * f * t).sin(),
                    voltage: 0.0,
                    power: 0.0,
                    stored_energy: 0.0,
                    lift: 0.0,
                    mechanical_energy: 0.0,
                    shape: [0.0; crate::rom::record::SHAPE_STATIONS],
                }
            })
            .collect()
    }

    /// A growth of 37 1/s at 25 Hz (a factor 30 over a 2.3-period window: the first
    /// periods inside the hysteresis band, as weak20's first 0.2 s) is measured: σ
    /// within 4 % and f within 0.5 % at every window but the last (measured: −2.9 %
    /// at the first, 37.000 between). Not asserted: the amplitude is 22 % high
    /// throughout, the moving averages' gain on a growing harmonic (a constant
    /// factor, so σ is unaffected; `cargo xtask reduce`'s tables carry it in A).
    #[test]
    fn envelope_of_a_fast_growth() {
        let (a0, sigma, f) = (1e-3, 37.0, 25.0);
        let env = envelope(&leg(a0, sigma, f, 0.6), 0.04, None).expect("windows");
        assert!(env.len() > 8, "{} windows", env.len());
        // the last window's moving averages are one-sided (−7 % there)
        let inner = &env[..env.len() - 1];
        let worst = |e: &dyn Fn(&EnvelopePoint) -> f64| inner.iter().map(e).fold(0.0, f64::max);
        let (ds, df) =
            (worst(&|p| (p.growth / sigma - 1.0).abs()), worst(&|p| (p.frequency / f - 1.0).abs()));
        eprintln!("worst relative errors: σ {ds:.4}, f {df:.4}");
        assert!(ds < 0.04 && df < 5e-3, "σ {ds}, f {df}: {env:?}");
        assert!(env.iter().all(|p| p.detrend > 0.0), "a window not flattened: {env:?}");
    }

    /// A slow growth (2 1/s) keeps the plain windows (no flattening).
    #[test]
    fn envelope_of_a_slow_growth_is_not_flattened() {
        let env = envelope(&leg(1.0, 2.0, 26.0, 0.6), 0.04, None).expect("windows");
        assert!(env.iter().all(|p| p.detrend == 0.0));
        assert!(env.iter().all(|p| (p.growth / 2.0 - 1.0).abs() < 0.02), "{env:?}");
    }
}
