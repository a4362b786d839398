//! The comparison figures: Fig. 9 / Table 2 (per-sample cost, means with their spread and
//! paper eq. (64), the transient/steady split) and the robustness studies: sensitivity (a
//! forest plot of EP), robustness (curves per sweep and a heat map of the grid) and
//! tuning variance (held-out J per controller over tuning seeds).

use crate::PlotError;
use crate::data::{Csv, StudyDir};
use crate::draw::*;
use crate::error::draw_err;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::collections::BTreeMap;
use std::ops::Range;

fn push_unique(v: &mut Vec<String>, s: &str) {
    if !v.iter().any(|x| x == s) {
        v.push(s.to_string());
    }
}

/// Draws a text at chart coordinates (on the chart's drawing area, pixel-offset).
fn text_at<DB: DrawingBackend>(
    chart: &ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    area: &DrawingArea<DB, Shift>,
    at: (f64, f64),
    offset: (i32, i32),
    text: String,
    style: TextStyle<'_>,
) -> Result<(), PlotError> {
    let (px, py) = chart.backend_coord(&at);
    let (ox, oy) = area.get_base_pixel();
    area.draw(&Text::new(
        text,
        (px - ox + offset.0, py - oy + offset.1),
        style,
    ))
    .map_err(draw_err)
}

// ---------------------------------------------------------------------------------------
// Fig. 9 / Table 2

/// One controller's Table 2 data.
struct Ctl {
    name: String,
    /// (sample, J).
    samples: Vec<(usize, f64)>,
    /// The paper's per-sample J (samples 1–8), when printed.
    paper: Vec<(usize, f64)>,
    paper_mean: Option<f64>,
    /// EP of ans over this one (%), its interval, the paper's EP.
    ep: Option<(f64, f64, f64, Option<f64>)>,
    /// Mean transient and steady parts (when finite).
    split: Option<(f64, f64)>,
}

/// Fig. 9: the comparison of Table 2.
pub(crate) struct Fig9 {
    ctls: Vec<Ctl>,
    first: String,
    split_samples: usize,
    ep_samples: usize,
}

impl Fig9 {
    /// Reads `table2/runs.csv`, `table2.csv`, `table2_stats.csv`, `decomposition.csv`.
    pub fn load(s: &StudyDir) -> Result<Fig9, PlotError> {
        let runs = s.csv("runs.csv")?;
        let (cc, cs, ck) = (
            runs.col("controller")?,
            runs.col("sample")?,
            runs.col("cost")?,
        );
        let mut order = Vec::new();
        let mut samples: BTreeMap<String, Vec<(usize, f64)>> = BTreeMap::new();
        for r in 0..runs.rows.len() {
            let c = runs.text(r, cc).to_string();
            let k: usize = runs.text(r, cs).parse().map_err(|_| {
                runs.error(format!(
                    "row {}, column `sample`: not a whole number",
                    r + 1
                ))
            })?;
            push_unique(&mut order, &c);
            samples.entry(c).or_default().push((k, runs.num(r, ck)?));
        }
        if order.is_empty() {
            return Err(runs.error("holds no runs"));
        }
        let table = s.csv("table2.csv")?;
        let sample_col = table.col("sample")?;
        let mut paper: BTreeMap<String, Vec<(usize, f64)>> = BTreeMap::new();
        let mut paper_mean: BTreeMap<String, f64> = BTreeMap::new();
        for (j, h) in table.headers.iter().enumerate() {
            let Some(c) = h.strip_prefix("paper_") else {
                continue;
            };
            for r in 0..table.rows.len() {
                let label = table.text(r, sample_col);
                if let Ok(k) = label.parse::<usize>() {
                    if let Some(v) = table.opt(r, j)? {
                        paper.entry(c.to_string()).or_default().push((k, v));
                    }
                } else if label == "mean"
                    && let Some(v) = table.opt(r, j)?
                {
                    paper_mean.insert(c.to_string(), v);
                }
            }
        }
        let stats = s.csv("table2_stats.csv")?;
        let (ss, sc, se, sl, sh, sp) = (
            stats.col("samples")?,
            stats.col("controller")?,
            stats.col("enhancement_percent")?,
            stats.col("enhancement_low")?,
            stats.col("enhancement_high")?,
            stats.col("paper_enhancement_percent")?,
        );
        // EP from the view of the paper's eight samples when there is one, else the first.
        let views: Vec<usize> = (0..stats.rows.len())
            .filter_map(|r| stats.text(r, ss).parse().ok())
            .collect();
        let ep_samples = if views.contains(&8) {
            8
        } else {
            views.first().copied().unwrap_or(0)
        };
        let mut ep = BTreeMap::new();
        for r in 0..stats.rows.len() {
            if stats.text(r, ss).parse::<usize>().ok() != Some(ep_samples) {
                continue;
            }
            if let (Some(e), Some(l), Some(h)) =
                (stats.opt(r, se)?, stats.opt(r, sl)?, stats.opt(r, sh)?)
            {
                ep.insert(stats.text(r, sc).to_string(), (e, l, h, stats.opt(r, sp)?));
            }
        }
        let dec = s.csv("decomposition.csv")?;
        let (ds, dc, dt, dst) = (
            dec.col("samples")?,
            dec.col("controller")?,
            dec.col("cost_transient")?,
            dec.col("cost_steady")?,
        );
        let split_samples = (0..dec.rows.len())
            .filter_map(|r| dec.text(r, ds).parse::<usize>().ok())
            .max()
            .unwrap_or(0);
        let mut split = BTreeMap::new();
        for r in 0..dec.rows.len() {
            if dec.text(r, ds).parse::<usize>().ok() != Some(split_samples) {
                continue;
            }
            if let (Some(t), Some(st)) = (dec.opt(r, dt)?, dec.opt(r, dst)?) {
                split.insert(dec.text(r, dc).to_string(), (t, st));
            }
        }
        let ctls = order
            .iter()
            .map(|c| Ctl {
                name: c.clone(),
                samples: samples.remove(c).unwrap_or_default(),
                paper: paper.remove(c).unwrap_or_default(),
                paper_mean: paper_mean.get(c).copied(),
                ep: ep.get(c).copied(),
                split: split.get(c).copied(),
            })
            .collect();
        Ok(Fig9 {
            ctls,
            first: order[0].clone(),
            split_samples,
            ep_samples,
        })
    }
}

