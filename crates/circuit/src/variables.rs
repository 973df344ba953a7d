//! The one table of the circuit FMU's variables: value references, names, units,
//! bounds, causality and how each is read and written. It drives the get/set dispatch
//! of [`crate::model::Model`] and `modelDescription/FlutterCircuit.xml`
//! ([`model_description_xml`], written by `cargo xtask codegen`; a test fails when the
//! committed file is stale).
//!
//! - Parameters (`fixed`, `exact`): the patch's C^S and r (set them to the
//!   harvester's `patch_capacitance` and `circuit.internal_resistance`), the storage,
//!   the diode model, the load and the internal time step.
//! - The input `source_current` (the harvester's Norton output).
//! - Outputs (`calculated`). None depends directly on the input: the output after a
//!   step is a function of the state at its end, and backward Euler makes that state
//!   depend on the input held *over* the step, never on a value set afterwards. A
//!   master that sets `source_current` at t_n+1 and reads `terminal_voltage` before the
//!   next `fmi2DoStep` reads V_n+1 unchanged; so `dependencies=""` (no direct
//!   feedthrough, no algebraic loop with the harvester, whose `source_current` has no
//!   direct feedthrough from `terminal_voltage` either). Their initial values depend
//!   on the parameters only (V = 0, V_st = `storage.initial_voltage`).

use flutter_physics::beam::model::BeamModel;
use flutter_physics::config::{HarvesterConfig, StorageLoadKind};
use flutter_physics::piezo::patch::Patch;
use flutter_physics::piezo::rectifier::{BOLTZMANN, Diode, ELEMENTARY_CHARGE, Load};
use fmi2_slave::description::{
    self, Causality, EnumType, ModelDescription, ScalarVariable, Type, Unit, fmt_real,
};
use fmi2_slave::types::fmi2ValueReference;

/// An FMI value reference.
pub type ValueReference = fmi2ValueReference;

/// `modelName`, and the stem of the `.fmu` file.
pub const MODEL_NAME: &str = "FlutterCircuit";
/// The co-simulation `modelIdentifier`: `binaries/linux64/flutter_circuit.so` and
/// `binaries/win64/flutter_circuit.dll`.
pub const MODEL_IDENTIFIER: &str = "flutter_circuit";
/// Where the model description is committed, relative to the workspace root.
pub const MODEL_DESCRIPTION_PATH: &str = "modelDescription/FlutterCircuit.xml";
/// `DefaultExperiment`: start, stop, step \[s\].
pub const DEFAULT_EXPERIMENT: [f64; 3] = [0.0, 2.0, 1e-4];

/// The circuit's parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameters {
    /// C^S \[F\].
    pub patch_capacitance: f64,
    /// r \[Ω\].
    pub internal_resistance: f64,
    /// C_st \[F\].
    pub storage_capacitance: f64,
    /// V_st at the start \[V\].
    pub initial_storage_voltage: f64,
    /// I_S \[A\].
    pub saturation_current: f64,
    /// n \[-\].
    pub emission_coefficient: f64,
    /// R_p \[Ω\].
    pub parallel_resistance: f64,
    /// Junction temperature \[K\].
    pub temperature: f64,
    /// The load kind.
    pub load_kind: StorageLoadKind,
    /// R_L \[Ω\].
    pub load_resistance: f64,
    /// R_on \[Ω\].
    pub on_resistance: f64,
    /// V_on \[V\].
    pub v_on: f64,
    /// V_off \[V\].
    pub v_off: f64,
    /// Internal time step \[s\].
    pub time_step: f64,
}

/// C^S of the paper's patch (Eq. 12), from the physics' own patch model: the
/// harvester's `patch_capacitance` with every start value.
pub fn default_patch_capacitance() -> f64 {
    let c = HarvesterConfig::paper_default();
    let beam = BeamModel::new(&c.beam, &c.patch).expect("the paper's beam builds");
    Patch::from_config(&c, &beam).expect("the paper has a patch").capacitance
}

