//! Figures, tables and the report from the small fixture of result folders in
//! `tests/fixtures/results` (trimmed from a `--quick` run of the four studies; the
//! sensitivity, robustness and tuning-variance folders and the transient/steady split of
//! `table2/decomposition.csv` are hand-made, labelled in their manifests).

use auvlab_plot::bathymetry::{Grid, Origin, Seafloor};
use auvlab_plot::data::StudyDir;
use auvlab_plot::report::{ReportContext, render_report, write_report};
use auvlab_plot::tables::{Table, table1, table2, table2_ep};
use auvlab_plot::{Outcome, PlotOptions, SeafloorOptions, plot};
use std::path::{Path, PathBuf};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let p = e.path();
        if p.is_dir() {
            copy_dir(&p, &to.join(e.file_name()));
        } else {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

/// A fresh copy of the fixture results (tests may change it).
fn results(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("auvlab-plot-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    copy_dir(&fixtures().join("results"), &d.join("results"));
    d
}

fn opts(dir: &Path, only: Option<&str>) -> PlotOptions {
    PlotOptions {
        results: dir.join("results"),
        out: dir.join("figures"),
        only: only.map(|s| s.split(',').map(String::from).collect()),
        seafloor: SeafloorOptions::default(),
    }
}

fn png_size(path: &Path) -> (u32, u32) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let r = dec.read_info().unwrap();
    let info = r.info();
    (info.width, info.height)
}

fn svg_size(path: &Path) -> (u32, u32) {
    let s = std::fs::read_to_string(path).unwrap();
    let start = s.find("<svg").expect("an svg element");
    let tag = &s[start..start + s[start..].find('>').unwrap()];
    let attr = |n: &str| -> u32 {
        let k = format!(" {n}=\"");
        let a = tag.find(&k).unwrap() + k.len();
        tag[a..a + tag[a..].find('"').unwrap()].parse().unwrap()
    };
    assert!(
        s.trim_end().ends_with("</svg>"),
        "{} is not a whole SVG",
        path.display()
    );
    (attr("width"), attr("height"))
}

const FIGURES: [&str; 13] = [
    "fig3",
    "cd",
    "fig4",
    "fig4-evaluations",
    "fig5",
    "fig6",
    "fig7",
    "fig8",
    "fig9",
    "sensitivity",
    "robustness",
    "robustness-grid",
    "tuning-variance",
];

fn figures(o: &Outcome) -> Vec<&auvlab_plot::Rendered> {
    o.made.iter().flat_map(|m| &m.figures).collect()
}

#[test]
fn every_figure_is_a_png_and_an_svg_of_its_size() {
    let d = results("all");
    let o = plot(&opts(&d, None)).unwrap();
    assert!(o.skipped.is_empty(), "{:?}", o.skipped);
    let names: Vec<&str> = figures(&o).iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, FIGURES);
    for f in figures(&o) {
        assert!(f.png.is_file() && f.svg.is_file());
        assert_eq!(png_size(&f.png), f.size, "{}", f.name);
        assert_eq!(svg_size(&f.svg), f.size, "{}", f.name);
        let svg = std::fs::read_to_string(&f.svg).unwrap();
        assert!(
            !svg.contains("NaN") && !svg.contains("inf\""),
            "{} holds a non-finite number",
            f.name
        );
    }
    for t in ["table1", "table2", "table2_ep"] {
        for ext in ["csv", "md"] {
            let p = d.join("figures").join(format!("{t}.{ext}"));
            let s = std::fs::read_to_string(&p).unwrap();
            assert!(!s.contains("NaN"), "{}", p.display());
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// Multiplies the number in `column` of data row `row` of a CSV file by `factor`.
fn bump(path: &Path, column: &str, row: usize, factor: f64) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let c = lines[0].split(',').position(|h| h == column).unwrap();
    let mut cells: Vec<String> = lines[row + 1].split(',').map(String::from).collect();
    let v: f64 = cells[c].parse().unwrap();
    cells[c] = format!("{}", if v == 0.0 { factor } else { v * factor });
    lines[row + 1] = cells.join(",");
    std::fs::write(path, lines.join("\n") + "\n").unwrap();
}

#[test]
fn every_figure_changes_when_its_data_change() {
    let d = results("change");
    let before = plot(&opts(&d, None)).unwrap();
    let bytes = |o: &Outcome| -> Vec<(String, Vec<u8>, Vec<u8>)> {
        figures(o)
            .iter()
            .map(|f| {
                (
                    f.name.clone(),
                    std::fs::read(&f.png).unwrap(),
                    std::fs::read(&f.svg).unwrap(),
                )
            })
            .collect()
    };
    let b0 = bytes(&before);
    let r = d.join("results");
    bump(&r.join("population/runs.csv"), "cost", 0, 3.0);
    let summary = r.join("population/summary.json");
    let s = std::fs::read_to_string(&summary).unwrap();
    let mut j: serde_json::Value = serde_json::from_str(&s).unwrap();
    j["friedman_by_population"][0]["test"]["mean_ranks"]["igwo"] = serde_json::json!(6.5);
    std::fs::write(&summary, serde_json::to_string(&j).unwrap()).unwrap();
    bump(&r.join("convergence/convergence.csv"), "mean", 5, 2.0);
    bump(
        &r.join("convergence/convergence.csv"),
        "evaluations",
        5,
        1.5,
    );
    for t in ["paper", "straight", "spiral"] {
        bump(
            &r.join(format!("tracking/{t}/ans/trajectory.csv")),
            "y",
            30,
            1.5,
        );
    }
    bump(&r.join("table2/runs.csv"), "cost", 2, 1.5);
    bump(&r.join("sensitivity/sensitivity.csv"), "ep_percent", 1, 2.0);
    bump(&r.join("robustness/robustness.csv"), "mean", 2, 2.0);
    let grid_row = std::fs::read_to_string(r.join("robustness/robustness.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .position(|l| l.starts_with("grid"))
        .unwrap();
    bump(&r.join("robustness/robustness.csv"), "mean", grid_row, 2.0);
    bump(&r.join("tuning-variance/runs.csv"), "heldout_cost", 0, 2.0);
    let after = plot(&opts(&d, None)).unwrap();
    for ((name, png0, svg0), (_, png1, svg1)) in b0.iter().zip(bytes(&after)) {
        assert_ne!(png0, &png1, "{name}.png did not change with its data");
        assert_ne!(svg0, &svg1, "{name}.svg did not change with its data");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn tables_round_trip_and_hold_the_study_values() {
    let r = fixtures().join("results");
    let conv = StudyDir::require(&r, "convergence", "table1.csv").unwrap();
    let t2 = StudyDir::require(&r, "table2", "table2.csv").unwrap();
    for t in [
        table1(&conv).unwrap(),
        table2(&t2).unwrap(),
        table2_ep(&t2).unwrap(),
    ] {
        let back = Table::from_csv(&t.title, &t.to_csv()).unwrap();
        assert_eq!(back.columns, t.columns);
        assert_eq!(back.rows, t.rows, "{}", t.title);
        let md = t.to_markdown();
        assert_eq!(
            md.lines().filter(|l| l.starts_with('|')).count(),
            t.rows.len() + 2
        );
    }
    // Ours beside the paper's: paper eq. (64) values and Table 2 means are there.
    let ep = table2_ep(&t2).unwrap();
    let col = ep
        .columns
        .iter()
        .position(|c| c == "paper_ep_percent")
        .unwrap();
    let paper: Vec<f64> = ep
        .rows
        .iter()
        .filter_map(|r| match &r[col] {
            auvlab_plot::tables::Cell::Num(v) => Some(*v),
            _ => None,
        })
        .collect();
    for (got, want) in paper.iter().zip([30.8388, 43.5245, 49.9285]) {
        assert!((got - want).abs() < 1e-4, "{got} vs {want}");
    }
    let t = table2(&t2).unwrap();
    let mean = t
        .rows
        .iter()
        .find(|r| r[0] == auvlab_plot::tables::Cell::Text("mean".into()))
        .unwrap();
    let pc = t.columns.iter().position(|c| c == "paper_ans").unwrap();
    assert_eq!(mean[pc], auvlab_plot::tables::Cell::Num(45.0509));
    let t1 = table1(&conv).unwrap();
    assert!(t1.columns.contains(&"paper_igwo".to_string()));
}

/// Every `href` and `src` of the page: none external, each file there, each `#id` defined.
#[test]
fn every_link_and_image_of_the_report_resolves() {
    let d = results("report");
    let o = opts(&d, None);
    let outcome = plot(&o).unwrap();
    let path = d.join("report.html");
    let ctx = ReportContext {
        program: "auvlab test".into(),
        git_revision: None,
        command: "test".into(),
    };
    write_report(&o, &outcome, &path, &ctx).unwrap();
    let html = std::fs::read_to_string(&path).unwrap();
    assert!(!html.contains("NaN"));
    assert!(
        !html.contains("<link")
            && !html.contains("<script src")
            && !html.contains("<img src=\"http")
    );
    let mut links = 0;
    for attr in ["href=\"", "src=\""] {
        for (i, _) in html.match_indices(attr) {
            let v = &html[i + attr.len()..];
            let v = &v[..v.find('"').unwrap()];
            assert!(
                !v.contains("://") && !v.starts_with("//"),
                "external link {v}"
            );
            if let Some(id) = v.strip_prefix('#') {
                assert!(html.contains(&format!("id=\"{id}\"")), "no element #{id}");
            } else if !v.starts_with("data:") {
                assert!(
                    d.join(v).is_file(),
                    "{v} does not resolve next to the report"
                );
            }
            links += 1;
        }
    }
    assert!(links > 20, "{links} links");
    // Every figure is inline, the 3-D view's data are embedded, the paper's claims labelled.
    assert_eq!(html.matches("<svg").count(), FIGURES.len());
    assert!(html.contains("id=\"viewer-data\"") && html.contains("\"trajectories\":[{"));
    assert!(html.contains("paper (claimed)") && html.contains("Departures from the paper"));
    assert!(html.contains("git_revision") || html.contains("git revision"));
    // Rendering twice gives the same page (no clock, no randomness).
    assert_eq!(render_report(&o, &outcome, &path, &ctx).unwrap(), html);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_missing_study_names_its_file_and_command() {
    let d = results("missing");
    std::fs::remove_dir_all(d.join("results/population")).unwrap();
    let e = plot(&opts(&d, Some("fig3"))).unwrap_err();
    assert!(e.is_input());
    let m = e.to_string();
    assert!(
        m.contains("population/runs.csv") && m.contains("auvlab study population"),
        "{m}"
    );
    // Without --only the figure is skipped, with its reason.
    let o = plot(&opts(&d, None)).unwrap();
    assert!(
        o.skipped
            .iter()
            .any(|(n, why)| n == "fig3" && why.contains("auvlab study population"))
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn malformed_files_are_errors_naming_the_field() {
    let d = results("bad");
    let r = d.join("results");
    let p = r.join("table2/runs.csv");
    let text = std::fs::read_to_string(&p)
        .unwrap()
        .replacen(",cost,", ",kost,", 1);
    std::fs::write(&p, text).unwrap();
    let e = plot(&opts(&d, Some("fig9"))).unwrap_err().to_string();
    assert!(
        e.contains("no column `cost`") && e.contains("auvlab study table2"),
        "{e}"
    );
    let p = r.join("tuning-variance/runs.csv");
    let text = std::fs::read_to_string(&p).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines[1] = "ans,0,11.2,eleven";
    std::fs::write(&p, lines.join("\n")).unwrap();
    let e = plot(&opts(&d, Some("tuning-variance")))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("row 1") && e.contains("heldout_cost") && e.contains("eleven"),
        "{e}"
    );
    let m = r.join("tracking/manifest.json");
    let text = std::fs::read_to_string(&m)
        .unwrap()
        .replace("\"complete\": true", "\"complete\": false");
    std::fs::write(&m, text).unwrap();
    let e = plot(&opts(&d, Some("fig5"))).unwrap_err().to_string();
    assert!(
        e.contains("complete") && e.contains("auvlab study tracking"),
        "{e}"
    );
    let e = plot(&opts(&d, Some("fig42"))).unwrap_err().to_string();
    assert!(e.contains("fig42") && e.contains("fig3"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_nan_split_is_a_note_not_a_nan() {
    let d = results("nan");
    let p = d.join("results/table2/decomposition.csv");
    let text = std::fs::read_to_string(&p).unwrap();
    let mut out = String::new();
    for (i, l) in text.lines().enumerate() {
        if i == 0 {
            out += l;
        } else {
            let mut c: Vec<&str> = l.split(',').collect();
            c[3] = "NaN";
            c[4] = "NaN";
            c[5] = "NaN";
            out += &c.join(",");
        }
        out.push('\n');
    }
    std::fs::write(&p, out).unwrap();
    let o = plot(&opts(&d, Some("fig9"))).unwrap();
    let svg = std::fs::read_to_string(&o.made[0].figures[0].svg).unwrap();
    assert!(svg.contains("no transient/steady split") && !svg.contains("NaN"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bathymetry_grids_load_interpolate_and_must_cover_the_path() {
    let b = fixtures().join("bathymetry");
    let asc = Grid::read(&b.join("small.asc"), false).unwrap();
    let xyz = Grid::read(&b.join("small.csv"), false).unwrap();
    assert_eq!((asc.ncols, asc.nrows), (5, 4));
    assert_eq!(asc.depth, xyz.depth);
    // Row 0 is the southernmost: 20 23 26 29 32; the node at (49.95, 29.95) is 25.
    assert!((asc.depth(49.95, 29.95).unwrap() - 25.0).abs() < 1e-9);
    // Midway between nodes: bilinear.
    assert!((asc.depth(49.925, 29.9).unwrap() - 21.5).abs() < 1e-9);
    assert!(asc.depth(49.0, 29.9).is_none());
    let elev = Grid::read(&b.join("small.asc"), true).unwrap();
    assert!((elev.depth(49.95, 29.95).unwrap() + 25.0).abs() < 1e-9);
    let e = Grid::read(&b.join("broken.asc"), false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("row 2, column 2") && e.contains("\"x\""), "{e}");
    // The fixture's paths on the small grid: inside at its centre, outside near its edge.
    let d = results("floor");
    let mut o = opts(&d, Some("fig6,fig8"));
    o.seafloor = SeafloorOptions {
        file: Some(b.join("small.asc")),
        origin: None,
        elevation: false,
        synthetic_fallback: false,
    };
    let out = plot(&o).unwrap();
    assert_eq!(out.made.len(), 2);
    let (label, origin) = out.seafloor.clone().unwrap();
    assert!(label.contains("small.asc"));
    assert!(
        (origin.lon - 50.0).abs() < 1e-12 && (origin.lat - 29.975).abs() < 1e-12,
        "{origin:?}"
    );
    o.seafloor.origin = Some(Origin {
        lon: 50.1,
        lat: 30.05,
    });
    let e = plot(&o).unwrap_err();
    assert!(
        e.is_input() && e.to_string().contains("does not cover"),
        "{e}"
    );
    o.seafloor.synthetic_fallback = true;
    let out = plot(&o).unwrap();
    assert!(out.notes.iter().any(|n| n.contains("SYNTHETIC")));
    assert!(out.seafloor.unwrap().0.contains("SYNTHETIC"));
    let svg = std::fs::read_to_string(d.join("figures/fig6.svg")).unwrap();
    assert!(svg.contains("SYNTHETIC"));
    // A file that does not parse is an error unless the fallback is asked for.
    o.seafloor.file = Some(b.join("broken.asc"));
    o.seafloor.synthetic_fallback = false;
    assert!(plot(&o).unwrap_err().to_string().contains("broken.asc"));
    assert!(Seafloor::Synthetic.label().contains("SYNTHETIC"));
    let _ = std::fs::remove_dir_all(&d);
}
