//! Named starting configurations: the FMU's `preset` parameter and
//! `cargo xtask run --preset`.
//!
//! A preset replaces the whole [`HarvesterConfig`] base. The FMU ships one variant per
//! preset, whose start values are that preset (`flutter_harvester::variables::VARIANTS`);
//! its `preset` parameter selects another base, and parameters the importer sets to
//! values other than their start values apply on top, whatever the order of the
//! calls (`flutter_harvester::model`). The `preset` parameter does not change the
//! inputs (`flow_speed`, `load_resistance` start at the loaded FMU's values);
//! `cargo xtask run --preset` applies the preset's `fluid.flow_speed` and
//! `circuit.load_resistance` to the inputs itself.

use crate::config::{HarvesterConfig, HingeConfig};

/// The presets, with a one-line description each; the first is the default.
pub const PRESETS: &[(&str, &str)] = &[
    ("paper", "the paper's harvester, Tables 2-3, flutter run started by the §3.2 force"),
    (
        "free_vibration",
        "paper §3.1 / Fig. 8: released from a 0.04 m tip deflection in still air (prescribed wake), no starting force",
    ),
    (
        "coarse",
        "the paper's harvester on a coarse mesh and a 2e-4 s step: quick runs and tests; from 30 m/s steps are split to resolve the trailing edge's travel (runs to 40 m/s)",
    ),
    (
        "fast",
        "real time on one core: 12 x 14 panels, prescribed wake, lattice once per step, 5e-4 s; limit cycle at 17 m/s within 4 % of `paper`; from 21 m/s steps are split to resolve the trailing edge's travel (runs to 25 m/s)",
    ),
    (
        "medium",
        "26 x 14 panels, free wake, 2e-4 s: limit cycle within 2 % of `paper` at 17 m/s, runs to 25 m/s, ~5x cheaper than `paper`",
    ),
    (
        "fixed_fixed",
        "the paper's plate clamped at both ends (the wake shed from the fixed trailing edge), the patch centred where the first mode's curvature does not change sign; extensible: stretching limits the post-divergence deflection (docs/fixed_fixed.md)",
    ),
    (
        "hinged_flag",
        "a hinged flag on `coarse`'s lattice with 12 elements: stiff leading third (EA, EI x 100), a revolute joint with a torsional spring, the flexible trailing plate carrying the patch (docs/multibody.md)",
    ),
    (
        "root_hinged",
        "the paper's plate hinged at its root (a torsional spring instead of the clamp's moment) on `coarse`'s lattice with 12 elements (docs/multibody.md)",
    ),
    (
        "reduced",
        "`paper` through its reduced-order model (one identified flutter mode + the same patch and circuit, data/rom_paper.json), 1e-3 s steps: hours of simulated time",
    ),
];

