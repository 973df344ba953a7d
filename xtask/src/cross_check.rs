//! The FMI Cross-Check files of every shipped FMU, written by `cargo xtask fmu`.
//!
//! What the files are follows the FMI Cross-Check rules, version 4.1
//! (modelica/fmi-cross-check, `FMI-CROSS-CHECK-RULES.md`):
//!
//! - §9.1.4, files per exported FMU: `<Model>.fmu`; `<Model>_ref.csv`, the exporting
//!   tool's reference solution, recommended to hold at most 10 important variables and
//!   to span the StartTime to the StopTime of `_ref.opt`; `<Model>_in.csv`, the input
//!   signals when the FMU has inputs (exactly its input variables, linearly
//!   interpolated by the importer between rows); `<Model>_ref.opt`, the options that
//!   reproduce the reference (`StartTime`, `StopTime`, `StepSize`, `RelTol` required,
//!   `OutputIntervalLength` optional), one `key, value` per line.
//! - §9.1.5, the directory: `fmus/<FMI version>/<FMI type>/<platform>/<tool>/<tool
//!   version>/<Model>/`; here [`dir`] =
//!   `target/fmu/cross-check/fmus/2.0/cs/linux64/FlutterHarvester/<version>/<Model>/`.
//! - Appendix B, the CSV files: comma-separated, no separator at a line's end; the
//!   first line the variable names in double quotes, the first of them the time,
//!   every other exactly a model-description name; then only data, unquoted C floating
//!   point literals (Booleans 0 and 1), the time monotonically increasing; at most
//!   1 MB per file.
//!
//! The reference results are simulations of the packaged library through
//! [`fmi2_host`] over the FMU's DefaultExperiment: for the harvester FMUs, the
//! packager's reference run (documentation/reference_results.csv, its inputs held at
//! their start values); for the circuit FMU, a run driven by the input of
//! [`circuit_input`]. `_in.csv` has a row at every communication point, where any
//! importer's linear interpolation gives back exactly the value the run used. tests/python/test_cross_check.py checks the files
//! against these rules and simulates each FMU afresh (fmpy) from `_in.csv` and
//! `_ref.opt`, to the same numbers as `_ref.csv`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use flutter_harvester::variables::{self as harvester, Causality, Variant};
use fmi2_host::import::Fmu;
use fmi2_slave::types::FMI2_OK;

use crate::target_dir;

/// The tool name and version of the directory layout (§9.1.5).
const TOOL: &str = "FlutterHarvester";

/// The size limit of a CSV file (Appendix B): 1 MB.
pub const MAX_CSV_BYTES: usize = 1_000_000;

/// The harvester outputs in `_ref.csv` (at most 10, §9.1.4): the beam, the
/// aerodynamic load and the electrical port, sampled at every communication point.
/// Left out: the statistics over a trailing window (`rms_*`, `mean_power`,
/// `frequency`: 0 until a whole window of periods has passed, longer than the default
/// experiments) and the internal rectifier's outputs (0 unless `circuit.kind =
/// rectifier`).
pub const HARVESTER_REFERENCE: [&str; 9] = [
    "tip_displacement",
    "tip_velocity",
    "lift",
    "piezo_strain_max",
    "voltage",
    "current",
    "power",
    "harvested_energy",
    "source_current",
];

/// Where the cross-check files of the FMU `model` go (§9.1.5).
pub fn dir(model: &str) -> PathBuf {
    target_dir()
        .join("fmu")
        .join("cross-check")
        .join("fmus")
        .join("2.0")
        .join("cs")
        .join("linux64")
        .join(TOOL)
        .join(env!("CARGO_PKG_VERSION"))
        .join(model)
}

/// A C floating point literal that parses back to `x` exactly (Rust's shortest
/// round-trip digits in exponent form); whole numbers, the Booleans 0 and 1 among
/// them, without exponent.
fn literal(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 { format!("{x}") } else { format!("{x:e}") }
}

/// A CSV file of the rules: the quoted names, then one row per sample.
fn csv(names: &[&str], rows: &[Vec<f64>]) -> String {
    let mut s = names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(",");
    s.push('\n');
    for r in rows {
        s += &r.iter().map(|&x| literal(x)).collect::<Vec<_>>().join(",");
        s.push('\n');
    }
    s
}

