//! A comparison as text: the console table and `compare.md`.

use super::compare::{Change, Comparison, METHOD};
use super::format::{fmt_number, md_text, plain_text};

impl Comparison {
    fn rows(&self, text: &dyn Fn(&str) -> String) -> Vec<[String; 6]> {
        self.jobs
            .iter()
            .map(|j| {
                let mut job = text(&j.job);
                if let Some(p) = &j.paired_with {
                    job.push_str(&format!(" → {}", text(p)));
                }
                [
                    job,
                    fmt_number(j.ratio, 3),
                    j.interval.map_or("—".into(), |[lo, hi]| {
                        format!("[{}, {}]", fmt_number(Some(lo), 3), fmt_number(Some(hi), 3))
                    }),
                    format!(
                        "{} → {}",
                        fmt_number(Some(j.base_estimate), 6),
                        fmt_number(Some(j.new_estimate), 6)
                    ),
                    format!("{:.2e}", j.p_adjusted),
                    j.change.to_string(),
                ]
            })
            .collect()
    }

    fn head(&self) -> String {
        format!(
            "{} ({}) → {} ({}); slower than ×{} flagged at family-wise α = {}",
            self.base.label(),
            self.base.date,
            self.new.label(),
            self.new.date,
            self.slower,
            self.alpha
        )
    }

    /// The console table.
    pub fn table(&self) -> String {
        let header = [
            "job",
            "efficiency ratio",
            "interval",
            "estimate base → new",
            "p (Holm)",
            "verdict",
        ];
        let rows = self.rows(&plain_text);
        let mut width: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
        for r in &rows {
            for (w, c) in width.iter_mut().zip(r) {
                *w = (*w).max(c.chars().count());
            }
        }
        let line = |cells: &[String]| {
            let mut s = String::new();
            for (c, w) in cells.iter().zip(&width) {
                s.push_str(c);
                s.push_str(&" ".repeat(w - c.chars().count() + 2));
            }
            s.trim_end().to_owned() + "\n"
        };
        let mut out = format!("{}\n", self.head());
        out.push_str(&line(&header.map(String::from)));
        for r in &rows {
            out.push_str(&line(r));
        }
        out.push_str(&self.footer());
        out
    }

    fn footer(&self) -> String {
        let mut out = format!(
            "{} faster, {} slower, {} unchanged, {} estimate changed\n",
            self.count(Change::Faster),
            self.count(Change::Slower),
            self.count(Change::Unchanged),
            self.count(Change::EstimateChanged)
        );
        for w in &self.warnings {
            out.push_str(&format!("warning: {w}\n"));
        }
        for (what, jobs) in [("base", &self.only_base), ("new", &self.only_new)] {
            if !jobs.is_empty() {
                out.push_str(&format!("only in the {what} run: {}\n", jobs.join("; ")));
            }
        }
        out
    }

    /// `compare.md`, with the plot file's name if there is one.
    pub fn markdown(&self, plot: Option<&str>) -> String {
        let mut out = format!("# furnace compare\n\n{}\n\n", md_text(&self.head()));
        out.push_str("| job | efficiency ratio | interval | estimate base → new | p (Holm) | verdict |\n|---|---|---|---|---|---|\n");
        for r in self.rows(&md_text) {
            out.push_str(&format!("| {} |\n", r.join(" | ")));
        }
        out.push('\n');
        for line in self.footer().lines() {
            out.push_str(&md_text(line));
            out.push_str("  \n");
        }
        out.push_str(&format!("\n## Method\n\n{METHOD}\n"));
        if let Some(p) = plot {
            out.push_str(&format!(
                "\n## Efficiency across commits\n\n![efficiency]({p})\n"
            ));
        }
        out
    }
}
