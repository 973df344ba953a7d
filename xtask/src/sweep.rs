//! `cargo xtask sweep`: flow-speed, load and parameter sweeps of the FMU.
//!
//! This side parses the command line into a sweep specification (JSON), builds the
//! FMU and the Python environment, and runs `python -m flutter_sweep` (the package in
//! `python/flutter_sweep`), which runs every point through fmpy — on a Dask
//! LocalCluster, on a running cluster (`--scheduler`) or serially (`--serial`) — and
//! writes the CSVs, the traces and `results.json`. Its JSON-lines events drive the
//! progress bar here (simulated seconds done out of those planned, points done out of
//! all); the plots (plotters, like `cargo xtask run`) are drawn from
//! `results.json`.

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use clap::Args;
use flutter_harvester::variables::{self, Access, BaseType, Causality, Parameters};
use flutter_physics::beam::model::BeamModel;
use flutter_physics::piezo::patch::Patch;
use serde_json::{Value, json};

use crate::progress::SimProgress;
use crate::{root, target_dir};

/// How each point is simulated and when it counts as settled (see
/// `python/flutter_sweep/settle.py` for the criterion).
#[derive(Args, Clone, Debug)]
pub struct Settling {
    /// FMI communication step \[s\] (the sampling interval of the traces).
    #[arg(long, default_value_t = Settling::DEFAULT.step)]
    pub step: f64,
    /// Settling window W \[s\]: RMS values of successive windows are compared.
    #[arg(long, default_value_t = Settling::DEFAULT.window)]
    pub window: f64,
    /// Relative change of the RMS tip displacement and RMS voltage between two
    /// successive windows below which a point has settled.
    #[arg(long, default_value_t = Settling::DEFAULT.tolerance)]
    pub tolerance: f64,
    /// Windows starting earlier than this after a point's start are not compared \[s\].
    #[arg(long, default_value_t = Settling::DEFAULT.min_time)]
    pub min_time: f64,
    /// Simulated time after which a point stops, settled or not \[s\].
    #[arg(long, default_value_t = Settling::DEFAULT.max_time)]
    pub max_time: f64,
    /// RMS tip displacement below which the beam counts as at rest \[m\].
    #[arg(long, default_value_t = Settling::DEFAULT.floor_displacement)]
    pub floor_displacement: f64,
    /// RMS voltage below which the patch counts as silent \[V\].
    #[arg(long, default_value_t = Settling::DEFAULT.floor_voltage)]
    pub floor_voltage: f64,
}

impl Settling {
    /// The command-line defaults.
    pub const DEFAULT: Settling = Settling {
        step: 1e-3,
        window: 0.3,
        tolerance: 0.02,
        min_time: 0.2,
        max_time: 3.0,
        floor_displacement: 1e-4,
        floor_voltage: 1e-2,
    };

    pub fn to_json(&self) -> Value {
        json!({
            "step": self.step, "window": self.window, "tolerance": self.tolerance,
            "min_time": self.min_time, "max_time": self.max_time,
            "floor_displacement": self.floor_displacement, "floor_voltage": self.floor_voltage,
        })
    }
}

/// Where the points run.
#[derive(Args, Clone, Debug)]
pub struct Execution {
    /// Run every point in one Python process, without Dask (for comparison).
    #[arg(long, conflicts_with = "scheduler")]
    pub serial: bool,
    /// Address of a running Dask scheduler (tcp://host:port); its workers need Python
    /// with fmpy and `dask[distributed]`. Default: a LocalCluster on this machine.
    #[arg(long)]
    pub scheduler: Option<String>,
    /// Worker processes of the LocalCluster.
    #[arg(long, default_value_t = 2)]
    pub workers: usize,
    /// Rayon threads per FMU instance on the LocalCluster (default: cores / workers).
    #[arg(long)]
    pub threads_per_point: Option<usize>,
}

