"""Errors and their messages: bad input is a ScenarioError (a ValueError) with the command line's message, a run
that cannot be carried out a SimulationError, outputs an OSError, a panic an InternalError."""

from __future__ import annotations

import re
import shlex
import warnings

import numpy as np
import pytest

import resilient
from conftest import BAD_INPUTS, SCENARIOS


def bad_input_cases():
    """The bad-input cases of the command line that name only a scenario or a sweep file (`--out {out}` aside):
    their message comes from the file, so the package's must be the same."""
    cases = []
    for case in sorted(BAD_INPUTS.glob("*.case")):
        lines = case.read_text().splitlines()
        args = shlex.split(next(line for line in lines if line.startswith("args:"))[len("args:") :])
        command, rest = args[0], [a for a in args[1:] if a not in ("--out", "{out}")]
        # (A sweep's confirmation of more than 1000 runs is the command line's: a call asks for what it runs.)
        if command in ("simulate", "check", "sweep") and len(rest) == 1 and "{full}" not in rest[0] \
                and case.stem != "sweep-needs-yes":
            cases.append(pytest.param(command, rest[0], id=case.stem))
    return cases


@pytest.mark.parametrize("command, argument", bad_input_cases())
def test_bad_input_says_what_the_command_line_says(cli, monkeypatch, command, argument):
    expected = cli.error(command, argument, *(["--out", "never"] if command != "check" else []), cwd=BAD_INPUTS)
    monkeypatch.chdir(BAD_INPUTS)
    with pytest.raises(resilient.ScenarioError) as raised:
        if command == "simulate":
            resilient.simulate(argument)
        elif command == "check":
            resilient.Scenario.from_file(argument) if argument.endswith(".toml") else resilient.Scenario.builtin(argument)
        else:
            resilient.sweep(argument)
    assert isinstance(raised.value, ValueError)
    assert str(raised.value) == expected


def test_the_cases_cover_files_names_and_sweeps():
    ids = {p.id for p in bad_input_cases()}
    assert {"simulate-syntax-error", "simulate-unknown-scenario", "check-unknown-key", "sweep-bad-base"} <= ids


def test_toml_text_is_named_in_its_messages(cli, tmp_path):
    text = (BAD_INPUTS / "files" / "syntax-error.toml").read_text()
    (tmp_path / "mine.toml").write_text(text)
    expected = cli.error("check", "mine.toml", cwd=tmp_path)
    with pytest.raises(resilient.ScenarioError) as raised:
        resilient.Scenario.from_toml(text, name="mine.toml")
    assert str(raised.value) == expected
    with pytest.raises(resilient.ScenarioError, match=r"^<string>:17:12: "):
        resilient.Scenario.from_toml(text)


@pytest.mark.parametrize(
    "keywords, message",
    [
        ({"dt": -1}, "dt= must be a finite number > 0, got -1"),
        ({"horizon": float("nan")}, "horizon= must be a finite number > 0, got NaN"),
        ({"omega": "nrom"}, "omega= must be one, norm or norm1, got `nrom`"),
        ({"integrator": "euler"}, "integrator= must be rk4 or dp5, got `euler`"),
        ({"replay": "all"}, "replay= must be measurements or controller, got `all`"),
        ({"rtol": 1e-6}, "rtol= applies to the dp5 integrator (add integrator= dp5)"),
        ({"integrator": "dp5", "dt": 0.01}, "dt= applies to the rk4 integrator; dp5 takes rtol= and atol="),
        ({"dt": 0.5}, "dt=: 0.5 s is longer than the smallest replay delay τ = 0.18 s; RK4 reads x(t − τ) from "
                      "completed steps only, so it needs dt ≤ τ (use a smaller dt=)"),
        ({"record": [0]}, "record=: subsystems are numbered from 1, got 0"),
        ({"record": [2, 2]}, "record=: subsystem 2 is listed twice"),
        ({"record": [5]}, "record=: subsystem 5 does not exist (the network has 4)"),
        ({"record": "some"}, 'record= must be "all" or a list of subsystem numbers, got "some"'),
        ({"max_memory": 10}, "max_memory= must be at least 1000 bytes, got 10"),
        ({"robust": "sgn"}, 'robust="sgn": must be literal, sign, smooth or smooth:ε, got `sgn`'),
        ({"robust": "smooth:0"}, 'robust="smooth:0": the ε of `smooth:ε` must be a finite number > 0, got `0`'),
        ({"sample": 1e-4, "max_memory": 10_000_000},
         "sample=: 0.0001 s gives a trajectory of 150001 samples × 30 columns = 36.0 MB in memory, above the limit "
         "of 10.0 MB; sample less often (sample=), record fewer subsystems (record=), or raise the limit "
         "(max_memory=)"),
    ],
)
def test_keywords_out_of_range_are_named_by_their_keyword(keywords, message):
    with pytest.raises(resilient.ScenarioError) as raised:
        resilient.simulate("paper:bounded-duration", **keywords)
    assert str(raised.value) == message


