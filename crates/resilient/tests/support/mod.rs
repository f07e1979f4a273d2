//! Test support shared with the benchmarks.
pub mod handwritten;