#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Preset the points start from (paper, free_vibration, coarse, fast, medium).
    #[arg(long, default_value = "paper")]
    pub preset: String,
    /// An axis: NAME=START:STOP:COUNT (linear), NAME=START:STOP:COUNT:log, or
    /// NAME=V1,V2,… ; NAME is an FMU input or parameter. Repeat for a grid (the first
    /// axis is the plots' abscissa). Default: flow_speed=8:16:5.
    #[arg(long = "axis", value_name = "NAME=VALUES")]
    pub axes: Vec<String>,
    /// Comma-separated series: up and down (chains along the first axis, each point
    /// from the previous one's state; the first axis must be an input) and rest
    /// (every point from rest). Default: up,down,rest for a flow_speed axis, else rest.
    #[arg(long)]
    pub series: Option<String>,
    /// Where the down chain starts: from the end of the up chain (up) or from rest.
    #[arg(long, default_value = "up", value_parser = ["up", "rest"])]
    pub down_from: String,
    /// A fixed value for every point: NAME=VALUE (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    #[command(flatten)]
    pub settling: Settling,
    #[command(flatten)]
    pub execution: Execution,
    /// Output directory (default: target/sweep).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// One sweep of a specification.
#[derive(Clone, Debug)]
pub struct Sweep {
    pub name: String,
    pub preset: String,
    pub set: Vec<(String, Value)>,
    pub axes: Vec<(String, Vec<Value>)>,
    pub series: Vec<String>,
    pub down_from: String,
    pub settings: Value,
}

impl Sweep {
    /// A sweep over `axes` with `set` on top of `preset`. The inputs the preset defines
    /// (`fluid.flow_speed`, `circuit.load_resistance`: the FMU's input start values do
    /// not follow the preset) are set explicitly unless an axis or `set` gives them.
    pub fn new(
        name: &str,
        preset: &str,
        mut set: Vec<(String, Value)>,
        axes: Vec<(String, Vec<Value>)>,
        series: Vec<String>,
        settings: Value,
    ) -> Result<Self, String> {
        let base = flutter_physics::presets::preset(preset).ok_or_else(|| {
            format!("unknown preset {preset}; known: {}", flutter_physics::presets::names())
        })?;
        for (input, value) in
            [("flow_speed", base.fluid.flow_speed), ("load_resistance", base.circuit.load_resistance)]
        {
            if !set.iter().any(|(n, _)| n == input) && !axes.iter().any(|(n, _)| n == input) {
                set.push((input.to_owned(), json!(value)));
            }
        }
        if series.iter().any(|s| s != "rest") {
            let first = axes.first().map(|(n, _)| n.as_str());
            let is_input =
                first.and_then(variables::by_name).is_some_and(|v| v.causality() == Causality::Input);
            if !is_input {
                return Err(format!(
                    "series up/down continue each point from the previous one's state, so the first axis must be an \
                     FMU input (flow_speed, load_resistance, terminal_voltage), not {}",
                    first.unwrap_or("(none)")
                ));
            }
        }
        Ok(Self {
            name: name.into(),
            preset: preset.into(),
            set,
            axes,
            series,
            down_from: "up".into(),
            settings,
        })
    }

    fn to_json(&self) -> Value {
        json!({
            "name": self.name,
            "preset": self.preset,
            "set": self.set.iter().cloned().collect::<serde_json::Map<String, Value>>(),
            "axes": self.axes.iter().map(|(n, v)| json!({"name": n, "values": v})).collect::<Vec<_>>(),
            "series": self.series,
            "down_from": self.down_from,
            "settings": self.settings,
        })
    }

    /// "{what}: {preset} — U = …, R = …" with the flow speed and load this sweep fixes.
    pub fn title(&self, what: &str) -> String {
        let fixed = |name: &str| self.set.iter().find(|(n, _)| n == name).and_then(|(_, v)| v.as_f64());
        crate::plots::title(what, &self.preset, fixed("flow_speed"), fixed("load_resistance"))
    }

