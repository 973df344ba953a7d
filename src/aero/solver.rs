//! The time-stepping UVLM: [`Uvlm::evaluate`] (repeatable within a step, on trial
//! geometry) and [`Uvlm::commit`] (accept the last evaluation, shed and convect the
//! wake), plus a steady solve.

use faer::linalg::solvers::PartialPivLu;

use crate::config::{AeroConfig, FluidConfig, HarvesterConfig};

use super::AeroError;
use super::aic::{self, BoundInfluence, Layout};
use super::kernel::{self, Segments};
use super::lattice::{Geometry, Kinematics, Lattice};
use super::loads::{self, Loads, PanelInput};
use super::wake::{self, AeroState};

/// Length of the steady wake (a horseshoe-like row along the free stream) in chords.
pub const STEADY_WAKE_CHORDS: f64 = 1000.0;

/// What [`Uvlm::evaluate_with`] may reuse between evaluations of the same step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum WakeInfluence {
    /// Everything is recomputed for the trial geometry, except what is bit-identical:
    /// AIC, its LU and the committed wake's velocity at the collocation points are
    /// reused only when the trial positions, free stream, Δt and committed state are
    /// bit-identical to the previous evaluation's (exact).
    #[default]
    Exact,
    /// The committed wake's induced velocity at the collocation points is computed at
    /// the first evaluation of the step and reused by later evaluations of the same
    /// step even if the trial geometry moved (an approximation of order
    /// |Δx_trial| |∇w|; the AIC is always rebuilt). This is the expensive part of an
    /// evaluation (paper case: 1.4 M of 1.6 M kernel evaluations).
    FrozenWithinStep,
}

/// Kernel evaluation counts of the last evaluate and commit (segment × target pairs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WorkCounts {
    /// In the last evaluation (0 for the parts taken from the cache).
    pub evaluate: u64,
    /// In the last commit (wake convection).
    pub commit: u64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    Unsteady { dt: f64, policy: WakeInfluence },
    Steady,
}

/// Scratch data, trial results and caches (not part of the state).
#[derive(Clone, Default)]
struct Work {
    geom: Geometry,
    targets: Vec<[f64; 3]>,
    normals: Vec<[f64; 3]>,
    trial_valid: bool,
    steady: bool,
    te_line: Vec<[f64; 3]>,
    wake_lines: Vec<[f64; 3]>,
    gamma: Vec<f64>,
    freestream: [f64; 3],
    dt: f64,
    loads: Loads,
    key: Vec<u64>,
    lu: Option<PartialPivLu<f64>>,
    shed_unit: Vec<[f64; 3]>,
    w_committed: Vec<[f64; 3]>,
    w_generation: Option<u64>,
    generation: u64,
    counts: WorkCounts,
}

/// The unsteady vortex lattice on a flexible (or rigid, or prescribed-motion)
/// surface with a free or prescribed wake.
///
/// # Contract
/// - [`Uvlm::stations`] lists the material coordinates at which every evaluation
///   needs positions and velocities ([`Kinematics`]).
/// - [`Uvlm::evaluate`] solves for the bound circulation at t_{n+1} = t_n + Δt on
///   the trial geometry, with the committed wake (convected from t_n over Δt) and
///   a newly shed row attached to the trial trailing line, and returns the loads. It
///   does not change the committed state: call it as often as the coupling needs.
/// - [`Uvlm::commit`] accepts the last evaluation as time level n+1.
/// - [`Uvlm::state`] / [`Uvlm::set_state`] save and restore the committed state;
///   continuing from a restored state is bit-identical.
#[derive(Clone)]
pub struct Uvlm {
    lattice: Lattice,
    layout: Layout,
    density: f64,
    wake_length: f64,
    max_wake_rows: usize,
    free_wake: bool,
    state: AeroState,
    work: Work,
}

impl Uvlm {
    /// A lattice of `aero` on a surface of `chord` × `span` [m] in a fluid of
    /// density `fluid.density`, at rest (no wake).
    pub fn new(aero: &AeroConfig, fluid: &FluidConfig, chord: f64, span: f64) -> Result<Self, AeroError> {
        let lattice = Lattice::new(aero, chord, span)?;
        if !(fluid.density >= 0.0 && fluid.density.is_finite()) {
            return Err(AeroError::Config(format!("density {} must be ≥ 0", fluid.density)));
        }
        if !(aero.wake_length >= 0.0) {
            return Err(AeroError::Config(format!("wake_length {} must be ≥ 0", aero.wake_length)));
        }
        if aero.max_wake_rows == 0 {
            return Err(AeroError::Config("max_wake_rows must be ≥ 1".into()));
        }
        let (m, n) = (lattice.m(), lattice.n());
        Ok(Self {
            layout: Layout::new(m, n, aero.symmetric),
            lattice,
            density: fluid.density,
            wake_length: aero.wake_length,
            max_wake_rows: aero.max_wake_rows,
            free_wake: aero.free_wake,
            state: AeroState::initial(m, n),
            work: Work::default(),
        })
    }

