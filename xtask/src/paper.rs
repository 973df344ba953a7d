//! `cargo xtask paper`: the paper's Figs. 8 and 9 and its optimum load, regenerated
//! through the FMU, with a markdown report of the numbers.
//!
//! One run of `python -m flutter_sweep` (one Dask session) holds three sweeps:
//! - `fig8`: preset free_vibration (with the discretisation of `--preset`), released
//!   from the 0.04 m static tip deflection, a fixed simulated time, no settling;
//! - `fig9`: flow speeds, up and down chains and from rest (Fig. 9 a–c);
//! - `load`: load resistances at one flow speed, from rest (mean power against R,
//!   with 1/(ωC^S)).
//!
//! Everything in the report is computed from that run's files; nothing is stored.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;
use flutter_physics::signal;
use serde_json::json;

use crate::plots::{self, LoadOptimum};
use crate::sweep::{self, Execution, Point, Settling, Sweep};
use crate::target_dir;

#[derive(Args, Debug)]
pub struct PaperArgs {
    /// Preset of the flutter runs: paper (Tables 2–3: 4–8 min of wall time per
    /// simulated second per point on a 2-worker LocalCluster, measured), medium (its
    /// run with 11 speeds: 56 min), fast (54 points: 51 s) or coarse (--quick: 2 min).
    #[arg(long, default_value = "paper")]
    pub preset: String,
    /// Fewer points and shorter runs: checks the pipeline, is not the reproduction.
    #[arg(long)]
    pub quick: bool,
    /// Flow speeds \[m/s\], START:STOP:COUNT or V1,V2,… (default 6:20:8; quick 10:16:4).
    #[arg(long)]
    pub speeds: Option<String>,
    /// Load resistances \[Ohm\] (default 1e5:1e9:9:log; quick 1e5:1e9:5:log).
    #[arg(long)]
    pub loads: Option<String>,
    /// Flow speed of the load sweep \[m/s\] (default: the preset's fluid.flow_speed).
    #[arg(long)]
    pub load_speed: Option<f64>,
    /// Simulated time of the free-vibration run \[s\] (default 1; quick 0.5).
    #[arg(long)]
    pub free_vibration_time: Option<f64>,
    /// Longest simulated time of a flutter point \[s\] (default 3; quick 1.2).
    #[arg(long)]
    pub max_time: Option<f64>,
    /// Settling window \[s\] (default 0.3).
    #[arg(long)]
    pub window: Option<f64>,
    #[command(flatten)]
    pub execution: Execution,
    /// Output directory (default: target/paper).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Redraw the figures and rewrite report.md from the results already in --out,
    /// without running anything. Give the options of the run that wrote them: they
    /// are checked against its spec.json.
    #[arg(long)]
    pub report_only: bool,
    /// Run only Fig. 8's free vibration (and write only its part of the report).
    #[arg(long)]
    pub free_vibration_only: bool,
}

impl PaperArgs {
    /// The command line of this run, as the report states it: every option that
    /// changes the points (the execution options do not; the report names the mode).
    fn command(&self) -> String {
        let mut c = format!("cargo xtask paper --preset {}", self.preset);
        if self.quick {
            c.push_str(" --quick");
        }
        if self.free_vibration_only {
            c.push_str(" --free-vibration-only");
        }
        let mut opt = |name: &str, v: Option<String>| {
            if let Some(v) = v {
                let _ = write!(c, " --{name} {v}");
            }
        };
        opt("speeds", self.speeds.clone());
        opt("loads", self.loads.clone());
        opt("load-speed", self.load_speed.map(|x| x.to_string()));
        opt("free-vibration-time", self.free_vibration_time.map(|x| x.to_string()));
        opt("max-time", self.max_time.map(|x| x.to_string()));
        opt("window", self.window.map(|x| x.to_string()));
        c
    }
}

/// RMS tip displacement above which a point counts as fluttering: 10× the floor of
/// the settling criterion (below the floor the beam counts as at rest).
fn flutter_threshold(s: &Settling) -> f64 {
    10.0 * s.floor_displacement
}

