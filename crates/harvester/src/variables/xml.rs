//! `modelDescription.xml` of each FMU variant from the variables table (FMI 2.0,
//! co-simulation).

use std::io;

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, Event};

use super::{Access, BaseType, Causality, ENUMERATIONS, VARIABLES, Variant, fmt_real};

/// The log categories declared in the model description: the FMI layer's.
pub use fmi2_slave::LOG_CATEGORIES;

/// A unit of the `UnitDefinitions`: its SI base-unit exponents and the display units
/// the variables use.
#[derive(Debug)]
pub struct Unit {
    /// The unit's name (Modelica spelling: `Ohm`, `kg/m3`).
    pub name: &'static str,
    /// Exponents of kg, m, s, A.
    pub base: [i32; 4],
    /// Display units: name (Modelica spelling, `u` for micro) and factor, display value
    /// = factor × value.
    pub display: &'static [(&'static str, f64)],
}

/// Every unit the variables may use.
pub static UNITS: &[Unit] = &[
    Unit { name: "m", base: [0, 1, 0, 0], display: &[("mm", 1e3), ("um", 1e6)] },
    Unit { name: "m/s", base: [0, 1, -1, 0], display: &[] },
    Unit { name: "s", base: [0, 0, 1, 0], display: &[("ms", 1e3)] },
    Unit { name: "1/s", base: [0, 0, -1, 0], display: &[] },
    Unit { name: "Hz", base: [0, 0, -1, 0], display: &[] },
    Unit { name: "kg/m3", base: [1, -3, 0, 0], display: &[] },
    Unit { name: "Pa", base: [1, -1, -2, 0], display: &[("GPa", 1e-9)] },
    Unit { name: "N", base: [1, 1, -2, 0], display: &[("mN", 1e3)] },
    Unit { name: "J", base: [1, 2, -2, 0], display: &[("mJ", 1e3), ("uJ", 1e6)] },
    Unit { name: "W", base: [1, 2, -3, 0], display: &[("mW", 1e3), ("uW", 1e6)] },
    Unit { name: "V", base: [1, 2, -3, -1], display: &[] },
    Unit { name: "A", base: [0, 0, 0, 1], display: &[("uA", 1e6)] },
    Unit { name: "F", base: [-1, -2, 4, 2], display: &[("nF", 1e9), ("uF", 1e6)] },
    Unit { name: "Ohm", base: [1, 2, -3, -2], display: &[("kOhm", 1e-3), ("MOhm", 1e-6)] },
    Unit { name: "V/m", base: [1, 1, -3, -1], display: &[] },
    Unit { name: "F/m", base: [-1, -3, 4, 2], display: &[("pF/m", 1e12)] },
];

type W = Writer<Vec<u8>>;

