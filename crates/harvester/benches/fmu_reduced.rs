//! One communication step of the built reduced-order FMU
//! (`target/fmu/FlutterHarvester_reduced.fmu`, `cargo xtask fmu`) through its FMI 2.0
//! C interface, as a master pays it: fmi2SetReal(flow_speed), fmi2DoStep(t, 1 ms),
//! fmi2GetReal of three outputs (tip displacement, voltage, power); at 17 m/s on the
//! limit cycle (after 1 s), with the internal load R = 1 MΩ and with the rectifier and
//! storage (`circuit.kind = rectifier`); and the rectifier in a gusting wind,
//! U = 17 + sin(πt) m/s, a new flow speed at every step (the reduced model refills
//! its tables' row for it). 1000× real time is 1 µs per iteration.
//!
//! Run: `cargo xtask fmu && cargo bench -p flutter_harvester --bench fmu_reduced`.

use criterion::{Criterion, criterion_group, criterion_main};
use flutter_harvester::variables::{Variant, vr};
use fmi2_host::import::Fmu;
use fmi2_slave::types::FMI2_OK;

const H: f64 = 1e-3;

fn bench(c: &mut Criterion) {
    use fmi::traits::FmiImport;
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../target/fmu/FlutterHarvester_reduced.fmu");
    let import = fmi::import::from_path::<fmi::fmi2::import::Fmi2Import>(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (build it with `cargo xtask fmu`)", path.display()));
    let fmu = Fmu::load(&import.archive_path().join("binaries/linux64/flutter_harvester_reduced.so"))
        .expect("load");
    let guid = Variant::by_preset("reduced").unwrap().guid();
    let mut g = c.benchmark_group("fmu_reduced");
    // (label, circuit.kind, whether U = 17 + sin(πt) m/s instead of 17 m/s)
    let cases = [
        ("resistive_1MOhm_17ms_h1ms", 1, false),
        ("rectifier_17ms_h1ms", 2, false),
        ("rectifier_gusting_16to18ms_h1ms", 2, true),
    ];
    for (label, kind, gusting) in cases {
        let wind = |t: f64| if gusting { 17.0 + (std::f64::consts::PI * t).sin() } else { 17.0 };
        let mut s = fmu.instantiate(label, &guid, false).unwrap();
        s.setup_experiment(0.0, None).unwrap();
        s.set_real(&[vr("flow_speed")], &[17.0]).unwrap();
        assert_eq!(s.set_integer_raw(Some(&[vr("circuit.kind")]), Some(&[kind]), 1), FMI2_OK);
        s.enter_initialization_mode().unwrap();
        s.exit_initialization_mode().unwrap();
        // the master's clock, advanced as the FMU advances its own (t + h)
        let mut t = 0.0;
        // value references resolved once, as a master does from the modelDescription
        let flow_speed = [vr("flow_speed")];
        let outputs = [vr("tip_displacement"), vr("voltage"), vr("power")];
        let mut values = [0.0; 3];
        let mut step = |s: &mut fmi2_host::Slave<'_>| {
            s.set_real(&flow_speed, &[wind(t)]).unwrap();
            assert_eq!(s.do_step_raw(t, H, true), FMI2_OK);
            s.get_real(&outputs, &mut values).unwrap();
            t += H;
            values[1]
        };
        for _ in 0..1000 {
            step(&mut s);
        }
        g.bench_function(label, |b| b.iter(|| std::hint::black_box(step(&mut s))));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
