//! The FMUs' Windows libraries (`binaries/win64/*.dll` of the FMI 2.0 FMUs,
//! `binaries/x86_64-windows/*.dll` of the FMI 3.0 ones; target x86_64-pc-windows-gnu,
//! linked by zig through cargo-zigbuild like the Linux ones) checked under Wine: the
//! project's importer built for Windows (`fmi-run.exe`, crates/host, FMI 2.0 or 3.0)
//! loads each DLL and simulates, and every output equals the Linux library's in the
//! same run to [`RELATIVE`]; the FMI 3.0 run equals the FMI 2.0 FMU's too. Wine is
//! Debian's wine64, apt-installed as root when missing (as [`crate::libclang`]
//! installs libclang-dev), with one DLL it lacks ([`shim`]).

use std::path::{Path, PathBuf};
use std::process::Command;

use fmi2_host::run::{FixedStep, Fmi, fixed_step};
use fmi2_slave::description::Causality;

use crate::{fmu, run_cmd, run_output, target_dir};

/// The Rust target of the shipped `binaries/win64` libraries.
pub const WINDOWS_TARGET: &str = "x86_64-pc-windows-gnu";

/// The largest relative difference allowed between the win64 and linux64 outputs.
pub const RELATIVE: f64 = 1e-12;

/// Debian's wine64 loader (package wine64; the `wine` wrapper is another package).
const WINE64: &str = "/usr/lib/wine/wine64";

/// The wine64 loader, apt-installed when missing and we are root on Debian.
fn wine() -> Result<PathBuf, String> {
    let wine = PathBuf::from(WINE64);
    if wine.exists() {
        return Ok(wine);
    }
    let root =
        Command::new("id").arg("-u").output().is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
    if !root || !Path::new("/usr/bin/apt-get").exists() {
        return Err(format!(
            "{WINE64} not found: install Debian's wine64 (the win64 check runs the DLLs under it)"
        ));
    }
    run_cmd("apt-get update", Command::new("apt-get").arg("update").arg("-q"))?;
    run_cmd(
        "apt-get install wine64",
        Command::new("apt-get").env("DEBIAN_FRONTEND", "noninteractive").args([
            "install",
            "-y",
            "-q",
            "--no-install-recommends",
            "wine64",
        ]),
    )?;
    if wine.exists() { Ok(wine) } else { Err(format!("wine64 installed but {WINE64} not found")) }
}

