//! `cargo xtask fmu`: the shared library, built once with the `dist` profile (no debug
//! info, stripped, panics unwinding) against glibc 2.17's symbol versions
//! ([`LINUX_TARGET`], [`GLIBC`]) and for win64 ([`crate::win64`]), packaged as one FMU
//! per preset
//! ([`variables::VARIANTS`]): target/fmu/FlutterHarvester.fmu (the paper's start
//! values), FlutterHarvester_fast.fmu, …; and the circuit FMU (`flutter_circuit_fmi2`)
//! beside them, target/fmu/FlutterCircuit.fmu; with each, its FMI Cross-Check files
//! ([`crate::cross_check`]) in target/fmu/cross-check/. The commands that only
//! simulate here build the linux64 library alone ([`Platforms::Linux64`]), so after
//! them the archives hold `binaries/linux64` only until the next `cargo xtask fmu`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use flutter_harvester::model::state::fnv1a64;
use flutter_harvester::variables::{self, Variant};
use zip::write::SimpleFileOptions;

use crate::{Scenario, root, run_cmd, target_dir};

/// The cargo profile of the shipped library (`[profile.dist]` in the workspace manifest).
pub const PROFILE: &str = "dist";

/// The Rust target of the shipped `binaries/linux64` libraries.
pub const LINUX_TARGET: &str = "x86_64-unknown-linux-gnu";

/// The newest glibc whose symbol versions the shipped Linux libraries may need: they
/// are linked by zig against glibc 2.17's (cargo-zigbuild's target suffix
/// `x86_64-unknown-linux-gnu.2.17`), the oldest glibc Rust's std supports (CentOS/RHEL
/// 7); a host-linked library needs its build machine's glibc (GLIBC_2.34 on Debian 12).
/// The symbol versions are checked by the `glibc` test of this crate.
pub const GLIBC: &str = "2.17";

/// Where the FMUs' shared libraries are built: target/x86_64-unknown-linux-gnu/dist
/// (cargo's layout for an explicit `--target`).
pub fn library_dir() -> PathBuf {
    target_dir().join(LINUX_TARGET).join(PROFILE)
}

/// Where the generic FMU is written (target/fmu/FlutterHarvester.fmu).
pub fn fmu_path() -> PathBuf {
    fmu_path_of(variables::generic())
}

/// Where the FMU of `variant` is written.
pub fn fmu_path_of(variant: &Variant) -> PathBuf {
    target_dir().join("fmu").join(format!("{}.fmu", variant.model_name))
}

/// Where the FMI 3.0 FMU of `variant` is written: target/fmu/FlutterHarvester-fmi3.fmu, …
pub fn fmi3_path_of(variant: &Variant) -> PathBuf {
    target_dir().join("fmu").join(format!("{}-fmi3.fmu", variant.model_name))
}

/// The binaries directories of an FMU: FMI 2.0's platform names, FMI 3.0's platform
/// tuples (FMI 3.0 §2.5.1.4).
#[derive(Clone, Copy)]
pub struct BinaryDirs {
    pub linux: &'static str,
    pub windows: &'static str,
}

pub const FMI2_DIRS: BinaryDirs = BinaryDirs { linux: "linux64", windows: "win64" };
pub const FMI3_DIRS: BinaryDirs = BinaryDirs { linux: "x86_64-linux", windows: "x86_64-windows" };

/// The reference run stored in each FMU (documentation/reference_results.csv): its
/// default experiment with every start value.
pub fn reference_scenario(variant: &Variant) -> Scenario {
    Scenario {
        preset: variant.preset.into(),
        flow_speed: None,
        load_resistance: None,
        duration: variant.stop_time,
        step: variant.step_size,
    }
}

/// Fails unless the committed generated files are what `cargo xtask codegen` writes.
fn check_generated() -> Result<(), String> {
    for (path, text) in crate::generated_files() {
        let committed = std::fs::read_to_string(root().join(&path)).unwrap_or_default();
        if committed != text {
            return Err(format!("{path} is stale: run `cargo xtask codegen`"));
        }
    }
    Ok(())
}

