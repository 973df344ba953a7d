//! `fmi-run LIBRARY GUID START STOP STEP [--fmi 2|3] [--set VR=VALUE]... --get VR[,VR]...`:
//! a fixed-step co-simulation of an FMU's shared library through its FMI 2.0 (the
//! default) or FMI 3.0 functions ([`fmi2_host::run`]; GUID is the FMI 3.0
//! instantiationToken with `--fmi 3`), its rows printed as CSV (shortest round-trip
//! floats). Built for x86_64-pc-windows-gnu and run under Wine by `cargo xtask test`.

use std::path::PathBuf;
use std::process::ExitCode;

use fmi2_host::run::{FixedStep, Fmi, fixed_step};

/// The parsed command line.
struct Args {
    library: PathBuf,
    fmi: Fmi,
    guid: String,
    grid: [f64; 3],
    set: Vec<(u32, f64)>,
    get: Vec<u32>,
}

fn parse(args: &[String]) -> Result<Args, String> {
    let usage =
        "usage: fmi-run LIBRARY GUID START STOP STEP [--fmi 2|3] [--set VR=VALUE]... --get VR[,VR]...";
    let [library, guid, start, stop, step, rest @ ..] = args else { return Err(usage.into()) };
    let num = |s: &str| s.parse::<f64>().map_err(|_| format!("not a number: {s}"));
    let vr = |s: &str| s.parse::<u32>().map_err(|_| format!("not a value reference: {s}"));
    let (mut set, mut get, mut fmi) = (Vec::new(), Vec::new(), Fmi::V2);
    let mut it = rest.iter();
    while let Some(flag) = it.next() {
        let value = it.next().ok_or(usage)?;
        match flag.as_str() {
            "--set" => {
                let (r, x) = value.split_once('=').ok_or(usage)?;
                set.push((vr(r)?, num(x)?));
            }
            "--fmi" => {
                fmi = match value.as_str() {
                    "2" => Fmi::V2,
                    "3" => Fmi::V3,
                    _ => return Err(usage.into()),
                }
            }
            "--get" => {
                for r in value.split(',') {
                    get.push(vr(r)?);
                }
            }
            _ => return Err(usage.into()),
        }
    }
    Ok(Args {
        library: PathBuf::from(library),
        fmi,
        guid: guid.clone(),
        grid: [num(start)?, num(stop)?, num(step)?],
        set,
        get,
    })
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let run = parse(&args).and_then(|a| {
        let [start, stop, step] = a.grid;
        fixed_step(&FixedStep {
            library: &a.library,
            fmi: a.fmi,
            guid: &a.guid,
            start,
            stop,
            step,
            set: &a.set,
            get: &a.get,
        })
    });
    match run {
        Ok(rows) => {
            for r in rows {
                println!("{}", r.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(","));
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("fmi-run: {e}");
            ExitCode::FAILURE
        }
    }
}
