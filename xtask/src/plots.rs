//! The sweep and paper figures (plotters, as `cargo xtask run`'s).
//!
//! Markers: ▲ the up sweep, ▼ the down sweep, ● points started from rest; filled when
//! the point settled, hollow when it did not (the value is that of its last window),
//! × when the FMU discarded a step (the value is that of the data up to then).

use std::iter::once;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::sweep::Point;

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
/// A panel of a sweep figure: caption, ordinate label, ordinate of a point.
type PanelSpec = (&'static str, &'static str, fn(&Point) -> f64);
/// A panel of Fig. 8: caption, ordinate label, ordinate of a trace row, colour.
type TracePanel = (&'static str, &'static str, fn(&(f64, f64, f64)) -> f64, RGBColor);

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

struct Panel<'a> {
    caption: &'a str,
    x_desc: &'a str,
    y_desc: &'a str,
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

fn ticks(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-2 {
        format!("{v:.1e}")
    } else {
        format!("{v:.3}").trim_end_matches('0').trim_end_matches('.').to_owned()
    }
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

fn draw_panel(area: &Area, panel: &Panel, text: bool, y_from_zero: bool) -> Result<(), String> {
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let tx = |x: f64| if panel.log_x { x.log10() } else { x };
    let xs = panel
        .curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| tx(p.0)))
        .chain(panel.vlines.iter().map(|v| tx(v.0)));
    let (x0, x1) = range(xs, false);
    let (y0, y1) = range(panel.curves.iter().flat_map(|c| c.points.iter().map(|p| p.1)), y_from_zero);
    let mut builder = ChartBuilder::on(area);
    builder.margin(12).x_label_area_size(if text { 40 } else { 0 }).y_label_area_size(if text {
        75
    } else {
        0
    });
    if text {
        builder.caption(panel.caption, ("sans-serif", 20));
    }
    let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(|x| e(&x))?;
    if text {
        let log = panel.log_x;
        chart
            .configure_mesh()
            .x_desc(panel.x_desc)
            .y_desc(panel.y_desc)
            .x_label_formatter(&|v| if log { format!("{:.0e}", 10f64.powf(*v)) } else { ticks(*v) })
            .y_label_formatter(&|v| ticks(*v))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(|x| e(&x))?;
    }
    for c in &panel.curves {
        let color = c.color;
        let line: Vec<(f64, f64)> =
            c.points.iter().filter(|p| p.0.is_finite() && p.1.is_finite()).map(|p| (tx(p.0), p.1)).collect();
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
            let at = (tx(x), y);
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
            .draw_series(DashedLineSeries::new(vec![(tx(*x), y0), (tx(*x), y1)], 8, 5, color.stroke_width(2)))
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
        ("(a) frequency", "frequency [Hz]", |p| p.frequency),
        ("(b) RMS tip displacement", "RMS tip displacement [mm]", |p| 1e3 * p.rms_tip_displacement),
        ("(c) RMS voltage", "RMS voltage [V]", |p| p.rms_voltage),
    ];
    for (area, (caption, y_desc, y)) in panels.iter().zip(specs) {
        let panel = Panel {
            caption,
            x_desc: "flow speed U [m/s]",
            y_desc,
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
                    "1/(ωC^S) = {:.3e} Ohm (f = {:.3} Hz{}, C^S = {:.4} nF)",
                    opt.r_formula,
                    opt.frequency,
                    if opt.frequency_status == "ok" {
                        String::new()
                    } else {
                        format!(" of a {} point", opt.frequency_status)
                    },
                    capacitance.unwrap_or(f64::NAN) * 1e9
                ),
                PALETTE[3],
            ));
        }
        if let Some(m) = opt.measured {
            let end = if m.interior { "" } else { ", at the end of the grid" };
            vlines.push((m.r_refined, format!("measured optimum {:.3e} Ohm{end}", m.r_refined), PALETTE[4]));
        }
    }
    let panel = Panel {
        caption: "mean power against load resistance",
        x_desc: "load resistance R [Ohm]",
        y_desc: "mean power [µW]",
        log_x: true,
        curves: curves(points, "load_resistance", |p| 1e6 * p.mean_power),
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
        ("(a) frequency", "frequency [Hz]", |p| p.frequency),
        ("(b) RMS tip displacement", "RMS tip displacement [mm]", |p| 1e3 * p.rms_tip_displacement),
        ("(c) RMS voltage", "RMS voltage [V]", |p| p.rms_voltage),
        ("(d) mean power", "mean power [µW]", |p| 1e6 * p.mean_power),
    ];
    for (area, (caption, y_desc, y)) in panels.iter().zip(specs) {
        let panel = Panel {
            caption,
            x_desc: axis,
            y_desc,
            log_x,
            curves: curves(points, axis, y),
            vlines: Vec::new(),
            legend: caption.starts_with("(b)"),
        };
        draw_panel(area, &panel, text, caption != "(a) frequency")?;
    }
    root.present().map_err(|x| x.to_string())
}

/// Fig. 8 of the paper: tip displacement and voltage against time (from a trace CSV:
/// time, tip_displacement, voltage, …).
pub fn fig8(path: &Path, trace: &[(f64, f64, f64)], title: &str) -> Result<(), String> {
    let (root, panels, text) = title_and_panels(path, (1200, 800), title, (2, 1))?;
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let t_max = trace.last().map_or(1.0, |r| r.0);
    let series: [TracePanel; 2] = [
        ("(a) tip displacement", "tip displacement [mm]", |r| 1e3 * r.1, PALETTE[1]),
        ("(b) voltage", "voltage [V]", |r| r.2, PALETTE[0]),
    ];
    for (area, (caption, y_desc, y, color)) in panels.iter().zip(series) {
        let (y0, y1) = range(trace.iter().map(y), false);
        let mut builder = ChartBuilder::on(area);
        builder.margin(12).x_label_area_size(if text { 40 } else { 0 }).y_label_area_size(if text {
            75
        } else {
            0
        });
        if text {
            builder.caption(caption, ("sans-serif", 20));
        }
        let mut chart = builder.build_cartesian_2d(0.0..t_max, y0..y1).map_err(|x| e(&x))?;
        if text {
            chart
                .configure_mesh()
                .x_desc("time [s]")
                .y_desc(y_desc)
                .y_label_formatter(&|v| ticks(*v))
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(|x| e(&x))?;
        }
        chart
            .draw_series(LineSeries::new(trace.iter().map(|r| (r.0, y(r))), color.stroke_width(2)))
            .map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| x.to_string())
}
