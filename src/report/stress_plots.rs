//! The stress report's plots (plotters, SVG): per sweep and sensor, each estimator's
//! relative bias with its interval against the swept value, on a symmetric-log axis
//! (linear within ±10⁻⁴, logarithmic beyond, so that a 10⁻³ bias and a 10 % one both
//! show), and its tail diagnostic `k̂ ± s.e.` with the line `k̂ = 1/2` above which the
//! variance is infinite. Failing and inconclusive points are drawn hollow.

use super::plots::{framed, COLOURS};
use super::stress::{StressPoint, SweepSeries, SweepStudy};
use crate::gate::Verdict;
use plotters::prelude::*;

const SIZE: (u32, u32) = (1060, 580);
const LEGEND_WIDTH: u32 = 290;
/// The symmetric-log axis is linear within ±`LINEAR` and logarithmic beyond.
const LINEAR: f64 = 1e-4;

/// A point to draw: `(value, y, y_low, y_high, passed)`.
type Point = (f64, f64, f64, f64, bool);

/// Which diagnostic a plot shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StressAxis {
    Bias,
    Tail,
}

/// `sign(b) log₁₀(1 + |b|/LINEAR)`: the symmetric-log coordinate of a relative bias.
fn symlog(b: f64) -> f64 {
    b.signum() * (1.0 + b.abs() / LINEAR).log10()
}

fn unsymlog(y: f64) -> f64 {
    y.signum() * (10f64.powf(y.abs()) - 1.0) * LINEAR
}

/// `(value, y, y_low, y_high)` of a point, in plot coordinates.
fn coordinates(p: &StressPoint, axis: StressAxis) -> Option<(f64, f64, f64, f64)> {
    match axis {
        StressAxis::Bias => {
            let (b, lo, hi) = (p.relative_bias?, p.bias_low?, p.bias_high?);
            Some((p.value, symlog(b), symlog(lo), symlog(hi)))
        }
        StressAxis::Tail => {
            let t = p.tail?;
            Some((p.value, t.k, t.k - t.std_error, t.k + t.std_error))
        }
    }
}

/// The SVG of one sweep's `axis` plot for the series of sensor `sensor`, or `None` when
/// no point has the diagnostic.
pub fn stress_plot(study: &SweepStudy, sensor: usize, axis: StressAxis) -> Option<String> {
    let series: Vec<&SweepSeries> = study
        .series
        .iter()
        .filter(|s| s.sensor_index == sensor)
        .collect();
    let points: Vec<Vec<Point>> = series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .filter_map(|p| {
                    coordinates(p, axis)
                        .map(|(x, y, lo, hi)| (x, y, lo, hi, p.verdict == Verdict::Pass))
                })
                .filter(|c| c.0.is_finite() && (!study.logarithmic || c.0 > 0.0))
                .collect()
        })
        .collect();
    let all = points.iter().flatten();
    let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(x, _, lo, hi, _) in all {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(lo);
        y1 = y1.max(hi);
    }
    if !x0.is_finite() {
        return None;
    }
    let (y0, y1) = match axis {
        StressAxis::Bias => (y0.min(-1.0) - 0.3, y1.max(1.0) + 0.3),
        StressAxis::Tail => (y0.clamp(-1.0, -0.2) - 0.1, y1.clamp(0.7, 2.0) + 0.1),
    };
    let sensor_name = series.first().map_or("", |s| s.sensor.as_str());
    let title = format!(
        "{} · {sensor_name}[{sensor}] · {} against {}",
        study.name,
        match axis {
            StressAxis::Bias => "relative bias",
            StressAxis::Tail => "tail index k̂",
        },
        study.parameter
    );
    let mut svg = String::new();
    let labels: Vec<String> = series
        .iter()
        .map(|s| {
            if s.planted {
                format!("{} (planted)", s.estimator)
            } else {
                s.estimator.clone()
            }
        })
        .collect();
    // A logarithmic axis is drawn as log₁₀ of the value on a linear one (plotters' own
    // log axis takes minutes to place its ticks over 600 decades).
    let (points, x0, x1) = if study.logarithmic {
        let points: Vec<Vec<Point>> = points
            .into_iter()
            .map(|s| {
                s.into_iter()
                    .map(|p| (p.0.log10(), p.1, p.2, p.3, p.4))
                    .collect()
            })
            .collect();
        (points, x0.log10(), x1.log10())
    } else {
        (points, x0, x1)
    };
    let pad = if x1 > x0 {
        0.05 * (x1 - x0)
    } else {
        0.5 * x0.abs().max(1.0)
    };
    draw(
        &mut svg,
        &title,
        &labels,
        &points,
        axis,
        &study.parameter,
        study.logarithmic,
        ((x0 - pad)..(x1 + pad), y0..y1),
    )
    .ok()?;
    Some(svg)
}

