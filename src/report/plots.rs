//! SVG plots of a case's convergence (plotters, SVG backend): relative RMSE against the
//! sample count on log–log axes with each estimator's best-fitting `N^(−1/2)` line, and
//! relative RMSE against CPU time, all estimators of the case on one plot.

use crate::gate::CaseOutcome;
use plotters::prelude::*;

const SIZE: (u32, u32) = (1060, 580);
/// Width of the legend column on the right.
const LEGEND_WIDTH: u32 = 290;

/// A drawing area with the plots' common frame.
pub(super) type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// The frame every plot of a report shares: a white `size` canvas, `title` across its
/// top, and the rest split into the plot and a legend column of `legend_width` on the
/// right (so that the legend never hides a line).
pub(super) fn framed<'a>(
    svg: &'a mut String,
    size: (u32, u32),
    legend_width: u32,
    title: &str,
) -> Result<(Area<'a>, Area<'a>), Box<dyn std::error::Error>> {
    let root = SVGBackend::with_string(svg, size).into_drawing_area();
    root.fill(&WHITE)?;
    let (title_area, body) = root.split_vertically(34);
    title_area.draw(&Text::new(
        title.to_owned(),
        (14, 10),
        ("sans-serif", 18).into_font(),
    ))?;
    Ok(body.split_horizontally(size.0 - legend_width))
}

/// Distinct colours that read on white (Tableau 10).
pub(super) const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Which axis the error is plotted against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Against {
    Samples,
    Seconds,
}

/// A line to draw: `(x, error)` points.
struct Series {
    label: String,
    points: Vec<(f64, f64)>,
}

fn series(outcomes: &[&CaseOutcome], against: Against) -> Vec<Series> {
    outcomes
        .iter()
        .filter_map(|o| {
            let points: Vec<(f64, f64)> = o
                .curve
                .iter()
                .filter(|p| p.resolved())
                .filter_map(|p| {
                    let x = match against {
                        Against::Samples => p.samples as f64,
                        Against::Seconds => p.seconds,
                    };
                    let y = p.relative_rmse.unwrap_or(p.rmse);
                    (x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite()).then_some((x, y))
                })
                .collect();
            let mut label = if o.planted {
                format!("{} (planted bug)", o.estimator)
            } else {
                o.estimator.clone()
            };
            if points.is_empty() {
                // Exact estimators (error at rounding level) are named, not drawn.
                o.curve.first()?;
                label.push_str(": exact (error at rounding)");
            }
            Some(Series { label, points })
        })
        .collect()
}

/// The line of slope −1/2 through the points' centre of mass in log–log coordinates
/// (the least-squares fit with the slope held at −1/2).
fn reference(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0.ln()).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1.ln()).sum::<f64>() / n;
    let at = |x: f64| (x, (my - 0.5 * (x.ln() - mx)).exp());
    vec![at(points[0].0), at(points[points.len() - 1].0)]
}

fn bounds(all: impl Iterator<Item = (f64, f64)>) -> Option<((f64, f64), (f64, f64))> {
    let mut b: Option<((f64, f64), (f64, f64))> = None;
    for (x, y) in all {
        let ((x0, x1), (y0, y1)) = b.get_or_insert(((x, x), (y, y)));
        *x0 = x0.min(x);
        *x1 = x1.max(x);
        *y0 = y0.min(y);
        *y1 = y1.max(y);
    }
    // Pad by a factor on each side; a single x gets a decade around it.
    b.map(|((x0, x1), (y0, y1))| {
        let (x0, x1) = if x1 > x0 {
            (x0 / 1.3, x1 * 1.3)
        } else {
            (x0 / 3.0, x1 * 3.0)
        };
        let (y0, y1) = if y1 > y0 {
            (y0 / 1.5, y1 * 1.5)
        } else {
            (y0 / 3.0, y1 * 3.0)
        };
        ((x0, x1), (y0, y1))
    })
}

