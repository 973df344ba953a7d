//! Named starting configurations: the FMU's `preset` parameter and
//! `cargo xtask run --preset`.
//!
//! A preset replaces the whole [`HarvesterConfig`] base; parameters set explicitly by
//! the importer are applied on top of it, whatever the order of the calls (see
//! [`crate::model`]). A preset does not change the start values of the FMU's inputs
//! (`flow_speed`, `load_resistance`: those are fixed in modelDescription.xml);
//! `cargo xtask run --preset` applies the preset's `fluid.flow_speed` and
//! `circuit.load_resistance` to the inputs itself.

use crate::config::HarvesterConfig;

/// The presets, with a one-line description each; the first is the default.
pub const PRESETS: &[(&str, &str)] = &[
    ("paper", "the paper's harvester, Tables 2-3, flutter run started by the §3.2 force"),
    (
        "free_vibration",
        "paper §3.1 / Fig. 8: released from a 0.04 m tip deflection in still air (prescribed wake), no starting force",
    ),
    ("coarse", "the paper's harvester on a coarse mesh and a 2e-4 s step: quick runs and tests"),
    (
        "fast",
        "the paper's harvester with 26 x 14 panels and a 2e-4 s step: limit cycle within 2 % of `paper`, ~5x cheaper",
    ),
];

/// The configuration of the preset `name`, or `None` for an unknown name.
pub fn preset(name: &str) -> Option<HarvesterConfig> {
    let mut c = HarvesterConfig::paper_default();
    match name {
        "paper" => {}
        "free_vibration" => {
            c.initial.tip_deflection = 0.04;
            c.excitation.force = 0.0;
            c.fluid.flow_speed = 0.0;
            // In still air a free wake has nothing to carry it away: its rows pile
            // up at the trailing edge, the plate sweeps through them and the step
            // fails within 0.2 s (measured, 26 × 6 panels). The shed rows are kept
            // where they were shed instead (prescribed wake: convected with the
            // free stream, here zero).
            c.aero.free_wake = false;
        }
        "coarse" => {
            c.beam.elements = 6;
            c.aero.panels_chordwise = 12;
            c.aero.panels_spanwise = 4;
            c.solver.time_step = 2.0e-4;
        }
        "fast" => {
            // Chosen by the convergence study in README ("The fast preset"): at
            // 17 m/s its limit cycle is within 0.5 % (frequency), 0.5 % (RMS tip)
            // and 1.9 % (RMS voltage) of `paper`. The spanwise count is what the
            // voltage needs (16 × 8 panels: +19 %); a 4e-4 s step is as accurate at
            // 17 m/s but loses the structural Newton at 25 m/s (t = 0.38 s; 2e-4 s
            // ran 0.6 s there), 8e-4 s already at 17 m/s. It does not reach real time on one core (≈ 30 s of
            // CPU per simulated second here); no mesh measured that does stays
            // within 5 % (12 × 4 panels, 6 elements, 4e-4 s: ≈ 1 s per second,
            // RMS voltage +25 %).
            c.aero.panels_chordwise = 26;
            c.solver.time_step = 2.0e-4;
        }
        _ => return None,
    }
    Some(c)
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