pub fn run(args: &PaperArgs) -> Result<(), String> {
    if args.preset == "free_vibration" {
        return Err("--preset is the preset of the flutter runs (paper or coarse)".into());
    }
    let base = flutter_physics::presets::preset(&args.preset).ok_or_else(|| {
        format!("unknown preset {}; known: {}", args.preset, flutter_physics::presets::names())
    })?;
    let q = args.quick;
    let speeds = args.speeds.clone().unwrap_or_else(|| if q { "10:16:4" } else { "6:20:8" }.into());
    let loads =
        args.loads.clone().unwrap_or_else(|| if q { "1e5:1e9:5:log" } else { "1e5:1e9:9:log" }.into());
    let load_speed = args.load_speed.unwrap_or(base.fluid.flow_speed);
    let fv_time = args.free_vibration_time.unwrap_or(if q { 0.5 } else { 1.0 });
    let settling = Settling {
        max_time: args.max_time.unwrap_or(if q { 1.2 } else { Settling::DEFAULT.max_time }),
        window: args.window.unwrap_or(Settling::DEFAULT.window),
        ..Settling::DEFAULT
    };
    let mut fv_settings = Settling { max_time: fv_time, window: fv_time, ..Settling::DEFAULT }.to_json();
    fv_settings["settle"] = json!(false);
    // §3.1: the paper measured (and deflected) the centre of the beam
    let mut fig8_fixed = sweep::differences_from_paper(&args.preset);
    fig8_fixed.push(("probe.position".into(), json!(base.beam.length / 2.0)));
    let fig8 =
        Sweep::new("fig8", "free_vibration", fig8_fixed, Vec::new(), vec!["rest".into()], fv_settings)?;
    let fig9 = Sweep::new(
        "fig9",
        &args.preset,
        Vec::new(),
        vec![sweep::parse_axis(&format!("flow_speed={speeds}"))?],
        vec!["up".into(), "down".into(), "rest".into()],
        settling.to_json(),
    )?;
    let load = Sweep::new(
        "load",
        &args.preset,
        vec![("flow_speed".into(), json!(load_speed))],
        vec![sweep::parse_axis(&format!("load_resistance={loads}"))?],
        vec!["rest".into()],
        settling.to_json(),
    )?;
    let out = args.out.clone().unwrap_or_else(|| target_dir().join("paper"));
    let sweeps = if args.free_vibration_only { vec![fig8] } else { vec![fig8, fig9, load] };
    let outcome = if args.report_only {
        sweep::reuse(&sweeps, &out)?
    } else {
        sweep::execute(&sweeps, &args.execution, &out)?
    };
    let of =
        |name: &str| -> Vec<Point> { outcome.points.iter().filter(|p| p.sweep == name).cloned().collect() };

    let trace = read_trace(&out.join(of("fig8").first().map(|p| p.trace.clone()).unwrap_or_default()))?;
    let fig8_title = sweeps[0].title(&format!("free vibration (Fig. 8), {} discretisation", args.preset));
    plots::fig8(&out.join("fig8.png"), trace.centre(), "centre displacement", &fig8_title)?;
    for (s, what) in sweeps.iter().zip(["", "flow-speed sweep (Fig. 9)", "load sweep"]).skip(1) {
        sweep::plot_sweep(s, &outcome.points, &out, &s.title(what))?;
    }

    let report = report(args, &sweeps, &outcome, &trace, &settling, load_speed);
    let path = out.join("report.md");
    std::fs::write(&path, &report).map_err(|e| format!("{}: {e}", path.display()))?;
    for (s, axis) in sweeps.iter().zip(["-", "flow_speed", "load_resistance"]) {
        println!("{}:\n{}", s.name, sweep::table(&of(&s.name), axis));
    }
    println!("wrote {} (the figures *.png beside it; CSVs, traces/)", path.display());
    Ok(())
}

/// The free-vibration trace: time, tip displacement, voltage and, where the trace
/// has it, the displacement at `probe.position` (the beam's centre for Fig. 8).
struct FreeTrace {
    tip: Vec<(f64, f64, f64)>,
    probe: Option<Vec<(f64, f64, f64)>>,
}

impl FreeTrace {
    /// (t, displacement, voltage) at the centre, or at the tip for a trace recorded
    /// without the probe.
    fn centre(&self) -> &[(f64, f64, f64)] {
        self.probe.as_deref().unwrap_or(&self.tip)
    }
}

