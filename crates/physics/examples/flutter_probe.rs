//! Quick probe: the paper harvester at a flow speed, printing the tip and voltage.
//!
//! Hinged harvesters (docs/multibody.md): `KTHETA`, `CTHETA`, `HPOS`, `LFACTOR` set
//! `beam.hinge.*` (and enable it), `POFF` `patch.offset`, `FORCE` the starting force
//! [N]; `GWIN` prints the tip's largest |z| in successive windows of that length after
//! the starting force and the growth rate σ \[1/s\] fitted to their logarithms from the
//! third window on (a small
//! disturbance grows above the flutter onset, decays below); `SCAN` prints, for patch
//! windows of `patch.length` starting every `SCAN` m, the RMS of ∫κ dX over the window
//! in the statistics window (V_p is proportional to it: where a patch collects most).
use flutter_physics::HarvesterConfig;
use flutter_physics::coupled::harvester::{Harvester, StepInputs};

/// With `CLEAR` set: the committed wake's smallest distance to a collocation point
/// and its largest induced speed there (`Uvlm::wake_clearance`).
fn clearance(h: &Harvester) -> String {
    if std::env::var("CLEAR").is_err() {
        return String::new();
    }
    match h.uvlm().and_then(|u| u.wake_clearance()) {
        Some((d, v)) => format!("  clear {:.3} mm  wash {:.2} m/s", 1e3 * d, v),
        None => String::new(),
    }
}

/// With `LAYER` set: the committed wake points' distances to the plate's mid-surface
/// (the beam curve sampled at 4M + 1 points): the smallest distance of a point whose
/// foot lies strictly inside the chord, its line index, the number of such points
/// within Δs/4, and the number of points that changed side since the last commit
/// (line r now is line r − 1 then).
struct Layer {
    prev: Vec<f64>,
    crossings: usize,
}

