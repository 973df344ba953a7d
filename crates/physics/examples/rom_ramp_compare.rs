//! Where the reduced model departs from the full one in a changing flow speed
//! (issue 16's wind ramp; docs/rom_fmu.md, "The wind ramp"), from a full-model trace
//! of `cargo xtask reduce` (`target/rom/paper/<run>.csv`, R = 1 MΩ):
//!
//! - the RMS of V_p and of the terminal voltage per 0.3 s window, full and reduced;
//! - the envelope of V_p of both (the identification's own estimator,
//!   [`envelope`]; the reduced one's ln A interpolated at the full one's window
//!   centres): amplitude, growth rate, frequency;
//! - with `--steps`: for each change of flow speed in the trace, the jump in ln A
//!   of the full model's envelope across it (each side extrapolated to the change
//!   along its own growth rate; the windows of the 0.04 s after it left out, as the
//!   identification leaves them out).
//!
//! The estimator's growth rate is biased where the frequency sweeps, so only the
//! difference between the two models is compared. `--synthetic` shows the bias on
//! e^{∫σ} cos ∫ω with σ rising as on the ramp (5.5 1/s per m/s at 3.2 m/s²) and f
//! falling by `<df>` Hz per m/s (the ramp's: about 0.8).
//!
//! `cargo run --release -p flutter_physics --example rom_ramp_compare -- target/rom/paper/valramp.csv 0:12,2.5:20,5:12`
//! `cargo run --release -p flutter_physics --example rom_ramp_compare -- --steps target/rom/paper/stair.csv target/rom/paper/stairlow.csv`
//! `cargo run --release -p flutter_physics --example rom_ramp_compare -- --synthetic 0.8`
use std::sync::Arc;

use flutter_physics::rom::identify::{EnvelopePoint, envelope, legs, read_csv};
use flutter_physics::rom::record::{SHAPE_STATIONS, Sample, Schedule};
use flutter_physics::rom::{paper_data, simulate};
use flutter_physics::signal::time_mean;

/// The identification's skip after a change of speed \[s\] (`identify::Settings`).
const SKIP: f64 = 0.04;