/// The configuration of the preset `name`, or `None` for an unknown name.
pub fn preset(name: &str) -> Option<HarvesterConfig> {
    let mut c = HarvesterConfig::paper_default();
    match name {
        "paper" => {}
        "free_vibration" => {
            // §3.1 says "an initial deflection of 0.04 m was applied at the center
            // point". Read as a point load at s = L/2 it puts the tip at 0.097 m and
            // the second bending mode dominates the first 0.3 s (measured on `fast`,
            // docs/paper.md); the tip release keeps the first mode the paper's
            // Fig. 8 shows. `initial.deflection_position` gives the other reading.
            c.initial.tip_deflection = 0.04;
            c.excitation.force = 0.0;
            c.fluid.flow_speed = 0.0;
            // In still air a free wake has nothing to carry it away: its rows pile
            // up at the trailing edge, the plate sweeps through them and the step
            // fails within 0.2 s (measured, 26 × 6 panels, with constant wake cores;
            // `aero.wake_core_growth` now carries `coarse` and `medium` through
            // still air, not re-measured for this case). The shed rows are kept
            // where they were shed instead (prescribed wake: convected with the
            // free stream, here zero).
            c.aero.free_wake = false;
        }
        "coarse" => coarse(&mut c),
        "fast" => {
            // Chosen by the convergence study in docs/performance.md ("The fast preset"), the
            // fastest mesh measured that stays within 5 % of `paper` at 17 m/s:
            // f +3.9 %, RMS tip −1.8 %, RMS voltage +3.6 %, at 0.84 s of CPU per
            // simulated second on one core. The wake is prescribed (convected with
            // the free stream: the free wake's convection is O(rows²) and was most of
            // the cost) and the lattice's influence matrix is built once per step.
            // The spanwise count is what the voltage needs (12 × 10 panels: +6.7 %).
            // The price, measured: the onset bracket is `paper`'s (13–14 m/s) but
            // near it the limit cycle is larger (15 m/s: RMS tip 20.1 mm against
            // 16.9 mm).
            // 6e-4 s fails at 20 m/s on 16 × 14 panels; 8e-4 s at 17 m/s.
            c.aero.panels_chordwise = 12;
            c.aero.free_wake = false;
            c.aero.lattice_per_step = true;
            c.solver.time_step = 5.0e-4;
            // From 21 m/s the trailing edge moves up to 0.65 panel lengths per step
            // (7 mm at 22 m/s) and the step fails; such steps are split into 2^k
            // sub-steps (coupled::harvester, "The resolved step"). At 15–17 m/s the
            // travel stays below 0.34 panel lengths: the limit never acts there.
            c.solver.trailing_edge_travel = 0.5;
        }
        "medium" => {
            // The free-wake mesh of the convergence study: at 17 m/s within 0.5 %
            // (frequency), 0.5 % (RMS tip) and 1.9 % (RMS voltage) of `paper`; it
            // ran 0.6 s at 25 m/s. ≈ 30 s of CPU per simulated second. A 4e-4 s step
            // is as accurate at 17 m/s but loses the structural Newton at 25 m/s
            // (t = 0.38 s).
            c.aero.panels_chordwise = 26;
            c.solver.time_step = 2.0e-4;
            wake_age_cap(&mut c);
        }
        "fixed_fixed" => {
            // Clamped at both ends: the trailing edge does not move, the neutral axis
            // stretches as the plate deflects (ANCF's Green–Lagrange strain).
            // The first clamped–clamped mode ξ²(1 − ξ)² changes the sign of its
            // curvature at ξ = (1 ∓ 1/√3)/2 = 0.21 and 0.79: at the root the 0.05 m
            // patch (0.38 L) would collect curvature of both signs (its mean
            // curvature is a third of the centred patch's, which sits inside
            // [0.21, 0.79] L apart from 3 mm at each end).
            c.beam.tip = crate::config::EndCondition::Clamped;
            c.patch.offset = 0.5 * (c.beam.length - c.patch.length);
        }
        "hinged_flag" => {
            hinged_lattice(&mut c);
            // The joint at L/6: a node of 6, 12, 24 … elements (the meshes of the
            // convergence study, docs/multibody.md).
            // Measured (docs/multibody.md, in the flow): with the joint at L/3 the
            // patch stiffens most of the trailing plate and the flag does not flutter
            // below 28 m/s; at L/6 its onset is 12.85 m/s, in the paper's range, and
            // hardly depends on k_θ (1e-4 to 1e-2 N m/rad: 12.86 to 12.99 m/s).
            // k_θ = 1e-3 and × 100 are the Exudyn check's.
            c.beam.hinge = HingeConfig {
                enabled: true,
                position: c.beam.length / 6.0,
                stiffness: 1e-3,
                damping: 0.0,
                leading_stiffness_factor: 100.0,
            };
            // Flush with the trailing edge: where the limit cycle bends most (just
            // behind the joint) the patch would stiffen the plate and it decays at
            // 17 m/s; of the places that flutter the trailing edge gives the most
            // voltage.
            c.patch.offset = c.beam.length - c.patch.length;
        }
        "root_hinged" => {
            hinged_lattice(&mut c);
            // Onset 13.9 m/s with k_θ = 1e-2 N m/rad (docs/multibody.md).
            c.beam.hinge = HingeConfig {
                enabled: true,
                position: 0.0,
                stiffness: 1e-2,
                damping: 0.0,
                leading_stiffness_factor: 1.0,
            };
            // The spring's moment k_θθ is the root's only bending moment: a root patch
            // collects little (5.4 V at 17 m/s); at 5L/12 the measured voltage is
            // largest (14.8 V; 0.0433 m: 11.6 V, 0.065 m: 12.1 V).
            c.patch.offset = 5.0 * c.beam.length / 12.0;
        }
        "reduced" => {
            // The reduced-order model of `paper` (crate::rom): one RK4 step of the
            // mode per 1 ms (ωh ≈ 0.16 at 26 Hz), the circuit over the same step
            // (crate::rom, "The model"); at 17 m/s and 1 MΩ the limit cycle at 1e-3 s is
            // that of the validated 1e-4 s within 0.04 % in RMS voltage and 0.08 % in
            // mean power (rom::tests).
            c.solver.model = crate::config::PhysicsModel::Reduced;
            c.solver.time_step = 1.0e-3;
        }
        _ => return None,
    }
    Some(c)
}

