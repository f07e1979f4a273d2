//! The passes of a step over the whole state on rayon's pool.
//!
//! A large network's right-hand side runs in parallel ([`PARALLEL_MIN_SUBSYSTEMS`](crate::PARALLEL_MIN_SUBSYSTEMS));
//! so do the other passes of a step over every state component: RK4's stage combinations and the divergence check
//! of each step end. Left on one thread they would keep the other cores idle for a twentieth of a run at 10⁵
//! subsystems. Each chunk does the sequential pass's arithmetic on its part, and the only reductions (`&`, `max`)
//! do not depend on the order, so the results are bit-identical on any number of threads.

use rayon::prelude::*;

/// States of at least this many components run their whole-state passes in parallel (on rayon's pool, when the run
/// is on one of its workers: see [`simulate_observed`](crate::simulate_observed)), in chunks of an eighth of the
/// pass (2¹⁰ to 2¹⁴ values). A ring of 512 pendulums (6656 components) is past it: left sequential, the passes of
/// such a mid-size state keep the other threads idle for a large part of each step (docs/performance.md).
pub const PARALLEL_MIN_COMPONENTS: usize = 1 << 12;

/// The fewest and the most values a parallel chunk takes (a chunk of 2¹⁰ values is a few hundred nanoseconds of
/// work, of the order of a task's hand-over).
const SHORTEST_CHUNK: usize = 1 << 10;
const LONGEST_CHUNK: usize = 1 << 14;

/// The values per chunk of a pass over `values` values: about an eighth of them (so that two threads share a
/// mid-size state evenly), from [`SHORTEST_CHUNK`] to [`LONGEST_CHUNK`].
pub(crate) fn chunk_length(values: usize) -> usize {
    (values / 8).clamp(SHORTEST_CHUNK, LONGEST_CHUNK)
}

/// Whether a pass over `components` values runs in parallel.
pub(crate) fn in_parallel(components: usize) -> bool {
    components >= PARALLEL_MIN_COMPONENTS && rayon::current_thread_index().is_some()
}

/// `pass` over `values`, or over its chunks with their results joined by `join` (which must be associative and
/// commutative, and `join(pass(a), pass(b)) = pass(a ++ b)`), when `values` is long enough.
pub(crate) fn fold<T: Send>(
    values: &[f64],
    pass: impl Fn(&[f64]) -> T + Sync + Send,
    join: impl Fn(T, T) -> T + Sync + Send,
) -> T {
    if in_parallel(values.len()) {
        values.par_chunks(chunk_length(values.len())).map(&pass).reduce_with(&join).unwrap_or_else(|| pass(&[]))
    } else {
        pass(values)
    }
}

/// Whether `predicate` holds for every index of `indices`, checked in parallel chunks when there are enough of them.
pub(crate) fn all(indices: std::ops::Range<usize>, predicate: impl Fn(usize) -> bool + Sync + Send) -> bool {
    if in_parallel(indices.len()) {
        let chunk = chunk_length(indices.len());
        indices.into_par_iter().with_min_len(chunk).all(predicate)
    } else {
        indices.into_iter().all(predicate)
    }
}

/// `write(index, value)` for every value of `out`, in parallel chunks when `out` is long enough.
pub(crate) fn for_each_index(out: &mut [f64], write: impl Fn(usize, &mut f64) + Sync + Send) {
    if in_parallel(out.len()) {
        let chunk = chunk_length(out.len());
        out.par_chunks_mut(chunk).enumerate().for_each(|(k, values)| {
            for (j, value) in values.iter_mut().enumerate() {
                write(k * chunk + j, value);
            }
        });
    } else {
        for (index, value) in out.iter_mut().enumerate() {
            write(index, value);
        }
    }
}