impl Default for Parameters {
    fn default() -> Self {
        let d = Diode::RB520S30;
        Self {
            patch_capacitance: default_patch_capacitance(),
            internal_resistance: HarvesterConfig::paper_default().circuit.internal_resistance,
            storage_capacitance: 10e-6,
            initial_storage_voltage: 0.0,
            saturation_current: d.saturation_current,
            emission_coefficient: d.emission_coefficient,
            parallel_resistance: d.parallel_resistance,
            temperature: 300.15,
            load_kind: StorageLoadKind::Resistive,
            load_resistance: 1e7,
            on_resistance: 1e5,
            v_on: 3.3,
            v_off: 2.5,
            time_step: 1e-5,
        }
    }
}

impl Parameters {
    /// The diode of these parameters (V_T = k T / q).
    pub fn diode(&self) -> Diode {
        Diode {
            saturation_current: self.saturation_current,
            emission_coefficient: self.emission_coefficient,
            parallel_resistance: self.parallel_resistance,
            thermal_voltage: BOLTZMANN * self.temperature / ELEMENTARY_CHARGE,
        }
    }

    /// The load of these parameters.
    pub fn load(&self) -> Load {
        match self.load_kind {
            StorageLoadKind::Resistive => Load::Resistive { resistance: self.load_resistance },
            StorageLoadKind::Threshold => {
                Load::Threshold { on_resistance: self.on_resistance, v_on: self.v_on, v_off: self.v_off }
            }
        }
    }
}

/// The input, held over a communication step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    /// i_s \[A\].
    pub source_current: f64,
}

/// The outputs at the current communication point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    /// V \[V\].
    pub terminal_voltage: f64,
    /// V_st \[V\].
    pub storage_voltage: f64,
    /// C_st V_st² / 2 \[J\].
    pub stored_energy: f64,
    /// G_L V_st² \[W\].
    pub load_power: f64,
    /// Whether the load is connected.
    pub load_on: bool,
    /// ∫ V_st i_dc dt \[J\].
    pub harvested_energy: f64,
}

/// The load kind as an enumeration.
pub static LOAD_KIND: EnumType = EnumType {
    name: "LoadKind",
    description: "what loads the storage capacitor",
    items: &[
        ("resistive", "load.resistance across the storage"),
        (
            "threshold",
            "load.on_resistance, connected above load.v_on and disconnected below load.v_off (an undervoltage lockout)",
        ),
    ],
};

/// The enumeration types of the model description.
static ENUMERATIONS: &[&EnumType] = &[&LOAD_KIND];

