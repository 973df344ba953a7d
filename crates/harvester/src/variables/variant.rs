//! The FMUs built from the one variables table: one per preset, whose start values
//! are that preset.
//!
//! Importers such as Simulink, Dymola and OMSimulator write every start value of the
//! model description before initialization (the FMI implementers' guide tells them
//! to). A configuration must therefore not depend on which parameters an importer
//! happened to set: each preset ships as its own FMU ([`VARIANTS`]), the same shared
//! library under the variant's `modelIdentifier`, and `fmi2Instantiate` tells the
//! variants apart by their GUIDs ([`Variant::by_guid`]).
//!
//! The `preset` parameter stays, for importers that set only what they change (fmpy's
//! `start_values`), under one rule ([`crate::model`]): a parameter written with exactly
//! its start value in this FMU's model description is not an override, so the
//! selected preset's value applies; any other value overrides it, in any order.

use super::{Access, Parameters, VARIABLES, Variable, fmt_real};
use crate::model::Inputs;

/// One FMU: the preset whose values are its start values, its names and its default
/// experiment.
#[derive(Debug, PartialEq)]
pub struct Variant {
    /// The preset ([`flutter_physics::presets`]) whose values are the start values.
    pub preset: &'static str,
    /// `modelName`, and the stem of the `.fmu` file.
    pub model_name: &'static str,
    /// The co-simulation `modelIdentifier`: the shared library is
    /// `binaries/linux64/<model_identifier>.so` and `binaries/win64/<model_identifier>.dll`.
    pub model_identifier: &'static str,
    /// `DefaultExperiment/@stopTime` \[s\]: a run of a few seconds (see [`VARIANTS`]).
    pub stop_time: f64,
    /// `DefaultExperiment/@stepSize` \[s\]: the communication step.
    pub step_size: f64,
}

/// Every FMU `cargo xtask fmu` builds, one per preset; the first is the generic one
/// (`FlutterHarvester.fmu`, the paper's configuration).
///
/// The stop times keep each default experiment to a few seconds of CPU. Measured with
/// fmpy's `simulate_fmu` on the default experiments (2 cores shared with other jobs):
/// `paper` 5.8 s of CPU for 0.02 s, `free_vibration` (the paper's lattice, released
/// from the static deflection) 11.9 s for 0.05 s, `coarse` 3.6 s for 0.5 s, `fast` 2.7 s
/// for 2 s, `medium` 4.8 s for 0.1 s, `fixed_fixed` (the paper's lattice) as `paper`;
/// `hinged_flag` and `root_hinged` (`coarse`'s lattice, 12 elements) 3.6 s each for 0.5 s
/// at 15 m/s (measured with `examples/flutter_probe`, the same physics without fmpy);
/// `reduced` 0.05 s for 4 s (its reference CSV for the cross-check stays under its 1 MB
/// limit: 5 s did not).
pub static VARIANTS: &[Variant] = &[
    Variant {
        preset: "paper",
        model_name: "FlutterHarvester",
        model_identifier: "flutter_harvester",
        stop_time: 0.02,
        step_size: 1e-3,
    },
    Variant {
        preset: "free_vibration",
        model_name: "FlutterHarvester_free_vibration",
        model_identifier: "flutter_harvester_free_vibration",
        stop_time: 0.02,
        step_size: 1e-3,
    },
    Variant {
        preset: "coarse",
        model_name: "FlutterHarvester_coarse",
        model_identifier: "flutter_harvester_coarse",
        stop_time: 0.5,
        step_size: 1e-3,
    },
    Variant {
        preset: "fast",
        model_name: "FlutterHarvester_fast",
        model_identifier: "flutter_harvester_fast",
        stop_time: 2.0,
        step_size: 1e-3,
    },
    Variant {
        preset: "medium",
        model_name: "FlutterHarvester_medium",
        model_identifier: "flutter_harvester_medium",
        stop_time: 0.1,
        step_size: 1e-3,
    },
    Variant {
        preset: "fixed_fixed",
        model_name: "FlutterHarvester_fixed_fixed",
        model_identifier: "flutter_harvester_fixed_fixed",
        stop_time: 0.02,
        step_size: 1e-3,
    },
    Variant {
        preset: "hinged_flag",
        model_name: "FlutterHarvester_hinged_flag",
        model_identifier: "flutter_harvester_hinged_flag",
        stop_time: 0.5,
        step_size: 1e-3,
    },
    Variant {
        preset: "root_hinged",
        model_name: "FlutterHarvester_root_hinged",
        model_identifier: "flutter_harvester_root_hinged",
        stop_time: 0.5,
        step_size: 1e-3,
    },
    Variant {
        preset: "reduced",
        model_name: "FlutterHarvester_reduced",
        model_identifier: "flutter_harvester_reduced",
        stop_time: 4.0,
        step_size: 1e-3,
    },
];

/// The generic FMU (`FlutterHarvester.fmu`): the paper's start values.
pub fn generic() -> &'static Variant {
    &VARIANTS[0]
}

