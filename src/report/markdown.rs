//! `report.md`: the tables a person reads, one per case and sensor, with the plots.

use super::format::{fmt_number, fmt_resolution, fmt_seconds, md_text};
use super::Report;
use crate::gate::Verdict;
use crate::gate::{CaseOutcome, SLOPE_LEVEL};
use std::fmt::Write;

fn verdict(c: &CaseOutcome) -> &'static str {
    match c.verdict {
        Verdict::Pass => "pass",
        Verdict::Fail => "**FAIL**",
        Verdict::Inconclusive => "*inconclusive*",
        Verdict::NotApplicable => "n/a",
    }
}

fn estimate(c: &CaseOutcome) -> String {
    match (c.estimate, c.ci_low, c.ci_high) {
        (Some(e), Some(lo), Some(hi)) => {
            format!(
                "{} ± {}",
                fmt_number(Some(e), 7),
                fmt_number(Some(0.5 * (hi - lo)), 2)
            )
        }
        (e, _, _) => fmt_number(e, 7),
    }
}

fn slope(c: &CaseOutcome) -> String {
    match (&c.convergence, &c.convergence_note) {
        (Some(f), _) => format!("{:.3} [{:.3}, {:.3}]", f.slope, f.ci_low, f.ci_high),
        (None, Some(note)) if c.verdict != Verdict::NotApplicable => md_text(note),
        _ => "—".into(),
    }
}

fn row(c: &CaseOutcome) -> String {
    let name = if c.planted {
        format!("`{}` (planted bug)", c.estimator)
    } else {
        format!("`{}`", c.estimator)
    };
    let pixel = if c.measurements > 1 && c.verdict != Verdict::NotApplicable {
        format!(" (worst of {}: #{})", c.measurements, c.measurement)
    } else {
        String::new()
    };
    format!(
        "| {name} | {} | {}{pixel} | {} | {} | {} | {} | {} | {} | {} | {} |",
        verdict(c),
        estimate(c),
        fmt_number(Some(c.expected), 7),
        if c.verdict == Verdict::NotApplicable {
            "—".into()
        } else {
            format!("{:.3e}", c.p_value)
        },
        fmt_resolution(c.power.as_ref()),
        if c.samples > 0 {
            c.samples.to_string()
        } else {
            "—".into()
        },
        fmt_number(c.variance, 3),
        fmt_seconds(c.time_per_sample),
        fmt_number(c.efficiency, 3),
        slope(c),
    )
}

