//! The figures: `cargo xtask run`'s traces, the sweep and paper figures (plotters).
//!
//! Axes: values are plotted in an SI-prefixed unit chosen from the data's magnitude
//! (mm, mV, µW, MΩ), with ticks at round values (1-2-5 steps, or decades on a
//! logarithmic axis) labelled with the decimals their step needs.
//!
//! Sweep markers: ▲ the up sweep, ▼ the down sweep, ● points started from rest; filled when
//! the point settled, hollow when it did not (the value is that of its last window),
//! × when the FMU discarded a step (the value is that of the data up to then).

use std::iter::once;
use std::ops::Range;
use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use flutter_harvester::variables;

use crate::sweep::Point;

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
/// A panel of a sweep figure: caption, quantity, SI unit, ordinate of a point.
type PanelSpec = (&'static str, &'static str, &'static str, fn(&Point) -> f64);

/// SI prefixes from pico to giga: power of ten, symbol.
const PREFIXES: [(i32, &str); 8] =
    [(-12, "p"), (-9, "n"), (-6, "µ"), (-3, "m"), (0, ""), (3, "k"), (6, "M"), (9, "G")];

/// The unit as printed (the variables table writes `Ohm`).
fn display_unit(unit: &str) -> &str {
    if unit == "Ohm" { "Ω" } else { unit }
}

/// The prefix that puts `magnitude` in [1, 1000): (its factor, its symbol); none for
/// zero or a non-finite magnitude.
pub fn si_prefix(magnitude: f64) -> (f64, &'static str) {
    if !(magnitude.is_finite() && magnitude > 0.0) {
        return (1.0, "");
    }
    let exponent = 3 * (magnitude.log10() / 3.0).floor() as i32;
    let (e, symbol) = PREFIXES
        .iter()
        .copied()
        .find(|(e, _)| *e == exponent.clamp(PREFIXES[0].0, PREFIXES[PREFIXES.len() - 1].0))
        .expect("the clamped exponent is a multiple of 3 in the table");
    (10f64.powi(e), symbol)
}

/// `x` with `digits` significant digits, trailing zeros dropped (3: "17", "7.23",
/// "0.829").
pub fn number(x: f64, digits: i32) -> String {
    if x == 0.0 || !x.is_finite() {
        return if x == 0.0 { "0".into() } else { format!("{x}") };
    }
    let decimals = (digits - 1 - x.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{x:.decimals$}");
    if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.').to_owned() } else { text }
}

/// `value` in `unit` with an SI prefix and `digits` significant digits (3: "1 MΩ",
/// "7.23 MΩ", "300 µW").
pub fn si(value: f64, unit: &str, digits: i32) -> String {
    let (factor, prefix) = si_prefix(value.abs());
    format!("{} {prefix}{}", number(value / factor, digits), display_unit(unit))
}

/// Ticks at the multiples of a 1-, 2- or 5-step in [lo, hi], at most `max` of them:
/// (ticks, step).
fn round_ticks(lo: f64, hi: f64, max: usize) -> (Vec<f64>, f64) {
    let raw = (hi - lo) / max.max(1) as f64;
    if !(raw.is_finite() && raw > 0.0) {
        return (vec![lo], 1.0);
    }
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * magnitude).find(|s| *s >= raw).unwrap_or(raw);
    let (first, last) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    ((first..=last).map(|k| k as f64 * step).collect(), step)
}

/// A tick label with the decimals that `step` needs; 0 for the tick at zero.
fn tick_label(v: f64, step: f64) -> String {
    if v.abs() < 1e-9 * step {
        return "0".into();
    }
    let decimals = (-(step.log10() + 1e-9).floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

/// One axis of a chart: the range and ticks in plotted units (the prefixed unit, or
/// log10 of the SI value on a logarithmic axis).
struct Axis {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
    step: f64,
    /// SI value = plotted value × factor (linear axes).
    factor: f64,
    log: bool,
    /// The SI unit (logarithmic axes) or the prefixed one (linear axes), as printed.
    unit: String,
}

impl Axis {
    /// A linear axis over `(lo, hi)` (SI units), in `unit` with the prefix of the larger end
    /// (without a prefix when `prefixed` is false), at most `max_ticks` ticks.
    fn linear((lo, hi): (f64, f64), unit: &str, prefixed: bool, max_ticks: usize) -> Self {
        let (factor, prefix) = if prefixed { si_prefix(lo.abs().max(hi.abs())) } else { (1.0, "") };
        let (lo, hi) = (lo / factor, hi / factor);
        let (ticks, step) = round_ticks(lo, hi, max_ticks);
        Self { lo, hi, ticks, step, factor, log: false, unit: format!("{prefix}{}", display_unit(unit)) }
    }

    /// A logarithmic axis over `(lo, hi)` [log10 of the SI value]: ticks at the decades
    /// (and at 2 and 5 times them when fewer than three decades are in range).
    fn log((lo, hi): (f64, f64), unit: &str) -> Self {
        let mut ticks: Vec<f64> = (lo.ceil() as i64..=hi.floor() as i64).map(|d| d as f64).collect();
        if ticks.len() < 3 {
            ticks = (lo.floor() as i64..=hi.floor() as i64)
                .flat_map(|d| [1.0f64, 2.0, 5.0].map(|m| d as f64 + m.log10()))
                .filter(|v| (lo..=hi).contains(v))
                .collect();
        }
        Self { lo, hi, ticks, step: f64::NAN, factor: 1.0, log: true, unit: display_unit(unit).to_owned() }
    }

    /// The plotted coordinate of an SI value.
    fn at(&self, si: f64) -> f64 {
        if self.log { si.log10() } else { si / self.factor }
    }

    fn label(&self, v: f64) -> String {
        if self.log { si(10f64.powf(v), &self.unit, 3) } else { tick_label(v, self.step) }
    }

    /// `tip displacement [mm]` (the unit is in the tick labels of a logarithmic axis).
    fn desc(&self, quantity: &str) -> String {
        if self.log || self.unit.is_empty() {
            quantity.to_owned()
        } else {
            format!("{quantity} [{}]", self.unit)
        }
    }

    fn coord(&self) -> Ticked {
        Ticked { inner: (self.lo..self.hi).into(), ticks: self.ticks.clone() }
    }
}

/// A linear coordinate whose tick marks are [`Axis::ticks`] (plotters' own
/// `WithKeyPoints` over f64 does not take a label formatter), without light lines.
struct Ticked {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

impl Ranged for Ticked {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    fn range(&self) -> Range<f64> {
        self.inner.range()
    }

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() { Vec::new() } else { self.ticks.clone() }
    }
}

/// The most ticks that fit on `area`: (abscissae, ordinates), one per ~90 px across
/// and ~40 px up.
fn max_ticks(area: &Area) -> (usize, usize) {
    let (w, h) = area.dim_in_pixel();
    ((w as usize / 90).clamp(3, 12), (h as usize / 40).clamp(3, 10))
}

/// "fast — U = 17 m/s, R = 1 MΩ", the quantities given (a swept one is left out).
pub fn title(what: &str, preset: &str, flow_speed: Option<f64>, load: Option<f64>) -> String {
    let mut fixed = Vec::new();
    if let Some(u) = flow_speed {
        fixed.push(format!("U = {} m/s", number(u, 3)));
    }
    if let Some(r) = load {
        fixed.push(format!("R = {}", si(r, "Ohm", 3)));
    }
    let head = if what.is_empty() { preset.to_owned() } else { format!("{what}: {preset}") };
    if fixed.is_empty() { head } else { format!("{head} — {}", fixed.join(", ")) }
}

#[derive(Clone, Copy, PartialEq)]
enum Shape {
    Up,
    Down,
    Circle,
}

#[derive(Clone, Copy, PartialEq)]
enum Quality {
    Settled,
    Unsettled,
    Discarded,
}

struct Curve {
    label: String,
    color: RGBColor,
    shape: Shape,
    dashed: bool,
    points: Vec<(f64, f64, Quality)>,
}

/// A panel of a sweep figure; the points of its curves and lines are in SI units.
struct Panel<'a> {
    caption: &'a str,
    /// Abscissa: quantity, SI unit ("" for none).
    x: (&'a str, &'a str),
    /// Ordinate: quantity, SI unit.
    y: (&'a str, &'a str),
    log_x: bool,
    curves: Vec<Curve>,
    /// Vertical lines: abscissa, legend label, colour.
    vlines: Vec<(f64, String, RGBColor)>,
    /// Whether this panel carries the legend (one panel of a figure does).
    legend: bool,
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(200, 30, 30),
    RGBColor(30, 60, 200),
    RGBColor(20, 20, 20),
    RGBColor(0, 140, 70),
    RGBColor(150, 60, 180),
    RGBColor(220, 130, 0),
];

fn quality(p: &Point) -> Quality {
    match (p.status.as_str(), p.settled) {
        ("ok", true) => Quality::Settled,
        ("ok", false) => Quality::Unsettled,
        _ => Quality::Discarded,
    }
}

/// One curve per (series, values of the other axes), in the order they first appear.
fn curves(points: &[Point], axis: &str, y: impl Fn(&Point) -> f64) -> Vec<Curve> {
    let mut keys: Vec<(String, String)> = Vec::new();
    for p in points {
        let key = (p.series.clone(), p.others(axis));
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    let groups: Vec<&String> = {
        let mut g: Vec<&String> = Vec::new();
        for (_, others) in &keys {
            if !g.contains(&others) {
                g.push(others);
            }
        }
        g
    };
    keys.iter()
        .map(|(series, others)| {
            let (shape, name, color_by_series) = match series.as_str() {
                "up" => (Shape::Up, "increasing U (from the previous point)", PALETTE[0]),
                "down" => (Shape::Down, "decreasing U (from the previous point)", PALETTE[1]),
                _ => (Shape::Circle, "from rest", PALETTE[2]),
            };
            let name = if axis == "flow_speed" {
                name.to_owned()
            } else {
                match series.as_str() {
                    "up" => "increasing (from the previous point)".to_owned(),
                    "down" => "decreasing (from the previous point)".to_owned(),
                    _ => "from rest".to_owned(),
                }
            };
            let color = if groups.len() > 1 {
                PALETTE[groups.iter().position(|g| *g == others).unwrap_or(0) % PALETTE.len()]
            } else {
                color_by_series
            };
            let mut pts: Vec<(f64, f64, Quality)> = points
                .iter()
                .filter(|p| &p.series == series && &p.others(axis) == others)
                .map(|p| (p.x(axis), y(p), quality(p)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            Curve {
                label: if others.is_empty() { name } else { format!("{name}, {others}") },
                color,
                shape,
                dashed: shape == Shape::Circle,
                points: pts,
            }
        })
        .collect()
}

fn range(values: impl Iterator<Item = f64>, from_zero: bool) -> (f64, f64) {
    let (mut lo, mut hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if from_zero {
        lo = lo.min(0.0);
    }
    if hi - lo <= 0.0 {
        let d = if hi == 0.0 { 1.0 } else { hi.abs() * 0.1 };
        lo -= d;
        hi += d;
    }
    let pad = 0.06 * (hi - lo);
    (if from_zero && lo == 0.0 { 0.0 } else { lo - pad }, hi + pad)
}

/// A chart on `area` with the two axes (and, with `text`, the caption, the tick
/// labels and the axis descriptions).
fn chart<'a, 'b>(
    area: &'a Area<'b>,
    caption: &str,
    (x, x_quantity): (&Axis, &str),
    (y, y_quantity): (&Axis, &str),
    text: bool,
) -> Result<ChartContext<'a, BitMapBackend<'b>, Cartesian2d<Ticked, Ticked>>, String> {
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let mut builder = ChartBuilder::on(area);
    builder.margin(12).x_label_area_size(if text { 40 } else { 0 }).y_label_area_size(if text {
        75
    } else {
        0
    });
    if text {
        builder.caption(caption, ("sans-serif", 20));
    }
    let mut chart = builder.build_cartesian_2d(x.coord(), y.coord()).map_err(|x| e(&x))?;
    if text {
        chart
            .configure_mesh()
            .x_desc(x.desc(x_quantity))
            .y_desc(y.desc(y_quantity))
            .x_label_formatter(&|v| x.label(*v))
            .y_label_formatter(&|v| y.label(*v))
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|x| e(&x))?;
    }
    Ok(chart)
}

fn draw_panel(area: &Area, panel: &Panel, text: bool, y_from_zero: bool) -> Result<(), String> {
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let xs = panel
        .curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.0))
        .chain(panel.vlines.iter().map(|v| v.0));
    let x_axis = if panel.log_x {
        Axis::log(range(xs.map(f64::log10), false), panel.x.1)
    } else {
        Axis::linear(range(xs, false), panel.x.1, true, max_ticks(area).0)
    };
    let y_axis = Axis::linear(
        range(panel.curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)), y_from_zero),
        panel.y.1,
        true,
        max_ticks(area).1,
    );
    let (y0, y1) = (y_axis.lo, y_axis.hi);
    let mut chart = chart(area, panel.caption, (&x_axis, panel.x.0), (&y_axis, panel.y.0), text)?;
    let at = |x: f64, y: f64| (x_axis.at(x), y_axis.at(y));
    for c in &panel.curves {
        let color = c.color;
        let line: Vec<(f64, f64)> =
            c.points.iter().filter(|p| p.0.is_finite() && p.1.is_finite()).map(|p| at(p.0, p.1)).collect();
        let series = if c.dashed {
            chart.draw_series(DashedLineSeries::new(line, 6, 4, color.stroke_width(1))).map_err(|x| e(&x))?
        } else {
            chart.draw_series(LineSeries::new(line, color.stroke_width(2))).map_err(|x| e(&x))?
        };
        let series = series.label(c.label.as_str());
        match c.shape {
            Shape::Up => series.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (24, 0)], color)
                    + Polygon::new(vec![(12, -6), (6, 5), (18, 5)], color.filled())
            }),
            Shape::Down => series.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (24, 0)], color)
                    + Polygon::new(vec![(12, 6), (6, -5), (18, -5)], color.filled())
            }),
            Shape::Circle => series.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (24, 0)], color)
                    + Circle::new((12, 0), 5, color.filled())
            }),
        };
        for &(x, y, q) in &c.points {
            if !(x.is_finite() && y.is_finite()) {
                continue;
            }
            let at = at(x, y);
            let filled = q == Quality::Settled;
            let stroke = color.stroke_width(2);
            let r = if q == Quality::Discarded {
                chart.draw_series(once(EmptyElement::at(at) + Cross::new((0, 0), 7, stroke)))
            } else {
                match (c.shape, filled) {
                    (Shape::Circle, true) => {
                        chart.draw_series(once(EmptyElement::at(at) + Circle::new((0, 0), 5, color.filled())))
                    }
                    (Shape::Circle, false) => {
                        chart.draw_series(once(EmptyElement::at(at) + Circle::new((0, 0), 5, stroke)))
                    }
                    (shape, true) => {
                        let s = if shape == Shape::Up { 1 } else { -1 };
                        chart.draw_series(once(
                            EmptyElement::at(at)
                                + Polygon::new(vec![(0, -7 * s), (-7, 6 * s), (7, 6 * s)], color.filled()),
                        ))
                    }
                    (shape, false) => {
                        let s = if shape == Shape::Up { 1 } else { -1 };
                        chart.draw_series(once(
                            EmptyElement::at(at)
                                + PathElement::new(
                                    vec![(0, -7 * s), (-7, 6 * s), (7, 6 * s), (0, -7 * s)],
                                    stroke,
                                ),
                        ))
                    }
                }
            };
            r.map_err(|x| e(&x))?;
        }
    }
    for (x, label, color) in &panel.vlines {
        let color = *color;
        chart
            .draw_series(DashedLineSeries::new(
                vec![(x_axis.at(*x), y0), (x_axis.at(*x), y1)],
                8,
                5,
                color.stroke_width(2),
            ))
            .map_err(|x| e(&x))?
            .label(label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2)));
    }
    if text && panel.legend {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(|x| e(&x))?;
    }
    Ok(())
}

