//! Shared drawing machinery: the embedded font, one `Figure` drawn to both SVG and PNG, the
//! colours every figure uses for the same controller or algorithm, titles, legends, colour
//! maps and small numeric helpers.

use crate::PlotError;
use crate::error::draw_err;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// A chart on linear (or pre-mapped, see [`Axis`]) `f64` axes.
pub(crate) type XyChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// DejaVu Sans (Debian's fonts-dejavu-core; licence in `fonts/LICENSE-DejaVu.txt`),
/// embedded so that drawing needs no system font.
pub(crate) static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// The font family every text uses (registered under this name).
pub(crate) const FAMILY: &str = "sans-serif";

/// Registers the embedded font with plotters, once.
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok()
            && plotters::style::register_font(FAMILY, FontStyle::Bold, FONT).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Draw {
            figure: "font".into(),
            message: "the embedded DejaVu Sans font could not be read".into(),
        })
    }
}

/// A figure: its file name (without extension), its size in pixels and how it is drawn on
/// any backend.
pub(crate) trait Figure {
    /// File name without extension.
    fn name(&self) -> String;
    /// Width and height (pixels; the SVG's user units).
    fn size(&self) -> (u32, u32);
    /// Draws on `root`, which has the figure's size.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// The files of one drawn figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// File name without extension.
    pub name: String,
    /// Width, height (pixels).
    pub size: (u32, u32),
    /// The PNG file.
    pub png: PathBuf,
    /// The SVG file.
    pub svg: PathBuf,
}

/// Draws `fig` as `out/NAME.svg` and `out/NAME.png`.
pub(crate) fn render<F: Figure>(fig: &F, out: &Path) -> Result<Rendered, PlotError> {
    ensure_font()?;
    let name = fig.name();
    let named = |e: PlotError| match e {
        PlotError::Draw { message, .. } => PlotError::Draw {
            figure: name.clone(),
            message,
        },
        other => other,
    };
    let (w, h) = fig.size();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        fig.draw(&root).map_err(named)?;
        root.present().map_err(draw_err).map_err(named)?;
    }
    let mut rgb = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        fig.draw(&root).map_err(named)?;
        root.present().map_err(draw_err).map_err(named)?;
    }
    std::fs::create_dir_all(out).map_err(|e| PlotError::io(out, e))?;
    let png_path = out.join(format!("{name}.png"));
    let svg_path = out.join(format!("{name}.svg"));
    write_file(&png_path, &encode_png(&rgb, w, h).map_err(named)?)?;
    write_file(&svg_path, svg.as_bytes())?;
    Ok(Rendered {
        name,
        size: (w, h),
        png: png_path,
        svg: svg_path,
    })
}

/// Encodes an RGB buffer as PNG.
pub(crate) fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, PlotError> {
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(draw_err)?;
        writer.write_image_data(rgb).map_err(draw_err)?;
    }
    Ok(bytes)
}

/// Writes a file through a temporary beside it and a rename (a reader never sees half).
pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    if let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(d).map_err(|e| PlotError::io(d, e))?;
    }
    let name = path
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(|e| PlotError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        PlotError::io(path, e)
    })
}

// ---------------------------------------------------------------------------------------
// Colours and names

/// The paper's four controllers, in its order.
pub const CONTROLLERS: [&str; 4] = ["ans", "anfsga", "qpso-mpc", "anfsmc"];

/// The colour of a controller, the same in every figure (Okabe–Ito, colour-blind safe).
pub fn controller_colour(name: &str) -> RGBColor {
    match name {
        "ans" => RGBColor(213, 94, 0),
        "anfsga" => RGBColor(0, 114, 178),
        "qpso-mpc" => RGBColor(0, 158, 115),
        "anfsmc" => RGBColor(204, 121, 167),
        "ctc" => RGBColor(86, 180, 233),
        "linear-mpc" => RGBColor(230, 159, 0),
        _ => RGBColor(120, 120, 120),
    }
}

/// The name a figure shows for a controller.
pub fn controller_label(name: &str) -> String {
    match name {
        "ans" => "ANSIGWO (ans)".into(),
        "anfsga" => "ANFSGA".into(),
        "qpso-mpc" => "QPSO-MPC".into(),
        "anfsmc" => "ANFSMC".into(),
        "ctc" => "computed torque (ctc)".into(),
        other => other.into(),
    }
}

/// The colour of an optimiser, the same in every figure.
pub fn algorithm_colour(name: &str) -> RGBColor {
    match name {
        "igwo" => RGBColor(213, 94, 0),
        "sma" => RGBColor(0, 114, 178),
        "ga" => RGBColor(0, 158, 115),
        "pso" => RGBColor(204, 121, 167),
        "goa" => RGBColor(230, 159, 0),
        "gwo" => RGBColor(86, 180, 233),
        "random" => RGBColor(100, 100, 100),
        "qpso" => RGBColor(153, 102, 51),
        _ => RGBColor(150, 150, 150),
    }
}

