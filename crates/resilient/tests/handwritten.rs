//! The engine against a hand-written RK4 loop over the same equations (an independent implementation of the
//! paper's baseline closed loop).

mod support;

use resilient::cases::PaperScenario;
use resilient::simulation::simulate;
use support::handwritten;

#[test]
fn the_engine_reproduces_a_hand_written_loop() {
    let horizon = 5.0;
    let (mse, last) = handwritten::run(1e-3, horizon);
    let scenario = PaperScenario::Baseline.scenario();
    let scenario = scenario
        .modified(|p| {
            p.settings.horizon = horizon;
        })
        .expect("valid settings");
    let result = simulate(&scenario).unwrap();
    for i in 0..4 {
        let relative = (result.metrics.mse[i] - mse[i]).abs() / mse[i];
        assert!(relative < 1e-10, "MSE of x{}1: engine {} vs hand-written {}", i + 1, result.metrics.mse[i], mse[i]);
    }
    let final_row = result.trajectory.row(result.trajectory.len() - 1);
    assert_eq!(final_row[0], horizon);
    for i in 0..4 {
        for j in 0..2 {
            let engine = final_row[1 + 2 * i + j];
            assert!((engine - last.x[i][j]).abs() < 1e-10, "x{}{}: {engine} vs {}", i + 1, j + 1, last.x[i][j]);
        }
    }
}

/// The benchmark's same-algorithm floor (basis by recurrence) computes the same run as the direct formula.
#[test]
fn the_recurrence_floor_computes_the_same_run() {
    let (direct, direct_last) = handwritten::run(1e-3, 5.0);
    let (recurrence, recurrence_last) = handwritten::run_recurrence(1e-3, 5.0);
    for i in 0..4 {
        assert!((direct[i] - recurrence[i]).abs() <= 1e-12 * direct[i], "MSE {i}: {} vs {}", direct[i], recurrence[i]);
        for j in 0..2 {
            assert!((direct_last.x[i][j] - recurrence_last.x[i][j]).abs() < 1e-12);
        }
    }
}
