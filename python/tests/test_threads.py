"""Runs release the GIL — two Python threads run two simulations at once — and Ctrl-C stops a run or a sweep with
KeyboardInterrupt. `_runs_in_progress()` counts the runs executing without the GIL: a thread can only see it above
zero while another thread's run is executing if that run released the GIL."""

from __future__ import annotations

import re
import signal
import sys
import threading
import time

import numpy as np
import pytest

import resilient

# Long enough (about a second each) for two threads to overlap.
LONG = {"horizon": 60, "dt": 1e-4}


def watch_while(threads) -> int:
    """The most runs seen in progress at once while `threads` run."""
    most = 0
    while any(t.is_alive() for t in threads):
        most = max(most, resilient._native._runs_in_progress())
        time.sleep(0.001)
    return most


def test_two_threads_run_two_simulations_at_once():
    start = threading.Barrier(3)
    runs = {}

    def work(name):
        start.wait()
        runs[name] = resilient.simulate("paper:baseline", **LONG)

    threads = [threading.Thread(target=work, args=(name,)) for name in ("a", "b")]
    for thread in threads:
        thread.start()
    start.wait()
    most = watch_while(threads)
    for thread in threads:
        thread.join()
    assert most == 2
    assert resilient._native._runs_in_progress() == 0
    # Each thread's run is the run: deterministic, whatever else runs at the same time.
    a, b = runs["a"].trajectory, runs["b"].trajectory
    assert all(np.array_equal(a[name], b[name]) for name in a)


def test_a_sweep_and_a_run_at_once():
    table = {}
    thread = threading.Thread(
        target=lambda: table.update(t=resilient.sweep(SWEEP.format(count=24), threads=1))
    )
    thread.start()
    while resilient._native._runs_in_progress() == 0 and thread.is_alive():
        time.sleep(0.001)
    run = resilient.simulate("paper:baseline", horizon=2)
    thread.join()
    assert run.trajectory["t"].shape == (201,)
    assert table["t"].metadata["runs"] == 24


def interrupt_main_thread_once_running():
    main = threading.main_thread().ident

    def interrupt():
        while resilient._native._runs_in_progress() == 0:
            time.sleep(0.001)
        time.sleep(0.05)
        signal.pthread_kill(main, signal.SIGINT)

    helper = threading.Thread(target=interrupt)
    helper.start()
    return helper


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(), reason="signals reach the main thread")
def test_ctrl_c_stops_a_run():
    helper = interrupt_main_thread_once_running()
    with pytest.raises(KeyboardInterrupt) as raised:
        # About ten seconds if nothing stopped it.
        resilient.simulate("paper:baseline", horizon=600, dt=1e-4)
    helper.join()
    assert resilient._native._runs_in_progress() == 0
    if sys.version_info >= (3, 11):
        (note,) = raised.value.__notes__
        stopped = re.fullmatch(r"resilient: the run was stopped at t = ([0-9.]+) s of 600 s", note)
        assert stopped and 0 < float(stopped.group(1)) < 600
    # The next run runs.
    assert resilient.simulate("paper:baseline", horizon=0.5).trajectory["t"].shape == (51,)


SWEEP = """
base = "paper:sufficient-resting"
[grid]
delay = {{ from = 0.05, to = 0.3, count = {count} }}
"""


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(), reason="signals reach the main thread")
def test_ctrl_c_stops_a_sweep():
    helper = interrupt_main_thread_once_running()
    with pytest.raises(KeyboardInterrupt) as raised:
        # 400 runs of 15 s: about ten seconds on two threads if nothing stopped it.
        resilient.sweep(SWEEP.format(count=400), threads=2)
    helper.join()
    assert resilient._native._runs_in_progress() == 0
    if sys.version_info >= (3, 11):
        (note,) = raised.value.__notes__
        stopped = re.fullmatch(r"resilient: the sweep was stopped after (\d+) of 400 runs", note)
        assert stopped and int(stopped.group(1)) < 400