impl Figure for Fig9 {
    fn name(&self) -> String {
        "fig9".into()
    }
    fn size(&self) -> (u32, u32) {
        (1500, 1150)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let n = self.ctls.iter().map(|c| c.samples.len()).max().unwrap_or(0);
        let rest = titled(
            root,
            "Fig. 9 / Table 2 — cost J (eq. 58) of the four controllers on case 1, per sample",
            &format!(
                "{n} disturbance samples (seeds); dashed lines and ◇: the paper's Table 2 (claimed); \
                 EP of eq. (64) = (1 − mean J of {} / mean J of B) · 100 %",
                self.first
            ),
        )?;
        let mut entries: Vec<(Key, String)> = self
            .ctls
            .iter()
            .map(|c| {
                (
                    Key::Line(controller_colour(&c.name), false),
                    controller_label(&c.name),
                )
            })
            .collect();
        if self
            .ctls
            .iter()
            .any(|c| !c.paper.is_empty() || c.paper_mean.is_some())
        {
            entries.push((Key::Diamond(PAPER), "paper (claimed)".into()));
        }
        let rows = legend_rows(&entries, rest.dim_in_pixel().0);
        let (main, leg) = rest.split_vertically(rest.dim_in_pixel().1 - 16 - 24 * rows);
        legend(&leg, &entries)?;
        let (top, bottom) = main.split_vertically(main.dim_in_pixel().1 * 45 / 100);
        let (bl, br) = bottom.split_horizontally(bottom.dim_in_pixel().0 * 55 / 100);
        // (a) per-sample J.
        let a = panel(
            &top,
            "(a) J per sample: ours (solid), the paper's Table 2 (dashed)",
        )?;
        let ys = self.ctls.iter().flat_map(|c| {
            c.samples
                .iter()
                .chain(&c.paper)
                .map(|s| s.1)
                .chain(c.paper_mean)
        });
        let (lo, hi) = finite_range(ys).unwrap_or((1.0, 10.0));
        let axis = Axis::fit(lo, hi, true);
        let kmax = self
            .ctls
            .iter()
            .flat_map(|c| c.samples.iter().map(|s| s.0))
            .max()
            .unwrap_or(1)
            .max(8) as f64;
        let mut chart = ChartBuilder::on(&a)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(0.5f64..kmax + 0.5, axis.range())
            .map_err(draw_err)?;
        let ylab = move |v: &f64| axis.label(*v);
        let xlab = |v: &f64| format!("{}", v.round() as i64);
        let mut mesh = chart.configure_mesh();
        mesh.max_light_lines(0);
        mesh.x_desc("sample (disturbance seed)")
            .y_desc(if axis.log { "J (log scale)" } else { "J" })
            .x_label_formatter(&xlab)
            .y_label_formatter(&ylab)
            .x_labels(kmax.min(30.0) as usize)
            .axis_desc_style(font(15.0))
            .label_style(font(13.0));
        if axis.log {
            mesh.y_labels(0);
        }
        mesh.draw().map_err(draw_err)?;
        if axis.log {
            log_y_ticks(&chart, &a, &axis, 0.5, kmax + 0.5)?;
        }
        for c in &self.ctls {
            let col = controller_colour(&c.name);
            let pts: Vec<(f64, f64)> = c
                .samples
                .iter()
                .map(|(k, v)| (*k as f64, axis.map(*v)))
                .collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)))
                .map_err(draw_err)?;
            chart
                .draw_series(pts.iter().map(|p| Circle::new(*p, 4, col.filled())))
                .map_err(draw_err)?;
            if !c.paper.is_empty() {
                let pp: Vec<(f64, f64)> = c
                    .paper
                    .iter()
                    .map(|(k, v)| (*k as f64, axis.map(*v)))
                    .collect();
                chart
                    .draw_series(DashedLineSeries::new(pp.clone(), 6, 4, col.stroke_width(2)))
                    .map_err(draw_err)?;
                let (ox, oy) = a.get_base_pixel();
                for p in &pp {
                    let (x, y) = chart.backend_coord(p);
                    a.draw(&diamond((x - ox, y - oy), 6, col.stroke_width(2)))
                        .map_err(draw_err)?;
                }
            }
        }
        // (b) means, spread, EP.
        let b = panel(
            &bl,
            &format!(
                "(b) mean J ± sd, samples as dots; EP over {} samples",
                self.ep_samples
            ),
        )?;
        let nc = self.ctls.len() as f64;
        // Bars start at zero: a linear axis.
        let axis = Axis {
            log: false,
            lo: 0.0,
            hi: 1.1 * hi.max(1e-9),
        };
        let mut chart = mean_j_bars(&b, (80, 80), nc, axis.range())?;
        let base = 0.0;
        for (i, c) in self.ctls.iter().enumerate() {
            let col = controller_colour(&c.name);
            let v: Vec<f64> = c.samples.iter().map(|s| s.1).collect();
            let (m, s) = (mean(&v), sd(&v));
            let x = i as f64 + 0.5;
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.3, base), (x + 0.3, axis.map(m))],
                    col.mix(0.6).filled(),
                )))
                .map_err(draw_err)?;
            let lo = (m - s).max(axis.lo);
            chart
                .draw_series([
                    PathElement::new(
                        vec![(x, axis.map(lo)), (x, axis.map(m + s))],
                        BLACK.stroke_width(2),
                    ),
                    PathElement::new(
                        vec![(x - 0.08, axis.map(lo)), (x + 0.08, axis.map(lo))],
                        BLACK.stroke_width(2),
                    ),
                    PathElement::new(
                        vec![(x - 0.08, axis.map(m + s)), (x + 0.08, axis.map(m + s))],
                        BLACK.stroke_width(2),
                    ),
                ])
                .map_err(draw_err)?;
            chart
                .draw_series(v.iter().enumerate().map(|(k, y)| {
                    Circle::new(
                        (x + 0.2 * jitter(k + 13 * i), axis.map(*y)),
                        3,
                        BLACK.mix(0.5).filled(),
                    )
                }))
                .map_err(draw_err)?;
            text_at(
                &chart,
                &b,
                (x, axis.map(m + s)),
                (0, -8),
                fmt_num(m),
                font(14.0).pos(Pos::new(HPos::Center, VPos::Bottom)),
            )?;
            if let Some(pm) = c.paper_mean {
                let (px, py) = chart.backend_coord(&(x, axis.map(pm)));
                let (ox, oy) = b.get_base_pixel();
                b.draw(&diamond((px - ox, py - oy), 8, PAPER.stroke_width(2)))
                    .map_err(draw_err)?;
                text_at(
                    &chart,
                    &b,
                    (x, axis.map(pm)),
                    (12, 0),
                    format!("paper {}", fmt_num(pm)),
                    font(13.0).pos(Pos::new(HPos::Left, VPos::Center)),
                )?;
            }
            let under = font(14.0).pos(Pos::new(HPos::Center, VPos::Top));
            text_at(
                &chart,
                &b,
                (x, base),
                (0, 6),
                controller_label(&c.name),
                under.clone(),
            )?;
            let (ep, paper) = match c.ep {
                Some((e, l, h, p)) => (
                    format!("EP {e:.1} % [{l:.1}, {h:.1}]"),
                    p.map_or(String::new(), |p| format!("paper (claimed) {p:.1} %")),
                ),
                None if c.name == self.first => ("(the reference of EP)".into(), String::new()),
                None => (String::new(), String::new()),
            };
            let small = font_c(12.0, GUIDE).pos(Pos::new(HPos::Center, VPos::Top));
            text_at(&chart, &b, (x, base), (0, 26), ep, small.clone())?;
            text_at(&chart, &b, (x, base), (0, 44), paper, small)?;
        }
        // (c) transient / steady split.
        let c = panel(
            &br,
            &format!(
                "(c) mean J split: transient (t < 5 s) and steady, {} samples",
                self.split_samples
            ),
        )?;
        if self.ctls.iter().all(|c| c.split.is_none()) {
            note(
                &c,
                &[
                    "no transient/steady split:",
                    "decomposition.csv holds no finite",
                    "cost_transient and cost_steady",
                    "(this build of the table2 study leaves them undefined)",
                ],
            )?;
            return Ok(());
        }
        let top_v = self
            .ctls
            .iter()
            .filter_map(|c| c.split.map(|(t, s)| t + s))
            .fold(1e-9f64, f64::max);
        let mut chart = mean_j_bars(&c, (40, 70), nc, 0f64..top_v * 1.12)?;
        for (i, k) in self.ctls.iter().enumerate() {
            let x = i as f64 + 0.5;
            let col = controller_colour(&k.name);
            let under = font(14.0).pos(Pos::new(HPos::Center, VPos::Top));
            text_at(
                &chart,
                &c,
                (x, 0.0),
                (0, 6),
                controller_label(&k.name),
                under,
            )?;
            let Some((t, s)) = k.split else { continue };
            chart
                .draw_series([
                    Rectangle::new([(x - 0.3, 0.0), (x + 0.3, t)], col.filled()),
                    Rectangle::new([(x - 0.3, t), (x + 0.3, t + s)], col.mix(0.35).filled()),
                    Rectangle::new([(x - 0.3, 0.0), (x + 0.3, t + s)], BLACK.stroke_width(1)),
                ])
                .map_err(draw_err)?;
            text_at(
                &chart,
                &c,
                (x, t + s),
                (0, -6),
                format!("{:.0} % transient", 100.0 * t / (t + s).max(1e-300)),
                font(13.0).pos(Pos::new(HPos::Center, VPos::Bottom)),
            )?;
        }
        Ok(())
    }
}

