//! The wake: its committed state (the serialisable aero state), the vortex segments
//! of a wake sheet, and the truncation rule.
//!
//! # Conventions
//! The committed wake at time level n is a sheet of L + 1 spanwise lines Q₀ … Q_L
//! of N + 1 points each (row-major: line r, corner j), with Q₀ the lattice's trailing
//! line (Δs/4 behind the trailing edge) at t_n, and L rows of ring vortices, row r
//! between Q_r and Q_{r+1} with strengths γ_r[j]. Each point also stores its velocity
//! V at t_n (free stream + induced by the bound lattice and the wake; the free stream
//! alone for a prescribed wake).
//!
//! At the next evaluation (t_{n+1} = t_n + Δt) the lines are convected explicitly,
//! Q_r' = Q_r + V Δt, and a new row is shed between the trial geometry's trailing line
//! and Q₀'. Its strength is the trailing-edge panel's Γ at t_{n+1} (implicit Kutta
//! condition: it is an unknown of the solve, so the trailing line's spanwise segment
//! carries exactly zero circulation). On the first step, with no committed wake,
//! Q₀' is the trial trailing line moved by the free stream over Δt.
//!
//! [`super::Uvlm::commit`] makes the lines [trailing line, Q₀', …, Q_L'] with strengths
//! [Γ_TE, γ₀, …] the new committed wake, truncates it (see [`truncate`]), and computes
//! the velocities of its points.
//!
//! # Segment decomposition
//! Rings are evaluated as unique segments whose strength is the difference of the
//! neighbouring rings (each segment once: about half the work of 4 segments per ring).
//! Spanwise segment on line r, Q_r[j] → Q_r[j+1] (+y): γ_r[j] − γ_{r−1}[j] (γ_{−1} is
//! the ring upstream: the trailing-edge panel's Γ, or 0 when that part is handled by
//! the AIC; γ_L = 0). Streamwise segment of row r at corner j, Q_r[j] → Q_{r+1}[j]:
//! γ_r[j−1] − γ_r[j] (γ_r[−1] = γ_r[N] = 0).

use serde::{Deserialize, Serialize};

use super::kernel::Segments;

/// The aero state that carries over between time steps. Together with the
/// configuration it determines every later evaluation bit for bit: the FMU saves and
/// restores it (`Clone`, serde).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AeroState {
    /// Committed time level n (number of commits since the start).
    pub time_level: u64,
    /// Spanwise corner count N + 1 of each wake line.
    pub corners: usize,
    /// Wake line points Q_r[j] (x, y, z) [m], row-major (line r, corner j). Empty before
    /// the first commit.
    pub lines: Vec<[f64; 3]>,
    /// Velocity [m/s] of each wake line point at t_n (same layout as `lines`).
    pub line_velocity: Vec<[f64; 3]>,
    /// Wake ring strengths γ_r[j] [m²/s], row-major (row r, panel j); row 0 is the most
    /// recently shed.
    pub wake_gamma: Vec<f64>,
    /// Bound ring strengths Γ at t_n [m²/s], row-major (chordwise k, spanwise j).
    pub gamma: Vec<f64>,
    /// Bound ring strengths at t_{n−1} (used by the second-order ∂Γ/∂t).
    pub gamma_prev: Vec<f64>,
    /// The last committed time step Δt_n [s] (0 before the first commit).
    pub dt: f64,
    /// Number of known bound-Γ levels (1 at the start: the flow starts from Γ = 0;
    /// 2 once a step was committed: ∂Γ/∂t is then second order, BDF2).
    pub history: u32,
}

impl AeroState {
    /// The state at rest: no wake, Γ = 0, for a lattice of `m` × `n` panels.
    pub fn initial(m: usize, n: usize) -> Self {
        Self {
            time_level: 0,
            corners: n + 1,
            lines: Vec::new(),
            line_velocity: Vec::new(),
            wake_gamma: Vec::new(),
            gamma: vec![0.0; m * n],
            gamma_prev: vec![0.0; m * n],
            dt: 0.0,
            history: 1,
        }
    }

    /// Number of committed wake lines (L + 1, or 0).
    pub fn line_count(&self) -> usize {
        if self.corners == 0 { 0 } else { self.lines.len() / self.corners }
    }

    /// Number of committed wake rows L.
    pub fn row_count(&self) -> usize {
        self.line_count().saturating_sub(1)
    }

    /// Checks the array shapes against an `m` × `n` lattice.
    pub(crate) fn check(&self, m: usize, n: usize) -> Result<(), String> {
        let c = n + 1;
        if self.corners != c {
            return Err(format!("state has {} corners per line, lattice {}", self.corners, c));
        }
        if self.lines.len() % c != 0 || self.line_velocity.len() != self.lines.len() {
            return Err("wake line arrays have inconsistent lengths".into());
        }
        if self.wake_gamma.len() != self.row_count() * n {
            return Err("wake strengths do not match the wake lines".into());
        }
        if self.gamma.len() != m * n || self.gamma_prev.len() != m * n {
            return Err("bound strengths do not match the lattice".into());
        }
        if !(1..=2).contains(&self.history) {
            return Err(format!("history {} not in 1..=2", self.history));
        }
        Ok(())
    }
}

