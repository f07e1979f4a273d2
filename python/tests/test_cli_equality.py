"""The package gives what the command line gives for the same scenario, bit for bit: trajectories, summaries, run
directories, `check`, `bounds --json`, `threshold --json` and sweep tables."""

from __future__ import annotations

import json
import struct
from pathlib import Path

import numpy as np
import pytest

import resilient
from conftest import BAD_INPUTS, SCENARIOS, read_csv

# Fields that differ between any two runs (the clock) or name the interface that ran (the command).
VOLATILE = {"wall_seconds", "command"}


def bits(values) -> list:
    """Each float's 64 bits: equal bits, not merely equal values (0.0 and -0.0, say, differ)."""
    return [struct.pack("<d", float(v)) for v in values]


def same_floats(actual: np.ndarray, expected) -> bool:
    # The CSV writes -0 as 0 (docs: shortest text that reads back as the same value, `-0` as `0`).
    return bits(np.where(actual == 0.0, 0.0, actual)) == bits(expected)


def without(document: dict, keys=VOLATILE) -> dict:
    return {k: v for k, v in document.items() if k not in keys}


CASES = [
    # (scenario, keywords, the same as flags)
    ("paper:bounded-duration", {"horizon": 3.5}, ["--horizon", "3.5"]),
    ("paper:sufficient-resting", {"omega": "norm1", "replay": "controller", "horizon": 11},
     ["--omega", "norm1", "--replay", "controller", "--horizon", "11"]),
    ("paper:baseline", {"integrator": "dp5", "rtol": 1e-6, "atol": 1e-9, "horizon": 4, "sample": 0.02},
     ["--integrator", "dp5", "--rtol", "1e-6", "--atol", "1e-9", "--horizon", "4", "--sample", "0.02"]),
    ("network:ring:6:attacked=0.5", {"record": [1, 3], "dt": 0.005, "horizon": 3, "sigma": 0.4},
     ["--record", "1,3", "--dt", "0.005", "--horizon", "3", "--sigma", "0.4"]),
    (str(SCENARIOS / "examples" / "kind-mixed.toml"), {"horizon": 5, "weights": True}, ["--horizon", "5", "--weights"]),
    (str(SCENARIOS / "examples" / "third-order-arm.toml"), {}, []),
    ("paper:bounded-duration", {"robust": "sign", "horizon": 4}, ["--robust", "sign", "--horizon", "4"]),
    ("paper:baseline", {"robust": "smooth:0.05", "horizon": 2}, ["--robust", "smooth:0.05", "--horizon", "2"]),
]


@pytest.mark.parametrize("scenario, keywords, flags", CASES, ids=[c[0].split("/")[-1] for c in CASES])
def test_a_run_equals_the_command_lines(cli, tmp_path, scenario, keywords, flags):
    cli.run("simulate", scenario, *flags, "--out", str(tmp_path / "cli"))
    run = resilient.simulate(scenario, **keywords)
    expected = read_csv(tmp_path / "cli" / "trajectory.csv")
    assert list(run.trajectory) == list(expected)
    for name, values in expected.items():
        assert same_floats(run.trajectory[name], values), name
    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert without(run.summary) == without(summary)
    assert bits(run.mse) == bits(summary["mse"])
    assert run.converged is summary["converged"]
    assert run.diverged == summary["diverged"]

    # Run.save writes what `simulate --out` writes.
    files = run.save(tmp_path / "python")
    assert files == ["trajectory.csv", "summary.json", "manifest.json"]
    assert (tmp_path / "python" / "trajectory.csv").read_bytes() == (tmp_path / "cli" / "trajectory.csv").read_bytes()
    saved = json.loads((tmp_path / "python" / "summary.json").read_text())
    assert without(saved) == without(summary)
    assert saved["command"] == run.command and run.command.startswith("resilient.simulate(")
    manifests = [json.loads((tmp_path / d / "manifest.json").read_text()) for d in ("python", "cli")]
    # The commit each was built from (`-dirty` for a build from modified files) is the build's, not the run's.
    assert without(manifests[0], VOLATILE | {"git_commit"}) == without(manifests[1], VOLATILE | {"git_commit"})


def test_a_scenario_from_toml_text_runs_as_its_file(cli, tmp_path):
    path = SCENARIOS / "examples" / "first-order-chain.toml"
    cli.run("simulate", str(path), "--out", str(tmp_path))
    run = resilient.simulate(resilient.Scenario.from_toml(path.read_text()))
    for name, values in read_csv(tmp_path / "trajectory.csv").items():
        assert same_floats(run.trajectory[name], values), name
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    run.save(tmp_path / "text")
    text_manifest = json.loads((tmp_path / "text" / "manifest.json").read_text())
    # The same bytes, without a file: the same digest.
    assert text_manifest["scenarios"][0]["sha256"] == manifest["scenarios"][0]["sha256"]
    assert text_manifest["scenarios"][0]["file"] is None


@pytest.mark.parametrize(
    "spec", ["paper:bounded-duration", "network:grid:2x3", str(SCENARIOS / "examples" / "kind-noise.toml")]
)
def test_check_prints_what_the_command_prints(cli, spec):
    expected = cli.run("check", spec).stdout
    if spec.endswith(".toml"):
        assert resilient.Scenario.from_file(spec).check() == expected
    else:
        assert resilient.Scenario.builtin(spec).check() == expected