    /// C^S \[F\] of the patch with this sweep's preset and fixed values (Eq. 9/12, the
    /// model's own `Patch`), or `None` without a patch (or with an invalid beam: the
    /// FMU reports that).
    pub fn capacitance(&self) -> Option<f64> {
        let mut p = Parameters::from_preset(&self.preset)?;
        for (name, value) in &self.set {
            apply(&mut p, name, value);
        }
        let beam = BeamModel::new(&p.config.beam, &p.config.patch).ok()?;
        Patch::from_config(&p.config, &beam).map(|patch| patch.capacitance)
    }
}

/// Sets a parameter of `p` from a JSON value (inputs and unparsable values are ignored:
/// the FMU reports those).
fn apply(p: &mut Parameters, name: &str, value: &Value) {
    let Some(v) = variables::by_name(name) else { return };
    let number = value.as_f64().or_else(|| value.as_str().and_then(|s| s.parse().ok()));
    match v.access {
        Access::Real(_, set) => {
            if let Some(x) = number {
                set(p, x);
            }
        }
        Access::Integer(_, set) => {
            if let Some(x) = number {
                set(p, x as i32);
            }
        }
        Access::Enum(ty, _, set) => {
            let by_name = value.as_str().and_then(|s| ty.items.iter().position(|(n, _)| *n == s));
            if let Some(i) = by_name.map(|i| i as i32 + 1).or(number.map(|x| x as i32)) {
                set(p, i);
            }
        }
        Access::Boolean(_, set) => {
            if let Some(b) = value.as_bool().or_else(|| value.as_str().and_then(|s| s.parse().ok())) {
                set(p, b);
            }
        }
        Access::Preset | Access::Input(..) | Access::Output(..) | Access::Calculated(..) => {}
    }
}

/// The parameter values in which preset `preset` differs from the paper preset
/// (e.g. the coarse mesh), to put the same discretisation under another preset.
pub fn differences_from_paper(preset: &str) -> Vec<(String, Value)> {
    let (Some(a), Some(b)) = (Parameters::from_preset(preset), Parameters::from_preset("paper")) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for v in variables::VARIABLES {
        let (x, y) = match v.access {
            Access::Real(get, _) => (json!(get(&a)), json!(get(&b))),
            Access::Integer(get, _) | Access::Enum(_, get, _) => (json!(get(&a)), json!(get(&b))),
            Access::Boolean(get, _) => (json!(get(&a)), json!(get(&b))),
            _ => continue,
        };
        if x != y {
            out.push((v.name.to_owned(), x));
        }
    }
    out
}

fn variable(name: &str) -> Result<&'static variables::Variable, String> {
    let v = variables::by_name(name).ok_or_else(|| format!("the FMU has no variable called {name}"))?;
    match v.causality() {
        Causality::Output => Err(format!("{name} is an output, not an input or parameter")),
        Causality::CalculatedParameter => Err(format!("{name} is a calculated parameter: it cannot be set")),
        _ if matches!(v.access, Access::Preset) => Err("use --preset to choose the preset".into()),
        _ => Ok(v),
    }
}

/// One value for variable `v` from text.
fn parse_value(v: &variables::Variable, text: &str) -> Result<Value, String> {
    let text = text.trim();
    let bad = |what: &str| format!("{}: {text:?} is not {what}", v.name);
    Ok(match v.base_type() {
        BaseType::Real => json!(text.parse::<f64>().map_err(|_| bad("a number"))?),
        BaseType::Integer => match text.parse::<i64>() {
            Ok(i) => json!(i),
            Err(_) if matches!(v.access, Access::Enum(..)) => json!(text),
            Err(_) => return Err(bad("an integer")),
        },
        BaseType::Boolean => json!(text.parse::<bool>().map_err(|_| bad("true or false"))?),
        BaseType::String => json!(text),
    })
}

