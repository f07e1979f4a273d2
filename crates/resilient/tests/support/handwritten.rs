//! A minimal hand-written RK4 loop over the paper's baseline closed loop (four pendulums, 10 Gaussian RBFs each,
//! Ω = ‖x‖₂, no anomaly), written straight from eq. 1, 13, 17 and Section V with fixed-size arrays: the independent
//! reference the engine is checked against, and the floor its benchmark is compared with.

const MASSES: [f64; 4] = [15.0, 10.0, 15.0, 10.0];
const LENGTHS: [f64; 4] = [0.5, 0.5, 0.8, 0.5];
const GAINS: [f64; 4] = [2.0, 1.5, 1.5, 2.0];
const GRAVITY: f64 = 10.0;
const REFERENCE_GRAVITY: f64 = 9.81;
const DAMPING: f64 = 2.0;
const WIDTH: f64 = 0.5;

/// x (4 × 2), θ̂ (4 × 10), λ̂ (4).
#[derive(Clone, Copy)]
pub struct State {
    pub x: [[f64; 2]; 4],
    pub theta: [[f64; 10]; 4],
    pub lambda: [f64; 4],
}

impl State {
    fn initial() -> Self {
        Self { x: [[3.0, 2.0]; 4], theta: [[1.0; 10]; 4], lambda: [1.0; 4] }
    }

    fn axpy(&self, a: f64, k: &State) -> State {
        let mut out = *self;
        for i in 0..4 {
            for j in 0..2 {
                out.x[i][j] += a * k.x[i][j];
            }
            for j in 0..10 {
                out.theta[i][j] += a * k.theta[i][j];
            }
            out.lambda[i] += a * k.lambda[i];
        }
        out
    }
}

fn interconnection(i: usize, x: &[[f64; 2]; 4]) -> f64 {
    match i {
        0 => x[1][0].sin(),
        1 => x[0][0] * x[0][1] + (0.5 * x[2][0].exp()).cos(),
        2 => x[1][0] * x[1][1] + (0.5 * x[3][0].exp()).cos(),
        _ => x[2][0].sin(),
    }
}

fn uncertainty(i: usize, x: &[f64; 2]) -> f64 {
    match i {
        0 => x[0] * (x[1] * x[1]).cos(),
        1 => 0.5 * x[0] * x[1],
        2 => x[0] * x[1],
        _ => x[0] * x[1] * x[1],
    }
}

/// The ten basis values straight from the formula: ten exponentials.
fn basis_direct(x1: f64, x2: f64, pi: &mut [f64; 10]) {
    for (k, value) in pi.iter_mut().enumerate() {
        let c = -1.0 + 2.0 * k as f64 / 9.0;
        *value = (-((x1 - c).powi(2) + (x2 - c).powi(2)) / (2.0 * WIDTH * WIDTH)).exp();
    }
}

/// The same values by the recurrence the engine uses for evenly spaced diagonal centres (two exponentials):
/// π_k+1/π_k = exp(Δ(S − 2c_k − Δ)/σ²), and consecutive ratios differ by exp(−2Δ²/σ²). Walked upwards from
/// k = 0, which is exact enough for the bounded baseline run (π_0 ≥ e^−50 there).
fn basis_recurrence(x1: f64, x2: f64, pi: &mut [f64; 10]) {
    let delta = 2.0 / 9.0;
    let inverse = 1.0 / (WIDTH * WIDTH);
    let mut value = (-((x1 + 1.0).powi(2) + (x2 + 1.0).powi(2)) * 0.5 * inverse).exp();
    let mut ratio = (delta * (x1 + x2 + 2.0 - delta) * inverse).exp();
    let factor = (-2.0 * delta * delta * inverse).exp();
    for entry in pi.iter_mut() {
        *entry = value;
        value *= ratio;
        ratio *= factor;
    }
}

fn rhs<const RECURRENCE: bool>(s: &State) -> State {
    let mut out = *s;
    for i in 0..4 {
        let [x1, x2] = s.x[i];
        let gamma = GAINS[i];
        let (z1, z2) = (x1, x2 + gamma * x1);
        let nominal =
            -(MASSES[i] * GRAVITY * LENGTHS[i] / REFERENCE_GRAVITY) * x1.sin() - DAMPING / REFERENCE_GRAVITY * x2;
        let beta = interconnection(i, &s.x);
        let mut pi = [0.0; 10];
        if RECURRENCE {
            basis_recurrence(x1, x2, &mut pi);
        } else {
            basis_direct(x1, x2, &mut pi);
        }
        let approximation: f64 = s.theta[i].iter().zip(&pi).map(|(w, p)| w * p).sum();
        let omega = (x1 * x1 + x2 * x2).sqrt();
        let u = -gamma * z2 - z1 - nominal - beta - gamma * x2 - approximation - s.lambda[i] * omega;
        out.x[i] = [x2, nominal + u + uncertainty(i, &s.x[i]) + beta];
        for k in 0..10 {
            out.theta[i][k] = z2 * pi[k];
        }
        out.lambda[i] = z2 * omega;
    }
    out
}

/// Runs classical RK4 with step `dt` to `horizon` (a multiple of `dt`); returns the MSE of x_i1 over the step
/// points (which are the metric grid when dt = 1e-3) and the final state. The basis comes straight from its
/// formula (the independent reference).
pub fn run(dt: f64, horizon: f64) -> ([f64; 4], State) {
    run_with::<false>(dt, horizon)
}

/// [`run`] with the basis by the engine's recurrence (the same algorithm as the engine: the fair speed floor).
pub fn run_recurrence(dt: f64, horizon: f64) -> ([f64; 4], State) {
    run_with::<true>(dt, horizon)
}

fn run_with<const RECURRENCE: bool>(dt: f64, horizon: f64) -> ([f64; 4], State) {
    let steps = (horizon / dt).round() as usize;
    let mut y = State::initial();
    let mut sums = [0.0; 4];
    for i in 0..4 {
        sums[i] += y.x[i][0] * y.x[i][0];
    }
    for _ in 0..steps {
        let k1 = rhs::<RECURRENCE>(&y);
        let k2 = rhs::<RECURRENCE>(&y.axpy(0.5 * dt, &k1));
        let k3 = rhs::<RECURRENCE>(&y.axpy(0.5 * dt, &k2));
        let k4 = rhs::<RECURRENCE>(&y.axpy(dt, &k3));
        y = y.axpy(dt / 6.0, &k1).axpy(dt / 3.0, &k2).axpy(dt / 3.0, &k3).axpy(dt / 6.0, &k4);
        for i in 0..4 {
            sums[i] += y.x[i][0] * y.x[i][0];
        }
    }
    (sums.map(|s| s / (steps + 1) as f64), y)
}
