//! Deterministic slices of a sweep, for a cluster's batch scheduler.

use serde::{Deserialize, Serialize};

/// Shard `index` of `count` (1-based): the runs `r` with `r mod count = index − 1`. Interleaving spreads cheap and
/// expensive corners of a grid evenly over the shards.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based shard number K.
    pub index: usize,
    /// Number of shards N.
    pub count: usize,
}

/// Why a shard specification is invalid.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("--shard must be K/N with 1 ≤ K ≤ N (e.g. 3/8), got `{0}`")]
pub struct ShardError(pub String);

impl Shard {
    /// Parses `K/N`.
    pub fn parse(text: &str) -> Result<Self, ShardError> {
        let error = || ShardError(text.to_string());
        let (k, n) = text.split_once('/').ok_or_else(error)?;
        let index: usize = k.trim().parse().map_err(|_| error())?;
        let count: usize = n.trim().parse().map_err(|_| error())?;
        if index == 0 || count == 0 || index > count {
            return Err(error());
        }
        Ok(Self { index, count })
    }

    /// The run indices of this shard of a sweep of `total` runs, in order.
    pub fn runs(&self, total: usize) -> Vec<usize> {
        (self.index - 1..total).step_by(self.count).collect()
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_runs() {
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 2, count: 3 });
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", ""] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
        let mut all: Vec<usize> = (1..=3).flat_map(|k| Shard { index: k, count: 3 }.runs(10)).collect();
        assert_eq!(Shard { index: 1, count: 3 }.runs(10), vec![0, 3, 6, 9]);
        all.sort_unstable();
        assert_eq!(all, (0..10).collect::<Vec<_>>());
        assert!(Shard { index: 5, count: 8 }.runs(3).is_empty());
    }
}
