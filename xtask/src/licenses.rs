//! The FMU's `documentation/licenses/`: the license notices of every crate linked
//! into the shared library, from `cargo metadata` (the flutter_harvester library's
//! normal dependencies on this host, transitively), of the Rust standard library
//! (the toolchain's `COPYRIGHT-library.html`), and of the C runtime parts the zig
//! linker adds for the platforms the archive holds ([`RUNTIMES`], texts from the
//! pinned ziglang wheel's `lib/`).
//!
//! Each crate's notice is its own license files (`LICENSE*`, `LICENCE*`, `COPYING*`,
//! `NOTICE*`, `UNLICENSE`, and the manifest's `license-file`); a crate that ships none
//! gets its SPDX expression with the text of each license named in it, from the
//! toolchain's `share/doc/rust/licenses/<SPDX id>.txt`. A crate for which neither
//! exists fails the build: every linked crate has an entry.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

use crate::{cargo, run_output};

/// One file of `documentation/licenses/`: its name and contents.
pub struct Notice {
    pub file: String,
    pub text: Vec<u8>,
}

/// A linked crate: name, version, SPDX expression, source directory.
struct Linked {
    name: String,
    version: String,
    license: Option<String>,
    license_file: Option<String>,
    dir: PathBuf,
}

/// Which libraries a C runtime part is linked into.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum LinkedInto {
    /// The Linux libraries (x86_64-unknown-linux-gnu.2.17).
    Linux,
    /// The Windows libraries (x86_64-pc-windows-gnu).
    Windows,
    /// Both.
    Both,
}

