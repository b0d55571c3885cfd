//! SVG heatmaps of chi-square histograms (plotters, SVG backend): observed counts,
//! expected counts (one colour scale for both) and standardised residuals `(O − E)/√E`
//! on a diverging scale, side by side, one row per case.

use super::{ComponentError, Histogram};
use plotters::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};

/// One row of a picture: a case's label and its histogram.
pub(crate) struct Row<'a> {
    pub label: String,
    pub histogram: &'a Histogram,
}

const PANEL: (u32, u32) = (360, 300);
const LABEL_HEIGHT: u32 = 28;
const TITLE_HEIGHT: u32 = 40;
/// Height of the colour bar under each panel.
const BAR_HEIGHT: u32 = 22;

/// Linear interpolation through colour stops (`t ∈ [0, 1]`).
fn ramp(stops: &[(f64, [u8; 3])], t: f64) -> RGBColor {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    for w in stops.windows(2) {
        let ((t0, c0), (t1, c1)) = (w[0], w[1]);
        if t <= t1 {
            let s = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
            let mix = |a: u8, b: u8| (a as f64 + s * (b as f64 - a as f64)).round() as u8;
            return RGBColor(mix(c0[0], c1[0]), mix(c0[1], c1[1]), mix(c0[2], c1[2]));
        }
    }
    let c = stops[stops.len() - 1].1;
    RGBColor(c[0], c[1], c[2])
}

/// Sequential, dark to bright (close to matplotlib's viridis).
fn counts_colour(t: f64) -> RGBColor {
    ramp(
        &[
            (0.0, [68, 1, 84]),
            (0.25, [59, 82, 139]),
            (0.5, [33, 145, 140]),
            (0.75, [94, 201, 98]),
            (1.0, [253, 231, 37]),
        ],
        t,
    )
}

/// Diverging, blue (too few samples) – white – red (too many), `t ∈ [−1, 1]`.
fn residual_colour(t: f64) -> RGBColor {
    ramp(
        &[
            (0.0, [33, 102, 172]),
            (0.5, [247, 247, 247]),
            (1.0, [178, 24, 43]),
        ],
        0.5 * (t + 1.0),
    )
}

/// Samples where the pdf is zero.
const IMPOSSIBLE: RGBColor = RGBColor(255, 0, 255);

/// Draws the rows into an SVG string.
pub(crate) fn svg(title: &str, rows: &[Row]) -> Result<String, String> {
    let width = 3 * PANEL.0;
    let height = TITLE_HEIGHT + rows.len().max(1) as u32 * (PANEL.1 + LABEL_HEIGHT);
    debug_assert!(BAR_HEIGHT < PANEL.1);
    let mut out = String::new();
    draw(&mut out, (width, height), title, rows).map_err(|e| e.to_string())?;
    Ok(out)
}

fn draw(
    out: &mut String,
    size: (u32, u32),
    title: &str,
    rows: &[Row],
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::with_string(out, size).into_drawing_area();
    root.fill(&WHITE)?;
    let (head, body) = root.split_vertically(TITLE_HEIGHT);
    head.draw(&Text::new(
        title.to_owned(),
        (12, 8),
        ("sans-serif", 17).into_font(),
    ))?;
    head.draw(&Text::new(
        "residual (O − E)/√E: blue, fewer samples than the pdf predicts; red, more; magenta, samples where the pdf is 0",
        (12, 26),
        ("sans-serif", 11).into_font(),
    ))?;
    let areas = body.split_evenly((rows.len().max(1), 1));
    for (area, row) in areas.iter().zip(rows) {
        let (label, panels) = area.split_vertically(LABEL_HEIGHT);
        label.draw(&Text::new(
            row.label.clone(),
            (12, 8),
            ("sans-serif", 14).into_font(),
        ))?;
        let h = row.histogram;
        let top = h
            .observed
            .iter()
            .chain(&h.expected)
            .copied()
            .fold(0.0f64, f64::max)
            .max(1.0);
        let n = h.observed.len();
        let finite_max = (0..n)
            .map(|i| h.residual(i).abs())
            .filter(|r| r.is_finite())
            .fold(0.0f64, f64::max);
        let scale = finite_max.clamp(3.0, 10.0);
        let panel_areas = panels.split_evenly((1, 3));
        let declined = |k: usize| {
            if h.declined[0] > 0.0 {
                format!("; declined {:.0}", h.declined[k])
            } else {
                String::new()
            }
        };
        let captions = [
            format!("observed (0 … {top:.0}){}", declined(0)),
            format!("expected N∫pdf (0 … {top:.0}){}", declined(1)),
            format!("(O − E)/√E (±{scale:.1}; worst {:+.1})", h.worst().2),
        ];
        for (k, (panel, caption)) in panel_areas.iter().zip(captions).enumerate() {
            let colour = |i: usize| match k {
                0 => counts_colour(h.observed[i] / top),
                1 => counts_colour(h.expected[i] / top),
                _ => {
                    let r = h.residual(i);
                    if r.is_infinite() {
                        IMPOSSIBLE
                    } else {
                        residual_colour(r / scale)
                    }
                }
            };
            let (chart_area, bar_area) = panel.split_vertically(PANEL.1 - BAR_HEIGHT);
            heatmap(&chart_area, &caption, h, colour)?;
            let (low, high, scale_colour): (String, String, fn(f64) -> RGBColor) = match k {
                0 | 1 => ("0".into(), format!("{top:.0}"), counts_colour),
                _ => (format!("−{scale:.1}"), format!("+{scale:.1}"), |t| {
                    residual_colour(2.0 * t - 1.0)
                }),
            };
            colour_bar(&bar_area, &low, &high, scale_colour)?;
        }
    }
    root.present()?;
    Ok(())
}