/// The Markdown report; `plots` names each (case, sensor) group's SVG files.
pub fn render(report: &Report, plots: &[((String, usize), Vec<String>)]) -> String {
    let mut out = String::new();
    let t = &report.tally;
    let _ = writeln!(out, "# furnace report: {}\n", md_text(&report.suite));
    if let Some(d) = &report.description {
        let _ = writeln!(out, "{}\n", md_text(d));
    }
    let _ = writeln!(
        out,
        "furnace {} · suite {} · seed {} · {} shard(s) · {:.1} s\n",
        report.furnace_version,
        md_text(&report.suite_file),
        report.seed,
        report.shards,
        report.seconds
    );
    if let Some(r) = &report.renderer {
        let _ = writeln!(out, "Estimates made by {}.\n", md_text(r));
    }
    let _ = writeln!(
        out,
        "**{} passed, {} failed, {} inconclusive, {} not applicable{}.**\n",
        t.pass,
        t.fail,
        t.inconclusive,
        t.not_applicable,
        if t.not_run > 0 {
            format!(", {} not run", t.not_run)
        } else {
            String::new()
        }
    );
    if !report.sweeps.is_empty() {
        let _ = writeln!(
            out,
            "The suite's {} sweeps are read against their swept values, with each estimator's breaking point, in [stress.md](stress.md).\n",
            report.sweeps.len()
        );
    }
    let f = &report.family;
    let _ = writeln!(
        out,
        "A correct build fails some job of this run with probability {:.2e}: {} over {} tested jobs.\n",
        f.family_wise,
        if f.correction == "none" {
            "each job at its case's α (1 − Π(1 − αᵢ); `--family-alpha` or the suite's `family` holds it at one α)".to_string()
        } else {
            format!("{} correction of every job's p-value", f.correction)
        },
        f.jobs
    );
    if report.partial {
        let _ = writeln!(
            out,
            "> **Partial report**: the run was interrupted. The rows below are the jobs that finished (an interrupted job is judged on its finished rounds); these did not run: {}.\n",
            md_text(&report.not_run.join("; "))
        );
    }
    let _ = writeln!(
        out,
        "Estimates are `mean ± half-width` of the `1 − α` confidence interval; p-values are two-sided, Holm-adjusted over a sensor's measurements. σ² is the variance of one sample, t the CPU time per sample (the sampling threads', `CLOCK_THREAD_CPUTIME_ID`, so that a shared machine's other work does not count), efficiency `1/(σ² t)` (higher is better). The resolution is the smallest relative bias the test rejects with the power asked for (`none`: every expected value is 0, so a multiplicative bias cannot show). The slope is that of ln RMSE against ln N across replicas, with its {:.0}% interval (a guide: the points are nested prefixes of the same replicas); Monte Carlo gives −0.5.\n",
        100.0 * SLOPE_LEVEL
    );
    for ((case, sensor), files) in plots {
        let rows: Vec<&CaseOutcome> = report
            .cases
            .iter()
            .filter(|c| &c.case == case && c.sensor_index == *sensor)
            .collect();
        let Some(first) = rows.first() else { continue };
        let _ = writeln!(out, "## {} · {}[{sensor}]\n", md_text(case), first.sensor);
        let _ = writeln!(
            out,
            "Scene `{}`; {}; α = {:e}; expected from {}.\n",
            first.scene,
            md_text(&first.sensor_description),
            first.alpha,
            md_text(&first.expected_source)
        );
        if first.sampler == crate::runner::Sampler::Sobol {
            let _ = writeln!(
                out,
                "Sampler: Owen-scrambled Sobol (randomized quasi-Monte Carlo), {} replicas: the interval, p-value and resolution are Student's t over the replicas' means on {} degrees of freedom; σ² and 1/(σ²t) are per-sample figures, which do not give the error here (the slope does).\n",
                first.replicas,
                first.replicas.saturating_sub(1)
            );
        }
        let _ = writeln!(out, "| estimator | verdict | estimate | expected | p-value | resolution | samples | σ² | t | 1/(σ²t) | slope |");
        let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|");
        for c in &rows {
            let _ = writeln!(out, "{}", row(c));
        }
        let _ = writeln!(out);
        for c in rows.iter() {
            if let Some(b) = &c.bias_plan {
                let _ = writeln!(
                    out,
                    "- `{}`: bias budget: {} samples planned to reject a relative bias of {} with power {} (a pilot of {} samples measured a relative σ of {}); {}power reached {:.3}.",
                    c.estimator,
                    b.samples,
                    fmt_number(Some(b.relative_bias), 3),
                    b.target_power,
                    b.pilot_samples,
                    fmt_number(Some(b.relative_std_dev), 3),
                    if b.capped() {
                        format!("capped: it needed {}, so the ", b.needed)
                    } else {
                        String::new()
                    },
                    b.power
                );
            }
        }
        for c in rows
            .iter()
            .filter(|c| c.reason.is_some() || !c.diagnostics.is_empty())
        {
            let what = match c.verdict {
                Verdict::Fail => "fails",
                Verdict::Inconclusive => "is inconclusive",
                Verdict::NotApplicable => "does not apply",
                Verdict::Pass => "passes",
            };
            if let Some(r) = &c.reason {
                let _ = writeln!(out, "- `{}` {what}: {}", c.estimator, md_text(r));
            }
            for d in &c.diagnostics {
                let _ = writeln!(out, "- `{}`: note: {}", c.estimator, md_text(d));
            }
        }
        if !files.is_empty() {
            let _ = writeln!(out);
            for f in files {
                let _ = writeln!(out, "![{f}]({f})");
            }
        }
        let _ = writeln!(out);
    }
    out
}