impl Layer {
    fn report(&mut self, h: &Harvester) -> String {
        if std::env::var("LAYER").is_err() {
            return String::new();
        }
        let (Some(u), Some(st)) = (h.uvlm(), h.state().aero.as_ref()) else { return String::new() };
        let beam = h.beam();
        let n = beam.dim();
        let q = &h.state().structure.q[..n];
        let c = beam.length();
        let m = u.lattice().m();
        let ds = c / m as f64;
        let pts: Vec<[f64; 2]> =
            (0..=4 * m).map(|i| beam.position(q, c * i as f64 / (4 * m) as f64)).collect();
        let corners = st.corners;
        let mut signed = vec![f64::NAN; st.lines.len()];
        let mut foot = vec![0.0; st.lines.len()];
        let (mut dmin, mut rmin, mut near) = (f64::INFINITY, 0, 0);
        for (k, p) in st.lines.iter().enumerate() {
            let (mut best, mut sd, mut interior) = (f64::INFINITY, 0.0, false);
            for i in 0..pts.len() - 1 {
                let (a, b) = (pts[i], pts[i + 1]);
                let t = [b[0] - a[0], b[1] - a[1]];
                let l2 = t[0] * t[0] + t[1] * t[1];
                let r = [p[0] - a[0], p[2] - a[1]];
                let s = ((r[0] * t[0] + r[1] * t[1]) / l2).clamp(0.0, 1.0);
                let f = [a[0] + s * t[0] - p[0], a[1] + s * t[1] - p[2]];
                let d = f[0].hypot(f[1]);
                if d < best {
                    best = d;
                    sd = (t[0] * r[1] - t[1] * r[0]) / l2.sqrt();
                    interior = !((i == 0 && s == 0.0) || (i == pts.len() - 2 && s == 1.0));
                    foot[k] = (i as f64 + s) / (4 * m) as f64;
                }
            }
            if interior {
                signed[k] = sd;
                if best < dmin {
                    dmin = best;
                    rmin = k / corners;
                }
                if best < 0.25 * ds {
                    near += 1;
                }
            }
        }
        let mut which = String::new();
        for (k, sd) in signed.iter().enumerate() {
            if k >= corners {
                let before = self.prev.get(k - corners).copied().unwrap_or(f64::NAN);
                if sd.is_finite() && before.is_finite() && sd * before < 0.0 {
                    self.crossings += 1;
                    which += &format!(
                        " [line {} s/c {:.3} {:+.2}→{:+.2} mm]",
                        k / corners,
                        foot[k],
                        1e3 * before,
                        1e3 * sd
                    );
                }
            }
        }
        self.prev = signed;
        // The committed wake segment inducing the largest speed at a collocation
        // point (singular kernel with the lattice core, as in the solve).
        let nn = corners - 1;
        let rc = u.lattice().core_radius();
        let y = u.lattice().y();
        let rows = st.wake_gamma.len() / nn;
        let g = |r: usize, j: usize| if r < rows && j < nn { st.wake_gamma[r * nn + j] } else { 0.0 };
        let mut worst = (0.0, String::new());
        let colloc: Vec<[f64; 2]> = (0..m).map(|k| beam.position(q, (k as f64 + 0.75) * ds)).collect();
        let nl = st.lines.len() / corners;
        for (k, cp) in colloc.iter().enumerate() {
            for jj in 0..nn {
                let t = [cp[0], 0.5 * (y[jj] + y[jj + 1]), cp[1]];
                let mut seg = |a: [f64; 3], b: [f64; 3], gam: f64, what: String| {
                    let r1 = [t[0] - a[0], t[1] - a[1], t[2] - a[2]];
                    let r2 = [t[0] - b[0], t[1] - b[1], t[2] - b[2]];
                    let r0 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                    let x = [
                        r1[1] * r2[2] - r1[2] * r2[1],
                        r1[2] * r2[0] - r1[0] * r2[2],
                        r1[0] * r2[1] - r1[1] * r2[0],
                    ];
                    let x2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
                    let n1 = (r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]).sqrt();
                    let n2 = (r2[0] * r2[0] + r2[1] * r2[1] + r2[2] * r2[2]).sqrt();
                    let l2 = r0[0] * r0[0] + r0[1] * r0[1] + r0[2] * r0[2];
                    let f = (r0[0] * (r1[0] / n1 - r2[0] / n2)
                        + r0[1] * (r1[1] / n1 - r2[1] / n2)
                        + r0[2] * (r1[2] / n1 - r2[2] / n2))
                        / (x2 * x2 + (l2 * rc * rc).powi(2)).sqrt();
                    let v = (gam / (4.0 * std::f64::consts::PI) * f * x2.sqrt()).abs();
                    let h = (x2 / l2).sqrt();
                    if v > worst.0 {
                        worst = (
                            v,
                            format!(
                                "{what} Γ {gam:+.3} h {:.2} mm len {:.1} mm colloc {k}",
                                1e3 * h,
                                1e3 * l2.sqrt()
                            ),
                        );
                    }
                };
                for r in 0..nl {
                    for j in 0..nn {
                        let up = if r == 0 { 0.0 } else { g(r - 1, j) };
                        seg(
                            st.lines[r * corners + j],
                            st.lines[r * corners + j + 1],
                            g(r, j) - up,
                            format!("span r{r} j{j}"),
                        );
                    }
                    if r + 1 < nl {
                        for j in 0..=nn {
                            let left = if j > 0 { g(r, j - 1) } else { 0.0 };
                            seg(
                                st.lines[r * corners + j],
                                st.lines[(r + 1) * corners + j],
                                left - g(r, j),
                                format!("stream r{r} j{j}"),
                            );
                        }
                    }
                }
            }
        }
        format!(
            "  layer {:.3} mm (line {rmin}) near {near} crossed {}  worst {:.0} m/s {}{which}",
            1e3 * dmin,
            self.crossings,
            worst.0,
            worst.1
        )
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let u: f64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(15.0);
    let t_end: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(0.3);
    let mut cfg = match std::env::var("PRESET") {
        Ok(p) => flutter_physics::presets::preset(&p).expect("unknown preset"),
        Err(_) => HarvesterConfig::paper_default(),
    };
    if let Some(m) = args.get(3) {
        cfg.aero.panels_chordwise = m.parse().unwrap();
    }
    if let Some(nn) = args.get(4) {
        cfg.aero.panels_spanwise = nn.parse().unwrap();
    }
    if let Some(dt) = args.get(5) {
        cfg.solver.time_step = dt.parse().unwrap();
    }
    cfg.fluid.flow_speed = u;
    if let Ok(c) = std::env::var("CORE") {
        cfg.aero.core_radius = c.parse().unwrap();
    }
    if let Ok(e) = std::env::var("ELEM") {
        cfg.beam.elements = e.parse().unwrap();
    }
    if let Ok(c) = std::env::var("WCORE") {
        cfg.aero.wake_core_radius = c.parse().unwrap();
    }
    if let Ok(v) = std::env::var("COUPLING") {
        cfg.solver.coupling_tolerance = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("PERSTEP") {
        cfg.aero.lattice_per_step = v != "0";
    }
    if let Ok(v) = std::env::var("GROWTH") {
        cfg.aero.wake_core_growth = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("LCORE") {
        cfg.aero.lattice_convection_core = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("MAXROWS") {
        cfg.aero.max_wake_rows = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("TRAVEL") {
        cfg.solver.trailing_edge_travel = v.parse().unwrap();
    }
    if let Ok(v) = std::env::var("TIP") {
        // beam.tip: clamped, pinned or free
        cfg.beam.tip = serde_json::from_value(serde_json::Value::String(v)).expect("TIP");
    }
    let env = |k: &str| std::env::var(k).ok().map(|v| v.parse::<f64>().expect(k));
    if let Some(v) = env("KTHETA") {
        cfg.beam.hinge.enabled = true;
        cfg.beam.hinge.stiffness = v;
    }
    if let Some(v) = env("CTHETA") {
        cfg.beam.hinge.damping = v;
    }
    if let Some(v) = env("HPOS") {
        cfg.beam.hinge.enabled = true;
        cfg.beam.hinge.position = v;
    }
    if let Some(v) = env("LFACTOR") {
        cfg.beam.hinge.leading_stiffness_factor = v;
    }
    if let Some(v) = env("POFF") {
        cfg.patch.offset = v;
    }
    if let Some(v) = env("FORCE") {
        cfg.excitation.force = v;
    }
    if std::env::var("PRESCRIBED").is_ok() {
        cfg.aero.free_wake = false;
    }
    if let Ok(v) = std::env::var("FRICTION") {
        // aero.skin_friction: off, laminar, turbulent or transition
        cfg.aero.skin_friction = serde_json::from_value(serde_json::Value::String(v)).expect("FRICTION");
    }
    let mut h = Harvester::new(&cfg).unwrap();
    if let Ok(d) = std::env::var("DRAG") {
        // a dead axial load of this total [N], distributed uniformly in +x
        let g = h.beam().distributed_load([d.parse().unwrap(), 0.0]);
        h.add_beam_load(g, None).unwrap();
    }

    let dt = cfg.solver.time_step;
    let circuit = h.resistive(cfg.circuit.load_resistance);
    let inputs = StepInputs { flow_speed: u, circuit };
    let steps = (t_end / dt).round() as usize;
    let t0 = std::time::Instant::now();
    let (mut sub, mut newton, mut builds, mut split, mut pieces, mut halved) = (0, 0, 0, 0, 0, 0);
    let mut shortest = dt;
    let win: f64 = std::env::var("WIN").ok().and_then(|e| e.parse().ok()).unwrap_or(0.25);
    let mut m_tip = flutter_physics::coupled::monitor::WindowMonitor::new(win);
    let mut m_v = flutter_physics::coupled::monitor::WindowMonitor::new(win);
    let mut m_p = flutter_physics::coupled::monitor::WindowMonitor::new(win);
    let mut layer = Layer { prev: Vec::new(), crossings: 0 };
    let mut growth = Growth::new(env("GWIN"), cfg.excitation.duration);
    let mut scan = Scan::new(env("SCAN"), &cfg, t_end - win);
    for k in 0..steps {
        let r = match h.step(&inputs, dt) {
            Ok(r) => r,
            Err(e) => {
                println!("t = {:.4}: {e}", h.time());
                break;
            }
        };
        sub += r.sub_iterations;
        newton += r.newton_iterations;
        builds += r.jacobian_builds;
        split += usize::from(r.subdivisions > 0);
        pieces += r.subdivisions;
        halved += r.halvings;
        shortest = shortest.min(r.shortest_step);
        let lay = layer.report(&h);
        {
            let s = h.snapshot(circuit);
            m_tip.push(s.time, s.tip_displacement);
            m_v.push(s.time, s.circuit.voltage);
            m_p.push(s.time, s.circuit.power);
            growth.push(s.time, s.tip_displacement);
            scan.push(&h);
        }
        let every = std::env::var("EVERY").ok().and_then(|e| e.parse::<usize>().ok());
        let from: f64 = std::env::var("FROM").ok().and_then(|e| e.parse().ok()).unwrap_or(f64::INFINITY);
        let every = if h.time() >= from { every.unwrap_or(1) } else { ((0.01 / dt).round() as usize).max(1) };
        if k % every == 0 {
            let s = h.snapshot(circuit);
            println!(
                "t {:.4} tip {:+.5} m  mid {:+.5} m  V {:+.4}  lift {:+.5} N  sub {} newton {} wake {}{}{}",
                s.time,
                s.tip_displacement,
                h.beam().position(&h.state().structure.q, 0.5 * cfg.beam.length)[1],
                s.circuit.voltage,
                s.lift,
                r.sub_iterations,
                r.newton_iterations,
                h.uvlm().map_or(0, |u| u.wake_rows()),
                clearance(&h),
                lay
            );
        }
    }
    let el = t0.elapsed().as_secs_f64();
    println!(
        "{steps} steps in {el:.2} s: {:.2} ms/step, {:.2} sub-iterations/step, {:.2} Newton/step",
        1e3 * el / steps as f64,
        sub as f64 / steps as f64,
        newton as f64 / steps as f64
    );
    println!("Jacobian builds: {builds}");
    println!(
        "subdivided steps: {split} of {steps} ({:.2} %), {pieces} splits, {halved} failure halvings, shortest step {shortest:e} s",
        100.0 * split as f64 / steps as f64
    );
    if let Some(d) = h.skin_friction_drag(u) {
        println!("skin friction at the end: ({:.4e}, {:.4e}) N", d[0], d[1]);
    }
    growth.report();
    scan.report();
    // Over the tip's whole periods, as the FMU's statistics: the voltage's own
    // crossings differ where it carries harmonics (root_hinged at 17 m/s, 1.5 s: 14.38 V
    // over the voltage's own periods, 14.67 V over the tip's).
    let interval = m_tip.interval_of(m_tip.whole_periods());
    println!(
        "LCO U {u} t {:.4}: f {:.4} Hz  rms tip {:.5} m  rms V {:.4} V  mean P {:.4e} W (last {win} s)",
        h.time(),
        m_tip.frequency(),
        m_tip.rms_over(interval),
        m_v.rms_over(interval),
        m_p.mean_over(interval)
    );
}

/// The tip's largest |z| per window of `window` s after the starting force, and the
/// growth rate σ of a least-squares fit ln A = a + σ t over the windows after the
/// second (the first two still hold the forced response and the decay of the other
/// modes).
struct Growth {
    window: Option<f64>,
    start: f64,
    peaks: Vec<f64>,
}

impl Growth {
    fn new(window: Option<f64>, start: f64) -> Self {
        Self { window, start, peaks: Vec::new() }
    }

    fn push(&mut self, t: f64, tip: f64) {
        let Some(w) = self.window else { return };
        if t <= self.start {
            return;
        }
        let k = ((t - self.start) / w - 1e-9).floor() as usize;
        if self.peaks.len() <= k {
            self.peaks.resize(k + 1, 0.0);
        }
        self.peaks[k] = self.peaks[k].max(tip.abs());
    }

    fn report(&self) {
        let Some(w) = self.window else { return };
        let pts: Vec<(f64, f64)> = self
            .peaks
            .iter()
            .enumerate()
            .skip(2)
            .filter(|(_, a)| **a > 0.0)
            .map(|(k, a)| (self.start + (k as f64 + 0.5) * w, a.ln()))
            .collect();
        let list: Vec<String> = self.peaks.iter().map(|a| format!("{:.3e}", a)).collect();
        println!("tip peaks per {w} s window after {} s: {}", self.start, list.join(" "));
        if pts.len() >= 2 {
            let n = pts.len() as f64;
            let (mt, ma) =
                (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
            let sxy: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - ma)).sum();
            let sxx: f64 = pts.iter().map(|p| (p.0 - mt).powi(2)).sum();
            println!("growth sigma {:+.3} 1/s (fit over {} windows)", sxy / sxx, pts.len());
        }
    }
}

/// RMS over the statistics window of ∫κ dX over candidate patch windows
/// [a, a + patch.length], a every `step` m from the joint (or the root) while the
/// window fits on the beam.
struct Scan {
    starts: Vec<f64>,
    length: f64,
    from: f64,
    sums: Vec<f64>,
    count: usize,
}

impl Scan {
    fn new(step: Option<f64>, cfg: &HarvesterConfig, from: f64) -> Self {
        let length = cfg.patch.length;
        let first = if cfg.beam.hinge.enabled { cfg.beam.hinge.position } else { 0.0 };
        let starts = match step {
            Some(d) => (0..)
                .map(|k| first + k as f64 * d)
                .take_while(|a| a + length <= cfg.beam.length + 1e-12)
                .collect(),
            None => Vec::new(),
        };
        let sums = vec![0.0; starts.len()];
        Self { starts, length, from, sums, count: 0 }
    }

    fn push(&mut self, h: &Harvester) {
        if self.starts.is_empty() || h.time() < self.from {
            return;
        }
        let q = &h.state().structure.q[..h.beam().dim()];
        for (s, a) in self.sums.iter_mut().zip(&self.starts) {
            *s += h.beam().curvature_integral(q, *a, a + self.length, None, None).powi(2);
        }
        self.count += 1;
    }

    fn report(&self) {
        for (a, s) in self.starts.iter().zip(&self.sums) {
            println!(
                "scan patch [{:.4}, {:.4}] m: rms int kappa {:.4e} rad",
                a,
                a + self.length,
                (s / self.count as f64).sqrt()
            );
        }
    }
}
