//! SVG charts with plotters (SVG backend only: text is emitted as SVG text elements, so no
//! font library is needed on the machine).

use plotters::prelude::*;

/// A chart that plotters could not draw: the SVG backend's error, kept as the value it is.
#[derive(Debug, thiserror::Error)]
#[error("cannot draw the chart: {0}")]
pub struct DrawError(#[from] DrawingAreaErrorKind<std::io::Error>);

/// How a series is drawn.
#[derive(Clone, Copy)]
pub enum Mark {
    /// A line through the points.
    Line,
    /// A dashed line through the points (an unstable branch).
    Dashed,
    /// Filled squares.
    Square,
    /// Filled triangles.
    Triangle,
    /// Small circles.
    Dot,
}

/// One series of a chart.
pub struct Series {
    /// Legend label.
    pub name: String,
    /// (x, y) in the chart's units.
    pub points: Vec<(f64, f64)>,
    /// How to draw it.
    pub mark: Mark,
}

impl Series {
    /// A line series.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            mark: Mark::Line,
        }
    }
    /// A marker series.
    pub fn marks(name: impl Into<String>, points: Vec<(f64, f64)>, mark: Mark) -> Self {
        Self {
            name: name.into(),
            points,
            mark,
        }
    }
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::MAX, f64::MIN), |(l, h), v| (l.min(v), h.max(v)));
    if lo > hi {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

/// The most points a line is drawn with: a chart is 800 pixels wide.
const MAX_LINE_POINTS: usize = 4000;

/// A long line thinned for drawing: in each of `MAX_LINE_POINTS / 4` runs of consecutive
/// points, the first, the lowest, the highest and the last are kept, in order, so the drawn
/// envelope of an oscillation is the data's.
fn envelope(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    if points.len() <= MAX_LINE_POINTS {
        return points;
    }
    let run = points.len().div_ceil(MAX_LINE_POINTS / 4);
    let mut out = Vec::with_capacity(MAX_LINE_POINTS);
    for chunk in points.chunks(run) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        let mut keep = [0, lo.min(hi), lo.max(hi), chunk.len() - 1];
        keep.sort_unstable();
        let mut last = usize::MAX;
        for k in keep {
            if k != last {
                out.push(chunk[k]);
                last = k;
            }
        }
    }
    out
}

/// Draws a chart and returns the SVG text.
pub fn chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<String, DrawError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 560)).into_drawing_area();
        root.fill(&WHITE)?;
        let xr = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
        let yr = range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
        let mut c = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
        c.configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 14))
            .draw()?;
        for (i, s) in series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            let pts = match s.mark {
                Mark::Line | Mark::Dashed => envelope(pts),
                _ => pts,
            };
            let name = s.name.clone();
            match s.mark {
                Mark::Line => {
                    c.draw_series(LineSeries::new(pts, colour.stroke_width(2)))?
                        .label(name)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                        });
                }
                Mark::Dashed => {
                    c.draw_series(DashedLineSeries::new(pts, 6, 4, colour.stroke_width(2)))?
                        .label(name)
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 8, y)], colour.stroke_width(2))
                        });
                }
                Mark::Square => {
                    c.draw_series(pts.into_iter().map(|p| {
                        EmptyElement::at(p) + Rectangle::new([(-5, -5), (5, 5)], colour.filled())
                    }))?
                    .label(name)
                    .legend(move |(x, y)| {
                        Rectangle::new([(x + 5, y - 5), (x + 15, y + 5)], colour.filled())
                    });
                }
                Mark::Triangle => {
                    c.draw_series(
                        pts.into_iter()
                            .map(|p| TriangleMarker::new(p, 7, colour.filled())),
                    )?
                    .label(name)
                    .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 7, colour.filled()));
                }
                Mark::Dot => {
                    c.draw_series(pts.into_iter().map(|p| Circle::new(p, 3, colour.filled())))?
                        .label(name)
                        .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
                }
            }
        }
        c.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()?;
        root.present()?;
    }
    Ok(svg)
}
