//! `cargo xtask reduce`: identifies the reduced-order harvester
//! ([`flutter_physics::rom`]) from the full model and validates it.
//!
//! 1. Runs the full model of `--preset` (the coupled harvester, in this process, up
//!    to `--jobs` runs in parallel on their own threads: not on Dask like the sweeps;
//!    the same runs can be made in separate processes, each one
//!    `cargo run --release -p flutter_physics --example rom_record -- <preset>
//!    <schedule> <load> target/rom/<preset>/<name>.csv [force fraction]`, which is how
//!    the committed `paper` data's traces were made, then `--no-full`) for the identification
//!    cases (growth from rest, a staircase of decays from the 20 m/s limit cycle) and
//!    the validation cases, one CSV of every internal step each in
//!    `target/rom/<preset>/` (kept: an existing file is reused unless `--rerun`).
//! 2. Identifies the reduced model from the identification cases alone and writes
//!    `crates/physics/data/rom_<preset>.json`, the command, git revision and date
//!    in its `provenance`.
//! 3. Writes the full model's limit cycles of the validation cases, and those of
//!    the committed sweep (`docs/figures/paper_<preset>_{fig9,load}.csv`, the full
//!    model's points from rest at speeds and loads not identified), to
//!    `crates/physics/tests/validation/data/rom_<preset>_reference.csv` (the release
//!    validation test's references), and the report `docs/rom_<preset>_report.md`
//!    with figures overlaying the reduced and the full time histories.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use clap::Args;
use flutter_physics::config::CircuitKind;
use flutter_physics::rom::identify::{Run, Settings, data, identify, read_csv};
use flutter_physics::rom::record::{Sample, Schedule, record};
use flutter_physics::rom::{LimitCycle, RomData, limit_cycle, simulate};
use plotters::prelude::*;

use crate::{root, run_output, target_dir};

#[derive(Args, Debug)]
pub struct ReduceArgs {
    /// The full model's preset (paper: ~300–400 s of CPU per simulated second and
    /// run; 10 s of simulated time to identify, 3.4 s to validate, 10 s more with
    /// `--long`; fast: seconds).
    #[arg(long, default_value = "paper")]
    pub preset: String,
    /// Run the full model again even where its trace exists.
    #[arg(long)]
    pub rerun: bool,
    /// Full-model runs in parallel.
    #[arg(long, default_value_t = 2)]
    pub jobs: usize,
    /// The reduced model's step \[s\].
    #[arg(long, default_value_t = 1e-4)]
    pub step: f64,
    /// Also run the validation cases that are not run by default (the 5 s ramp and
    /// the 5 s rectifier run: ~1500 s of CPU each on `paper`).
    #[arg(long)]
    pub long: bool,
    /// Do not run the full model: use the traces there are (a missing validation
    /// trace is reported as not run).
    #[arg(long)]
    pub no_full: bool,
    /// Do not identify (and do not run the identification cases): keep the shipped
    /// `crates/physics/data/rom_<preset>.json` and regenerate only the references and
    /// the report from it (for a validation trace added after the identification
    /// traces are gone, or a change of the reduced model's circuit code).
    #[arg(long)]
    pub keep_data: bool,
}

/// What a case is for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Role {
    /// Used by the identification.
    Identify,
    /// Compared with, never identified from.
    Validate,
    /// A validation case run only with `--long`.
    Long,
}

/// A full-model run: name, flow-speed schedule, load (`None`: the rectifier).
pub struct Case {
    pub name: &'static str,
    pub schedule: &'static str,
    pub load: Option<f64>,
    pub role: Role,
    /// The starting force as a fraction of the preset's (1: the preset's).
    pub force: f64,
}