/// A license text in zig's `lib/` directory: a whole file, or a source file's leading
/// `/* … */` comment (its license header).
#[derive(Clone, Copy, Debug)]
pub enum Text {
    File(&'static str),
    Header(&'static str),
}

/// A C runtime part zig links statically into an FMU library, besides the Rust crates.
/// What zig links was read from its linker command (`zig cc -v`, or
/// `ZIG_VERBOSE_LINK=1` under cargo-zigbuild; docs/platforms.md "License notices").
#[derive(Debug)]
pub struct Runtime {
    /// The notice's file name in `documentation/licenses/`.
    pub file: &'static str,
    /// What it is, the first line of the notice.
    pub what: &'static str,
    pub linked: LinkedInto,
    /// Its license texts under zig's `lib/`.
    pub texts: &'static [Text],
    /// Bytes only its code puts into a library (a message it can print): the test
    /// finds them in every library it is linked into; `None` when it leaves no such
    /// trace.
    #[cfg_attr(not(test), allow(dead_code, reason = "read by the test"))]
    pub marker: Option<&'static [u8]>,
}

/// The C runtime parts of the zig-linked FMU libraries.
pub const RUNTIMES: [Runtime; 4] = [
    Runtime {
        file: "zig-compiler-rt.txt",
        what: "Zig 0.15.2: compiler_rt (compiler runtime routines) and, on Windows, zigc (C library \
               functions); linked by zig into every library",
        linked: LinkedInto::Both,
        texts: &[Text::File("../LICENSE")],
        marker: None,
    },
    Runtime {
        file: "llvm-libunwind.txt",
        what: "LLVM libunwind (the unwinder of Rust panics), built by zig from lib/libunwind",
        linked: LinkedInto::Both,
        texts: &[Text::File("libunwind/LICENSE.TXT")],
        marker: Some(b"libunwind: %s - %s"),
    },
    Runtime {
        file: "glibc-libc_nonshared.txt",
        what: "GNU C Library 2.17 stub linking: libc_nonshared.a (atexit, the stat wrappers, …), \
               built by zig from lib/libc/glibc, LGPL-2.1-or-later with the linking exception of \
               its sources",
        linked: LinkedInto::Linux,
        texts: &[Text::Header("libc/glibc/stdlib/atexit.c"), Text::File("libc/glibc/LICENSES")],
        marker: None,
    },
    Runtime {
        file: "mingw-w64.txt",
        what: "mingw-w64 runtime (the DLL start-up code dllcrt2 and libmingw32), built by zig from \
               lib/libc/mingw",
        linked: LinkedInto::Windows,
        texts: &[Text::File("libc/mingw/COPYING")],
        marker: Some(b"Mingw-w64 runtime failure:"),
    },
];

/// Zig's `lib/` directory (of the ziglang wheel in target/venv).
fn zig_lib() -> Result<PathBuf, String> {
    let python = crate::build_venv()?;
    let out = run_output(
        Command::new(python).args(["-c", "import os, ziglang; print(os.path.dirname(ziglang.__file__))"]),
    )?;
    Ok(PathBuf::from(out.trim()).join("lib"))
}

/// The notice of `runtime`: its description, then its texts.
fn runtime_notice(runtime: &Runtime, lib: &Path) -> Result<String, String> {
    let mut s = format!("{}\n", runtime.what);
    for text in runtime.texts {
        let (Text::File(rel) | Text::Header(rel)) = *text;
        let path = lib.join(rel);
        let body = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let body = match text {
            Text::File(_) => body,
            Text::Header(_) => body
                .find("*/")
                .filter(|_| body.trim_start().starts_with("/*"))
                .map(|end| body[..end + 2].to_owned())
                .ok_or_else(|| format!("{}: no leading license comment", path.display()))?,
        };
        let name = Path::new(rel).file_name().and_then(|n| n.to_str()).unwrap_or(rel);
        s += &format!("\n==== {name} ====\n\n{body}\n");
    }
    Ok(s)
}

/// The notices of every crate linked into `package`'s library, of the standard
/// library, and of the C runtime parts of its Windows library when `windows` (and of
/// its Linux library: every archive holds one).
pub fn notices(package: &str, windows: bool) -> Result<Vec<Notice>, String> {
    let sysroot = PathBuf::from(run_output(Command::new("rustc").args(["--print", "sysroot"]))?.trim());
    let docs = sysroot.join("share").join("doc").join("rust");
    let mut out = Vec::new();
    for c in linked_crates(package)? {
        out.push(Notice {
            file: format!("{}-{}.txt", c.name, c.version),
            text: notice(&c, &docs)?.into_bytes(),
        });
    }
    let std_notice = docs.join("COPYRIGHT-library.html");
    let text = std::fs::read(&std_notice)
        .map_err(|e| format!("{}: {e} (the Rust standard library's notices)", std_notice.display()))?;
    out.push(Notice { file: "rust-std.html".into(), text });
    let lib = zig_lib()?;
    for r in RUNTIMES.iter().filter(|r| r.linked != LinkedInto::Windows || windows) {
        out.push(Notice { file: r.file.into(), text: runtime_notice(r, &lib)?.into_bytes() });
    }
    Ok(out)
}

/// `package` and its normal dependencies for the host, transitively (what the linker
/// puts into its library; procedural macros run in the compiler and are not linked),
/// sorted by name and version.
fn linked_crates(package: &str) -> Result<Vec<Linked>, String> {
    let host = run_output(Command::new("rustc").arg("-vV"))?
        .lines()
        .find_map(|l| l.strip_prefix("host: ").map(str::to_owned))
        .ok_or("rustc -vV names no host")?;
    let json = run_output(cargo().args(["metadata", "--format-version", "1", "--filter-platform", &host]))?;
    let meta: Value = serde_json::from_str(&json).map_err(|e| format!("cargo metadata: {e}"))?;
    let packages: BTreeMap<&str, &Value> = meta["packages"]
        .as_array()
        .ok_or("cargo metadata: no packages")?
        .iter()
        .filter_map(|p| Some((p["id"].as_str()?, p)))
        .collect();
    let nodes: BTreeMap<&str, &Value> = meta["resolve"]["nodes"]
        .as_array()
        .ok_or("cargo metadata: no resolve graph")?
        .iter()
        .filter_map(|n| Some((n["id"].as_str()?, n)))
        .collect();
    let root = packages
        .iter()
        .find(|(_, p)| p["name"] == package)
        .map(|(id, _)| *id)
        .ok_or_else(|| format!("cargo metadata: no package {package}"))?;
    let mut seen = BTreeSet::from([root]);
    let mut todo = vec![root];
    while let Some(id) = todo.pop() {
        for dep in nodes.get(id).and_then(|n| n["deps"].as_array()).into_iter().flatten() {
            let normal = dep["dep_kinds"].as_array().into_iter().flatten().any(|k| k["kind"].is_null());
            let linked = |id: &&str| normal && packages.get(id).is_some_and(|p| !is_proc_macro(p));
            if let Some(pkg) = dep["pkg"].as_str().filter(linked)
                && seen.insert(pkg)
            {
                todo.push(pkg);
            }
        }
    }
    let mut out: Vec<Linked> = seen
        .iter()
        .map(|id| {
            let p = packages[id];
            let s = |k: &str| p[k].as_str().map(str::to_owned);
            Linked {
                name: s("name").unwrap_or_default(),
                version: s("version").unwrap_or_default(),
                license: s("license"),
                license_file: s("license_file"),
                dir: Path::new(p["manifest_path"].as_str().unwrap_or_default())
                    .parent()
                    .map(Path::to_path_buf)
                    .unwrap_or_default(),
            }
        })
        .collect();
    out.sort_by(|a, b| (&a.name, &a.version).cmp(&(&b.name, &b.version)));
    Ok(out)
}

/// Whether the package is a procedural macro crate.
fn is_proc_macro(p: &Value) -> bool {
    p["targets"]
        .as_array()
        .into_iter()
        .flatten()
        .any(|t| t["kind"].as_array().into_iter().flatten().any(|k| k == "proc-macro"))
}

/// Whether `file` is a license notice by its name.
fn is_license_file(file: &str) -> bool {
    let upper = file.to_ascii_uppercase();
    ["LICENSE", "LICENCE", "COPYING", "NOTICE", "UNLICENSE"].iter().any(|p| upper.starts_with(p))
}

/// The notice of one crate: a header, then its license files, or the SPDX texts.
fn notice(c: &Linked, docs: &Path) -> Result<String, String> {
    let spdx = c.license.clone().unwrap_or_else(|| "(none declared)".into());
    let mut files: Vec<PathBuf> = std::fs::read_dir(&c.dir)
        .map_err(|e| format!("{}: {e}", c.dir.display()))?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.is_file() && p.file_name().and_then(|n| n.to_str()).is_some_and(is_license_file))
        .collect();
    if let Some(f) = &c.license_file {
        files.push(c.dir.join(f));
    }
    files.sort();
    files.dedup();
    let mut s = format!("{} {}\nlicense: {spdx}\n", c.name, c.version);
    if files.is_empty() {
        s += "The crate ships no license file; the texts of the licenses its SPDX expression names follow.\n";
        for id in spdx_ids(&spdx) {
            let path = docs.join("licenses").join(format!("{id}.txt"));
            let text = std::fs::read_to_string(&path).map_err(|e| {
                format!(
                    "{} {}: no license file and no text for {id} ({}: {e})",
                    c.name,
                    c.version,
                    path.display()
                )
            })?;
            s += &format!("\n==== {id} ====\n\n{text}");
        }
    }
    for f in &files {
        let text = std::fs::read_to_string(f).map_err(|e| format!("{}: {e}", f.display()))?;
        let name = f.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        s += &format!("\n==== {name} ====\n\n{text}");
    }
    Ok(s)
}

/// The license ids of an SPDX expression (`MIT OR Apache-2.0 WITH LLVM-exception`).
fn spdx_ids(expr: &str) -> Vec<&str> {
    expr.split(|c: char| c.is_whitespace() || c == '(' || c == ')' || c == '/')
        .filter(|t| !t.is_empty() && !["OR", "AND", "WITH"].contains(t))
        .collect()
}

#[cfg(test)]
mod tests {
    use std::io::Read;