/// Runs `kernel` on `(out, items)`, or on matching chunks of them in parallel (`width` values of `out` per item)
/// when the pass touches enough values (`width` per item).
pub(crate) fn for_each_item(
    out: &mut [f64],
    width: usize,
    items: &[usize],
    kernel: impl Fn(&mut [f64], &[usize]) + Sync + Send,
) {
    let per_chunk = (chunk_length(width * items.len()) / width).max(1);
    if in_parallel(width * items.len()) {
        out.par_chunks_mut(width * per_chunk)
            .zip(items.par_chunks(per_chunk))
            .for_each(|(out, items)| kernel(out, items));
    } else {
        kernel(out, items);
    }
}

/// Runs `kernel` on the four equally long slices `(a, b, c, d)` at once, or on aligned chunks of them in parallel.
pub(crate) fn combine(
    parallel: bool,
    a: &mut [f64],
    b: &mut [f64],
    c: &[f64],
    d: &[f64],
    kernel: impl Fn(&mut [f64], &mut [f64], &[f64], &[f64]) + Sync,
) {
    if parallel {
        let chunk = chunk_length(a.len());
        a.par_chunks_mut(chunk)
            .zip(b.par_chunks_mut(chunk))
            .zip(c.par_chunks(chunk))
            .zip(d.par_chunks(chunk))
            .for_each(|(((a, b), c), d)| kernel(a, b, c, d));
    } else {
        kernel(a, b, c, d);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a worker of a pool of two, a long slice is folded chunk by chunk; the joined result is the whole pass's.
    #[test]
    fn a_chunked_fold_joins_to_the_whole_pass() {
        let values: Vec<f64> = (0..PARALLEL_MIN_COMPONENTS + 12_345).map(|k| ((k * 7919) % 10_007) as f64).collect();
        let largest = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(*x));
        let count = |v: &[f64]| v.len();
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let (parallel_largest, chunks) = pool.install(|| {
            assert!(in_parallel(values.len()));
            (
                fold(&values, largest, f64::max),
                fold(
                    &values,
                    |v| vec![v.len()],
                    |mut a, b| {
                        a.extend(b);
                        a
                    },
                ),
            )
        });
        assert_eq!(parallel_largest, largest(&values));
        assert_eq!(chunks.len(), values.len().div_ceil(chunk_length(values.len())), "folded chunk by chunk");
        assert_eq!(chunks.iter().sum::<usize>(), count(&values));
        assert!(!in_parallel(values.len()), "outside the pool the pass is sequential");
    }

    /// `all` finds a failing index anywhere in a long range, on a worker as outside the pool.
    #[test]
    fn all_finds_a_failing_index_anywhere() {
        let n = PARALLEL_MIN_COMPONENTS + 3;
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let chunk = chunk_length(n);
        for failing in [0, chunk - 1, chunk, n / 2, n - 1] {
            let holds = |i: usize| i != failing;
            assert!(!pool.install(|| all(0..n, holds)), "index {failing}, in the pool");
            assert!(!all(0..n, holds), "index {failing}, sequential");
        }
        assert!(pool.install(|| all(0..n, |i| i < n)));
    }

    /// `for_each_item` hands each item its own `width` values, in parallel chunks as in one pass.
    #[test]
    fn each_item_gets_its_own_values() {
        let items: Vec<usize> = (0..PARALLEL_MIN_COMPONENTS / 4 + 77).map(|k| 3 * k + 1).collect();
        let fill = |out: &mut [f64], items: &[usize]| {
            for (values, &item) in out.chunks_exact_mut(4).zip(items) {
                for (j, value) in values.iter_mut().enumerate() {
                    *value = (10 * item + j) as f64;
                }
            }
        };
        let mut sequential = vec![0.0; 4 * items.len()];
        fill(&mut sequential, &items);
        let mut parallel = vec![0.0; 4 * items.len()];
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        pool.install(|| {
            assert!(in_parallel(4 * items.len()));
            for_each_item(&mut parallel, 4, &items, fill);
        });
        assert_eq!(parallel, sequential);
        assert_eq!(parallel[4 * 5 + 2], (10 * items[5] + 2) as f64);
    }
}