fn title_and_panels<'a>(
    path: &'a Path,
    size: (u32, u32),
    title: &str,
    grid: (usize, usize),
) -> Result<(Area<'a>, Vec<Area<'a>>, bool), String> {
    let text = crate::run::fonts();
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|x| x.to_string())?;
    let body = if text {
        let (top, body) = root.split_vertically(36);
        top.titled(title, ("sans-serif", 22)).map_err(|x| x.to_string())?;
        body
    } else {
        root.clone()
    };
    let panels = body.split_evenly(grid);
    Ok((root, panels, text))
}

/// Fig. 9 of the paper: (a) frequency, (b) RMS tip displacement, (c) RMS voltage
/// against the flow speed, up and down sweeps and from-rest points distinguished.
pub fn fig9(path: &Path, points: &[Point], title: &str) -> Result<(), String> {
    let (root, panels, text) = title_and_panels(path, (1800, 600), title, (1, 3))?;
    let specs: [PanelSpec; 3] = [
        ("(a) frequency", "frequency", "Hz", |p| p.frequency),
        ("(b) RMS tip displacement", "RMS tip displacement", "m", |p| p.rms_tip_displacement),
        ("(c) RMS voltage", "RMS voltage", "V", |p| p.rms_voltage),
    ];
    for (area, (caption, quantity, unit, y)) in panels.iter().zip(specs) {
        let panel = Panel {
            caption,
            x: ("flow speed U", "m/s"),
            y: (quantity, unit),
            log_x: false,
            curves: curves(points, "flow_speed", y),
            vlines: Vec::new(),
            legend: caption.starts_with("(b)"),
        };
        draw_panel(area, &panel, text, caption != "(a) frequency")?;
    }
    root.present().map_err(|x| x.to_string())
}

