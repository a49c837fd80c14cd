//! Log-log scatter plots (SVG) of time against error, one colour per series
//! and a label by every point, for the benchmarks' Pareto plots.

use std::path::Path;

use plotters::prelude::*;

pub struct Point {
    pub x: f64,
    pub y: f64,
    pub label: String,
}

pub struct Series {
    pub name: String,
    pub points: Vec<Point>,
    /// Drawn as a black ring, larger than the dots, so it stays visible on
    /// top of a series it coincides with.
    pub ring: bool,
}

pub struct Axes<'a> {
    pub title: &'a str,
    pub x: &'a str,
    pub y: &'a str,
}

/// Writes the plot; points with a coordinate that is not a positive
/// number cannot sit on a log axis and are left out.
pub fn scatter(
    path: &Path,
    axes: &Axes,
    series: &[Series],
) -> Result<(), Box<dyn std::error::Error>> {
    let shown = |p: &&Point| p.x.is_finite() && p.x > 0.0 && p.y.is_finite() && p.y > 0.0;
    let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in series.iter().flat_map(|s| s.points.iter()).filter(shown) {
        xmin = xmin.min(p.x);
        xmax = xmax.max(p.x);
        ymin = ymin.min(p.y);
        ymax = ymax.max(p.y);
    }
    if xmin > xmax {
        (xmin, xmax, ymin, ymax) = (1.0, 10.0, 1e-16, 1.0);
    }
    let root = SVGBackend::new(path, (960, 640)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(axes.title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(
            ((xmin * 0.7)..(xmax * 1.4)).log_scale(),
            ((ymin * 0.3).max(1e-18)..(ymax * 3.0)).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc(axes.x)
        .y_desc(axes.y)
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()?;
    for (i, s) in series.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        let ring = s.ring;
        let style = if ring {
            BLACK.stroke_width(2)
        } else {
            color.filled()
        };
        chart
            .draw_series(s.points.iter().filter(shown).map(|p| {
                EmptyElement::at((p.x, p.y))
                    + Circle::new((0, 0), if ring { 7 } else { 4 }, style)
                    + Text::new(p.label.clone(), (6, -6), ("sans-serif", 11).into_font())
            }))?
            .label(s.name.as_str())
            .legend(move |(x, y)| Circle::new((x, y), 4, style));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