def test_check_of_a_large_network_is_shortened_unless_all_as_the_command_does(cli):
    ring = resilient.Scenario.builtin("network:ring:40")
    shortened, every = ring.check(), ring.check(all=True)
    assert shortened == cli.run("check", "network:ring:40").stdout
    assert every == cli.run("check", "network:ring:40", "--all").stdout
    assert "… 30 subsystems left out (9–38)" in shortened and " p20 " not in shortened
    assert " p20 " in every and "left out" not in every


@pytest.mark.parametrize(
    "options, flags",
    [
        ({"box": 2, "samples": 64}, ["--box", "2", "--samples", "64"]),
        ({"box": [(-1.5, 3.5), (-9, 2.5)], "samples": 128, "sigma": 0.25},
         ["--box=-1.5:3.5,-9:2.5", "--samples", "128", "--sigma", "0.25"]),
        ({"box": [[(-1, 3), (-9, 3)], [(-2, 3), (-8, 3)], [(-1, 4), (-9, 3)], [(-1, 3), (-7, 3)]],
          "theta_bar": 4, "lambda_bar": 2, "vartheta": [1, 2, 3, 4], "lipschitz_omega": 1.5},
         ["--box=-1:3,-9:3;-2:3,-8:3;-1:4,-9:3;-1:3,-7:3", "--theta-bar", "4", "--lambda-bar", "2",
          "--vartheta", "1,2,3,4", "--lipschitz-omega", "1.5"]),
        ({"samples": 256, "horizon": 10, "dt": 0.002, "robust": "sign"},
         ["--samples", "256", "--horizon", "10", "--dt", "0.002", "--robust", "sign"]),
    ],
)
def test_bounds_are_the_commands_json(cli, options, flags):
    expected = cli.json("bounds", "paper:sufficient-resting", *flags, "--json")
    assert resilient.bounds("paper:sufficient-resting", **options) == expected


@pytest.mark.parametrize(
    "scenario, vary, options, flags",
    [
        ("paper:bounded-duration", "duration", {"horizon": 4, "tol": 0.01, "points": 6},
         ["--horizon", "4", "--tol", "0.01", "--points", "6"]),
        ("paper:bounded-duration", "delay",
         {"horizon": 4, "tol": 0.02, "points": 4, "window": 2, "threads": 1, "robust": "smooth"},
         ["--horizon", "4", "--tol", "0.02", "--points", "4", "--window", "2", "--threads", "1", "--robust", "smooth"]),
        (str(SCENARIOS / "examples" / "kind-bias.toml"), "bias", {"tol": 0.05, "points": 4, "horizon": 6},
         ["--tol", "0.05", "--points", "4", "--horizon", "6"]),
        ("paper:bounded-duration", "duration", {"horizon": 4, "tol": 0.01, "points": 6, "bracket": "direct"},
         ["--horizon", "4", "--tol", "0.01", "--points", "6", "--bracket", "direct"]),
        ("paper:bounded-duration", "delay", {"horizon": 4, "tol": 0.02, "points": 4, "bracket": "dp5",
                                             "bracket_rtol": 1e-7},
         ["--horizon", "4", "--tol", "0.02", "--points", "4", "--bracket", "dp5", "--bracket-rtol", "1e-7"]),
    ],
)
def test_thresholds_are_the_commands_json(cli, scenario, vary, options, flags):
    expected = cli.json("threshold", scenario, "--vary", vary, *flags, "--json")
    actual = resilient.threshold(scenario, vary, **options)
    assert without(actual) == without(expected)


@pytest.mark.parametrize("sweep", [SCENARIOS / "sweeps" / "duration-delay-grid.toml", BAD_INPUTS / "files" / "sweep-ok.toml"])
def test_a_sweep_table_is_results_csv(cli, tmp_path, sweep):
    cli.run("sweep", str(sweep), "--out", str(tmp_path), "--yes")
    table = resilient.sweep(str(sweep))
    assert table.to_csv().encode() == (tmp_path / "results.csv").read_bytes()
    metadata = json.loads((tmp_path / "sweep.json").read_text())
    assert without(table.metadata, VOLATILE | {"threads"}) == without(metadata, VOLATILE | {"threads"})


SMALL_RANDOM_SWEEP = """
base = "paper:sufficient-resting"
seed = 11

[settings]
horizon = 4
dt = 0.002

[random]
runs = 12
windows = { integers = [1, 2] }
duration = { uniform = [0.2, 1.2] }
delay = { log_uniform = [0.05, 0.3] }
channels = { subsets = [1, 4] }
"""


def test_shards_merge_with_the_command_lines_shards(cli, tmp_path):
    """A shard run from Python and one run by the command line are shards of the same sweep."""
    sweep = tmp_path / "random.toml"
    sweep.write_text(SMALL_RANDOM_SWEEP)
    cli.run("sweep", str(sweep), "--shard", "2/2", "--out", str(tmp_path / "2"))
    cli.run("sweep", str(sweep), "--out", str(tmp_path / "all"))
    mine = resilient.sweep(sweep, shard=(1, 2))
    theirs = resilient.Table.read(tmp_path / "2")
    assert theirs.metadata["shard"] == {"index": 2, "count": 2}
    merged = resilient.merge([theirs, mine])
    assert merged.to_csv().encode() == (tmp_path / "all" / "results.csv").read_bytes()
    whole = resilient.Table.read(tmp_path / "all")
    assert list(merged) == list(whole)
    for name in whole:
        assert np.array_equal(merged[name], whole[name], equal_nan=merged[name].dtype.kind == "f"), name