/// The largest mean power of a load sweep among the points that ended normally.
#[derive(Clone, Copy, Debug)]
pub struct Measured {
    /// Load of the largest mean power on the grid \[Ω\].
    pub r_grid: f64,
    /// Vertex of the parabola in log R through it and its neighbours \[Ω\] (the grid
    /// value when it is at an end of the grid).
    pub r_refined: f64,
    /// Largest mean power on the grid \[W\].
    pub power: f64,
    /// False when the largest power is at an end of the grid (the optimum may lie
    /// beyond it).
    pub interior: bool,
}

/// The optimum of a load sweep: measured, and R_opt ≈ 1/(ωC^S).
#[derive(Clone, Debug)]
pub struct LoadOptimum {
    /// From the points with status ok, when there are at least three.
    pub measured: Option<Measured>,
    /// Frequency of the point of largest mean power (among the ok points if any has a
    /// frequency, else among all points) \[Hz\].
    pub frequency: f64,
    /// Status of that point.
    pub frequency_status: String,
    /// 1/(ωC^S) with ω = 2π·frequency \[Ω\] (NaN without C^S or frequency).
    pub r_formula: f64,
}

/// [`LoadOptimum`] of a load sweep's points; `None` when no point has a frequency.
pub fn load_optimum(points: &[Point], capacitance: Option<f64>) -> Option<LoadOptimum> {
    let r = |p: &Point| p.x("load_resistance");
    let mut ok: Vec<&Point> =
        points.iter().filter(|p| p.status == "ok" && p.mean_power.is_finite() && r(p) > 0.0).collect();
    ok.sort_by(|a, b| r(a).total_cmp(&r(b)));
    let largest = |ps: &[&Point]| -> Option<(usize, f64)> {
        ps.iter().enumerate().max_by(|a, b| a.1.mean_power.total_cmp(&b.1.mean_power)).map(|(k, p)| (k, r(p)))
    };
    let measured = (ok.len() >= 3).then(|| largest(&ok)).flatten().map(|(k, r_grid)| {
        let interior = k > 0 && k + 1 < ok.len();
        let r_refined = if interior {
            let (x0, x1, x2) = (r(ok[k - 1]).ln(), r_grid.ln(), r(ok[k + 1]).ln());
            let (y0, y1, y2) = (ok[k - 1].mean_power, ok[k].mean_power, ok[k + 1].mean_power);
            // vertex of the parabola through the three points
            let num = (x1 - x0).powi(2) * (y1 - y2) - (x1 - x2).powi(2) * (y1 - y0);
            let den = (x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0);
            if den != 0.0 { (x1 - 0.5 * num / den).exp() } else { r_grid }
        } else {
            r_grid
        };
        Measured { r_grid, r_refined, power: ok[k].mean_power, interior }
    });
    let with_frequency = |ps: Vec<&Point>| -> Option<Point> {
        ps.into_iter()
            .filter(|p| p.frequency.is_finite() && p.mean_power.is_finite())
            .max_by(|a, b| a.mean_power.total_cmp(&b.mean_power))
            .cloned()
    };
    let at = with_frequency(ok.clone()).or_else(|| with_frequency(points.iter().collect()))?;
    let omega = 2.0 * std::f64::consts::PI * at.frequency;
    Some(LoadOptimum {
        measured,
        frequency: at.frequency,
        frequency_status: at.status.clone(),
        r_formula: capacitance.map_or(f64::NAN, |c| 1.0 / (omega * c)),
    })
}

