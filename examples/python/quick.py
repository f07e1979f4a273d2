"""A quick tour of the Python package: one run as numpy arrays, the bounds of Theorem 1, an empirical threshold,
and a sweep run in two shards and merged. Runs in a few seconds (CI runs it):

    pip install ./python
    python examples/python/quick.py
"""

import numpy as np

import resilient

# The paper's bounded-duration scenario (Fig. 6-7): six replay windows of 0.63 s on channels 1-3.
run = resilient.simulate("paper:bounded-duration")
t, x31 = run.trajectory["t"], run.trajectory["x3_1"]
print(f"{run.summary['scenario']}: {len(t)} samples, MSE of x_i1 = {np.round(run.mse, 3)}")
if run.diverged:
    print(f"diverged at t = {run.diverged['time']:.3f} s ({run.diverged['state']}); max |x_31| before: {np.abs(x31).max():.3g}")

# Theorem 1's bound on the duration, with every constant (the dict of `resilient bounds --json`).
bounds = resilient.bounds("paper:bounded-duration", samples=512)
print(f"Theorem 1: t_d* = {bounds['t_d_bound']:.3g} s (w1 = {bounds['w1']:.4g}, L_beta = {bounds['L_beta']['value']:.4g})")

# The empirical threshold of the duration, coarsely (`resilient paper` searches to 1 ms with 32 scan points).
search = resilient.threshold("paper:bounded-duration", "duration", tol=0.01, points=8)
print(f"empirical threshold: t_d = {search['empirical']:.3f} s ({search['runs']} runs), {search['comparison']['ratio_log10']:.1f} decades above t_d*")

# A sweep over durations and delays in two shards (as two machines would run them), merged.
SWEEP = """
base = "paper:bounded-duration"
[grid]
duration = { from = 0.1, to = 0.4, count = 4 }
delay = [0.1, 0.18]
"""
shards = [resilient.sweep(SWEEP, shard=(k, 2)) for k in (1, 2)]
table = resilient.merge(shards)
assert table.to_csv() == resilient.sweep(SWEEP).to_csv()
for duration, delay, converged in zip(table["duration"], table["delay"], table["converged"]):
    print(f"  t_d = {duration:.1f} s, tau = {delay:.2f} s: {'converged' if converged else 'did not converge'}")