/// Runs cargo-zigbuild with `args` in the workspace; it finds zig as `python3 -m
/// ziglang` of the venv (first on PATH).
pub fn zigbuild(what: &str, args: &[&str]) -> Result<(), String> {
    let python = crate::build_venv()?;
    let exe = python.parent().expect("python lives in bin/").join("cargo-zigbuild");
    run_cmd(
        &format!("cargo {} ({what})", args.join(" ")),
        Command::new(exe).current_dir(root()).env("PATH", crate::venv_path(&python)).args(args),
    )
}

/// Where the FMUs' win64 libraries are built: target/x86_64-pc-windows-gnu/dist.
pub fn windows_library_dir() -> PathBuf {
    target_dir().join(crate::win64::WINDOWS_TARGET).join(PROFILE)
}

/// The platforms an FMU build packages.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Platforms {
    /// `binaries/linux64` and `binaries/win64`: what `cargo xtask fmu` ships and
    /// `cargo xtask test` checks.
    All,
    /// `binaries/linux64` only: for the commands that simulate the FMU here (`run`,
    /// `sweep`, `paper`, `wind`, `valgrind`, `soak`), so that they do not wait for a
    /// second release build they do not load.
    Linux64,
}

/// Builds every FMU for both platforms and returns the generic one's path.
pub fn build() -> Result<PathBuf, String> {
    build_for(Platforms::All)
}

/// Builds every FMU with the libraries of `platforms` and returns the generic one's
/// path.
pub fn build_for(platforms: Platforms) -> Result<PathBuf, String> {
    check_generated()?;
    // The zig-linked builds are the only builds of the FMU libraries: one invocation
    // per platform for the three FMU libraries, each a thin cdylib with the exports of
    // one FMI version over its model's rlib (the rlibs export no C symbol).
    let packages = [
        "--package",
        "flutter_harvester_fmi2",
        "--package",
        "flutter_harvester_fmi3",
        "--package",
        "flutter_circuit_fmi2",
        "--lib",
    ];
    let linux = format!("{LINUX_TARGET}.{GLIBC}");
    let mut targets = vec![("linux64", linux.as_str())];
    if platforms == Platforms::All {
        // The standard library of the Windows target (a no-op once installed).
        run_cmd(
            &format!("rustup target add {}", crate::win64::WINDOWS_TARGET),
            Command::new("rustup").current_dir(root()).args(["target", "add", crate::win64::WINDOWS_TARGET]),
        )?;
        targets.push(("win64", crate::win64::WINDOWS_TARGET));
    }
    for (what, target) in targets {
        let mut args = vec!["zigbuild", "--profile", PROFILE, "--target", target];
        args.extend(packages);
        zigbuild(&format!("the FMUs' {what} libraries"), &args)?;
    }
    let all = platforms == Platforms::All;
    let windows = |file: &str| all.then(|| windows_library_dir().join(file));
    let built = Libraries {
        linux: library_dir().join("libflutter_harvester_fmi2.so"),
        windows: windows("flutter_harvester_fmi2.dll"),
    };
    let notices = crate::licenses::notices("flutter_harvester_fmi2", all)?;
    eprintln!("==> {} license notices (documentation/licenses/)", notices.len());
    for variant in variables::VARIANTS {
        package(variant, &built, &notices)?;
    }
    let built3 = Libraries {
        linux: library_dir().join("libflutter_harvester_fmi3.so"),
        windows: windows("flutter_harvester_fmi3.dll"),
    };
    let notices3 = crate::licenses::notices("flutter_harvester_fmi3", all)?;
    for variant in variables::VARIANTS {
        package_fmi3(variant, &built3, &notices3)?;
    }
    circuit(windows("flutter_circuit_fmi2.dll"))?;
    Ok(fmu_path())
}

/// One FMU's built libraries (the win64 one when that platform was built).
struct Libraries {
    linux: PathBuf,
    windows: Option<PathBuf>,
}