/// Mean power against the load, with R_opt ≈ 1/(ωC^S) marked.
pub fn power_vs_load(
    path: &Path,
    points: &[Point],
    capacitance: Option<f64>,
    title: &str,
) -> Result<(), String> {
    let (root, panels, text) = title_and_panels(path, (1000, 650), title, (1, 1))?;
    let mut vlines = Vec::new();
    if let Some(opt) = load_optimum(points, capacitance) {
        if opt.r_formula.is_finite() {
            vlines.push((
                opt.r_formula,
                format!(
                    "1/(ωC^S) = {} (f = {} Hz{}, C^S = {})",
                    si(opt.r_formula, "Ohm", 3),
                    number(opt.frequency, 4),
                    if opt.frequency_status == "ok" {
                        String::new()
                    } else {
                        format!(" of a {} point", opt.frequency_status)
                    },
                    si(capacitance.unwrap_or(f64::NAN), "F", 3)
                ),
                PALETTE[3],
            ));
        }
        if let Some(m) = opt.measured {
            let end = if m.interior { "" } else { ", at the end of the grid" };
            vlines.push((
                m.r_refined,
                format!("measured optimum {}{end}", si(m.r_refined, "Ohm", 3)),
                PALETTE[4],
            ));
        }
    }
    let panel = Panel {
        caption: "mean power against load resistance",
        x: ("load resistance R", "Ohm"),
        y: ("mean power", "W"),
        log_x: true,
        curves: curves(points, "load_resistance", |p| p.mean_power),
        vlines,
        legend: true,
    };
    draw_panel(&panels[0], &panel, text, true)?;
    root.present().map_err(|x| x.to_string())
}