/// A chart of `n` bars of mean J on `area` (margin 10, label areas `(below, left)`): one
/// unit of x a bar, no x labels or vertical mesh lines, `y` linear with [`fmt_tick`] ticks.
fn mean_j_bars<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    (below, left): (u32, u32),
    n: f64,
    y: Range<f64>,
) -> Result<XyChart<'a, DB>, PlotError> {
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(below)
        .y_label_area_size(left)
        .build_cartesian_2d(0f64..n, y)
        .map_err(draw_err)?;
    let ylab = |v: &f64| fmt_tick(*v);
    chart
        .configure_mesh()
        .max_light_lines(0)
        .disable_x_mesh()
        .x_labels(0)
        .y_desc("mean J")
        .y_label_formatter(&ylab)
        .axis_desc_style(font(15.0))
        .label_style(font(13.0))
        .draw()
        .map_err(draw_err)?;
    Ok(chart)
}

// ---------------------------------------------------------------------------------------
// Sensitivity: forest plot

struct ForestRow {
    factor: String,
    level: String,
    /// (baseline, ep, low, high, failures).
    eps: Vec<(String, f64, f64, f64, usize)>,
}

/// The sensitivity forest plot: EP of ans over each baseline per (factor, level).
pub(crate) struct Sensitivity {
    rows: Vec<ForestRow>,
    baselines: Vec<String>,
}