/// The name a figure shows for an optimiser.
pub fn algorithm_label(name: &str) -> String {
    match name {
        "random" => "random search".into(),
        other => other.to_uppercase(),
    }
}

/// Colours of the populations of Fig. 3 (light to dark).
pub fn population_colour(i: usize) -> RGBColor {
    [
        RGBColor(166, 206, 227),
        RGBColor(31, 120, 180),
        RGBColor(8, 48, 107),
        RGBColor(120, 120, 120),
    ][i.min(3)]
}

/// The paper's numbers are drawn in this colour.
pub const PAPER: RGBColor = RGBColor(0, 0, 0);
/// Grey of references and guides.
pub const GUIDE: RGBColor = RGBColor(90, 90, 90);

/// A colour map from 0..1 (viridis, 9 control points, linear in between).
pub fn viridis(t: f64) -> RGBColor {
    const P: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    ramp(&P, t)
}

/// Depth colours from 0 (shallow, light) to 1 (deep, dark blue).
pub fn depth_colour(t: f64) -> RGBColor {
    const P: [(u8, u8, u8); 5] = [
        (222, 241, 247),
        (158, 202, 225),
        (90, 160, 205),
        (33, 102, 172),
        (8, 48, 107),
    ];
    ramp(&P, t)
}

fn ramp(p: &[(u8, u8, u8)], t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (p.len() - 1) as f64;
    let i = (x.floor() as usize).min(p.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    RGBColor(
        mix(p[i].0, p[i + 1].0),
        mix(p[i].1, p[i + 1].1),
        mix(p[i].2, p[i + 1].2),
    )
}

// ---------------------------------------------------------------------------------------
// Text and layout

/// A text style of the embedded font.
pub(crate) fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font())
}

/// A text style of the embedded font in a colour.
pub(crate) fn font_c(size: f64, c: RGBColor) -> TextStyle<'static> {
    let mut f = font(size);
    f.color = c.to_backend_color();
    f
}

/// Fills `root` white, writes the title (and a subtitle line under it) and returns the area
/// below.
pub(crate) fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    subtitle: &str,
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    root.fill(&WHITE).map_err(draw_err)?;
    let (w, _) = root.dim_in_pixel();
    let top = if subtitle.is_empty() { 44 } else { 68 };
    let (head, rest) = root.split_vertically(top);
    let center =
        TextStyle::from((FAMILY, 24).into_font()).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Top,
        ));
    head.draw(&Text::new(title.to_string(), (w as i32 / 2, 10), center))
        .map_err(draw_err)?;
    if !subtitle.is_empty() {
        let sub = font_c(15.0, GUIDE).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Top,
        ));
        head.draw(&Text::new(subtitle.to_string(), (w as i32 / 2, 42), sub))
            .map_err(draw_err)?;
    }
    Ok(rest)
}

/// Writes a panel title at the top left of `area` and returns the area below it.
pub(crate) fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, PlotError> {
    let (head, rest) = area.split_vertically(26);
    head.draw(&Text::new(title.to_string(), (12, 4), font(17.0)))
        .map_err(draw_err)?;
    Ok(rest)
}

/// What a legend entry shows.
#[derive(Debug, Clone)]
pub(crate) enum Key {
    /// A line (dashed or not).
    Line(RGBColor, bool),
    /// A filled box.
    Fill(RGBColor),
    /// A filled circle.
    Dot(RGBColor),
    /// A hollow diamond (the paper's values).
    Diamond(RGBColor),
    /// A filled triangle.
    Triangle(RGBColor),
}

/// Draws a one-row legend centred in `area` (entries wrap to more rows when needed).
pub(crate) fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(Key, String)],
) -> Result<(), PlotError> {
    let (w, _) = area.dim_in_pixel();
    let f = font(15.0);
    let widths: Vec<i32> = entries
        .iter()
        .map(|(_, l)| 34 + (l.chars().count() as f64 * 8.2) as i32 + 18)
        .collect();
    // Rows: greedy fill.
    let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
    let mut used = 0;
    for (i, wi) in widths.iter().enumerate() {
        if used + wi > w as i32 - 20 && !rows.last().is_some_and(Vec::is_empty) {
            rows.push(Vec::new());
            used = 0;
        }
        used += wi;
        if let Some(r) = rows.last_mut() {
            r.push(i);
        }
    }
    for (ri, row) in rows.iter().enumerate() {
        let total: i32 = row.iter().map(|&i| widths[i]).sum();
        let mut x = (w as i32 - total) / 2;
        let y = 12 + ri as i32 * 24;
        for &i in row {
            let (key, label) = &entries[i];
            draw_key(area, key, x, y)?;
            area.draw(&Text::new(label.clone(), (x + 32, y - 8), f.clone()))
                .map_err(draw_err)?;
            x += widths[i];
        }
    }
    Ok(())
}

