//! Tables 1 and 2 normalised for the report: ours beside the paper's, labelled, as CSV and
//! Markdown (and HTML for the report), with paper eq. (64).

use crate::PlotError;
use crate::data::{Csv, StudyDir};
use serde_json::Value;

/// A table cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Nothing (a value the paper did not print, or a view without it).
    Empty,
    /// A number (finite).
    Num(f64),
    /// Text.
    Text(String),
}

impl Cell {
    fn csv(&self) -> String {
        match self {
            Cell::Empty => String::new(),
            Cell::Num(v) => format!("{v}"),
            Cell::Text(s) => {
                if s.contains([',', '"', '\n']) {
                    format!("\"{}\"", s.replace('"', "\"\""))
                } else {
                    s.clone()
                }
            }
        }
    }

    /// The cell as shown in Markdown and HTML (numbers to 4 decimals, the paper's precision).
    pub fn shown(&self) -> String {
        match self {
            Cell::Empty => "—".into(),
            Cell::Num(v) => {
                if v.fract() == 0.0 && v.abs() < 1e9 {
                    format!("{v:.0}")
                } else {
                    format!("{v:.4}")
                }
            }
            Cell::Text(s) => s.clone(),
        }
    }

    fn parse(s: &str) -> Cell {
        if s.is_empty() {
            Cell::Empty
        } else {
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Cell::Num(v),
                _ => Cell::Text(s.to_string()),
            }
        }
    }
}

/// A table: a title, column names, rows and notes.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// What it is.
    pub title: String,
    /// Column names (the CSV header).
    pub columns: Vec<String>,
    /// Rows, each as long as `columns`.
    pub rows: Vec<Vec<Cell>>,
    /// Lines printed under the Markdown table (not in the CSV).
    pub notes: Vec<String>,
}

impl Table {
    /// The CSV text (header, then rows; numbers in Rust's shortest round-trip form).
    pub fn to_csv(&self) -> String {
        let mut s = self
            .columns
            .iter()
            .map(|c| Cell::Text(c.clone()).csv())
            .collect::<Vec<_>>()
            .join(",");
        s.push('\n');
        for r in &self.rows {
            s += &r.iter().map(Cell::csv).collect::<Vec<_>>().join(",");
            s.push('\n');
        }
        s
    }

    /// Reads a table back from [`Table::to_csv`]'s text (title and notes are not in it).
    pub fn from_csv(title: &str, text: &str) -> Result<Table, PlotError> {
        let mut r = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(text.as_bytes());
        let columns: Vec<String> = r
            .headers()
            .map_err(|e| PlotError::data(title, e.to_string()))?
            .iter()
            .map(String::from)
            .collect();
        let mut rows = Vec::new();
        for rec in r.records() {
            let rec = rec.map_err(|e| PlotError::data(title, e.to_string()))?;
            rows.push(rec.iter().map(Cell::parse).collect());
        }
        Ok(Table {
            title: title.into(),
            columns,
            rows,
            notes: vec![],
        })
    }

    /// A Markdown table with its title and notes.
    pub fn to_markdown(&self) -> String {
        let mut s = format!("## {}\n\n| {} |\n|", self.title, self.columns.join(" | "));
        s += &"---|".repeat(self.columns.len());
        s.push('\n');
        for r in &self.rows {
            s += &format!(
                "| {} |\n",
                r.iter().map(Cell::shown).collect::<Vec<_>>().join(" | ")
            );
        }
        for n in &self.notes {
            s += &format!("\n{n}\n");
        }
        s
    }

    /// An HTML table (escaped), columns whose name starts with `paper` marked for styling.
    pub fn to_html(&self) -> String {
        let paper: Vec<bool> = self
            .columns
            .iter()
            .map(|c| c.starts_with("paper"))
            .collect();
        let mut s = String::from("<table><thead><tr>");
        for (c, p) in self.columns.iter().zip(&paper) {
            s += &format!(
                "<th{}>{}</th>",
                if *p { " class=\"paper\"" } else { "" },
                crate::report::esc(c)
            );
        }
        s += "</tr></thead><tbody>";
        for r in &self.rows {
            s += "<tr>";
            for (c, p) in r.iter().zip(paper.iter().chain(std::iter::repeat(&false))) {
                s += &format!(
                    "<td{}>{}</td>",
                    if *p { " class=\"paper\"" } else { "" },
                    crate::report::esc(&c.shown())
                );
            }
            s += "</tr>";
        }
        s += "</tbody></table>";
        s
    }
}

fn cell_of(csv: &Csv, r: usize, c: usize) -> Result<Cell, PlotError> {
    let t = csv.text(r, c);
    if t.is_empty() {
        return Ok(Cell::Empty);
    }
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(Cell::Num(v)),
        Ok(_) => Ok(Cell::Empty),
        Err(_) => Ok(Cell::Text(t.to_string())),
    }
}

/// A study file's columns arranged as a table: ours beside the paper's.
struct OursBesidePaper {
    /// Our column names (neither a key nor `paper_*`), in file order.
    ours: Vec<String>,
    /// The table's column names.
    columns: Vec<String>,
    /// The table's rows.
    rows: Vec<Vec<Cell>>,
}

