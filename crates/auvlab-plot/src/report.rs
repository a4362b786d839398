//! `report.html`: one self-contained page (no network: figures as inline SVG, the 3-D view
//! as inline JavaScript on a canvas with its data embedded as JSON) with every figure and
//! table, ours beside the paper's claims (labelled), the statistics, each study's
//! provenance and settings, and the departures from the paper.

use crate::data::{STUDIES, StudyDir};
use crate::tables;
use crate::{Outcome, PlotError, PlotOptions, TrackingData, controller_colour, controller_label};
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Who wrote the report.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportContext {
    /// The program and its version.
    pub program: String,
    /// Its git revision, when known.
    pub git_revision: Option<String>,
    /// The command line.
    pub command: String,
}

/// HTML-escapes text.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The 3-D viewer (plain JavaScript on a canvas; no library, no network).
const VIEWER_JS: &str = include_str!("viewer.js");

const CSS: &str = r#"
body{font-family:"DejaVu Sans",Verdana,sans-serif;margin:0;color:#222;background:#fafafa;line-height:1.45}
header,main,footer{max-width:1180px;margin:0 auto;padding:0 18px}
header{padding-top:18px}
h1{font-size:1.6em;margin:.3em 0}h2{border-bottom:2px solid #ddd;padding-bottom:.2em;margin-top:2em}
h3{margin-top:1.4em}
nav{background:#fff;border:1px solid #ddd;padding:8px 14px;border-radius:6px}
nav a{margin-right:12px;white-space:nowrap}
figure{background:#fff;border:1px solid #ddd;border-radius:6px;margin:18px 0;padding:10px}
figure svg{max-width:100%;height:auto;display:block;margin:0 auto}
figcaption{font-size:.92em;color:#333;margin-top:6px}
table{border-collapse:collapse;margin:10px 0;font-size:.9em;background:#fff}
th,td{border:1px solid #ccc;padding:3px 7px;text-align:right}
th{background:#f0f0f0}
th.paper,td.paper{background:#fff5e6;color:#7a4a00}
td.l,th.l{text-align:left}
.claim{background:#fff5e6;color:#7a4a00}
.tag{display:inline-block;font-size:.8em;padding:0 6px;border-radius:8px;background:#fff0d6;color:#7a4a00;border:1px solid #e5c089}
.ours{display:inline-block;font-size:.8em;padding:0 6px;border-radius:8px;background:#e6f2ff;color:#004a7a;border:1px solid #89b8e5}
pre{background:#f4f4f4;padding:8px;overflow:auto;font-size:.82em;max-height:380px}
code{background:#f1f1f1;padding:0 3px}
.note{background:#fffbe6;border-left:4px solid #e5c000;padding:6px 10px}
.viewer{background:#fff;border:1px solid #ddd;border-radius:6px;padding:10px}
.viewer canvas{width:100%;max-width:1120px;height:auto;border:1px solid #bbb;background:#0b2a45;touch-action:none;cursor:grab;display:block}
.controls{display:flex;flex-wrap:wrap;gap:10px;align-items:center;margin:8px 0}
.controls input[type=range]{flex:1;min-width:240px}
.controls label{white-space:nowrap}
body.only-viewer header,body.only-viewer footer,body.only-viewer main>:not(#viewer-section){display:none}
.swatch{display:inline-block;width:14px;height:14px;border-radius:3px;vertical-align:middle;margin-right:3px}
"#;

/// A path of `target` relative to the folder of `from` when it is inside it, else absolute.
fn rel(target: &Path, from_dir: &Path) -> String {
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let (t, d) = (abs(target), abs(from_dir));
    match t.strip_prefix(&d) {
        Ok(r) => r
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join("/"),
        Err(_) => t.display().to_string(),
    }
}

/// The SVG text of a figure file, ready to inline (any XML prologue removed).
fn inline_svg(path: &Path) -> Result<String, PlotError> {
    let s = std::fs::read_to_string(path).map_err(|e| PlotError::io(path, e))?;
    let start = s
        .find("<svg")
        .ok_or_else(|| PlotError::data(path, "is not an SVG file"))?;
    Ok(s[start..].to_string())
}

fn num(v: Option<&Value>) -> Option<f64> {
    v.and_then(Value::as_f64).filter(|x| x.is_finite())
}

fn f4(v: Option<f64>) -> String {
    v.map_or_else(|| "—".into(), |x| format!("{x:.4}"))
}

/// Writes the report to `path` from the study folders of `opts` and what [`crate::plot`]
/// made.
pub fn write_report(
    opts: &PlotOptions,
    outcome: &Outcome,
    path: &Path,
    ctx: &ReportContext,
) -> Result<(), PlotError> {
    let html = render_report(opts, outcome, path, ctx)?;
    crate::draw::write_file(path, html.as_bytes())
}

/// The report's HTML (see [`write_report`]).
pub fn render_report(
    opts: &PlotOptions,
    outcome: &Outcome,
    path: &Path,
    ctx: &ReportContext,
) -> Result<String, PlotError> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let mut studies = Vec::new();
    for s in STUDIES {
        if let Some(d) = StudyDir::open(&opts.results, s)? {
            studies.push(d);
        }
    }
    let get = |n: &str| studies.iter().find(|s| s.name == n);
    let mut h = String::with_capacity(1 << 20);
    h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
          <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
          <title>auvlab — reproduction report of Hasan &amp; Abbas, Section 4</title><style>";
    h += CSS;
    h += "</style></head><body><header>";
    h += "<h1>Reproduction report: an adaptive neural sliding-mode controller for the REMUS 100 AUV tuned by an improved grey wolf optimiser</h1>";
    let _ = write!(
        h,
        "<p>Hasan &amp; Abbas, “An adaptive neural sliding mode controller design for AUV based on \
         improved grey wolf optimization”, Section 4 — every figure and table reproduced by \
         <b>auvlab</b> from the result folders in <code>{}</code>. Numbers labelled \
         <span class=\"tag\">paper (claimed)</span> are the paper's printed values, shown beside \
         ours <span class=\"ours\">ours</span>; they are never inputs to our computations.</p>",
        esc(&opts.results.display().to_string())
    );
    let _ = write!(
        h,
        "<p>Written by <code>{}</code> (git {}) with <code>{}</code>.</p>",
        esc(&ctx.program),
        esc(ctx.git_revision.as_deref().unwrap_or("unknown")),
        esc(&ctx.command)
    );
    h += "<nav><a href=\"#claims\">Claims vs ours</a><a href=\"#figures\">Figures</a>\
          <a href=\"#tables\">Tables</a><a href=\"#statistics\">Statistics</a>\
          <a href=\"#viewer\">3-D view</a><a href=\"#departures\">Departures from the paper</a>\
          <a href=\"#provenance\">Provenance</a></nav></header><main>";
    // Claims vs ours.
    h += &claims(
        get("table2"),
        get("population"),
        get("convergence"),
        get("tracking"),
    )?;
    // Figures.
    h += "<h2 id=\"figures\">Figures</h2>";
    if !outcome.skipped.is_empty() {
        h += "<div class=\"note\"><p>Not drawn (their study folders are absent):</p><ul>";
        for (n, why) in &outcome.skipped {
            let _ = write!(h, "<li><b>{}</b>: {}</li>", esc(n), esc(why));
        }
        h += "</ul></div>";
    }
    for n in &outcome.notes {
        let _ = write!(h, "<p class=\"note\">{}</p>", esc(n));
    }
    for m in &outcome.made {
        let item = crate::item(&m.item);
        let study = item.map_or("", |i| i.studies[0]);
        let command = get(study).map(StudyDir::command).unwrap_or_default();
        for f in &m.figures {
            let _ = write!(
                h,
                "<figure id=\"{}\">{}<figcaption><b>{}</b> — {}. Data: <code>{}</code>; made by \
                 <code>{}</code>, drawn by <code>auvlab plot --results {} --only {}</code>. Files: \
                 <a href=\"{}\">PNG</a>, <a href=\"{}\">SVG</a>.</figcaption></figure>",
                esc(&f.name),
                inline_svg(&f.svg)?,
                esc(&f.name),
                esc(item.map_or("", |i| i.what)),
                esc(item.map_or("", |i| i.reads)),
                esc(&command),
                esc(&opts.results.display().to_string()),
                esc(&m.item),
                esc(&rel(&f.png, &dir)),
                esc(&rel(&f.svg, &dir)),
            );
        }
    }
    if let Some((label, o)) = &outcome.seafloor {
        let _ = write!(
            h,
            "<p>Seafloor of Figs. 6 and 8: {} Origin of the vehicle's local frame: {:.5}° E, \
             {:.5}° N; local metres (x north, y east) map to longitude and latitude by the \
             flat-earth approximation with WGS 84 radii of curvature at the origin.</p>",
            esc(label),
            o.lon,
            o.lat
        );
    }
    // Tables.
    h += "<h2 id=\"tables\">Tables</h2>";
    let mut any_table = false;
    for m in &outcome.made {
        if m.tables.is_empty() {
            continue;
        }
        any_table = true;
        let s = match m.item.as_str() {
            "table1" => get("convergence"),
            _ => get("table2"),
        };
        let Some(s) = s else { continue };
        let ts = if m.item == "table1" {
            vec![tables::table1(s)?]
        } else {
            vec![tables::table2(s)?, tables::table2_ep(s)?]
        };
        for t in ts {
            let _ = write!(h, "<h3>{}</h3>{}", esc(&t.title), t.to_html());
            for n in &t.notes {
                let _ = write!(h, "<p>{}</p>", esc(n));
            }
        }
        h += "<p>Files: ";
        for t in &m.tables {
            let _ = write!(
                h,
                "<a href=\"{}\">{}</a> ",
                esc(&rel(t, &dir)),
                esc(&t
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default())
            );
        }
        h += "</p>";
    }
    if !any_table {
        h += "<p>No table was made (run <code>auvlab study convergence</code> and <code>auvlab study table2</code>).</p>";
    }
    // Statistics.
    h += "<h2 id=\"statistics\">Statistics</h2>";
    h += &statistics(&studies)?;
    // 3-D view.
    h += &viewer(get("tracking"))?;
    // Departures.
    h += DEPARTURES;
    // Provenance.
    h += "<h2 id=\"provenance\">Provenance: settings, seeds and versions of each study</h2>";
    if studies.is_empty() {
        h += "<p>No study folder was found.</p>";
    }
    for s in &studies {
        let (program, rev, command) = s.provenance();
        let m = &s.manifest;
        let _ = write!(
            h,
            "<h3>{}</h3><table><tbody>\
             <tr><th class=\"l\">folder</th><td class=\"l\"><code>{}</code></td></tr>\
             <tr><th class=\"l\">program</th><td class=\"l\">{}</td></tr>\
             <tr><th class=\"l\">git revision</th><td class=\"l\"><code>{}</code></td></tr>\
             <tr><th class=\"l\">command</th><td class=\"l\"><code>{}</code></td></tr>\
             <tr><th class=\"l\">runs</th><td class=\"l\">{} of {} (complete: {})</td></tr>\
             </tbody></table><details><summary>configuration (every setting the results depend on, \
             with the seed derivation)</summary><pre>{}</pre></details>",
            esc(&s.name),
            esc(&s.dir.display().to_string()),
            esc(&program),
            esc(&rev),
            esc(&command),
            m.get("runs_done").map_or("?".into(), Value::to_string),
            m.get("runs_total").map_or("?".into(), Value::to_string),
            m.get("complete").map_or("?".into(), Value::to_string),
            esc(
                &serde_json::to_string_pretty(m.get("config").unwrap_or(&Value::Null))
                    .unwrap_or_default()
            )
        );
    }
    h += "</main><footer><p>Self-contained: every figure is inline SVG, the 3-D view is inline \
          JavaScript on a canvas, nothing is fetched. PNG and SVG files beside this page are \
          linked for download.</p></footer><div id=\"js-errors\" hidden></div>";
    h += "<script>";
    h += VIEWER_JS;
    h += "</script></body></html>\n";
    Ok(h)
}

/// The headline: the paper's claims and ours, side by side.
fn claims(
    t2: Option<&StudyDir>,
    pop: Option<&StudyDir>,
    conv: Option<&StudyDir>,
    track: Option<&StudyDir>,
) -> Result<String, PlotError> {
    let mut h = String::from(
        "<h2 id=\"claims\">The paper's claims beside ours</h2><table><thead><tr>\
         <th class=\"l\">quantity</th><th class=\"paper\">paper (claimed)</th><th>ours</th>\
         <th class=\"l\">source</th></tr></thead><tbody>",
    );
    let mut rows = 0;
    if let Some(s) = t2
        && let Ok(j) = s.json("summary.json")
        && let Some(views) = j.get("views").and_then(Value::as_array)
    {
        let view = views
            .iter()
            .find(|v| v.get("samples").and_then(Value::as_u64) == Some(8))
            .or_else(|| views.first());
        if let Some(v) = view {
            let n = v.get("samples").and_then(Value::as_u64).unwrap_or(0);
            for c in v
                .get("controllers")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
            {
                let name = c.get("controller").and_then(Value::as_str).unwrap_or("?");
                let _ = write!(
                    h,
                    "<tr><td class=\"l\">Table 2 mean J, {}</td><td class=\"paper\">{}</td><td>{}</td><td class=\"l\">table2/summary.json, {n} samples</td></tr>",
                    esc(&controller_label(name)),
                    f4(num(c.get("paper_mean"))),
                    f4(num(c.pointer("/cost/mean"))),
                );
                rows += 1;
                if let Some(vs) = c.get("versus_first").filter(|v| !v.is_null()) {
                    let _ = write!(
                        h,
                        "<tr><td class=\"l\">EP of eq. (64) over {}</td><td class=\"paper\">{}</td><td>{} % [{}, {}] (wins {} of {n}, Wilcoxon p = {})</td><td class=\"l\">table2/summary.json</td></tr>",
                        esc(&controller_label(name)),
                        num(vs.get("paper_enhancement_percent"))
                            .map_or("—".into(), |x| format!("{x:.4} %")),
                        f4(num(vs.get("enhancement_percent"))),
                        f4(num(vs.pointer("/enhancement_ci/low"))),
                        f4(num(vs.pointer("/enhancement_ci/high"))),
                        vs.get("first_wins").map_or("?".into(), Value::to_string),
                        num(vs.pointer("/wilcoxon/p_value"))
                            .map_or("—".into(), |p| format!("{p:.3}")),
                    );
                    rows += 1;
                }
            }
        }
    }
    if let Some(s) = pop
        && let Ok(j) = s.json("summary.json")
        && let Some(ours) = j
            .get("best_population_by_median")
            .and_then(Value::as_object)
    {
        let paper = j.get("paper_best_population").and_then(Value::as_object);
        for (a, n) in ours {
            let p = paper
                .and_then(|m| m.get(a))
                .map_or("—".into(), Value::to_string);
            let _ = write!(
                h,
                "<tr><td class=\"l\">best population (Fig. 3), {}</td><td class=\"paper\">{p}</td><td>{n}</td><td class=\"l\">population/summary.json (lowest median)</td></tr>",
                esc(&crate::draw::algorithm_label(a))
            );
            rows += 1;
        }
    }
    if let Some(s) = conv
        && let Ok(t) = tables::table1(s)
        && let Some(last) = t.rows.last()
    {
        let it = last.first().map(tables::Cell::shown).unwrap_or_default();
        for (k, c) in t.columns.iter().enumerate() {
            if c == "iteration" || c.starts_with("paper_") {
                continue;
            }
            let paper = t
                .columns
                .iter()
                .position(|x| x == &format!("paper_{c}"))
                .and_then(|j| last.get(j))
                .map_or("—".into(), tables::Cell::shown);
            let _ = write!(
                h,
                "<tr><td class=\"l\">Table 1 mean best-so-far at iteration {}, {}</td><td class=\"paper\">{}</td><td>{}</td><td class=\"l\">convergence/table1.csv</td></tr>",
                esc(&it),
                esc(&crate::draw::algorithm_label(c)),
                esc(&paper),
                esc(&last.get(k).map(tables::Cell::shown).unwrap_or_default())
            );
            rows += 1;
        }
    }
    if let Some(s) = track
        && let Ok(j) = s.json("summary.json")
        && let Some(by) = j.get("by_trajectory").and_then(Value::as_object)
    {
        for (t, v) in by {
            let rank: Vec<String> = v
                .get("ranking")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
                .filter_map(Value::as_str)
                .map(controller_label)
                .collect();
            let _ = write!(
                h,
                "<tr><td class=\"l\">ranking on <code>{}</code> (best first)</td><td class=\"paper\">ANSIGWO &lt; ANFSGA &lt; QPSO-MPC &lt; ANFSMC (qualitative, Figs. 6–8)</td><td>{}</td><td class=\"l\">tracking/summary.json (one seed)</td></tr>",
                esc(t),
                esc(&rank.join(" < "))
            );
            rows += 1;
        }
    }
    if rows == 0 {
        h += "<tr><td class=\"l\" colspan=\"4\">no study folder with comparable numbers was found</td></tr>";
    }
    h += "</tbody></table><p>The absolute level of J differs (≈ 11–15 here against the paper's \
          45–90): it rests on choices the paper does not publish (initial state, the definition \
          of Mp, saturation, disturbance levels), so compare rankings and EP, not J. See \
          <a href=\"#departures\">the departures</a>.</p>";
    Ok(h)
}

/// The statistics of the summary files.
fn statistics(studies: &[StudyDir]) -> Result<String, PlotError> {
    let mut h = String::new();
    let get = |n: &str| studies.iter().find(|s| s.name == n);
    let friedman_row = |label: &str, t: &Value| -> String {
        if t.is_null() {
            return format!(
                "<tr><td class=\"l\">{}</td><td colspan=\"4\">too few runs for a test</td></tr>",
                esc(label)
            );
        }
        let ranks = t
            .get("mean_ranks")
            .and_then(Value::as_object)
            .map(|m| {
                m.iter()
                    .map(|(k, v)| {
                        format!(
                            "{} {}",
                            k,
                            f4(v.as_f64()).trim_end_matches('0').trim_end_matches('.')
                        )
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_default();
        format!(
            "<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"l\">{}</td></tr>",
            esc(label),
            f4(num(t.get("statistic"))),
            num(t.get("p_value")).map_or("—".into(), |p| format!("{p:.3e}")),
            f4(num(t.get("critical_difference_05"))),
            esc(&ranks)
        )
    };
    if let Some(s) = get("population")
        && let Ok(j) = s.json("summary.json")
    {
        h += "<h3>Population study (Fig. 3): Friedman test per population, blocks = replicates (common random numbers)</h3>\
              <table><thead><tr><th class=\"l\">population</th><th>χ²</th><th>p</th><th>Nemenyi CD (α = 0.05)</th><th class=\"l\">mean ranks (1 = best)</th></tr></thead><tbody>";
        for e in j
            .get("friedman_by_population")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            let n = e.get("population").map_or("?".into(), Value::to_string);
            h += &friedman_row(&format!("N = {n}"), e.get("test").unwrap_or(&Value::Null));
        }
        h += "</tbody></table>";
        h += "<table><thead><tr><th class=\"l\">algorithm</th><th>N</th><th>runs</th><th>mean J</th><th>median J</th><th>mean held-out J</th><th>over-fit (held-out − in-sample)</th><th>diverged</th></tr></thead><tbody>";
        for c in j
            .get("cells")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            let _ = write!(
                h,
                "<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                esc(c.get("algorithm").and_then(Value::as_str).unwrap_or("?")),
                c.get("population").map_or("?".into(), Value::to_string),
                c.get("runs").map_or("?".into(), Value::to_string),
                f4(num(c.pointer("/cost/mean"))),
                f4(num(c.pointer("/cost/median"))),
                f4(num(c.pointer("/heldout/mean"))),
                f4(num(c.get("overfit"))),
                c.get("diverged").map_or("?".into(), Value::to_string),
            );
        }
        h += "</tbody></table>";
    }
    if let Some(s) = get("convergence")
        && let Ok(j) = s.json("summary.json")
    {
        let chosen = j
            .get("chosen_populations")
            .and_then(Value::as_object)
            .map(|m| {
                m.iter()
                    .map(|(k, v)| format!("{k} {v}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_default();
        let rule = j
            .pointer("/selection/rule")
            .and_then(Value::as_str)
            .unwrap_or("");
        let _ = write!(
            h,
            "<h3>Convergence study (Table 1, Fig. 4)</h3><p>Chosen populations: {} ({}).</p>\
             <table><thead><tr><th class=\"l\">test</th><th>χ²</th><th>p</th><th>Nemenyi CD</th><th class=\"l\">mean ranks</th></tr></thead><tbody>{}</tbody></table>",
            esc(&chosen),
            esc(rule),
            friedman_row(
                "final cost, each at its chosen N",
                j.get("friedman_final").unwrap_or(&Value::Null)
            )
        );
    }
    if let Some(s) = get("table2")
        && let Ok(j) = s.json("summary.json")
    {
        h += "<h3>Table 2: every view (the paper's eight samples, then all samples)</h3>\
              <table><thead><tr><th>samples</th><th class=\"l\">controller</th><th>mean J</th><th>sd</th><th>median</th><th>EP (%)</th><th>EP 95 % CI</th><th>mean diff. 95 % CI</th><th>wins of the first</th><th>Wilcoxon p</th><th>diverged</th></tr></thead><tbody>";
        for v in j
            .get("views")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            let n = v.get("samples").map_or("?".into(), Value::to_string);
            for c in v
                .get("controllers")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
            {
                let vs = c.get("versus_first").filter(|x| !x.is_null());
                let _ = write!(
                    h,
                    "<tr><td>{n}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                    esc(&controller_label(
                        c.get("controller").and_then(Value::as_str).unwrap_or("?")
                    )),
                    f4(num(c.pointer("/cost/mean"))),
                    f4(num(c.pointer("/cost/sd"))),
                    f4(num(c.pointer("/cost/median"))),
                    vs.map_or("—".into(), |v| f4(num(v.get("enhancement_percent")))),
                    vs.map_or("—".into(), |v| format!(
                        "[{}, {}]",
                        f4(num(v.pointer("/enhancement_ci/low"))),
                        f4(num(v.pointer("/enhancement_ci/high")))
                    )),
                    vs.map_or("—".into(), |v| format!(
                        "[{}, {}]",
                        f4(num(v.pointer("/mean_difference_ci/low"))),
                        f4(num(v.pointer("/mean_difference_ci/high")))
                    )),
                    vs.and_then(|v| v.get("first_wins"))
                        .map_or("—".into(), Value::to_string),
                    vs.and_then(|v| num(v.pointer("/wilcoxon/p_value")))
                        .map_or("—".into(), |p| format!("{p:.3e}")),
                    c.get("diverged").map_or("?".into(), Value::to_string),
                );
            }
        }
        h += "</tbody></table><p>EP = (1 − J̄_first / J̄_B) · 100 % (eq. 64) from the means; \
              intervals are percentile bootstraps (10,000 resamples, samples resampled in pairs); \
              Wilcoxon: paired signed-rank test of the per-sample costs.</p>";
    }
    if let Some(s) = get("tracking")
        && let Ok(j) = s.json("summary.json")
    {
        h += "<h3>Tracking (Figs. 5–8): J per trajectory, one disturbance realisation</h3><table><thead><tr><th class=\"l\">trajectory</th>";
        let by = j.get("by_trajectory").and_then(Value::as_object);
        let mut ctls: Vec<String> = Vec::new();
        for v in by.into_iter().flat_map(|m| m.values()) {
            for k in v
                .get("costs")
                .and_then(Value::as_object)
                .into_iter()
                .flat_map(|m| m.keys())
            {
                if !ctls.contains(k) {
                    ctls.push(k.clone());
                }
            }
        }
        for c in &ctls {
            let _ = write!(h, "<th>{}</th>", esc(&controller_label(c)));
        }
        h += "</tr></thead><tbody>";
        for (t, v) in by.into_iter().flatten() {
            let _ = write!(h, "<tr><td class=\"l\">{}</td>", esc(t));
            for c in &ctls {
                let _ = write!(h, "<td>{}</td>", f4(num(v.pointer(&format!("/costs/{c}")))));
            }
            h += "</tr>";
        }
        h += "</tbody></table>";
    }
    for name in ["sensitivity", "robustness", "tuning-variance"] {
        if let Some(s) = get(name)
            && let Ok(j) = s.json("summary.json")
        {
            let _ = write!(
                h,
                "<h3>{} (summary.json)</h3><details><summary>show</summary><pre>{}</pre></details>",
                esc(name),
                esc(&serde_json::to_string_pretty(&j).unwrap_or_default())
            );
        }
    }
    if h.is_empty() {
        h += "<p>No summary file was found.</p>";
    }
    Ok(h)
}

/// Rounds to `d` decimals for the embedded JSON (finite by construction).
fn round(v: f64, d: i32) -> Value {
    let p = 10f64.powi(d);
    let r = (v * p).round() / p;
    if r.is_finite() { json!(r) } else { json!(0.0) }
}

/// The embedded data of the 3-D view: the trajectories, decimated to 0.1 s.
pub fn viewer_data(data: &TrackingData) -> Value {
    let mut trajs = Vec::new();
    let order = ["straight", "spiral", "paper"];
    let mut names: Vec<&String> = data.runs.keys().collect();
    names.sort_by_key(|n| order.iter().position(|o| o == n).unwrap_or(order.len()));
    for name in names {
        let runs = &data.runs[name];
        let Some(r0) = runs.first() else { continue };
        let dt = if r0.t.len() > 1 {
            r0.t[1] - r0.t[0]
        } else {
            0.1
        };
        let step = ((0.1 / dt.max(1e-6)).round() as usize).max(1);
        let idx: Vec<usize> = (0..r0.t.len()).step_by(step).collect();
        let col = |v: &[f64], d: i32, idx: &[usize]| -> Value {
            Value::Array(
                idx.iter()
                    .filter(|&&i| i < v.len())
                    .map(|&i| round(v[i], d))
                    .collect(),
            )
        };
        let title = match name.as_str() {
            "straight" => "straight line (Fig. 7)",
            "spiral" => "spiral, eqs. 62–63 (Fig. 8)",
            "paper" => "case 1, eqs. 59–61 (Figs. 5–6)",
            _ => name.as_str(),
        };
        let mut rs = Vec::new();
        for r in runs {
            let ri: Vec<usize> = (0..r.t.len()).step_by(step).collect();
            let c = controller_colour(&r.controller);
            rs.push(json!({
                "controller": r.controller,
                "label": controller_label(&r.controller),
                "colour": format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2),
                "cost": r.cost.map(|v| round(v, 4)),
                "diverged": r.diverged,
                "x": col(&r.eta[0], 3, &ri), "y": col(&r.eta[1], 3, &ri), "z": col(&r.eta[2], 3, &ri),
                "phi": col(&r.eta[3], 4, &ri), "theta": col(&r.eta[4], 4, &ri), "psi": col(&r.eta[5], 4, &ri),
            }));
        }
        trajs.push(json!({
            "name": name,
            "title": title,
            "dt": round(dt * step as f64, 6),
            "t": col(&r0.t, 3, &idx),
            "ref": {"x": col(&r0.reference[0], 3, &idx), "y": col(&r0.reference[1], 3, &idx), "z": col(&r0.reference[2], 3, &idx)},
            "runs": rs,
        }));
    }
    json!({"trajectories": trajs, "seed": data.seed, "disturbances": data.disturbances,
           "vehicle": {"length": 1.6, "diameter": 0.19}})
}

fn viewer(track: Option<&StudyDir>) -> Result<String, PlotError> {
    let mut h = String::from(
        "<section id=\"viewer-section\"><h2 id=\"viewer\">3-D view: the vehicle along the paths (the paper's Fig. 7 animation)</h2>",
    );
    let Some(s) = track else {
        h += "<p>The tracking study's folder is absent: run <code>auvlab study tracking</code>.</p>\
              <script type=\"application/json\" id=\"viewer-data\">{\"trajectories\":[]}</script></section>";
        return Ok(h);
    };
    let data = TrackingData::load(s)?;
    let json = serde_json::to_string(&viewer_data(&data))
        .map_err(|e| PlotError::data(&s.dir, e.to_string()))?
        .replace("</", "<\\/");
    let _ = write!(
        h,
        "<div class=\"viewer\"><p>Every controller's vehicle (the REMUS 100, 1.6 m × 0.19 m, drawn 3× its size by \
         default so that it is visible on a 20-m path; choose 1× for true size; orientation from φ, θ, ψ) on the chosen path, disturbances {}, seed {}; sampled every \
         0.1 s from the 10-ms runs. Drag to rotate, shift-drag (or right-drag) to pan, wheel to \
         zoom; the slider scrubs.</p>\
         <div class=\"controls\">\
         <button id=\"play\" type=\"button\">Play</button>\
         <input id=\"scrub\" type=\"range\" min=\"0\" max=\"0\" value=\"0\" aria-label=\"time\">\
         <span>t = <output id=\"time\">0.0</output> s · frame <output id=\"frame-index\">0</output></span>\
         <label>path <select id=\"traj\"></select></label>\
         <label>speed <select id=\"speed\"><option value=\"0.5\">0.5×</option><option value=\"1\" selected>1×</option><option value=\"2\">2×</option><option value=\"4\">4×</option></select></label>\
         <label>vehicle <select id=\"scale\"><option value=\"1\">1× (true size)</option><option value=\"3\" selected>3×</option><option value=\"6\">6×</option></select></label>\
         <label><input id=\"follow\" type=\"checkbox\"> follow</label>\
         <button id=\"reset-view\" type=\"button\">reset view</button></div>\
         <div class=\"controls\" id=\"toggles\"></div>\
         <canvas id=\"view3d\" width=\"1120\" height=\"620\" data-frame=\"0\"></canvas></div>\
         <script type=\"application/json\" id=\"viewer-data\">{json}</script></section>",
        esc(&data.disturbances),
        esc(&data.seed)
    );
    Ok(h)
}

/// The departures from the paper, summarised from docs/studies.md, docs/experiments.md,
/// docs/controllers.md, docs/baselines.md and docs/model.md.
const DEPARTURES: &str = r#"
<h2 id="departures">Departures from the paper, and why</h2>
<p>Summarised from the repository's <code>docs/model.md</code>, <code>docs/controllers.md</code>,
<code>docs/baselines.md</code>, <code>docs/experiments.md</code> and <code>docs/studies.md</code>,
where each is measured. Where the paper is silent we had to choose; where it is ambiguous or
inconsistent we chose the reading that its own equations support.</p>
<h3>The vehicle model (docs/model.md)</h3>
<ul>
<li>We follow Prestero's REMUS 100 model (the source the paper's Appendix A cites) rather than the
appendix's typeset sums: the terms “Y_wp wp” in ΣZ and “M_wp wp” in ΣM are not in Prestero
(copy slips) and are omitted; Prestero's Z_uw·uw and M_uw·uw (body lift and the Munk moment, the
source of REMUS's open-loop pitch instability) are included; the rigid-body Coriolis and
centripetal terms, which the appendix omits, are included; the added-mass acceleration terms the
appendix lists on the right-hand side are counted once, in the mass matrix of (A.1).</li>
</ul>
<h3>The ANS controller (docs/controllers.md)</h3>
<ul>
<li>N₂ of eq. (20) uses κ = 3/2, not the printed 1/3: the paper's own eq. (45) and the
generalised super-twisting proof need N₂ = N₁′·N₁ (an option restores 1/3).</li>
<li>The networks learn the body-frame acceleration of the non-control forces on body states
(G(ζ) = J̇ν + J·â, eq. 8's structure) instead of taking the errors as inputs: with error inputs the
network sees nearly the same input along the path and cannot represent the sway cross-flow drag
(≈ 45 m/s², changing sign twice a period).</li>
<li>Resolutions of ambiguities: s = ė + ce with F̂ dropped (eq. 9); standard Gaussian basis
exp(−‖x − c‖²/2b²) (the printed h_j has the wrong sign); one lumped network per DOF (Ĝ and D̂ on
the same basis are not identifiable); τ = M₀J⁻¹v; the optimiser tunes constants offline while the
weights adapt online with σ-modification and norm projection (the paper gives no adaptive law);
direction-preserving saturation with conditional integration.</li>
<li>Adaptation defaults γ = 300, W_max = 500, σ = 1e-3; generalised-force limits
[300, 8000, 1000, 10, 200, 200] N / N·m (the large sway limit because of Prestero's Y_v|v| = −1310).</li>
</ul>
<h3>The baselines (docs/baselines.md)</h3>
<ul>
<li>Neither baseline's original text was available: ANFSGA (after Javadi-Moghaddam &amp; Bagheri
2010) and ANFSMC (after Lakhekar et al. 2016) are reconstructions, extended to six DOF, and QPSO-MPC
a reconstruction of Gan, Zhu &amp; Ji 2018.</li>
<li><b>Model knowledge differs</b>: ANS and ANFSGA know only M₀ and the kinematics; ANFSMC uses the
full nominal model in its equivalent control; QPSO-MPC predicts with the full nominal nonlinear
model.</li>
<li>ANFSGA: body-state approximator inputs (as ANS), γ = 1e4 with bound 1.5e4, σ = 1e-5,
θ_max = 200, K/φ = 50 /s; tuned by the GA with the same protocol and budget as ANS (cost 58,
population 25, 370 iterations, the mean over disturbance seeds 101–104, held out from the
evaluation seeds 1–8).</li>
<li>ANFSMC: hand-set as in its paper but stronger than the literal reconstruction (K₀ 10/20,
φ_ṡ 10/5, γ 1000, w_max 500), which collapses under the paper disturbances (J 428 ± 673).
QPSO-MPC: 4 RK4 substeps per 0.1-s sample (2 are unstable on Prestero's cross-flow drag), an
offset-free disturbance estimate with two guards, and a computed-torque warm start.</li>
<li>With these baselines both fuzzy controllers are within 4 % of ANS in cost; the paper's ranking
(ANS 45, ANFSGA 65, ANFSMC 90) is reproduced only by the literal reconstructions, which are weak on
this vehicle.</li>
</ul>
<h3>References, cost and closed loop (docs/experiments.md)</h3>
<ul>
<li>The depth step and the attitude set-points of case 1 pass through a critically damped
prefilter (τ = 0.5 s): a 60° roll step at t = 0 is not trackable; X and Y are the paper's curves
unchanged (X starts 4 m from the vehicle).</li>
<li>The straight line of Fig. 7 is not specified by the paper: ours runs north-east at 1 m/s with
the case-1 depth step, for 20 s. The spiral's missing components (depth, attitude) are the case-1
depth step, level attitude and the path-tangent heading; one lap, 52.36 s, starting on the path.</li>
<li>Cost J = Σⱼ(ISEⱼ + IAEⱼ + Mpⱼ/4) of eq. (58) with a robust overshoot definition (units mixed as
in the paper); a run that leaves the envelope costs a graded penalty 1e5·(1 + (T − t_fail)/T),
never an undefined number. Disturbances are evaluated once per 10-ms step and held (changes J by 5e-4 relative).</li>
</ul>
<h3>The studies (docs/studies.md)</h3>
<ul>
<li>Tuned vector: ANS's 36 parameters on case 1 under the paper disturbances, one realisation per
run, random initial population (no hand-set agent), 370 iterations (the last row of Table 1; the
text never states the count), 30 runs per algorithm and population at full budget (the quick run
uses 3 runs × 20 iterations).</li>
<li>Null controls added: plain GWO and uniform random search, to show whether “improved” buys
anything. Best population = lowest median final cost (the paper does not say how it chose).</li>
<li>Each run is also scored on held-out seeds 1–8 (over-fitting to the tuning realisation), and an
evaluation-matched view compares algorithms at equal evaluation budgets (populations spend
different budgets).</li>
<li>Table 2: 30 samples (seeds 1–30) at full budget; the paper's table is the first 8. Statistics:
EP of eq. (64) from the means, paired Wilcoxon, percentile bootstrap intervals.</li>
<li>The paper's Table 1 is not monotone (IGWO rises from 45.2411 at iteration 340 to 45.6432 at 370,
which an elitist best-so-far mean cannot do) and drops 42–58 % for every algorithm between
iterations 280 and 310; it is shown as printed.</li>
<li>Figs. 6 and 8 in the paper show the paths over a bathymetry of 48–52° E, 29–31° N; the paper
names no data set. Without a user grid (<code>auvlab plot --bathymetry FILE</code>) the report
draws a SYNTHETIC seafloor, labelled as such.</li>
</ul>
"#;
