//! DP5 across a switching surface, on one-dimensional systems with known solutions: ẋ = −s + a(t) with the sign
//! law s = sgn(x) (a Filippov system: where |a| < 1 the flow on both sides drives x to 0, which it then keeps).

use resilient_simulation::{DelaySystem, Dp5, History, IntegrationError, Integrator, Mode, StepOutcome, SwitchedDp5};

/// ẋ = −s + a(t), σ = x, s = sgn(x) unless an integrator holds it. `switched` names the components the switching
/// factor enters (`[0]`; none for a system that hides it).
struct SignSystem {
    drive: fn(f64) -> f64,
    switched: &'static [usize],
}

impl DelaySystem for SignSystem {
    type Scratch = Option<f64>;

    fn dimension(&self) -> usize {
        1
    }

    fn recorded_components(&self) -> &[usize] {
        &[]
    }

    fn scratch(&self) -> Option<f64> {
        None
    }

    fn rhs(&self, t: f64, y: &[f64], _past: &History, held: &mut Option<f64>, dydt: &mut [f64]) {
        let s = held.unwrap_or(if y[0] > 0.0 {
            1.0
        } else if y[0] < 0.0 {
            -1.0
        } else {
            0.0
        });
        dydt[0] = -s + (self.drive)(t);
    }

    fn switching_surfaces(&self) -> usize {
        1
    }

    fn switched_components(&self, _surface: usize) -> &[usize] {
        self.switched
    }

    fn switching_argument(&self, _surface: usize, _t: f64, y: &[f64], _past: &History, _: &mut Option<f64>) -> f64 {
        y[0]
    }

    fn hold_switching(&self, held: &mut Option<f64>, _surface: usize, switching: Option<f64>) {
        *held = switching;
    }
}

/// Integrates `system` from x(0) = `x0` to each of `stops` in turn, returning x and the mode at each.
fn run(system: &SignSystem, x0: f64, stops: &[f64]) -> Result<(Vec<(f64, Mode)>, SwitchedDp5), IntegrationError> {
    let mut integrator = SwitchedDp5::new(Dp5::new(1e-8, 1e-10, 1e-12, &[]));
    let mut history = History::new(0.0, Vec::new(), 5, 0.0, 4);
    let mut scratch = system.scratch();
    integrator.reset(0.0, vec![x0]);
    let mut out = Vec::new();
    for &stop in stops {
        integrator.set_stop_time(stop);
        integrator.restart(system, &history, &mut scratch);
        while integrator.step(system, &mut history, &mut scratch)? != StepOutcome::StopReached {}
        out.push((integrator.state()[0], integrator.modes()[0]));
    }
    Ok((out, integrator))
}

/// a = 0.4: x = x0 − (1 − a) t reaches 0 at t = x0 / (1 − a) = 1.5 s (x0 = 0.9) and slides there: the
/// equivalent factor s_eq = a keeps ẋ = 0. One located crossing, then a handful of long steps.
#[test]
fn reaches_the_surface_at_the_hand_derived_time_and_slides_on_it() {
    let system = SignSystem { drive: |_| 0.4, switched: &[0] };
    let (states, integrator) = run(&system, 0.9, &[1.2, 1.5 - 1e-3, 1.5 + 1e-3, 10.0]).unwrap();
    assert!((states[0].0 - (0.9 - 0.6 * 1.2)).abs() < 1e-12, "{states:?}");
    assert!((states[1].0 - 0.6e-3).abs() < 1e-12, "{states:?}");
    assert_eq!(states[1].1, Mode::Positive);
    for &(x, mode) in &states[2..] {
        assert!(x.abs() < 1e-12, "{states:?}");
        assert_eq!(mode, Mode::Sliding);
    }
    let statistics = integrator.statistics();
    assert_eq!(statistics.switching_events, 1, "{statistics:?}");
    assert!(statistics.steps < 60, "{statistics:?}");
}

/// a(t) = 0.5 + t with x0 = 0.1: x = 0.1 − t/2 + t²/2 reaches 0 at t₁ = (1 − √0.2)/2; it slides while
/// a < 1 (s_eq = a ∈ [−1, 1]) and leaves upward where s_eq = 1, at t = 0.5, after which x = (t − 0.5)²/2.
#[test]
fn leaves_the_sliding_mode_where_the_equivalent_factor_reaches_one() {
    let system = SignSystem { drive: |t| 0.5 + t, switched: &[0] };
    let reach = (1.0 - 0.2f64.sqrt()) / 2.0;
    let stops = [reach - 1e-3, 0.45, 0.55, 1.0];
    let (states, integrator) = run(&system, 0.1, &stops).unwrap();
    let before = reach - 1e-3;
    assert!((states[0].0 - (0.1 - before / 2.0 + before * before / 2.0)).abs() < 1e-10, "{states:?}");
    assert!(states[1].0.abs() < 1e-10 && states[1].1 == Mode::Sliding, "{states:?}");
    assert!((states[2].0 - 0.05f64.powi(2) / 2.0).abs() < 1e-9 && states[2].1 == Mode::Positive, "{states:?}");
    assert!((states[3].0 - 0.125).abs() < 1e-9, "{states:?}");
    assert_eq!(integrator.statistics().switching_events, 2);
}

/// a = 2 > 1: no sliding, the surface is crossed once, transversally (x = 0.5 − t... here x0 = −0.5 rises at
/// rate 1 + 2 = 3 on the negative side, reaches 0 at t = 1/6, then rises at rate 1 on the positive side).
#[test]
fn a_transversal_crossing_flips_the_mode_once() {
    let system = SignSystem { drive: |_| 2.0, switched: &[0] };
    let (states, integrator) = run(&system, -0.5, &[1.0]).unwrap();
    assert!((states[0].0 - (1.0 - 1.0 / 6.0)).abs() < 1e-10, "{states:?}");
    assert_eq!(states[0].1, Mode::Positive);
    assert_eq!(integrator.statistics().switching_events, 1);
}

/// A system that hides how its switching factor enters (no switched components): the measured field cannot show
/// the sliding mode, the crossings repeat at ever shorter intervals, and the run stops with a clear error at the
/// surface instead of grinding on.
#[test]
fn unresolvable_chattering_stops_with_an_error_at_the_surface() {
    let system = SignSystem { drive: |_| 0.4, switched: &[] };
    let Err(error) = run(&system, 0.9, &[10.0]) else { panic!("ran through the chattering") };
    match error {
        IntegrationError::SwitchingChatter { time, surface } => {
            assert!((time - 1.5).abs() < 1e-6, "{time}");
            assert_eq!(surface, 1);
        }
        other => panic!("{other:?}"),
    }
}