/// `NAME=START:STOP:COUNT[:log]` or `NAME=V1,V2,…`.
pub fn parse_axis(spec: &str) -> Result<(String, Vec<Value>), String> {
    let (name, values) =
        spec.split_once('=').ok_or_else(|| format!("axis {spec:?}: expected NAME=VALUES"))?;
    let v = variable(name.trim())?;
    let parts: Vec<&str> = values.split(':').collect();
    let values = if parts.len() == 3 || parts.len() == 4 {
        let num =
            |s: &str| s.trim().parse::<f64>().map_err(|_| format!("axis {spec:?}: {s:?} is not a number"));
        let (a, b) = (num(parts[0])?, num(parts[1])?);
        let n: usize = parts[2].trim().parse().map_err(|_| format!("axis {spec:?}: count {:?}", parts[2]))?;
        let log = match parts.get(3).map(|s| s.trim()) {
            None | Some("lin") => false,
            Some("log") => true,
            Some(other) => return Err(format!("axis {spec:?}: spacing {other:?} (lin or log)")),
        };
        if n == 0 || (log && !(a > 0.0 && b > 0.0)) {
            return Err(format!("axis {spec:?}: need count >= 1 (and start, stop > 0 for log)"));
        }
        if v.base_type() != BaseType::Real {
            return Err(format!("axis {spec:?}: ranges are for Real variables; list the values instead"));
        }
        (0..n)
            .map(|i| {
                let s = if n == 1 { 0.0 } else { i as f64 / (n - 1) as f64 };
                let x = if log { (a.ln() + s * (b.ln() - a.ln())).exp() } else { a + s * (b - a) };
                // round away the last-digit noise of the interpolation
                json!(format!("{x:.12e}").parse::<f64>().expect("formatted number"))
            })
            .collect()
    } else {
        values.split(',').map(|t| parse_value(v, t)).collect::<Result<Vec<_>, _>>()?
    };
    Ok((v.name.to_owned(), values))
}

/// `NAME=VALUE`.
pub fn parse_set(spec: &str) -> Result<(String, Value), String> {
    let (name, value) = spec.split_once('=').ok_or_else(|| format!("--set {spec:?}: expected NAME=VALUE"))?;
    let v = variable(name.trim())?;
    Ok((v.name.to_owned(), parse_value(v, value)?))
}

/// One point of `results.json`.
#[derive(Clone, Debug)]
pub struct Point {
    pub index: usize,
    pub sweep: String,
    pub series: String,
    pub values: BTreeMap<String, Value>,
    pub status: String,
    pub settled: bool,
    pub reason: String,
    pub message: String,
    pub t_end: f64,
    pub frequency: f64,
    pub rms_tip_displacement: f64,
    pub rms_voltage: f64,
    pub mean_power: f64,
    pub change_displacement: f64,
    pub change_voltage: f64,
    pub wall_time: f64,
    pub trace: String,
}

impl Point {
    fn from_json(v: &Value) -> Result<Self, String> {
        let f = |k: &str| v.get(k).and_then(Value::as_f64).unwrap_or(f64::NAN);
        let s = |k: &str| v.get(k).and_then(Value::as_str).unwrap_or_default().to_owned();
        Ok(Self {
            index: v.get("index").and_then(Value::as_u64).ok_or("results.json: point without index")?
                as usize,
            sweep: s("sweep"),
            series: s("series"),
            values: v
                .get("values")
                .and_then(Value::as_object)
                .map(|m| m.iter().map(|(k, x)| (k.clone(), x.clone())).collect())
                .unwrap_or_default(),
            status: s("status"),
            settled: v.get("settled").and_then(Value::as_bool).unwrap_or(false),
            reason: s("reason"),
            message: s("message"),
            t_end: f("t_end"),
            frequency: f("frequency"),
            rms_tip_displacement: f("rms_tip_displacement"),
            rms_voltage: f("rms_voltage"),
            mean_power: f("mean_power"),
            change_displacement: f("change_displacement"),
            change_voltage: f("change_voltage"),
            wall_time: f("wall_time"),
            trace: s("trace"),
        })
    }

