//! The bounding function Ω_i of the approximation error (Assumptions 3–4, docs/model.md §3).

use std::fmt::Debug;

/// A bounding function Ω_i: ℝ^{n_i} → ℝ⁺ with |η_i − θ*ᵀπ_i| ≤ λ*_i Ω_i (Assumption 3).
///
/// Implementations must not allocate in [`evaluate`](Self::evaluate).
pub trait BoundingFunction: Send + Sync + Debug {
    /// Ω(x).
    fn evaluate(&self, x: &[f64]) -> f64;

    /// Writes ∂Ω/∂x into `out` and returns `true`, or returns `false` when not provided.
    fn gradient(&self, _x: &[f64], _out: &mut [f64]) -> bool {
        false
    }

    /// Short name used in summaries (`one`, `norm`, `norm1`, or an expression).
    fn describe(&self) -> String;
}

/// The built-in bounding functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StandardBound {
    /// Ω = 1.
    One,
    /// Ω = ‖x‖₂ (the default).
    EuclideanNorm,
    /// Ω = ‖x‖₁.
    ManhattanNorm,
}

impl StandardBound {
    /// The name used on the command line and in scenario files.
    pub fn keyword(self) -> &'static str {
        match self {
            StandardBound::One => "one",
            StandardBound::EuclideanNorm => "norm",
            StandardBound::ManhattanNorm => "norm1",
        }
    }

    /// Parses `one`, `norm` or `norm1`.
    pub fn from_keyword(keyword: &str) -> Option<Self> {
        match keyword {
            "one" => Some(StandardBound::One),
            "norm" => Some(StandardBound::EuclideanNorm),
            "norm1" => Some(StandardBound::ManhattanNorm),
            _ => None,
        }
    }
}

impl BoundingFunction for StandardBound {
    #[inline]
    fn evaluate(&self, x: &[f64]) -> f64 {
        match self {
            StandardBound::One => 1.0,
            StandardBound::EuclideanNorm => x.iter().map(|v| v * v).sum::<f64>().sqrt(),
            StandardBound::ManhattanNorm => x.iter().map(|v| v.abs()).sum(),
        }
    }

    fn gradient(&self, x: &[f64], out: &mut [f64]) -> bool {
        match self {
            StandardBound::One => out.iter_mut().for_each(|g| *g = 0.0),
            StandardBound::EuclideanNorm => {
                let norm = self.evaluate(x);
                for (g, v) in out.iter_mut().zip(x) {
                    *g = if norm > 0.0 { v / norm } else { 0.0 };
                }
            }
            StandardBound::ManhattanNorm => {
                for (g, v) in out.iter_mut().zip(x) {
                    *g = v.signum();
                }
            }
        }
        true
    }

    fn describe(&self) -> String {
        self.keyword().to_string()
    }
}