    use super::*;

    /// Whether `needle` occurs in `data`.
    fn contains(data: &[u8], needle: &[u8]) -> bool {
        data.windows(needle.len()).any(|w| w == needle)
    }

    /// Every shipped FMU carries, in `documentation/licenses/`, the notice of each C
    /// runtime part ([`RUNTIMES`]) linked into one of its libraries (by the platform
    /// directories it holds); and each part that leaves a marker is found in every
    /// library of the platforms it is listed for and in no other, so the table says
    /// what is linked.
    #[test]
    fn shipped_archives_carry_the_notices_of_the_linked_c_runtime() {
        let mut failures = Vec::new();
        let mut windows_seen = false;
        for fmu in crate::glibc::shipped_fmus() {
            let file = std::fs::File::open(&fmu)
                .unwrap_or_else(|e| panic!("{}: {e}: build the FMUs with `cargo xtask fmu`", fmu.display()));
            let mut zip = zip::ZipArchive::new(file).expect("an FMU is a zip archive");
            let names: Vec<String> =
                zip.file_names().map(|n| n.expect("a readable entry name").into_owned()).collect();
            let libraries: Vec<&String> = names
                .iter()
                .filter(|n| n.starts_with("binaries/") && (n.ends_with(".so") || n.ends_with(".dll")))
                .collect();
            for lib in &libraries {
                let windows = lib.ends_with(".dll");
                windows_seen |= windows;
                let mut data = Vec::new();
                zip.by_name(lib).expect("listed").read_to_end(&mut data).expect("readable");
                for r in &RUNTIMES {
                    let here = match r.linked {
                        LinkedInto::Both => true,
                        LinkedInto::Linux => !windows,
                        LinkedInto::Windows => windows,
                    };
                    if let Some(marker) = r.marker
                        && contains(&data, marker) != here
                    {
                        failures.push(format!(
                            "{}!{lib}: {} is {}listed for it but its marker is {}found",
                            fmu.display(),
                            r.file,
                            if here { "" } else { "not " },
                            if here { "not " } else { "" }
                        ));
                    }
                    if !here {
                        continue;
                    }
                    let notice = format!("documentation/licenses/{}", r.file);
                    let mut text = String::new();
                    match zip.by_name(&notice) {
                        Ok(mut f) => {
                            if f.read_to_string(&mut text).is_err() {
                                failures.push(format!("{}!{notice}: not UTF-8 text", fmu.display()));
                            }
                        }
                        Err(_) => {
                            failures.push(format!("{}: no {notice} (linked into {lib})", fmu.display()))
                        }
                    }
                    let is_notice = text.starts_with(r.what) && text.len() > r.what.len() + 500;
                    if !text.is_empty() && !is_notice {
                        failures.push(format!("{}!{notice}: not the notice of {}", fmu.display(), r.file));
                    }
                }
            }
        }
        assert!(windows_seen, "no Windows library in the shipped FMUs: build them with `cargo xtask fmu`");
        assert!(failures.is_empty(), "{}", failures.join("\n"));
    }
}