fn parse_usize(csv: &Csv, r: usize, c: usize) -> Result<usize, PlotError> {
    let s = csv.text(r, c);
    if s.is_empty() {
        return Ok(0);
    }
    s.parse().map_err(|_| {
        csv.error(format!(
            "row {}, column `{}`: {s:?} is not a whole number",
            r + 1,
            csv.headers[c]
        ))
    })
}

impl Sensitivity {
    /// Reads `sensitivity/sensitivity.csv`.
    pub fn load(s: &StudyDir) -> Result<Sensitivity, PlotError> {
        let csv = s.csv("sensitivity.csv")?;
        let (cf, cl, cc, ce, clo, chi, cfail) = (
            csv.col("factor")?,
            csv.col("level")?,
            csv.col("controller")?,
            csv.col("ep_percent")?,
            csv.col("ep_low")?,
            csv.col("ep_high")?,
            csv.col("failures")?,
        );
        let mut rows: Vec<ForestRow> = Vec::new();
        let mut baselines = Vec::new();
        for r in 0..csv.rows.len() {
            let (f, l, c) = (csv.text(r, cf), csv.text(r, cl), csv.text(r, cc));
            let idx = match rows.iter().position(|x| x.factor == f && x.level == l) {
                Some(i) => i,
                None => {
                    rows.push(ForestRow {
                        factor: f.into(),
                        level: l.into(),
                        eps: vec![],
                    });
                    rows.len() - 1
                }
            };
            let Some(e) = csv.opt(r, ce)? else { continue };
            let lo = csv.opt(r, clo)?.unwrap_or(e);
            let hi = csv.opt(r, chi)?.unwrap_or(e);
            push_unique(&mut baselines, c);
            let fails = parse_usize(&csv, r, cfail)?;
            rows[idx].eps.push((c.into(), e, lo, hi, fails));
        }
        if rows.is_empty() {
            return Err(csv.error("holds no rows"));
        }
        if baselines.is_empty() {
            return Err(
                csv.error("column `ep_percent` is empty on every row: no enhancement to plot")
            );
        }
        Ok(Sensitivity { rows, baselines })
    }
}

