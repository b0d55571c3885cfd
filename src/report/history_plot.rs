//! The SVG of efficiency across a history's runs (plotters): one line per job through
//! its runs' `1/(σ² t)`, each relative to the job's first run (so that jobs whose
//! efficiencies differ by decades share one linear axis, and a 10 % loss reads as 0.9),
//! a band for each point's interval.

use super::history::{JobStats, Run};
use super::plots::{framed, COLOURS};
use plotters::prelude::*;

const SIZE: (u32, u32) = (1060, 580);
const LEGEND_WIDTH: u32 = 470;

/// The plot of the jobs named `keys` over `runs` (in order), or `None` when no job has an
/// efficiency in any run. `pairs` (`base estimator`, `new estimator`): where a run has
/// no job of the base estimator, its job of the new one stands in (`furnace compare
/// --pair`).
pub fn efficiency_plot(
    title: &str,
    runs: &[Run],
    keys: &[String],
    pairs: &[(String, String)],
) -> Option<String> {
    // Per job: (run index, efficiency, low, high).
    let lines: Vec<Line> = keys
        .iter()
        .map(|k| {
            let points = runs
                .iter()
                .enumerate()
                .filter_map(|(i, r)| {
                    let j = r.jobs.iter().find(|j| j.key() == *k).or_else(|| {
                        r.jobs.iter().find(|j| {
                            pairs.iter().any(|(b, n)| {
                                *n == j.estimator
                                    && JobStats {
                                        estimator: b.clone(),
                                        ..(*j).clone()
                                    }
                                    .key()
                                        == *k
                            })
                        })
                    })?;
                    let e = j.efficiency.filter(|e| e.is_finite() && *e > 0.0)?;
                    let [lo, hi] = j.efficiency_interval.unwrap_or([e, e]);
                    Some((i as f64, e, lo.max(e * 1e-3), hi.min(e * 1e3)))
                })
                .collect::<Vec<_>>();
            // Relative to the job's first run; the legend gives that run's value.
            let first = points.first().map_or(1.0, |p| p.1);
            let points = points
                .iter()
                .map(|&(x, e, lo, hi)| (x, e / first, lo / first, hi / first))
                .collect::<Vec<_>>();
            let k = format!("{k} (1 = {})", super::fmt_number(Some(first), 3));
            (k, points)
        })
        .filter(|(_, p): &Line| !p.is_empty())
        .collect();
    let ys = lines
        .iter()
        .flat_map(|(_, p)| p.iter().flat_map(|q| [q.2, q.3]));
    let (y0, y1) = ys.fold((f64::INFINITY, 0.0f64), |(a, b), y| (a.min(y), b.max(y)));
    if !(y0 > 0.0 && y1.is_finite()) {
        return None;
    }
    let (y0, y1) = (y0.min(1.0), y1.max(1.0));
    let pad = 0.08 * (y1 - y0).max(0.05);
    let labels: Vec<String> = runs.iter().map(Run::label).collect();
    let mut svg = String::new();
    draw(
        &mut svg,
        title,
        &lines,
        &labels,
        ((y0 - pad).max(0.0), y1 + pad),
    )
    .ok()?;
    Some(svg)
}

/// A job's name and its points `(run, efficiency, low, high)`.
type Line = (String, Vec<(f64, f64, f64, f64)>);

fn draw(
    svg: &mut String,
    title: &str,
    lines: &[Line],
    labels: &[String],
    (y0, y1): (f64, f64),
) -> Result<(), Box<dyn std::error::Error>> {
    let (plot, legend) = framed(svg, SIZE, LEGEND_WIDTH, title)?;
    let n = labels.len().max(1) as f64;
    let mut chart = ChartBuilder::on(&plot)
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(78)
        .build_cartesian_2d(-0.3..(n - 0.7), y0..y1)?;
    let at = |v: &f64| {
        let i = v.round();
        if (v - i).abs() < 1e-6 && i >= 0.0 {
            labels.get(i as usize).cloned().unwrap_or_default()
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .x_desc("commit (in the order benchmarked)")
        .y_desc("efficiency 1/(σ² t) relative to the job's first commit")
        .x_labels(labels.len().max(2) * 2 + 1)
        .y_labels(12)
        .x_label_formatter(&at)
        .y_label_formatter(&|v: &f64| format!("{v:.2}"))
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    chart.draw_series(DashedLineSeries::new(
        [(-0.3, 1.0), (n - 0.7, 1.0)],
        6,
        4,
        BLACK.mix(0.5).stroke_width(1),
    ))?;
    let font = ("sans-serif", 11).into_font();
    for (i, (label, points)) in lines.iter().enumerate() {
        let color = COLOURS[i % COLOURS.len()].to_rgba();
        let mut band: Vec<(f64, f64)> = points.iter().map(|p| (p.0, p.3)).collect();
        band.extend(points.iter().rev().map(|p| (p.0, p.2)));
        if points.len() > 1 {
            chart.draw_series(std::iter::once(Polygon::new(
                band,
                color.mix(0.15).filled(),
            )))?;
        }
        chart.draw_series(points.iter().map(|p| {
            PathElement::new(vec![(p.0, p.2), (p.0, p.3)], color.mix(0.6).stroke_width(1))
        }))?;
        chart.draw_series(LineSeries::new(
            points.iter().map(|p| (p.0, p.1)),
            color.stroke_width(2),
        ))?;
        chart.draw_series(
            points
                .iter()
                .map(|p| Circle::new((p.0, p.1), 3, color.filled())),
        )?;
        let y = 24 + 22 * i as i32;
        legend.draw(&PathElement::new(
            vec![(4, y), (28, y)],
            color.stroke_width(2),
        ))?;
        let short: String = label.chars().take(76).collect();
        legend.draw(&Text::new(short, (34, y - 7), font.clone()))?;
    }
    let y = 24 + 22 * lines.len() as i32 + 8;
    legend.draw(&Text::new(
        "band: the 95 % interval of each point",
        (4, y - 7),
        font,
    ))?;
    plot.present()?; // the whole canvas: the areas share one backend
    Ok(())
}