/// One run of the check: the FMU and its FMI version, its library's base name, GUID
/// (FMI 3.0: instantiationToken), time grid, the reals set before initialization, the
/// outputs compared, and another FMU (FMI 2.0) whose Linux library's run must equal
/// this one's too.
struct Case {
    fmu: PathBuf,
    fmi: Fmi,
    same_as: Option<PathBuf>,
    identifier: &'static str,
    guid: String,
    grid: [f64; 3],
    set: Vec<(u32, f64)>,
    get: Vec<(u32, &'static str)>,
}

/// The runs, short (a Wine start costs more than they do): the `fast` harvester FMU
/// for 50 communication steps of 1 ms from its start values (the flutter grows from
/// the initial deflection), its FMI 3.0 FMU for 200 steps of 1 ms (its scalar outputs,
/// also against the FMI 2.0 FMU's Linux library on that grid), and the circuit FMU for
/// 500 steps of 0.1 ms charging its storage from a 4 µA source current.
fn cases() -> Vec<Case> {
    use flutter_harvester::variables as h;
    let fast = h::Variant::by_preset("fast").expect("the fast variant exists");
    let harvester_outputs: Vec<(u32, &str)> = h::VARIABLES
        .iter()
        .filter(|v| v.causality() == h::Causality::Output)
        .map(|v| (v.vr, v.name))
        .collect();
    use flutter_circuit::variables as c;
    let circuit_outputs = c::VARIABLES
        .iter()
        .filter(|v| {
            v.causality() == Causality::Output
                && !matches!(v.ty(), fmi2_slave::description::Type::Boolean { .. })
        })
        .map(|v| (v.vr, v.name))
        .collect();
    vec![
        Case {
            fmu: fmu::fmu_path_of(fast),
            fmi: Fmi::V2,
            same_as: None,
            identifier: fast.model_identifier,
            guid: fast.guid(),
            grid: [0.0, 0.05, 1e-3],
            set: Vec::new(),
            get: harvester_outputs.clone(),
        },
        Case {
            fmu: fmu::fmi3_path_of(fast),
            fmi: Fmi::V3,
            same_as: Some(fmu::fmu_path_of(fast)),
            identifier: fast.model_identifier,
            guid: fast.guid(),
            grid: [0.0, 0.2, 1e-3],
            set: Vec::new(),
            get: harvester_outputs,
        },
        Case {
            fmu: fmu::circuit_fmu_path(),
            fmi: Fmi::V2,
            same_as: None,
            identifier: c::MODEL_IDENTIFIER,
            guid: c::guid(),
            grid: [0.0, 0.05, 1e-4],
            set: vec![(c::vr("source_current"), 4e-6)],
            get: circuit_outputs,
        },
    ]
}

/// The C source of the `bcryptprimitives.dll` that Wine 8.0 lacks.
const SHIM: &str = "xtask/wine/bcryptprimitives.c";

/// Builds `dll` from [`SHIM`] with zig cc (the venv's, as for the libraries) unless it
/// is newer than the source. Beside `fmi-run.exe`, it is found before any system
/// DLL: Rust's std (the importer's and the FMU DLL's) imports `ProcessPrng` from
/// bcryptprimitives.dll, which Windows 10 and later have and Debian 12's Wine 8.0
/// does not; this one draws from RtlGenRandom, which Wine has.
fn shim(dll: &Path) -> Result<(), String> {
    let source = crate::root().join(SHIM);
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    if modified(dll).is_some_and(|d| modified(&source).is_some_and(|s| d > s)) {
        return Ok(());
    }
    let python = crate::build_venv()?;
    run_cmd(
        "zig cc bcryptprimitives.dll (ProcessPrng for Wine 8.0)",
        Command::new(python)
            .args(["-m", "ziglang", "cc", "-target", "x86_64-windows-gnu", "-shared", "-O2", "-o"])
            .arg(dll)
            .arg(&source)
            .arg("-ladvapi32"),
    )
}

/// A Wine path (drive Z: is the Unix root).
fn windows_path(p: &Path) -> String {
    format!("Z:{}", p.display()).replace('/', "\\")
}

/// The binaries directories of `fmi`'s archives: Linux, Windows.
fn dirs(fmi: Fmi) -> (&'static str, &'static str) {
    let d = match fmi {
        Fmi::V2 => fmu::FMI2_DIRS,
        Fmi::V3 => fmu::FMI3_DIRS,
    };
    (d.linux, d.windows)
}

/// The check (a step of `cargo xtask test`, after [`fmu::build`]).
pub fn check() -> Result<(), String> {
    let wine = wine()?;
    fmu::zigbuild(
        "the importer for win64 (fmi-run.exe)",
        &["build", "--release", "--target", WINDOWS_TARGET, "--package", "fmi2_host", "--bin", "fmi-run"],
    )?;
    let exe = target_dir().join(WINDOWS_TARGET).join("release").join("fmi-run.exe");
    shim(&exe.with_file_name("bcryptprimitives.dll"))?;
    let prefix = target_dir().join("wine");
    let unpack = |fmu: &Path| {
        let name = fmu.file_stem().expect("an FMU file name").to_string_lossy().into_owned();
        fmu::unpack_into(fmu, target_dir().join("fmu").join(format!("unpacked-win64-{name}")))
            .map(|d| (name, d))
    };
    for case in cases() {
        let (name, dir) = unpack(&case.fmu)?;
        let (linux_dir, windows_dir) = dirs(case.fmi);
        let so = dir.join("binaries").join(linux_dir).join(format!("{}.so", case.identifier));
        let dll = dir.join("binaries").join(windows_dir).join(format!("{}.dll", case.identifier));
        let [start, stop, step] = case.grid;
        let get: Vec<u32> = case.get.iter().map(|g| g.0).collect();
        let run = |library: &Path, fmi: Fmi| {
            fixed_step(&FixedStep {
                library,
                fmi,
                guid: &case.guid,
                start,
                stop,
                step,
                set: &case.set,
                get: &get,
            })
        };
        let linux = run(&so, case.fmi)?;
        let version = if case.fmi == Fmi::V3 { "3" } else { "2" };
        let mut cmd = Command::new(&wine);
        cmd.env("WINEPREFIX", &prefix).env("WINEDEBUG", "-all").arg(&exe).arg(windows_path(&dll));
        cmd.args([case.guid.clone(), start.to_string(), stop.to_string(), step.to_string()]);
        cmd.args(["--fmi", version]);
        for (vr, x) in &case.set {
            cmd.arg("--set").arg(format!("{vr}={x:e}"));
        }
        cmd.arg("--get").arg(get.iter().map(u32::to_string).collect::<Vec<_>>().join(","));
        eprintln!("\n==> {name}: {} under wine64 against {}", dll.display(), so.display());
        let out = run_output(&mut cmd)?;
        let windows: Vec<Vec<f64>> = out
            .lines()
            .map(|l| {
                l.split(',').map(|x| x.trim().parse::<f64>().map_err(|_| format!("bad number {x}"))).collect()
            })
            .collect::<Result<_, _>>()?;
        compare(&name, &case.get, &linux, &windows)?;
        if let Some(other) = &case.same_as {
            let (other_name, other_dir) = unpack(other)?;
            let other_so =
                other_dir.join("binaries").join(dirs(Fmi::V2).0).join(format!("{}.so", case.identifier));
            eprintln!("==> {name} against {other_name} (FMI 2.0, {})", other_so.display());
            let fmi2 = run(&other_so, Fmi::V2)?;
            compare(&format!("{name} (win64) vs {other_name}"), &case.get, &fmi2, &windows)?;
        }
    }
    Ok(())
}

/// Fails unless `windows` has the rows of `linux` and each value within [`RELATIVE`]
/// of it (relative to the larger magnitude; zeros exactly); prints the largest
/// difference.
fn compare(
    name: &str,
    columns: &[(u32, &str)],
    linux: &[Vec<f64>],
    windows: &[Vec<f64>],
) -> Result<(), String> {
    if linux.len() != windows.len() {
        return Err(format!("{name}: {} rows under wine, {} on linux", windows.len(), linux.len()));
    }
    let mut worst = (0.0_f64, String::new());
    let mut identical = 0usize;
    let mut total = 0usize;
    for (l, w) in linux.iter().zip(windows) {
        if l.len() != w.len() || l[0] != w[0] {
            return Err(format!("{name}: row at t = {} s differs in shape or time", l[0]));
        }
        for (k, (&a, &b)) in l.iter().zip(w).enumerate().skip(1) {
            total += 1;
            if a.to_bits() == b.to_bits() {
                identical += 1;
                continue;
            }
            let rel = (a - b).abs() / a.abs().max(b.abs());
            if rel.is_nan() || rel > worst.0 {
                worst = (rel, format!("{} at t = {} s: linux {a:e}, win64 {b:e}", columns[k - 1].1, l[0]));
            }
        }
    }
    eprintln!(
        "{name}: {identical} of {total} values bit-identical, largest relative difference {:e}{}",
        worst.0,
        if worst.1.is_empty() { String::new() } else { format!(" ({})", worst.1) }
    );
    if worst.0 > RELATIVE || worst.0.is_nan() {
        return Err(format!("{name}: win64 differs from linux64 by {:e} relative: {}", worst.0, worst.1));
    }
    Ok(())
}
