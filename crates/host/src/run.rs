//! A fixed-step co-simulation run with constant real inputs, through the FMI 2.0
//! ([`crate::import`]) or FMI 3.0 ([`crate::import3`]) functions: the importer's loop
//! of `src/bin/fmi-run.rs`, which `cargo xtask test` runs on the Windows libraries under
//! Wine and compares with the same run of the Linux libraries.

use std::path::Path;

use fmi2_slave::types::{FMI2_OK, fmi2ValueReference};

use crate::Fmu;
use crate::import3::Fmu3;

/// The FMI version of the library's C API.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi {
    /// FMI 2.0: `fmi2*` functions, the GUID of the model description.
    V2,
    /// FMI 3.0: `fmi3*` functions, the `instantiationToken` of the model description.
    V3,
}

/// What to run: the library and its FMI version, the GUID (FMI 2.0) or
/// instantiationToken (FMI 3.0) of its model description, the time grid
/// t_k = start + k step up to `stop` (the communication points of fmpy's
/// `simulate_fmu`), real (Float64) scalars written before initialization, and the real
/// scalar outputs read at every communication point.
pub struct FixedStep<'a> {
    pub library: &'a Path,
    pub fmi: Fmi,
    pub guid: &'a str,
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    pub set: &'a [(fmi2ValueReference, f64)],
    pub get: &'a [fmi2ValueReference],
}

/// The calls of the run, for either FMI version.
trait CoSimulation {
    /// Real values before initialization, then initialization (start, stop time).
    fn initialize(&mut self, set: &[(u32, f64)], start: f64, stop: f64) -> Result<(), String>;
    fn get(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String>;
    /// One step, fully done with status OK.
    fn step(&mut self, t: f64, h: f64) -> Result<(), String>;
    fn terminate(&mut self) -> Result<(), String>;
}

impl CoSimulation for crate::Slave<'_> {
    fn initialize(&mut self, set: &[(u32, f64)], start: f64, stop: f64) -> Result<(), String> {
        self.setup_experiment(start, Some(stop))?;
        for &(vr, x) in set {
            self.set_real(&[vr], &[x])?;
        }
        self.enter_initialization_mode()?;
        self.exit_initialization_mode()
    }
    fn get(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        self.get_real(vrs, values)
    }
    fn step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let status = self.do_step(t, h)?;
        if status != FMI2_OK {
            return Err(format!("fmi2DoStep at t = {t} s returned {status}"));
        }
        Ok(())
    }
    fn terminate(&mut self) -> Result<(), String> {
        crate::Slave::terminate(self)
    }
}

impl CoSimulation for crate::import3::Instance3<'_> {
    fn initialize(&mut self, set: &[(u32, f64)], start: f64, stop: f64) -> Result<(), String> {
        // FMI 3.0 §4.2.1: inputs and tunable parameters may be set in Instantiated
        // (before fmi3EnterInitializationMode), as fmi2SetReal before
        // fmi2EnterInitializationMode.
        for &(vr, x) in set {
            self.set_float64(&[vr], &[x])?;
        }
        self.enter_initialization_mode(start, stop)?;
        self.exit_initialization_mode()
    }
    fn get(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        self.get_float64(vrs, values)
    }
    fn step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.do_step(t, h)
    }
    fn terminate(&mut self) -> Result<(), String> {
        crate::import3::Instance3::terminate(self)
    }
}

/// Runs `run`: one row per communication point, the time then the values of
/// `run.get`. Fails on any step status but OK.
pub fn fixed_step(run: &FixedStep<'_>) -> Result<Vec<Vec<f64>>, String> {
    if !(run.step > 0.0 && run.stop > run.start) {
        return Err(format!("bad time grid: start {} stop {} step {}", run.start, run.stop, run.step));
    }
    match run.fmi {
        Fmi::V2 => {
            let fmu = Fmu::load(run.library)?;
            let mut slave = fmu.instantiate("fmi-run", run.guid, false)?;
            steps(&mut slave, run)
        }
        Fmi::V3 => {
            let fmu = Fmu3::load(run.library)?;
            let mut instance = fmu.instantiate("fmi-run", run.guid)?;
            steps(&mut instance, run)
        }
    }
}

/// The run on an instantiated `slave`.
fn steps(slave: &mut impl CoSimulation, run: &FixedStep<'_>) -> Result<Vec<Vec<f64>>, String> {
    slave.initialize(run.set, run.start, run.stop)?;
    let mut values = vec![0.0; run.get.len()];
    let mut row = |slave: &mut dyn CoSimulation, t: f64| -> Result<Vec<f64>, String> {
        slave.get(run.get, &mut values)?;
        Ok(std::iter::once(t).chain(values.iter().copied()).collect())
    };
    let mut rows = vec![row(slave, run.start)?];
    let n = ((run.stop - run.start) / run.step).round() as u64;
    let mut t = run.start;
    for k in 1..=n {
        let next = run.start + k as f64 * run.step;
        slave.step(t, next - t)?;
        t = next;
        rows.push(row(slave, t)?);
    }
    slave.terminate()?;
    Ok(rows)
}