/// Rows a legend of `entries` needs in `width` pixels (for sizing its strip).
pub(crate) fn legend_rows(entries: &[(Key, String)], width: u32) -> u32 {
    let mut rows = 1;
    let mut used = 0;
    for (_, l) in entries {
        let wi = 34 + (l.chars().count() as f64 * 8.2) as i32 + 18;
        if used + wi > width as i32 - 20 && used > 0 {
            rows += 1;
            used = 0;
        }
        used += wi;
    }
    rows
}

fn draw_key<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    key: &Key,
    x: i32,
    y: i32,
) -> Result<(), PlotError> {
    match key {
        Key::Line(c, dashed) => {
            if *dashed {
                for k in 0..3 {
                    area.draw(&PathElement::new(
                        vec![(x + k * 10, y), (x + k * 10 + 6, y)],
                        c.stroke_width(3),
                    ))
                    .map_err(draw_err)?;
                }
            } else {
                area.draw(&PathElement::new(
                    vec![(x, y), (x + 26, y)],
                    c.stroke_width(3),
                ))
                .map_err(draw_err)?;
            }
        }
        Key::Fill(c) => area
            .draw(&Rectangle::new([(x, y - 7), (x + 26, y + 7)], c.filled()))
            .map_err(draw_err)?,
        Key::Dot(c) => area
            .draw(&Circle::new((x + 13, y), 5, c.filled()))
            .map_err(draw_err)?,
        Key::Diamond(c) => area
            .draw(&diamond((x + 13, y), 7, c.stroke_width(2)))
            .map_err(draw_err)?,
        Key::Triangle(c) => area
            .draw(&Polygon::new(
                vec![(x + 13, y + 7), (x + 6, y - 6), (x + 20, y - 6)],
                c.filled(),
            ))
            .map_err(draw_err)?,
    }
    Ok(())
}

/// A hollow diamond centred at a pixel.
pub(crate) fn diamond(c: (i32, i32), r: i32, style: ShapeStyle) -> PathElement<(i32, i32)> {
    PathElement::new(
        vec![
            (c.0, c.1 - r),
            (c.0 + r, c.1),
            (c.0, c.1 + r),
            (c.0 - r, c.1),
            (c.0, c.1 - r),
        ],
        style,
    )
}

/// A note written in the middle of `area` (a panel whose data are not there).
pub(crate) fn note<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lines: &[&str],
) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    area.draw(&Rectangle::new(
        [(10, 10), (w as i32 - 10, h as i32 - 10)],
        RGBColor(200, 200, 200).stroke_width(1),
    ))
    .map_err(draw_err)?;
    let style = font_c(16.0, GUIDE).pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Center,
        plotters::style::text_anchor::VPos::Center,
    ));
    let y0 = h as i32 / 2 - (lines.len() as i32 - 1) * 12;
    for (i, l) in lines.iter().enumerate() {
        area.draw(&Text::new(
            l.to_string(),
            (w as i32 / 2, y0 + i as i32 * 24),
            style.clone(),
        ))
        .map_err(draw_err)?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Numbers

/// Quantile q of sorted data (linear interpolation, type 7: numpy's default).
pub fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => 0.0,
        1 => sorted[0],
        n => {
            let h = (n - 1) as f64 * q.clamp(0.0, 1.0);
            let i = h.floor() as usize;
            let j = (i + 1).min(n - 1);
            sorted[i] + (h - i as f64) * (sorted[j] - sorted[i])
        }
    }
}

/// Mean (0 for no data).
pub fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        0.0
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// Sample standard deviation (0 below two values).
pub fn sd(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return 0.0;
    }
    let m = mean(v);
    (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

/// A padded range around [lo, hi] (a flat range widened so that it has a height).
pub fn padded(lo: f64, hi: f64, pad: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let span = hi - lo;
    if span <= 1e-12 * (1.0 + lo.abs().max(hi.abs())) {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        return (lo - d, hi + d);
    }
    (lo - pad * span, hi + pad * span)
}

/// Min and max of finite values (None when there is none).
pub fn finite_range(v: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    v.into_iter()
        .filter(|x| x.is_finite())
        .fold(None, |acc, x| match acc {
            None => Some((x, x)),
            Some((a, b)) => Some((a.min(x), b.max(x))),
        })
}

/// A compact number for axis labels and annotations.
pub fn fmt_num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.1e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else if a >= 1.0 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    }
}