/// How a variable is read and written.
#[derive(Clone, Copy)]
pub enum Access {
    /// A Real parameter.
    Real(fn(&Parameters) -> f64, fn(&mut Parameters, f64)),
    /// An Enumeration parameter (1-based).
    Enum(&'static EnumType, fn(&Parameters) -> i32, fn(&mut Parameters, i32)),
    /// A Real input.
    Input(fn(&Inputs) -> f64, fn(&mut Inputs, f64)),
    /// A Real output.
    Output(fn(&Outputs) -> f64),
    /// A Boolean output.
    BooleanOutput(fn(&Outputs) -> bool),
}

/// One variable.
#[derive(Clone, Copy)]
pub struct Variable {
    /// Value reference.
    pub vr: ValueReference,
    /// Name (structured, dotted).
    pub name: &'static str,
    /// Unit, for Reals.
    pub unit: Option<&'static str>,
    /// Display unit.
    pub display_unit: Option<&'static str>,
    /// Nominal magnitude, where far from 1.
    pub nominal: Option<f64>,
    /// Inclusive bounds (Real parameters and inputs).
    pub bounds: Option<(f64, f64)>,
    /// What it is.
    pub description: &'static str,
    /// How it is read and written.
    pub access: Access,
}

macro_rules! param {
    ($vr:literal, $name:literal, $unit:expr, $display:expr, $nominal:expr, [$min:expr, $max:expr], $desc:literal, $f:ident) => {
        Variable {
            vr: $vr,
            name: $name,
            unit: $unit,
            display_unit: $display,
            nominal: $nominal,
            bounds: Some(($min, $max)),
            description: $desc,
            access: Access::Real(|p: &Parameters| p.$f, |p: &mut Parameters, v: f64| p.$f = v),
        }
    };
}
macro_rules! output {
    ($vr:literal, $name:literal, $unit:expr, $display:expr, $desc:literal, $f:ident) => {
        Variable {
            vr: $vr,
            name: $name,
            unit: $unit,
            display_unit: $display,
            nominal: None,
            bounds: None,
            description: $desc,
            access: Access::Output(|o: &Outputs| o.$f),
        }
    };
}

const V: Option<&str> = Some("V");
const OHM: Option<&str> = Some("Ohm");

/// Every variable, in the order of the model description.
pub static VARIABLES: &[Variable] = &[
    Variable {
        vr: 0,
        name: "source_current",
        unit: Some("A"),
        display_unit: Some("uA"),
        nominal: Some(1e-6),
        bounds: Some((-1.0, 1.0)),
        description: "Norton source current i_s (the harvester's source_current: mean over the step, positive out of the patch's positive terminal), held over the communication step",
        access: Access::Input(|i: &Inputs| i.source_current, |i: &mut Inputs, v: f64| i.source_current = v),
    },
    output!(
        10,
        "terminal_voltage",
        V,
        None,
        "patch terminal voltage V across C^S, r and the bridge input (the harvester's terminal_voltage input)",
        terminal_voltage
    ),
    output!(11, "storage_voltage", V, None, "storage capacitor voltage V_st", storage_voltage),
    output!(12, "stored_energy", Some("J"), Some("uJ"), "C_st V_st^2 / 2", stored_energy),
    output!(
        13,
        "load_power",
        Some("W"),
        Some("uW"),
        "power into the load, G_L V_st^2 (0 while a threshold load is off)",
        load_power
    ),
    Variable {
        vr: 14,
        name: "load_on",
        unit: None,
        display_unit: None,
        nominal: None,
        bounds: None,
        description: "whether the load is connected (always true for a resistive load); decided at the end of each internal step",
        access: Access::BooleanOutput(|o: &Outputs| o.load_on),
    },
    output!(
        15,
        "harvested_energy",
        Some("J"),
        Some("uJ"),
        "energy the bridge delivered to the storage node (storage + load) since the start, sum of h V_st i_dc",
        harvested_energy
    ),
    param!(
        100,
        "patch.capacitance",
        Some("F"),
        Some("nF"),
        Some(1e-9),
        [1e-15, 1.0],
        "patch capacitance C^S: set the harvester's patch_capacitance (start: the paper's patch, Eq. 12)",
        patch_capacitance
    ),
    param!(
        101,
        "patch.internal_resistance",
        OHM,
        Some("MOhm"),
        Some(1e8),
        [1e-3, 1e15],
        "patch leakage r across C^S: set the harvester's circuit.internal_resistance (start: Table 2)",
        internal_resistance
    ),
    param!(
        200,
        "storage.capacitance",
        Some("F"),
        Some("uF"),
        Some(1e-5),
        [1e-15, 1e3],
        "storage capacitance C_st",
        storage_capacitance
    ),
    param!(
        201,
        "storage.initial_voltage",
        V,
        None,
        None,
        [0.0, 1e3],
        "storage voltage V_st at the start",
        initial_storage_voltage
    ),
    param!(
        300,
        "diode.saturation_current",
        Some("A"),
        None,
        Some(1e-7),
        [1e-20, 1.0],
        "Shockley saturation current I_S of each bridge diode (SPICE IS; start: Nexperia RB520S30 model)",
        saturation_current
    ),
    param!(
        301,
        "diode.emission_coefficient",
        None,
        None,
        None,
        [0.5, 10.0],
        "emission coefficient n (SPICE N; start: Nexperia RB520S30 model)",
        emission_coefficient
    ),
    param!(
        302,
        "diode.parallel_resistance",
        OHM,
        Some("MOhm"),
        Some(1e8),
        [1.0, 1e300],
        "resistance across each junction (the RB520S30 model's R1; 1e300: none)",
        parallel_resistance
    ),
    param!(
        303,
        "diode.temperature",
        Some("K"),
        None,
        None,
        [1.0, 1000.0],
        "junction temperature T [K], thermal voltage V_T = k T / q (start: SPICE's TNOM, 27 degC)",
        temperature
    ),
    Variable {
        vr: 400,
        name: "load.kind",
        unit: None,
        display_unit: None,
        nominal: None,
        bounds: None,
        description: "resistive, or threshold-switched (hysteretic, like a power manager's undervoltage lockout)",
        access: Access::Enum(
            &LOAD_KIND,
            |p: &Parameters| match p.load_kind {
                StorageLoadKind::Resistive => 1,
                StorageLoadKind::Threshold => 2,
            },
            |p: &mut Parameters, v: i32| {
                p.load_kind = if v == 2 { StorageLoadKind::Threshold } else { StorageLoadKind::Resistive };
            },
        ),
    },
    param!(
        401,
        "load.resistance",
        OHM,
        Some("MOhm"),
        Some(1e6),
        [1e-3, 1e300],
        "R_L of the resistive load (1e300: none)",
        load_resistance
    ),
    param!(
        402,
        "load.on_resistance",
        OHM,
        Some("kOhm"),
        Some(1e5),
        [1e-3, 1e300],
        "R_on of the threshold load while connected",
        on_resistance
    ),
    param!(
        403,
        "load.v_on",
        V,
        None,
        None,
        [0.0, 1e3],
        "threshold load: connects when V_st rises above it",
        v_on
    ),
    param!(
        404,
        "load.v_off",
        V,
        None,
        None,
        [0.0, 1e3],
        "threshold load: disconnects when V_st falls below it (< load.v_on)",
        v_off
    ),
    param!(
        500,
        "solver.time_step",
        Some("s"),
        Some("us"),
        None,
        [1e-9, 1.0],
        "internal time step: each doStep takes ceil(h / time_step) equal backward-Euler sub-steps",
        time_step
    ),
];

/// Every unit the variables use.
pub static UNITS: &[Unit] = &[
    Unit { name: "A", base: [0, 0, 0, 1, 0], display: &[("uA", 1e6)] },
    Unit { name: "V", base: [1, 2, -3, -1, 0], display: &[] },
    Unit { name: "J", base: [1, 2, -2, 0, 0], display: &[("uJ", 1e6)] },
    Unit { name: "W", base: [1, 2, -3, 0, 0], display: &[("uW", 1e6)] },
    Unit { name: "F", base: [-1, -2, 4, 2, 0], display: &[("nF", 1e9), ("uF", 1e6)] },
    Unit { name: "Ohm", base: [1, 2, -3, -2, 0], display: &[("kOhm", 1e-3), ("MOhm", 1e-6)] },
    Unit { name: "s", base: [0, 0, 1, 0, 0], display: &[("us", 1e6)] },
    Unit { name: "K", base: [0, 0, 0, 0, 1], display: &[] },
];

/// The variable with value reference `vr`.
pub fn by_vr(vr: ValueReference) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.vr == vr)
}

