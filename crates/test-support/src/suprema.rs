//! Analytic suprema, the independent truth for the Lipschitz estimates.

/// sup of g(u) = u |sin u| over [low, high] (0 < low): at an end, or at a critical point. g' = 0 where
/// h(u) = sin u + u cos u = 0 (sin u ≠ 0); h changes sign on every ((k − ½)π, kπ) (h = ±1 at the left end,
/// h = ±kπ with the opposite sign at the right end) and nowhere else (sin u and cos u share a sign on
/// (kπ, (k + ½)π)), so there is exactly one critical point per such interval, found by bisection.
pub fn sup_u_abs_sin_u(low: f64, high: f64) -> f64 {
    let g = |u: f64| u * u.sin().abs();
    let h = |u: f64| u.sin() + u * u.cos();
    let mut best = g(low).max(g(high));
    let mut k = 1.0;
    while (k - 0.5) * std::f64::consts::PI < high {
        let (mut a, mut b) = ((k - 0.5) * std::f64::consts::PI, k * std::f64::consts::PI);
        for _ in 0..200 {
            let middle = 0.5 * (a + b);
            if h(middle).signum() == h(a).signum() {
                a = middle;
            } else {
                b = middle;
            }
        }
        let root = 0.5 * (a + b);
        if (low..=high).contains(&root) {
            best = best.max(g(root));
        }
        k += 1.0;
    }
    best
}