/// The identification load (the preset's, paper Table 2) is 1 MΩ; the validation
/// cases use speeds and loads the identification does not.
pub const CASES: &[Case] = &[
    Case {
        name: "stair",
        schedule: "0:20,0.9:20,0.9:18,1.2:18,1.2:16,1.5:16,1.5:14,1.9:14,1.9:12,2.3:12",
        load: Some(1e6),
        role: Role::Identify,
        force: 1.0,
    },
    Case {
        name: "stairlow",
        schedule: "0:18,0.5:18,0.5:15.5,0.85:15.5,0.85:14.5,1.25:14.5,1.25:13,1.65:13",
        load: Some(1e6),
        role: Role::Identify,
        force: 1.0,
    },
    Case { name: "rest12", schedule: "0:12,0.8:12", load: Some(1e6), role: Role::Identify, force: 1.0 },
    Case { name: "rest13", schedule: "0:13,1.0:13", load: Some(1e6), role: Role::Identify, force: 1.0 },
    Case { name: "rest14", schedule: "0:14,1.3:14", load: Some(1e6), role: Role::Identify, force: 1.0 },
    Case { name: "rest14_5", schedule: "0:14.5,1.3:14.5", load: Some(1e6), role: Role::Identify, force: 1.0 },
    Case { name: "rest15_5", schedule: "0:15.5,1.1:15.5", load: Some(1e6), role: Role::Identify, force: 1.0 },
    Case { name: "rest16", schedule: "0:16,1.0:16", load: Some(1e6), role: Role::Identify, force: 1.0 },
    Case { name: "rest18", schedule: "0:18,0.8:18", load: Some(1e6), role: Role::Identify, force: 1.0 },
    Case { name: "weak14", schedule: "0:14,1.3:14", load: Some(1e6), role: Role::Identify, force: 0.01 },
    Case {
        name: "weak14_5",
        schedule: "0:14.5,1.3:14.5",
        load: Some(1e6),
        role: Role::Identify,
        force: 0.01,
    },
    Case {
        name: "weak15_5",
        schedule: "0:15.5,1.2:15.5",
        load: Some(1e6),
        role: Role::Identify,
        force: 0.01,
    },
    Case { name: "weak16", schedule: "0:16,1.2:16", load: Some(1e6), role: Role::Identify, force: 0.01 },
    Case { name: "weak18", schedule: "0:18,0.7:18", load: Some(1e6), role: Role::Identify, force: 0.01 },
    Case { name: "weak20", schedule: "0:20,0.6:20", load: Some(1e6), role: Role::Identify, force: 0.01 },
    Case { name: "val15", schedule: "0:15,1.5:15", load: Some(1e6), role: Role::Validate, force: 1.0 },
    Case { name: "val17r5", schedule: "0:17,1.0:17", load: Some(1e5), role: Role::Validate, force: 1.0 },
    Case { name: "val19r9", schedule: "0:19,0.9:19", load: Some(1e9), role: Role::Validate, force: 1.0 },
    Case { name: "valramp", schedule: "0:12,2.5:20,5:12", load: Some(1e6), role: Role::Long, force: 1.0 },
    Case { name: "valrect", schedule: "0:17,5:17", load: None, role: Role::Long, force: 1.0 },
];

fn config_of(preset: &str, case: &Case) -> Result<flutter_physics::HarvesterConfig, String> {
    let mut cfg =
        flutter_physics::presets::preset(preset).ok_or_else(|| format!("unknown preset `{preset}`"))?;
    match case.load {
        Some(r) => cfg.circuit.load_resistance = r,
        None => cfg.circuit.kind = CircuitKind::Rectifier,
    }
    cfg.excitation.force *= case.force;
    Ok(cfg)
}

/// The trace directory of a preset.
pub fn trace_dir(preset: &str) -> PathBuf {
    target_dir().join("rom").join(preset)
}