/// Reads a trace CSV (`time`, then `python/flutter_sweep/point.py`'s `TRACE`).
fn read_trace(path: &Path) -> Result<FreeTrace, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let header: Vec<&str> = text.lines().next().unwrap_or("").split(',').map(str::trim).collect();
    let probe_col = header.iter().position(|h| *h == "probe_displacement");
    let (mut tip, mut probe) = (Vec::new(), Vec::new());
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap_or(f64::NAN)).collect();
        if v.len() >= 3 {
            tip.push((v[0], v[1], v[2]));
            if let Some(&w) = probe_col.and_then(|c| v.get(c)) {
                probe.push((v[0], w, v[2]));
            }
        }
    }
    let probe = (probe_col.is_some() && probe.len() == tip.len()).then_some(probe);
    Ok(FreeTrace { tip, probe })
}

/// What Fig. 8's trace says: frequency, damping, voltage amplitude and phase.
struct FreeVibration {
    frequency: f64,
    periods: usize,
    zeta: f64,
    x0: f64,
    v_max: f64,
    phase_deg: f64,
}

fn free_vibration(trace: &[(f64, f64, f64)]) -> FreeVibration {
    let n = trace.len();
    let tip = || trace.iter().map(|r| (r.0, r.1));
    let record = (trace.first().map_or(0.0, |r| r.0), trace.last().map_or(0.0, |r| r.0));
    // the FMU's estimator (its `frequency` output), on the recorded trace
    let whole = signal::whole_periods(tip(), record);
    let (frequency, periods) = whole.map_or((f64::NAN, 0), |w| (w.frequency(), w.periods));
    let (start, end) = whole.map_or(record, |w| w.interval());
    let mean = signal::time_mean(tip(), |v| v, (start, end));
    // positive peaks of the displacement, then the mean logarithmic decrement
    let peaks: Vec<f64> = (1..n.saturating_sub(1))
        .filter(|&i| trace[i].1 > 0.0 && trace[i].1 >= trace[i - 1].1 && trace[i].1 > trace[i + 1].1)
        .map(|i| trace[i].1)
        .collect();
    let zeta = if peaks.len() >= 2 {
        let delta = (peaks[0] / peaks[peaks.len() - 1]).ln() / (peaks.len() - 1) as f64;
        delta / (4.0 * std::f64::consts::PI.powi(2) + delta * delta).sqrt()
    } else {
        f64::NAN
    };
    // phase of the voltage relative to the displacement at the measured frequency,
    // over the whole periods
    let omega = 2.0 * std::f64::consts::PI * frequency;
    let (mut xr, mut xi, mut vr, mut vi) = (0.0, 0.0, 0.0, 0.0);
    if periods > 0 {
        for r in trace.iter().filter(|r| r.0 >= start && r.0 <= end) {
            let (s, c) = (omega * r.0).sin_cos();
            xr += (r.1 - mean) * c;
            xi -= (r.1 - mean) * s;
            vr += r.2 * c;
            vi -= r.2 * s;
        }
    }
    let mut phase = (vi.atan2(vr) - xi.atan2(xr)).to_degrees();
    while phase > 180.0 {
        phase -= 360.0;
    }
    while phase <= -180.0 {
        phase += 360.0;
    }
    FreeVibration {
        frequency,
        periods,
        zeta,
        x0: trace.first().map_or(f64::NAN, |r| r.1),
        v_max: trace.iter().map(|r| r.2.abs()).fold(0.0, f64::max),
        phase_deg: if periods > 0 { phase } else { f64::NAN },
    }
}

/// Whether a point flutters: its RMS tip displacement is above `threshold`, or it
/// ended normally without settling while its amplitude still grew by more than the
/// settling tolerance per window (an unstable point that had not reached its limit
/// cycle yet).
fn flutters(p: &Point, threshold: f64, tolerance: f64) -> bool {
    p.rms_tip_displacement > threshold
        || (p.status == "ok" && !p.settled && p.change_displacement > tolerance)
}

