//! A polyline clipped to a horizontal band: the pieces inside it, with the crossing points interpolated, and where
//! it leaves the band — for plots whose y range is narrower than their curves.

/// A polyline clipped to a band `[low, high]`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Clipped {
    /// The pieces inside the band, each a polyline of `(t, v)` points.
    pub pieces: Vec<Vec<(f64, f64)>>,
    /// Where the line leaves the band: `(t, true)` through the top, `(t, false)` through the bottom.
    pub exits: Vec<(f64, bool)>,
}

/// Splits the polyline `(time[k], values[k])` into the pieces inside `[low, high]`, with the crossing points
/// interpolated linearly, and records where it leaves the band.
pub fn clip_to_band(time: &[f64], values: &[f64], low: f64, high: f64) -> Clipped {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut exits = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let inside = |v: f64| (low..=high).contains(&v);
    let crossing = |t0: f64, v0: f64, t1: f64, v1: f64, level: f64| {
        let s = if v1 == v0 { 0.0 } else { (level - v0) / (v1 - v0) };
        t0 + s * (t1 - t0)
    };
    for k in 0..time.len() {
        let (t, v) = (time[k], values[k]);
        if k == 0 {
            if inside(v) {
                current.push((t, v));
            }
            continue;
        }
        let (tp, vp) = (time[k - 1], values[k - 1]);
        match (inside(vp), inside(v)) {
            (true, true) => current.push((t, v)),
            (true, false) => {
                let level = if v > high { high } else { low };
                let tc = crossing(tp, vp, t, v, level);
                current.push((tc, level));
                pieces.push(std::mem::take(&mut current));
                exits.push((tc, v > high));
            }
            (false, true) => {
                let level = if vp > high { high } else { low };
                current.push((crossing(tp, vp, t, v, level), level));
                current.push((t, v));
            }
            (false, false) => {
                // Straight through the band from one side to the other.
                if (vp > high && v < low) || (vp < low && v > high) {
                    let (enter, leave) = if vp > high { (high, low) } else { (low, high) };
                    let te = crossing(tp, vp, t, v, enter);
                    let tl = crossing(tp, vp, t, v, leave);
                    pieces.push(vec![(te, enter), (tl, leave)]);
                    exits.push((tl, leave == high));
                }
            }
        }
    }
    if current.len() > 1 {
        pieces.push(current);
    }
    Clipped { pieces, exits }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_splits_at_the_band_edges() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let v = [0.0, 2.0, 0.0, -4.0, 0.0];
        let Clipped { pieces, exits } = clip_to_band(&t, &v, -1.0, 1.0);
        assert_eq!(pieces.len(), 3, "{pieces:?}");
        assert_eq!(pieces[0], vec![(0.0, 0.0), (0.5, 1.0)]);
        assert_eq!(pieces[1], vec![(1.5, 1.0), (2.0, 0.0), (2.25, -1.0)]);
        assert_eq!(pieces[2], vec![(3.75, -1.0), (4.0, 0.0)]);
        assert_eq!(exits, vec![(0.5, true), (2.25, false)]);
        // Through the band in one step.
        let Clipped { pieces, exits } = clip_to_band(&[0.0, 1.0], &[2.0, -2.0], -1.0, 1.0);
        assert_eq!(pieces, vec![vec![(0.25, 1.0), (0.75, -1.0)]]);
        assert_eq!(exits, vec![(0.75, false)]);
    }
}