fn trace(path: &str) -> Vec<Sample> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    read_csv(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The reduced model on `schedule` at 1 MΩ, every 1e-4 s, as samples.
fn reduced(schedule: &Schedule) -> Vec<Sample> {
    let mut cfg = flutter_physics::presets::preset("paper").expect("preset");
    cfg.circuit.load_resistance = 1e6;
    let mut out = Vec::new();
    simulate(Arc::new(paper_data().expect("shipped data")), &cfg, schedule, 1e-4, |s| {
        out.push(Sample {
            t: s.time,
            flow_speed: 0.0,
            tip: s.tip_displacement,
            tip_velocity: s.tip_velocity,
            induced_voltage: s.induced_voltage,
            voltage: s.circuit.voltage,
            power: s.circuit.power,
            stored_energy: 0.0,
            lift: 0.0,
            mechanical_energy: 0.0,
            shape: [0.0; SHAPE_STATIONS],
        })
    })
    .expect("the reduced model runs");
    out
}

/// RMS of `f` over the window `w`, by the time mean the validation test and the report
/// take ([`time_mean`]).
fn rms(v: &[Sample], w: (f64, f64), f: impl Fn(&Sample) -> f64) -> f64 {
    time_mean(v.iter().map(|s| (s.t, f(s))), |x| x * x, w).sqrt()
}

/// The end of the §3.2 starting force \[s\] (the `paper` preset's).
fn release() -> f64 {
    flutter_physics::presets::preset("paper").expect("preset").excitation.duration
}

fn pct(full: f64, reduced: f64) -> f64 {
    100.0 * (reduced / full - 1.0)
}

/// The envelope point of `env` at `t`: ln A, σ and f linear between its windows.
fn at(env: &[EnvelopePoint], t: f64) -> EnvelopePoint {
    let j = env.partition_point(|p| p.t <= t).clamp(1, env.len() - 1);
    let (p, q) = (&env[j - 1], &env[j]);
    let w = (t - p.t) / (q.t - p.t);
    EnvelopePoint {
        t,
        amplitude: (p.amplitude.ln() + w * (q.amplitude.ln() - p.amplitude.ln())).exp(),
        growth: p.growth + w * (q.growth - p.growth),
        frequency: p.frequency + w * (q.frequency - p.frequency),
        ..*q
    }
}

fn compare(path: &str, schedule: &str) {
    let full = trace(path);
    let schedule = Schedule::parse(schedule).expect("schedule");
    let rom = reduced(&schedule);
    let release = release();
    println!("| window [s] | V_p full [V] | reduced | Δ | V full [V] | reduced | Δ |");
    println!("|---|---|---|---|---|---|---|");
    let mut a = 0.5;
    while a + 0.3 <= full[full.len() - 1].t + 1e-9 {
        let w = (a, a + 0.3);
        let (xf, xr) = (rms(&full, w, |s| s.induced_voltage), rms(&rom, w, |s| s.induced_voltage));
        let (vf, vr) = (rms(&full, w, |s| s.voltage), rms(&rom, w, |s| s.voltage));
        println!(
            "| {a:.1}–{:.1} | {xf:.4} | {xr:.4} | {:+.2} % | {vf:.4} | {vr:.4} | {:+.2} % |",
            a + 0.3,
            pct(xf, xr),
            pct(vf, vr)
        );
        a += 0.3;
    }
    let ef = envelope(&full, 0.0, Some(release)).expect("an envelope of the full trace");
    let er = envelope(&rom, 0.0, Some(release)).expect("an envelope of the reduced run");
    println!();
    println!(
        "| t [s] | U [m/s] | A full [V] | reduced | Δ ln A | σ full [1/s] | reduced | f full [Hz] | reduced |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for p in ef.iter().step_by(2).filter(|p| p.t > er[0].t && p.t < er[er.len() - 1].t) {
        let q = at(&er, p.t);
        println!(
            "| {:.3} | {:.2} | {:.4} | {:.4} | {:+.4} | {:+.3} | {:+.3} | {:.3} | {:.3} |",
            p.t,
            schedule.at(p.t),
            p.amplitude,
            q.amplitude,
            (q.amplitude / p.amplitude).ln(),
            p.growth,
            q.growth,
            p.frequency,
            q.frequency
        );
    }
}

/// ln A of an envelope extrapolated to `t` from its two windows nearest `t`.
fn extrapolated(env: &[EnvelopePoint], t: f64) -> f64 {
    let (p, q) = if env[0].t > t { (&env[0], &env[1]) } else { (&env[env.len() - 2], &env[env.len() - 1]) };
    let sigma = (q.amplitude / p.amplitude).ln() / (q.t - p.t);
    let near = if env[0].t > t { p } else { q };
    near.amplitude.ln() + sigma * (t - near.t)
}

fn steps(paths: &[String]) {
    println!("| run | t [s] | U before → after [m/s] | A before [V] | jump in ln A | per m/s |");
    println!("|---|---|---|---|---|---|");
    for path in paths {
        let samples = trace(path);
        let legs = legs(&samples);
        for pair in legs.windows(2) {
            let ((ua, a), (ub, b)) = (pair[0], pair[1]);
            let from_rest = a[0].t < 1e-3;
            let (Some(ea), Some(eb)) =
                (envelope(a, SKIP, from_rest.then_some(release())), envelope(b, SKIP, None))
            else {
                continue;
            };
            let t = b[0].t;
            let (la, lb) = (extrapolated(&ea, t), extrapolated(&eb, t));
            println!(
                "| {path} | {t:.3} | {ua} → {ub} | {:.2} | {:+.4} | {:+.4} |",
                la.exp(),
                lb - la,
                (lb - la) / (ub - ua)
            );
        }
    }
}

/// The estimator on a synthetic growth through a frequency sweep of `df` Hz per m/s.
fn synthetic(df: f64) {
    let h = 1e-4;
    let u = |t: f64| 14.5 + 3.2 * t;
    let sigma = |t: f64| 7.6 + 5.5 * (u(t) - 15.5);
    let (mut ln_a, mut phase) = (0.0f64, 0.0f64);
    let samples: Vec<Sample> = (0..8000)
        .map(|k| {
            let t = k as f64 * h;
            ln_a += sigma(t) * h;
            phase += std::f64::consts::TAU * (26.11 - df * (u(t) - 15.5)) * h;
            Sample {
                t,
                flow_speed: u(t),
                tip: 0.0,
                tip_velocity: 0.0,
                induced_voltage: ln_a.exp() * phase.cos(),
                voltage: 0.0,
                power: 0.0,
                stored_energy: 0.0,
                lift: 0.0,
                mechanical_energy: 0.0,
                shape: [0.0; SHAPE_STATIONS],
            }
        })
        .collect();
    println!("| t [s] | U [m/s] | σ estimated [1/s] | σ [1/s] | bias |");
    println!("|---|---|---|---|---|");
    for p in envelope(&samples, 0.0, None).expect("an envelope").iter().step_by(2) {
        let s = sigma(p.t);
        println!("| {:.3} | {:.2} | {:.3} | {s:.3} | {:+.3} |", p.t, u(p.t), p.growth, p.growth - s);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("--steps") => steps(&args[1..]),
        Some("--synthetic") => synthetic(args.get(1).map_or(0.8, |s| s.parse().expect("df [Hz per m/s]"))),
        Some(path) if args.len() == 2 => compare(path, &args[1]),
        _ => eprintln!(
            "usage: rom_ramp_compare <trace.csv> <schedule> | --steps <trace.csv>... | --synthetic [df]"
        ),
    }
}