/// Frequency, RMS tip displacement, RMS voltage and mean power against any axis.
pub fn against_axis(path: &Path, points: &[Point], axis: &str, title: &str) -> Result<(), String> {
    let (root, panels, text) = title_and_panels(path, (1400, 900), title, (2, 2))?;
    let xs: Vec<f64> = points.iter().map(|p| p.x(axis)).filter(|x| x.is_finite()).collect();
    let (lo, hi) = xs.iter().fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
    let log_x = lo > 0.0 && hi / lo >= 100.0;
    let specs: [PanelSpec; 4] = [
        ("(a) frequency", "frequency", "Hz", |p| p.frequency),
        ("(b) RMS tip displacement", "RMS tip displacement", "m", |p| p.rms_tip_displacement),
        ("(c) RMS voltage", "RMS voltage", "V", |p| p.rms_voltage),
        ("(d) mean power", "mean power", "W", |p| p.mean_power),
    ];
    let x_unit = variables::by_name(axis).and_then(|v| v.unit).unwrap_or("");
    for (area, (caption, quantity, unit, y)) in panels.iter().zip(specs) {
        let panel = Panel {
            caption,
            x: (axis, x_unit),
            y: (quantity, unit),
            log_x,
            curves: curves(points, axis, y),
            vlines: Vec::new(),
            legend: caption.starts_with("(b)"),
        };
        draw_panel(area, &panel, text, caption != "(a) frequency")?;
    }
    root.present().map_err(|x| x.to_string())
}