fn heatmap(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    caption: &str,
    h: &Histogram,
    colour: impl Fn(usize) -> RGBColor,
) -> Result<(), Box<dyn std::error::Error>> {
    let (x, y) = (h.rect.x, h.rect.y);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 13))
        .margin(6)
        .x_label_area_size(34)
        .y_label_area_size(44)
        .build_cartesian_2d(x[0]..x[1], y[0]..y[1])?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(h.axis_names[0])
        .y_desc(h.axis_names[1])
        .x_labels(5)
        .y_labels(5)
        .label_style(("sans-serif", 11))
        .axis_desc_style(("sans-serif", 14))
        .draw()?;
    let [rx, ry] = h.resolution;
    let (wx, wy) = ((x[1] - x[0]) / rx as f64, (y[1] - y[0]) / ry as f64);
    chart.draw_series((0..rx * ry).map(|i| {
        let (ix, iy) = ((i % rx) as f64, (i / rx) as f64);
        Rectangle::new(
            [
                (x[0] + ix * wx, y[0] + iy * wy),
                (x[0] + (ix + 1.0) * wx, y[0] + (iy + 1.0) * wy),
            ],
            colour(i).filled(),
        )
    }))?;
    Ok(())
}

/// A horizontal colour bar from `low` to `high` (`colour` of `t ∈ [0, 1]`).
fn colour_bar(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    low: &str,
    high: &str,
    colour: fn(f64) -> RGBColor,
) -> Result<(), Box<dyn std::error::Error>> {
    let (w, _) = area.dim_in_pixel();
    let (x0, x1) = (50i32, w as i32 - 50);
    let steps = 48;
    for i in 0..steps {
        let a = x0 + (x1 - x0) * i / steps;
        let b = x0 + (x1 - x0) * (i + 1) / steps;
        let t = (i as f64 + 0.5) / steps as f64;
        area.draw(&Rectangle::new([(a, 3), (b, 13)], colour(t).filled()))?;
    }
    let font = ("sans-serif", 11).into_font();
    area.draw(&Text::new(low.to_owned(), (x0 - 40, 3), font.clone()))?;
    area.draw(&Text::new(high.to_owned(), (x1 + 4, 3), font))?;
    Ok(())
}

/// A file name from a component's name: lower-case ASCII words joined by `-`.
pub(crate) fn slug(name: &str) -> String {
    let mut s = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            s.push(c.to_ascii_lowercase());
        } else if !s.ends_with('-') {
            s.push('-');
        }
    }
    let s: String = s.trim_matches('-').chars().take(64).collect();
    if s.is_empty() {
        "component".into()
    } else {
        s
    }
}

/// Draws the rows under `title` and writes them to `dir/<slug of name>.svg` atomically (a
/// temporary file in the same folder, then renamed).
pub(crate) fn write(
    dir: &Path,
    name: &str,
    title: &str,
    rows: &[Row],
) -> Result<PathBuf, ComponentError> {
    let path = dir.join(format!("{}.svg", slug(name)));
    let fail = |message: String| ComponentError::Picture {
        path: path.clone(),
        message,
    };
    let text = svg(title, rows).map_err(fail)?;
    std::fs::create_dir_all(dir).map_err(|e| fail(e.to_string()))?;
    let tmp = dir.join(format!(".{}.{}.tmp", slug(name), std::process::id()));
    let mut file = std::fs::File::create(&tmp).map_err(|e| fail(e.to_string()))?;
    file.write_all(text.as_bytes())
        .and_then(|_| file.sync_all())
        .map_err(|e| fail(e.to_string()))?;
    drop(file);
    std::fs::rename(&tmp, &path).map_err(|e| fail(e.to_string()))?;
    Ok(path)
}
