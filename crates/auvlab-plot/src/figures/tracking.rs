//! The tracking figures: Fig. 5 (six DOF against time on case 1), Figs. 6 and 8 (XY paths
//! over a seafloor) and Fig. 7 (the straight line: plan, side view, cross-track error).

use crate::PlotError;
use crate::bathymetry::{Origin, Seafloor};
use crate::data::{Csv, StudyDir};
use crate::draw::*;
use crate::error::draw_err;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde_json::Value;
use std::collections::BTreeMap;
use std::ops::Range;

/// One closed-loop run's time series.
#[derive(Debug, Clone)]
pub struct Run {
    /// The controller.
    pub controller: String,
    /// Time (s).
    pub t: Vec<f64>,
    /// η_d: x, y, z (m), φ, θ, ψ (rad).
    pub reference: [Vec<f64>; 6],
    /// η: x, y, z (m), φ, θ, ψ (rad).
    pub eta: [Vec<f64>; 6],
    /// The run's cost J (from runs.csv).
    pub cost: Option<f64>,
    /// The run left the envelope.
    pub diverged: bool,
}

/// Every run of a tracking study, by trajectory, controllers in the study's order.
#[derive(Debug, Clone)]
pub struct TrackingData {
    /// trajectory → runs.
    pub runs: BTreeMap<String, Vec<Run>>,
    /// The disturbance seed.
    pub seed: String,
    /// The disturbance preset.
    pub disturbances: String,
}

const ETA: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];

impl TrackingData {
    /// Reads `tracking/runs.csv` and each `TRAJECTORY/CONTROLLER/trajectory.csv` it lists.
    pub fn load(s: &StudyDir) -> Result<TrackingData, PlotError> {
        let list = s.csv("runs.csv")?;
        let (ct, cc, ck, cd) = (
            list.col("trajectory")?,
            list.col("controller")?,
            list.col("cost")?,
            list.col("diverged")?,
        );
        let mut runs: BTreeMap<String, Vec<Run>> = BTreeMap::new();
        for r in 0..list.rows.len() {
            let traj = list.text(r, ct).to_string();
            let ctl = list.text(r, cc).to_string();
            if traj.contains(['/', '\\'])
                || ctl.contains(['/', '\\'])
                || traj.is_empty()
                || ctl.is_empty()
            {
                return Err(list.error(format!(
                    "row {}: a trajectory or controller name that is not a plain name",
                    r + 1
                )));
            }
            let csv = s.csv(&format!("{traj}/{ctl}/trajectory.csv"))?;
            let mut run = read_series(&csv, &ctl)?;
            run.cost = list.opt(r, ck)?;
            run.diverged = list.text(r, cd) == "true";
            runs.entry(traj).or_default().push(run);
        }
        if runs.is_empty() {
            return Err(list.error("lists no runs"));
        }
        let cfg = s.manifest.get("config");
        let seed = cfg
            .and_then(|c| c.get("seed"))
            .map_or_else(|| "?".into(), |v| v.to_string());
        // The study's case: `config.base.disturbances` (null: none).
        let disturbances = cfg
            .and_then(|c| c.get("base"))
            .and_then(|b| b.get("disturbances"))
            .and_then(Value::as_str)
            .unwrap_or("none")
            .to_string();
        Ok(TrackingData {
            runs,
            seed,
            disturbances,
        })
    }

    /// The runs on one trajectory, or an error naming the file the study would write.
    pub fn trajectory(&self, s: &StudyDir, name: &str) -> Result<&[Run], PlotError> {
        self.runs.get(name).map(Vec::as_slice).ok_or_else(|| {
            PlotError::data(
                s.dir.join("runs.csv"),
                format!(
                    "has no run on the `{name}` trajectory (it has {}): run `auvlab study tracking \
                     --trajectories paper,straight,spiral --out {}`",
                    self.runs.keys().cloned().collect::<Vec<_>>().join(", "),
                    s.dir.display()
                ),
            )
        })
    }
}