    /// The harvester's lattice: chord = beam length, span = beam width.
    pub fn from_config(cfg: &HarvesterConfig) -> Result<Self, AeroError> {
        Self::new(&cfg.aero, &cfg.fluid, cfg.beam.length, cfg.beam.width)
    }

    /// The lattice.
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }

    /// Material stations at which [`Kinematics`] are needed (see [`Lattice::stations`]).
    pub fn stations(&self) -> &[f64] {
        self.lattice.stations()
    }

    /// The committed state.
    pub fn state(&self) -> &AeroState {
        &self.state
    }

    /// Restores a committed state (from [`Uvlm::state`], possibly serialised).
    /// Discards the last evaluation and all caches.
    pub fn set_state(&mut self, state: AeroState) -> Result<(), AeroError> {
        state.check(self.lattice.m(), self.lattice.n()).map_err(AeroError::State)?;
        self.state = state;
        self.invalidate();
        Ok(())
    }

    /// Back to rest: no wake, Γ = 0, time level 0.
    pub fn reset(&mut self) {
        self.state = AeroState::initial(self.lattice.m(), self.lattice.n());
        self.invalidate();
    }

    fn invalidate(&mut self) {
        self.work.generation = self.work.generation.wrapping_add(1);
        self.work.trial_valid = false;
        self.work.key.clear();
        self.work.w_generation = None;
    }

    /// Sets the fluid density [kg/m³] (0: zero loads; the wake still evolves).
    pub fn set_density(&mut self, density: f64) {
        self.density = density;
        self.work.key.clear();
    }

    /// Wake rows in an evaluation from the committed state: committed rows + the shed row.
    pub fn wake_rows(&self) -> usize {
        self.state.row_count() + 1
    }

    /// Kernel evaluation counts of the last evaluate and commit.
    pub fn work_counts(&self) -> WorkCounts {
        self.work.counts
    }

    /// The loads of the last evaluation (or steady solve).
    pub fn loads(&self) -> &Loads {
        &self.work.loads
    }

    /// Solves at t_{n+1} = t_n + `dt` [s] on the trial `kin`ematics in the free stream
    /// `freestream` [m/s] (any vector; (U, 0, 0) for the harvester, U ≥ 0, U = 0 is still
    /// air). Exact: see [`WakeInfluence::Exact`].
    pub fn evaluate(&mut self, kin: &Kinematics, freestream: [f64; 3], dt: f64) -> Result<&Loads, AeroError> {
        self.evaluate_with(kin, freestream, dt, WakeInfluence::Exact)
    }

    /// [`Uvlm::evaluate`] with an explicit reuse policy.
    pub fn evaluate_with(
        &mut self,
        kin: &Kinematics,
        freestream: [f64; 3],
        dt: f64,
        policy: WakeInfluence,
    ) -> Result<&Loads, AeroError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(AeroError::Kinematics(format!("time step {dt} must be positive")));
        }
        self.run(kin, freestream, Mode::Unsteady { dt, policy })?;
        Ok(&self.work.loads)
    }

    /// The steady solution on `kin` (velocities are used as given) in `freestream`
    /// (|U| > 0): the wake is one row of rings from the trailing line along the free
    /// stream, [`STEADY_WAKE_CHORDS`] chords long, carrying the trailing-edge Γ
    /// (a horseshoe system); ∂Γ/∂t = 0. Does not touch the committed state; a steady
    /// solution cannot be committed.
    pub fn solve_steady(&mut self, kin: &Kinematics, freestream: [f64; 3]) -> Result<&Loads, AeroError> {
        let u = norm(freestream);
        if !(u > 0.0 && u.is_finite()) {
            return Err(AeroError::Kinematics("the steady solution needs a non-zero free stream".into()));
        }
        self.run(kin, freestream, Mode::Steady)?;
        Ok(&self.work.loads)
    }

    fn run(&mut self, kin: &Kinematics, fs: [f64; 3], mode: Mode) -> Result<(), AeroError> {
        if !fs.iter().all(|c| c.is_finite()) {
            return Err(AeroError::Kinematics("non-finite free stream".into()));
        }
        let lat = &self.lattice;
        let lay = self.layout;
        let (m, n) = (lay.m, lay.n);
        let c = n + 1;
        let w = &mut self.work;
        w.trial_valid = false;
        w.counts.evaluate = 0;
        lat.geometry(kin, &mut w.geom)?;
        let g = &w.geom;
        let y = lat.y();
        let rc = lat.core_radius();

        // Trailing line and the (convected) committed wake lines at t_{n+1}.
        w.te_line.clear();
        for &yj in y {
            w.te_line.push([g.line[m][0], yj, g.line[m][1]]);
        }
        w.wake_lines.clear();
        let committed_rows;
        match mode {
            Mode::Steady => {
                let u = norm(fs);
                let far = STEADY_WAKE_CHORDS * lat.chord() / u;
                for p in &w.te_line {
                    w.wake_lines.push([p[0] + far * fs[0], p[1] + far * fs[1], p[2] + far * fs[2]]);
                }
                committed_rows = 0;
            }
            Mode::Unsteady { dt, .. } => {
                if self.state.lines.is_empty() {
                    for p in &w.te_line {
                        w.wake_lines.push([p[0] + dt * fs[0], p[1] + dt * fs[1], p[2] + dt * fs[2]]);
                    }
                    committed_rows = 0;
                } else {
                    for (p, v) in self.state.lines.iter().zip(&self.state.line_velocity) {
                        w.wake_lines.push([p[0] + dt * v[0], p[1] + dt * v[1], p[2] + dt * v[2]]);
                    }
                    committed_rows = self.state.row_count();
                }
            }
        }

        // Cache key: everything the AIC, the shed row and the committed wake depend on.
        let mut key = Vec::with_capacity(2 * kin.position.len() + 6);
        key.push(w.generation);
        match mode {
            Mode::Steady => key.push(1),
            Mode::Unsteady { dt, .. } => {
                key.push(2);
                key.push(dt.to_bits());
            }
        }
        key.extend(fs.iter().map(|v| v.to_bits()));
        key.extend(kin.position.iter().flat_map(|p| [p[0].to_bits(), p[1].to_bits()]));
        let reuse = !w.key.is_empty() && key == w.key && w.lu.is_some();

        let size = lay.size();
        let sw = 2 * n + 1;
        if !reuse {
            // Targets: collocation points of the modelled panels.
            w.targets.clear();
            w.normals.clear();
            for t in 0..size {
                let (l, i) = lay.kj(t);
                w.targets.push([g.colloc[l][0], 0.5 * (y[i] + y[i + 1]), g.colloc[l][1]]);
                w.normals.push([g.normal[l][0], 0.0, g.normal[l][1]]);
            }
            // The shed row: streamwise segments Cₛ(0..=N), far spanwise Sₛ(0..N).
            let mut shed = Segments::new(rc);
            for j in 0..c {
                shed.push(w.te_line[j], w.wake_lines[j], 1.0);
            }
            for j in 0..n {
                shed.push(w.wake_lines[j], w.wake_lines[j + 1], 1.0);
            }
            shed.pad();
            w.shed_unit.resize(size * sw, [0.0; 3]);
            {
                use rayon::prelude::*;
                let targets = &w.targets;
                w.shed_unit
                    .par_chunks_mut(sw)
                    .enumerate()
                    .for_each(|(t, row)| kernel::unit_velocities(&shed, targets[t], row));
            }
            w.counts.evaluate += (size * sw) as u64;
            let shed_n: Vec<f64> = (0..size * sw)
                .map(|q| {
                    let t = q / sw;
                    dot(w.shed_unit[q], w.normals[t])
                })
                .collect();
            let bound = if lat.is_uniform() {
                w.counts.evaluate += (m * 2 * n * 2 * m) as u64;
                BoundInfluence::toeplitz(&g.line, &g.colloc, &g.normal, y[1] - y[0], n, rc)
            } else {
                w.counts.evaluate += (size * (m * n + m * c)) as u64;
                BoundInfluence::direct(&g.line, y, &w.targets, &w.normals, rc)
            };
            let a = aic::assemble(&lay, &bound, &shed_n);
            w.lu = Some(aic::factor(&a, size));
            // The committed wake's velocity at the targets.
            let frozen = matches!(mode, Mode::Unsteady { policy: WakeInfluence::FrozenWithinStep, .. })
                && w.w_generation == Some(w.generation);
            if !frozen {
                w.w_committed.resize(size, [0.0; 3]);
                if committed_rows > 0 {
                    let mut segs = Segments::new(rc);
                    wake::push_sheet(&mut segs, &w.wake_lines, &self.state.wake_gamma, n, None);
                    segs.pad();
                    kernel::induced_velocities(&segs, &w.targets, &mut w.w_committed);
                    w.counts.evaluate += (size * segs.len()) as u64;
                } else {
                    w.w_committed.iter_mut().for_each(|v| *v = [0.0; 3]);
                }
                w.w_generation = match mode {
                    Mode::Unsteady { .. } => Some(w.generation),
                    Mode::Steady => None,
                };
            }
            w.key = key;
        }

        // Right-hand side of Eq. (4): −(U + w − v)·n.
        let mut rhs = vec![0.0; size];
        for (t, r) in rhs.iter_mut().enumerate() {
            let (l, _) = lay.kj(t);
            let v = g.colloc_vel[l];
            let q = [
                fs[0] + w.w_committed[t][0] - v[0],
                fs[1] + w.w_committed[t][1],
                fs[2] + w.w_committed[t][2] - v[1],
            ];
            *r = -dot(q, w.normals[t]);
        }
        aic::solve(w.lu.as_ref().expect("factorised"), &mut rhs);
        w.gamma.resize(m * n, 0.0);
        for (t, &gt) in rhs.iter().enumerate() {
            let (k, j) = lay.kj(t);
            w.gamma[k * n + j] = gt;
            if lay.j0 > 0 {
                w.gamma[k * n + lay.mirror(j)] = gt;
            }
        }

        // ∂Γ/∂t.
        let mut rate = vec![0.0; m * n];
        if let Mode::Unsteady { dt, .. } = mode {
            let st = &self.state;
            if st.history >= 2 && st.dt > 0.0 {
                let om = dt / st.dt;
                let a0 = (1.0 + 2.0 * om) / (1.0 + om);
                let a1 = -(1.0 + om);
                let a2 = om * om / (1.0 + om);
                for p in 0..m * n {
                    rate[p] = (a0 * w.gamma[p] + a1 * st.gamma[p] + a2 * st.gamma_prev[p]) / dt;
                }
            } else {
                for p in 0..m * n {
                    rate[p] = (w.gamma[p] - st.gamma[p]) / dt;
                }
            }
        }

        // Loads.
        let gte = &w.gamma[(m - 1) * n..m * n];
        let loads = &mut w.loads;
        loads.m = m;
        loads.n = n;
        loads.force.clear();
        loads.force.resize(m * n, [0.0; 3]);
        loads.pressure_jump.clear();
        loads.pressure_jump.resize(m * n, 0.0);
        loads.gamma.clone_from(&w.gamma);
        loads.gamma_rate.clone_from(&rate);
        loads.station.clear();
        loads.station.extend_from_slice(lat.load_stations());
        for t in 0..size {
            let (k, j) = lay.kj(t);
            // Wake velocity: committed + shed row (strengths known now).
            let mut wv = w.w_committed[t];
            let su = &w.shed_unit[t * sw..(t + 1) * sw];
            for (jj, u) in su[..c].iter().enumerate() {
                let left = if jj > 0 { gte[jj - 1] } else { 0.0 };
                let right = if jj < n { gte[jj] } else { 0.0 };
                let s = left - right;
                for d in 0..3 {
                    wv[d] += s * u[d];
                }
            }
            for (jj, u) in su[c..].iter().enumerate() {
                for d in 0..3 {
                    wv[d] -= gte[jj] * u[d];
                }
            }
            let v = g.colloc_vel[k];
            let inp = PanelInput {
                q: [fs[0] + wv[0] - v[0], fs[1] + wv[1], fs[2] + wv[2] - v[1]],
                tangent: g.tangent[k],
                normal: g.normal[k],
                dc: g.dc[k],
                db: y[j + 1] - y[j],
            };
            let (dp, f) = loads::panel(self.density, &inp, &w.gamma, &rate, m, n, k, j);
            loads.force[k * n + j] = f;
            loads.pressure_jump[k * n + j] = dp;
            if lay.j0 > 0 {
                let jm = lay.mirror(j);
                loads.force[k * n + jm] = [f[0], -f[1], f[2]];
                loads.pressure_jump[k * n + jm] = dp;
            }
        }
        let mut total = [0.0; 3];
        for f in &loads.force {
            for d in 0..3 {
                total[d] += f[d];
            }
        }
        loads.total = total;

        w.freestream = fs;
        match mode {
            Mode::Unsteady { dt, .. } => {
                w.dt = dt;
                w.steady = false;
            }
            Mode::Steady => {
                w.dt = 0.0;
                w.steady = true;
            }
        }
        w.trial_valid = true;
        Ok(())
    }

    /// Accepts the last evaluation as the new time level: sheds the row at the
    /// trailing edge (strength: the trailing-edge panels' Γ), truncates the wake
    /// ([`wake`] module: length and row cap) and computes the velocity of every wake
    /// point (free wake: free stream + bound + wake induced; prescribed: free stream),
    /// used to convect the wake over the next step.
    pub fn commit(&mut self) -> Result<(), AeroError> {
        let w = &mut self.work;
        if !w.trial_valid || w.steady {
            return Err(AeroError::Sequence(
                "commit needs an unsteady evaluation since the last commit".into(),
            ));
        }
        let lay = self.layout;
        let (m, n) = (lay.m, lay.n);
        let c = n + 1;
        let st = &mut self.state;
        // New lines and strengths.
        let mut lines = Vec::with_capacity(w.te_line.len() + w.wake_lines.len());
        lines.extend_from_slice(&w.te_line);
        lines.extend_from_slice(&w.wake_lines);
        let gte = &w.gamma[(m - 1) * n..m * n];
        let mut wg = Vec::with_capacity(gte.len() + st.wake_gamma.len());
        wg.extend_from_slice(gte);
        if !st.lines.is_empty() {
            wg.extend_from_slice(&st.wake_gamma);
        }
        let keep = wake::truncate(&lines, c, self.wake_length, self.max_wake_rows);
        lines.truncate(keep * c);
        wg.truncate((keep - 1) * n);

        // Velocities of the wake points.
        let fs = w.freestream;
        let mut vel = vec![fs; lines.len()];
        w.counts.commit = 0;
        if self.free_wake {
            let g = &w.geom;
            let y = self.lattice.y();
            let gm = &w.gamma;
            let mut segs = Segments::new(self.lattice.core_radius());
            for k in 0..m {
                for j in 0..n {
                    let s = gm[k * n + j] - if k > 0 { gm[(k - 1) * n + j] } else { 0.0 };
                    segs.push([g.line[k][0], y[j], g.line[k][1]], [g.line[k][0], y[j + 1], g.line[k][1]], s);
                }
            }
            for k in 0..m {
                for j in 0..=n {
                    let left = if j > 0 { gm[k * n + j - 1] } else { 0.0 };
                    let right = if j < n { gm[k * n + j] } else { 0.0 };
                    segs.push(
                        [g.line[k][0], y[j], g.line[k][1]],
                        [g.line[k + 1][0], y[j], g.line[k + 1][1]],
                        left - right,
                    );
                }
            }
            wake::push_sheet(&mut segs, &lines, &wg, n, Some(gte));
            segs.pad();
            // Targets: the modelled half of each line (corners j ≥ ⌈N/2⌉), or all.
            let jc = if lay.j0 > 0 { n.div_ceil(2) } else { 0 };
            let nl = lines.len() / c;
            let mut tp = Vec::with_capacity(nl * (c - jc));
            for r in 0..nl {
                tp.extend_from_slice(&lines[r * c + jc..(r + 1) * c]);
            }
            let mut tv = vec![[0.0; 3]; tp.len()];
            kernel::induced_velocities(&segs, &tp, &mut tv);
            w.counts.commit = (tp.len() * segs.len()) as u64;
            let hw = c - jc;
            for r in 0..nl {
                for (q, v) in tv[r * hw..(r + 1) * hw].iter().enumerate() {
                    let j = jc + q;
                    let mut u = [fs[0] + v[0], fs[1] + v[1], fs[2] + v[2]];
                    if lay.j0 > 0 {
                        if 2 * j == n {
                            u[1] = 0.0;
                        }
                        vel[r * c + (n - j)] = [u[0], -u[1], u[2]];
                    }
                    vel[r * c + j] = u;
                }
            }
        }
        st.lines = lines;
        st.line_velocity = vel;
        st.wake_gamma = wg;
        std::mem::swap(&mut st.gamma_prev, &mut st.gamma);
        st.gamma.clone_from(&w.gamma);
        st.dt = w.dt;
        st.history = 2;
        st.time_level += 1;
        self.invalidate();
        Ok(())
    }
}

#[inline]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}