impl Libraries {
    /// Copies them into the staged FMU `staging` as `binaries/<linux>/<identifier>.so`
    /// and `binaries/<windows>/<identifier>.dll`; returns the staged Linux library.
    fn stage(&self, staging: &Path, identifier: &str, dirs: BinaryDirs) -> Result<PathBuf, String> {
        let linux = staging.join("binaries").join(dirs.linux);
        std::fs::create_dir_all(&linux).map_err(|e| format!("{}: {e}", linux.display()))?;
        let so = linux.join(format!("{identifier}.so"));
        copy(&self.linux, &so)?;
        if let Some(dll) = &self.windows {
            let windows = staging.join("binaries").join(dirs.windows);
            std::fs::create_dir_all(&windows).map_err(|e| format!("{}: {e}", windows.display()))?;
            copy(dll, &windows.join(format!("{identifier}.dll")))?;
        }
        Ok(so)
    }
}

/// Where the circuit FMU is written (target/fmu/FlutterCircuit.fmu).
pub fn circuit_fmu_path() -> PathBuf {
    target_dir().join("fmu").join(format!("{}.fmu", flutter_circuit::variables::MODEL_NAME))
}

/// Packages the circuit FMU (`flutter_circuit_fmi2`, built by [`build`]): its model
/// description, its library and the license notices of what it links.
fn circuit(windows: Option<PathBuf>) -> Result<(), String> {
    use flutter_circuit::variables as circuit;
    let windows_built = windows.is_some();
    let built = Libraries { linux: library_dir().join("libflutter_circuit_fmi2.so"), windows };
    let staging = root().join("fmu-build").join("staging").join(circuit::MODEL_NAME);
    let _ = std::fs::remove_dir_all(&staging);
    let licenses = staging.join("documentation").join("licenses");
    std::fs::create_dir_all(&licenses).map_err(|e| format!("{}: {e}", licenses.display()))?;
    copy(&root().join(circuit::MODEL_DESCRIPTION_PATH), &staging.join("modelDescription.xml"))?;
    let so = built.stage(&staging, circuit::MODEL_IDENTIFIER, FMI2_DIRS)?;
    for n in crate::licenses::notices("flutter_circuit_fmi2", windows_built)? {
        std::fs::write(licenses.join(&n.file), &n.text).map_err(|e| format!("{}: {e}", n.file))?;
    }
    let out = circuit_fmu_path();
    zip_dir(&staging, &out)?;
    eprintln!("==> wrote {}", out.display());
    crate::cross_check::circuit(&so, &out)?;
    eprintln!("==> wrote {}", crate::cross_check::dir(circuit::MODEL_NAME).display());
    Ok(())
}

/// Stages and zips the FMU of `variant`.
fn package(
    variant: &Variant,
    libraries: &Libraries,
    notices: &[crate::licenses::Notice],
) -> Result<(), String> {
    let staging = root().join("fmu-build").join("staging").join(variant.model_name);
    let _ = std::fs::remove_dir_all(&staging);
    let doc = staging.join("documentation");
    copy_documentation(&doc, notices)?;
    copy(&root().join(variant.model_description_path()), &staging.join("modelDescription.xml"))?;
    let so = libraries.stage(&staging, variant.model_identifier, FMI2_DIRS)?;
    reference_results(variant, &so, &doc.join("reference_results.csv"))?;
    let out = fmu_path_of(variant);
    std::fs::create_dir_all(out.parent().expect("has a parent")).map_err(|e| e.to_string())?;
    zip_dir(&staging, &out)?;
    eprintln!("==> wrote {}", out.display());
    crate::cross_check::harvester(variant, &doc.join("reference_results.csv"), &out)?;
    eprintln!("==> wrote {}", crate::cross_check::dir(variant.model_name).display());
    Ok(())
}

/// Stages and zips the FMI 3.0 FMU of `variant`: its FMI 3.0 model description, the
/// terminals (`terminalsAndIcons/terminalsAndIcons.xml`), the fmi3 library under `binaries/x86_64-linux` and `binaries/x86_64-windows`, the same
/// documentation and the license notices of what that library links.
fn package_fmi3(
    variant: &Variant,
    libraries: &Libraries,
    notices: &[crate::licenses::Notice],
) -> Result<(), String> {
    let name = format!("{}-fmi3", variant.model_name);
    let staging = root().join("fmu-build").join("staging").join(&name);
    let _ = std::fs::remove_dir_all(&staging);
    copy_documentation(&staging.join("documentation"), notices)?;
    copy(&root().join(variant.model_description_fmi3_path()), &staging.join("modelDescription.xml"))?;
    let terminals = staging.join("terminalsAndIcons");
    std::fs::create_dir_all(&terminals).map_err(|e| format!("{}: {e}", terminals.display()))?;
    copy(&root().join(variables::TERMINALS_PATH), &terminals.join("terminalsAndIcons.xml"))?;
    libraries.stage(&staging, variant.model_identifier, FMI3_DIRS)?;
    let out = fmi3_path_of(variant);
    zip_dir(&staging, &out)?;
    eprintln!("==> wrote {}", out.display());
    Ok(())
}

