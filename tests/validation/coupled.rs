//! Validation of the coupled harvester's electromechanics (issue 3).

use flutter_harvester::HarvesterConfig;
use flutter_harvester::beam::damping::modes_of;
use flutter_harvester::coupled::harvester::{Harvester, StepInputs};
use flutter_harvester::coupled::monitor::WindowMonitor;
use flutter_harvester::piezo::circuit::Circuit;

/// The paper's harvester in vacuum, undamped, released from a small tip deflection.
fn free_vibration_config() -> HarvesterConfig {
    let mut c = HarvesterConfig::paper_default();
    c.fluid.density = 0.0;
    c.excitation.force = 0.0;
    c.initial.tip_deflection = 1e-4;
    c.damping = flutter_harvester::config::DampingConfig::Rayleigh { alpha: 0.0, beta: 0.0 };
    c.circuit.internal_resistance = 1e18; // no leakage: a true open circuit
    c
}

/// Frequency of the tip response over `t_end` seconds with the given load.
fn tip_frequency(load: f64) -> f64 {
    let cfg = free_vibration_config();
    let mut h = Harvester::new(&cfg).unwrap();
    let circuit = Circuit::Resistive { load, leakage: cfg.circuit.internal_resistance };
    let inputs = StepInputs { flow_speed: 0.0, circuit };
    let dt = cfg.solver.time_step;
    let mut mon = WindowMonitor::new(10.0);
    for _ in 0..8000 {
        h.step(&inputs, dt).expect("coupled::harvester step");
        let s = h.snapshot(circuit);
        mon.push(s.time, s.tip_displacement);
    }
    mon.frequency()
}

/// Open- vs short-circuit frequency shift against the single-mode relation of
/// VALIDATION-DATA.md ("Single-mode check", Erturk–Inman form):
/// ω_oc² = ω_sc² (1 + χ²/(C^S k)). Linearised at the straight beam, V_p ≈ gᵀq
/// (g = ∂V_p/∂q), the short circuit (V = 0, Q = C^S V_p) has K_sc = K₀ − C^S g gᵀ and
/// the open circuit (Q fixed) K₀; with φ the mass-normalised first short-circuit
/// mode, k = ω_sc² and χ = C^S gᵀφ, so χ²/(C^S k) = C^S (gᵀφ)²/ω_sc².
///
/// Checked: (1) the FE eigenfrequencies of K_sc and K₀ reproduce the single-mode
/// shift within 3 % (it neglects the coupling to higher modes; measured 0.3 %);
/// (2) the coupled harvester's time histories (R = 1 mΩ and 1e15 Ω, no leakage,
/// 0.8 s, tip released from 0.1 mm) oscillate at those eigenfrequencies within 5e-4
/// (measured +0.9e-4 short, +2.5e-4 open: a systematic, amplitude-independent
/// offset of the mean-crossing frequency over six periods, not yet explained), and
/// their shift has the right sign and is within 10 % of the FE shift (measured 6 %,
/// from that offset).
#[test]
fn open_vs_short_circuit_frequency_shift() {
    let cfg = free_vibration_config();
    let h = Harvester::new(&cfg).unwrap();
    let beam = h.beam();
    let patch = h.patch().expect("the paper harvester has a patch");
    let q0 = beam.reference();
    let mut g = vec![0.0; beam.dim()];
    patch.voltage_derivatives(beam, &q0, &mut g, None);
    let k0 = beam.tangent_stiffness(&q0).to_dense();
    let m = beam.mass_matrix().to_dense();
    let gv = nalgebra::DVector::from_vec(g);
    let k_sc = &k0 - patch.capacitance * &gv * gv.transpose();
    let modes = modes_of(&k_sc, &m);
    let phi = modes.shapes.column(0);
    let w_sc = modes.omega[0];
    let w_oc = modes_of(&k0, &m).omega[0];
    let shift_theory = patch.capacitance * gv.dot(&phi).powi(2) / (w_sc * w_sc);
    let shift_fe = (w_oc / w_sc).powi(2) - 1.0;

    let tau = std::f64::consts::TAU;
    let f_sc = tip_frequency(1e-3);
    let f_oc = tip_frequency(1e15);
    let shift = (f_oc / f_sc).powi(2) - 1.0;
    println!(
        "f_sc = {f_sc:.6} Hz (eigen {:.6}), f_oc = {f_oc:.6} Hz (eigen {:.6}); shift: time {shift:.5e}, \
         FE {shift_fe:.5e}, single-mode {shift_theory:.5e}",
        w_sc / tau,
        w_oc / tau
    );
    assert!(
        (shift_fe - shift_theory).abs() <= 0.03 * shift_theory,
        "piezo::patch: FE oc/sc shift {shift_fe:.5e} vs single-mode {shift_theory:.5e}"
    );
    for (f, w, what) in [(f_sc, w_sc, "short"), (f_oc, w_oc, "open")] {
        assert!(
            (f - w / tau).abs() <= 5e-4 * f,
            "coupled::system / piezo::patch: {what}-circuit frequency {f} vs eigenvalue {}",
            w / tau
        );
    }
    assert!(shift > 0.0, "piezo::patch: the open circuit must be stiffer (shift {shift})");
    assert!(
        (shift - shift_fe).abs() <= 0.1 * shift_fe,
        "coupled::system: time-domain oc/sc shift {shift:.5e} vs FE {shift_fe:.5e}"
    );
}

