//! A fixed-step co-simulation run with constant real inputs: the importer's loop of
//! `src/bin/fmi2-run.rs`, which `cargo xtask test` runs on the win64 libraries under
//! Wine and compares with the same run of the linux64 libraries.

use std::path::Path;

use fmi2_slave::types::{FMI2_OK, fmi2ValueReference};

use crate::Fmu;

/// What to run: the library and the GUID of its model description, the time grid
/// t_k = start + k step up to `stop` (the communication points of fmpy's
/// `simulate_fmu`), real values written before initialization, and the real outputs
/// read at every communication point.
pub struct FixedStep<'a> {
    pub library: &'a Path,
    pub guid: &'a str,
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    pub set: &'a [(fmi2ValueReference, f64)],
    pub get: &'a [fmi2ValueReference],
}

/// Runs `run`: one row per communication point, the time then the values of
/// `run.get`. Fails on any status but fmi2OK.
pub fn fixed_step(run: &FixedStep<'_>) -> Result<Vec<Vec<f64>>, String> {
    if !(run.step > 0.0 && run.stop > run.start) {
        return Err(format!("bad time grid: start {} stop {} step {}", run.start, run.stop, run.step));
    }
    let fmu = Fmu::load(run.library)?;
    let mut slave = fmu.instantiate("fmi2-run", run.guid, false)?;
    slave.setup_experiment(run.start, Some(run.stop))?;
    for &(vr, x) in run.set {
        slave.set_real(&[vr], &[x])?;
    }
    slave.enter_initialization_mode()?;
    slave.exit_initialization_mode()?;
    let mut values = vec![0.0; run.get.len()];
    let mut row = |slave: &mut crate::Slave<'_>, t: f64| -> Result<Vec<f64>, String> {
        slave.get_real(run.get, &mut values)?;
        Ok(std::iter::once(t).chain(values.iter().copied()).collect())
    };
    let mut rows = vec![row(&mut slave, run.start)?];
    let n = ((run.stop - run.start) / run.step).round() as u64;
    let mut t = run.start;
    for k in 1..=n {
        let next = run.start + k as f64 * run.step;
        let status = slave.do_step(t, next - t)?;
        if status != FMI2_OK {
            return Err(format!("fmi2DoStep at t = {t} s returned {status}"));
        }
        t = next;
        rows.push(row(&mut slave, t)?);
    }
    slave.terminate()?;
    Ok(rows)
}