/// Fills the staged `documentation` directory: fmu-build/documentation and the
/// license notices in `licenses/`.
fn copy_documentation(doc: &Path, notices: &[crate::licenses::Notice]) -> Result<(), String> {
    let licenses = doc.join("licenses");
    std::fs::create_dir_all(&licenses).map_err(|e| format!("{}: {e}", licenses.display()))?;
    for entry in
        std::fs::read_dir(root().join("fmu-build").join("documentation")).map_err(|e| e.to_string())?
    {
        let entry = entry.map_err(|e| e.to_string())?;
        copy(&entry.path(), &doc.join(entry.file_name()))?;
    }
    for n in notices {
        std::fs::write(licenses.join(&n.file), &n.text).map_err(|e| format!("{}: {e}", n.file))?;
    }
    Ok(())
}

/// Writes the reference run of `variant` to `csv`, simulated through the FMI
/// interface of the staged library `so`; reused from target/fmu/reference/ while
/// the library and the model description are unchanged.
fn reference_results(variant: &Variant, so: &Path, csv: &Path) -> Result<(), String> {
    let mut key = std::fs::read(so).map_err(|e| format!("{}: {e}", so.display()))?;
    key.extend(variant.model_description_xml().bytes());
    let cache = target_dir().join("fmu").join("reference").join(format!(
        "{}-{:016x}.csv",
        variant.model_name,
        fnv1a64(&key)
    ));
    if !cache.exists() {
        eprintln!(
            "\n==> reference results of {} ({} s, its default experiment)",
            variant.model_name, variant.stop_time
        );
        let rows = crate::run::simulate(so, &reference_scenario(variant), None, false)?;
        std::fs::create_dir_all(cache.parent().expect("has a parent")).map_err(|e| e.to_string())?;
        crate::run::write_csv(&cache, &rows)?;
    }
    copy(&cache, csv)
}

fn copy(from: &Path, to: &Path) -> Result<(), String> {
    std::fs::copy(from, to).map(drop).map_err(|e| format!("copy {} -> {}: {e}", from.display(), to.display()))
}

/// Zips `dir` into `out` with fixed timestamps and sorted entries (reproducible).
fn zip_dir(dir: &Path, out: &Path) -> Result<(), String> {
    let mut files = Vec::new();
    collect(dir, dir, &mut files)?;
    files.sort();
    let file = std::fs::File::create(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for rel in files {
        let name = rel.to_string_lossy().replace('\\', "/");
        zip.start_file(name, options).map_err(|e| e.to_string())?;
        let bytes = std::fs::read(dir.join(&rel)).map_err(|e| e.to_string())?;
        zip.write_all(&bytes).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

fn collect(base: &Path, dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), String> {
    for entry in std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))? {
        let path = entry.map_err(|e| e.to_string())?.path();
        if path.is_dir() {
            collect(base, &path, out)?;
        } else {
            out.push(path.strip_prefix(base).expect("under base").to_path_buf());
        }
    }
    Ok(())
}

/// Unpacks the FMU into target/fmu/unpacked and returns that directory.
pub fn unpack(fmu: &Path) -> Result<PathBuf, String> {
    unpack_into(fmu, target_dir().join("fmu").join("unpacked"))
}

/// Unpacks the FMU into `dir` (emptied first) and returns it.
pub fn unpack_into(fmu: &Path, dir: PathBuf) -> Result<PathBuf, String> {
    let _ = std::fs::remove_dir_all(&dir);
    let file = std::fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| e.to_string())?;
    archive.extract(&dir).map_err(|e| e.to_string())?;
    Ok(dir)
}