/// The flutter onset of a series sorted by speed: the last speed below the first
/// fluttering one, that one, and an estimate between them from a Hopf fit
/// (amplitude² linear in U through the first two fluttering points, when both are
/// above the threshold; else the midpoint).
fn onset(points: &[&Point], threshold: f64, tolerance: f64) -> (Option<f64>, Option<f64>, Option<f64>) {
    let Some(k) = points.iter().position(|p| flutters(p, threshold, tolerance)) else {
        return (points.last().map(|p| p.x("flow_speed")), None, None);
    };
    let above = points[k].x("flow_speed");
    let below = (k > 0).then(|| points[k - 1].x("flow_speed"));
    let estimate = below.map(|b| {
        let fit = points
            .get(k + 1)
            .filter(|p| points[k].rms_tip_displacement > threshold && p.rms_tip_displacement > threshold)
            .and_then(|p| {
                let (u0, a0) = (above, points[k].rms_tip_displacement.powi(2));
                let (u1, a1) = (p.x("flow_speed"), p.rms_tip_displacement.powi(2));
                (a1 > a0).then(|| u0 - a0 * (u1 - u0) / (a1 - a0))
            });
        fit.filter(|u| *u >= b && *u <= above).unwrap_or(0.5 * (b + above))
    });
    (below, Some(above), estimate)
}

/// A number with four significant digits (scientific below 1e-2 or from 1e5), or –.
fn sig(x: f64) -> String {
    if !x.is_finite() {
        "–".into()
    } else if x != 0.0 && (x.abs() < 1e-2 || x.abs() >= 1e5) {
        format!("{x:.3e}")
    } else {
        format!("{x:.4}")
    }
}

/// A relative change as a signed percentage, or –.
fn pct(x: f64) -> String {
    if x.is_finite() { format!("{:+.1} %", 100.0 * x) } else { "–".into() }
}

fn num(x: f64, digits: usize) -> String {
    if x.is_finite() { format!("{x:.digits$e}") } else { "–".into() }
}

