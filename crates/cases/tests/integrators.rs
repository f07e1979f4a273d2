//! Cross-check of the two integrators on the five paper scenarios: RK4 at a small step and DP5 at a tight
//! tolerance agree to 1e-8 along the trajectory (up to shortly before any divergence), and on the divergence time.

use resilient_cases::PaperScenario;
use resilient_simulation::{IntegratorChoice, SimulationResult, simulate};

fn run(scenario: PaperScenario, integrator: IntegratorChoice) -> SimulationResult {
    let s = scenario.scenario();
    let s = s
        .modified(|p| {
            p.settings.integrator = integrator;
            p.settings.sample_interval = 0.01;
        })
        .expect("valid settings");
    simulate(&s).unwrap()
}

#[test]
fn rk4_and_dp5_agree_on_the_paper_scenarios() {
    for scenario in PaperScenario::ALL {
        let rk4 = run(scenario, IntegratorChoice::Rk4 { dt: 1e-4 });
        let dp5 = run(scenario, IntegratorChoice::Dp5 { rtol: 1e-12, atol: 1e-14 });
        let rk4_divergence = rk4.metrics.divergence.as_ref().map(|d| d.time);
        let dp5_divergence = dp5.metrics.divergence.as_ref().map(|d| d.time);
        assert_eq!(
            rk4_divergence.is_some(),
            dp5_divergence.is_some(),
            "{scenario}: {rk4_divergence:?} vs {dp5_divergence:?}"
        );
        // Compare up to 0.15 s before a divergence: the escape amplifies every difference without bound.
        let until = rk4_divergence.map_or(f64::INFINITY, |t| t - 0.15);
        let columns: Vec<usize> = (1..=8).collect();
        let mut worst: f64 = 0.0;
        let mut compared = 0;
        for (a, b) in rk4.trajectory.rows().zip(dp5.trajectory.rows()) {
            assert_eq!(a[0], b[0]);
            if a[0] > until {
                break;
            }
            for &c in &columns {
                worst = worst.max((a[c] - b[c]).abs() / a[c].abs().max(1.0));
            }
            compared += 1;
        }
        assert!(compared > 250, "{scenario}: only {compared} samples compared");
        assert!(worst < 1e-8, "{scenario}: RK4 and DP5 differ by {worst:e}");
    }
}

/// The divergence time of the two diverging scenarios: RK4 at dt = 1e-3 and 1e-4 and DP5 at a moderate tolerance
/// (at tight tolerances DP5 gives up ~0.02 s earlier, when a coupling cos(0.5 e^{x_31}) starts oscillating faster than
/// any step can resolve; that is reported as a divergence too, see the README) agree to 1e-3 s.
#[test]
fn rk4_and_dp5_agree_on_the_divergence_time() {
    for scenario in [PaperScenario::LongDuration, PaperScenario::BoundedDuration] {
        let times: Vec<f64> = [
            IntegratorChoice::Rk4 { dt: 1e-3 },
            IntegratorChoice::Rk4 { dt: 1e-4 },
            IntegratorChoice::Dp5 { rtol: 1e-6, atol: 1e-9 },
        ]
        .into_iter()
        .map(|integrator| run(scenario, integrator).metrics.divergence.expect("diverges").time)
        .collect();
        let spread =
            times.iter().fold(f64::NEG_INFINITY, |a, b| a.max(*b)) - times.iter().fold(f64::INFINITY, |a, b| a.min(*b));
        assert!(spread < 1e-3, "{scenario}: divergence times {times:?}");
    }
}