/// Runs the full model for the cases whose traces are missing (or all, `rerun`).
fn run_full(args: &ReduceArgs, cases: &[&'static Case]) -> Result<(), String> {
    let dir = trace_dir(&args.preset);
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let todo: Vec<&'static Case> = cases
        .iter()
        .copied()
        .filter(|c| args.rerun || !dir.join(format!("{}.csv", c.name)).exists())
        .collect();
    let queue = Arc::new(Mutex::new(todo));
    let errors = Arc::new(Mutex::new(Vec::<String>::new()));
    std::thread::scope(|s| {
        for _ in 0..args.jobs.max(1) {
            let (queue, errors, dir) = (queue.clone(), errors.clone(), dir.clone());
            s.spawn(move || {
                loop {
                    let Some(case) = queue.lock().expect("queue").pop() else { break };
                    let result = (|| -> Result<(), String> {
                        let cfg = config_of(&args.preset, case)?;
                        let schedule = Schedule::parse(case.schedule)?;
                        let mut text = Sample::csv_header();
                        text.push('\n');
                        let t0 = std::time::Instant::now();
                        eprintln!("reduce: full model `{}` ({})", case.name, case.schedule);
                        record(&cfg, &schedule, |smp| {
                            text.push_str(&smp.csv_row());
                            text.push('\n');
                        })
                        .map_err(|e| format!("{}: {e}", case.name))?;
                        eprintln!("reduce: `{}` done in {:.0} s", case.name, t0.elapsed().as_secs_f64());
                        std::fs::write(dir.join(format!("{}.csv", case.name)), text)
                            .map_err(|e| e.to_string())
                    })();
                    if let Err(e) = result {
                        errors.lock().expect("errors").push(e);
                    }
                }
            });
        }
    });
    let errors = errors.lock().expect("errors");
    if errors.is_empty() { Ok(()) } else { Err(errors.join("; ")) }
}

fn trace(preset: &str, name: &str) -> Option<Vec<Sample>> {
    read_csv(&std::fs::read_to_string(trace_dir(preset).join(format!("{name}.csv"))).ok()?).ok()
}

/// The reduced model's run of a case: (t, tip, V, P, stored energy) and the range
/// messages.
pub struct RomRun {
    pub t: Vec<f64>,
    pub tip: Vec<f64>,
    pub voltage: Vec<f64>,
    pub power: Vec<f64>,
    pub stored: Vec<f64>,
    pub notes: Vec<String>,
}

pub fn rom_run(
    d: &Arc<RomData>,
    cfg: &flutter_physics::HarvesterConfig,
    schedule: &Schedule,
    h: f64,
) -> Result<RomRun, String> {
    let mut r =
        RomRun { t: vec![], tip: vec![], voltage: vec![], power: vec![], stored: vec![], notes: vec![] };
    r.notes = simulate(d.clone(), cfg, schedule, h, |s| {
        r.t.push(s.time);
        r.tip.push(s.tip_displacement);
        r.voltage.push(s.circuit.voltage);
        r.power.push(s.circuit.power);
        r.stored.push(s.stored_energy);
    })?;
    Ok(r)
}

/// A reference row: what the full model gave for a case.
#[derive(Clone, Debug)]
pub struct Reference {
    pub name: String,
    /// lc (limit-cycle criteria; with a rise time when known), onset_point (only the
    /// onset's amplitude), ramp_window (RMS voltage over [t_end − 0.3, t_end]),
    /// storage (stored energy at t_end, `value`).
    pub kind: &'static str,
    pub value: f64,
    pub flow_speed: f64,
    pub load: f64,
    pub t_end: f64,
    pub lc: LimitCycle,
    pub source: String,
}

/// The rest rows of a committed sweep CSV (`series == rest`): name, U, R, t_end, f,
/// RMS tip, RMS V, mean P.
fn sweep_rows(path: &Path, axis: &str, other: f64) -> Vec<Reference> {
    let Ok(text) = std::fs::read_to_string(path) else { return vec![] };
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n);
    let (Some(series), Some(x), Some(t_end), Some(f), Some(tip), Some(v), Some(p), Some(status)) = (
        col("series"),
        col(axis),
        col("t_end"),
        col("frequency"),
        col("rms_tip_displacement"),
        col("rms_voltage"),
        col("mean_power"),
        col("settled"),
    ) else {
        return vec![];
    };
    lines
        .filter_map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            if c.get(series) != Some(&"rest") || c.get(status) != Some(&"True") {
                return None;
            }
            let num = |i: usize| c.get(i).and_then(|s| s.parse::<f64>().ok());
            let xv = num(x)?;
            let (u, r) = if axis == "flow_speed" { (xv, other) } else { (other, xv) };
            Some(Reference {
                name: format!("sweep U{u} R{r:e}"),
                kind: "lc",
                value: f64::NAN,
                flow_speed: u,
                load: r,
                t_end: num(t_end)?,
                lc: LimitCycle {
                    frequency: num(f)?,
                    rms_tip: num(tip)?,
                    rms_voltage: num(v)?,
                    mean_power: num(p)?,
                    rise_time: f64::NAN,
                },
                source: path.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned()),
            })
        })
        .collect()
}

/// The rows of a reference CSV written by this command (its header and comment
/// lines skipped; a row that does not parse is left out).
fn stored_references(text: &str) -> Vec<Reference> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("name,"))
        .filter_map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            let n = |i: usize| c.get(i)?.parse::<f64>().ok();
            let kind =
                ["lc", "onset_point", "ramp_window", "storage"].into_iter().find(|k| Some(k) == c.get(1))?;
            Some(Reference {
                name: c[0].to_string(),
                kind,
                flow_speed: n(2)?,
                load: n(3)?,
                t_end: n(4)?,
                lc: LimitCycle {
                    frequency: n(5)?,
                    rms_tip: n(6)?,
                    rms_voltage: n(7)?,
                    mean_power: n(8)?,
                    rise_time: n(9)?,
                },
                value: n(10)?,
                source: c.get(11)?.to_string(),
            })
        })
        .collect()
}

fn pct(full: f64, rom: f64) -> f64 {
    100.0 * (rom / full - 1.0)
}