/// One panel of a time-trace figure: caption, quantity, SI unit, values (one per
/// time), colour.
pub struct Trace<'a> {
    pub caption: &'a str,
    pub quantity: &'a str,
    pub unit: &'a str,
    pub values: Vec<f64>,
    pub color: RGBColor,
}

/// Blue (tip displacement), red (voltage), green (power).
pub const TRACE_COLORS: [RGBColor; 3] = [PALETTE[1], PALETTE[0], PALETTE[3]];

/// Quantities against time, one panel each, stacked (`cargo xtask run`'s plot and
/// Fig. 8).
pub fn traces(
    path: &Path,
    size: (u32, u32),
    title: &str,
    time: &[f64],
    traces: &[Trace],
) -> Result<(), String> {
    let (root, panels, text) = title_and_panels(path, size, title, (traces.len(), 1))?;
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let t_max = time.last().copied().filter(|t| *t > 0.0).unwrap_or(1.0);
    let x_axis = Axis::linear((0.0, t_max), "s", false, max_ticks(&root).0);
    for (area, trace) in panels.iter().zip(traces) {
        let y_axis =
            Axis::linear(range(trace.values.iter().copied(), false), trace.unit, true, max_ticks(area).1);
        let mut chart = chart(area, trace.caption, (&x_axis, "time"), (&y_axis, trace.quantity), text)?;
        let line = time.iter().zip(&trace.values).map(|(t, v)| (*t, y_axis.at(*v)));
        chart.draw_series(LineSeries::new(line, trace.color.stroke_width(1))).map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| x.to_string())
}