    /// The value of axis `name` as a number (NaN for text).
    pub fn x(&self, name: &str) -> f64 {
        self.values.get(name).and_then(Value::as_f64).unwrap_or(f64::NAN)
    }

    /// The values of the axes other than `first`, as a label ("" for none).
    pub fn others(&self, first: &str) -> String {
        let parts: Vec<String> =
            self.values.iter().filter(|(k, _)| *k != first).map(|(k, v)| format!("{k} = {v}")).collect();
        parts.join(", ")
    }
}

/// What a run of `python -m flutter_sweep` produced.
pub struct Outcome {
    pub points: Vec<Point>,
    pub wall_time: f64,
    pub mode: String,
    pub out: PathBuf,
}

/// The specification `python -m flutter_sweep` reads (`spec.json`).
pub fn spec(sweeps: &[Sweep]) -> Value {
    json!({ "sweeps": sweeps.iter().map(Sweep::to_json).collect::<Vec<_>>() })
}

/// The results already in `out`, without running anything, provided that `out`'s
/// `spec.json` is exactly the specification of `sweeps` (same presets, fixed values,
/// axes, series and settling): otherwise the figures and report drawn from them
/// would describe another command.
pub fn reuse(sweeps: &[Sweep], out: &Path) -> Result<Outcome, String> {
    let path = out.join("spec.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let found: Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    if found != spec(sweeps) {
        return Err(format!(
            "{} is the specification of another command (other preset, axes, series or settling): \
             give the options of the run that wrote it, or run it again",
            path.display()
        ));
    }
    read_results(out)
}

/// Builds the FMU and the venv, runs the sweeps, returns the results.
pub fn execute(sweeps: &[Sweep], execution: &Execution, out: &Path) -> Result<Outcome, String> {
    let fmu = crate::fmu::build_for(crate::fmu::Platforms::Linux64)?;
    let python = crate::python_venv()?;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let spec = spec(sweeps);
    let spec_path = out.join("spec.json");
    std::fs::write(&spec_path, serde_json::to_string_pretty(&spec).map_err(|e| e.to_string())?)
        .map_err(|e| format!("{}: {e}", spec_path.display()))?;
    let mut cmd = Command::new(&python);
    cmd.args(["-m", "flutter_sweep"])
        .arg(&spec_path)
        .arg("--fmu")
        .arg(&fmu)
        .arg("--out")
        .arg(out)
        .arg("--events")
        .arg("--workers")
        .arg(execution.workers.to_string())
        .env("PYTHONPATH", root().join("python"))
        .env("PATH", crate::venv_path(&python))
        .current_dir(root())
        .stdout(Stdio::piped());
    if execution.serial {
        cmd.arg("--serial");
    }
    if let Some(s) = &execution.scheduler {
        cmd.arg("--scheduler").arg(s);
    }
    if let Some(n) = execution.threads_per_point {
        cmd.arg("--threads-per-point").arg(n.to_string());
    }
    let where_ = if execution.serial {
        "serially, one process".to_owned()
    } else if let Some(s) = &execution.scheduler {
        format!("on the Dask cluster at {s}")
    } else {
        format!("on a Dask LocalCluster of {} workers", execution.workers)
    };
    eprintln!("\n==> sweeping {where_} (python -m flutter_sweep, spec {})", spec_path.display());
    let mut child = cmd.spawn().map_err(|e| format!("python -m flutter_sweep: cannot start: {e}"))?;
    let stdout = child.stdout.take().expect("piped");
    follow_events(BufReader::new(stdout))?;
    let status = child.wait().map_err(|e| e.to_string())?;
    if !status.success() {
        return Err(format!("python -m flutter_sweep failed ({status})"));
    }
    read_results(out)
}

