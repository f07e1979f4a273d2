//! The figures drawn from real runs, checked pixel by pixel: windows shaded, a divergence marked and the time after
//! it greyed, and nothing of the kind where the run did not diverge.

use plotters::style::RGBColor;
use resilient_cases::PaperScenario;
use resilient_output::RunSummary;
use resilient_plot::{Figure, render_png, render_svg};
use resilient_report::figures::{
    AnomalyFlagFigure, DIVERGENCE, RunPlot, STOPPED, StatesFigure, kind_colour, pendulum_units, schedule_text,
};
use resilient_simulation::simulate;

fn run(paper: PaperScenario, horizon: f64) -> (RunSummary, RunPlot) {
    let scenario = paper.scenario();
    let scenario = scenario
        .modified(|p| {
            p.settings.horizon = horizon;
        })
        .expect("valid settings");
    let result = simulate(&scenario).unwrap();
    let summary = RunSummary::new(&scenario, &result, String::new());
    let plot = RunPlot::new(&summary, &result.trajectory).unwrap();
    (summary, plot)
}

struct Pixels {
    width: usize,
    height: usize,
    data: Vec<u8>,
}

impl Pixels {
    fn of(figure: &impl Figure) -> Self {
        let png = render_png(figure).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(png));
        let mut reader = decoder.read_info().unwrap();
        let mut data = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut data).unwrap();
        assert_eq!((info.width, info.height), figure.size());
        Pixels { width: info.width as usize, height: info.height as usize, data }
    }

    fn count(&self, colour: RGBColor) -> usize {
        self.data.chunks_exact(3).filter(|p| (p[0], p[1], p[2]) == (colour.0, colour.1, colour.2)).count()
    }

    fn at(&self, x: usize, y: usize) -> RGBColor {
        let k = 3 * (y * self.width + x);
        RGBColor(self.data[k], self.data[k + 1], self.data[k + 2])
    }
}

fn states(plot: &RunPlot) -> StatesFigure<'_> {
    StatesFigure {
        run: plot,
        panels: (0..plot.subsystems.len()).collect(),
        title: "states".into(),
        subtitle: vec![schedule_text(&plot.windows)],
        units: pendulum_units(),
    }
}

#[test]
fn a_diverging_run_ends_at_a_marked_line_and_the_rest_is_grey() {
    let (summary, plot) = run(PaperScenario::BoundedDuration, 4.0);
    let divergence = summary.diverged.as_ref().expect("the 0.63 s schedule diverges under the defaults");
    assert!((2.8..3.0).contains(&divergence.time), "{}", divergence.time);
    let figure = states(&plot);
    let pixels = Pixels::of(&figure);
    assert!(pixels.count(DIVERGENCE) > 4 * 150, "a red line through each of the four panels");
    assert!(pixels.count(STOPPED) > 20_000, "the time after the divergence is grey");
    let svg = render_svg(&figure).unwrap();
    assert!(svg.contains("diverged at t = 2.921 s"), "the legend says when");
    assert!(svg.contains("first leaves the plot"), "the clipping is explained");
    // Subsystem 3's velocity reaches ~10^5 before the end, but the y axis stays readable: no tick label beyond 10^3.
    for label in ["100000", "1e5", "150000"] {
        assert!(!svg.contains(&format!(">{label}<")), "the escape does not set the y range");
    }
}

#[test]
fn a_converging_run_spans_the_horizon_without_divergence_marks() {
    let (summary, plot) = run(PaperScenario::SufficientResting, 4.0);
    assert!(summary.diverged.is_none());
    let pixels = Pixels::of(&states(&plot));
    assert_eq!(pixels.count(DIVERGENCE), 0);
    // (A few antialiased pixels of text or grid may share the grey; the stopped region has tens of thousands.)
    assert!(pixels.count(STOPPED) < 1000, "no grey region: {}", pixels.count(STOPPED));
    // The first window (2.3 s – 3.5 s of 4 s) is shaded in the replay colour, blended with white.
    let shade = kind_colour("replay");
    let blended = |c: u8| 255.0 - 0.32 * (255.0 - c as f64);
    let close = |p: RGBColor| {
        (p.0 as f64 - blended(shade.0)).abs() <= 2.0
            && (p.1 as f64 - blended(shade.1)).abs() <= 2.0
            && (p.2 as f64 - blended(shade.2)).abs() <= 2.0
    };
    let shaded = (0..pixels.height).filter(|&y| close(pixels.at(pixels.width * 3 / 4, y))).count();
    assert!(shaded > 400, "the window shades every panel at t ≈ 2.9 s ({shaded} px)");
}

#[test]
fn the_anomaly_flag_steps_at_the_window_edges() {
    let (_, plot) = run(PaperScenario::SufficientResting, 15.0);
    let figure =
        AnomalyFlagFigure { windows: &plot.windows, horizon: plot.horizon, title: "J".into(), subtitle: vec![] };
    let svg = render_svg(&figure).unwrap();
    for text in ["1.2 s", "1.85 s", "5.8 s", "time t (s)", "J(t)", "replay window"] {
        assert!(svg.contains(text), "{text} missing");
    }
    let pixels = Pixels::of(&figure);
    // Dark pixels (the step at J = 1) above the first window's middle (t = 2.9 s), none above t = 6 s where J = 0
    // except the axis and the resting-time arrow rows.
    let column = |t: f64| (92.0 + t / 15.0 * (1000.0 - 92.0 - 26.0)) as usize;
    let dark = |x: usize| (0..pixels.height).filter(|&y| pixels.at(x, y).0 < 60).count();
    assert!(dark(column(2.9)) > dark(column(13.0)), "J = 1 in the window, 0 after the last one");
}