def test_the_command_lines_messages_for_the_same_mistakes(cli):
    """Where the mistake is the same, the message is the command line's with the keyword for the flag."""
    for flags, keywords in [
        (["--dt", "-1"], {"dt": -1}),
        (["--rtol", "1e-6"], {"rtol": 1e-6}),
        (["--dt", "0.5"], {"dt": 0.5}),
    ]:
        expected = cli.error("simulate", "paper:bounded-duration", *flags)
        with pytest.raises(resilient.ScenarioError) as raised:
            resilient.simulate("paper:bounded-duration", **keywords)
        assert str(raised.value) == re.sub(r"--([a-z]+)", r"\1=", expected)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: resilient.threshold("paper:bounded-duration", "durations"),
         "vary= must be duration, resting, delay, magnitude or a kind's magnitude (drop, bias, ramp, scale, noise), "
         "got `durations` (did you mean `duration`?)"),
        (lambda: resilient.threshold("paper:bounded-duration", window=0),
         "window=: windows are numbered from 1, got 0"),
        (lambda: resilient.threshold("paper:bounded-duration", "bias"),
         "vary= bias: the scenario has no `bias` window to vary"),
        (lambda: resilient.threshold(str(SCENARIOS / "examples" / "kind-mixed.toml"), "bias"),
         "vary= bias: the scenario also has windows of other kinds with a magnitude; name the window with window= K "
         "(or use vary= magnitude for all of them)"),
        (lambda: resilient.threshold("paper:bounded-duration", tol=-1), "tol= must be a finite number > 0, got -1"),
        (lambda: resilient.threshold("paper:bounded-duration", bracket="rk4"),
         "bracket= must be direct or dp5, got `rk4`"),
        (lambda: resilient.threshold("paper:bounded-duration", bracket="dp5", bracket_rtol=0),
         "bracket_rtol= must be a number from 1e-14 to below 1, got 0"),
        (lambda: resilient.threshold("paper:bounded-duration", min=2, max=1),
         "the searched range is empty: t_d from 2 s (the minimum given) to 1 s (the maximum given)"),
        (lambda: resilient.threshold("paper:bounded-duration", threads=0),
         "threads= must be between 1 and 1024, got 0"),
        (lambda: resilient.bounds("paper:baseline", theta_bar=-1), "theta_bar= must be ≥ 0, got -1"),
        (lambda: resilient.bounds("paper:baseline", vartheta=[1, 2]),
         "vartheta= has 2 values; give one value or one per subsystem (4)"),
        (lambda: resilient.bounds("paper:baseline", box=[(-1, 1)]),
         "box= has 1 ranges; give one per state coordinate (2)"),
        (lambda: resilient.bounds("paper:baseline", samples=0), "samples= must be between 1 and 100000000, got 0"),
        (lambda: resilient.bounds("paper:baseline", box=0), "box= the half-width must be a finite number > 0, got 0"),
        (lambda: resilient.bounds("paper:baseline", box=[(-1, 1), (2, 2)]),
         "box= subsystem 1, coordinate 2: [2, 2] is a single point; the Lipschitz constants need a box with lower < upper"
         " in every coordinate"),
        (lambda: resilient.bounds("paper:baseline", box=[[(1, 0), (0, 1)]] * 4),
         "box= subsystem 1: coordinate 1: lower end 1 is above upper end 0"),
        (lambda: resilient.bounds("paper:baseline", lipschitz_alpha=-1),
         "lipschitz_alpha= must be a finite number ≥ 0, got -1"),
        (lambda: resilient.sweep('base = "paper:baseline"\n[grid]\nduration = [0.1]\n[random]\nruns = 2\n'),
         None),
        (lambda: resilient.sweep(SCENARIOS / "sweeps" / "duration-delay-grid.toml", shard=(3, 2)),
         "shard= must be (K, N) with 1 ≤ K ≤ N, got (3, 2)"),
    ],
)
def test_other_bad_input(call, message):
    with pytest.raises(resilient.ScenarioError) as raised:
        call()
    if message is not None:
        assert str(raised.value) == message
    else:
        # A sweep file's error: its position, field and excerpt, as the CLI prints it.
        assert str(raised.value).startswith("<string>:2:2: [grid]: a sweep has either a [grid] or a [random] section")