/// The value reference of `name`; panics for an unknown name (for tests and tools).
pub fn vr(name: &str) -> ValueReference {
    VARIABLES.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable called {name}")).vr
}

impl Variable {
    /// Its causality.
    pub fn causality(&self) -> Causality {
        match self.access {
            Access::Input(..) => Causality::Input,
            Access::Output(..) | Access::BooleanOutput(..) => Causality::Output,
            Access::Real(..) | Access::Enum(..) => Causality::Parameter,
        }
    }

    /// Its type element, with the start value of the default parameters.
    pub fn ty(&self) -> Type {
        let p = Parameters::default();
        let (min, max) = (self.bounds.map(|b| b.0), self.bounds.map(|b| b.1));
        let real = |start| Type::Real {
            unit: self.unit,
            display_unit: self.display_unit,
            min,
            max,
            nominal: self.nominal,
            start,
        };
        match self.access {
            Access::Real(get, _) => real(Some(get(&p))),
            Access::Input(get, _) => real(Some(get(&Inputs::default()))),
            Access::Output(_) => real(None),
            Access::Enum(t, get, _) => Type::Enumeration { declared: t.name, start: Some(get(&p)) },
            Access::BooleanOutput(_) => Type::Boolean { start: None },
        }
    }
}

/// The model's GUID: a hash of everything in the table an importer relies on.
pub fn guid() -> String {
    let mut s = format!("{MODEL_NAME} {}\n", env!("CARGO_PKG_VERSION"));
    for v in VARIABLES {
        s += &format!("{} {} {:?} {:?}\n", v.vr, v.name, v.causality(), v.ty());
    }
    description::guid_of(&s)
}

