//! The tuning figures: Fig. 3 (final cost by algorithm and population, box plots), Fig. 4
//! (mean best-so-far against iteration and against evaluations, with the IQR band and the
//! paper's Table 1 points) and the critical-difference diagrams (Demšar 2006).

use crate::PlotError;
use crate::data::StudyDir;
use crate::draw::*;
use crate::error::draw_err;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde_json::Value;
use std::collections::BTreeMap;

/// Keeps first-seen order of names.
fn push_unique(v: &mut Vec<String>, s: &str) {
    if !v.iter().any(|x| x == s) {
        v.push(s.to_string());
    }
}

// ---------------------------------------------------------------------------------------
// Fig. 3

/// Fig. 3: final cost per run, by algorithm and population.
pub(crate) struct Fig3 {
    algorithms: Vec<String>,
    populations: Vec<usize>,
    /// (algorithm, population) → sorted final costs.
    costs: BTreeMap<(String, usize), Vec<f64>>,
    /// (algorithm, population) → sorted held-out costs.
    heldout: BTreeMap<(String, usize), Vec<f64>>,
    ours_best: BTreeMap<String, usize>,
    paper_best: BTreeMap<String, usize>,
    runs: usize,
    iterations: String,
}

impl Fig3 {
    /// Reads `population/runs.csv` (and `summary.json` for the best populations).
    pub fn load(s: &StudyDir) -> Result<Fig3, PlotError> {
        let csv = s.csv("runs.csv")?;
        let (ca, cp, cc, ch) = (
            csv.col("algorithm")?,
            csv.col("population")?,
            csv.col("cost")?,
            csv.col("heldout_cost")?,
        );
        let mut algorithms = Vec::new();
        let mut populations = Vec::new();
        let mut costs: BTreeMap<(String, usize), Vec<f64>> = BTreeMap::new();
        let mut heldout: BTreeMap<(String, usize), Vec<f64>> = BTreeMap::new();
        for r in 0..csv.rows.len() {
            let a = csv.text(r, ca).to_string();
            let p: usize = csv.text(r, cp).parse().map_err(|_| {
                csv.error(format!(
                    "row {}, column `population`: {:?} is not a whole number",
                    r + 1,
                    csv.text(r, cp)
                ))
            })?;
            push_unique(&mut algorithms, &a);
            if !populations.contains(&p) {
                populations.push(p);
            }
            costs
                .entry((a.clone(), p))
                .or_default()
                .push(csv.num(r, cc)?);
            if let Some(h) = csv.opt(r, ch)? {
                heldout.entry((a, p)).or_default().push(h);
            }
        }
        if costs.is_empty() {
            return Err(csv.error("holds no runs"));
        }
        populations.sort_unstable();
        for v in costs.values_mut().chain(heldout.values_mut()) {
            v.sort_by(f64::total_cmp);
        }
        let summary = s.json("summary.json").ok();
        let map = |key: &str| -> BTreeMap<String, usize> {
            summary
                .as_ref()
                .and_then(|j| j.get(key))
                .and_then(Value::as_object)
                .map(|m| {
                    m.iter()
                        .filter_map(|(k, v)| v.as_u64().map(|p| (k.clone(), p as usize)))
                        .collect()
                })
                .unwrap_or_default()
        };
        let runs = costs.values().map(Vec::len).max().unwrap_or(0);
        let iterations = s
            .manifest
            .pointer("/config/base/iterations")
            .and_then(Value::as_u64)
            .map_or_else(|| "?".into(), |t| t.to_string());
        Ok(Fig3 {
            algorithms,
            populations,
            costs,
            heldout,
            ours_best: map("best_population_by_median"),
            paper_best: map("paper_best_population"),
            runs,
            iterations,
        })
    }
}

