//! The symbols the FMU libraries export: exactly the C functions of their FMI version
//! (FMI 2.0 §2.1 and FMI 3.0 §2.3: every function of the standard's headers, all
//! interface types; the ones this co-simulation FMU does not provide answer with an
//! error), nothing else: no Rust symbol, no C runtime symbol.
//!
//! - Windows: the module-definition files [`FMI2_DEF`] and [`FMI3_DEF`] (written by
//!   `cargo xtask codegen` from the lists below), which the thin cdylib crates' build
//!   scripts pass to the linker. rustc writes such a file itself (`list.def`), but
//!   cargo-zigbuild 0.24 drops it from the link line, and without one the MinGW linker
//!   exports every symbol (4516 in the FMI 2.0 DLL, most of them mangled Rust names).
//! - Linux: the version scripts `fmu-build/exports*.map` (`fmi2*`, `fmi3*`).
//!
//! The test reads the ELF dynamic symbol table's defined global symbols of each `.so`
//! and the PE export table of each `.dll` of the shipped archives (`object`'s
//! `Object::exports`).

/// The 44 functions of `fmi2Functions.h` (FMI 2.0.x, common, model exchange and
/// co-simulation), sorted.
pub const FMI2_FUNCTIONS: [&str; 44] = [
    "fmi2CancelStep",
    "fmi2CompletedIntegratorStep",
    "fmi2DeSerializeFMUstate",
    "fmi2DoStep",
    "fmi2EnterContinuousTimeMode",
    "fmi2EnterEventMode",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2FreeFMUstate",
    "fmi2FreeInstance",
    "fmi2GetBoolean",
    "fmi2GetBooleanStatus",
    "fmi2GetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetDirectionalDerivative",
    "fmi2GetEventIndicators",
    "fmi2GetFMUstate",
    "fmi2GetInteger",
    "fmi2GetIntegerStatus",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2GetReal",
    "fmi2GetRealOutputDerivatives",
    "fmi2GetRealStatus",
    "fmi2GetStatus",
    "fmi2GetString",
    "fmi2GetStringStatus",
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2Instantiate",
    "fmi2NewDiscreteStates",
    "fmi2Reset",
    "fmi2SerializeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SetBoolean",
    "fmi2SetContinuousStates",
    "fmi2SetDebugLogging",
    "fmi2SetFMUstate",
    "fmi2SetInteger",
    "fmi2SetReal",
    "fmi2SetRealInputDerivatives",
    "fmi2SetString",
    "fmi2SetTime",
    "fmi2SetupExperiment",
    "fmi2Terminate",
];

/// The 75 functions of `fmi3Functions.h` (FMI 3.0.x, common, model exchange,
/// co-simulation and scheduled execution), sorted.
pub const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3ActivateModelPartition",
    "fmi3CompletedIntegratorStep",
    "fmi3DeserializeFMUState",
    "fmi3DoStep",
    "fmi3EnterConfigurationMode",
    "fmi3EnterContinuousTimeMode",
    "fmi3EnterEventMode",
    "fmi3EnterInitializationMode",
    "fmi3EnterStepMode",
    "fmi3EvaluateDiscreteStates",
    "fmi3ExitConfigurationMode",
    "fmi3ExitInitializationMode",
    "fmi3FreeFMUState",
    "fmi3FreeInstance",
    "fmi3GetAdjointDerivative",
    "fmi3GetBinary",
    "fmi3GetBoolean",
    "fmi3GetClock",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetContinuousStates",
    "fmi3GetDirectionalDerivative",
    "fmi3GetEventIndicators",
    "fmi3GetFMUState",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt16",
    "fmi3GetInt32",
    "fmi3GetInt64",
    "fmi3GetInt8",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetOutputDerivatives",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3GetString",
    "fmi3GetUInt16",
    "fmi3GetUInt32",
    "fmi3GetUInt64",
    "fmi3GetUInt8",
    "fmi3GetVariableDependencies",
    "fmi3GetVersion",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateScheduledExecution",
    "fmi3Reset",
    "fmi3SerializeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SetBinary",
    "fmi3SetBoolean",
    "fmi3SetClock",
    "fmi3SetContinuousStates",
    "fmi3SetDebugLogging",
    "fmi3SetFMUState",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt16",
    "fmi3SetInt32",
    "fmi3SetInt64",
    "fmi3SetInt8",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3SetString",
    "fmi3SetTime",
    "fmi3SetUInt16",
    "fmi3SetUInt32",
    "fmi3SetUInt64",
    "fmi3SetUInt8",
    "fmi3Terminate",
    "fmi3UpdateDiscreteStates",
];

