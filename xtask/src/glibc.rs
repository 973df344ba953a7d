//! The glibc symbol versions the shipped Linux libraries need, read from their ELF
//! dynamic section tables: each undefined dynamic symbol's version requirement
//! (`.gnu.version` indexing `.gnu.version_r`), and every requirement listed in
//! `.gnu.version_r` whether a symbol uses it or not (the dynamic loader refuses a
//! library when any listed version is missing, System V gABI "Symbol Versioning",
//! LSB Core 10.7). A library needing no version newer than [`crate::fmu::GLIBC`]
//! loads on that glibc and later.

use object::Endianness;
use object::elf;
use object::read::elf::{ElfFile64, Sym};

/// A version requirement: a symbol's (`symbol` is its name) or a library-wide entry
/// of `.gnu.version_r` (`symbol` is `None`).
#[derive(Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Need {
    pub symbol: Option<String>,
    /// The version name, e.g. `GLIBC_2.34`.
    pub version: String,
}

impl std::fmt::Display for Need {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.symbol {
            Some(s) => write!(f, "{s}@{}", self.version),
            None => write!(f, "{} (listed in .gnu.version_r)", self.version),
        }
    }
}

/// Every version requirement of the 64-bit ELF shared library `data`.
pub fn needs(data: &[u8]) -> Result<Vec<Need>, String> {
    let e = |e: object::Error| e.to_string();
    let file = ElfFile64::<Endianness>::parse(data).map_err(e)?;
    let endian = file.endian();
    let sections = file.elf_section_table();
    let mut out = Vec::new();
    if let Some((mut iter, link)) = sections.gnu_verneed(endian, data).map_err(e)? {
        let strings = sections.strings(endian, data, link).map_err(e)?;
        while let Some((_, mut aux)) = iter.next().map_err(e)? {
            while let Some(a) = aux.next().map_err(e)? {
                let version = String::from_utf8_lossy(a.name(endian, strings).map_err(e)?).into_owned();
                out.push(Need { symbol: None, version });
            }
        }
    }
    let symbols = sections.symbols(endian, data, elf::SHT_DYNSYM).map_err(e)?;
    if let Some(versions) = sections.versions(endian, data).map_err(e)? {
        for (index, sym) in symbols.enumerate() {
            if !sym.is_undefined(endian) {
                continue;
            }
            if let Some(v) = versions.version(versions.version_index(endian, index)).map_err(e)? {
                let name =
                    String::from_utf8_lossy(sym.name(endian, symbols.strings()).map_err(e)?).into_owned();
                out.push(Need {
                    symbol: Some(name),
                    version: String::from_utf8_lossy(v.name()).into_owned(),
                });
            }
        }
    }
    Ok(out)
}

/// The glibc version of a version name (`GLIBC_2.34` → `[2, 34]`); `None` for other
/// names (`GLIBC_PRIVATE`, `GCC_3.0`, …).
pub fn glibc_version(name: &str) -> Option<Vec<u32>> {
    name.strip_prefix("GLIBC_")?.split('.').map(|p| p.parse().ok()).collect()
}

/// The requirements of `data` on a glibc newer than `max` (e.g. "2.17"), sorted.
pub fn newer_than(data: &[u8], max: &str) -> Result<Vec<Need>, String> {
    let max: Vec<u32> = max
        .split('.')
        .map(|p| p.parse().map_err(|_| format!("bad version {max}")))
        .collect::<Result<_, _>>()?;
    let mut out: Vec<Need> =
        needs(data)?.into_iter().filter(|n| glibc_version(&n.version).is_some_and(|v| v > max)).collect();
    // A library-wide entry is named only when no symbol names its version.
    let by_symbols: Vec<String> =
        out.iter().filter(|n| n.symbol.is_some()).map(|n| n.version.clone()).collect();
    out.retain(|n| n.symbol.is_some() || !by_symbols.contains(&n.version));
    out.sort();
    out.dedup();
    Ok(out)
}

/// The shipped FMUs (FMI 2.0 and 3.0, and the circuit FMU): beside
/// `$FLUTTER_HARVESTER_FMU` (as the other FMU tests find them) or in target/fmu.
#[cfg(test)]
pub fn shipped_fmus() -> Vec<std::path::PathBuf> {
    use std::path::PathBuf;
    let dir = std::env::var_os("FLUTTER_HARVESTER_FMU")
        .map(|p| PathBuf::from(p).parent().expect("an FMU path has a parent").to_path_buf())
        .unwrap_or_else(|| crate::target_dir().join("fmu"));
    let mut fmus: Vec<PathBuf> = flutter_harvester::variables::VARIANTS
        .iter()
        .flat_map(|v| {
            [dir.join(format!("{}.fmu", v.model_name)), dir.join(format!("{}-fmi3.fmu", v.model_name))]
        })
        .collect();
    fmus.push(dir.join(format!("{}.fmu", flutter_circuit::variables::MODEL_NAME)));
    fmus
}

#[cfg(test)]
mod tests {
    use std::io::Read;

    use super::*;
    use crate::fmu::GLIBC;

    #[test]
    fn glibc_versions_are_compared_as_numbers() {
        assert_eq!(glibc_version("GLIBC_2.2.5"), Some(vec![2, 2, 5]));
        assert!(glibc_version("GLIBC_2.34").unwrap() > vec![2, 17]);
        assert!(glibc_version("GLIBC_2.3.4").unwrap() < vec![2, 17]);
        assert_eq!(glibc_version("GLIBC_PRIVATE"), None);
    }

    /// Every `binaries/linux64/*.so` (FMI 2.0) and `binaries/x86_64-linux/*.so` (FMI 3.0)
    /// of every shipped FMU needs no glibc symbol version newer than [`GLIBC`]; a
    /// failure names each symbol and version.
    #[test]
    fn shipped_linux_libraries_need_at_most_glibc_2_17() {
        let mut failures = Vec::new();
        for fmu in shipped_fmus() {
            let file = std::fs::File::open(&fmu)
                .unwrap_or_else(|e| panic!("{}: {e}: build the FMUs with `cargo xtask fmu`", fmu.display()));
            let mut zip = zip::ZipArchive::new(file).expect("an FMU is a zip archive");
            let names: Vec<String> = zip
                .file_names()
                .map(|n| n.expect("a readable entry name").into_owned())
                .filter(|n| {
                    (n.starts_with("binaries/linux64/") || n.starts_with("binaries/x86_64-linux/"))
                        && n.ends_with(".so")
                })
                .collect();
            assert!(!names.is_empty(), "{}: no Linux library", fmu.display());
            for name in names {
                let mut data = Vec::new();
                zip.by_name(&name).expect("listed").read_to_end(&mut data).expect("readable");
                let needs = needs(&data).unwrap_or_else(|e| panic!("{}!{name}: {e}", fmu.display()));
                assert!(
                    needs.iter().any(|n| glibc_version(&n.version).is_some()),
                    "{}!{name}: no GLIBC_ version read (not a glibc-linked library?)",
                    fmu.display()
                );
                for n in newer_than(&data, GLIBC).expect("parsed above") {
                    failures.push(format!("{}!{name}: {n}", fmu.display()));
                }
            }
        }
        assert!(failures.is_empty(), "needs glibc newer than {GLIBC}:\n{}", failures.join("\n"));
    }
}
