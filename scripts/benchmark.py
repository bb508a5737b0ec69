"""Benchmark the compiled step kernels, trim and linearization; prints one table.

Usage: ``python scripts/benchmark.py [--quick]``. Numbers are from one run on this machine;
compare ratios within a run rather than absolute figures across machines.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import heligym
from heligym import conventions as cv
from heligym.dynamics import simulate, step, step_batch
from heligym.trim import trim_sweep


def _best(fn, repeat: int = 5) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="smaller batches, fewer repeats")
    args = ap.parse_args()
    ac = heligym.load_aircraft("bo105")
    tr = heligym.trim(ac, speed_kt=0.0)
    x0, u0, wind, prm = tr.state, tr.control_vector, tr.wind, tr.params
    dt = 0.01
    xo = np.empty(cv.N_STATE)
    aux = np.empty(cv.N_AUX)
    step(x0, u0, wind, prm, dt, 1, xo, aux)  # compile / load cache
    rows = []
    n = 20000
    out = np.empty((n + 1, cv.N_STATE))
    simulate(x0, u0, wind, prm, dt, 10, out)
    t = _best(lambda: simulate(x0, u0, wind, prm, dt, n, out), 3)
    rows.append(("RK4 step, 1 aircraft, loop inside kernel", t / n * 1e6, "us/step", n / t))

    def py_loop():
        x = x0.copy()
        for _ in range(5000):
            step(x, u0, wind, prm, dt, 1, xo, aux)
            x[:] = xo

    t = _best(py_loop, 3)
    rows.append(("RK4 step, 1 aircraft, called from Python", t / 5000 * 1e6, "us/step", 5000 / t))
    sizes = (1, 64, 1024) if args.quick else (1, 64, 1024, 4096)
    for nb, with_aux in [(n, False) for n in sizes] + [(sizes[-1], True)]:
        xs = np.tile(x0, (nb, 1))
        us = np.tile(u0, (nb, 1))
        ws = np.tile(wind, (nb, 1))
        ps = np.tile(prm, (nb, 1))
        xout = np.empty_like(xs)
        auxs = np.empty((nb, cv.N_AUX if with_aux else 0))
        st = np.empty(nb, np.int64)
        step_batch(xs, us, ws, ps, dt, 1, xout, auxs, st)
        reps = max(3, 20000 // nb)

        def run():
            for _ in range(reps):
                step_batch(xs, us, ws, ps, dt, 1, xout, auxs, st)

        t = _best(run, 3)
        label = f"RK4 step_batch, N = {nb}" + (" + outputs" if with_aux else "")
        rows.append((label, t / reps * 1e6, "us/call", nb * reps / t))
    t = _best(lambda: heligym.trim(ac, speed_kt=0.0), 5)
    rows.append(("hover trim", t * 1e3, "ms", 1 / t))
    t = _best(lambda: trim_sweep(ac, np.linspace(0, 140, 15)), 3)
    rows.append(("trim sweep 0-140 kt, 15 points", t * 1e3, "ms", 15 / t))
    t = _best(lambda: heligym.linearize(ac, tr), 5)
    rows.append(("linearization (hover)", t * 1e3, "ms", 1 / t))
    print(f"heligym {heligym.__version__} benchmark, {os.cpu_count()} CPUs, numba threads "
          f"{__import__('numba').get_num_threads()}")
    print(f"{'case':48s} {'time':>12s}        {'rate (/s)':>14s}")
    for name, val, unit, rate in rows:
        print(f"{name:48s} {val:12.3f} {unit:7s} {rate:14,.0f}")
    print("rates: aircraft-steps/s for kernels, calls/s otherwise")


if __name__ == "__main__":
    main()