/// Reads one `trajectory.csv` (columns of `auvlab track`).
pub fn read_series(csv: &Csv, controller: &str) -> Result<Run, PlotError> {
    let ct = csv.col("t")?;
    let cr: Vec<usize> = ETA
        .iter()
        .map(|n| csv.col(&format!("{n}_ref")))
        .collect::<Result<_, _>>()?;
    let ce: Vec<usize> = ETA.iter().map(|n| csv.col(n)).collect::<Result<_, _>>()?;
    let n = csv.rows.len();
    if n < 2 {
        return Err(csv.error("holds fewer than two rows"));
    }
    let mut run = Run {
        controller: controller.to_string(),
        t: Vec::with_capacity(n),
        reference: Default::default(),
        eta: Default::default(),
        cost: None,
        diverged: false,
    };
    for r in 0..n {
        run.t.push(csv.num(r, ct)?);
        for j in 0..6 {
            run.reference[j].push(csv.num(r, cr[j])?);
            run.eta[j].push(csv.num(r, ce[j])?);
        }
    }
    Ok(run)
}

fn run_label(r: &Run) -> String {
    let mut s = controller_label(&r.controller);
    if let Some(c) = r.cost {
        s += &format!(", J = {}", fmt_num(c));
    }
    if r.diverged {
        s += " (left the envelope)";
    }
    s
}

fn legend_entries(runs: &[Run]) -> Vec<(Key, String)> {
    let mut e = vec![(Key::Line(BLACK, true), "reference η_d".to_string())];
    e.extend(runs.iter().map(|r| {
        (
            Key::Line(controller_colour(&r.controller), false),
            run_label(r),
        )
    }));
    e
}

/// A panel's chart on `x` × `y` (margin 10, label areas 40 below and 60 left) with its mesh
/// drawn: no light lines, the axis descriptions `desc` (x, y), ticks by [`fmt_tick`].
fn panel_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x: Range<f64>,
    y: Range<f64>,
    desc: (&str, &str),
) -> Result<XyChart<'a, DB>, PlotError> {
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x, y)
        .map_err(draw_err)?;
    let fm = |v: &f64| fmt_tick(*v);
    chart
        .configure_mesh()
        .max_light_lines(0)
        .x_desc(desc.0)
        .y_desc(desc.1)
        .x_label_formatter(&fm)
        .y_label_formatter(&fm)
        .axis_desc_style(font(15.0))
        .label_style(font(13.0))
        .draw()
        .map_err(draw_err)?;
    Ok(chart)
}

