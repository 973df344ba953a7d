//! The reduced-order harvester (`flutter_physics::rom`, the committed
//! `data/rom_paper.json`): one simulated second at 17 m/s on its limit cycle (after
//! 1 s from rest), at the step `cargo xtask reduce` validates with (1e-4 s, 10 000
//! steps) and at 1e-3 s (one step per 1 ms communication step), with the load
//! R = 1 MΩ and with the rectifier and storage. Each sample restores the same state.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use flutter_physics::piezo::circuit::Circuit;
use flutter_physics::rom::{Reduced, RomData};

fn bench(c: &mut Criterion) {
    let data: Arc<RomData> = Arc::new(serde_json::from_str(include_str!("../data/rom_paper.json")).unwrap());
    let mut cfg = flutter_physics::presets::preset("paper").unwrap();
    cfg.fluid.flow_speed = 17.0;
    let resistive = Circuit::Resistive { load: 1e6, leakage: cfg.circuit.internal_resistance };
    let rectifier = Circuit::Rectifier { bridge: Reduced::rectifier_of(&cfg), load_on: true };
    for (name, circuit) in [("resistive", resistive), ("rectifier", rectifier)] {
        let mut rom = Reduced::new(data.clone(), &cfg).unwrap();
        for _ in 0..10_000 {
            rom.step(17.0, &circuit, 1e-4).unwrap();
        }
        let start = *rom.state();
        for h in [1e-4, 1e-3] {
            let steps = (1.0 / h) as usize;
            c.bench_function(&format!("rom_one_second_{name}_h{h:e}"), |b| {
                b.iter(|| {
                    rom.set_state(start);
                    for _ in 0..steps {
                        black_box(rom.step(17.0, &circuit, h).unwrap());
                    }
                    black_box(rom.snapshot(&circuit).tip_displacement)
                })
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