/// The view of `csv` with the `keys` columns first, then each of our columns (every other
/// column not named `paper_*`) followed by its `paper_` twin where the file has one.
fn ours_beside_paper(csv: &Csv, keys: &[usize]) -> Result<OursBesidePaper, PlotError> {
    let ours: Vec<(usize, String)> = csv
        .headers
        .iter()
        .enumerate()
        .filter(|(i, h)| !keys.contains(i) && !h.starts_with("paper_"))
        .map(|(i, h)| (i, h.clone()))
        .collect();
    let mut columns: Vec<String> = keys.iter().map(|&k| csv.headers[k].clone()).collect();
    let mut src = keys.to_vec();
    for (i, a) in &ours {
        columns.push(a.clone());
        src.push(*i);
        if let Ok(p) = csv.col(&format!("paper_{a}")) {
            columns.push(format!("paper_{a}"));
            src.push(p);
        }
    }
    let mut rows = Vec::new();
    for r in 0..csv.rows.len() {
        rows.push(
            src.iter()
                .map(|&c| cell_of(csv, r, c))
                .collect::<Result<Vec<_>, _>>()?,
        );
    }
    Ok(OursBesidePaper {
        ours: ours.into_iter().map(|(_, a)| a).collect(),
        columns,
        rows,
    })
}

/// Table 1 from `convergence/table1.csv`: per iteration, each algorithm's mean best-so-far
/// (ours) beside the paper's printed value.
pub fn table1(s: &StudyDir) -> Result<Table, PlotError> {
    let csv = s.csv("table1.csv")?;
    let it = csv.col("iteration")?;
    let summary = s.json("summary.json").ok();
    let chosen = summary
        .as_ref()
        .and_then(|j| j.get("chosen_populations"))
        .and_then(Value::as_object)
        .cloned()
        .unwrap_or_default();
    let OursBesidePaper {
        ours,
        columns,
        rows,
    } = ours_beside_paper(&csv, &[it])?;
    let ns: Vec<String> = ours
        .iter()
        .map(|a| match chosen.get(a).and_then(Value::as_u64) {
            Some(n) => format!("{a} N = {n}"),
            None => a.clone(),
        })
        .collect();
    let runs = s
        .manifest
        .pointer("/config/base/replicates")
        .and_then(Value::as_u64)
        .map_or_else(|| "?".into(), |v| v.to_string());
    let mut notes = vec![format!(
        "Ours: mean best-so-far J of eq. (58) over {runs} runs per algorithm ({}). Columns \
         `paper_*`: the paper's printed Table 1 (its claim, not our computation), only at the \
         iterations our study reached.",
        ns.join(", ")
    )];
    if !columns.iter().any(|c| c.starts_with("paper_")) {
        notes.push("The paper's columns are absent: this study is not the paper's case.".into());
    }
    Ok(Table {
        title: "Table 1 — mean best-so-far cost against iteration (ours beside the paper's)".into(),
        columns,
        rows,
        notes,
    })
}

/// Table 2 from `table2/table2.csv`: per sample (and mean, sd, median) each controller's J
/// beside the paper's printed value.
pub fn table2(s: &StudyDir) -> Result<Table, PlotError> {
    let csv = s.csv("table2.csv")?;
    let (cs, ck) = (csv.col("sample")?, csv.col("seed")?);
    let OursBesidePaper { columns, rows, .. } = ours_beside_paper(&csv, &[cs, ck])?;
    Ok(Table {
        title: "Table 2 — cost J of eq. (58) per sample, the four controllers on case 1 (ours beside the paper's)".into(),
        columns,
        rows,
        notes: vec![
            "Columns `paper_*`: the paper's printed Table 2 (its claim, not our computation); the \
             mean row of the paper's columns is its printed Average."
                .into(),
        ],
    })
}

/// Paper eq. (64) from `table2/table2_stats.csv`: EP of the first controller over each other, ours
/// with its bootstrap interval, beside the paper's.
pub fn table2_ep(s: &StudyDir) -> Result<Table, PlotError> {
    let csv = s.csv("table2_stats.csv")?;
    let names = [
        ("samples", "samples"),
        ("controller", "baseline"),
        ("mean_first", "mean_J_first"),
        ("mean", "mean_J_baseline"),
        ("enhancement_percent", "ep_percent"),
        ("enhancement_low", "ep_low"),
        ("enhancement_high", "ep_high"),
        ("first_wins", "first_wins"),
        ("wilcoxon_p", "wilcoxon_p"),
        ("paper_enhancement_percent", "paper_ep_percent"),
    ];
    let src: Vec<usize> = names
        .iter()
        .map(|(c, _)| csv.col(c))
        .collect::<Result<_, _>>()?;
    let mut rows = Vec::new();
    for r in 0..csv.rows.len() {
        rows.push(
            src.iter()
                .map(|&c| cell_of(&csv, r, c))
                .collect::<Result<Vec<_>, _>>()?,
        );
    }
    Ok(Table {
        title:
            "Eq. (64) — enhancement EP = (1 − J̄_ANSIGWO / J̄_B) · 100 % (ours beside the paper's)"
                .into(),
        columns: names.iter().map(|(_, n)| n.to_string()).collect(),
        rows,
        notes: vec![
            "ep_low/ep_high: percentile-bootstrap 95 % interval (samples resampled in pairs); \
             wilcoxon_p: paired signed-rank test; paper_ep_percent: from the paper's printed means \
             (30.8388, 43.5245, 49.9285 %), its claim."
                .into(),
        ],
    })
}
