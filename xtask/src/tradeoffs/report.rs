//! The report: one section per trade (what the choice is, its error, its cost and a
//! takeaway made from the numbers), a summary table, written as Markdown.

use super::images::ImageError;
use super::timing::Timing;

#[derive(Default)]
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    pub fn new(header: &[&str]) -> Table {
        Table {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    pub fn markdown(&self) -> String {
        // A `|` inside a cell (as in |ΔR|) would end the cell.
        let line = |cells: &[String]| {
            let cells: Vec<String> = cells.iter().map(|c| c.replace('|', "\\|")).collect();
            format!("| {} |\n", cells.join(" | "))
        };
        let mut text = line(&self.header);
        text += &line(
            &self
                .header
                .iter()
                .map(|_| "---".to_string())
                .collect::<Vec<_>>(),
        );
        for row in &self.rows {
            text += &line(row);
        }
        text
    }
}

pub struct Section {
    pub title: String,
    /// What the choice is and how it is measured.
    pub description: String,
    /// Paragraphs and tables, in order.
    pub body: Vec<String>,
    pub takeaway: String,
}

impl Section {
    pub fn new(title: &str, description: &str) -> Section {
        Section {
            title: title.to_string(),
            description: description.to_string(),
            body: Vec::new(),
            takeaway: String::new(),
        }
    }

    pub fn table(&mut self, table: &Table) {
        self.body.push(table.markdown());
    }

    pub fn paragraph(&mut self, text: impl Into<String>) {
        self.body.push(text.into());
    }

    pub fn markdown(&self) -> String {
        let mut text = format!("## {}\n\n{}\n\n", self.title, self.description);
        for part in &self.body {
            text += part.trim_end();
            text += "\n\n";
        }
        text += &format!("**Takeaway:** {}\n", self.takeaway);
        text
    }
}

/// A line of the summary table at the top.
pub struct SummaryRow {
    pub trade: String,
    pub variant: String,
    pub error: Option<ImageError>,
    /// The error in the quantity itself (reflectance, energy, …), where there is one.
    pub quantity: String,
    pub cost: Option<Timing>,
}

pub fn summary_table(rows: &[SummaryRow]) -> Table {
    let mut table = Table::new(&[
        "trade",
        "variant",
        "mean (codes)",
        "max (codes)",
        "PSNR",
        "quantity error",
        "ms / frame, median (p10–p90)",
    ]);
    for row in rows {
        let (mean, max, psnr) = match &row.error {
            Some(e) => (codes(e.mean), codes(e.max), psnr(e.psnr)),
            None => ("–".into(), "–".into(), "–".into()),
        };
        let cost = row.cost.map_or("–".into(), |t| t.text());
        table.row(vec![
            row.trade.clone(),
            row.variant.clone(),
            mean,
            max,
            psnr,
            if row.quantity.is_empty() {
                "–".into()
            } else {
                row.quantity.clone()
            },
            cost,
        ]);
    }
    table
}

/// The columns of an image error, for a section's table.
pub const ERROR_COLUMNS: [&str; 5] = ["mean", "p99", "max", "PSNR", "px > 1 code"];

pub fn error_cells(e: &ImageError) -> Vec<String> {
    vec![
        codes(e.mean),
        codes(e.p99),
        codes(e.max),
        psnr(e.psnr),
        percent(e.over_one_code),
    ]
}

/// A number of codes: more digits when it is small.
pub fn codes(value: f64) -> String {
    if value == 0.0 {
        "0".into()
    } else if value < 0.001 {
        format!("{value:.1e}")
    } else if value < 0.01 {
        format!("{value:.4}")
    } else if value < 10.0 {
        format!("{value:.2}")
    } else {
        format!("{value:.1}")
    }
}

pub fn psnr(db: f64) -> String {
    if db.is_infinite() {
        "∞".into()
    } else {
        format!("{db:.1} dB")
    }
}

pub fn percent(share: f64) -> String {
    if share == 0.0 {
        "0%".into()
    } else if share < 1e-5 {
        "<0.001%".into()
    } else if share < 0.001 {
        format!("{:.3}%", share * 100.0)
    } else {
        format!("{:.1}%", share * 100.0)
    }
}

/// A small real number with sensible digits.
pub fn number(value: f64) -> String {
    if value == 0.0 {
        "0".into()
    } else if value.abs() < 0.001 {
        format!("{value:.2e}")
    } else if value.abs() < 1.0 {
        format!("{value:.4}")
    } else {
        format!("{value:.3}")
    }
}

/// "+1.2 ms (+8%) per frame" of `variant` against `base`, by medians, with ", within
/// the frame-to-frame spread" when the difference is smaller than half the p10–p90
/// spread of either.
pub fn cost_change(variant: &Timing, base: &Timing) -> String {
    let delta = variant.median - base.median;
    let spread = 0.5 * (variant.p90 - variant.p10).max(base.p90 - base.p10);
    format!(
        "{:+.2} ms ({:+.0}%) per frame{}",
        delta,
        100.0 * delta / base.median.max(1e-9),
        if delta.abs() < spread {
            ", within the frame-to-frame spread"
        } else {
            ""
        }
    )
}
