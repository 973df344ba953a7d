//! `cargo xtask valgrind` and `cargo xtask soak`: memory checks of the built FMU.
//!
//! - `valgrind`: the FMU integration tests (tests/fmu_import.rs, tests/fmu_robustness.rs,
//!   tests/fmu_threads.rs and a shortened tests/fmu_fuzz.rs) under valgrind memcheck, which watches every
//!   access and allocation of the FMU's shared library: fails on any memcheck error
//!   (invalid read/write, use of uninitialised values, invalid free) and on memory
//!   definitely or indirectly lost.
//! - `soak`: 1e5 communication steps of the coarse preset with a tiny step through
//!   the FMI interface (the crate's importer), with an FMU state saved, serialized,
//!   restored and freed every 1000 steps; prints the resident set size at intervals
//!   and fails if it grows by more than a few MB after the warm-up.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use clap::Args;
use flutter_harvester::variables::{self, vr};
use fmi2_host::import::{Fmu, FmuState};
use fmi2_slave::types::FMI2_OK;

use crate::{cargo, fmu, run_cmd};

/// Options of `cargo xtask valgrind`.
#[derive(Args, Clone, Debug)]
pub struct ValgrindArgs {
    /// Fuzzed sequences under valgrind (the normal run does 300).
    #[arg(long, default_value_t = 20)]
    pub fuzz_sequences: u32,
    /// Only these test targets (comma-separated; default: all four).
    #[arg(long, value_delimiter = ',')]
    pub tests: Vec<String>,
    /// Also trace the blocks still reachable at exit (where they were allocated).
    #[arg(long)]
    pub reachable: bool,
}

/// Options of `cargo xtask soak`.
#[derive(Args, Clone, Debug)]
pub struct SoakArgs {
    /// Communication steps.
    #[arg(long, default_value_t = 100_000)]
    pub steps: usize,
    /// Communication step size \[s\] (the coarse preset's internal step is 2e-4 s).
    #[arg(long, default_value_t = 1e-4)]
    pub step: f64,
    /// Flow speed \[m/s\].
    #[arg(long, default_value_t = 8.0)]
    pub flow_speed: f64,
}

fn ensure_valgrind() -> Result<(), String> {
    if Command::new("valgrind").arg("--version").output().is_ok_and(|o| o.status.success()) {
        return Ok(());
    }
    let root = Command::new("id").arg("-u").output().is_ok_and(|o| o.stdout.starts_with(b"0"));
    if !root {
        return Err("valgrind is not installed (as root: apt-get install -y valgrind)".into());
    }
    run_cmd("apt-get install -y valgrind", Command::new("apt-get").args(["install", "-y", "valgrind"]))
        .or_else(|_| {
            run_cmd("apt-get update", Command::new("apt-get").arg("update"))?;
            run_cmd(
                "apt-get install -y valgrind",
                Command::new("apt-get").args(["install", "-y", "valgrind"]),
            )
        })
}

/// The test executables `cargo test --no-run` builds for `tests`.
fn test_executables(tests: &[&str]) -> Result<Vec<(String, PathBuf)>, String> {
    let mut cmd = cargo();
    cmd.args(["test", "--package", "flutter_harvester", "--no-run", "--message-format=json"]);
    for t in tests {
        cmd.args(["--test", t]);
    }
    cmd.env("LIBCLANG_PATH", crate::libclang::ensure()?);
    eprintln!("\n==> cargo test --no-run {}", tests.join(" "));
    let out = cmd.output().map_err(|e| format!("cargo test --no-run: {e}"))?;
    if !out.status.success() {
        return Err(format!("cargo test --no-run failed:\n{}", String::from_utf8_lossy(&out.stderr)));
    }
    let mut found = Vec::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        for t in tests {
            let tag = format!("\"name\":\"{t}\"");
            if line.contains("\"reason\":\"compiler-artifact\"")
                && line.contains(&tag)
                && let Some(exe) = line.split("\"executable\":\"").nth(1).and_then(|s| s.split('"').next())
            {
                found.push((t.to_string(), PathBuf::from(exe)));
            }
        }
    }
    if found.len() != tests.len() {
        return Err(format!("found {} of {} test executables", found.len(), tests.len()));
    }
    Ok(found)
}

/// The numbers of one memcheck summary.
#[derive(Debug, Default)]
struct Summary {
    errors: u64,
    definitely: u64,
    indirectly: u64,
    possibly: u64,
    reachable: u64,
}

fn number_after(text: &str, key: &str) -> u64 {
    text.lines()
        .rev()
        .find_map(|l| l.split(key).nth(1))
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|n| n.replace(',', "").parse().ok())
        .unwrap_or(0)
}

fn summary(log: &str) -> Summary {
    Summary {
        errors: number_after(log, "ERROR SUMMARY:"),
        definitely: number_after(log, "definitely lost:"),
        indirectly: number_after(log, "indirectly lost:"),
        possibly: number_after(log, "possibly lost:"),
        reachable: number_after(log, "still reachable:"),
    }
}

