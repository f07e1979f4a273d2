//! The README's examples run as written (a slice of each sweep, so the test stays quick).

use crate::util::*;

/// The ```toml blocks of the README's "Sweeps" section: the `[grid]` example and the `[random]` one.
fn sweep_examples() -> (String, String) {
    let readme = std::fs::read_to_string(repository().join("README.md")).unwrap();
    let section = &readme[readme.find("### Sweeps: `resilient sweep`").expect("the sweeps section")..];
    let mut blocks = section.split("```toml\n").skip(1).map(|rest| rest[..rest.find("```").unwrap()].to_string());
    let grid = blocks.next().expect("the [grid] example");
    let random = blocks.next().expect("the [random] example");
    assert!(grid.contains("[grid]") && random.contains("[random]"), "{grid}\n{random}");
    (grid, random)
}

#[test]
fn the_sweep_examples_of_the_readme_run() {
    let (grid, random) = sweep_examples();
    // The [random] block is the part that replaces [grid]: it goes under the same `base` line.
    let base = grid.lines().find(|line| line.starts_with("base = ")).expect("a base line").to_string();
    let dir = TempDir::created("readme-sweeps");
    for (name, example, shard) in [("grid", grid, "1/400"), ("random", format!("{base}\n{random}"), "1/200")] {
        let file = dir.join(&format!("{name}.toml"));
        std::fs::write(&file, example).unwrap();
        let out_dir = dir.join(name);
        let out = resilient(&["sweep", path(&file), "--out", path(&out_dir), "--shard", shard]);
        assert!(out.status.success(), "the README's {name} example: {}", text(&out.stderr));
        // The shard's runs, one row each under the header (a grid of 3·2·11·5·3·2 = 1980 runs in 400 slices: 5;
        // 1000 random runs in 200: 5).
        let meta: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out_dir.join("sweep.json")).unwrap()).unwrap();
        let (total, runs) = (meta["total_runs"].as_u64().unwrap(), meta["runs"].as_u64().unwrap());
        assert_eq!((total, runs), if name == "grid" { (1980, 5) } else { (1000, 5) }, "{meta}");
        let table = std::fs::read_to_string(out_dir.join("results.csv")).unwrap();
        assert!(table.starts_with("run,"), "{table}");
        assert_eq!(table.lines().count() as u64, runs + 1, "{table}");
    }
}
