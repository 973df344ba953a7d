//! `cargo xtask run`: builds the FMU, unpacks it, and simulates it through its FMI
//! interface (the shared library loaded from the unpacked FMU), with a progress bar;
//! writes a CSV and a PNG plot and prints a summary.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use flutter_harvester::variables::{self, Causality};
use fmi2_host::import::Fmu;
use fmi2_slave::types::FMI2_DISCARD;

use crate::plots::{self, Trace, number, si};
use crate::progress::SimProgress;
use crate::sweep::Settling;
use crate::{Scenario, target_dir};

/// The preset of `cargo xtask run` without options.
pub const DEFAULT_PRESET: &str = "fast";

/// The flow speed of `cargo xtask run` without `--flow-speed` \[m/s\] (except for a
/// preset in still air): the speed of [`ACCURACY`], where `fast` has a clean limit
/// cycle (its own `fluid.flow_speed` is the paper's 15 m/s, near the onset, where it
/// overestimates the amplitude).
pub const DEFAULT_FLOW_SPEED: f64 = 17.0;

/// A preset's limit cycle against `paper`'s at [`DEFAULT_FLOW_SPEED`]: relative
/// differences \[%\] of the frequency, the RMS tip displacement and the RMS voltage.
pub struct Accuracy {
    pub preset: &'static str,
    pub frequency: f64,
    pub rms_tip: f64,
    pub rms_voltage: f64,
}

/// The presets' accuracy against `paper` at 17 m/s, as measured in docs/performance.md ("The fast
/// preset"; "Mesh and step at 17 m/s": `paper` 26.151 Hz, 28.05 mm, 14.718 V).
pub const ACCURACY: &[Accuracy] = &[
    Accuracy { preset: "fast", frequency: 3.9, rms_tip: -1.8, rms_voltage: 3.6 },
    Accuracy { preset: "medium", frequency: 0.5, rms_tip: -0.5, rms_voltage: 1.9 },
    Accuracy { preset: "coarse", frequency: 3.4, rms_tip: 7.6, rms_voltage: 19.1 },
];

#[derive(Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    pub scenario: Scenario,
    /// Output directory for run.csv and run.png (default: target/run).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// One output sample: time, the inputs, then every output in table order.
pub struct Rows {
    pub names: Vec<&'static str>,
    pub data: Vec<Vec<f64>>,
}

impl Rows {
    fn column(&self, name: &str) -> Vec<f64> {
        let i = self.names.iter().position(|n| *n == name).expect("known column");
        self.data.iter().map(|r| r[i]).collect()
    }
}

fn guid_of(xml: &str) -> Option<&str> {
    let start = xml.find("guid=\"")? + 6;
    let end = xml[start..].find('"')? + start;
    Some(&xml[start..end])
}

/// Simulates the FMU whose shared library is `so` (inside an unpacked FMU, next to
/// whose root the modelDescription.xml is read for the GUID), with its
/// `statistics.window` set to `statistics_window` when given.
pub fn simulate(
    so: &Path,
    s: &Scenario,
    statistics_window: Option<f64>,
    progress: bool,
) -> Result<Rows, String> {
    let fmu_root = so.parent().and_then(Path::parent).and_then(Path::parent).ok_or("bad FMU layout")?;
    let xml = std::fs::read_to_string(fmu_root.join("modelDescription.xml")).map_err(|e| e.to_string())?;
    let guid = guid_of(&xml).ok_or("no guid in modelDescription.xml")?.to_owned();
    let base = flutter_physics::presets::preset(&s.preset).ok_or_else(|| {
        format!("unknown preset {}; known: {}", s.preset, flutter_physics::presets::names())
    })?;
    let flow_speed = s.flow_speed.unwrap_or(base.fluid.flow_speed);
    let load = s.load_resistance.unwrap_or(base.circuit.load_resistance);
    if !(s.duration > 0.0 && s.step > 0.0) {
        return Err("--duration and --step must be > 0".into());
    }

    let fmu = Fmu::load(so)?;
    let mut slave = fmu.instantiate("xtask-run", &guid, false)?;
    let vr = variables::vr;
    slave.setup_experiment(0.0, Some(s.duration))?;
    slave.set_string(vr("preset"), &s.preset)?;
    slave.set_real(&[vr("flow_speed"), vr("load_resistance")], &[flow_speed, load])?;
    if let Some(window) = statistics_window {
        slave.set_real(&[vr("statistics.window")], &[window])?;
    }
    slave.enter_initialization_mode()?;
    slave.exit_initialization_mode()?;

    let outputs: Vec<&variables::Variable> =
        variables::VARIABLES.iter().filter(|v| v.causality() == Causality::Output).collect();
    let out_vrs: Vec<u32> = outputs.iter().map(|v| v.vr).collect();
    let mut names = vec!["time", "flow_speed", "load_resistance"];
    names.extend(outputs.iter().map(|v| v.name));
    let mut rows = Rows { names, data: Vec::new() };
    let mut values = vec![0.0; out_vrs.len()];
    let mut sample = |slave: &mut fmi2_host::import::Slave<'_>, t: f64| -> Result<(), String> {
        slave.get_real(&out_vrs, &mut values)?;
        let mut row = vec![t, flow_speed, load];
        row.extend_from_slice(&values);
        rows.data.push(row);
        Ok(())
    };
    sample(&mut slave, 0.0)?;

    let n = (s.duration / s.step).round().max(1.0) as u64;
    let bar = SimProgress::new(s.duration, !progress)?;
    let mut t = 0.0;
    for k in 0..n {
        let t_next = if k + 1 == n { s.duration } else { (k + 1) as f64 * s.step };
        let status = slave.do_step(t, t_next - t)?;
        if status == FMI2_DISCARD {
            bar.abandon();
            let log: Vec<String> = slave.take_log().into_iter().map(|l| l.2).collect();
            eprintln!("the FMU discarded the step at t = {t} s: {}", log.join("; "));
            break;
        }
        t = t_next;
        sample(&mut slave, t)?;
        bar.set_done(t);
    }
    bar.finish();
    slave.terminate()?;
    Ok(rows)
}

