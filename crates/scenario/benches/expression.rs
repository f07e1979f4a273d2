//! One evaluation of a compiled expression against the same formula written as Rust code: the paper's terms
//! (α_i, η_i, a χ_ij, eq. 1–2), the gradient of α_i, and a sum of 40 products.
//!
//! Run with `cargo bench -p resilient-scenario --bench expression`. Every sample times 1000 evaluations: a first
//! call can be much slower than the others, which would otherwise make divan time single calls.

use divan::black_box;
use resilient_scenario::expression::parse;
use resilient_scenario::expression::{Expression, Input, Inputs, Resolved, Variable};

fn main() {
    divan::main();
}

/// The state `x1, x2` of a pendulum.
struct State([f64; 2]);

impl Inputs for State {
    #[inline]
    fn value(&self, input: Input) -> f64 {
        match input {
            Input::State(k) => self.0[k as usize],
            Input::Time | Input::NeighbourState { .. } => f64::NAN,
        }
    }
}

fn compile(text: &str) -> Expression {
    let resolve = |name: &str| match name {
        "x1" => Ok(Resolved::Variable(Variable::State(0))),
        "x2" => Ok(Resolved::Variable(Variable::State(1))),
        other => Err(format!("unknown name `{other}`")),
    };
    let parsed = parse(text, &resolve).expect("the benchmark's expressions parse");
    Expression::compile(text, &parsed, |variable| match variable {
        Variable::State(k) => Input::State(k as u32),
        _ => unreachable!("only x1 and x2"),
    })
    .expect("the benchmark's expressions compile")
}

const NOMINAL: &str = "-(15*10*0.5/9.81)*sin(x1) - (2/9.81)*x2";
const UNCERTAINTY: &str = "x1*cos(x2*x2)";
const INTERCONNECTION: &str = "cos(0.5*exp(x1))";

const STATE: State = State([0.3, -0.7]);

#[divan::bench(sample_size = 1000)]
fn nominal_expression(bencher: divan::Bencher) {
    let expression = compile(NOMINAL);
    bencher.bench_local(|| expression.evaluate(black_box(&STATE)));
}

#[divan::bench(sample_size = 1000)]
fn nominal_native(bencher: divan::Bencher) {
    let (k, c) = (15.0 * 10.0 * 0.5 / 9.81, 2.0 / 9.81);
    bencher.bench_local(|| {
        let x = &black_box(&STATE).0;
        -k * x[0].sin() - c * x[1]
    });
}

#[divan::bench(sample_size = 1000)]
fn uncertainty_expression(bencher: divan::Bencher) {
    let expression = compile(UNCERTAINTY);
    bencher.bench_local(|| expression.evaluate(black_box(&STATE)));
}

#[divan::bench(sample_size = 1000)]
fn uncertainty_native(bencher: divan::Bencher) {
    bencher.bench_local(|| {
        let x = &black_box(&STATE).0;
        x[0] * (x[1] * x[1]).cos()
    });
}

#[divan::bench(sample_size = 1000)]
fn interconnection_expression(bencher: divan::Bencher) {
    let expression = compile(INTERCONNECTION);
    bencher.bench_local(|| expression.evaluate(black_box(&STATE)));
}

#[divan::bench(sample_size = 1000)]
fn interconnection_native(bencher: divan::Bencher) {
    bencher.bench_local(|| (0.5 * black_box(&STATE).0[0].exp()).cos());
}

/// ∂α/∂x1 and ∂α/∂x2 through [`Expression::gradient`].
#[divan::bench(sample_size = 1000)]
fn nominal_gradient_expression(bencher: divan::Bencher) {
    let expression = compile(NOMINAL);
    bencher.bench_local(|| {
        let mut gradient = [0.0; 2];
        expression.gradient(black_box(&STATE), |input, d| {
            if let Input::State(k) = input {
                gradient[k as usize] += d;
            }
        });
        gradient
    });
}

/// `0.5*x1 - 1.5*x2 - 2.5*x1 - …`: 40 products, 80 leaves.
#[divan::bench(sample_size = 1000)]
fn long_sum_expression(bencher: divan::Bencher) {
    let text: String = (0..40).map(|k| format!("{}.5*x{}", k % 7, 1 + k % 2)).collect::<Vec<_>>().join(" - ");
    let expression = compile(&text);
    bencher.bench_local(|| expression.evaluate(black_box(&STATE)));
}