/// Overlay figure: tip displacement and voltage, full (blue/red) and reduced (black).
fn overlay(path: &Path, title: &str, full: &[Sample], rom: &RomRun) -> Result<(), String> {
    let e = |x: &dyn std::fmt::Display| x.to_string();
    if !crate::run::fonts() {
        return Err("no DejaVu Sans for the figures' text".into());
    }
    let root = BitMapBackend::new(path, (1200, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let (top, rest) = root.split_vertically(40);
    top.titled(title, ("sans-serif", 22)).map_err(|x| e(&x))?;
    let panels = rest.split_evenly((2, 1));
    let t_end = full.last().map_or(1.0, |s| s.t);
    let series: [(&str, Vec<f64>, Vec<f64>, RGBColor); 2] = [
        (
            "tip displacement [mm]",
            full.iter().map(|s| 1e3 * s.tip).collect(),
            rom.tip.iter().map(|v| 1e3 * v).collect(),
            RGBColor(30, 60, 200),
        ),
        ("voltage [V]", full.iter().map(|s| s.voltage).collect(), rom.voltage.clone(), RGBColor(200, 30, 30)),
    ];
    for (area, (label, f, r, color)) in panels.iter().zip(series) {
        let lim = f.iter().chain(&r).fold(0.0f64, |m, v| m.max(v.abs())) * 1.05 + 1e-12;
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, -lim..lim)
            .map_err(|x| e(&x))?;
        chart.configure_mesh().x_desc("time [s]").y_desc(label).draw().map_err(|x| e(&x))?;
        chart
            .draw_series(LineSeries::new(full.iter().zip(&f).map(|(s, v)| (s.t, *v)), color.stroke_width(1)))
            .map_err(|x| e(&x))?
            .label("full model")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        chart
            .draw_series(LineSeries::new(rom.t.iter().zip(&r).map(|(t, v)| (*t, *v)), BLACK.stroke_width(1)))
            .map_err(|x| e(&x))?
            .label("reduced model")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| x.to_string())
}

/// Onset by the rule of `cargo xtask paper`'s report: a point flutters when its RMS
/// tip displacement exceeds 1 mm; amplitude² linear in U through the first two
/// fluttering points (else the midpoint of the bracket).
pub fn onset(points: &[(f64, f64)]) -> Option<f64> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a.0.total_cmp(&b.0));
    let k = p.iter().position(|q| q.1 > 1e-3)?;
    match (p.get(k), p.get(k + 1)) {
        (Some(a), Some(b)) if b.1 > 1e-3 && b.1 * b.1 > a.1 * a.1 => {
            Some(a.0 - a.1 * a.1 * (b.0 - a.0) / (b.1 * b.1 - a.1 * a.1))
        }
        _ => (k > 0).then(|| 0.5 * (p[k - 1].0 + p[k].0)),
    }
}