/// The model description.
pub fn model_description() -> ModelDescription<'static> {
    ModelDescription {
        model_name: MODEL_NAME,
        model_identifier: MODEL_IDENTIFIER,
        guid: guid(),
        description:
            "Full-bridge Schottky rectifier, storage capacitor and load on a piezoelectric patch's Norton \
                      equivalent (C^S and r): the circuit side of FlutterHarvester's Norton port"
                .to_owned(),
        generation_tool: format!("flutter_circuit {} (cargo xtask codegen)", env!("CARGO_PKG_VERSION")),
        version: env!("CARGO_PKG_VERSION"),
        units: UNITS,
        enumerations: ENUMERATIONS,
        default_experiment: DEFAULT_EXPERIMENT,
        // The initial state is the parameters' (V = 0, V_st = storage.initial_voltage).
        initial_inputs: &[],
        variables: VARIABLES
            .iter()
            .map(|v| ScalarVariable {
                name: v.name,
                vr: v.vr,
                description: v.description,
                causality: v.causality(),
                ty: v.ty(),
                direct_dependencies: &[],
            })
            .collect(),
    }
}

/// The whole `modelDescription.xml`.
pub fn model_description_xml() -> String {
    model_description().xml()
}

/// A Real parameter or input value against its bounds: the error names the variable,
/// the value and the rule.
pub fn check_real(v: &Variable, x: f64) -> Result<(), String> {
    let (min, max) = v.bounds.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    if x.is_finite() && min <= x && x <= max {
        return Ok(());
    }
    let unit = v.unit.map(|u| format!(" {u}")).unwrap_or_default();
    Err(format!(
        "`{}` = {x}{unit}: must be a finite number in [{}, {}]",
        v.name,
        fmt_real(min),
        fmt_real(max)
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    #[test]
    fn value_references_and_names_are_unique() {
        let vrs: BTreeSet<_> = VARIABLES.iter().map(|v| v.vr).collect();
        let names: BTreeSet<_> = VARIABLES.iter().map(|v| v.name).collect();
        assert_eq!(vrs.len(), VARIABLES.len(), "duplicate value reference in circuit VARIABLES");
        assert_eq!(names.len(), VARIABLES.len(), "duplicate name in circuit VARIABLES");
    }

    #[test]
    fn start_values_lie_within_bounds() {
        let p = Parameters::default();
        for v in VARIABLES {
            if let Access::Real(get, _) = v.access {
                assert!(check_real(v, get(&p)).is_ok(), "{}: start {} out of bounds", v.name, get(&p));
            }
        }
        assert!(p.v_off < p.v_on);
    }

    #[test]
    fn setters_write_what_getters_read() {
        for v in VARIABLES {
            let mut p = Parameters::default();
            match v.access {
                Access::Real(get, set) => {
                    set(&mut p, 0.125);
                    assert_eq!(get(&p), 0.125, "{}", v.name);
                }
                Access::Enum(t, get, set) => {
                    for k in 1..=t.items.len() as i32 {
                        set(&mut p, k);
                        assert_eq!(get(&p), k, "{}", v.name);
                    }
                }
                _ => {}
            }
        }
    }

    /// The start C^S is the harvester's (Eq. 12 on the paper's patch: 0.829 nF).
    #[test]
    fn patch_capacitance_is_the_papers() {
        let c = default_patch_capacitance();
        assert!((c - 1.14e-10 * 0.016 * 0.05 / 1.1e-4).abs() < 1e-15 * c, "C^S = {c}");
    }

    #[test]
    fn model_description_is_up_to_date() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../modelDescription/FlutterCircuit.xml");
        let committed = std::fs::read_to_string(path).unwrap_or_default();
        assert!(
            committed == model_description_xml(),
            "modelDescription/FlutterCircuit.xml is stale: run `cargo xtask codegen`"
        );
    }
}