type Ranges = (std::ops::Range<f64>, std::ops::Range<f64>);

#[allow(clippy::too_many_arguments)]
fn draw(
    svg: &mut String,
    title: &str,
    labels: &[String],
    points: &[Vec<Point>],
    axis: StressAxis,
    parameter: &str,
    logarithmic: bool,
    (x, y): Ranges,
) -> Result<(), Box<dyn std::error::Error>> {
    let (plot, legend) = framed(svg, SIZE, LEGEND_WIDTH, title)?;
    let (ylo, yhi) = (y.start, y.end);
    let mut chart = ChartBuilder::on(&plot)
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(78)
        .build_cartesian_2d(x, y)?;
    let y_format = |v: &f64| match axis {
        StressAxis::Bias => {
            let b = unsymlog(*v);
            if b.abs() < 1e-12 {
                "0".to_string()
            } else {
                format!("{b:+.0e}")
            }
        }
        StressAxis::Tail => format!("{v:.1}"),
    };
    chart
        .configure_mesh()
        .x_desc(parameter)
        .y_desc(match axis {
            StressAxis::Bias => "relative bias (symmetric log)",
            StressAxis::Tail => "generalized Pareto shape k̂",
        })
        .x_labels(10)
        .y_labels(12)
        .x_label_formatter(&|v| {
            if logarithmic {
                format!("1e{}", v.round())
            } else {
                format!("{v}")
            }
        })
        .y_label_formatter(&y_format)
        .light_line_style(WHITE.mix(0.0))
        .draw()?;
    // The reference: no bias, or the infinite-variance threshold.
    let reference = match axis {
        StressAxis::Bias => 0.0,
        StressAxis::Tail => 0.5,
    };
    let (xa, xb) = points
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    chart.draw_series(DashedLineSeries::new(
        vec![(xa, reference), (xb, reference)],
        6,
        4,
        BLACK.mix(0.5).stroke_width(1),
    ))?;
    let font = ("sans-serif", 13).into_font();
    let entry = |i: usize| 24 + 22 * i as i32;
    for (i, (label, pts)) in labels.iter().zip(points).enumerate() {
        let color = COLOURS[i % COLOURS.len()].to_rgba();
        if pts.is_empty() {
            continue;
        }
        let clamp = |v: f64| v.clamp(ylo, yhi);
        chart.draw_series(LineSeries::new(
            pts.iter().map(|p| (p.0, clamp(p.1))),
            color.stroke_width(1),
        ))?;
        chart.draw_series(pts.iter().map(|p| {
            PathElement::new(
                vec![(p.0, clamp(p.2)), (p.0, clamp(p.3))],
                color.stroke_width(2),
            )
        }))?;
        chart.draw_series(pts.iter().map(|p| {
            let style = if p.4 {
                color.filled()
            } else {
                color.stroke_width(2)
            };
            Circle::new((p.0, clamp(p.1)), 4, style)
        }))?;
        let y = entry(i);
        legend.draw(&PathElement::new(
            vec![(4, y), (28, y)],
            color.stroke_width(2),
        ))?;
        legend.draw(&Text::new(label.clone(), (34, y - 7), font.clone()))?;
    }
    let y = entry(labels.len()) + 8;
    legend.draw(&Text::new(
        "filled: pass; hollow: not a pass",
        (4, y - 7),
        font.clone(),
    ))?;
    legend.draw(&Text::new(
        match axis {
            StressAxis::Bias => "bars: the 1 − α interval",
            StressAxis::Tail => "bars: ± one s.e.; dashed: k̂ = 1/2",
        },
        (4, y + 11),
        font,
    ))?;
    plot.present()?; // the whole canvas: the areas share one backend
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symlog_round_trips_and_is_odd() {
        for b in [-0.3, -1e-3, -1e-6, 0.0, 2e-5, 1e-4, 0.05, 10.0] {
            assert!(
                (unsymlog(symlog(b)) - b).abs() <= 1e-12 * b.abs().max(1e-4),
                "{b}"
            );
            assert_eq!(symlog(-b), -symlog(b));
        }
        assert!(symlog(1e-3) < symlog(1e-2));
    }
}