/// The SVG text of the plot of `outcomes` (one case and sensor), or `None` when no
/// estimator has a positive error to plot (all exact, or none applied).
pub fn error_plot(title: &str, outcomes: &[&CaseOutcome], against: Against) -> Option<String> {
    let lines = series(outcomes, against);
    let refs: Vec<Vec<(f64, f64)>> = match against {
        Against::Samples => lines
            .iter()
            .map(|s| {
                if s.points.is_empty() {
                    Vec::new()
                } else {
                    reference(&s.points)
                }
            })
            .collect(),
        Against::Seconds => Vec::new(),
    };
    let ((x0, x1), (y0, y1)) = bounds(
        lines
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .chain(refs.iter().flatten().copied()),
    )?;
    let mut svg = String::new();
    draw(&mut svg, title, &lines, &refs, against, (x0..x1, y0..y1)).ok()?;
    Some(svg)
}

/// A log-axis tick label at 1, 2 and 5 times a power of ten (others stay blank, so that
/// labels do not run into each other near a decade).
fn tick(v: &f64) -> String {
    let e = v.log10().floor();
    let m = v / 10f64.powf(e);
    if [1.0, 2.0, 5.0].iter().any(|t| (m - t).abs() < 0.05) {
        format!("{v:.0e}")
    } else {
        String::new()
    }
}

type Ranges = (std::ops::Range<f64>, std::ops::Range<f64>);

fn draw(
    svg: &mut String,
    title: &str,
    lines: &[Series],
    refs: &[Vec<(f64, f64)>],
    against: Against,
    (xr, yr): Ranges,
) -> Result<(), Box<dyn std::error::Error>> {
    let (plot, legend) = framed(svg, SIZE, LEGEND_WIDTH, title)?;
    let mut chart = ChartBuilder::on(&plot)
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(78)
        .build_cartesian_2d(xr.log_scale(), yr.log_scale())?;
    chart
        .configure_mesh()
        .x_desc(match against {
            Against::Samples => "samples per replica N",
            Against::Seconds => "CPU time per replica (s)",
        })
        .y_desc("relative RMSE over replicas")
        .x_labels(12)
        .y_labels(12)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    let font = ("sans-serif", 13).into_font();
    let entry = |i: usize| 24 + 22 * i as i32;
    for (i, s) in lines.iter().enumerate() {
        let color = COLOURS[i % COLOURS.len()].to_rgba();
        let y = entry(i);
        if s.points.is_empty() {
            legend.draw(&Circle::new((16, y), 3, BLACK.mix(0.4).filled()))?;
            legend.draw(&Text::new(s.label.clone(), (34, y - 7), font.clone()))?;
            continue;
        }
        chart.draw_series(LineSeries::new(s.points.clone(), color.stroke_width(2)))?;
        chart.draw_series(s.points.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
        if let Some(r) = refs.get(i) {
            chart.draw_series(DashedLineSeries::new(
                r.clone(),
                6,
                4,
                color.mix(0.6).stroke_width(1),
            ))?;
        }
        let y = entry(i);
        legend.draw(&PathElement::new(
            vec![(4, y), (28, y)],
            color.stroke_width(2),
        ))?;
        legend.draw(&Text::new(s.label.clone(), (34, y - 7), font.clone()))?;
    }
    if against == Against::Samples && refs.iter().any(|r| !r.is_empty()) {
        let y = entry(lines.len()) + 8;
        for x in [4, 14, 24] {
            legend.draw(&PathElement::new(
                vec![(x, y), (x + 6, y)],
                BLACK.mix(0.5).stroke_width(1),
            ))?;
        }
        legend.draw(&Text::new(
            "dashed: slope −1/2 (N^−1/2)",
            (34, y - 7),
            font.clone(),
        ))?;
        legend.draw(&Text::new("through each line", (34, y + 9), font))?;
    }
    plot.present()?; // the whole canvas: the areas share one backend
    Ok(())
}
