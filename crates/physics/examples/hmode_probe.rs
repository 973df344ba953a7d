//! Issue 15.3 probe: the bare plate (no patch) without structural damping, released
//! from a small tip deflection below the flutter onset; prints the energy of each
//! vacuum bending mode per window and its growth rate.
//!
//! `cargo run --release -p flutter_physics --example hmode_probe -- PRESET U T_END`
//! env: DT, M (chordwise panels), N (spanwise), RHO_INF, TIP (initial tip deflection),
//! PRESCRIBED or FREE (wake), PERSTEP=0|1, COUPLING (tolerance), RHO (air density),
//! WIN (window [s]), MODES (how many bending modes to print), RING (the
//! non-circulatory force at the ring centres: `aero.added_mass_at_ring_centre`).
//! Measurements: `docs/robustness.md`, High bending modes without damping.
use flutter_physics::beam::damping::bending_modes;
use flutter_physics::config::DampingConfig;
use flutter_physics::coupled::harvester::{Harvester, StepInputs};

fn env<T: std::str::FromStr>(k: &str) -> Option<T> {
    std::env::var(k).ok().and_then(|v| v.parse().ok())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let preset = args.get(1).map_or("paper", |s| s.as_str());
    let u: f64 = args.get(2).map_or(10.5, |s| s.parse().unwrap());
    let t_end: f64 = args.get(3).map_or(0.2, |s| s.parse().unwrap());
    let mut cfg = flutter_physics::presets::preset(preset).expect("preset");
    cfg.patch.length = 0.0;
    cfg.damping = DampingConfig::Rayleigh { alpha: 0.0, beta: 0.0 };
    cfg.excitation.force = 0.0;
    cfg.initial.tip_deflection = env("TIP").unwrap_or(1e-3);
    cfg.fluid.flow_speed = u;
    // RING=1: the non-circulatory force at the ring centres (the option that keeps
    // the high modes stable); without it the default quarter chord.
    cfg.aero.added_mass_at_ring_centre = std::env::var("RING").is_ok();
    if let Some(v) = env("DT") {
        cfg.solver.time_step = v;
    }
    if let Some(v) = env("M") {
        cfg.aero.panels_chordwise = v;
    }
    if let Some(v) = env("N") {
        cfg.aero.panels_spanwise = v;
    }
    if let Some(v) = env("RHO_INF") {
        cfg.solver.rho_inf = v;
    }
    if let Some(v) = env("COUPLING") {
        cfg.solver.coupling_tolerance = v;
    }
    if let Some(v) = env::<u8>("PERSTEP") {
        cfg.aero.lattice_per_step = v != 0;
    }
    if std::env::var("PRESCRIBED").is_ok() {
        cfg.aero.free_wake = false;
    }
    if std::env::var("FREE").is_ok() {
        cfg.aero.free_wake = true;
    }
    if let Some(v) = env("RHO") {
        cfg.fluid.density = v;
    }
    let dt = cfg.solver.time_step;
    let mut h = Harvester::new(&cfg).unwrap();
    let beam = h.beam().clone();
    // Vacuum bending modes at the straight reference (K₀φ = ω²Mφ).
    let bending = bending_modes(&beam);
    let nm: usize = env("MODES").unwrap_or(10).min(bending.omega.len());
    let omega = bending.omega[..nm].to_vec();
    print!("modes [Hz]:");
    for w in &omega {
        print!(" {:.1}", w / std::f64::consts::TAU);
    }
    println!("  (ωΔt:");
    for w in &omega {
        print!(" {:.3}", w * dt);
    }
    println!(")");
    let inputs = StepInputs { flow_speed: u, circuit: h.resistive(cfg.circuit.load_resistance) };
    let win: f64 = env("WIN").unwrap_or(0.02);
    let per_win = (win / dt).round() as usize;
    let steps = (t_end / dt).round() as usize;
    let mut e_acc = vec![0.0; nm];
    let mut rows: Vec<(f64, Vec<f64>)> = Vec::new();
    let t0 = std::time::Instant::now();
    let (mut sub, mut builds) = (0usize, 0usize);
    for s in 1..=steps {
        match h.step(&inputs, dt) {
            Ok(r) => {
                sub += r.sub_iterations;
                builds += r.jacobian_builds;
            }
            Err(e) => {
                println!("t = {:.4}: {e}", h.time());
                break;
            }
        }
        let st = &h.state().structure;
        let n = beam.dim();
        let e = bending.energies(&beam, &st.q[..n], &st.v[..n]);
        for (acc, ei) in e_acc.iter_mut().zip(e) {
            *acc += ei;
        }
        if s % per_win == 0 {
            rows.push((h.time(), e_acc.iter().map(|e| e / per_win as f64).collect()));
            e_acc.iter_mut().for_each(|e| *e = 0.0);
        }
    }
    println!(
        "{} steps in {:.1} s; {:.2} sub-iterations/step, {builds} Jacobian builds",
        steps,
        t0.elapsed().as_secs_f64(),
        sub as f64 / steps as f64
    );
    print!("{:>7}", "t_end");
    for w in &omega {
        print!(" {:>9.0}Hz", w / std::f64::consts::TAU);
    }
    println!();
    for (t, e) in &rows {
        print!("{t:7.3}");
        for v in e {
            print!(" {v:11.3e}");
        }
        println!();
    }
    // Growth rate σ of the amplitude (E ∝ e^{2σt}) from the log-linear fit over the
    // second half of the windows.
    let half = rows.len() / 2;
    let fit = &rows[half..];
    print!("sigma [1/s] over t ≥ {:.3}:", fit.first().map_or(0.0, |r| r.0 - win));
    for i in 0..nm {
        let (mut st, mut sy, mut stt, mut sty) = (0.0, 0.0, 0.0, 0.0);
        let c = fit.len() as f64;
        for (t, e) in fit {
            let y = e[i].max(1e-300).ln();
            st += t;
            sy += y;
            stt += t * t;
            sty += t * y;
        }
        let slope = (c * sty - st * sy) / (c * stt - st * st);
        print!(" {:+.2}", 0.5 * slope);
    }
    println!();
}