impl Figure for Sensitivity {
    fn name(&self) -> String {
        "sensitivity".into()
    }
    fn size(&self) -> (u32, u32) {
        (1400, (200 + 46 * self.rows.len() as u32).max(420))
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let rest = titled(
            root,
            "Sensitivity — ANSIGWO's enhancement EP (eq. 64) over each baseline, per factor and level",
            "dot = EP from the means, line = its 95 % interval; right of 0: ANSIGWO costs less; ◀ = beyond the axis (value shown)",
        )?;
        let entries: Vec<(Key, String)> = self
            .baselines
            .iter()
            .map(|b| {
                (
                    Key::Dot(controller_colour(b)),
                    format!("over {}", controller_label(b)),
                )
            })
            .collect();
        let (plot, leg) = rest.split_vertically(rest.dim_in_pixel().1 - 40);
        legend(&leg, &entries)?;
        let vals = self
            .rows
            .iter()
            .flat_map(|r| r.eps.iter().flat_map(|e| [e.1, e.2, e.3]))
            .chain([0.0]);
        // EP ≤ 100 % always; below, a diverging controller can reach −10⁵ % and would hide
        // every other row: the axis stops at CLIP and farther values are marked at its edge
        // with their number.
        const CLIP: f64 = -100.0;
        let (lo, hi) = finite_range(vals).unwrap_or((-1.0, 1.0));
        let (lo, hi) = padded(lo.max(CLIP), hi.min(100.0), 0.06);
        let clip = |v: f64| v.clamp(lo, hi);
        let n = self.rows.len() as f64;
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .x_label_area_size(46)
            .y_label_area_size(300)
            .build_cartesian_2d(lo..hi, n..0f64)
            .map_err(draw_err)?;
        let fm = |v: &f64| fmt_tick(*v);
        chart
            .configure_mesh()
            .max_light_lines(0)
            .disable_y_mesh()
            .y_labels(0)
            .x_desc("EP (%)")
            .x_label_formatter(&fm)
            .axis_desc_style(font(15.0))
            .label_style(font(13.0))
            .draw()
            .map_err(draw_err)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.0, 0.0), (0.0, n)],
                BLACK.stroke_width(2),
            )))
            .map_err(draw_err)?;
        let nb = self.baselines.len() as f64;
        let mut last_factor = String::new();
        for (i, row) in self.rows.iter().enumerate() {
            let y = i as f64 + 0.5;
            if i > 0 && row.factor != last_factor {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(lo, i as f64), (hi, i as f64)],
                        RGBColor(200, 200, 200).stroke_width(1),
                    )))
                    .map_err(draw_err)?;
            }
            last_factor = row.factor.clone();
            text_at(
                &chart,
                &plot,
                (lo, y),
                (-12, 0),
                format!("{} = {}", row.factor, row.level),
                font(14.0).pos(Pos::new(HPos::Right, VPos::Center)),
            )?;
            for (b, e, l, h, f) in &row.eps {
                let j = self.baselines.iter().position(|x| x == b).unwrap_or(0) as f64;
                let yy = y + (j - (nb - 1.0) / 2.0) * 0.22;
                let col = controller_colour(b);
                chart
                    .draw_series([PathElement::new(
                        vec![(clip(*l), yy), (clip(*h), yy)],
                        col.stroke_width(3),
                    )])
                    .map_err(draw_err)?;
                if *e < lo {
                    chart
                        .draw_series(std::iter::once(TriangleMarker::new(
                            (lo, yy),
                            7,
                            col.filled(),
                        )))
                        .map_err(draw_err)?;
                    text_at(
                        &chart,
                        &plot,
                        (lo, yy),
                        (10, 0),
                        format!("◀ {} %", fmt_tick(*e)),
                        font_c(12.0, col).pos(Pos::new(HPos::Left, VPos::Center)),
                    )?;
                } else {
                    chart
                        .draw_series(std::iter::once(Circle::new((*e, yy), 5, col.filled())))
                        .map_err(draw_err)?;
                }
                if *f > 0 {
                    text_at(
                        &chart,
                        &plot,
                        (*h, yy),
                        (8, 0),
                        format!("{f} failed"),
                        font_c(12.0, RGBColor(180, 0, 0)).pos(Pos::new(HPos::Left, VPos::Center)),
                    )?;
                }
            }
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------
// Robustness: sweeps and the grid

struct SweepRow {
    sweep: String,
    current: f64,
    hs: f64,
    model_error: f64,
    controller: String,
    mean: f64,
    worst: Option<f64>,
    failure_rate: f64,
}

/// Reads `robustness/robustness.csv`.
pub(crate) struct RobustnessData {
    rows: Vec<SweepRow>,
    controllers: Vec<String>,
}

impl RobustnessData {
    /// Reads `robustness/robustness.csv`.
    pub fn load(s: &StudyDir) -> Result<RobustnessData, PlotError> {
        let csv = s.csv("robustness.csv")?;
        let c: Vec<usize> = [
            "sweep",
            "current",
            "hs",
            "model_error",
            "controller",
            "mean",
            "worst",
            "failure_rate",
        ]
        .iter()
        .map(|n| csv.col(n))
        .collect::<Result<_, _>>()?;
        let mut rows = Vec::new();
        let mut controllers = Vec::new();
        for r in 0..csv.rows.len() {
            let sweep = csv.text(r, c[0]).to_string();
            if !["current", "hs", "model_error", "grid"].contains(&sweep.as_str()) {
                return Err(csv.error(format!(
                    "row {}, column `sweep`: {sweep:?} is not one of current, hs, model_error, grid",
                    r + 1
                )));
            }
            let controller = csv.text(r, c[4]).to_string();
            push_unique(&mut controllers, &controller);
            rows.push(SweepRow {
                sweep,
                current: csv.num(r, c[1])?,
                hs: csv.num(r, c[2])?,
                model_error: csv.num(r, c[3])?,
                controller,
                mean: csv.num(r, c[5])?,
                worst: csv.opt(r, c[6])?,
                failure_rate: csv.opt(r, c[7])?.unwrap_or(0.0),
            });
        }
        if rows.is_empty() {
            return Err(csv.error("holds no rows"));
        }
        Ok(RobustnessData { rows, controllers })
    }

    /// Whether the grid sweep is there.
    pub fn has_grid(&self) -> bool {
        self.rows.iter().any(|r| r.sweep == "grid")
    }
}

/// Curves per sweep: mean (solid) and worst (dashed) J against the swept value.
pub(crate) struct RobustnessCurves<'a>(pub &'a RobustnessData);