/// Appends the segments of a wake sheet: `lines` (rows of `n + 1` points),
/// `gamma` (rows of `n`). `upstream` is the strength of the ring ahead of line 0 (the
/// trailing-edge panel's Γ) or `None` when that part is accounted for elsewhere (it is
/// then taken as 0). Zero-strength spanwise segments on line 0 are skipped.
pub(crate) fn push_sheet(
    segs: &mut Segments,
    lines: &[[f64; 3]],
    gamma: &[f64],
    n: usize,
    upstream: Option<&[f64]>,
) {
    let c = n + 1;
    let nl = lines.len() / c;
    if nl == 0 {
        return;
    }
    let rows = nl - 1;
    debug_assert_eq!(gamma.len(), rows * n);
    let g = |r: usize, j: usize| -> f64 { if r < rows { gamma[r * n + j] } else { 0.0 } };
    for r in 0..nl {
        for j in 0..n {
            let up = if r == 0 { upstream.map_or(0.0, |u| u[j]) } else { g(r - 1, j) };
            let s = g(r, j) - up;
            if r == 0 && s == 0.0 {
                continue;
            }
            segs.push(lines[r * c + j], lines[r * c + j + 1], s);
        }
    }
    for r in 0..rows {
        for j in 0..=n {
            let left = if j > 0 { g(r, j - 1) } else { 0.0 };
            let right = if j < n { g(r, j) } else { 0.0 };
            segs.push(lines[r * c + j], lines[(r + 1) * c + j], left - right);
        }
    }
}

/// The truncation rule. Keeps row r (between lines r and r+1) of a freshly committed
/// wake iff
///
/// - r + 1 < `max_rows` (the evaluated wake, committed rows plus the row shed at the
///   next step, never exceeds `max_rows` rows: bounded memory and cost even at U = 0,
///   where rows pile up at the trailing edge), and
/// - x̄_{r+1} − x̄₀ < `length` (1 − 1e-9), x̄ the span-averaged x of a line: the
///   committed wake ends less than `length` behind the trailing line, so with the next
///   shed row the evaluated wake spans `length` in x (paper case: 0.195 m of rows
///   U Δt = 1.5 mm long, 130 rows).
///
/// Returns the number of lines to keep (rows kept + 1).
pub(crate) fn truncate(lines: &[[f64; 3]], corners: usize, length: f64, max_rows: usize) -> usize {
    let nl = lines.len() / corners;
    if nl == 0 {
        return 0;
    }
    let xbar = |r: usize| -> f64 {
        let mut s = 0.0;
        for p in &lines[r * corners..(r + 1) * corners] {
            s += p[0];
        }
        s / corners as f64
    };
    let x0 = xbar(0);
    let limit = length * (1.0 - 1e-9);
    let mut keep_rows = 0;
    while keep_rows < nl - 1 && keep_rows + 1 < max_rows && xbar(keep_rows + 1) - x0 < limit {
        keep_rows += 1;
    }
    keep_rows + 1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sheet(rows: usize, n: usize, dx: f64) -> Vec<[f64; 3]> {
        let mut v = Vec::new();
        for r in 0..=rows {
            for j in 0..=n {
                v.push([r as f64 * dx, j as f64, 0.0]);
            }
        }
        v
    }

    #[test]
    fn truncation_by_length_and_count() {
        let l = sheet(200, 3, 1.5e-3);
        // 0.195 m of 1.5 mm rows: 129 committed rows (+1 shed at the next step = 130).
        assert_eq!(truncate(&l, 4, 0.195, 400), 130, "aero::wake: length rule");
        assert_eq!(truncate(&l, 4, 0.195, 50), 50, "aero::wake: row cap");
        // Still air: all lines at the trailing edge; only the cap applies.
        let z = sheet(500, 3, 0.0);
        assert_eq!(truncate(&z, 4, 0.195, 400), 400, "aero::wake: cap at U = 0");
        assert_eq!(truncate(&z[..4], 4, 0.195, 400), 1);
    }

    #[test]
    fn sheet_segments_cancel_for_uniform_strength() {
        // A sheet of equal rings is one big ring: interior segments carry zero.
        let n = 3;
        let l = sheet(2, n, 1.0);
        let g = vec![2.0; 2 * n];
        let mut s = Segments::new(0.0);
        push_sheet(&mut s, &l, &g, n, None);
        // 3 lines × 3 spanwise + 2 rows × 4 streamwise.
        assert_eq!(s.len(), 9 + 8);
        s.pad();
        let mut big = Segments::new(0.0);
        let (a, b, c, d) = ([0.0, 0.0, 0.0], [0.0, 3.0, 0.0], [2.0, 3.0, 0.0], [2.0, 0.0, 0.0]);
        for (p, q) in [(a, b), (b, c), (c, d), (d, a)] {
            big.push(p, q, 2.0);
        }
        big.pad();
        for p in [[0.7, 1.1, 0.3], [5.0, -1.0, 0.2], [1.0, 1.5, -0.01]] {
            let v = s.velocity_at(p);
            let w = big.velocity_at(p);
            for c in 0..3 {
                assert!((v[c] - w[c]).abs() < 1e-13, "aero::wake: sheet segment strengths wrong at {p:?}");
            }
        }
    }
}
