//! Identifies the reduced model from recorded runs and compares it with others:
//! `rom_fit <dir> <preset> <ident names,…> <validation name=schedule=load;…>`.
use std::sync::Arc;

use flutter_physics::config::CircuitKind;
use flutter_physics::rom::identify::{Run, Settings, data, identify, read_csv};
use flutter_physics::rom::record::Schedule;
use flutter_physics::rom::{limit_cycle, simulate};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let dir = std::path::Path::new(&a[1]);
    let cfg = flutter_physics::presets::preset(&a[2]).unwrap();
    let traces: Vec<(String, Vec<_>)> = a[3]
        .split(',')
        .map(|n| {
            (
                n.to_string(),
                read_csv(&std::fs::read_to_string(dir.join(format!("{n}.csv"))).unwrap()).unwrap(),
            )
        })
        .collect();
    let runs: Vec<Run> = traces.iter().map(|(n, s)| Run { name: n, samples: s }).collect();
    let c_s = flutter_physics::piezo::patch::capacitance(&cfg);
    let nodes = identify(
        &runs,
        c_s,
        cfg.circuit.load_resistance,
        cfg.circuit.internal_resistance,
        cfg.excitation.duration,
        Settings::default(),
    )
    .unwrap();
    let d = Arc::new(data(nodes, &cfg));
    for n in &d.nodes {
        println!(
            "U {:5.1} m {:.3e} w {:.2} range {:.2}-{:.2} V A0 {:?} tip {:.3e},{:.3e}",
            n.flow_speed,
            n.modal_mass,
            n.reference_frequency,
            n.amplitude_range[0],
            n.amplitude_range[1],
            n.start_amplitude,
            n.tip[0],
            n.tip[1]
        );
        let g: Vec<String> = n.growth.iter().step_by(4).map(|g| format!("{g:.2}")).collect();
        let f: Vec<String> =
            n.frequency.iter().step_by(4).map(|g| format!("{:.2}", g / std::f64::consts::TAU)).collect();
        println!("   sigma {}\n   f     {}", g.join(" "), f.join(" "));
    }
    std::fs::write(dir.join("rom.json"), serde_json::to_string_pretty(&*d).unwrap()).unwrap();
    let h: f64 = std::env::var("H").ok().and_then(|v| v.parse().ok()).unwrap_or(1e-4);
    for case in a.get(4).map(|s| s.split(';').collect::<Vec<_>>()).unwrap_or_default() {
        let p: Vec<&str> = case.split('=').collect();
        let full = read_csv(&std::fs::read_to_string(dir.join(format!("{}.csv", p[0]))).unwrap()).unwrap();
        let mut c = cfg.clone();
        if p[2] == "rectifier" {
            c.circuit.kind = CircuitKind::Rectifier;
        } else {
            c.circuit.load_resistance = p[2].parse().unwrap();
        }
        let sched = Schedule::parse(p[1]).unwrap();
        let mut r = (vec![], vec![], vec![], vec![], vec![]);
        let notes = simulate(d.clone(), &c, &sched, h, |s| {
            r.0.push(s.time);
            r.1.push(s.tip_displacement);
            r.2.push(s.circuit.voltage);
            r.3.push(s.circuit.power);
            r.4.push(s.stored_energy);
        })
        .unwrap();
        let ft: Vec<f64> = full.iter().map(|s| s.t).collect();
        let lf = limit_cycle(
            &ft,
            &full.iter().map(|s| s.tip).collect::<Vec<_>>(),
            &full.iter().map(|s| s.voltage).collect::<Vec<_>>(),
            &full.iter().map(|s| s.power).collect::<Vec<_>>(),
            0.3,
        );
        let lr = limit_cycle(&r.0, &r.1, &r.2, &r.3, 0.3);
        println!("{}: notes {:?}", p[0], notes);
        if let (Some(f), Some(m)) = (lf, lr) {
            let pc = |x: f64, y: f64| 100.0 * (y / x - 1.0);
            println!(
                "  full f {:.3} tip {:.3e} V {:.3} P {:.3e} rise {:.3}\n  rom  f {:.3} tip {:.3e} V {:.3} P {:.3e} rise {:.3}\n  diff f {:+.2}% tip {:+.2}% V {:+.2}% P {:+.2}% rise {:+.1}%",
                f.frequency,
                f.rms_tip,
                f.rms_voltage,
                f.mean_power,
                f.rise_time,
                m.frequency,
                m.rms_tip,
                m.rms_voltage,
                m.mean_power,
                m.rise_time,
                pc(f.frequency, m.frequency),
                pc(f.rms_tip, m.rms_tip),
                pc(f.rms_voltage, m.rms_voltage),
                pc(f.mean_power, m.mean_power),
                pc(f.rise_time, m.rise_time)
            );
        }
        if p[2] == "rectifier" {
            println!(
                "  stored energy at end: full {:.4e} rom {:.4e}",
                full.last().unwrap().stored_energy,
                r.4.last().unwrap()
            );
        }
    }
}
