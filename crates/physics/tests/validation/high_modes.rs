//! Issue 15, item 3: a coupled step stable without help from damping. With the
//! structural damping off, below the flutter onset, no bending mode above the flutter
//! band grows, on every preset's lattice and step, with the non-circulatory force at
//! the ring centres (`aero.added_mass_at_ring_centre`; with the default quarter chord
//! these four tests fail: 3–9 modes grow at up to +3.3 … +18 s⁻¹). The reference is the run's own
//! earlier state (a mode's energy in an early window), not a computed value; the
//! cause that the test guards and the measurements: `docs/robustness.md`, High
//! bending modes without damping.

use flutter_physics::beam::damping::bending_modes;
use flutter_physics::config::DampingConfig;
use flutter_physics::coupled::harvester::{Harvester, StepInputs};
use flutter_physics::presets::preset;

/// Flow speed \[m/s\]: below the onset of every preset (`paper`, `fast`, `medium`:
/// 13–14 m/s; `coarse`: 11–13 m/s; README, Presets).
const FLOW_SPEED: f64 = 10.5;

/// The bending modes from this index on are above the flutter band (the flutter is
/// the coalescence of the first two bending modes, 4.7 and 29.4 Hz in vacuum; the
/// third is at 82 Hz).
const FIRST_ABOVE_BAND: usize = 2;

/// A mode counts when its energy in the early window is at least this fraction of
/// the energy of all the modes above the band there: below it a mode carries no
/// measurable motion (round-off and the second-order terms of the projection).
const ENERGY_FLOOR: f64 = 1e-6;

/// The bare plate of preset `name` (no patch), undamped (α = β = 0), released from a
/// 1 mm tip deflection at [`FLOW_SPEED`], run to `late.1` with the preset's lattice
/// and step: the mean energy of each vacuum bending mode
/// ([`flutter_physics::beam::damping::Modes::energies`]) over the windows
/// `early` and `late` (steps ending in (a, b]), with the modes' frequencies \[Hz\].
fn window_energies(name: &str, early: (f64, f64), late: (f64, f64)) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut cfg = preset(name).unwrap();
    cfg.patch.length = 0.0;
    cfg.damping = DampingConfig::Rayleigh { alpha: 0.0, beta: 0.0 };
    cfg.excitation.force = 0.0;
    cfg.initial.tip_deflection = 1e-3;
    cfg.fluid.flow_speed = FLOW_SPEED;
    cfg.aero.added_mass_at_ring_centre = true;
    let mut h = Harvester::new(&cfg).unwrap();
    let beam = h.beam().clone();
    let modes = bending_modes(&beam);
    let n = beam.dim();
    let inputs = StepInputs { flow_speed: FLOW_SPEED, circuit: h.resistive(cfg.circuit.load_resistance) };
    let dt = cfg.solver.time_step;
    let (mut e_early, mut e_late) = (vec![0.0; modes.omega.len()], vec![0.0; modes.omega.len()]);
    let (mut c_early, mut c_late) = (0usize, 0usize);
    for k in 0..(late.1 / dt).round() as usize {
        h.step(&inputs, dt).unwrap_or_else(|e| panic!("{name}: step {k}: {e}"));
        let t = h.time();
        let s = &h.state().structure;
        let in_window = |w: (f64, f64)| t > w.0 + 0.5 * dt && t <= w.1 + 0.5 * dt;
        for (w, acc, count) in [(early, &mut e_early, &mut c_early), (late, &mut e_late, &mut c_late)] {
            if in_window(w) {
                for (a, e) in acc.iter_mut().zip(modes.energies(&beam, &s.q[..n], &s.v[..n])) {
                    *a += e;
                }
                *count += 1;
            }
        }
    }
    assert!(c_early > 0 && c_late > 0, "{name}: empty window");
    let mean = |v: Vec<f64>, c: usize| v.into_iter().map(|e| e / c as f64).collect();
    (modes.frequencies_hz(), mean(e_early, c_early), mean(e_late, c_late))
}

/// The check: every bending mode above the band that carries energy
/// ([`ENERGY_FLOOR`]) has no more energy in the late window than in the early one.
/// Prints each mode's growth rate σ = ln(E_late/E_early)/(2Δt_windows) [1/s].
fn assert_no_high_mode_grows(name: &str, early: (f64, f64), late: (f64, f64)) {
    let (hz, e0, e1) = window_energies(name, early, late);
    let total: f64 = e0[FIRST_ABOVE_BAND..].iter().sum();
    let span = 0.5 * (late.0 + late.1) - 0.5 * (early.0 + early.1);
    let mut growing = Vec::new();
    let mut checked = 0;
    for i in FIRST_ABOVE_BAND..hz.len() {
        if e0[i] < ENERGY_FLOOR * total {
            continue;
        }
        checked += 1;
        let sigma = (e1[i] / e0[i]).ln() / (2.0 * span);
        println!(
            "{name}: mode {} at {:7.1} Hz: E {:.3e} → {:.3e} J, σ {sigma:+.2} 1/s",
            i + 1,
            hz[i],
            e0[i],
            e1[i]
        );
        if e1[i] > e0[i] {
            growing.push(format!("mode {} ({:.0} Hz, σ = {sigma:+.2} 1/s)", i + 1, hz[i]));
        }
    }
    assert!(checked >= 3, "{name}: only {checked} modes above the band carry energy");
    assert!(
        growing.is_empty(),
        "{name}: undamped below the onset, bending modes above the flutter band grow from {early:?} s to \
         {late:?} s: {}; suspect aero::loads (where the ∂Γ/∂t pressure acts), aero::solver (∂Γ/∂t) or \
         the coupling's load at t_(n+1−α_f) (coupled::harvester)",
        growing.join(", ")
    );
}

/// `coarse` (12 × 4 panels, 6 elements, Δt = 2e-4 s). Measured: σ from −7.7 to
/// −28.6 1/s; with ρ ∂Γ/∂t at the quarter chords (before `aero::loads` applied it at
/// the ring centres) modes 3–9 grew at +1.1 to +18.4 1/s.
#[test]
fn coarse_high_modes_do_not_grow_undamped() {
    assert_no_high_mode_grows("coarse", (0.02, 0.04), (0.18, 0.2));
}

/// `fast` (12 × 14 panels, prescribed wake, lattice once per step, Δt = 5e-4 s).
/// Quarter chords: modes 3–7 grew at up to +9.2 1/s.
#[test]
fn fast_high_modes_do_not_grow_undamped() {
    assert_no_high_mode_grows("fast", (0.02, 0.04), (0.18, 0.2));
}

/// `medium` (26 × 14 panels, free wake, Δt = 2e-4 s). Measured: σ from −5.9 to
/// −22.8 1/s; quarter chords: modes 4–8 grew at up to +5.5 1/s.
#[test]
fn medium_high_modes_do_not_grow_undamped() {
    assert_no_high_mode_grows("medium", (0.02, 0.04), (0.18, 0.2));
}

/// `paper` (52 × 14 panels, free wake, Δt = 1e-4 s), on a short window (its cost:
/// 45 s of CPU). Measured: σ from −4.0 to −40 1/s; quarter chords: modes 6–9 grew
/// at up to +3.3 1/s.
#[test]
fn paper_high_modes_do_not_grow_undamped() {
    assert_no_high_mode_grows("paper", (0.02, 0.04), (0.08, 0.1));
}
