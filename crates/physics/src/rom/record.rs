//! Time histories of the full model for the reduced model's identification and
//! validation: the coupled [`Harvester`] stepped under a flow-speed schedule, one
//! [`Sample`] per internal step.

use crate::config::HarvesterConfig;
use crate::coupled::harvester::{Harvester, HarvesterError, StepInputs};

/// A flow-speed schedule U(t): piecewise linear through `(t, U)` knots (sorted by
/// t), held constant before the first and after the last; two knots at the same t
/// make a jump.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule(pub Vec<(f64, f64)>);

impl Schedule {
    /// U(t) \[m/s\]; at a jump, the later knot's value.
    pub fn at(&self, t: f64) -> f64 {
        let k = &self.0;
        let Some(first) = k.first() else { return 0.0 };
        if t < first.0 {
            return first.1;
        }
        for w in k.windows(2).rev() {
            let ((ta, ua), (tb, ub)) = (w[0], w[1]);
            if t >= ta {
                return if t >= tb || tb <= ta { ub } else { ua + (ub - ua) * (t - ta) / (tb - ta) };
            }
        }
        k[k.len() - 1].1
    }

    /// The last knot's time \[s\] (0 for an empty schedule).
    pub fn end(&self) -> f64 {
        self.0.last().map_or(0.0, |k| k.0)
    }

    /// Parses `t:U,t:U,…`.
    pub fn parse(s: &str) -> Result<Self, String> {
        let knots = s
            .split(',')
            .map(|kv| {
                let (t, u) = kv.split_once(':').ok_or_else(|| format!("knot `{kv}` is not t:U"))?;
                Ok((
                    t.trim().parse::<f64>().map_err(|e| e.to_string())?,
                    u.trim().parse::<f64>().map_err(|e| e.to_string())?,
                ))
            })
            .collect::<Result<Vec<_>, String>>()?;
        if knots.windows(2).any(|w| w[1].0 < w[0].0) {
            return Err("schedule knots must be sorted by time".into());
        }
        Ok(Self(knots))
    }
}

/// Number of stations of [`Sample::shape`]: s_i = L·i/20, root to tip.
pub const SHAPE_STATIONS: usize = 21;

/// The full model's state after one internal step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time \[s\].
    pub t: f64,
    /// Flow speed over the step \[m/s\].
    pub flow_speed: f64,
    /// Tip displacement \[m\].
    pub tip: f64,
    /// Tip velocity \[m/s\].
    pub tip_velocity: f64,
    /// Mechanically induced voltage V_p(e) \[V\] (paper Eq. 12).
    pub induced_voltage: f64,
    /// Terminal voltage \[V\].
    pub voltage: f64,
    /// Power into the load \[W\].
    pub power: f64,
    /// Storage energy of the rectifier \[J\] (0 for the load R).
    pub stored_energy: f64,
    /// Lift \[N\].
    pub lift: f64,
    /// Kinetic + strain energy of the beam \[J\].
    pub mechanical_energy: f64,
    /// Transverse displacement at the [`SHAPE_STATIONS`] stations \[m\].
    pub shape: [f64; SHAPE_STATIONS],
}

impl Sample {
    /// The CSV header of [`Sample::csv_row`].
    pub fn csv_header() -> String {
        let mut h = String::from(
            "t,flow_speed,tip,tip_velocity,induced_voltage,voltage,power,stored_energy,lift,mechanical_energy",
        );
        for i in 0..SHAPE_STATIONS {
            h.push_str(&format!(",w{i}"));
        }
        h
    }

    /// The sample as a CSV row (shortest round-trip decimal of every value).
    pub fn csv_row(&self) -> String {
        let mut r = format!(
            "{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?},{:?}",
            self.t,
            self.flow_speed,
            self.tip,
            self.tip_velocity,
            self.induced_voltage,
            self.voltage,
            self.power,
            self.stored_energy,
            self.lift,
            self.mechanical_energy
        );
        for w in &self.shape {
            r.push_str(&format!(",{w:?}"));
        }
        r
    }

    /// Parses a row written by [`Sample::csv_row`].
    pub fn parse_row(row: &str) -> Result<Self, String> {
        let v = row
            .split(',')
            .map(|x| x.trim().parse::<f64>().map_err(|e| format!("{e}: `{x}`")))
            .collect::<Result<Vec<_>, _>>()?;
        if v.len() != 10 + SHAPE_STATIONS {
            return Err(format!("{} columns, expected {}", v.len(), 10 + SHAPE_STATIONS));
        }
        Ok(Sample {
            t: v[0],
            flow_speed: v[1],
            tip: v[2],
            tip_velocity: v[3],
            induced_voltage: v[4],
            voltage: v[5],
            power: v[6],
            stored_energy: v[7],
            lift: v[8],
            mechanical_energy: v[9],
            shape: std::array::from_fn(|i| v[10 + i]),
        })
    }
}

/// Runs the full model of `config` (its own circuit: the load
/// `circuit.load_resistance` ∥ r or the rectifier) from rest under `schedule` until
/// its last knot, calling `each` after every internal step of `solver.time_step`.
pub fn record(
    config: &HarvesterConfig,
    schedule: &Schedule,
    mut each: impl FnMut(&Sample),
) -> Result<(), HarvesterError> {
    let mut cfg = config.clone();
    cfg.fluid.flow_speed = schedule.at(0.0);
    let mut h = Harvester::new(&cfg)?;
    let circuit = h.rectifier().unwrap_or_else(|| h.resistive(cfg.circuit.load_resistance));
    let dt = cfg.solver.time_step;
    let steps = (schedule.end() / dt).round() as usize;
    let length = cfg.beam.length;
    for k in 0..steps {
        let t_mid = (k as f64 + 0.5) * dt;
        let flow_speed = schedule.at(t_mid);
        h.step(&StepInputs { flow_speed, circuit }, dt)?;
        let s = h.snapshot(circuit);
        let q = &h.state().structure.q[..h.beam().dim()];
        let shape = std::array::from_fn(|i| {
            let st = length * i as f64 / (SHAPE_STATIONS - 1) as f64;
            h.beam().station(q, st.min(h.beam().length())).map_or(f64::NAN, |p| p.w)
        });
        each(&Sample {
            t: s.time,
            flow_speed,
            tip: s.tip_displacement,
            tip_velocity: s.tip_velocity,
            induced_voltage: s.induced_voltage,
            voltage: s.circuit.voltage,
            power: s.circuit.power,
            stored_energy: s.stored_energy,
            lift: s.lift,
            mechanical_energy: h.mechanical_energy(),
            shape,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedule_interpolates_holds_and_jumps() {
        let s = Schedule::parse("0:12,2.5:20,5:12").unwrap();
        assert_eq!(s.at(-1.0), 12.0);
        assert_eq!(s.at(1.25), 16.0);
        assert_eq!(s.at(2.5), 20.0);
        assert_eq!(s.at(3.75), 16.0);
        assert_eq!(s.at(9.0), 12.0);
        let j = Schedule::parse("0:20,1:20,1:13,2:13").unwrap();
        assert_eq!(j.at(0.999), 20.0);
        assert_eq!(j.at(1.0), 13.0);
        assert!(Schedule::parse("1:2,0:3").is_err());
    }
}
