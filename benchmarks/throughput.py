"""Route throughput: windcur end to end against the in-memory baseline, at 10^4, 10^5, 10^6 legs.

Run by hand:  python benchmarks/throughput.py [--sizes 10000,100000,1000000] [--keep DIR]

For each size it writes a generated CSV route (a zig-zag in the North Atlantic, legs of a few
nautical miles, so every leg is one segment), then times

  end to end:  windcur route FILE --speed 15 --wind 15 --wind-from 60 --format csv --output OUT
               (a fresh process: start-up, reading, computation and writing; its peak RSS)
  baseline:    in this process, on arrays already in memory: one Geod.inv for the legs, one
               Geod.fwd for the midpoints, the model and the triangle

and prints legs per second, the ratio end-to-end / baseline and the peak memory. Targets: a 10^6
route within 4x the baseline and under 500 MB; the time per leg at 10^6 no more than 1.3x that
at 10^4 (both less the start-up: the same command on a 1-leg route).
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

PY = sys.executable


def make_route(path, n, seed=1):
    """A CSV route of n legs: name,lat,lon with 5 decimals."""
    k = np.arange(n + 1)
    rng = np.random.default_rng(seed)
    lat = 30 + 10 * np.sin(k / 5000.0) + 0.02 * rng.standard_normal(n + 1)
    lon = -60 + np.abs(np.mod(k * 0.1, 100) - 50)
    with open(path, "w") as f:
        f.write("name,lat,lon\n")
        for start in range(0, n + 1, 100000):
            sl = slice(start, min(n + 1, start + 100000))
            f.write("".join(f"P{i},{a:.5f},{b:.5f}\n"
                            for i, a, b in zip(range(start, n + 1), lat[sl], lon[sl])))
    return lat, lon


def run_child(cmd, env=None):
    """Wall time [s] and peak RSS [MB] of a child process (``env``: its environment)."""
    t = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t
    err = proc.stderr.read().decode()
    proc.stderr.close()
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"failed: {' '.join(cmd)}\n{err}")
    return wall, usage.ru_maxrss / 1024.0


def baseline(lat, lon, repeat=3):
    """Best-of-3 seconds for the in-memory computation on the arrays."""
    from pyproj import Geod

    from windcur.model import wind_current
    from windcur.navigation import current_triangle

    g = Geod(ellps="WGS84")
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        az, _, d = g.inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
        _mlon, mlat, baz = g.fwd(lon[:-1], lat[:-1], az, np.asarray(d) / 2)
        wc = wind_current(mlat, 15.0, draught_m=8.0)
        current_triangle(np.mod(np.asarray(baz) + 180, 360), 15.0, wc.set_for(60.0), wc.speed_kn)
        best = min(best, time.perf_counter() - t)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="10000,100000,1000000")
    ap.add_argument("--keep", help="directory for the generated files (default: a temporary one)")
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    work = args.keep or tempfile.mkdtemp(prefix="windcur-bench-")
    os.makedirs(work, exist_ok=True)

    tiny = os.path.join(work, "route-1.csv")
    make_route(tiny, 1)
    start_up = min(run_child([PY, "-m", "windcur", "route", tiny, "--speed", "15", "--wind", "15",
                              "--wind-from", "60", "--format", "csv", "--output",
                              os.path.join(work, "out-1.csv"), "-q"])[0] for _ in range(5))
    print(f"start-up (windcur route on a 1-leg route, best of 5): {start_up * 1e3:.0f} ms")
    print(f"{'legs':>9} {'end-to-end s':>13} {'legs/s':>11} {'baseline s':>11} {'ratio':>6} "
          f"{'peak MB':>8} {'us/leg*':>8}")
    per_leg = {}
    ratios = {}
    peaks = {}
    for n in sizes:
        route = os.path.join(work, f"route-{n}.csv")
        out = os.path.join(work, f"out-{n}.csv")
        lat, lon = make_route(route, n)
        wall, peak = min((run_child([PY, "-m", "windcur", "route", route, "--speed", "15", "--wind", "15",
                                     "--wind-from", "60", "--format", "csv", "--output", out, "-q"])
                          for _ in range(5 if n <= 10000 else 3 if n <= 100000 else 1)), key=lambda r: r[0])
        base = baseline(lat, lon)
        per_leg[n] = (wall - start_up) / n * 1e6
        ratios[n], peaks[n] = wall / base, peak
        print(f"{n:>9} {wall:>13.2f} {n / wall:>11.0f} {base:>11.3f} {wall / base:>6.2f} {peak:>8.0f} "
              f"{per_leg[n]:>8.2f}")
    print("* time per leg less the start-up")
    ok = True
    big, small = max(sizes), min(sizes)
    if big >= 10**6:
        ok &= ratios[big] <= 4.0 and peaks[big] < 500
        print(f"10^6 legs: {ratios[big]:.2f}x the baseline (target <= 4), {peaks[big]:.0f} MB (target < 500)")
    if big > small:
        scale = per_leg[big] / per_leg[small]
        ok &= scale <= 1.3
        print(f"time per leg at {big} / at {small}: {scale:.2f} (target <= 1.3)")
    print("targets:", "ok" if ok else "MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