impl Figure for Fig3 {
    fn name(&self) -> String {
        "fig3".into()
    }
    fn size(&self) -> (u32, u32) {
        (1400, 820)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let rest = titled(
            root,
            "Fig. 3 — final tuning cost J (eq. 58) by algorithm and population",
            &format!(
                "ANS tuned on case 1 under the paper disturbances; {} runs per box, {} iterations; \
                 whiskers 1.5 IQR, dots = runs, ◆ = mean held-out J (seeds 1–8)",
                self.runs, self.iterations
            ),
        )?;
        let mut entries: Vec<(Key, String)> = self
            .populations
            .iter()
            .enumerate()
            .map(|(i, p)| (Key::Fill(population_colour(i)), format!("N = {p}")))
            .collect();
        entries.push((Key::Diamond(GUIDE), "mean held-out J".into()));
        entries.push((
            Key::Triangle(RGBColor(213, 94, 0)),
            "our best N (median)".into(),
        ));
        if !self.paper_best.is_empty() {
            entries.push((Key::Triangle(PAPER), "paper's best N (claimed)".into()));
        }
        let (plot, leg) = rest.split_vertically(rest.dim_in_pixel().1 - 40);
        legend(&leg, &entries)?;
        let all = self
            .costs
            .values()
            .chain(self.heldout.values())
            .flatten()
            .copied();
        let (lo, hi) = finite_range(all).unwrap_or((0.0, 1.0));
        let axis = Axis::fit(lo, hi * 1.08, true);
        let na = self.algorithms.len() as f64;
        let mut chart = ChartBuilder::on(&plot)
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(0f64..na, axis.range())
            .map_err(draw_err)?;
        let algs = self.algorithms.clone();
        let ylab = move |v: &f64| axis.label(*v);
        let mut mesh = chart.configure_mesh();
        mesh.max_light_lines(0);
        mesh.disable_x_mesh()
            .x_labels(0)
            .y_desc(if axis.log {
                "final best J (log scale)"
            } else {
                "final best J"
            })
            .y_label_formatter(&ylab)
            .axis_desc_style(font(17.0))
            .label_style(font(14.0));
        if axis.log {
            mesh.y_labels(0);
        }
        mesh.draw().map_err(draw_err)?;
        if axis.log {
            log_y_ticks(&chart, &plot, &axis, 0.0, na)?;
        }
        // Algorithm names under the groups.
        let below = font(16.0).pos(Pos::new(HPos::Center, VPos::Top));
        for (i, a) in algs.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(i as f64 + 0.5, axis.range().start));
            let (ox, oy) = plot.get_base_pixel();
            plot.draw(&Text::new(
                algorithm_label(a),
                (px - ox, py - oy + 8),
                below.clone(),
            ))
            .map_err(draw_err)?;
            if i > 0 {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(i as f64, axis.range().start), (i as f64, axis.range().end)],
                        RGBColor(230, 230, 230).stroke_width(1),
                    )))
                    .map_err(draw_err)?;
            }
        }
        let np = self.populations.len() as f64;
        let slot = 0.8 / np;
        for (i, a) in self.algorithms.iter().enumerate() {
            for (j, &p) in self.populations.iter().enumerate() {
                let Some(v) = self.costs.get(&(a.clone(), p)) else {
                    continue;
                };
                let cx = i as f64 + 0.1 + slot * (j as f64 + 0.5);
                let half = slot * 0.36;
                let q1 = quantile_sorted(v, 0.25);
                let med = quantile_sorted(v, 0.5);
                let q3 = quantile_sorted(v, 0.75);
                let iqr = q3 - q1;
                let wlo = v
                    .iter()
                    .copied()
                    .find(|x| *x >= q1 - 1.5 * iqr)
                    .unwrap_or(q1);
                let whi = v
                    .iter()
                    .rev()
                    .copied()
                    .find(|x| *x <= q3 + 1.5 * iqr)
                    .unwrap_or(q3);
                let c = population_colour(j);
                let m = |y: f64| axis.map(y);
                chart
                    .draw_series([
                        PathElement::new(vec![(cx, m(wlo)), (cx, m(q1))], BLACK.stroke_width(1)),
                        PathElement::new(vec![(cx, m(q3)), (cx, m(whi))], BLACK.stroke_width(1)),
                        PathElement::new(
                            vec![(cx - half * 0.5, m(wlo)), (cx + half * 0.5, m(wlo))],
                            BLACK.stroke_width(1),
                        ),
                        PathElement::new(
                            vec![(cx - half * 0.5, m(whi)), (cx + half * 0.5, m(whi))],
                            BLACK.stroke_width(1),
                        ),
                    ])
                    .map_err(draw_err)?;
                chart
                    .draw_series([
                        Rectangle::new(
                            [(cx - half, m(q1)), (cx + half, m(q3))],
                            c.mix(0.75).filled(),
                        ),
                        Rectangle::new(
                            [(cx - half, m(q1)), (cx + half, m(q3))],
                            BLACK.stroke_width(1),
                        ),
                    ])
                    .map_err(draw_err)?;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(cx - half, m(med)), (cx + half, m(med))],
                        BLACK.stroke_width(3),
                    )))
                    .map_err(draw_err)?;
                chart
                    .draw_series(v.iter().enumerate().map(|(k, &y)| {
                        Circle::new(
                            (cx + jitter(k + 7 * j + 31 * i) * half * 0.6, m(y)),
                            3,
                            RGBColor(40, 40, 40).mix(0.55).filled(),
                        )
                    }))
                    .map_err(draw_err)?;
                if let Some(h) = self.heldout.get(&(a.clone(), p)) {
                    let hm = mean(h);
                    let (px, py) = chart.backend_coord(&(cx, m(hm)));
                    let (ox, oy) = plot.get_base_pixel();
                    plot.draw(&diamond((px - ox, py - oy), 6, GUIDE.stroke_width(2)))
                        .map_err(draw_err)?;
                }
                let top = m(v[v.len() - 1].max(whi));
                let mark = |color: RGBColor, dy: i32| -> Result<(), PlotError> {
                    let (px, py) = chart.backend_coord(&(cx, top));
                    let (ox, oy) = plot.get_base_pixel();
                    let (x, y) = (px - ox, py - oy - 10 - dy);
                    plot.draw(&Polygon::new(
                        vec![(x, y + 7), (x - 7, y - 6), (x + 7, y - 6)],
                        color.filled(),
                    ))
                    .map_err(draw_err)
                };
                if self.ours_best.get(a) == Some(&p) {
                    mark(RGBColor(213, 94, 0), 0)?;
                }
                if self.paper_best.get(a) == Some(&p) {
                    mark(PAPER, 16)?;
                }
            }
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------
// Fig. 4