/// Energy balance of the electromechanical coupling in vacuum, undamped, R = 1 MΩ:
/// over 0.2 s the beam's mechanical energy lost equals the electric coupling energy
/// gained plus the Joule heat ∫ V²/R dt (trapezoidal on the step ends). Reference: the
/// energy identity of Eqs. 3, 12–13 (piezo::patch docs); a reversed sign of F_elec
/// breaks it by the exchanged energy (shown in tests/beam_coupling.rs). Tolerance 1e-4 of the
/// heat (measured 5e-6: the time discretisation of the quadrature, Δt = 1e-5 s,
/// ρ∞ = 1).
#[test]
fn electromechanical_energy_balance() {
    let mut cfg = free_vibration_config();
    cfg.initial.tip_deflection = 0.02;
    cfg.solver.time_step = 1e-5;
    cfg.solver.rho_inf = 1.0;
    cfg.circuit.internal_resistance = 4e8;
    let mut h = Harvester::new(&cfg).unwrap();
    let circuit = h.resistive(cfg.circuit.load_resistance);
    let inputs = StepInputs { flow_speed: 0.0, circuit };
    let dt = cfg.solver.time_step;
    let e0 = h.mechanical_energy() + h.electric_energy();
    let mut heat = 0.0;
    let conductance = 1.0 / cfg.circuit.load_resistance + 1.0 / cfg.circuit.internal_resistance;
    let mut p_prev = {
        let v = h.snapshot(circuit).circuit.voltage;
        conductance * v * v
    };
    for _ in 0..20000 {
        h.step(&inputs, dt).unwrap();
        let v = h.snapshot(circuit).circuit.voltage;
        let p = conductance * v * v;
        heat += 0.5 * (p + p_prev) * dt;
        p_prev = p;
    }
    let e1 = h.mechanical_energy() + h.electric_energy();
    let imbalance = (e0 - e1 - heat).abs();
    println!("E0 {e0:.6e} J, E1 {e1:.6e} J, heat {heat:.6e} J, imbalance {imbalance:.3e} J");
    assert!(heat > 0.0);
    assert!(
        imbalance <= 1e-4 * heat,
        "coupled::system: energy imbalance {imbalance:.3e} J vs Joule heat {heat:.3e} J"
    );
}

/// Regression (large-amplitude free-wake chaos): the coarse preset at 17 m/s flutters
/// to ±3.5 cm at the tip within 0.2 s. With the lattice's 0.05 Δs core in the wake's
/// convection the free wake turned chaotic at that amplitude: the lift's step-to-step
/// second difference reached 2.8× the lift's RMS and the coupling stalled at
/// t = 0.378 s (`aero.wake_core_radius`). Reference: a smooth limit cycle at ~7 Hz,
/// whose second difference over Δt = 2e-4 s is ~(ωΔt)² ≈ 1e-4 of its amplitude.
/// Tolerance: the run reaches 0.45 s and the roughness stays below 5 % of the lift's
/// RMS (measured 1.3 %). Suspect `aero::solver` (commit: wake convection) or
/// `coupled::harvester` on failure.
#[test]
fn regression_free_wake_large_amplitude_limit_cycle_runs_through() {
    let mut cfg = flutter_harvester::presets::preset("coarse").unwrap();
    cfg.fluid.flow_speed = 17.0;
    let mut h = Harvester::new(&cfg).unwrap();
    let circuit = h.resistive(cfg.circuit.load_resistance);
    let inputs = StepInputs { flow_speed: 17.0, circuit };
    let dt = cfg.solver.time_step;
    let (mut lift, mut tip_max) = (Vec::new(), 0.0f64);
    for k in 0..(0.45 / dt).round() as usize {
        h.step(&inputs, dt).unwrap_or_else(|e| panic!("coupled::harvester / aero::solver: step {k}: {e}"));
        let s = h.snapshot(circuit);
        if s.time >= 0.3 {
            lift.push(s.lift);
            tip_max = tip_max.max(s.tip_displacement.abs());
        }
    }
    let rms = |a: &[f64]| (a.iter().map(|x| x * x).sum::<f64>() / a.len() as f64).sqrt();
    let d2: Vec<f64> = lift.windows(3).map(|w| w[2] - 2.0 * w[1] + w[0]).collect();
    let rough = rms(&d2) / rms(&lift);
    println!("large amplitude: max |tip| {tip_max:.4} m over 0.3–0.45 s, lift roughness {rough:.4}");
    assert!(
        tip_max > 0.02,
        "coupled::harvester: expected a large limit cycle at 17 m/s, max |tip| {tip_max}"
    );
    assert!(rough < 0.05, "aero::solver (wake convection): lift roughness {rough} ≥ 5 % of its RMS");
}