/// The progress of a sweep: simulated seconds of the finished points and of the
/// running ones, out of those planned.
#[derive(Default)]
struct Tally {
    points: u64,
    finished: u64,
    /// Upper bound: every unfinished point counts with its max time, every finished one
    /// with what it simulated.
    planned: f64,
    finished_seconds: f64,
    /// Running points: index, simulated seconds so far.
    running: BTreeMap<u64, f64>,
}

impl Tally {
    fn done(&self) -> f64 {
        self.finished_seconds + self.running.values().sum::<f64>()
    }

    fn message(&self) -> String {
        format!(", {}/{} points", self.finished, self.points)
    }
}

/// The progress bar, from the JSON-lines events of `python -m flutter_sweep --events`
/// (see `python/flutter_sweep/execute.py`): simulated seconds done out of those
/// planned (an upper bound that shrinks as points settle before their max time),
/// points finished out of all.
fn follow_events(lines: impl BufRead) -> Result<(), String> {
    let bar = SimProgress::new(0.0, false)?;
    let mut tally = Tally::default();
    for line in lines.lines() {
        let line = line.map_err(|e| e.to_string())?;
        let Ok(event) = serde_json::from_str::<Value>(&line) else {
            bar.println(line);
            continue;
        };
        let num = |k: &str| event.get(k).and_then(Value::as_f64).unwrap_or(f64::NAN);
        let index = event.get("index").and_then(Value::as_u64).unwrap_or(0);
        match event.get("event").and_then(Value::as_str) {
            Some("start") => {
                tally = Tally {
                    points: event.get("points").and_then(Value::as_u64).unwrap_or(0),
                    planned: num("planned"),
                    ..Tally::default()
                };
                bar.set_planned(tally.planned);
            }
            Some("progress") => {
                tally.running.insert(index, num("t"));
            }
            Some("done") => {
                tally.running.remove(&index);
                tally.finished += 1;
                tally.finished_seconds += num("simulated");
                tally.planned -= num("t_max") - num("simulated");
                bar.set_planned(tally.planned);
                let values = event.get("values").map(Value::to_string).unwrap_or_default();
                let s = |k: &str| event.get(k).and_then(Value::as_str).unwrap_or_default().to_owned();
                let settled = if event.get("settled").and_then(Value::as_bool) == Some(true) {
                    format!("settled ({})", s("reason"))
                } else {
                    format!("not settled ({})", s("reason"))
                };
                bar.println(format!(
                    "  point {index:>3} {} {:<4} {values}: {}, {settled}, t = {:.3} s, {:.1} s wall",
                    s("sweep"),
                    s("series"),
                    s("status"),
                    num("t_end"),
                    num("wall_time")
                ));
            }
            _ => {}
        }
        bar.set_message(tally.message());
        bar.set_done(tally.done());
    }
    bar.finish();
    Ok(())
}