/// One algorithm's curve.
struct Curve {
    algorithm: String,
    population: usize,
    iteration: Vec<f64>,
    evaluations: Vec<f64>,
    mean: Vec<f64>,
    q1: Vec<f64>,
    q3: Vec<f64>,
}

/// Fig. 4: mean best-so-far against iteration (or evaluations), IQR band.
pub(crate) struct Fig4 {
    curves: Vec<Curve>,
    /// (iteration, algorithm, paper value) of the paper's Table 1 rows this study reached.
    paper: Vec<(f64, String, f64)>,
    /// The evaluation budgets of matched.csv.
    budgets: Vec<f64>,
    /// Against evaluations instead of iterations.
    by_evaluations: bool,
    runs: usize,
}

impl Fig4 {
    /// Reads `convergence/convergence.csv`, `table1.csv` and `matched.csv`.
    pub fn load(s: &StudyDir, by_evaluations: bool) -> Result<Fig4, PlotError> {
        let csv = s.csv("convergence.csv")?;
        let c = |n: &str| csv.col(n);
        let (ca, cp, ci, ce, cn, cm, c1, c3) = (
            c("algorithm")?,
            c("population")?,
            c("iteration")?,
            c("evaluations")?,
            c("n")?,
            c("mean")?,
            c("q1")?,
            c("q3")?,
        );
        let mut curves: Vec<Curve> = Vec::new();
        let mut runs = 0usize;
        for r in 0..csv.rows.len() {
            let a = csv.text(r, ca);
            let p: usize = csv.text(r, cp).parse().map_err(|_| {
                csv.error(format!(
                    "row {}, column `population`: not a whole number",
                    r + 1
                ))
            })?;
            let idx = match curves
                .iter()
                .position(|k| k.algorithm == a && k.population == p)
            {
                Some(i) => i,
                None => {
                    curves.push(Curve {
                        algorithm: a.to_string(),
                        population: p,
                        iteration: vec![],
                        evaluations: vec![],
                        mean: vec![],
                        q1: vec![],
                        q3: vec![],
                    });
                    curves.len() - 1
                }
            };
            let k = &mut curves[idx];
            k.iteration.push(csv.num(r, ci)?);
            k.evaluations.push(csv.num(r, ce)?);
            k.mean.push(csv.num(r, cm)?);
            k.q1.push(csv.num(r, c1)?);
            k.q3.push(csv.num(r, c3)?);
            runs = runs.max(csv.num(r, cn)? as usize);
        }
        if curves.is_empty() {
            return Err(csv.error("holds no rows"));
        }
        let mut paper = Vec::new();
        if let Ok(t1) = s.csv("table1.csv") {
            let it = t1.col("iteration")?;
            for (j, h) in t1.headers.iter().enumerate() {
                if let Some(a) = h.strip_prefix("paper_") {
                    for r in 0..t1.rows.len() {
                        if let Some(v) = t1.opt(r, j)? {
                            paper.push((t1.num(r, it)?, a.to_string(), v));
                        }
                    }
                }
            }
        }
        let mut budgets = Vec::new();
        if let Ok(m) = s.csv("matched.csv") {
            let b = m.col("budget")?;
            for r in 0..m.rows.len() {
                let v = m.num(r, b)?;
                if !budgets.contains(&v) {
                    budgets.push(v);
                }
            }
        }
        Ok(Fig4 {
            curves,
            paper,
            budgets,
            by_evaluations,
            runs,
        })
    }
}

