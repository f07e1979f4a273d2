//! Counter-based random draws: each run's draws depend on `(seed, run index, stream)` only, never on the order in
//! which runs are carried out, so a seeded sweep gives the same table on any number of threads or shards.

/// The SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective mix of a 64-bit counter.
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The 64 random bits of draw `stream` of run `run` under `seed`.
pub fn draw(seed: u64, run: u64, stream: u64) -> u64 {
    splitmix64(splitmix64(splitmix64(seed) ^ run) ^ stream.wrapping_mul(0xD1B5_4A32_D192_ED03))
}

/// A uniform number in `[0, 1)` with 53 random bits.
pub fn unit(seed: u64, run: u64, stream: u64) -> f64 {
    (draw(seed, run, stream) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A uniform index in `0..len` (`len > 0`).
pub fn index(seed: u64, run: u64, stream: u64, len: usize) -> usize {
    ((unit(seed, run, stream) * len as f64) as usize).min(len - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_matches_the_reference_sequence() {
        // The reference SplitMix64 generator with state 0 yields splitmix64(0), splitmix64(γ), … where the state
        // advances by γ = 0x9E3779B97F4A7C15; its first output is 0xE220A8397B1DCDAF.
        assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(splitmix64(0x9E37_79B9_7F4A_7C15), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn draws_are_uniform_enough_and_independent_of_order() {
        let n = 100_000;
        let mean: f64 = (0..n).map(|r| unit(7, r, 3)).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 0.005, "{mean}");
        assert_ne!(draw(7, 1, 0), draw(7, 0, 1));
        assert_ne!(draw(7, 1, 0), draw(8, 1, 0));
        let mut counts = [0usize; 4];
        for r in 0..40_000 {
            counts[index(1, r, 0, 4)] += 1;
        }
        assert!(counts.iter().all(|&c| (9_500..10_500).contains(&c)), "{counts:?}");
    }
}