/// The module-definition file of the FMI 2.0 libraries (Windows).
pub const FMI2_DEF: &str = "fmu-build/exports-fmi2.def";
/// The module-definition file of the FMI 3.0 library (Windows).
pub const FMI3_DEF: &str = "fmu-build/exports-fmi3.def";

/// The module-definition files and their text: an `EXPORTS` section naming each
/// function (no `LIBRARY` line: one DLL ships under several model identifiers).
pub fn def_files() -> Vec<(String, String)> {
    let def = |functions: &[&str]| {
        let mut s = String::from(
            "; Written by `cargo xtask codegen` (xtask/src/exports.rs): the exports of the FMU's\n\
             ; Windows DLL, passed to the linker by the cdylib crate's build.rs.\nEXPORTS\n",
        );
        for f in functions {
            s += &format!("    {f}\n");
        }
        s
    };
    vec![(FMI2_DEF.to_owned(), def(&FMI2_FUNCTIONS)), (FMI3_DEF.to_owned(), def(&FMI3_FUNCTIONS))]
}

/// The names the shared library `data` (ELF or PE) exports, sorted.
#[cfg(test)]
pub fn exported(data: &[u8]) -> Result<Vec<String>, String> {
    use object::Object;
    let file = object::File::parse(data).map_err(|e| e.to_string())?;
    let mut names: Vec<String> = file
        .exports()
        .map_err(|e| e.to_string())?
        .iter()
        .map(|e| String::from_utf8_lossy(e.name()).into_owned())
        .collect();
    names.sort();
    Ok(names)
}

#[cfg(test)]
mod tests {
    use std::io::Read;

    use super::*;

    /// Every library of every shipped FMU (FMI 2.0: `binaries/linux64`, `win64`; FMI
    /// 3.0: `binaries/x86_64-linux`, `x86_64-windows`) exports exactly the functions
    /// of its FMI version; a failure names what is missing and what is extra.
    #[test]
    fn shipped_libraries_export_exactly_the_fmi_functions() {
        let mut failures = Vec::new();
        let mut checked = Vec::new();
        for fmu in crate::glibc::shipped_fmus() {
            let file = std::fs::File::open(&fmu)
                .unwrap_or_else(|e| panic!("{}: {e}: build the FMUs with `cargo xtask fmu`", fmu.display()));
            let mut zip = zip::ZipArchive::new(file).expect("an FMU is a zip archive");
            let libraries: Vec<String> = zip
                .file_names()
                .map(|n| n.expect("a readable entry name").into_owned())
                .filter(|n| n.starts_with("binaries/") && (n.ends_with(".so") || n.ends_with(".dll")))
                .collect();
            let fmi3 = fmu.file_stem().is_some_and(|s| s.to_string_lossy().ends_with("-fmi3"));
            let expected: &[&str] = if fmi3 { &FMI3_FUNCTIONS } else { &FMI2_FUNCTIONS };
            for name in libraries {
                let mut data = Vec::new();
                zip.by_name(&name).expect("listed").read_to_end(&mut data).expect("readable");
                let names = exported(&data).unwrap_or_else(|e| panic!("{}!{name}: {e}", fmu.display()));
                let missing: Vec<&str> =
                    expected.iter().copied().filter(|f| !names.iter().any(|n| n == f)).collect();
                let extra: Vec<&String> = names.iter().filter(|n| !expected.contains(&n.as_str())).collect();
                if !missing.is_empty() || !extra.is_empty() {
                    let few = |v: Vec<String>| {
                        let n = v.len();
                        format!(
                            "{n}{}",
                            if n == 0 {
                                String::new()
                            } else {
                                format!(" ({}, …)", v[..n.min(5)].join(", "))
                            }
                        )
                    };
                    failures.push(format!(
                        "{}!{name}: {} exports, missing {}, extra {}",
                        fmu.display(),
                        names.len(),
                        few(missing.iter().map(|s| s.to_string()).collect()),
                        few(extra.iter().map(|s| s.to_string()).collect()),
                    ));
                }
                checked.push(name);
            }
        }
        assert!(failures.is_empty(), "exports other than the FMI functions:\n{}", failures.join("\n"));
        for platform in ["linux64/", "win64/", "x86_64-linux/", "x86_64-windows/"] {
            assert!(checked.iter().any(|n| n.contains(platform)), "no binaries/{platform} library checked");
        }
    }
}