pub fn write_csv(path: &Path, rows: &Rows) -> Result<(), String> {
    let mut f =
        std::io::BufWriter::new(std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?);
    let io = |e: std::io::Error| e.to_string();
    writeln!(f, "{}", rows.names.join(",")).map_err(io)?;
    for r in &rows.data {
        let line: Vec<String> = r.iter().map(|x| format!("{x:e}")).collect();
        writeln!(f, "{}", line.join(",")).map_err(io)?;
    }
    f.flush().map_err(io)
}

/// Registers DejaVu Sans as plotters' "sans-serif" (once per process); false when no
/// such font is installed (the plots are then drawn without text).
pub fn fonts() -> bool {
    static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *REGISTERED.get_or_init(|| {
        let font = ["/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf"]
            .iter()
            .find_map(|p| std::fs::read(p).ok());
        font.is_some_and(|bytes| {
            plotters::style::register_font(
                "sans-serif",
                plotters::style::FontStyle::Normal,
                Box::leak(bytes.into_boxed_slice()),
            )
            .is_ok()
        })
    })
}

fn plot(path: &Path, rows: &Rows, title: &str) -> Result<(), String> {
    let panel =
        |name, quantity, unit, color| Trace { caption: "", quantity, unit, values: rows.column(name), color };
    let panels = [
        panel("tip_displacement", "tip displacement", "m", plots::TRACE_COLORS[0]),
        panel("voltage", "voltage", "V", plots::TRACE_COLORS[1]),
        panel("power", "power", "W", plots::TRACE_COLORS[2]),
    ];
    plots::traces(path, (1200, 900), title, &rows.column("time"), &panels)
}

/// The fraction of `--duration` the summary covers, set as the FMU's
/// `statistics.window`: the summary is the FMU's own statistics at the end, and the
/// limit-cycle check compares them with those one window earlier (the third quarter,
/// after the start-up).
pub const SUMMARY_FRACTION: f64 = 0.25;

/// The value of column `name` at the last sample.
fn last(rows: &Rows, name: &str) -> f64 {
    rows.column(name).last().copied().unwrap_or(f64::NAN)
}

/// The value of column `name` at the sample nearest to time `t`.
fn at(rows: &Rows, name: &str, t: f64) -> f64 {
    let time = rows.column("time");
    let values = rows.column(name);
    let i = (0..time.len()).min_by(|&i, &j| (time[i] - t).abs().total_cmp(&(time[j] - t).abs()));
    i.map_or(f64::NAN, |i| values[i])
}

/// Whether the motion is a limit cycle: the FMU's RMS tip displacement over the last
/// window against that over the window before, judged with the sweeps' settling
/// tolerance and floor.
fn limit_cycle(rows: &Rows, window: f64) -> String {
    let s = Settling::DEFAULT;
    let t_end = last(rows, "time");
    if t_end < 2.0 * window - 1e-9 {
        return "unknown: the run ended before two windows".into();
    }
    let (old, new) = (at(rows, "rms_tip_displacement", t_end - window), last(rows, "rms_tip_displacement"));
    let change = (new - old) / old.max(new);
    let how = format!("RMS tip displacement {:+.1} % from one window to the next", 100.0 * change);
    if new.max(old) <= s.floor_displacement {
        format!("none: at rest ({} RMS tip displacement)", si(new, "m", 3))
    } else if change.abs() <= s.tolerance {
        format!("steady ({how})")
    } else if change > 0.0 {
        format!("not reached, still growing ({how}): run longer (--duration)")
    } else {
        format!("not reached, decaying ({how})")
    }
}