fn attrs<'a>(pairs: &'a [(&'a str, String)]) -> impl Iterator<Item = (&'a str, &'a str)> {
    pairs.iter().map(|(k, v)| (*k, v.as_str()))
}

impl Variant {
    /// The whole `modelDescription.xml` of this FMU.
    pub fn model_description_xml(&self) -> String {
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
        write(&mut w, self).expect("writing to a Vec cannot fail");
        let mut s = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
        s.push('\n');
        s
    }
}

fn write(w: &mut W, variant: &Variant) -> io::Result<()> {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let top = [
        ("fmiVersion", "2.0".to_owned()),
        ("modelName", variant.model_name.to_owned()),
        ("guid", variant.guid()),
        (
            "description",
            format!(
                "Piezoelectric flutter energy harvester: nonlinear ANCF beam + 3D UVLM + piezo circuit; \
                 start values: preset {}",
                variant.preset
            ),
        ),
        ("generationTool", format!("flutter_harvester {} (cargo xtask codegen)", env!("CARGO_PKG_VERSION"))),
        ("version", env!("CARGO_PKG_VERSION").to_owned()),
        ("variableNamingConvention", "structured".to_owned()),
        ("numberOfEventIndicators", "0".to_owned()),
    ];
    w.create_element("fmiModelDescription").with_attributes(attrs(&top)).write_inner_content(|w| {
        let cs = [
            ("modelIdentifier", variant.model_identifier.to_owned()),
            ("needsExecutionTool", "false".to_owned()),
            ("canHandleVariableCommunicationStepSize", "true".to_owned()),
            ("canInterpolateInputs", "false".to_owned()),
            ("maxOutputDerivativeOrder", "0".to_owned()),
            ("canRunAsynchronuously", "false".to_owned()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".to_owned()),
            ("canNotUseMemoryManagementFunctions", "true".to_owned()),
            ("canGetAndSetFMUstate", "true".to_owned()),
            ("canSerializeFMUstate", "true".to_owned()),
            ("providesDirectionalDerivative", "false".to_owned()),
        ];
        w.create_element("CoSimulation").with_attributes(attrs(&cs)).write_empty()?;
        units(w)?;
        type_definitions(w)?;
        w.create_element("LogCategories").write_inner_content(|w| {
            for (name, description) in LOG_CATEGORIES {
                w.create_element("Category")
                    .with_attribute(("name", *name))
                    .with_attribute(("description", *description))
                    .write_empty()?;
            }
            Ok(())
        })?;
        let experiment = [
            ("startTime", "0".to_owned()),
            ("stopTime", fmt_real(variant.stop_time)),
            ("stepSize", fmt_real(variant.step_size)),
        ];
        w.create_element("DefaultExperiment").with_attributes(attrs(&experiment)).write_empty()?;
        model_variables(w, variant)?;
        model_structure(w)
    })?;
    Ok(())
}

fn units(w: &mut W) -> io::Result<()> {
    for v in VARIABLES {
        if let Some(u) = v.unit {
            assert!(UNITS.iter().any(|x| x.name == u), "unit {u} of {} missing from UNITS", v.name);
        }
    }
    let used = |u: &&Unit| VARIABLES.iter().any(|v| v.unit == Some(u.name));
    w.create_element("UnitDefinitions").write_inner_content(|w| {
        for unit in UNITS.iter().filter(used) {
            let base: Vec<(&str, String)> = ["kg", "m", "s", "A"]
                .iter()
                .zip(unit.base)
                .filter(|(_, e)| *e != 0)
                .map(|(k, e)| (*k, e.to_string()))
                .collect();
            let shown = |d: &&(&str, f64)| {
                VARIABLES.iter().any(|v| v.unit == Some(unit.name) && v.display_unit == Some(d.0))
            };
            w.create_element("Unit").with_attribute(("name", unit.name)).write_inner_content(|w| {
                w.create_element("BaseUnit").with_attributes(attrs(&base)).write_empty()?;
                for (name, factor) in unit.display.iter().filter(shown) {
                    w.create_element("DisplayUnit")
                        .with_attribute(("name", *name))
                        .with_attribute(("factor", fmt_real(*factor).as_str()))
                        .write_empty()?;
                }
                Ok(())
            })?;
        }
        Ok(())
    })?;
    Ok(())
}

fn type_definitions(w: &mut W) -> io::Result<()> {
    w.create_element("TypeDefinitions").write_inner_content(|w| {
        for t in ENUMERATIONS {
            w.create_element("SimpleType")
                .with_attribute(("name", t.name))
                .with_attribute(("description", t.description))
                .write_inner_content(|w| {
                    w.create_element("Enumeration").write_inner_content(|w| {
                        for (i, (name, description)) in t.items.iter().enumerate() {
                            w.create_element("Item")
                                .with_attribute(("name", *name))
                                .with_attribute(("value", (i + 1).to_string().as_str()))
                                .with_attribute(("description", *description))
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
                    Ok(())
                })?;
        }
        Ok(())
    })?;
    Ok(())
}

fn model_variables(w: &mut W, variant: &Variant) -> io::Result<()> {
    w.create_element("ModelVariables").write_inner_content(|w| {
        for (index, v) in VARIABLES.iter().enumerate() {
            w.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
                " index {} ",
                index + 1
            ))))?;
            let mut sv = vec![
                ("name", v.name.to_owned()),
                ("valueReference", v.vr.to_string()),
                ("description", v.description.to_owned()),
            ];
            match v.causality() {
                Causality::Parameter => sv.extend([
                    ("causality", "parameter".to_owned()),
                    ("variability", "fixed".to_owned()),
                    ("initial", "exact".to_owned()),
                ]),
                Causality::Input => {
                    sv.extend([("causality", "input".to_owned()), ("variability", "continuous".to_owned())])
                }
                Causality::Output => sv.extend([
                    ("causality", "output".to_owned()),
                    ("variability", "continuous".to_owned()),
                    ("initial", "calculated".to_owned()),
                ]),
                Causality::CalculatedParameter => sv.extend([
                    ("causality", "calculatedParameter".to_owned()),
                    ("variability", "fixed".to_owned()),
                    ("initial", "calculated".to_owned()),
                ]),
            }
            let (tag, declared) = match (v.base_type(), &v.access) {
                (_, Access::Enum(t, ..)) => ("Enumeration", Some(t.name)),
                (BaseType::Real, _) => ("Real", None),
                (BaseType::Integer, _) => ("Integer", None),
                (BaseType::Boolean, _) => ("Boolean", None),
                (BaseType::String, _) => ("String", None),
            };
            let mut ty: Vec<(&str, String)> = Vec::new();
            if let Some(d) = declared {
                ty.push(("declaredType", d.to_owned()));
            }
            if let Some(u) = v.unit {
                ty.push(("unit", u.to_owned()));
            }
            if let Some(d) = v.display_unit {
                ty.push(("displayUnit", d.to_owned()));
            }
            if tag == "Real" || tag == "Integer" {
                let fmt = |x: f64| if tag == "Integer" { format!("{}", x as i64) } else { fmt_real(x) };
                if let Some(min) = v.min {
                    ty.push(("min", fmt(min)));
                }
                if let Some(max) = v.max {
                    ty.push(("max", fmt(max)));
                }
            }
            if let Some(start) = variant.start_value(v) {
                ty.push(("start", start));
            }
            if let Some(n) = v.nominal {
                ty.push(("nominal", fmt_real(n)));
            }
            w.create_element("ScalarVariable").with_attributes(attrs(&sv)).write_inner_content(|w| {
                w.create_element(tag).with_attributes(attrs(&ty)).write_empty()?;
                Ok(())
            })?;
        }
        Ok(())
    })?;
    Ok(())
}

/// The 1-based `ScalarVariable` index of every variable.
fn index_of(name: &str) -> usize {
    VARIABLES.iter().position(|v| v.name == name).map(|i| i + 1).expect("a variable of the table")
}

/// `ModelStructure`. At a communication point an output depends only on the inputs it
/// takes directly (its `depends on` in the table: see [`Access::Output`]); in
/// initialization mode also on every parameter and on the inputs the physics is built
/// from ([`crate::model::BUILD_INPUTS`]).
fn model_structure(w: &mut W) -> io::Result<()> {
    let parameters: Vec<usize> = VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality() == Causality::Parameter)
        .map(|(i, _)| i + 1)
        .collect();
    let list = |mut indices: Vec<usize>| {
        indices.sort_unstable();
        indices.dedup();
        indices.iter().map(usize::to_string).collect::<Vec<_>>().join(" ")
    };
    // FMI 2.0 §2.2.8: the outputs with their direct feedthrough; the initial unknowns
    // (ascending index) are the outputs and the calculated parameters, which depend on
    // the parameters only.
    let unknowns: Vec<(usize, Option<String>, String)> = VARIABLES
        .iter()
        .enumerate()
        .filter_map(|(i, v)| match v.access {
            Access::Output(_, direct) => {
                let direct: Vec<usize> = direct.iter().map(|d| index_of(d)).collect();
                let mut initial = direct.clone();
                initial.extend(crate::model::BUILD_INPUTS.iter().map(|d| index_of(d)));
                initial.extend(&parameters);
                Some((i + 1, Some(list(direct)), list(initial)))
            }
            Access::Calculated(_) => Some((i + 1, None, list(parameters.clone()))),
            _ => None,
        })
        .collect();
    w.create_element("ModelStructure").write_inner_content(|w| {
        w.create_element("Outputs").write_inner_content(|w| {
            for (i, direct) in unknowns.iter().filter_map(|(i, d, _)| Some((i, d.as_ref()?))) {
                w.create_element("Unknown")
                    .with_attribute(("index", i.to_string().as_str()))
                    .with_attribute(("dependencies", direct.as_str()))
                    .write_empty()?;
            }
            Ok(())
        })?;
        w.create_element("InitialUnknowns").write_inner_content(|w| {
            for (i, _, initial) in &unknowns {
                w.create_element("Unknown")
                    .with_attribute(("index", i.to_string().as_str()))
                    .with_attribute(("dependencies", initial.as_str()))
                    .write_empty()?;
            }
            Ok(())
        })?;
        Ok(())
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::variables::generic;

    #[test]
    fn model_descriptions_are_up_to_date() {
        for variant in crate::variables::VARIANTS {
            let path = format!("{}/../../{}", env!("CARGO_MANIFEST_DIR"), variant.model_description_path());
            let committed = std::fs::read_to_string(&path).unwrap_or_default();
            assert!(
                committed == variant.model_description_xml(),
                "{} is stale: run `cargo xtask codegen`",
                variant.model_description_path()
            );
        }
    }

    #[test]
    fn the_generic_model_description_is_the_papers() {
        assert_eq!(generic().model_description_path(), "modelDescription/modelDescription.xml");
        assert!(generic().model_description_xml().contains("modelName=\"FlutterHarvester\""));
    }
}
