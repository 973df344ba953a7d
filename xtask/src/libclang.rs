//! bindgen (used by the `fmi`/`fmi-sys` dev-dependencies) needs libclang. Find it, or
//! install Debian's libclang-dev when we are root on a machine with apt-get.

use std::path::{Path, PathBuf};
use std::process::Command;

fn has_libclang(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|entries| {
        entries.flatten().any(|e| {
            let name = e.file_name();
            let name = name.to_string_lossy();
            name.starts_with("libclang") && !name.starts_with("libclang-cpp") && name.contains(".so")
        })
    })
}

/// clang's own headers (stddef.h, …) next to the library: bindgen needs them too,
/// and a runtime-only libclang package lacks them.
fn has_headers(dir: &Path) -> bool {
    std::fs::read_dir(dir.join("clang"))
        .is_ok_and(|versions| versions.flatten().any(|v| v.path().join("include").join("stddef.h").exists()))
}

fn usable(dir: &Path) -> bool {
    has_libclang(dir) && has_headers(dir)
}

fn candidates() -> Vec<PathBuf> {
    let mut dirs = Vec::new();
    if let Some(p) = std::env::var_os("LIBCLANG_PATH") {
        dirs.push(PathBuf::from(p));
    }
    if let Ok(entries) = std::fs::read_dir("/usr/lib") {
        let mut llvm: Vec<PathBuf> = entries
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("llvm-")))
            .map(|p| p.join("lib"))
            .collect();
        llvm.sort();
        llvm.reverse(); // newest first
        dirs.extend(llvm);
    }
    dirs.extend(["/usr/lib64", "/usr/local/lib"].map(PathBuf::from));
    dirs
}

fn find() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("LIBCLANG_PATH").map(PathBuf::from).filter(|p| has_libclang(p)) {
        return Some(p); // the user's choice
    }
    candidates().into_iter().find(|d| usable(d))
}

/// The directory holding libclang (for `LIBCLANG_PATH`), installing it if needed.
pub fn ensure() -> Result<PathBuf, String> {
    if let Some(dir) = find() {
        eprintln!("==> libclang: {}", dir.display());
        return Ok(dir);
    }
    let root =
        Command::new("id").arg("-u").output().is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
    if !root || !Path::new("/usr/bin/apt-get").exists() {
        return Err(
            "libclang not found (bindgen needs it for the fmi dev-dependency): install libclang-dev \
                    (Debian/Ubuntu) or set LIBCLANG_PATH"
                .into(),
        );
    }
    crate::run_cmd("apt-get update", Command::new("apt-get").arg("update").arg("-q"))?;
    crate::run_cmd(
        "apt-get install libclang-dev",
        Command::new("apt-get").env("DEBIAN_FRONTEND", "noninteractive").args([
            "install",
            "-y",
            "-q",
            "--no-install-recommends",
            "libclang-dev",
        ]),
    )?;
    let dir = find().ok_or("libclang-dev installed but libclang not found")?;
    eprintln!("==> libclang: {}", dir.display());
    Ok(dir)
}