/// Each run's curve `point(run, sample)` (at most 700 samples) in its controller's colour,
/// the first run drawn last, on top.
fn draw_paths<DB: DrawingBackend>(
    chart: &mut XyChart<'_, DB>,
    runs: &[Run],
    point: impl Fn(&Run, usize) -> (f64, f64),
) -> Result<(), PlotError> {
    for r in runs.iter().rev() {
        chart
            .draw_series(LineSeries::new(
                thin(r.t.len(), 700).into_iter().map(|i| point(r, i)),
                controller_colour(&r.controller).stroke_width(2),
            ))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// The reference path of `run` seen from above (east, north), dashed black.
fn draw_plan_reference<DB: DrawingBackend>(
    chart: &mut XyChart<'_, DB>,
    run: &Run,
) -> Result<(), PlotError> {
    chart
        .draw_series(DashedLineSeries::new(
            thin(run.t.len(), 900)
                .into_iter()
                .map(|i| (run.reference[1][i], run.reference[0][i])),
            7,
            5,
            BLACK.stroke_width(2),
        ))
        .map_err(draw_err)?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Fig. 5

/// Fig. 5: the six DOF of every controller and the reference against time.
pub(crate) struct Fig5 {
    runs: Vec<Run>,
    seed: String,
    disturbances: String,
}

impl Fig5 {
    /// The `paper` trajectory's runs.
    pub fn new(data: &TrackingData, s: &StudyDir) -> Result<Fig5, PlotError> {
        Ok(Fig5 {
            runs: data.trajectory(s, "paper")?.to_vec(),
            seed: data.seed.clone(),
            disturbances: data.disturbances.clone(),
        })
    }
}

impl Figure for Fig5 {
    fn name(&self) -> String {
        "fig5".into()
    }
    fn size(&self) -> (u32, u32) {
        (1500, 1200)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let rest = titled(
            root,
            "Fig. 5 — six-DOF tracking of case 1 (eqs. 59–61) by the four controllers",
            &format!(
                "X_d = 4 cos(πt/10), Y_d = 3 sin(πt/5), Z_d depth step, φ_d θ_d ψ_d set-points; \
                 disturbances {}, seed {}; J of eq. (58) in the legend",
                self.disturbances, self.seed
            ),
        )?;
        let entries = legend_entries(&self.runs);
        let rows = legend_rows(&entries, rest.dim_in_pixel().0);
        let (plots, leg) = rest.split_vertically(rest.dim_in_pixel().1 - 16 - 24 * rows);
        legend(&leg, &entries)?;
        let cells = plots.split_evenly((3, 2));
        let names = [
            ("x (north)", "m", 1.0),
            ("φ (roll)", "deg", 180.0 / std::f64::consts::PI),
            ("y (east)", "m", 1.0),
            ("θ (pitch)", "deg", 180.0 / std::f64::consts::PI),
            ("z (depth, down)", "m", 1.0),
            ("ψ (yaw)", "deg", 180.0 / std::f64::consts::PI),
        ];
        // Cell k (row-major, 2 columns) shows DOF: left column x, y, z; right φ, θ, ψ.
        let dof_of = [0usize, 3, 1, 4, 2, 5];
        for (k, cell) in cells.iter().enumerate() {
            let j = dof_of[k];
            let (label, unit, scale) = names[k];
            let refr = &self.runs[0];
            let all = self
                .runs
                .iter()
                .flat_map(|r| r.eta[j].iter().copied())
                .chain(refr.reference[j].iter().copied())
                .map(|v| v * scale);
            let (lo, hi) = finite_range(all).unwrap_or((0.0, 1.0));
            let (lo, hi) = padded(lo, hi, 0.08);
            let tmax = self
                .runs
                .iter()
                .filter_map(|r| r.t.last().copied())
                .fold(0.0f64, f64::max);
            let mut chart = ChartBuilder::on(cell)
                .margin(10)
                .caption(label, font(17.0))
                .x_label_area_size(38)
                .y_label_area_size(70)
                .build_cartesian_2d(0f64..tmax.max(1e-9), lo..hi)
                .map_err(draw_err)?;
            let fx = |v: &f64| fmt_tick(*v);
            chart
                .configure_mesh()
                .max_light_lines(0)
                .x_desc("t (s)")
                .y_desc(format!(
                    "{} ({unit})",
                    label.split(' ').next().unwrap_or(label)
                ))
                .x_label_formatter(&fx)
                .y_label_formatter(&fx)
                .axis_desc_style(font(15.0))
                .label_style(font(13.0))
                .draw()
                .map_err(draw_err)?;
            // The first controller (ANSIGWO) drawn last, on top; the reference above all.
            draw_paths(&mut chart, &self.runs, |r, i| (r.t[i], r.eta[j][i] * scale))?;
            chart
                .draw_series(DashedLineSeries::new(
                    thin(refr.t.len(), 700)
                        .into_iter()
                        .map(|i| (refr.t[i], refr.reference[j][i] * scale)),
                    6,
                    4,
                    BLACK.stroke_width(1),
                ))
                .map_err(draw_err)?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------
// Figs. 6 and 8: XY over the seafloor

/// An XY figure over a seafloor: the regional map with the origin and the local map with
/// the paths.
pub(crate) struct PathMap {
    name: String,
    title: String,
    subtitle: String,
    runs: Vec<Run>,
    seafloor: Seafloor,
    origin: Origin,
}

/// The local map's box (metres east and north of the origin): the paths with a margin,
/// widened to the aspect ratio `aspect` = width / height.
fn local_box(runs: &[Run], aspect: f64) -> ((f64, f64), (f64, f64)) {
    let east = runs
        .iter()
        .flat_map(|r| r.eta[1].iter().chain(&r.reference[1]).copied());
    let north = runs
        .iter()
        .flat_map(|r| r.eta[0].iter().chain(&r.reference[0]).copied());
    let (e0, e1) = finite_range(east).unwrap_or((-1.0, 1.0));
    let (n0, n1) = finite_range(north).unwrap_or((-1.0, 1.0));
    let (e0, e1) = padded(e0, e1, 0.08);
    let (n0, n1) = padded(n0, n1, 0.08);
    let (we, hn) = (e1 - e0, n1 - n0);
    if we / hn < aspect {
        let w = hn * aspect;
        let c = 0.5 * (e0 + e1);
        ((c - 0.5 * w, c + 0.5 * w), (n0, n1))
    } else {
        let h = we / aspect;
        let c = 0.5 * (n0 + n1);
        ((e0, e1), (c - 0.5 * h, c + 0.5 * h))
    }
}

impl PathMap {
    /// The map of one trajectory's runs; an error when the seafloor does not cover the map.
    pub fn new(
        name: &str,
        title: &str,
        runs: &[Run],
        seafloor: &Seafloor,
        origin: Origin,
        subtitle: String,
    ) -> Result<PathMap, PlotError> {
        let ((e0, e1), (n0, n1)) = local_box(runs, LOCAL_ASPECT);
        let mut pts = vec![(n0, e0), (n0, e1), (n1, e0), (n1, e1)];
        for r in runs {
            pts.extend(
                r.eta[0]
                    .iter()
                    .zip(&r.eta[1])
                    .step_by(10)
                    .map(|(n, e)| (*n, *e)),
            );
        }
        seafloor.check_covers(&origin, &pts, &format!("{name} path and its margin"))?;
        Ok(PathMap {
            name: name.into(),
            title: title.into(),
            subtitle,
            runs: runs.to_vec(),
            seafloor: seafloor.clone(),
            origin,
        })
    }
}

const LOCAL_ASPECT: f64 = 1.0;

/// Depth bands of the map rasters (a banded colour map reads like contours and keeps the
/// SVG small: runs of one band along a row are one rectangle).
const BANDS: usize = 16;

/// Depths sampled on a regular raster (column i, row j from the south-west).
struct Raster {
    nx: usize,
    ny: usize,
    v: Vec<Option<f64>>,
}

impl Raster {
    fn sample(nx: usize, ny: usize, f: impl Fn(usize, usize) -> Option<f64>) -> Raster {
        let mut v = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                v.push(f(i, j).filter(|d| d.is_finite()));
            }
        }
        Raster { nx, ny, v }
    }

    fn range(&self) -> (f64, f64) {
        finite_range(self.v.iter().filter_map(|d| *d)).unwrap_or((0.0, 1.0))
    }

    /// Rectangles of equal band, merged along rows; colours from `c0` (shallowest band) to
    /// `c1` of the depth ramp.
    fn rects(
        &self,
        x0: f64,
        dx: f64,
        y0: f64,
        dy: f64,
        c0: f64,
        c1: f64,
    ) -> Vec<Rectangle<(f64, f64)>> {
        let (lo, hi) = self.range();
        let span = (hi - lo).max(1e-12);
        let band = |d: Option<f64>| {
            d.map(|d| {
                (((d - lo) / span) * BANDS as f64)
                    .floor()
                    .clamp(0.0, (BANDS - 1) as f64) as usize
            })
        };
        let mut out = Vec::new();
        for j in 0..self.ny {
            let mut i = 0;
            while i < self.nx {
                let b = band(self.v[j * self.nx + i]);
                let mut k = i + 1;
                while k < self.nx && band(self.v[j * self.nx + k]) == b {
                    k += 1;
                }
                let colour = match b {
                    Some(b) => depth_colour(c0 + (c1 - c0) * (b as f64 + 0.5) / BANDS as f64),
                    None => RGBColor(230, 220, 200),
                };
                out.push(Rectangle::new(
                    [
                        (x0 + i as f64 * dx, y0 + j as f64 * dy),
                        (x0 + k as f64 * dx, y0 + (j + 1) as f64 * dy),
                    ],
                    colour.filled(),
                ));
                i = k;
            }
        }
        out
    }
}

impl Figure for PathMap {
    fn name(&self) -> String {
        self.name.clone()
    }
    fn size(&self) -> (u32, u32) {
        (1500, 860)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let rest = titled(root, &self.title, &self.subtitle)?;
        let entries = legend_entries(&self.runs);
        let rows = legend_rows(&entries, rest.dim_in_pixel().0);
        let (main, leg) = rest.split_vertically(rest.dim_in_pixel().1 - 16 - 24 * rows);
        legend(&leg, &entries)?;
        let (left, right) = main.split_horizontally(560);
        let (local, bar) = right.split_horizontally(right.dim_in_pixel().0 - 110);
        // Regional map.
        let ext = self.seafloor.extent();
        let reg = panel(&left, "(a) the region, origin marked")?;
        let (reg, reg_note) = reg.split_vertically(reg.dim_in_pixel().1.saturating_sub(90));
        let mut chart = ChartBuilder::on(&reg)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(ext.lon_min..ext.lon_max, ext.lat_min..ext.lat_max)
            .map_err(draw_err)?;
        let (nx, ny) = (96usize, 48usize);
        let (dx, dy) = (
            (ext.lon_max - ext.lon_min) / nx as f64,
            (ext.lat_max - ext.lat_min) / ny as f64,
        );
        let grid = Raster::sample(nx, ny, |i, j| {
            self.seafloor.depth(
                ext.lon_min + (i as f64 + 0.5) * dx,
                ext.lat_min + (j as f64 + 0.5) * dy,
            )
        });
        let (dmin, dmax) = grid.range();
        chart
            .draw_series(grid.rects(ext.lon_min, dx, ext.lat_min, dy, 0.0, 1.0))
            .map_err(draw_err)?;
        let f = |v: &f64| format!("{v:.1}");
        chart
            .configure_mesh()
            .max_light_lines(0)
            .disable_mesh()
            .x_desc("longitude (° E)")
            .y_desc("latitude (° N)")
            .x_label_formatter(&f)
            .y_label_formatter(&f)
            .axis_desc_style(font(15.0))
            .label_style(font(13.0))
            .draw()
            .map_err(draw_err)?;
        let o = (self.origin.lon, self.origin.lat);
        let (px, py) = chart.backend_coord(&o);
        let (bx, by) = reg.get_base_pixel();
        let (px, py) = (px - bx, py - by);
        for (a, b) in [((-12, 0), (12, 0)), ((0, -12), (0, 12))] {
            reg.draw(&PathElement::new(
                vec![(px + a.0, py + a.1), (px + b.0, py + b.1)],
                RGBColor(200, 0, 0).stroke_width(3),
            ))
            .map_err(draw_err)?;
        }
        reg.draw(&Circle::new(
            (px, py),
            16,
            RGBColor(200, 0, 0).stroke_width(2),
        ))
        .map_err(draw_err)?;
        let lines = [
            format!(
                "origin {:.4}° E, {:.4}° N (red)",
                self.origin.lon, self.origin.lat
            ),
            "the path spans metres: invisible at this scale,".to_string(),
            format!("see (b); depth {:.0}–{:.0} m here", dmin, dmax),
        ];
        for (i, l) in lines.iter().enumerate() {
            reg_note
                .draw(&Text::new(l.clone(), (70, 8 + i as i32 * 22), font(14.0)))
                .map_err(draw_err)?;
        }
        // Local map.
        let loc = panel(
            &local,
            "(b) the paths on the seafloor, metres from the origin",
        )?;
        let (w, h) = loc.dim_in_pixel();
        let aspect = (w as f64 - 90.0) / (h as f64 - 60.0);
        let ((e0, e1), (n0, n1)) = local_box(&self.runs, aspect.max(0.2));
        let mut chart = ChartBuilder::on(&loc)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(e0..e1, n0..n1)
            .map_err(draw_err)?;
        let (mx, my) = (90usize, 80usize);
        let (sx, sy) = ((e1 - e0) / mx as f64, (n1 - n0) / my as f64);
        let local = Raster::sample(mx, my, |i, j| {
            let (lon, lat) = self
                .origin
                .to_lonlat(n0 + (j as f64 + 0.5) * sy, e0 + (i as f64 + 0.5) * sx);
            self.seafloor.depth(lon, lat)
        });
        let (lmin, lmax) = local.range();
        chart
            .draw_series(local.rects(e0, sx, n0, sy, 0.15, 0.85))
            .map_err(draw_err)?;
        let fm = |v: &f64| fmt_tick(*v);
        chart
            .configure_mesh()
            .max_light_lines(0)
            .x_desc("east of the origin, y (m)")
            .y_desc("north of the origin, x (m)")
            .x_label_formatter(&fm)
            .y_label_formatter(&fm)
            .axis_desc_style(font(15.0))
            .label_style(font(13.0))
            .bold_line_style(RGBColor(255, 255, 255).mix(0.5))
            .draw()
            .map_err(draw_err)?;
        for r in self.runs.iter().rev() {
            let c = controller_colour(&r.controller);
            chart
                .draw_series(LineSeries::new(
                    thin(r.t.len(), 900)
                        .into_iter()
                        .map(|i| (r.eta[1][i], r.eta[0][i])),
                    c.stroke_width(3),
                ))
                .map_err(draw_err)?;
            if let (Some(e), Some(n)) = (r.eta[1].last(), r.eta[0].last()) {
                chart
                    .draw_series(std::iter::once(Circle::new((*e, *n), 5, c.filled())))
                    .map_err(draw_err)?;
            }
        }
        let r0 = &self.runs[0];
        draw_plan_reference(&mut chart, r0)?;
        chart
            .draw_series(std::iter::once(Cross::new(
                (r0.eta[1][0], r0.eta[0][0]),
                7,
                BLACK.stroke_width(2),
            )))
            .map_err(draw_err)?;
        // Colour bar of the local map.
        let bar = panel(&bar, "depth (m)")?;
        let (bw, bh) = bar.dim_in_pixel();
        let (top, bottom) = (30i32, bh as i32 - 60);
        let steps = BANDS;
        for k in 0..steps {
            let f0 = k as f64 / steps as f64;
            let y0 = top + ((bottom - top) as f64 * f0) as i32;
            let y1 = top + ((bottom - top) as f64 * (f0 + 1.0 / steps as f64)) as i32 + 1;
            bar.draw(&Rectangle::new(
                [(14, y0), (38, y1)],
                depth_colour(0.15 + 0.7 * (f0 + 0.5 / steps as f64)).filled(),
            ))
            .map_err(draw_err)?;
        }
        let lab = font(13.0).pos(Pos::new(HPos::Left, VPos::Center));
        for (f, v) in [(0.0, lmin), (0.5, 0.5 * (lmin + lmax)), (1.0, lmax)] {
            let y = top + ((bottom - top) as f64 * f) as i32;
            bar.draw(&Text::new(format!("{v:.2}"), (44, y), lab.clone()))
                .map_err(draw_err)?;
        }
        let _ = bw;
        let src = if self.seafloor.is_synthetic() {
            "SYNTHETIC"
        } else {
            "from file"
        };
        bar.draw(&Text::new(
            src.to_string(),
            (8, bottom + 20),
            font_c(13.0, RGBColor(180, 0, 0)),
        ))
        .map_err(draw_err)?;
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------
// Fig. 7: the straight line

/// Fig. 7: the straight line seen from above, from the side, and its cross-track error.
pub(crate) struct Fig7 {
    runs: Vec<Run>,
    seed: String,
    disturbances: String,
}

impl Fig7 {
    /// The `straight` trajectory's runs.
    pub fn new(data: &TrackingData, s: &StudyDir) -> Result<Fig7, PlotError> {
        Ok(Fig7 {
            runs: data.trajectory(s, "straight")?.to_vec(),
            seed: data.seed.clone(),
            disturbances: data.disturbances.clone(),
        })
    }

    /// The line's start and unit direction (from the reference's first and last points).
    fn line(&self) -> ((f64, f64), (f64, f64)) {
        let r = &self.runs[0];
        let n = r.t.len() - 1;
        let p0 = (r.reference[0][0], r.reference[1][0]);
        let d = (r.reference[0][n] - p0.0, r.reference[1][n] - p0.1);
        let l = (d.0 * d.0 + d.1 * d.1).sqrt();
        if l > 1e-9 {
            (p0, (d.0 / l, d.1 / l))
        } else {
            (p0, (1.0, 0.0))
        }
    }
}

impl Figure for Fig7 {
    fn name(&self) -> String {
        "fig7".into()
    }
    fn size(&self) -> (u32, u32) {
        (1500, 900)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let rest = titled(
            root,
            "Fig. 7 — the straight-line run (the paper shows a CAD animation; see the report's 3-D view)",
            &format!(
                "our line: 1 m/s on course 45° (north-east) with a 1-m depth step (the paper gives no \
                 equation); disturbances {}, seed {}",
                self.disturbances, self.seed
            ),
        )?;
        let entries = legend_entries(&self.runs);
        let rows = legend_rows(&entries, rest.dim_in_pixel().0);
        let (main, leg) = rest.split_vertically(rest.dim_in_pixel().1 - 16 - 24 * rows);
        legend(&leg, &entries)?;
        let (left, right) = main.split_horizontally(700);
        let (top, bottom) = right.split_vertically(right.dim_in_pixel().1 / 2);
        // (a) plan view, equal metres on both axes.
        let a = panel(&left, "(a) plan view")?;
        let (w, h) = a.dim_in_pixel();
        let ((e0, e1), (n0, n1)) = local_box(&self.runs, (w as f64 - 80.0) / (h as f64 - 60.0));
        let mut chart = panel_chart(&a, e0..e1, n0..n1, ("east, y (m)", "north, x (m)"))?;
        draw_paths(&mut chart, &self.runs, |r, i| (r.eta[1][i], r.eta[0][i]))?;
        let r0 = &self.runs[0];
        draw_plan_reference(&mut chart, r0)?;
        let (p0, d) = self.line();
        let along = |r: &Run, i: usize| (r.eta[0][i] - p0.0) * d.0 + (r.eta[1][i] - p0.1) * d.1;
        let cross = |r: &Run, i: usize| -(r.eta[0][i] - p0.0) * d.1 + (r.eta[1][i] - p0.1) * d.0;
        // (b) side view: depth against distance along the line.
        let b = panel(&top, "(b) side view: depth against distance along the line")?;
        let smax = self
            .runs
            .iter()
            .flat_map(|r| (0..r.t.len()).map(move |i| (r, i)))
            .map(|(r, i)| along(r, i))
            .fold(1.0f64, f64::max);
        let smin = self
            .runs
            .iter()
            .flat_map(|r| (0..r.t.len()).map(move |i| (r, i)))
            .map(|(r, i)| along(r, i))
            .fold(0.0f64, f64::min);
        let (zlo, zhi) = finite_range(
            self.runs
                .iter()
                .flat_map(|r| r.eta[2].iter().chain(&r.reference[2]).copied()),
        )
        .unwrap_or((0.0, 1.0));
        let (zlo, zhi) = padded(zlo, zhi, 0.1);
        let mut chart = panel_chart(
            &b,
            smin..smax,
            zhi..zlo,
            ("along the line (m)", "depth z (m, down)"),
        )?;
        draw_paths(&mut chart, &self.runs, |r, i| (along(r, i), r.eta[2][i]))?;
        let ref_along =
            |i: usize| (r0.reference[0][i] - p0.0) * d.0 + (r0.reference[1][i] - p0.1) * d.1;
        chart
            .draw_series(DashedLineSeries::new(
                thin(r0.t.len(), 700)
                    .into_iter()
                    .map(|i| (ref_along(i), r0.reference[2][i])),
                7,
                5,
                BLACK.stroke_width(2),
            ))
            .map_err(draw_err)?;
        // (c) cross-track error against time.
        let c = panel(
            &bottom,
            "(c) cross-track error (positive: to the right of the course)",
        )?;
        let tmax = self
            .runs
            .iter()
            .filter_map(|r| r.t.last().copied())
            .fold(1e-9f64, f64::max);
        let (clo, chi) = finite_range(
            self.runs
                .iter()
                .flat_map(|r| (0..r.t.len()).map(move |i| (r, i)))
                .map(|(r, i)| cross(r, i))
                .chain([0.0]),
        )
        .unwrap_or((-1.0, 1.0));
        let (clo, chi) = padded(clo, chi, 0.1);
        let mut chart = panel_chart(&c, 0f64..tmax, clo..chi, ("t (s)", "cross-track (m)"))?;
        draw_paths(&mut chart, &self.runs, |r, i| (r.t[i], cross(r, i)))?;
        chart
            .draw_series(DashedLineSeries::new(
                vec![(0.0, 0.0), (tmax, 0.0)],
                7,
                5,
                BLACK.stroke_width(1),
            ))
            .map_err(draw_err)?;
        Ok(())
    }
}