/// Fig. 8 of the paper: tip displacement and voltage against time (from a trace CSV:
/// time, tip_displacement, voltage, …).
pub fn fig8(path: &Path, trace: &[(f64, f64, f64)], displacement: &str, title: &str) -> Result<(), String> {
    let time: Vec<f64> = trace.iter().map(|r| r.0).collect();
    let caption = format!("(a) {displacement}");
    let panels = [
        Trace {
            caption: &caption,
            quantity: displacement,
            unit: "m",
            values: trace.iter().map(|r| r.1).collect(),
            color: TRACE_COLORS[0],
        },
        Trace {
            caption: "(b) voltage",
            quantity: "voltage",
            unit: "V",
            values: trace.iter().map(|r| r.2).collect(),
            color: TRACE_COLORS[1],
        },
    ];
    traces(path, (1200, 800), title, &time, &panels)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_a_tick_at_zero_reads_0() {
        // the range of a trace that starts at rest: plotters' own ticks printed 3.47e-18
        let (ticks, step) = round_ticks(-0.0412, 0.0398, 10);
        assert_eq!(step, 0.01);
        assert_eq!(tick_label(3.47e-18, step), "0");
        let labels: Vec<String> = ticks.iter().map(|v| tick_label(*v, step)).collect();
        assert_eq!(labels, ["-0.04", "-0.03", "-0.02", "-0.01", "0", "0.01", "0.02", "0.03"]);
        let (ticks, step) = round_ticks(0.1, 2.0, 10);
        assert_eq!(step, 0.2);
        assert_eq!(tick_label(ticks[0], step), "0.2");
        assert_eq!(tick_label(3.0 * 0.1, 0.1), "0.3", "no floating-point tail");
        let (_, step) = round_ticks(26.4, 28.9, 10);
        assert_eq!(step, 0.5, "1-2-5 steps");
    }

    #[test]
    fn si_prefixes_follow_the_magnitude() {
        assert_eq!(si(0.02755, "m", 4), "27.55 mm");
        assert_eq!(si(15.25, "V", 4), "15.25 V");
        assert_eq!(si(2.326e-4, "W", 4), "232.6 µW");
        assert_eq!(si(1e6, "Ohm", 3), "1 MΩ");
        assert_eq!(si(7.234e6, "Ohm", 3), "7.23 MΩ");
        assert_eq!(si(0.0, "V", 3), "0 V");
        assert_eq!(number(17.0, 3), "17");
        let axis = Axis::linear((-0.04, 0.04), "m", true, 8);
        assert_eq!((axis.unit.as_str(), axis.at(0.02)), ("mm", 20.0));
        assert_eq!(axis.desc("tip displacement"), "tip displacement [mm]");
    }

    #[test]
    fn a_logarithmic_axis_has_its_ticks_at_decades() {
        let axis = Axis::log((4.9, 9.1), "Ohm");
        assert_eq!(axis.ticks, [5.0, 6.0, 7.0, 8.0, 9.0]);
        let labels: Vec<String> = axis.ticks.iter().map(|v| axis.label(*v)).collect();
        assert_eq!(labels, ["100 kΩ", "1 MΩ", "10 MΩ", "100 MΩ", "1 GΩ"]);
        assert_eq!(Axis::log((5.9, 7.1), "Ohm").ticks.len(), 4, "1, 2, 5 × the decades in a short range");
    }

    #[test]
    fn titles_name_the_preset_and_the_fixed_inputs() {
        assert_eq!(title("", "fast", Some(17.0), Some(1e6)), "fast — U = 17 m/s, R = 1 MΩ");
        assert_eq!(title("load sweep", "paper", Some(15.0), None), "load sweep: paper — U = 15 m/s");
    }
}
