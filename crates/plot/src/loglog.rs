//! A log–log chart of a few point series joined by lines (e.g. a work–precision diagram).

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::{FONT, Figure, PlotError, draw_error, superscript_power};

/// One series: a name, its colour and its points `(x, y)`, both positive.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend entry (none when empty).
    pub name: String,
    /// The colour.
    pub colour: RGBColor,
    /// The points, in the order they are joined.
    pub points: Vec<(f64, f64)>,
    /// A label drawn beside each point (e.g. the setting), or empty.
    pub labels: Vec<String>,
}

/// A log–log chart.
#[derive(Debug, Clone, PartialEq)]
pub struct LogLogChart {
    /// Width and height in pixels.
    pub size: (u32, u32),
    /// The title.
    pub title: String,
    /// The x axis label.
    pub x_label: String,
    /// The y axis label.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// A line of text under the title.
    pub subtitle: String,
    /// The corner of the legend (where the series leave room).
    pub legend: LegendCorner,
}

/// Where a chart's legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendCorner {
    /// Upper right.
    #[default]
    UpperRight,
    /// Upper left.
    UpperLeft,
    /// Lower right.
    LowerRight,
    /// Lower left.
    LowerLeft,
    /// The corner the series cross least ([`LogLogChart::emptiest_corner`]), for charts whose data move between
    /// runs.
    Emptiest,
}

/// The share of each axis (of its logarithm) a legend's corner is taken to cover.
const LEGEND_SHARE: (f64, f64) = (0.55, 0.35);

impl LegendCorner {
    /// The position plotters draws the legend at ([`Emptiest`](Self::Emptiest) is chosen before this).
    fn position(self) -> SeriesLabelPosition {
        match self {
            Self::UpperRight | Self::Emptiest => SeriesLabelPosition::UpperRight,
            Self::UpperLeft => SeriesLabelPosition::UpperLeft,
            Self::LowerRight => SeriesLabelPosition::LowerRight,
            Self::LowerLeft => SeriesLabelPosition::LowerLeft,
        }
    }
}

impl LogLogChart {
    /// The decade-rounded ranges covering every positive finite point.
    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let points = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > 0.0);
        let (mut x, mut y) = ((f64::INFINITY, f64::NEG_INFINITY), (f64::INFINITY, f64::NEG_INFINITY));
        for &(a, b) in points {
            x = (x.0.min(a), x.1.max(a));
            y = (y.0.min(b), y.1.max(b));
        }
        let decades = |(low, high): (f64, f64)| {
            if !low.is_finite() {
                return (1.0, 10.0);
            }
            let (low, high) = (10f64.powf(low.log10().floor()), 10f64.powf(high.log10().ceil()));
            if high > low { (low, high) } else { (low, low * 10.0) }
        };
        (decades(x), decades(y))
    }
}

impl LogLogChart {
    /// Of the four corners, the one whose region (a [`LEGEND_SHARE`] of each axis, in log coordinates) holds the
    /// fewest points of the series and of the lines joining them (each segment taken at 16 points); ties go in the
    /// order upper right, upper left, lower right, lower left.
    pub fn emptiest_corner(&self) -> LegendCorner {
        let ((x_low, x_high), (y_low, y_high)) = self.ranges();
        let fraction = |value: f64, low: f64, high: f64| (value.log10() - low.log10()) / (high.log10() - low.log10());
        let corners =
            [LegendCorner::UpperRight, LegendCorner::UpperLeft, LegendCorner::LowerRight, LegendCorner::LowerLeft];
        let mut counts = [0usize; 4];
        let mut count = |x: f64, y: f64| {
            let (u, v) = (fraction(x, x_low, x_high), fraction(y, y_low, y_high));
            let (right, left) = (u >= 1.0 - LEGEND_SHARE.0, u <= LEGEND_SHARE.0);
            let (upper, lower) = (v >= 1.0 - LEGEND_SHARE.1, v <= LEGEND_SHARE.1);
            for (k, inside) in [upper && right, upper && left, lower && right, lower && left].into_iter().enumerate() {
                counts[k] += usize::from(inside);
            }
        };
        for series in &self.series {
            let points: Vec<(f64, f64)> = series
                .points
                .iter()
                .copied()
                .filter(|&(x, y)| x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite())
                .collect();
            for pair in points.windows(2) {
                let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
                for step in 0..16 {
                    let t = step as f64 / 16.0;
                    count(x0 * (x1 / x0).powf(t), y0 * (y1 / y0).powf(t));
                }
            }
            for &(x, y) in &points {
                count(x, y);
            }
        }
        let fewest = (0..4).min_by_key(|&k| counts[k]).expect("four corners");
        corners[fewest]
    }
}