/// `coarse`'s lattice, mesh and step (also the hinged presets').
fn coarse(c: &mut HarvesterConfig) {
    c.beam.elements = 6;
    c.aero.panels_chordwise = 12;
    c.aero.panels_spanwise = 4;
    c.solver.time_step = 2.0e-4;
    // Beyond 30 m/s the tip passes 50 % of the beam length and the trailing
    // edge moves more than half of this lattice's 10.8 mm panels in a step at
    // the zero crossings; the shed row then samples its path too coarsely
    // (the `fast` argument, coupled::harvester "The resolved step") and the
    // coupling failed at 40 m/s (t = 0.088 s). Split such steps: no step is
    // split at 15–25 m/s (bit-identical limit cycles), 3.7 % at 30 m/s, and
    // 40 m/s runs 1 s (docs/robustness.md, The resolved step on `coarse`).
    c.solver.trailing_edge_travel = 0.5;
    wake_age_cap(c);
}

/// The free wake's row cap on a 2e-4 s step: 200 rows, 40 ms of wake, the age that
/// `paper`'s default 400 rows hold at 1e-4 s. The cap binds only where the length rule
/// would keep more rows, below U ≈ 0.195 m / (200 × 2e-4 s) = 4.9 m/s: at 8, 15 and 20
/// m/s the runs keep at most 125, 72 and 70 rows (`coarse`; `medium` 125, 66, 68) and are
/// bit-identical to the 400-row ones. In still air, where the rows pile up at the
/// trailing edge, it is the convection's cost (∝ rows²) that the cap sets. Measured after
/// the §3.2 start at U = 0 (docs/robustness.md, "The row cap in still air"), 400 → 200
/// rows: `coarse` 156 → 43 s of CPU per simulated second, `medium` 757 → 201 s; the RMS
/// tip over 0.5–1 s 3.01 → 3.34 mm (`coarse`) and 3.36 → 3.67 mm (`medium`), +9–11 %: in
/// still air the old rows stay at the plate and take part in the damping of its free
/// motion; that motion delivers ~2.5e-7 W (against mW in a flutter limit cycle). The
/// hinged presets, on `coarse`'s lattice and step, inherit it.
fn wake_age_cap(c: &mut HarvesterConfig) {
    c.aero.max_wake_rows = 200;
}

/// The hinged presets' discretisation: `coarse`'s lattice and step, 12 elements.
/// Elements cost little next to the lattice, and at 17 m/s 6 elements put the
/// flag's RMS voltage 42 % above 12 elements' (12 → 24: −3.5 %; docs/multibody.md).
fn hinged_lattice(c: &mut HarvesterConfig) {
    coarse(c);
    c.beam.elements = 12;
}

/// The names of all presets, comma-separated (for messages).
pub fn names() -> String {
    PRESETS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_preset_exists_and_the_first_is_the_paper() {
        for (name, _) in PRESETS {
            assert!(preset(name).is_some(), "preset {name} listed but not defined");
        }
        assert_eq!(preset(PRESETS[0].0).unwrap(), HarvesterConfig::paper_default());
        assert!(preset("nope").is_none());
    }
}