/// The report's check of the interpolation in U on the identification's own data:
/// each inner speed's limit cycle from rest at the identification load, from the
/// tables without that speed against the tables with it (twice the node spacing:
/// an upper estimate of the interpolation's error between the nodes).
fn interpolation_check(
    md: &mut String,
    d: &Arc<RomData>,
    cfg: &flutter_physics::HarvesterConfig,
    h: f64,
) -> Result<(), String> {
    md.push_str("## The interpolation in U, on the identified speeds

Each inner speed's limit cycle from rest (2 s, the last 0.3 s, the identification load) predicted from the tables of the other speeds, against the tables with it: the interpolation's error at twice the node spacing, from the identification's data alone.

| U [m/s] | RMS tip with it [mm] | without it | Δ | f with it [Hz] | without it | Δ |
|---|---|---|---|---|---|---|
");
    let cycle = |data: &Arc<RomData>, u: f64| -> Result<Option<LimitCycle>, String> {
        let rom = rom_run(data, cfg, &Schedule(vec![(0.0, u), (2.0, u)]), h)?;
        Ok(limit_cycle(&rom.t, &rom.tip, &rom.voltage, &rom.power, 0.3))
    };
    for k in 1..d.nodes.len().saturating_sub(1) {
        let u = d.nodes[k].flow_speed;
        let mut without = (**d).clone();
        without.nodes.remove(k);
        let (Some(a), Some(b)) = (cycle(d, u)?, cycle(&Arc::new(without), u)?) else {
            writeln!(md, "| {u} | no whole periods ||||||").expect("string");
            continue;
        };
        writeln!(
            md,
            "| {u} | {:.3} | {:.3} | {:+.2} % | {:.4} | {:.4} | {:+.2} % |",
            1e3 * a.rms_tip,
            1e3 * b.rms_tip,
            pct(a.rms_tip, b.rms_tip),
            a.frequency,
            b.frequency,
            pct(a.frequency, b.frequency)
        )
        .expect("string");
    }
    md.push('\n');
    Ok(())
}

pub fn run(args: &ReduceArgs) -> Result<(), String> {
    let preset = args.preset.as_str();
    // with the shipped data kept, the identification runs are not needed
    let wanted: Vec<&'static Case> = CASES
        .iter()
        .filter(|c| c.role != Role::Long || args.long)
        .filter(|c| c.role != Role::Identify || !args.keep_data)
        .collect();
    if !args.no_full {
        run_full(args, &wanted)?;
    }
    // identification
    let mut missing = Vec::new();
    let mut ident: Vec<(&Case, Vec<Sample>)> = Vec::new();
    for c in CASES.iter().filter(|c| c.role == Role::Identify) {
        match trace(preset, c.name) {
            _ if args.keep_data => ident.push((c, Vec::new())),
            Some(t) => ident.push((c, t)),
            None if args.no_full => missing.push(c.name),
            None => return Err(format!("trace `{}` missing", c.name)),
        }
    }
    let cfg = flutter_physics::presets::preset(preset).ok_or("unknown preset")?;
    let r0 = CASES[0].load.expect("identification at a load");
    let rev = run_output(std::process::Command::new("git").arg("-C").arg(root()).args([
        "rev-parse",
        "--short",
        "HEAD",
    ]))
    .map(|s| s.trim().to_string())
    .unwrap_or_else(|_| "unknown".into());
    let date = run_output(std::process::Command::new("date").args(["-u", "+%Y-%m-%dT%H:%M:%SZ"]))
        .map(|s| s.trim().to_string())
        .unwrap_or_default();
    let data_path = root().join(format!("crates/physics/data/rom_{preset}.json"));
    let (d, cmdline) = if args.keep_data {
        let text =
            std::fs::read_to_string(&data_path).map_err(|e| format!("{}: {e}", data_path.display()))?;
        let d: RomData = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", data_path.display()))?;
        let full = if args.no_full { " --no-full" } else { "" };
        (d, format!("cargo xtask reduce --preset {preset}{full} --keep-data"))
    } else {
        let cmdline = format!("cargo xtask reduce --preset {preset}");
        let d = identify_and_write(&ident, &cfg, r0, &format!("{cmdline} (git {rev}, {date})"), &data_path)?;
        (d, cmdline)
    };
    let d = Arc::new(d);

    // references: the validation traces and the committed sweep
    let mut refs: Vec<Reference> = Vec::new();
    let mut figures = Vec::new();
    let mut long_notes = Vec::new();
    let ref_path = root().join(format!("crates/physics/tests/validation/data/rom_{preset}_reference.csv"));
    let stored = std::fs::read_to_string(&ref_path).map(|t| stored_references(&t)).unwrap_or_default();
    let mut kept = Vec::new();
    for case in CASES.iter().filter(|c| c.role != Role::Identify) {
        let Some(full) = trace(preset, case.name) else {
            // the full model's references do not depend on the reduced model: keep
            // the stored rows of a trace that is not on this machine
            let source = format!("target/rom/{preset}/{}.csv", case.name);
            let rows: Vec<Reference> = stored.iter().filter(|r| r.source == source).cloned().collect();
            if !rows.is_empty() {
                kept.push(case.name);
                refs.extend(rows);
                continue;
            }
            long_notes.push(format!(
                "`{}` ({}, {}): no full-model trace",
                case.name,
                case.schedule,
                case.load.map_or("rectifier".into(), |r| format!("{r:e} Ω"))
            ));
            continue;
        };
        let schedule = Schedule::parse(case.schedule)?;
        let ccfg = config_of(preset, case)?;
        let rom = rom_run(&d, &ccfg, &schedule, args.step)?;
        let png = root().join(format!("docs/figures/rom_{preset}_{}.png", case.name));
        overlay(
            &png,
            &format!("{}: full model ({preset}) and reduced model, {} ", case.name, case.schedule),
            &full,
            &rom,
        )?;
        figures.push((case.name, png));
        let t: Vec<f64> = full.iter().map(|s| s.t).collect();
        if case.name == "valramp" {
            let v: Vec<(f64, f64)> = full.iter().map(|s| (s.t, s.voltage)).collect();
            let mut te = 0.8;
            while te <= schedule.end() + 1e-9 {
                let rms =
                    flutter_physics::signal::time_mean(v.iter().copied(), |x| x * x, (te - 0.3, te)).sqrt();
                refs.push(Reference {
                    name: format!("valramp_{te:.1}"),
                    kind: "ramp_window",
                    value: f64::NAN,
                    flow_speed: f64::NAN,
                    load: case.load.unwrap_or(f64::NAN),
                    t_end: te,
                    lc: LimitCycle {
                        rms_voltage: rms,
                        frequency: f64::NAN,
                        rms_tip: f64::NAN,
                        mean_power: f64::NAN,
                        rise_time: f64::NAN,
                    },
                    source: format!("target/rom/{preset}/{}.csv", case.name),
                });
                te += 0.3;
            }
        }
        if case.name == "valrect" {
            let last = full.last().ok_or("empty trace")?;
            refs.push(Reference {
                name: case.name.into(),
                kind: "storage",
                value: last.stored_energy,
                flow_speed: schedule.at(0.0),
                load: f64::NAN,
                t_end: last.t,
                lc: LimitCycle {
                    frequency: f64::NAN,
                    rms_tip: f64::NAN,
                    rms_voltage: f64::NAN,
                    mean_power: f64::NAN,
                    rise_time: f64::NAN,
                },
                source: format!("target/rom/{preset}/{}.csv", case.name),
            });
        }
        if case.role == Role::Validate {
            let lc = limit_cycle(
                &t,
                &full.iter().map(|s| s.tip).collect::<Vec<_>>(),
                &full.iter().map(|s| s.voltage).collect::<Vec<_>>(),
                &full.iter().map(|s| s.power).collect::<Vec<_>>(),
                0.3,
            )
            .ok_or_else(|| format!("{}: no whole periods", case.name))?;
            refs.push(Reference {
                name: case.name.into(),
                kind: "lc",
                value: f64::NAN,
                flow_speed: schedule.at(0.0),
                load: case.load.unwrap_or(f64::NAN),
                t_end: schedule.end(),
                lc,
                source: format!("target/rom/{preset}/{}.csv", case.name),
            });
        }
    }
    let identified: Vec<f64> = d.nodes.iter().map(|n| n.flow_speed).collect();
    let fig9 = root().join(format!("docs/figures/paper_{preset}_fig9.csv"));
    let load = root().join(format!("docs/figures/paper_{preset}_load.csv"));
    let sweep: Vec<Reference> = sweep_rows(&fig9, "flow_speed", cfg.circuit.load_resistance)
        .into_iter()
        .chain(sweep_rows(&load, "load_resistance", cfg.fluid.flow_speed))
        .collect();
    let onset_full = onset(
        &sweep.iter().filter(|r| r.load == r0).map(|r| (r.flow_speed, r.lc.rms_tip)).collect::<Vec<_>>(),
    );
    for r in sweep.iter().filter(|r| r.load == r0) {
        refs.push(Reference { name: format!("onset U{}", r.flow_speed), kind: "onset_point", ..r.clone() });
    }
    let mut seen: Vec<(f64, f64)> = Vec::new();
    for r in sweep {
        let ident_point = identified.contains(&r.flow_speed) && r.load == r0;
        if ident_point || seen.contains(&(r.flow_speed, r.load)) || r.lc.rms_tip < 1e-3 {
            continue;
        }
        seen.push((r.flow_speed, r.load));
        refs.push(r);
    }

    // the reference file of the validation test
    let mut csv = format!(
        "# Full-model ({preset}) references of the reduced model, written by `{cmdline}` (git {rev}, {date}) from the full model's traces and the committed sweep CSVs; never from the reduced model.\n"
    );
    csv.push_str(
        "name,kind,flow_speed,load,t_end,frequency,rms_tip,rms_voltage,mean_power,rise_time,value,source\n",
    );
    for r in &refs {
        writeln!(
            csv,
            "{},{},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{}",
            r.name,
            r.kind,
            r.flow_speed,
            r.load,
            r.t_end,
            r.lc.frequency,
            r.lc.rms_tip,
            r.lc.rms_voltage,
            r.lc.mean_power,
            r.lc.rise_time,
            r.value,
            r.source
        )
        .expect("string");
    }
    let ref_dir = root().join("crates/physics/tests/validation/data");
    std::fs::create_dir_all(&ref_dir).map_err(|e| e.to_string())?;
    std::fs::write(ref_dir.join(format!("rom_{preset}_reference.csv")), &csv).map_err(|e| e.to_string())?;

    // the report
    let mut md = format!(
        "# The reduced-order harvester identified from `{preset}`\n\nGenerated by `{cmdline}` (git {rev}, {date}). Data: `crates/physics/data/rom_{preset}.json`; references: `crates/physics/tests/validation/data/rom_{preset}_reference.csv`; the model: `flutter_physics::rom`.\n\n"
    );
    if args.keep_data {
        let made = d.provenance.split(';').next().unwrap_or_default();
        writeln!(md, "This run kept the shipped data (`--keep-data`): they were identified by `{made}`, from the runs below.\n").expect("string");
    }
    md.push_str("## Identification\n\nFull-model runs at R = 1 MΩ (every internal step recorded; for `paper` each made in its own process by `cargo run --release -p flutter_physics --example rom_record -- paper <schedule> <load> target/rom/paper/<run>.csv [force fraction]`, then this command with `--no-full`):\n\n| run | flow speed schedule t:U | starting force |\n|---|---|---|\n");
    for (c, _) in &ident {
        writeln!(md, "| {} | {} | {} × the preset's |", c.name, c.schedule, c.force).expect("string");
    }
    if !missing.is_empty() {
        writeln!(md, "\nNot used (no full-model trace, `--no-full`): {}.", missing.join(", "))
            .expect("string");
    }
    md.push_str("\n| U [m/s] | m [J s²/V²] | ω̄/2π [Hz] | amplitudes identified [V] | tip/V_p at ω̄ [mm/V] | start amplitude [V] | σ(0) [1/s] | σ at the top [1/s] |\n|---|---|---|---|---|---|---|---|\n");
    for n in &d.nodes {
        writeln!(
            md,
            "| {} | {:.3e} | {:.3} | {:.2}–{:.2} | {:.4} | {} | {:.2} | {:.2} |",
            n.flow_speed,
            n.modal_mass,
            n.reference_frequency / std::f64::consts::TAU,
            n.amplitude_range[0],
            n.amplitude_range[1],
            1e3 * n.tip[0].hypot(n.tip[1]),
            n.start_amplitude.map_or("–".into(), |a| format!("{a:.3e}")),
            n.growth[0],
            n.growth[n.growth.len() - 1]
        )
        .expect("string");
    }
    md.push_str("\n## Validation (cases not identified from)\n\nLimit cycle over the whole periods of the last 0.3 s; rise time: from t = 0 until a one-period RMS of the tip first reaches 90 % of the last window's. Criteria (issue 16): f 1 %, RMS tip and V 3 %, mean power 5 %, rise time 15 %.\n\n| case | U [m/s] | R [Ω] | f full [Hz] | Δf | RMS tip full [mm] | Δtip | RMS V full [V] | ΔV | P full [µW] | ΔP | rise full [s] | Δrise |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    let mut rom_points = Vec::new();
    for r in refs.iter().filter(|r| r.kind == "lc") {
        let mut c = cfg.clone();
        c.circuit.load_resistance = r.load;
        let sched = Schedule(vec![(0.0, r.flow_speed), (r.t_end, r.flow_speed)]);
        let rom = rom_run(&d, &c, &sched, args.step)?;
        let Some(m) = limit_cycle(&rom.t, &rom.tip, &rom.voltage, &rom.power, 0.3) else {
            writeln!(
                md,
                "| {} | {} | {:e} | reduced model: no whole periods |||||||||||",
                r.name, r.flow_speed, r.load
            )
            .expect("string");
            continue;
        };
        let ok =
            |d: f64, tol: f64| if d.abs() <= tol { format!("{d:+.2} %") } else { format!("**{d:+.2} %**") };
        writeln!(
            md,
            "| {} | {} | {:.3e} | {:.4} | {} | {:.3} | {} | {:.3} | {} | {:.2} | {} | {} | {} |",
            r.name,
            r.flow_speed,
            r.load,
            r.lc.frequency,
            ok(pct(r.lc.frequency, m.frequency), 1.0),
            1e3 * r.lc.rms_tip,
            ok(pct(r.lc.rms_tip, m.rms_tip), 3.0),
            r.lc.rms_voltage,
            ok(pct(r.lc.rms_voltage, m.rms_voltage), 3.0),
            1e6 * r.lc.mean_power,
            ok(pct(r.lc.mean_power, m.mean_power), 5.0),
            if r.lc.rise_time.is_finite() { format!("{:.3}", r.lc.rise_time) } else { "–".into() },
            if r.lc.rise_time.is_finite() {
                ok(pct(r.lc.rise_time, m.rise_time), 15.0)
            } else {
                "–".into()
            },
        )
        .expect("string");
    }
    // onset with the same rule on the reduced model's runs at the sweep's speeds
    for r in sweep_rows(&fig9, "flow_speed", cfg.circuit.load_resistance).iter() {
        let sched = Schedule(vec![(0.0, r.flow_speed), (r.t_end, r.flow_speed)]);
        let rom = rom_run(&d, &cfg, &sched, args.step)?;
        if let Some(m) = limit_cycle(&rom.t, &rom.tip, &rom.voltage, &rom.power, 0.3) {
            rom_points.push((r.flow_speed, m.rms_tip));
        }
    }
    let onset_rom = onset(&rom_points);
    writeln!(
        md,
        "\nFlutter onset (rule of `cargo xtask paper`: RMS tip above 1 mm, amplitude² linear in U through the first two fluttering points), from rest at the sweep's speeds and durations: full model {}, reduced model {} (criterion ±0.3 m/s).\n",
        onset_full.map_or("–".into(), |o| format!("{o:.2} m/s")),
        onset_rom.map_or("–".into(), |o| format!("{o:.2} m/s"))
    )
    .expect("string");
    let ramp: Vec<&Reference> = refs.iter().filter(|r| r.kind == "ramp_window").collect();
    if let Some(case) = CASES.iter().find(|c| c.name == "valramp").filter(|_| !ramp.is_empty()) {
        let rom = rom_run(&d, &config_of(preset, case)?, &Schedule::parse(case.schedule)?, args.step)?;
        let v: Vec<(f64, f64)> = rom.t.iter().copied().zip(rom.voltage.iter().copied()).collect();
        md.push_str("Wind ramp 12 → 20 → 12 m/s over 5 s at 1 MΩ: RMS voltage per 0.3 s window (criterion 5 % after the first 0.5 s).\n\n| window [s] | full [V] | reduced [V] | Δ |\n|---|---|---|---|\n");
        for r in &ramp {
            let m =
                flutter_physics::signal::time_mean(v.iter().copied(), |x| x * x, (r.t_end - 0.3, r.t_end))
                    .sqrt();
            let dv = pct(r.lc.rms_voltage, m);
            writeln!(
                md,
                "| {:.1}–{:.1} | {:.4} | {:.4} | {} |",
                r.t_end - 0.3,
                r.t_end,
                r.lc.rms_voltage,
                m,
                if dv.abs() <= 5.0 { format!("{dv:+.2} %") } else { format!("**{dv:+.2} %**") }
            )
            .expect("string");
        }
        md.push('\n');
    }
    if let (Some(r), Some(case)) =
        (refs.iter().find(|r| r.kind == "storage"), CASES.iter().find(|c| c.name == "valrect"))
    {
        let rom = rom_run(&d, &config_of(preset, case)?, &Schedule::parse(case.schedule)?, args.step)?;
        let e = rom.stored.last().copied().unwrap_or(f64::NAN);
        writeln!(md, "Rectifier and 10 µF storage (the circuit FMU's start values) at 17 m/s: stored energy at {:.1} s, full model {:.4e} J, reduced {:.4e} J ({:+.2} %, criterion 3 %).\n", r.t_end, r.value, e, pct(r.value, e)).expect("string");
    }
    if !kept.is_empty() {
        writeln!(
            md,
            "The full model's traces of {} were not on the machine that ran this command: their rows of the references are the stored ones (the full model's, unchanged), so they have no figure here.\n",
            kept.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ")
        )
        .expect("string");
    }
    if !long_notes.is_empty() {
        md.push_str("Not run:\n\n");
        for n in &long_notes {
            writeln!(md, "- {n}").expect("string");
        }
        md.push('\n');
    }
    interpolation_check(&mut md, &d, &cfg, args.step)?;
    let (u_lo, u_hi) = (d.nodes[0].flow_speed, d.nodes[d.nodes.len() - 1].flow_speed);
    md.push_str(&format!("## What the reduced model leaves out\n\nOne mode: the first bending mode that the starting force leaves ringing at ~7 Hz (visible in the full model's first 0.5 s) is not in it, nor any memory of the wake beyond the amplitude (a growth and a decay through the same amplitude at the same speed share one σ). Between the identified speeds the tables are the polynomial in U through the two bracketing speeds and one more on each side where there is one (`rom::speed_weights`), taken along the speeds' limit cycles above the onset (each speed's tables at the same fraction of its limit-cycle amplitude, so that the limit cycle is the polynomial through theirs) and at a fixed amplitude below it (`flutter_physics::rom` docs). The starting force is not modelled: a run from rest starts at t = 0 with the amplitude identified for it (`start_amplitude`, interpolated in log between the speeds). Outside {u_lo}–{u_hi} m/s and above the identified amplitudes it extrapolates, and says so once.\n\n"));
    md.push_str("## Time histories\n\n");
    for (name, png) in &figures {
        writeln!(
            md,
            "![{name}](figures/{})\n",
            png.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned())
        )
        .expect("string");
    }
    let report = root().join(format!("docs/rom_{preset}_report.md"));
    std::fs::write(&report, md).map_err(|e| e.to_string())?;
    eprintln!("reduce: wrote {} and the data, references and figures", report.display());
    Ok(())
}

/// Identifies the reduced model from the traces `ident` (at the load `r0`) and writes
/// its data to `path`, with the provenance `made` (command, revision, date).
fn identify_and_write(
    ident: &[(&Case, Vec<Sample>)],
    cfg: &flutter_physics::HarvesterConfig,
    r0: f64,
    made: &str,
    path: &Path,
) -> Result<RomData, String> {
    let runs: Vec<Run<'_>> =
        ident.iter().map(|(c, s)| Run { name: c.name, samples: s, standard_start: c.force == 1.0 }).collect();
    let c_s = flutter_physics::piezo::patch::capacitance(cfg);
    let tables = identify(
        &runs,
        c_s,
        r0,
        cfg.circuit.internal_resistance,
        cfg.excitation.duration,
        Settings::default(),
    )?;
    let mut id_cfg = cfg.clone();
    id_cfg.circuit.load_resistance = r0;
    let mut d = data(tables, &id_cfg);
    d.provenance = format!(
        "{made}; identified from the full model's runs {}",
        ident
            .iter()
            .map(|(c, _)| format!(
                "{} [{} at {} Ohm, starting force x {}]",
                c.name,
                c.schedule,
                c.load.unwrap_or(0.0),
                c.force
            ))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let json = serde_json::to_string_pretty(&d).map_err(|e| e.to_string())?;
    std::fs::write(path, json + "\n").map_err(|e| e.to_string())?;
    Ok(d)
}