SWEEP = 'base = "paper:bounded-duration"\n[grid]\nduration = [0.1]\n'
SCENARIO_TYPE = (
    'scenario must be a built-in name such as "paper:baseline", the path of a scenario file, or a resilient.Scenario, '
    "got {}"
)
BOX_TYPE = (
    "box= must be a half-width H, a list of (low, high) ranges (one per state coordinate), or one such list per "
    "subsystem, got {}"
)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: resilient.simulate(5), SCENARIO_TYPE.format("5 (int)")),
        (lambda: resilient.bounds(None), SCENARIO_TYPE.format("None (NoneType)")),
        (lambda: resilient.threshold(["paper:baseline"]), SCENARIO_TYPE.format("['paper:baseline'] (list)")),
        # A bool is refused where a number is wanted, although Python's bool is an int.
        (lambda: resilient.simulate("paper:baseline", dt=True), "dt= must be a number, got True (bool)"),
        (lambda: resilient.simulate("paper:baseline", max_memory=True),
         "max_memory= must be a whole number (an int), got True (bool)"),
        (lambda: resilient.simulate("paper:baseline", record=[True]),
         'record= must be "all" or a list of subsystem numbers, got [True] (list)'),
        (lambda: resilient.bounds("paper:baseline", theta_bar=True), "theta_bar= must be a number, got True (bool)"),
        (lambda: resilient.bounds("paper:baseline", samples=True),
         "samples= must be a whole number (an int), got True (bool)"),
        (lambda: resilient.bounds("paper:baseline", vartheta=[1, False]),
         "vartheta= must be a number or a list of numbers (one per subsystem), got [1, False] (list)"),
        (lambda: resilient.bounds("paper:baseline", box=True), BOX_TYPE.format("True (bool)")),
        (lambda: resilient.bounds("paper:baseline", sigma=False), "sigma= must be a number, got False (bool)"),
        (lambda: resilient.threshold("paper:bounded-duration", tol=True), "tol= must be a number, got True (bool)"),
        (lambda: resilient.threshold("paper:bounded-duration", points=True),
         "points= must be a whole number (an int), got True (bool)"),
        (lambda: resilient.threshold("paper:bounded-duration", window=True),
         "window= must be a whole number (an int), got True (bool)"),
        (lambda: resilient.threshold("paper:bounded-duration", threads=True),
         "threads= must be a whole number (an int), got True (bool)"),
        (lambda: resilient.threshold("paper:bounded-duration", horizon=True),
         "horizon= must be a number, got True (bool)"),
        (lambda: resilient.sweep(SWEEP, threads=True), "threads= must be a whole number (an int), got True (bool)"),
        (lambda: resilient.sweep(SWEEP, shard=(True, 2)),
         "shard= must be (K, N), two whole numbers, got (True, 2) (tuple)"),
        # Other wrong types.
        (lambda: resilient.simulate("paper:baseline", dt="0.01"), "dt= must be a number, got '0.01' (str)"),
        (lambda: resilient.simulate("paper:baseline", max_memory=1.5),
         "max_memory= must be a whole number (an int), got 1.5 (float)"),
        (lambda: resilient.simulate("paper:baseline", omega=1), "omega= must be a str, got 1 (int)"),
        (lambda: resilient.simulate("paper:baseline", weights=1), "weights= must be True or False, got 1 (int)"),
        (lambda: resilient.simulate("paper:baseline", record=5),
         'record= must be "all" or a list of subsystem numbers, got 5 (int)'),
        (lambda: resilient.simulate("paper:baseline", record=[1.5]),
         'record= must be "all" or a list of subsystem numbers, got [1.5] (list)'),
        (lambda: resilient.bounds("paper:baseline", box="wide"), BOX_TYPE.format("'wide' (str)")),
        (lambda: resilient.bounds("paper:baseline", vartheta="a"),
         "vartheta= must be a number or a list of numbers (one per subsystem), got 'a' (str)"),
        (lambda: resilient.threshold("paper:bounded-duration", 3), "vary= must be a str, got 3 (int)"),
        (lambda: resilient.threshold("paper:bounded-duration", bracket=1), "bracket= must be a str, got 1 (int)"),
        (lambda: resilient.sweep(SWEEP, threads="2"), "threads= must be a whole number (an int), got '2' (str)"),
        (lambda: resilient.sweep(SWEEP, shard=3), "shard= must be (K, N), two whole numbers, got 3 (int)"),
        (lambda: resilient.merge(5), "tables must be a list of Tables, got 5 (int)"),
        (lambda: resilient.merge([5]), "tables[0] must be a Table (of resilient.sweep or Table.read), got 5 (int)"),
        (lambda: resilient.Scenario.builtin(5), "name= must be a str, got 5 (int)"),
        (lambda: resilient.Scenario.from_toml(b"x"), "text= must be a str, got b'x' (bytes)"),
        (lambda: resilient.Scenario.from_file(5), "path= must be a path (a str or an os.PathLike), got 5 (int)"),
        (lambda: resilient.Scenario.builtin("paper:baseline").check(all=1), "all= must be True or False, got 1 (int)"),
        (lambda: resilient.simulate("paper:baseline", horizon=0.1).save(5),
         "dir= must be a path (a str or an os.PathLike), got 5 (int)"),
    ],
)
def test_a_value_of_the_wrong_type_is_a_type_error_naming_its_argument(call, message):
    with pytest.raises(TypeError) as raised:
        call()
    assert str(raised.value) == message