fn report(
    args: &PaperArgs,
    sweeps: &[Sweep],
    outcome: &sweep::Outcome,
    trace: &FreeTrace,
    settling: &Settling,
    load_speed: f64,
) -> String {
    let mut r = String::new();
    let points = &outcome.points;
    let of = |name: &str| -> Vec<&Point> { points.iter().filter(|p| p.sweep == name).collect() };
    let _ = writeln!(r, "# FlutterHarvester against Mukogawa et al. (Figs. 8–9)\n");
    let _ = writeln!(
        r,
        "Generated by `{}` ({} points, {:.0} s of wall time, {}). Every number below comes from this run's \
         files in `{}`; rerun the command to regenerate them.\n",
        args.command(),
        points.len(),
        outcome.wall_time,
        outcome.mode,
        outcome.out.display()
    );
    if args.quick {
        let _ = writeln!(
            r,
            "**Quick run**: few points, short runs. It checks the pipeline; it is not the reproduction of the paper.\n"
        );
    }
    if args.preset != "paper" {
        let _ = writeln!(
            r,
            "**Preset `{}`**: not the paper's discretisation (Table 3: 13 elements, 52 × 14 panels, Δt = 1e-4 s); \
             its numbers are not the paper reproduction.\n",
            args.preset
        );
    }
    let unsettled: Vec<&Point> = points.iter().filter(|p| p.sweep != "fig8" && !p.settled).collect();
    if !unsettled.is_empty() {
        let _ = writeln!(
            r,
            "**{} of {} sweep points did not settle** (discarded by the FMU, or still changing at the time limit); \
             their values are those of their last window and are marked in the tables and figures.\n",
            unsettled.len(),
            points.iter().filter(|p| p.sweep != "fig8").count()
        );
    }
    let _ = writeln!(
        r,
        "Settling: windows of {} s, compared once they start ≥ {} s after the point's start; settled when the RMS \
         tip displacement and the RMS voltage of two successive windows differ by ≤ {} % (or both stay below {} m \
         and {} V); at most {} s per point. Statistics over the whole periods of the last window; communication \
         step {} s.\n",
        settling.window,
        settling.min_time,
        100.0 * settling.tolerance,
        settling.floor_displacement,
        settling.floor_voltage,
        settling.max_time,
        settling.step
    );

    // ---- Fig. 8
    let (centre, tip) = (free_vibration(trace.centre()), free_vibration(&trace.tip));
    let at_centre = trace.probe.is_some();
    let _ = writeln!(r, "## Free vibration (Fig. 8)\n\n![Fig. 8](fig8.png)\n");
    let _ = writeln!(
        r,
        "Preset `free_vibration` with the discretisation of `{}`: released at rest from a static deflection (the \
         centre of the beam starts at {} m, the tip at {} m; §3.1 applies 0.04 m \"at the center point\", the \
         preset at the tip: docs/paper.md), still air, R = 1 MΩ, {} s. The paper measured the centre of the beam: \
         the figure shows it{}.\n",
        args.preset,
        num(centre.x0, 3),
        num(tip.x0, 3),
        trace.tip.last().map_or(f64::NAN, |t| t.0),
        if at_centre {
            ""
        } else {
            " (this trace has no probe_displacement: the figure and the centre column show the tip)"
        }
    );
    if let Some(p) = of("fig8").first().filter(|p| p.status != "ok") {
        let _ = writeln!(
            r,
            "**The free-vibration run ended early** ({} at t = {} s): {}. The numbers below cover only the data \
             up to then.\n",
            p.status, p.t_end, p.message
        );
    }
    let phase = |fv: &FreeVibration| {
        if fv.phase_deg.is_finite() { format!("{:.1}°", fv.phase_deg) } else { "–".into() }
    };
    let _ = writeln!(r, "| quantity | centre of the beam | tip |\n|---|---|---|");
    let _ = writeln!(
        r,
        "| frequency (periods) | {} Hz ({}) | {} Hz ({}) |",
        num(centre.frequency, 4),
        centre.periods,
        num(tip.frequency, 4),
        tip.periods
    );
    let _ = writeln!(
        r,
        "| damping ratio from the mean logarithmic decrement | {} | {} |",
        num(centre.zeta, 3),
        num(tip.zeta, 3)
    );
    let _ = writeln!(r, "| largest absolute voltage | {} V | |", num(centre.v_max, 3));
    let _ = writeln!(
        r,
        "| phase of the voltage relative to the displacement | {} | {} |\n",
        phase(&centre),
        phase(&tip)
    );

    if args.free_vibration_only {
        return r;
    }

    // ---- Fig. 9
    let fig9 = of("fig9");
    let threshold = flutter_threshold(settling);
    let _ = writeln!(r, "## Flow-speed sweep (Fig. 9)\n\n![Fig. 9](fig9_fig9.png)\n");
    let _ = writeln!(
        r,
        "▲ increasing U, each point continued from the previous point's state (serialized FMU state); ▼ decreasing \
         U, continued from the top of the increasing sweep; ● every point from rest with the §3.2 starting force. \
         Hollow: not settled; ×: discarded by the FMU. Last change: signed relative change of the RMS values between the last two windows.\n"
    );
    let _ = writeln!(
        r,
        "| series | U [m/s] | status | settled | f [Hz] | RMS tip [mm] | RMS V [V] | mean P [µW] | t [s] | last change (tip, V) |\n|---|---|---|---|---|---|---|---|---|---|"
    );
    for p in &fig9 {
        let _ = writeln!(
            r,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {:.3} | {}, {} |",
            p.series,
            p.x("flow_speed"),
            p.status,
            if p.settled { p.reason.clone() } else { format!("no ({})", p.reason) },
            sig(p.frequency),
            sig(1e3 * p.rms_tip_displacement),
            sig(p.rms_voltage),
            sig(1e6 * p.mean_power),
            p.t_end,
            pct(p.change_displacement),
            pct(p.change_voltage)
        );
    }
    let _ = writeln!(
        r,
        "\nFlutter onset. A point flutters when its RMS tip displacement exceeds {} mm, or when it had not settled \
         and its amplitude still grew by more than {} % per window. Estimate: amplitude² linear in U through the \
         first two fluttering points (both above the threshold), else the midpoint of the bracket.\n",
        threshold * 1e3,
        100.0 * settling.tolerance
    );
    for series in ["up", "rest", "down"] {
        let mut s: Vec<&Point> = fig9.iter().copied().filter(|p| p.series == series).collect();
        if s.is_empty() {
            continue;
        }
        s.sort_by(|a, b| a.x("flow_speed").total_cmp(&b.x("flow_speed")));
        let line = match onset(&s, threshold, settling.tolerance) {
            (below, None, _) => {
                format!("no flutter up to {} m/s", below.map_or("–".into(), |u| u.to_string()))
            }
            (None, Some(a), _) => format!("flutter already at the lowest speed, {a} m/s"),
            (Some(b), Some(a), e) => format!(
                "between {b} and {a} m/s, estimate {} m/s",
                e.map_or("–".into(), |u| format!("{u:.2}"))
            ),
        };
        let what = match series {
            "up" => "increasing U",
            "down" => "decreasing U (where the flutter stops)",
            _ => "from rest",
        };
        let _ = writeln!(r, "- {what}: {line}");
    }
    let errors: Vec<&&Point> = fig9.iter().filter(|p| p.status != "ok").collect();
    for p in errors {
        let _ = writeln!(
            r,
            "- point {} ({} U = {}): {}: {}",
            p.index,
            p.series,
            p.x("flow_speed"),
            p.status,
            p.message
        );
    }

    // ---- load
    let load = of("load");
    let cs = sweeps[2].capacitance();
    let owned: Vec<Point> = load.iter().map(|p| (*p).clone()).collect();
    let opt: Option<LoadOptimum> = plots::load_optimum(&owned, cs);
    let _ = writeln!(
        r,
        "\n## Optimum load at U = {load_speed} m/s\n\n![power against load](load_power_vs_load.png)\n"
    );
    let _ = writeln!(
        r,
        "| R [Ω] | status | settled | f [Hz] | RMS V [V] | mean P [µW] |\n|---|---|---|---|---|---|"
    );
    for p in &load {
        let _ = writeln!(
            r,
            "| {:.3e} | {} | {} | {} | {} | {} |",
            p.x("load_resistance"),
            p.status,
            if p.settled { p.reason.clone() } else { format!("no ({})", p.reason) },
            sig(p.frequency),
            sig(p.rms_voltage),
            sig(1e6 * p.mean_power)
        );
    }
    let _ = writeln!(r);
    let _ = writeln!(
        r,
        "C^S = ε^S w_p l_p / h_p = {} F from the parameters (Eq. 9, C^S = N C_i).",
        cs.map_or("–".into(), |c| num(c, 4))
    );
    match &opt {
        Some(o) => {
            let _ = writeln!(
                r,
                "1/(ωC^S) = {} Ω at f = {:.3} Hz, the frequency of the point of largest mean power among those that ended normally{}.",
                num(o.r_formula, 3),
                o.frequency,
                if o.frequency_status == "ok" {
                    String::new()
                } else {
                    format!(" (here a {} point: no point with status ok has a frequency)", o.frequency_status)
                }
            );
            match o.measured {
                Some(m) => {
                    let _ = writeln!(
                        r,
                        "Measured (points with status ok): largest mean power {} W at R = {} Ω{}; parabola in log R \
                         through it and its neighbours: {} Ω; measured / formula = {:.3}. (The leakage r = 400 MΩ in \
                         parallel with R is not in the formula.)",
                        num(m.power, 4),
                        num(m.r_grid, 3),
                        if m.interior {
                            ""
                        } else {
                            ", at the end of the grid: the optimum may lie beyond it"
                        },
                        num(m.r_refined, 3),
                        m.r_refined / o.r_formula
                    );
                }
                None => {
                    let _ = writeln!(
                        r,
                        "Fewer than three load points ended normally: no measured optimum (the others were \
                         discarded or failed; see the table)."
                    );
                }
            }
        }
        None => {
            let _ = writeln!(r, "No load point has a frequency: no optimum.");
        }
    }

    // ---- run time
    let total: f64 = points.iter().map(|p| p.wall_time).sum();
    let _ = writeln!(
        r,
        "\n## Run time\n\n{:.0} s of wall time for {} points ({:.0} s summed over the points, {}).",
        outcome.wall_time,
        points.len(),
        total,
        outcome.mode
    );
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        paper: PaperArgs,
    }

    fn args(line: &[&str]) -> PaperArgs {
        Cli::try_parse_from(std::iter::once("paper").chain(line.iter().copied())).unwrap().paper
    }

    #[test]
    fn the_report_states_every_option_that_changes_the_points() {
        assert_eq!(args(&[]).command(), "cargo xtask paper --preset paper");
        let a = args(&[
            "--preset",
            "medium",
            "--speeds",
            "13,14",
            "--loads",
            "1e6:1e8:5:log",
            "--max-time",
            "2.5",
            "--workers",
            "3",
        ]);
        assert_eq!(
            a.command(),
            "cargo xtask paper --preset medium --speeds 13,14 --loads 1e6:1e8:5:log --max-time 2.5",
            "xtask::paper: the report's command line lost an option"
        );
    }

    /// The Fig. 8 trace is read at the centre when it has `probe_displacement`
    /// (a column after the three older ones) and falls back to the tip without it.
    #[test]
    fn the_fig8_trace_is_the_probe_when_recorded() {
        let dir = std::env::temp_dir().join(format!("xtask-paper-trace-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let with = dir.join("with.csv");
        std::fs::write(
            &with,
            "time,tip_displacement,voltage,power,probe_displacement\n0,0.1,2,3,0.04\n1,0.2,4,5,0.05\n",
        )
        .unwrap();
        let t = read_trace(&with).unwrap();
        assert_eq!(t.centre(), &[(0.0, 0.04, 2.0), (1.0, 0.05, 4.0)], "xtask::paper: centre column");
        assert_eq!(t.tip, [(0.0, 0.1, 2.0), (1.0, 0.2, 4.0)]);
        let without = dir.join("without.csv");
        std::fs::write(&without, "time,tip_displacement,voltage,power\n0,0.1,2,3\n").unwrap();
        let t = read_trace(&without).unwrap();
        assert!(t.probe.is_none());
        assert_eq!(t.centre(), &[(0.0, 0.1, 2.0)], "xtask::paper: an old trace falls back to the tip");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Fig. 8's analysis on a synthetic free vibration: tip 0.04 e^{−σt} cos ω_d t,
    /// voltage 5 e^{−σt} cos(ω_d t − 89°), σ = 0.8 /s, f_d = 6.5 Hz, 1 s at 1e-3 s.
    /// Expected: 5 whole periods (upward crossings near (k + 3/4)/f_d, k = 0 … 5); the
    /// frequency within 1e-4 of f_d (the crossings are of the window mean, 7e-4 of the
    /// amplitude, which biases a decaying sine's frequency by −2e-5: see
    /// `flutter_physics::signal`'s decaying-sine test; measured −2.1e-5); ζ = σ/ω_n
    /// within 1e-3 (the log decrement of exponential peaks, sampled within
    /// (ω_d dt/2)²/2 = 2e-4 of their height; measured 4e-5); the phase −89° within
    /// 1.5° (the decay leaks σ/(2ω_d) = 1 % of each amplitude into the phase of its
    /// single-frequency projection: ≤ 0.6° per signal; measured −90.1°).
    #[test]
    fn free_vibration_of_a_synthetic_trace() {
        let (sigma, fd, lag) = (0.8, 6.5, 89f64.to_radians());
        let wd = std::f64::consts::TAU * fd;
        let trace: Vec<(f64, f64, f64)> = (0..=1000)
            .map(|i| {
                let t = i as f64 * 1e-3;
                let e = (-sigma * t).exp();
                (t, 0.04 * e * (wd * t).cos(), 5.0 * e * (wd * t - lag).cos())
            })
            .collect();
        let fv = free_vibration(&trace);
        assert_eq!(fv.periods, 5, "xtask::paper: Fig. 8 periods");
        assert!((fv.frequency / fd - 1.0).abs() < 1e-4, "xtask::paper: Fig. 8 frequency {}", fv.frequency);
        let zeta = sigma / (sigma * sigma + wd * wd).sqrt();
        assert!((fv.zeta / zeta - 1.0).abs() < 1e-3, "xtask::paper: Fig. 8 damping {} vs {zeta}", fv.zeta);
        assert!((fv.phase_deg + 89.0).abs() < 1.5, "xtask::paper: Fig. 8 phase {}°", fv.phase_deg);
    }

    #[test]
    fn report_only_refuses_the_results_of_another_command() {
        let dir = std::env::temp_dir().join(format!("xtask_paper_reuse_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let sweep = |speeds: &str| {
            Sweep::new(
                "fig9",
                "coarse",
                Vec::new(),
                vec![sweep::parse_axis(&format!("flow_speed={speeds}")).unwrap()],
                vec!["up".into()],
                Settling::DEFAULT.to_json(),
            )
            .unwrap()
        };
        // written as `execute` writes it, by the run with speeds 13,14
        std::fs::write(dir.join("spec.json"), sweep::spec(&[sweep("13,14")]).to_string()).unwrap();
        let err = sweep::reuse(&[sweep("13,15")], &dir).err().expect("another axis must be refused");
        assert!(err.contains("another command"), "xtask::sweep::reuse: {err}");
        // the same command gets past the check and then needs the results file
        let err = sweep::reuse(&[sweep("13,14")], &dir).err().expect("no results.json here");
        assert!(err.contains("results.json"), "xtask::sweep::reuse: {err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