impl Variant {
    /// The variant whose model description has the GUID `guid`.
    pub fn by_guid(guid: &str) -> Option<&'static Variant> {
        VARIANTS.iter().find(|v| v.guid() == guid)
    }

    /// The variant of the preset `name`.
    pub fn by_preset(name: &str) -> Option<&'static Variant> {
        VARIANTS.iter().find(|v| v.preset == name)
    }

    /// The start values of the parameters.
    pub fn parameters(&self) -> Parameters {
        Parameters::from_preset(self.preset).expect("every variant's preset exists (tested)")
    }

    /// The start values of the inputs: the preset's `fluid.flow_speed` and
    /// `circuit.load_resistance`, 0 V.
    pub fn inputs(&self) -> Inputs {
        Inputs::from_config(&self.parameters().config)
    }

    /// The start value of `v` as written to the XML (`None` for outputs and calculated
    /// parameters). Reals in the shortest form that parses back to the same `f64`.
    pub fn start_value(&self, v: &Variable) -> Option<String> {
        let p = self.parameters();
        let i = self.inputs();
        Some(match v.access {
            Access::Real(get, _) => fmt_real(get(&p)),
            Access::Integer(get, _) | Access::Enum(_, get, _) => get(&p).to_string(),
            Access::Boolean(get, _) => get(&p).to_string(),
            Access::Preset => p.preset.clone(),
            Access::Input(get, _) => fmt_real(get(&i)),
            Access::Output(..) | Access::Calculated(..) => return None,
        })
    }

    /// The variant's GUID: a hash of its names and of everything in the variables
    /// table that an importer relies on (start values and dependencies included), so
    /// it changes exactly when the interface changes, and no two variants share it.
    pub fn guid(&self) -> String {
        let mut s = format!("{} {} {}\n", self.model_name, self.model_identifier, env!("CARGO_PKG_VERSION"));
        for v in VARIABLES {
            let depends = match v.access {
                Access::Output(_, d) => d,
                _ => &[],
            };
            s += &format!(
                "{} {} {:?} {:?} {:?} {:?} {:?} {:?} {depends:?}\n",
                v.vr,
                v.name,
                v.base_type(),
                v.causality(),
                v.unit,
                v.min,
                v.max,
                self.start_value(v)
            );
        }
        fmi2_slave::description::guid_of(&s)
    }

    /// The path of the committed FMI 3.0 model description, relative to the workspace
    /// root: `modelDescription/fmi3/<model name>.xml`.
    pub fn model_description_fmi3_path(&self) -> String {
        format!("modelDescription/fmi3/{}.xml", self.model_name)
    }

    /// The path of the committed model description, relative to the workspace root.
    pub fn model_description_path(&self) -> String {
        if self == generic() {
            "modelDescription/modelDescription.xml".to_owned()
        } else {
            format!("modelDescription/{}.xml", self.model_name)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    #[test]
    fn one_variant_per_preset_with_distinct_names_and_guids() {
        let presets: Vec<&str> = flutter_physics::presets::PRESETS.iter().map(|(n, _)| *n).collect();
        let variants: Vec<&str> = VARIANTS.iter().map(|v| v.preset).collect();
        assert_eq!(variants, presets, "one FMU variant per preset, in the order of presets::PRESETS");
        assert_eq!(generic().preset, flutter_physics::presets::PRESETS[0].0);
        for v in VARIANTS {
            let suffix = if v == generic() { String::new() } else { format!("_{}", v.preset) };
            assert_eq!(v.model_name, format!("FlutterHarvester{suffix}"));
            assert_eq!(v.model_identifier, format!("flutter_harvester{suffix}"));
            assert!(v.model_identifier.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'));
            assert_eq!(Variant::by_guid(&v.guid()), Some(v));
            assert_eq!(Variant::by_preset(v.preset), Some(v));
        }
        let guids: BTreeSet<String> = VARIANTS.iter().map(Variant::guid).collect();
        assert_eq!(guids.len(), VARIANTS.len(), "two variants share a GUID");
    }

    #[test]
    fn start_values_parse_back_to_the_values_exactly() {
        for variant in VARIANTS {
            let p = variant.parameters();
            let i = variant.inputs();
            for v in VARIABLES {
                let start = variant.start_value(v);
                let back = |s: &Option<String>| s.as_deref().unwrap().parse::<f64>().unwrap().to_bits();
                match v.access {
                    Access::Real(get, _) => assert_eq!(back(&start), get(&p).to_bits(), "{}", v.name),
                    Access::Input(get, _) => assert_eq!(back(&start), get(&i).to_bits(), "{}", v.name),
                    _ => {}
                }
            }
        }
    }

    #[test]
    fn guid_is_stable_and_braced() {
        let g = generic().guid();
        assert_eq!(g, generic().guid());
        assert_eq!(g.len(), 38, "{g}");
        assert!(g.starts_with('{') && g.ends_with('}'));
    }
}