pub fn valgrind(args: &ValgrindArgs) -> Result<(), String> {
    ensure_valgrind()?;
    let fmu = fmu::build_for(crate::fmu::Platforms::Linux64)?;
    let all = ["fmu_import", "fmu_robustness", "fmu_threads", "fmu_fuzz"];
    let chosen: Vec<&str> =
        if args.tests.is_empty() { all.to_vec() } else { args.tests.iter().map(String::as_str).collect() };
    if let Some(t) = chosen.iter().find(|t| !all.contains(t)) {
        return Err(format!("unknown test target {t}; known: {}", all.join(", ")));
    }
    let exes = test_executables(&chosen)?;
    let dir = crate::target_dir().join("valgrind");
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let mut failed = Vec::new();
    for (name, exe) in exes {
        let log = dir.join(format!("{name}.log"));
        let started = Instant::now();
        eprintln!("\n==> valgrind {name} (log: {})", log.display());
        let status = Command::new("valgrind")
            .args([
                "--tool=memcheck",
                "--leak-check=full",
                if args.reachable { "--show-leak-kinds=all" } else { "--show-leak-kinds=definite,indirect" },
                "--errors-for-leak-kinds=definite,indirect",
                "--error-exitcode=99",
                "--num-callers=30",
            ])
            .arg(format!(
                "--suppressions={}",
                Path::new(env!("CARGO_MANIFEST_DIR")).join("valgrind.supp").display()
            ))
            .arg(format!("--log-file={}", log.display()))
            .arg(&exe)
            .args(["--test-threads=1"])
            .env("FLUTTER_HARVESTER_FMU", &fmu)
            .env("FLUTTER_HARVESTER_FUZZ_SEQUENCES", args.fuzz_sequences.to_string())
            .env("FLUTTER_HARVESTER_UNDER_VALGRIND", "1")
            .status()
            .map_err(|e| format!("valgrind: {e}"))?;
        let text = std::fs::read_to_string(&log).unwrap_or_default();
        let s = summary(&text);
        eprintln!(
            "    {name}: {:.0} s, exit {status}; ERROR SUMMARY {} errors; definitely lost {} B, indirectly lost {} B, \
             possibly lost {} B, still reachable {} B",
            started.elapsed().as_secs_f64(),
            s.errors,
            s.definitely,
            s.indirectly,
            s.possibly,
            s.reachable
        );
        if !status.success() || s.errors > 0 || s.definitely > 0 || s.indirectly > 0 {
            failed.push(name);
        }
    }
    if failed.is_empty() {
        eprintln!("\n==> valgrind: no memcheck error, nothing definitely or indirectly lost");
        Ok(())
    } else {
        Err(format!("valgrind found problems in {} (see target/valgrind/*.log)", failed.join(", ")))
    }
}

fn rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("VmRSS:")).map(str::to_owned))
        .and_then(|l| l.split_whitespace().nth(1).and_then(|n| n.parse().ok()))
        .unwrap_or(0)
}

fn shared_library(fmu: &Path) -> Result<PathBuf, String> {
    let dir = fmu::unpack(fmu)?;
    Ok(dir.join("binaries").join("linux64").join(format!("{}.so", variables::generic().model_identifier)))
}

pub fn soak(args: &SoakArgs) -> Result<(), String> {
    let fmu_path = fmu::build_for(crate::fmu::Platforms::Linux64)?;
    let lib = Fmu::load(&shared_library(&fmu_path)?)?;
    let mut s = lib.instantiate("soak", &variables::generic().guid(), false)?;
    s.setup_experiment(0.0, None)?;
    s.set_string(vr("preset"), "coarse")?;
    s.set_real(&[vr("flow_speed")], &[args.flow_speed])?;
    s.enter_initialization_mode()?;
    s.exit_initialization_mode()?;
    let outputs: Vec<u32> =
        ["tip_displacement", "voltage", "power", "harvested_energy", "lift"].map(vr).to_vec();
    let mut out = vec![0.0; outputs.len()];
    let interval = (args.steps / 20).max(1);
    let started = Instant::now();
    let mut samples = Vec::new();
    eprintln!(
        "\n==> soak: {} steps of {} s, coarse preset, U = {} m/s (state save/serialize/restore every 1000 steps)",
        args.steps, args.step, args.flow_speed
    );
    for k in 0..args.steps {
        let t = k as f64 * args.step;
        let status = s.do_step(t, args.step)?;
        if status != FMI2_OK {
            return Err(format!("doStep at t = {t} returned {status}: {:?}", s.take_log()));
        }
        s.get_real(&outputs, &mut out)?;
        if out.iter().any(|x| !x.is_finite()) {
            return Err(format!("non-finite outputs at t = {t}: {out:?}"));
        }
        if k % 1000 == 999 {
            let mut st = FmuState::null();
            assert_eq!(s.get_fmu_state(Some(&mut st)), FMI2_OK);
            let bytes = s.serialize(&st).map_err(|e| format!("serialize: {e}"))?;
            let mut back = FmuState::null();
            assert_eq!(s.deserialize_raw(Some(&bytes), bytes.len(), Some(&mut back)), FMI2_OK);
            assert_eq!(s.set_fmu_state(&back), FMI2_OK);
            assert_eq!(s.free_fmu_state(Some(&mut back)), FMI2_OK);
            assert_eq!(s.free_fmu_state(Some(&mut st)), FMI2_OK);
        }
        if (k + 1) % interval == 0 {
            let rss = rss_kib();
            samples.push((k + 1, rss));
            eprintln!(
                "  step {:>7}  t = {:>7.3} s  RSS {:>8} KiB  ({:.0} s)",
                k + 1,
                t + args.step,
                rss,
                started.elapsed().as_secs_f64()
            );
        }
    }
    // After the warm-up (the wake reaches its full length, caches fill): flat.
    let warm = samples.len() / 4;
    let (lo, hi) = samples[warm..].iter().fold((u64::MAX, 0), |(lo, hi), &(_, r)| (lo.min(r), hi.max(r)));
    eprintln!(
        "==> soak: RSS after the warm-up (from step {}) between {lo} and {hi} KiB (spread {} KiB); {:.0} s",
        samples[warm].0,
        hi - lo,
        started.elapsed().as_secs_f64()
    );
    if hi - lo > 4096 {
        return Err(format!("resident memory grew by {} KiB after the warm-up", hi - lo));
    }
    Ok(())
}