fn power_label(value: &f64) -> String {
    let exponent = value.log10().round();
    if (value.log10() - exponent).abs() < 1e-9 { superscript_power(exponent as i32) } else { String::new() }
}

impl Figure for LogLogChart {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        root.fill(&WHITE).map_err(draw_error)?;
        let (title_area, rest) = root.split_vertically(70);
        title_area.draw_text(&self.title, &(FONT, 26).into_font().color(&BLACK), (20, 8)).map_err(draw_error)?;
        title_area
            .draw_text(&self.subtitle, &(FONT, 17).into_font().color(&RGBColor(80, 80, 80)), (20, 42))
            .map_err(draw_error)?;
        let ((x_low, x_high), (y_low, y_high)) = self.ranges();
        let mut chart = ChartBuilder::on(&rest)
            .margin(20)
            .x_label_area_size(55)
            .y_label_area_size(80)
            .build_cartesian_2d((x_low..x_high).log_scale(), (y_low..y_high).log_scale())
            .map_err(draw_error)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_label_formatter(&power_label)
            .y_label_formatter(&power_label)
            .label_style((FONT, 17))
            .axis_desc_style((FONT, 19))
            .light_line_style(RGBColor(235, 235, 235))
            .bold_line_style(RGBColor(205, 205, 205))
            .draw()
            .map_err(draw_error)?;
        for series in &self.series {
            let colour = series.colour;
            let line = chart
                .draw_series(LineSeries::new(series.points.iter().copied(), colour.stroke_width(2)))
                .map_err(draw_error)?;
            if !series.name.is_empty() {
                line.label(series.name.clone())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(3)));
            }
            chart.draw_series(series.points.iter().map(|&p| Circle::new(p, 5, colour.filled()))).map_err(draw_error)?;
            for (point, label) in series.points.iter().zip(&series.labels) {
                chart
                    .draw_series(std::iter::once(Text::new(
                        label.clone(),
                        *point,
                        (FONT, 14).into_font().color(&colour).pos(plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Left,
                            plotters::style::text_anchor::VPos::Bottom,
                        )),
                    )))
                    .map_err(draw_error)?;
            }
        }
        chart
            .configure_series_labels()
            .position(
                match self.legend {
                    LegendCorner::Emptiest => self.emptiest_corner(),
                    corner => corner,
                }
                .position(),
            )
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(160, 160, 160))
            .label_font((FONT, 18))
            .draw()
            .map_err(draw_error)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart(points: Vec<(f64, f64)>) -> LogLogChart {
        let series = vec![Series { name: "a".into(), colour: BLACK, points, labels: Vec::new() }];
        LogLogChart {
            size: (400, 300),
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            series,
            subtitle: String::new(),
            legend: LegendCorner::Emptiest,
        }
    }

    /// The legend goes where the data are not: a line across the bottom with one point top right leaves the upper
    /// left; a rising diagonal leaves the upper left and the lower right, and the tie goes to the upper left.
    #[test]
    fn the_emptiest_corner_is_where_the_series_are_not() {
        let bottom = chart(vec![(1.0, 1e-5), (3.0, 2e-6), (10.0, 1e-6), (20.0, 1e-6)]);
        let mut bottom_with_point = bottom.clone();
        bottom_with_point.series.push(Series {
            name: String::new(),
            colour: BLACK,
            points: vec![(15.0, 3.0)],
            labels: Vec::new(),
        });
        assert_eq!(bottom_with_point.emptiest_corner(), LegendCorner::UpperLeft);
        assert_eq!(bottom.emptiest_corner(), LegendCorner::UpperRight);
        let rising = chart(vec![(1.0, 1.0), (10.0, 10.0), (100.0, 100.0)]);
        assert_eq!(rising.emptiest_corner(), LegendCorner::UpperLeft);
        let falling = chart(vec![(1.0, 100.0), (10.0, 10.0), (100.0, 1.0)]);
        assert_eq!(falling.emptiest_corner(), LegendCorner::UpperRight);
    }
}