/// An axis tick label: at most four significant digits, no trailing zeros.
pub fn fmt_tick(v: f64) -> String {
    let a = v.abs();
    if a < 1e-12 {
        return "0".into();
    }
    if !(1e-3..1e6).contains(&a) {
        return format!("{v:.1e}");
    }
    let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

/// Ticks for a log axis between lo and hi (> 0): 1, 2, 5 × 10^k inside, at least two.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let mut t = Vec::new();
    if !(lo > 0.0 && hi > lo) {
        return t;
    }
    let k0 = lo.log10().floor() as i32;
    let k1 = hi.log10().ceil() as i32;
    for k in k0..=k1 {
        for m in [1.0, 2.0, 5.0] {
            let v = m * 10f64.powi(k);
            if v >= lo * 0.999_999 && v <= hi * 1.000_001 {
                t.push(v);
            }
        }
    }
    t
}

/// Whether values spanning [lo, hi] read better on a log axis (all positive, a ratio ≥ 8).
pub fn wants_log(lo: f64, hi: f64) -> bool {
    lo > 0.0 && hi / lo >= 8.0
}

/// An axis that is linear or logarithmic: values are mapped before plotting, ticks chosen
/// and labelled in the original units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Axis {
    /// Logarithmic.
    pub log: bool,
    /// Lower end (original units).
    pub lo: f64,
    /// Upper end (original units).
    pub hi: f64,
}

impl Axis {
    /// An axis covering the data range [lo, hi] with padding, log when it reads better
    /// (`allow_log`).
    pub fn fit(lo: f64, hi: f64, allow_log: bool) -> Axis {
        if allow_log && wants_log(lo, hi) {
            let (a, b) = (lo.log10(), hi.log10());
            let pad = 0.05 * (b - a);
            Axis {
                log: true,
                lo: 10f64.powf(a - pad),
                hi: 10f64.powf(b + pad),
            }
        } else {
            let (a, b) = padded(lo, hi, 0.06);
            Axis {
                log: false,
                lo: a,
                hi: b,
            }
        }
    }

    /// The plotted coordinate of value v.
    pub fn map(&self, v: f64) -> f64 {
        if self.log { v.max(1e-300).log10() } else { v }
    }

    /// The plotted range.
    pub fn range(&self) -> std::ops::Range<f64> {
        self.map(self.lo)..self.map(self.hi)
    }

    /// The label of plotted coordinate c (in original units).
    pub fn label(&self, c: f64) -> String {
        if self.log {
            fmt_tick(10f64.powf(c))
        } else {
            fmt_tick(c)
        }
    }

    /// Tick positions (plotted coordinates) for a log axis (None: let plotters choose).
    pub fn ticks(&self) -> Option<Vec<f64>> {
        self.log.then(|| {
            let t = log_ticks(self.lo, self.hi);
            let t = if t.len() > 12 {
                t.into_iter()
                    .filter(|v| (v.log10().fract().abs()) < 1e-9)
                    .collect()
            } else {
                t
            };
            t.into_iter().map(f64::log10).collect()
        })
    }
}

/// Draws tick labels and grid lines of a log y axis by hand (plotters' own labels are
/// switched off for it): a light line and a label at each tick.
pub(crate) fn log_y_ticks<DB: DrawingBackend>(
    chart: &ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    root: &DrawingArea<DB, Shift>,
    axis: &Axis,
    x0: f64,
    x1: f64,
) -> Result<(), PlotError> {
    let Some(ticks) = axis.ticks() else {
        return Ok(());
    };
    let style = font(14.0).pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Right,
        plotters::style::text_anchor::VPos::Center,
    ));
    for t in ticks {
        chart
            .plotting_area()
            .draw(&PathElement::new(
                vec![(x0, t), (x1, t)],
                RGBColor(225, 225, 225).stroke_width(1),
            ))
            .map_err(draw_err)?;
        let (px, py) = chart.backend_coord(&(x0, t));
        let (ox, oy) = root.get_base_pixel();
        root.draw(&Text::new(
            axis.label(t),
            (px - ox - 8, py - oy),
            style.clone(),
        ))
        .map_err(draw_err)?;
    }
    Ok(())
}

/// Indices 0..n thinned to at most about `max` (every k-th, the last always kept), so
/// that a 10-ms series does not bloat the SVG.
pub fn thin(n: usize, max: usize) -> Vec<usize> {
    let k = n.div_ceil(max.max(1)).max(1);
    let mut v: Vec<usize> = (0..n).step_by(k).collect();
    if n > 0 && v.last() != Some(&(n - 1)) {
        v.push(n - 1);
    }
    v
}

/// A deterministic jitter in [-1, 1] for point i (strip plots).
pub fn jitter(i: usize) -> f64 {
    let x = ((i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 11) as f64 / (1u64 << 53) as f64;
    2.0 * x - 1.0
}
