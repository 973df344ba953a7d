//! One communication step (`Model::do_step`, h = 1 ms) of the `fast` and `coarse`
//! presets at their 17 m/s limit cycle (after 0.5 s), through the model API the FMU's
//! fmi2DoStep calls: what a master pays per step, including the step-start
//! checkpoint that lets a discarded step leave the model at its communication
//! point. The samples continue the limit cycle (a step's work varies little over its
//! period, and criterion's samples span many periods).
//!
//! Run: `RAYON_NUM_THREADS=1 cargo bench -p flutter_harvester --bench do_step`.

use criterion::{Criterion, criterion_group, criterion_main};
use flutter_harvester::model::Model;
use flutter_harvester::variables::vr;

const H: f64 = 1e-3;

/// The model of preset `name` at `u` m/s after `t` s of 1 ms steps (threads = 1).
fn settled(name: &str, u: f64, t: f64) -> Model {
    let mut m = Model::new();
    m.set_string(vr("preset"), name).expect("preset");
    m.set_integer(vr("solver.threads"), 1).expect("threads");
    m.set_real(vr("flow_speed"), u).expect("flow speed");
    m.enter_initialization().expect("init");
    m.exit_initialization().expect("exit init");
    for _ in 0..(t / H).round() as usize {
        let t = m.time();
        m.do_step(t, H).expect("settling step");
    }
    m
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("do_step");
    g.sample_size(30);
    for (label, name) in [("fast_17ms_1ms", "fast"), ("coarse_17ms_1ms", "coarse")] {
        let mut m = settled(name, 17.0, 0.5);
        g.bench_function(label, |b| {
            b.iter(|| {
                let t = m.time();
                m.do_step(t, H).expect("step")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