impl Figure for Fig4 {
    fn name(&self) -> String {
        if self.by_evaluations {
            "fig4-evaluations".into()
        } else {
            "fig4".into()
        }
    }
    fn size(&self) -> (u32, u32) {
        (1400, 820)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (title, sub) = if self.by_evaluations {
            (
                "Fig. 4 (evaluation-matched view) — mean best-so-far J against closed-loop evaluations".to_string(),
                format!(
                    "each algorithm at its chosen population, {} runs; band = interquartile range; \
                     dotted lines: the common budgets of matched.csv",
                    self.runs
                ),
            )
        } else {
            (
                "Fig. 4 / Table 1 — mean best-so-far J (eq. 58) against iteration".to_string(),
                format!(
                    "each algorithm at its chosen population, {} runs; band = interquartile range; \
                     hollow markers: the paper's Table 1 (claimed)",
                    self.runs
                ),
            )
        };
        let rest = titled(root, &title, &sub)?;
        let mut entries: Vec<(Key, String)> = self
            .curves
            .iter()
            .map(|c| {
                (
                    Key::Line(algorithm_colour(&c.algorithm), false),
                    format!("{} (N = {})", algorithm_label(&c.algorithm), c.population),
                )
            })
            .collect();
        if !self.paper.is_empty() && !self.by_evaluations {
            entries.push((Key::Diamond(PAPER), "paper (claimed), Table 1".into()));
        }
        let rows = legend_rows(&entries, rest.dim_in_pixel().0);
        let (plot, leg) = rest.split_vertically(rest.dim_in_pixel().1 - 16 - 24 * rows);
        legend(&leg, &entries)?;
        let xs = |c: &Curve| {
            if self.by_evaluations {
                c.evaluations.clone()
            } else {
                c.iteration.clone()
            }
        };
        let xmax = self.curves.iter().flat_map(xs).fold(1.0f64, f64::max);
        let mut ys: Vec<f64> = self
            .curves
            .iter()
            .flat_map(|c| c.q1.iter().chain(&c.q3).chain(&c.mean).copied())
            .collect();
        if !self.by_evaluations {
            ys.extend(self.paper.iter().map(|p| p.2));
        }
        let (lo, hi) = finite_range(ys).unwrap_or((1.0, 10.0));
        let axis = Axis::fit(lo, hi, true);
        let mut chart = ChartBuilder::on(&plot)
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(0f64..xmax * 1.02, axis.range())
            .map_err(draw_err)?;
        let ylab = move |v: &f64| axis.label(*v);
        let xlab = |v: &f64| fmt_tick(*v);
        let mut mesh = chart.configure_mesh();
        mesh.max_light_lines(0);
        mesh.x_desc(if self.by_evaluations {
            "closed-loop evaluations (cost-function calls)"
        } else {
            "iteration (0 = initial population)"
        })
        .y_desc(if axis.log {
            "mean best-so-far J (log scale)"
        } else {
            "mean best-so-far J"
        })
        .x_label_formatter(&xlab)
        .y_label_formatter(&ylab)
        .axis_desc_style(font(17.0))
        .label_style(font(14.0));
        if axis.log {
            mesh.y_labels(0);
        }
        mesh.draw().map_err(draw_err)?;
        if axis.log {
            log_y_ticks(&chart, &plot, &axis, 0.0, xmax * 1.02)?;
        }
        for c in &self.curves {
            let col = algorithm_colour(&c.algorithm);
            let x = xs(c);
            let mut band: Vec<(f64, f64)> = x
                .iter()
                .zip(&c.q3)
                .map(|(a, b)| (*a, axis.map(*b)))
                .collect();
            band.extend(x.iter().zip(&c.q1).rev().map(|(a, b)| (*a, axis.map(*b))));
            chart
                .draw_series(std::iter::once(Polygon::new(band, col.mix(0.15).filled())))
                .map_err(draw_err)?;
        }
        for c in &self.curves {
            let col = algorithm_colour(&c.algorithm);
            let x = xs(c);
            chart
                .draw_series(LineSeries::new(
                    x.iter().zip(&c.mean).map(|(a, b)| (*a, axis.map(*b))),
                    col.stroke_width(3),
                ))
                .map_err(draw_err)?;
        }
        if self.by_evaluations {
            for b in &self.budgets {
                chart
                    .draw_series(DashedLineSeries::new(
                        vec![(*b, axis.range().start), (*b, axis.range().end)],
                        3,
                        5,
                        GUIDE.stroke_width(1),
                    ))
                    .map_err(draw_err)?;
            }
        } else {
            let (ox, oy) = plot.get_base_pixel();
            let names: Vec<&String> = self.curves.iter().map(|c| &c.algorithm).collect();
            for (it, a, v) in &self.paper {
                // Side by side when the paper's points of one iteration would overlap.
                let j = names.iter().position(|n| *n == a).unwrap_or(0) as f64;
                let dx = (j - (names.len() as f64 - 1.0) / 2.0) * 0.008 * xmax;
                let (px, py) = chart.backend_coord(&(*it + dx, axis.map(*v)));
                plot.draw(&diamond(
                    (px - ox, py - oy),
                    8,
                    algorithm_colour(a).stroke_width(3),
                ))
                .map_err(draw_err)?;
                plot.draw(&diamond((px - ox, py - oy), 10, PAPER.stroke_width(1)))
                    .map_err(draw_err)?;
            }
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------
// Critical-difference diagrams

/// One Friedman test: its title, mean ranks and critical difference.
struct CdPanel {
    title: String,
    ranks: Vec<(String, f64)>,
    cd: f64,
}

/// Critical-difference diagrams (Demšar 2006) of the optimisers' final costs: one per
/// population of the population study and one of the convergence study's final costs.
pub(crate) struct CdFigure {
    panels: Vec<CdPanel>,
}

fn cd_panel(
    title: String,
    test: &Value,
    file: &std::path::Path,
) -> Result<Option<CdPanel>, PlotError> {
    if test.is_null() {
        return Ok(None);
    }
    let ranks = test
        .get("mean_ranks")
        .and_then(Value::as_object)
        .ok_or_else(|| PlotError::data(file, "a Friedman test has no field `mean_ranks`"))?;
    let mut r: Vec<(String, f64)> = Vec::new();
    for (k, v) in ranks {
        let x = v.as_f64().filter(|x| x.is_finite()).ok_or_else(|| {
            PlotError::data(
                file,
                format!("field `mean_ranks.{k}` is not a finite number"),
            )
        })?;
        r.push((k.clone(), x));
    }
    r.sort_by(|a, b| a.1.total_cmp(&b.1));
    let cd = test
        .get("critical_difference_05")
        .and_then(Value::as_f64)
        .filter(|x| x.is_finite())
        .ok_or_else(|| {
            PlotError::data(
                file,
                "field `critical_difference_05` is not a finite number",
            )
        })?;
    let blocks = test.get("blocks").and_then(Value::as_u64).unwrap_or(0);
    let stat = test
        .get("statistic")
        .and_then(Value::as_f64)
        .unwrap_or(f64::NAN);
    let p = test
        .get("p_value")
        .and_then(Value::as_f64)
        .unwrap_or(f64::NAN);
    let t = if stat.is_finite() && p.is_finite() {
        format!(
            "{title}: Friedman χ² = {stat:.2}, p = {p:.3}, {blocks} blocks; CD (α = 0.05) = {cd:.2}"
        )
    } else {
        format!("{title}: {blocks} blocks; CD (α = 0.05) = {cd:.2}")
    };
    Ok(Some(CdPanel {
        title: t,
        ranks: r,
        cd,
    }))
}

impl CdFigure {
    /// From `population/summary.json` (`friedman_by_population`) and
    /// `convergence/summary.json` (`friedman_final`), whichever are there.
    pub fn load(pop: Option<&StudyDir>, conv: Option<&StudyDir>) -> Result<CdFigure, PlotError> {
        let mut panels = Vec::new();
        if let Some(s) = pop {
            let path = s.file("summary.json")?;
            let j = s.json("summary.json")?;
            let list = j
                .get("friedman_by_population")
                .and_then(Value::as_array)
                .ok_or_else(|| PlotError::data(&path, "has no field `friedman_by_population`"))?;
            for e in list {
                let n = e.get("population").and_then(Value::as_u64).unwrap_or(0);
                if let Some(p) = cd_panel(
                    format!("population study, N = {n}"),
                    e.get("test").unwrap_or(&Value::Null),
                    &path,
                )? {
                    panels.push(p);
                }
            }
        }
        if let Some(s) = conv {
            let path = s.file("summary.json")?;
            let j = s.json("summary.json")?;
            if let Some(t) = j.get("friedman_final")
                && let Some(p) =
                    cd_panel("convergence study, each at its chosen N".into(), t, &path)?
            {
                panels.push(p);
            }
        }
        Ok(CdFigure { panels })
    }

    /// Whether there is any test to draw.
    pub fn is_empty(&self) -> bool {
        self.panels.is_empty()
    }
}

/// The maximal groups (runs of consecutive treatments sorted by rank) whose rank span is
/// within the critical difference: treatments joined by a bar are not significantly
/// different.
pub fn cd_cliques(ranks: &[f64], cd: f64) -> Vec<(usize, usize)> {
    let n = ranks.len();
    let mut out: Vec<(usize, usize)> = Vec::new();
    for i in 0..n {
        let mut j = i;
        while j + 1 < n && ranks[j + 1] - ranks[i] <= cd {
            j += 1;
        }
        if j > i && !out.iter().any(|&(a, b)| a <= i && j <= b) {
            out.push((i, j));
        }
    }
    out
}

impl Figure for CdFigure {
    fn name(&self) -> String {
        "cd".into()
    }
    fn size(&self) -> (u32, u32) {
        (1200, 90 + 250 * self.panels.len().max(1) as u32)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let rest = titled(
            root,
            "Critical-difference diagrams of the optimisers' final cost (Demšar 2006)",
            "mean Friedman rank over paired runs (1 = lowest J); bars join algorithms whose ranks \
             differ by less than the Nemenyi critical difference",
        )?;
        let areas = rest.split_evenly((self.panels.len().max(1), 1));
        for (area, p) in areas.iter().zip(&self.panels) {
            let inner = panel(area, &p.title)?;
            draw_cd(&inner, p)?;
        }
        Ok(())
    }
}

fn draw_cd<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &CdPanel,
) -> Result<(), PlotError> {
    let (w, _) = area.dim_in_pixel();
    let k = p.ranks.len().max(2);
    let (x0, x1) = (230.0, w as f64 - 230.0);
    let axis_y = 52;
    let px = |r: f64| (x0 + (r - 1.0) / (k as f64 - 1.0) * (x1 - x0)).round() as i32;
    let line = |pts: Vec<(i32, i32)>, s: ShapeStyle| {
        area.draw(&PathElement::new(pts, s)).map_err(draw_err)
    };
    line(
        vec![(px(1.0), axis_y), (px(k as f64), axis_y)],
        BLACK.stroke_width(2),
    )?;
    let above = font(14.0).pos(Pos::new(HPos::Center, VPos::Bottom));
    for t in 1..=k {
        line(
            vec![(px(t as f64), axis_y), (px(t as f64), axis_y - 8)],
            BLACK.stroke_width(1),
        )?;
        area.draw(&Text::new(
            t.to_string(),
            (px(t as f64), axis_y - 10),
            above.clone(),
        ))
        .map_err(draw_err)?;
    }
    // The CD bar, above the axis at the left.
    let cd_end = (1.0 + p.cd).min(k as f64 + 2.0);
    let cd_px = (x0 + p.cd / (k as f64 - 1.0) * (x1 - x0)).round() as i32;
    let cdy = 14;
    line(
        vec![(px(1.0), cdy), (px(1.0) + cd_px - x0 as i32, cdy)],
        RGBColor(180, 0, 0).stroke_width(3),
    )?;
    let _ = cd_end;
    area.draw(&Text::new(
        format!("CD = {:.2}", p.cd),
        (px(1.0) + cd_px - x0 as i32 + 8, cdy - 8),
        font_c(14.0, RGBColor(180, 0, 0)),
    ))
    .map_err(draw_err)?;
    // Labels: the better half on the left, the rest on the right.
    let n = p.ranks.len();
    let half = n.div_ceil(2);
    let left = font(15.0).pos(Pos::new(HPos::Right, VPos::Center));
    let right = font(15.0).pos(Pos::new(HPos::Left, VPos::Center));
    for (i, (name, r)) in p.ranks.iter().enumerate() {
        let x = px(*r);
        let (row, lx, style) = if i < half {
            (i, x0 as i32 - 20, left.clone())
        } else {
            (n - 1 - i, x1 as i32 + 20, right.clone())
        };
        let y = axis_y + 60 + row as i32 * 24;
        let col = algorithm_colour(name);
        line(
            vec![
                (x, axis_y),
                (x, y),
                (lx + if i < half { 10 } else { -10 }, y),
            ],
            col.stroke_width(2),
        )?;
        area.draw(&Circle::new((x, axis_y), 4, col.filled()))
            .map_err(draw_err)?;
        area.draw(&Text::new(
            format!("{} ({:.2})", algorithm_label(name), r),
            (lx, y),
            style,
        ))
        .map_err(draw_err)?;
    }
    // Cliques under the axis.
    let ranks: Vec<f64> = p.ranks.iter().map(|r| r.1).collect();
    for (c, (a, b)) in cd_cliques(&ranks, p.cd).iter().enumerate() {
        let y = axis_y + 14 + c as i32 * 9;
        line(
            vec![(px(ranks[*a]) - 4, y), (px(ranks[*b]) + 4, y)],
            BLACK.stroke_width(4),
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cliques_are_maximal_runs_within_cd() {
        let r = [1.0, 1.5, 2.9, 3.0, 5.0];
        assert_eq!(cd_cliques(&r, 1.0), vec![(0, 1), (2, 3)]);
        assert_eq!(cd_cliques(&r, 10.0), vec![(0, 4)]);
        assert!(cd_cliques(&r, 0.1).is_empty());
    }
}