/// What the run's preset is worth against `paper` (from [`ACCURACY`]).
fn accuracy(preset: &str, flow_speed: f64) -> Option<String> {
    if preset == "paper" {
        return Some("paper is the reference of the other presets".into());
    }
    let a = ACCURACY.iter().find(|a| a.preset == preset)?;
    let elsewhere = if (flow_speed - DEFAULT_FLOW_SPEED).abs() > 1e-9 {
        format!("; this run is at {} m/s", number(flow_speed, 4))
    } else {
        String::new()
    };
    Some(format!(
        "{preset}'s limit cycle at {} m/s: frequency {:+.1} %, RMS tip {:+.1} %, RMS voltage {:+.1} %{elsewhere}\n{:24}\
         paper itself: cargo xtask run --preset paper (about 9 min of wall time per simulated second)",
        number(DEFAULT_FLOW_SPEED, 4),
        a.frequency,
        a.rms_tip,
        a.rms_voltage,
        "",
    ))
}

/// The FMU's statistics at the end (over the whole periods of the tip displacement in
/// the last `window` seconds), whether they are a limit cycle, and the preset's
/// accuracy against `paper`.
fn summary(rows: &Rows, window: f64, preset: &str, flow_speed: f64) -> String {
    let end = |name: &str| last(rows, name);
    let frequency = end("frequency");
    let frequency = if frequency > 0.0 {
        format!("{} Hz", number(frequency, 4))
    } else {
        "– (fewer than two periods in the window)".into()
    };
    let mut text = format!(
        "summary: the FMU's outputs at t = {:.3} s, over the whole periods of the tip displacement in the last {} s \
         (statistics.window):\n  frequency             {frequency}\n  RMS tip displacement  {}\n  \
         RMS voltage           {}\n  mean power            {}\n  harvested energy      {} (whole run)\n  \
         limit cycle           {}",
        end("time"),
        number(window, 4),
        si(end("rms_tip_displacement"), "m", 4),
        si(end("rms_voltage"), "V", 4),
        si(end("mean_power"), "W", 4),
        si(end("harvested_energy"), "J", 4),
        limit_cycle(rows, window),
    );
    if let Some(a) = accuracy(preset, flow_speed) {
        text.push_str(&format!("\n  against paper         {a}"));
    }
    text
}

/// The scenario of the command line with its defaults resolved: without
/// `--flow-speed`, [`DEFAULT_FLOW_SPEED`] unless the preset is in still air (then its
/// own flow speed, 0).
fn resolved(s: &Scenario) -> Result<Scenario, String> {
    let base = flutter_physics::presets::preset(&s.preset).ok_or_else(|| {
        format!("unknown preset {}; known: {}", s.preset, flutter_physics::presets::names())
    })?;
    let default = if base.fluid.flow_speed == 0.0 { 0.0 } else { DEFAULT_FLOW_SPEED };
    Ok(Scenario {
        flow_speed: Some(s.flow_speed.unwrap_or(default)),
        load_resistance: Some(s.load_resistance.unwrap_or(base.circuit.load_resistance)),
        ..s.clone()
    })
}

pub fn run(args: &RunArgs) -> Result<(), String> {
    let s = &resolved(&args.scenario)?;
    let fmu = crate::fmu::build_for(crate::fmu::Platforms::Linux64)?;
    let dir = crate::fmu::unpack(&fmu)?;
    let so =
        dir.join("binaries").join("linux64").join(format!("{}.so", variables::generic().model_identifier));
    let (flow_speed, load) = (s.flow_speed.unwrap_or(f64::NAN), s.load_resistance.unwrap_or(f64::NAN));
    let title = plots::title("", &s.preset, Some(flow_speed), Some(load));
    eprintln!("\n==> simulating {title}, {} s, through fmi2 ({})", number(s.duration, 4), so.display());
    let window = SUMMARY_FRACTION * s.duration;
    let rows = simulate(&so, s, Some(window), true)?;
    let out = args.out.clone().unwrap_or_else(|| target_dir().join("run"));
    std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;
    let csv = out.join("run.csv");
    let png = out.join("run.png");
    write_csv(&csv, &rows)?;
    plot(&png, &rows, &title)?;
    println!("wrote {} and {}", csv.display(), png.display());
    println!("{}", summary(&rows, window, &s.preset, flow_speed));
    Ok(())
}