fn sweep_value(r: &SweepRow, sweep: &str) -> f64 {
    match sweep {
        "current" => r.current,
        "hs" => r.hs,
        _ => r.model_error,
    }
}

impl Figure for RobustnessCurves<'_> {
    fn name(&self) -> String {
        "robustness".into()
    }
    fn size(&self) -> (u32, u32) {
        (1500, 640)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let d = self.0;
        let rest = titled(
            root,
            "Robustness — J (eq. 58) as one disturbance grows, the others at their defaults",
            "solid: mean over the samples; dashed: worst sample; × marks a setting with failed runs",
        )?;
        let mut entries: Vec<(Key, String)> = d
            .controllers
            .iter()
            .map(|c| (Key::Line(controller_colour(c), false), controller_label(c)))
            .collect();
        entries.push((Key::Line(GUIDE, true), "worst sample".into()));
        let (plot, leg) = rest.split_vertically(rest.dim_in_pixel().1 - 40);
        legend(&leg, &entries)?;
        let sweeps: Vec<&str> = ["current", "hs", "model_error"]
            .into_iter()
            .filter(|s| d.rows.iter().any(|r| r.sweep == *s))
            .collect();
        if sweeps.is_empty() {
            return note(&plot, &["robustness.csv holds only the grid sweep"]);
        }
        let areas = plot.split_evenly((1, sweeps.len()));
        let xlabel = |s: &str| match s {
            "current" => "current speed (m/s)",
            "hs" => "significant wave height H_s (m)",
            _ => "model error (fraction)",
        };
        for (area, sweep) in areas.iter().zip(&sweeps) {
            let rows: Vec<&SweepRow> = d.rows.iter().filter(|r| r.sweep == *sweep).collect();
            let (x0, x1) =
                finite_range(rows.iter().map(|r| sweep_value(r, sweep))).unwrap_or((0.0, 1.0));
            let (x0, x1) = padded(x0, x1, 0.04);
            let (y0, y1) =
                finite_range(rows.iter().flat_map(|r| [Some(r.mean), r.worst]).flatten())
                    .unwrap_or((0.0, 1.0));
            let axis = Axis::fit(y0, y1, true);
            let a = panel(area, &format!("sweep: {sweep}"))?;
            let mut chart = ChartBuilder::on(&a)
                .margin(10)
                .x_label_area_size(44)
                .y_label_area_size(70)
                .build_cartesian_2d(x0..x1, axis.range())
                .map_err(draw_err)?;
            let ylab = move |v: &f64| axis.label(*v);
            let xl = |v: &f64| fmt_tick(*v);
            let mut mesh = chart.configure_mesh();
            mesh.max_light_lines(0);
            mesh.x_desc(xlabel(sweep))
                .y_desc(if axis.log { "J (log scale)" } else { "J" })
                .x_label_formatter(&xl)
                .y_label_formatter(&ylab)
                .axis_desc_style(font(15.0))
                .label_style(font(13.0));
            if axis.log {
                mesh.y_labels(0);
            }
            mesh.draw().map_err(draw_err)?;
            if axis.log {
                log_y_ticks(&chart, &a, &axis, x0, x1)?;
            }
            for c in &d.controllers {
                let col = controller_colour(c);
                let mut pts: Vec<&SweepRow> = rows
                    .iter()
                    .copied()
                    .filter(|r| &r.controller == c)
                    .collect();
                pts.sort_by(|a, b| sweep_value(a, sweep).total_cmp(&sweep_value(b, sweep)));
                chart
                    .draw_series(LineSeries::new(
                        pts.iter()
                            .map(|r| (sweep_value(r, sweep), axis.map(r.mean))),
                        col.stroke_width(3),
                    ))
                    .map_err(draw_err)?;
                chart
                    .draw_series(pts.iter().map(|r| {
                        Circle::new((sweep_value(r, sweep), axis.map(r.mean)), 4, col.filled())
                    }))
                    .map_err(draw_err)?;
                let worst: Vec<(f64, f64)> = pts
                    .iter()
                    .filter_map(|r| r.worst.map(|w| (sweep_value(r, sweep), axis.map(w))))
                    .collect();
                if worst.len() > 1 {
                    chart
                        .draw_series(DashedLineSeries::new(worst, 5, 4, col.stroke_width(1)))
                        .map_err(draw_err)?;
                }
                chart
                    .draw_series(pts.iter().filter(|r| r.failure_rate > 0.0).map(|r| {
                        Cross::new(
                            (sweep_value(r, sweep), axis.map(r.mean)),
                            7,
                            BLACK.stroke_width(2),
                        )
                    }))
                    .map_err(draw_err)?;
            }
        }
        Ok(())
    }
}

/// The grid sweep as heat maps: mean J over current × model error, one panel per
/// controller, one colour scale.
pub(crate) struct RobustnessGrid<'a>(pub &'a RobustnessData);