fn read_results(out: &Path) -> Result<Outcome, String> {
    let path = out.join("results.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let v: Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let points = v
        .get("points")
        .and_then(Value::as_array)
        .ok_or("results.json: no points")?
        .iter()
        .map(Point::from_json)
        .collect::<Result<Vec<_>, _>>()?;
    let meta = v.get("meta").cloned().unwrap_or_default();
    Ok(Outcome {
        points,
        wall_time: meta.get("wall_time").and_then(Value::as_f64).unwrap_or(f64::NAN),
        mode: meta.get("mode").and_then(Value::as_str).unwrap_or("?").to_owned(),
        out: out.to_path_buf(),
    })
}

pub fn run(args: &SweepArgs) -> Result<(), String> {
    let axes = if args.axes.is_empty() {
        vec![parse_axis("flow_speed=8:16:5")?]
    } else {
        args.axes.iter().map(|a| parse_axis(a)).collect::<Result<Vec<_>, _>>()?
    };
    let first = axes[0].0.clone();
    let series: Vec<String> = match &args.series {
        Some(s) => s.split(',').map(|x| x.trim().to_owned()).collect(),
        None if first == "flow_speed" => vec!["up".into(), "down".into(), "rest".into()],
        None => vec!["rest".into()],
    };
    let set = args.set.iter().map(|s| parse_set(s)).collect::<Result<Vec<_>, _>>()?;
    let mut sweep = Sweep::new("sweep", &args.preset, set, axes, series, args.settling.to_json())?;
    sweep.down_from = args.down_from.clone();
    let out = args.out.clone().unwrap_or_else(|| target_dir().join("sweep"));
    let outcome = execute(std::slice::from_ref(&sweep), &args.execution, &out)?;
    let title = sweep.title(&format!("sweep of {first}"));
    let figures = plot_sweep(&sweep, &outcome.points, &out, &title)?;
    println!("{}", table(&outcome.points, &first));
    println!(
        "{} points in {:.1} s ({}); wrote {} (and results.json, traces/), {}",
        outcome.points.len(),
        outcome.wall_time,
        outcome.mode,
        out.join("sweep.csv").display(),
        figures.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
    );
    let errors = outcome.points.iter().filter(|p| p.status == "error").count();
    if errors > 0 {
        return Err(format!(
            "{errors} point(s) failed with an error (status error in sweep.csv, with the message)"
        ));
    }
    Ok(())
}

/// The figures of one sweep: Fig. 9 style for a flow-speed axis, power against load
/// for a load-resistance axis, the four quantities against the axis otherwise.
pub fn plot_sweep(sweep: &Sweep, points: &[Point], out: &Path, title: &str) -> Result<Vec<PathBuf>, String> {
    let mine: Vec<Point> = points.iter().filter(|p| p.sweep == sweep.name).cloned().collect();
    let Some((first, _)) = sweep.axes.first() else { return Ok(Vec::new()) };
    let path = match first.as_str() {
        "flow_speed" => {
            let path = out.join(format!("{}_fig9.png", sweep.name));
            crate::plots::fig9(&path, &mine, title)?;
            path
        }
        "load_resistance" => {
            let path = out.join(format!("{}_power_vs_load.png", sweep.name));
            crate::plots::power_vs_load(&path, &mine, sweep.capacitance(), title)?;
            path
        }
        axis => {
            let path = out.join(format!("{}.png", sweep.name));
            crate::plots::against_axis(&path, &mine, axis, title)?;
            path
        }
    };
    Ok(vec![path])
}

/// A text table of the points (one line each).
pub fn table(points: &[Point], first: &str) -> String {
    let mut s = format!(
        "{:>5} {:<6} {:>14} {:<8} {:<13} {:>9} {:>12} {:>11} {:>11} {:>7}\n",
        "index", "series", first, "status", "settled", "f [Hz]", "RMS tip [m]", "RMS V [V]", "P [W]", "t [s]"
    );
    for p in points {
        let others = p.others(first);
        s.push_str(&format!(
            "{:>5} {:<6} {:>14} {:<8} {:<13} {:>9.4} {:>12.4e} {:>11.4e} {:>11.4e} {:>7.3}{}\n",
            p.index,
            p.series,
            fmt_value(p.values.get(first)),
            p.status,
            if p.settled { p.reason.clone() } else { format!("no ({})", p.reason) },
            p.frequency,
            p.rms_tip_displacement,
            p.rms_voltage,
            p.mean_power,
            p.t_end,
            if others.is_empty() { String::new() } else { format!("  [{others}]") }
        ));
    }
    s
}

pub fn fmt_value(v: Option<&Value>) -> String {
    match v {
        Some(Value::Number(n)) => n.as_f64().map(|x| format!("{x}")).unwrap_or_else(|| n.to_string()),
        Some(Value::String(s)) => s.clone(),
        Some(other) => other.to_string(),
        None => "-".into(),
    }
}