/// `_ref.opt` (§9.1.4): the DefaultExperiment, fixed-step co-simulation (RelTol is
/// the tolerance an importer passes to fmi2SetupExperiment; the FMUs take their
/// accuracy from their parameters), and the output interval when it differs from
/// the step.
fn opt(start: f64, stop: f64, step: f64, output_interval: f64) -> String {
    let mut s = String::new();
    for (k, v) in [("StartTime", start), ("StopTime", stop), ("StepSize", step), ("RelTol", 1e-4)] {
        let _ = writeln!(s, "{k}, {}", literal(v));
    }
    if output_interval != step {
        let _ = writeln!(s, "OutputIntervalLength, {}", literal(output_interval));
    }
    s
}

/// Writes the files of `model` into [`dir`]`(model)`: a copy of the FMU `fmu` and
/// `files` (name suffix, content), each within [`MAX_CSV_BYTES`].
fn write(model: &str, fmu: &Path, files: &[(&str, String)]) -> Result<(), String> {
    let dir = dir(model);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    std::fs::copy(fmu, dir.join(format!("{model}.fmu"))).map_err(|e| format!("{}: {e}", fmu.display()))?;
    for (suffix, text) in files {
        if suffix.ends_with(".csv") && text.len() > MAX_CSV_BYTES {
            return Err(format!("{model}{suffix}: {} bytes, over the cross-check limit of 1 MB", text.len()));
        }
        let path = dir.join(format!("{model}{suffix}"));
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

/// The cross-check files of the harvester FMU `variant` (packaged as `fmu`), from its
/// reference run `reference` (documentation/reference_results.csv: a header of
/// names, then `{:e}` rows).
pub fn harvester(variant: &Variant, reference: &Path, fmu: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(reference).map_err(|e| format!("{}: {e}", reference.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().ok_or("empty reference results")?.split(',').collect();
    let mut columns = vec!["time"];
    columns.extend(HARVESTER_REFERENCE);
    let index: Vec<usize> = columns
        .iter()
        .map(|c| {
            header
                .iter()
                .position(|h| h == c)
                .ok_or_else(|| format!("no column {c} in the reference results"))
        })
        .collect::<Result<_, _>>()?;
    let mut rows = Vec::new();
    for line in lines {
        let cells: Vec<f64> = line
            .split(',')
            .map(|c| c.parse().map_err(|_| format!("bad number {c}")))
            .collect::<Result<_, _>>()?;
        rows.push(index.iter().map(|&i| cells[i]).collect::<Vec<f64>>());
    }
    let (start, stop, step) = (0.0, variant.stop_time, variant.step_size);
    let last = rows.last().map_or(f64::NAN, |r| r[0]);
    if rows.first().map(|r| r[0]) != Some(start) || last != stop {
        return Err(format!(
            "{}: the reference run spans up to {last} s, not [{start}, {stop}]",
            variant.model_name
        ));
    }
    // The inputs, held at their start values (the reference run sets no other).
    let inputs: Vec<&harvester::Variable> =
        harvester::VARIABLES.iter().filter(|v| v.causality() == Causality::Input).collect();
    let mut in_names = vec!["time"];
    let mut values = Vec::new();
    for v in &inputs {
        in_names.push(v.name);
        let start = variant.start_value(v).ok_or_else(|| format!("input {} has no start value", v.name))?;
        values.push(start.parse::<f64>().map_err(|_| format!("input {}: start {start}", v.name))?);
    }
    // One row per communication point (the reference run's samples): at a row, an
    // importer's linear interpolation gives the value exactly (fmpy's weighted sum
    // between two rows of a constant does not, by an ulp).
    let input_rows: Vec<Vec<f64>> =
        rows.iter().map(|r| std::iter::once(r[0]).chain(values.iter().copied()).collect()).collect();
    write(
        variant.model_name,
        fmu,
        &[
            ("_ref.csv", csv(&columns, &rows)),
            ("_in.csv", csv(&in_names, &input_rows)),
            ("_ref.opt", opt(start, stop, step, step)),
        ],
    )
}

/// The circuit FMU's input for its cross-check run: a source current of 4 µA at
/// 27 Hz (the harvester's limit cycle, as in tests/python/test_circuit_fmu.py),
/// i_s(t) = 4e-6 sin(2π 27 t), rounded to 6 significant digits so that `_in.csv`
/// holds exactly the values the run used.
pub fn circuit_input(t: f64) -> f64 {
    let x = 4e-6 * (2.0 * std::f64::consts::PI * 27.0 * t).sin();
    format!("{x:.5e}").parse().expect("a formatted number parses")
}

/// The circuit FMU's `_ref.csv` samples every this many communication steps
/// (OutputIntervalLength 1 ms): every step (1e-4 s over 2 s) would be about 3 MB,
/// over the 1 MB limit.
const CIRCUIT_OUTPUT_EVERY: usize = 10;

/// The cross-check files of the circuit FMU (packaged as `fmu`, its library `so`
/// inside the staged FMU): simulated through its FMI interface over the
/// DefaultExperiment, the input [`circuit_input`] set at every communication point
/// (where `_in.csv` has a row, so an importer's linear interpolation gives it
/// exactly), every output recorded.
pub fn circuit(so: &Path, fmu: &Path) -> Result<(), String> {
    use flutter_circuit::variables as c;
    let [start, stop, step] = c::DEFAULT_EXPERIMENT;
    let outputs: Vec<&c::Variable> =
        c::VARIABLES.iter().filter(|v| v.causality() == fmi2_slave::description::Causality::Output).collect();
    let inputs: Vec<&c::Variable> =
        c::VARIABLES.iter().filter(|v| v.causality() == fmi2_slave::description::Causality::Input).collect();
    if inputs.iter().map(|v| v.name).ne(["source_current"]) {
        return Err("the circuit FMU's inputs are no longer just source_current".into());
    }
    let input_vr = [inputs[0].vr];
    let library = Fmu::load(so)?;
    let mut slave = library.instantiate("xtask-cross-check", &c::guid(), false)?;
    slave.setup_experiment(start, Some(stop))?;
    slave.enter_initialization_mode()?;
    slave.set_real(&input_vr, &[circuit_input(start)])?;
    slave.exit_initialization_mode()?;
    let sample = |slave: &mut fmi2_host::import::Slave<'_>, t: f64| -> Result<Vec<f64>, String> {
        let mut row = vec![t];
        for v in &outputs {
            if matches!(v.ty(), fmi2_slave::description::Type::Boolean { .. }) {
                let mut b = [0];
                if slave.get_boolean_raw(Some(&[v.vr]), Some(&mut b), 1) != FMI2_OK {
                    return Err(format!("fmi2GetBoolean({}) failed", v.name));
                }
                row.push(f64::from(b[0]));
            } else {
                let mut x = [0.0];
                slave.get_real(&[v.vr], &mut x)?;
                row.push(x[0]);
            }
        }
        Ok(row)
    };
    let n = ((stop - start) / step).round() as usize;
    let mut rows = vec![sample(&mut slave, start)?];
    let mut input_rows = vec![vec![start, circuit_input(start)]];
    // The communication points as fmpy's simulate_fmu computes them (start + k h).
    let mut t = start;
    for k in 1..=n {
        let t_next = start + k as f64 * step;
        slave.set_real(&input_vr, &[circuit_input(t)])?;
        let status = slave.do_step(t, t_next - t)?;
        if status != FMI2_OK {
            return Err(format!("circuit FMU: fmi2DoStep at t = {t} s returned {status}"));
        }
        t = t_next;
        input_rows.push(vec![t, circuit_input(t)]);
        if k % CIRCUIT_OUTPUT_EVERY == 0 || k == n {
            rows.push(sample(&mut slave, t)?);
        }
    }
    slave.terminate()?;
    let mut names = vec!["time"];
    names.extend(outputs.iter().map(|v| v.name));
    write(
        c::MODEL_NAME,
        fmu,
        &[
            ("_ref.csv", csv(&names, &rows)),
            ("_in.csv", csv(&["time", inputs[0].name], &input_rows)),
            ("_ref.opt", opt(start, stop, step, step * CIRCUIT_OUTPUT_EVERY as f64)),
        ],
    )
}