impl Figure for RobustnessGrid<'_> {
    fn name(&self) -> String {
        "robustness-grid".into()
    }
    fn size(&self) -> (u32, u32) {
        (1400, 1000)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let d = self.0;
        let rows: Vec<&SweepRow> = d.rows.iter().filter(|r| r.sweep == "grid").collect();
        let mut currents: Vec<f64> = rows.iter().map(|r| r.current).collect();
        let mut errors: Vec<f64> = rows.iter().map(|r| r.model_error).collect();
        for v in [&mut currents, &mut errors] {
            v.sort_by(f64::total_cmp);
            v.dedup();
        }
        let (vmin, vmax) = finite_range(rows.iter().map(|r| r.mean)).unwrap_or((0.0, 1.0));
        let log = wants_log(vmin, vmax);
        let scale = |v: f64| {
            if log {
                (v.ln() - vmin.ln()) / (vmax.ln() - vmin.ln()).max(1e-12)
            } else {
                (v - vmin) / (vmax - vmin).max(1e-12)
            }
        };
        let rest = titled(
            root,
            "Robustness grid — mean J over current speed × model error",
            &format!(
                "one colour scale for all controllers ({}: {} … {}); × marks a cell with failed runs",
                if log { "logarithmic" } else { "linear" },
                fmt_num(vmin),
                fmt_num(vmax)
            ),
        )?;
        let (plot, bar) = rest.split_vertically(rest.dim_in_pixel().1 - 60);
        let nc = d.controllers.len().max(1);
        let cols = if nc > 1 { 2 } else { 1 };
        let rws = nc.div_ceil(cols);
        let areas = plot.split_evenly((rws, cols));
        for (area, c) in areas.iter().zip(&d.controllers) {
            let a = panel(area, &controller_label(c))?;
            let nx = currents.len().max(1) as f64;
            let ny = errors.len().max(1) as f64;
            let mut chart = ChartBuilder::on(&a)
                .margin(10)
                .x_label_area_size(44)
                .y_label_area_size(70)
                .build_cartesian_2d(0f64..nx, 0f64..ny)
                .map_err(draw_err)?;
            let cur = currents.clone();
            let err = errors.clone();
            let xl = move |v: &f64| {
                let i = v.floor() as usize;
                if (v - v.floor() - 0.5).abs() < 1e-6 && i < cur.len() {
                    fmt_tick(cur[i])
                } else {
                    String::new()
                }
            };
            let yl = move |v: &f64| {
                let i = v.floor() as usize;
                if (v - v.floor() - 0.5).abs() < 1e-6 && i < err.len() {
                    fmt_tick(err[i])
                } else {
                    String::new()
                }
            };
            chart
                .configure_mesh()
                .max_light_lines(0)
                .disable_mesh()
                .x_labels(currents.len() * 2 + 1)
                .y_labels(errors.len() * 2 + 1)
                .x_desc("current speed (m/s)")
                .y_desc("model error (fraction)")
                .x_label_formatter(&xl)
                .y_label_formatter(&yl)
                .axis_desc_style(font(14.0))
                .label_style(font(13.0))
                .draw()
                .map_err(draw_err)?;
            for r in rows.iter().filter(|r| &r.controller == c) {
                let i = currents.iter().position(|x| *x == r.current).unwrap_or(0) as f64;
                let j = errors.iter().position(|x| *x == r.model_error).unwrap_or(0) as f64;
                let t = scale(r.mean);
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(i, j), (i + 1.0, j + 1.0)],
                        viridis(t).filled(),
                    )))
                    .map_err(draw_err)?;
                let txt = if t > 0.6 { BLACK } else { WHITE };
                text_at(
                    &chart,
                    &a,
                    (i + 0.5, j + 0.5),
                    (0, 0),
                    fmt_num(r.mean),
                    font_c(13.0, txt).pos(Pos::new(HPos::Center, VPos::Center)),
                )?;
                if r.failure_rate > 0.0 {
                    chart
                        .draw_series(std::iter::once(Cross::new(
                            (i + 0.85, j + 0.85),
                            5,
                            RGBColor(200, 0, 0).stroke_width(2),
                        )))
                        .map_err(draw_err)?;
                }
            }
        }
        // Colour bar.
        let (w, _) = bar.dim_in_pixel();
        let (x0, x1) = (200i32, w as i32 - 200);
        let steps = 40;
        for k in 0..steps {
            let f = k as f64 / steps as f64;
            let xa = x0 + ((x1 - x0) as f64 * f) as i32;
            let xb = x0 + ((x1 - x0) as f64 * (f + 1.0 / steps as f64)) as i32 + 1;
            bar.draw(&Rectangle::new(
                [(xa, 8), (xb, 28)],
                viridis(f + 0.5 / steps as f64).filled(),
            ))
            .map_err(draw_err)?;
        }
        let lab = font(13.0).pos(Pos::new(HPos::Center, VPos::Top));
        bar.draw(&Text::new(fmt_num(vmin), (x0, 32), lab.clone()))
            .map_err(draw_err)?;
        bar.draw(&Text::new(fmt_num(vmax), (x1, 32), lab.clone()))
            .map_err(draw_err)?;
        bar.draw(&Text::new("mean J".to_string(), ((x0 + x1) / 2, 32), lab))
            .map_err(draw_err)?;
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------
// Tuning variance

/// Held-out J per controller over tuning seeds: a box and the runs as dots.
pub(crate) struct TuningVariance {
    order: Vec<String>,
    heldout: BTreeMap<String, Vec<f64>>,
    cost: BTreeMap<String, Vec<f64>>,
}

