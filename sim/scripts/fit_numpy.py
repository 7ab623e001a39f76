#!/usr/bin/python3
"""The same Fourier fit with numpy.linalg.lstsq, side by side with `lfe-bench fit`.

    lfe-bench fit N M --dump DIR      # writes DIR/u.f64, y.f64 (3 x N), coef.f64 (3 x (2M+1))
    sim/scripts/fit_numpy.py DIR M

Builds the design [1, cos u, sin u, ..., cos Mu, sin Mu] from the same samples, solves the three
axes with one lstsq call, times the design and the solve, and compares with lfe-bench's
coefficients (relative difference, max over all coefficients).
"""
import argparse
import os
import sys
import time

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", help="directory written by lfe-bench fit --dump")
    ap.add_argument("m", type=int, help="harmonics M (as given to lfe-bench)")
    args = ap.parse_args()
    try:
        u = np.fromfile(os.path.join(args.dir, "u.f64"), dtype="<f8")
        y = np.fromfile(os.path.join(args.dir, "y.f64"), dtype="<f8").reshape(3, -1)
        ours = np.fromfile(os.path.join(args.dir, "coef.f64"), dtype="<f8").reshape(3, -1)
    except OSError as e:
        sys.exit(f"fit_numpy: {e}")
    m = args.m
    if ours.shape[1] != 2 * m + 1 or y.shape[1] != u.size:
        sys.exit("fit_numpy: the dump does not match M")
    t0 = time.perf_counter()
    cols = [np.ones_like(u)]
    for k in range(1, m + 1):
        cols += [np.cos(k * u), np.sin(k * u)]
    phi = np.stack(cols, axis=1)
    x, _, rank, sv = np.linalg.lstsq(phi, y.T, rcond=None)
    t1 = time.perf_counter()
    rel = np.max(np.abs(x.T - ours) / np.maximum(np.abs(x.T), 1e-300))
    print(f"numpy_seconds={t1 - t0:.6f} max_relative_difference={rel:.3e} rank={rank} "
          f"condition_of_design={sv[0] / sv[-1]:.3g}")


if __name__ == "__main__":
    main()