def test_a_long_value_is_shortened_in_the_message():
    with pytest.raises(TypeError) as raised:
        resilient.simulate("paper:baseline", omega=list(range(100)))
    # 60 characters of its repr at most, the last an ellipsis.
    assert str(raised.value) == f"omega= must be a str, got {repr(list(range(100)))[:59]}… (list)"


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: resilient.simulate("paper:baseline", max_memory=-10), "max_memory= must be ≥ 0, got -10"),
        (lambda: resilient.simulate("paper:baseline", max_memory=2**70),
         "max_memory= must be at most 18446744073709551615, got 1180591620717411303424"),
        (lambda: resilient.bounds("paper:baseline", samples=-1), "samples= must be ≥ 0, got -1"),
        (lambda: resilient.bounds("paper:baseline", max_memory=-1), "max_memory= must be ≥ 0, got -1"),
        (lambda: resilient.threshold("paper:bounded-duration", window=-1), "window= must be ≥ 0, got -1"),
        (lambda: resilient.threshold("paper:bounded-duration", points=-5), "points= must be ≥ 0, got -5"),
        (lambda: resilient.threshold("paper:bounded-duration", max_memory=np.int64(-3)),
         "max_memory= must be ≥ 0, got -3"),
        (lambda: resilient.sweep(SWEEP, shard=(1, 2**70)),
         "shard= must be at most 9223372036854775807, got 1180591620717411303424"),
    ],
)
def test_an_integer_out_of_range_is_a_scenario_error_naming_its_keyword(call, message):
    with pytest.raises(resilient.ScenarioError) as raised:
        call()
    assert str(raised.value) == message


def test_numpy_numbers_are_numbers_and_numpy_bools_are_not():
    run = resilient.simulate(
        "paper:baseline", horizon=np.float64(0.5), max_memory=np.int64(10**8), record=np.array([1, 3])
    )
    assert run.trajectory["t"][-1] == 0.5
    assert [n for n in run.trajectory if n.endswith("_1") and n.startswith("x")] == ["x1_1", "x3_1"]
    # (numpy 2 prints np.True_ of type numpy.bool, numpy 1 True of type numpy.bool_.)
    with pytest.raises(TypeError, match=r"^dt= must be a number, got (np\.)?True_? \(numpy\.bool_?\)$"):
        resilient.simulate("paper:baseline", dt=np.True_)


def test_the_threshold_messages_are_the_command_lines(cli):
    for flags, vary, options in [
        (["--vary", "durations"], "durations", {}),
        (["--vary", "duration", "--window", "0"], "duration", {"window": 0}),
        (["--vary", "bias"], "bias", {}),
    ]:
        expected = cli.error("threshold", "paper:bounded-duration", *flags)
        with pytest.raises(resilient.ScenarioError) as raised:
            resilient.threshold("paper:bounded-duration", vary, **options)
        assert str(raised.value) == re.sub(r"--([a-z]+)", r"\1=", expected)