impl TuningVariance {
    /// Reads `tuning-variance/runs.csv`.
    pub fn load(s: &StudyDir) -> Result<TuningVariance, PlotError> {
        let csv = s.csv("runs.csv")?;
        let (cc, ck, ch) = (
            csv.col("controller")?,
            csv.col("cost")?,
            csv.col("heldout_cost")?,
        );
        csv.col("tuning_seed")?;
        let mut order = Vec::new();
        let mut heldout: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        let mut cost: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        for r in 0..csv.rows.len() {
            let c = csv.text(r, cc).to_string();
            push_unique(&mut order, &c);
            heldout.entry(c.clone()).or_default().push(csv.num(r, ch)?);
            if let Some(k) = csv.opt(r, ck)? {
                cost.entry(c).or_default().push(k);
            }
        }
        if order.is_empty() {
            return Err(csv.error("holds no runs"));
        }
        for v in heldout.values_mut() {
            v.sort_by(f64::total_cmp);
        }
        Ok(TuningVariance {
            order,
            heldout,
            cost,
        })
    }
}

impl Figure for TuningVariance {
    fn name(&self) -> String {
        "tuning-variance".into()
    }
    fn size(&self) -> (u32, u32) {
        (1200, 760)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let n = self.heldout.values().map(Vec::len).max().unwrap_or(0);
        let rest = titled(
            root,
            "Tuning variance — held-out J of each controller, tuned again with other seeds",
            &format!(
                "up to {n} tuning seeds per controller; box = quartiles, dots = held-out J, ◇ = in-sample J"
            ),
        )?;
        let entries = vec![
            (Key::Dot(BLACK), "held-out J".to_string()),
            (Key::Diamond(GUIDE), "in-sample (tuning) J".to_string()),
        ];
        let (plot, leg) = rest.split_vertically(rest.dim_in_pixel().1 - 40);
        legend(&leg, &entries)?;
        let all = self
            .heldout
            .values()
            .chain(self.cost.values())
            .flatten()
            .copied();
        let (lo, hi) = finite_range(all).unwrap_or((0.0, 1.0));
        let axis = Axis::fit(lo, hi, true);
        let nc = self.order.len() as f64;
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .x_label_area_size(46)
            .y_label_area_size(80)
            .build_cartesian_2d(0f64..nc, axis.range())
            .map_err(draw_err)?;
        let ylab = move |v: &f64| axis.label(*v);
        let mut mesh = chart.configure_mesh();
        mesh.max_light_lines(0);
        mesh.disable_x_mesh()
            .x_labels(0)
            .y_desc(if axis.log { "J (log scale)" } else { "J" })
            .y_label_formatter(&ylab)
            .axis_desc_style(font(15.0))
            .label_style(font(13.0));
        if axis.log {
            mesh.y_labels(0);
        }
        mesh.draw().map_err(draw_err)?;
        if axis.log {
            log_y_ticks(&chart, &plot, &axis, 0.0, nc)?;
        }
        for (i, c) in self.order.iter().enumerate() {
            let x = i as f64 + 0.5;
            let col = controller_colour(c);
            let v = &self.heldout[c];
            let (q1, med, q3) = (
                quantile_sorted(v, 0.25),
                quantile_sorted(v, 0.5),
                quantile_sorted(v, 0.75),
            );
            chart
                .draw_series([
                    Rectangle::new(
                        [(x - 0.25, axis.map(q1)), (x + 0.25, axis.map(q3))],
                        col.mix(0.4).filled(),
                    ),
                    Rectangle::new(
                        [(x - 0.25, axis.map(q1)), (x + 0.25, axis.map(q3))],
                        BLACK.stroke_width(1),
                    ),
                ])
                .map_err(draw_err)?;
            chart
                .draw_series([
                    PathElement::new(
                        vec![(x - 0.25, axis.map(med)), (x + 0.25, axis.map(med))],
                        BLACK.stroke_width(3),
                    ),
                    PathElement::new(
                        vec![(x, axis.map(v[0])), (x, axis.map(q1))],
                        BLACK.stroke_width(1),
                    ),
                    PathElement::new(
                        vec![(x, axis.map(q3)), (x, axis.map(v[v.len() - 1]))],
                        BLACK.stroke_width(1),
                    ),
                ])
                .map_err(draw_err)?;
            chart
                .draw_series(v.iter().enumerate().map(|(k, y)| {
                    Circle::new(
                        (x + 0.18 * jitter(k + 17 * i), axis.map(*y)),
                        4,
                        col.filled(),
                    )
                }))
                .map_err(draw_err)?;
            if let Some(cs) = self.cost.get(c) {
                let (ox, oy) = plot.get_base_pixel();
                for (k, y) in cs.iter().enumerate() {
                    let (px, py) =
                        chart.backend_coord(&(x + 0.36 + 0.05 * jitter(k + 3), axis.map(*y)));
                    plot.draw(&diamond((px - ox, py - oy), 5, GUIDE.stroke_width(1)))
                        .map_err(draw_err)?;
                }
            }
            text_at(
                &chart,
                &plot,
                (x, axis.range().start),
                (0, 8),
                format!("{} (median {})", controller_label(c), fmt_num(med)),
                font(14.0).pos(Pos::new(HPos::Center, VPos::Top)),
            )?;
        }
        Ok(())
    }
}