def test_shards_of_different_sweeps_do_not_merge():
    grid = SCENARIOS / "sweeps" / "duration-delay-grid.toml"
    small = (BAD_INPUTS / "files" / "sweep-ok.toml").read_text()
    one = resilient.sweep(small, shard=(1, 2))
    with pytest.raises(resilient.ScenarioError, match=r"^shards missing: 2/2$"):
        resilient.merge([one])
    with pytest.raises(resilient.ScenarioError, match=r"^shard 1/2 is given twice: tables\[0\] and tables\[1\]$"):
        resilient.merge([one, one])
    other = resilient.sweep(small.replace("0.03", "0.04"), shard=(2, 2))
    with pytest.raises(resilient.ScenarioError, match="are not shards of the same sweep: fingerprint"):
        resilient.merge([one, other])
    with pytest.raises(resilient.ScenarioError, match="no shard given"):
        resilient.merge([])
    assert grid.is_file()


def test_a_run_that_cannot_be_carried_out_is_a_simulation_error():
    # The scenario's own trajectory (16 samples of 1 s) fits the limit; the bounds' baseline run, sampled 10⁴ times,
    # does not, although it records no subsystem (its time columns alone take 160 kB).
    with pytest.raises(resilient.SimulationError, match=r"^the baseline run failed: ") as raised:
        resilient.bounds("paper:baseline", sample=1.0, max_memory=20_000)
    assert isinstance(raised.value, RuntimeError) and not isinstance(raised.value, ValueError)


def test_outputs_are_not_overwritten_without_force(tmp_path):
    run = resilient.simulate("paper:baseline", horizon=0.5)
    (tmp_path / "other.txt").write_text("mine")
    with pytest.raises(FileExistsError, match=r"already exists and is not empty; pass force=True to overwrite it"):
        run.save(tmp_path)
    assert run.save(tmp_path, force=True) == ["trajectory.csv", "summary.json", "manifest.json"]
    assert (tmp_path / "other.txt").read_text() == "mine"
    with pytest.raises(NotADirectoryError, match="other.txt exists and is not a directory"):
        run.save(tmp_path / "other.txt" / "run")


def test_a_panic_becomes_an_internal_error():
    with pytest.raises(resilient.InternalError) as raised:
        resilient._native._panic("the test's panic")
    assert isinstance(raised.value, RuntimeError)
    assert str(raised.value) == (
        f"internal error: resilient panicked: the test's panic; this is a bug in resilient {resilient.__version__}, "
        "please report it with the call and its input files"
    )
    # The module works on after it.
    assert resilient.simulate("paper:baseline", horizon=0.1).converged is False


def test_warnings_are_python_warnings(tmp_path):
    with pytest.warns(resilient.ScenarioWarning, match=r"^horizon=3 s: anomaly window 2 starts at or after it"):
        resilient.simulate("paper:sufficient-resting", horizon=3)
    text = (SCENARIOS / "examples" / "first-order-chain.toml").read_text().replace("gain = 2", "gain = 1")
    expected = "subsystem 3 (`east`): γ = 1 ≤ 1; Theorems 1–2 assume γ > 1, so their resilience bounds do not apply"
    (tmp_path / "rooms.toml").write_text(text)
    with pytest.warns(resilient.ScenarioWarning) as caught:
        resilient.simulate(str(tmp_path / "rooms.toml"))
    assert [str(w.message) for w in caught] == [expected]
    assert caught[0].filename == __file__, "the warning points at the caller"
    # A Scenario made before carries its warnings; a run of it does not repeat them.
    scenario = resilient.Scenario.from_toml(text)
    assert scenario.warnings == [expected]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        resilient.simulate(scenario)


def test_an_iterator_is_read_once():
    """A generator given for a list is read once: its items are the list (it was read twice, the second time
    empty)."""
    run = resilient.simulate("paper:baseline", horizon=0.1, record=(i for i in [2, 3]))
    assert [c for c in run.trajectory if c.startswith("x")] == ["x2_1", "x2_2", "x3_1", "x3_2"]
    with pytest.raises(resilient.ScenarioError) as raised:
        resilient.bounds("paper:baseline", vartheta=(v for v in [1, 2]))
    assert str(raised.value) == "vartheta= has 2 values; give one value or one per subsystem (4)"
