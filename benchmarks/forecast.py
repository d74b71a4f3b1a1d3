"""Forecast reading and sampling: a global 0.5° GRIB2 forecast and a 3000-nm passage.

Run by hand:  python benchmarks/forecast.py [--keep DIR] [--repeat N] [--packing TYPE]

It writes, with eccodes, a global 0.5° GRIB2 file (720 x 361 points; 10u, 10v, swh, mwp, mwd;
every 3 h over 10 days: 405 messages, 16 bits a value in simple packing, about 210 MB; or in
another packing: ``--packing grid_complex_spatial_differencing`` as NCEP packs GFS,
``--packing grid_ccsds`` as ECMWF packs its open data) and a 3000-nm route
(Strait of Gibraltar to the Caribbean, 15 kn: about 200 h), then times, in one run:

  (a) decoding alone the messages the passage needs, with a bare eccodes loop: every message
      opened, those whose step falls in the passage (one step of margin each side) decoded
      with codes_get_values; nothing else (the floor any reader has to pay);
  (b) windcur route ROUTE --speed 15 --depart T --forecast FILE --format csv, in a fresh
      process (start-up, reading, planning, writing), and the same route with constant
      conditions (--wind 10 --wind-from 60) for the fixed cost;
  (c) read_forecast(FILE, bbox=the route's box, times=the passage) in a fresh process, and its
      peak RSS;
  (d) Forecast.sample on a 10^5-segment route once the forecast is decoded.

Targets: (b) <= 1.5 x (a) + the constant-conditions route; peak RSS <= 400 MB; (d) <= 0.5 s.
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from throughput import run_child as _run_child

PY = sys.executable
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEPART = "2027-03-01T00:00Z"
SPEED_KN = 15.0
STEPS_H = np.arange(0, 241, 3)
PARAMS = (165, 166, 140229, 140232, 140230)  # 10u, 10v, swh, mwp, mwd


def make_grib(path, packing="grid_simple"):
    """The global 0.5° forecast: smooth fields that change with place and time."""
    import eccodes as ec

    lat = np.linspace(90.0, -90.0, 361)[:, None]
    lon = np.arange(720)[None, :] * 0.5
    base = ec.codes_grib_new_from_samples("regular_ll_sfc_grib2")
    for key, value in (("Ni", 720), ("Nj", 361), ("latitudeOfFirstGridPointInDegrees", 90.0),
                       ("longitudeOfFirstGridPointInDegrees", 0.0),
                       ("latitudeOfLastGridPointInDegrees", -90.0),
                       ("longitudeOfLastGridPointInDegrees", 359.5),
                       ("iDirectionIncrementInDegrees", 0.5), ("jDirectionIncrementInDegrees", 0.5),
                       ("dataDate", 20270301), ("dataTime", 0), ("stepUnits", 1),
                       ("bitsPerValue", 16), ("packingType", packing)):
        ec.codes_set(base, key, value)
    coslat = np.cos(np.radians(lat))
    with open(path, "wb") as f:
        for step in STEPS_H:
            phase = np.radians(lon + 2.0 * step)
            speed = 8.0 + 4.0 * np.sin(phase) * coslat
            frm = np.mod(60.0 + 40.0 * np.cos(phase + np.radians(2 * lat)), 360.0)
            u = -speed * np.sin(np.radians(frm))
            v = -speed * np.cos(np.radians(frm))
            fields = (u, v, 0.15 * speed ** 2 / 9.81 + 0.5, 0.6 * speed + 2.0,
                      np.mod(frm + 10.0, 360.0))
            for param, values in zip(PARAMS, fields):
                h = ec.codes_clone(base)
                ec.codes_set(h, "paramId", param)
                if param in (165, 166):
                    ec.codes_set(h, "typeOfLevel", "heightAboveGround")
                    ec.codes_set(h, "level", 10)
                ec.codes_set(h, "forecastTime", int(step))
                ec.codes_set_values(h, np.broadcast_to(values, (361, 720)).ravel())
                ec.codes_write(h, f)
                ec.codes_release(h)
    ec.codes_release(base)


def make_route(path):
    """A 3000-nm route from the Strait of Gibraltar, points every ~300 nm on the geodesic."""
    from pyproj import Geod

    g = Geod(ellps="WGS84")
    lon0, lat0 = -6.0, 35.9
    az, _, _ = g.inv(lon0, lat0, -60.0, 19.0)
    dist = np.linspace(0.0, 3000.0 * 1852.0, 11)
    lons, lats, _ = g.fwd(np.full(11, lon0), np.full(11, lat0), np.full(11, az), dist)
    with open(path, "w") as f:
        f.write("name,lat,lon\n")
        f.writelines(f"P{k},{a:.5f},{b:.5f}\n" for k, (a, b) in enumerate(zip(lats, lons)))
    return np.asarray(lats), np.asarray(lons)


def passage_window():
    """(first, last) step [h] the passage needs (departure to the arrival at 15 kn, with the
    step before and the step after, as read_forecast reads them) and the arrival [h]."""
    last_h = 3000.0 / SPEED_KN
    lo = STEPS_H[STEPS_H <= 0].max()
    hi = STEPS_H[STEPS_H >= last_h].min() if (STEPS_H >= last_h).any() else STEPS_H.max()
    return float(lo), float(hi), last_h


def bare_loop(path, lo_h, hi_h):
    """(a): open every message, decode those with a step in [lo_h, hi_h]."""
    import eccodes as ec

    t = time.perf_counter()
    n = 0
    with open(path, "rb") as f:
        while True:
            h = ec.codes_grib_new_from_file(f)
            if h is None:
                break
            if lo_h <= ec.codes_get_long(h, "forecastTime") <= hi_h:
                ec.codes_get_values(h)
                n += 1
            ec.codes_release(h)
    return time.perf_counter() - t, n


def run_child(cmd):
    """Wall time [s] and peak RSS [MB] of a child process that imports this checkout."""
    return _run_child(cmd, env={**os.environ, "PYTHONPATH": ROOT})


def route_with_forecast(route, grib, out):
    """(b): ``windcur route ... --forecast FILE`` and the same route with constant conditions,
    each in a fresh process: (wall with forecast, wall constant, peak RSS with forecast). The
    forecast run's CSV is left in ``out`` (its forecast_time column sets (a))."""
    common = [PY, "-m", "windcur", "route", route, "--speed", f"{SPEED_KN:g}", "--depart", DEPART,
              "--format", "csv"]
    constant, _ = run_child(common + ["--output", out + ".constant", "--wind", "10",
                                      "--wind-from", "60"])
    with_forecast, rss = run_child(common + ["--output", out, "--forecast", grib])
    return with_forecast, constant, rss


def sample_route(grib, lats, lons, n=100_000, repeat=3):
    """(d): sampling n points along the passage, times from the departure at 15 kn."""
    from windcur.forecast import bbox_of
    from windcur.io.forecast import read_forecast

    k = np.linspace(0.0, len(lats) - 1.0, n)
    lat = np.interp(k, np.arange(len(lats)), lats)
    lon = np.interp(k, np.arange(len(lons)), lons)
    t0 = np.datetime64(DEPART.rstrip("Z"), "s")
    when = t0 + np.round(k / (len(lats) - 1) * 3000.0 / SPEED_KN * 3600).astype("timedelta64[s]")
    fc = read_forecast(grib, bbox=bbox_of(lat, lon), times=(when[0], when[-1]))
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        s = fc.sample(lat, lon, when)
        best = min(best, time.perf_counter() - t)
    assert np.isfinite(s.wind_speed_ms).all()
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--keep", help="directory for the generated files (default: a temporary one)")
    ap.add_argument("--repeat", type=int, default=3, help="best of N for each timing")
    ap.add_argument("--packing", default="grid_simple",
                    help="eccodes packingType of the file (default grid_simple)")
    args = ap.parse_args()
    sys.path.insert(0, ROOT)
    work = args.keep or tempfile.mkdtemp(prefix="windcur-forecast-bench-")
    os.makedirs(work, exist_ok=True)
    grib = os.path.join(work, "global-0p5.grib2" if args.packing == "grid_simple" else
                        f"global-0p5-{args.packing}.grib2")
    route = os.path.join(work, "passage.csv")
    out = os.path.join(work, "out.csv")
    if not os.path.exists(grib):
        t = time.perf_counter()
        make_grib(grib, args.packing)
        print(f"wrote {grib}: {os.path.getsize(grib) / 1e6:.0f} MB in "
              f"{time.perf_counter() - t:.1f} s")
    lats, lons = make_route(route)
    bare_loop(grib, 0, STEPS_H[-1])  # warm the page cache

    # (b) first: its output says when the passage samples the forecast, which sets (a)
    b = None
    if _cli_has_forecast():
        b = min((route_with_forecast(route, grib, out) for _ in range(args.repeat)),
                key=lambda x: x[0])
        lo_h, hi_h = _sampled_steps(out)
    else:
        lo_h, hi_h, _ = passage_window()
    a, n = min(bare_loop(grib, lo_h, hi_h) for _ in range(args.repeat))
    print(f"(a) bare eccodes loop: {n} messages decoded (steps {lo_h:.0f}-{hi_h:.0f} h, the "
          f"passage with a step of margin each side) in {a:.2f} s")
    if b is None:
        print("(b) windcur route --forecast: not measured: this windcur has no --forecast")
    else:
        wall, constant, rss_b = b
        target = 1.5 * a + constant
        print(f"(b) windcur route --forecast: {wall:.2f} s, peak RSS {rss_b:.0f} MB; the same "
              f"route with constant conditions {constant:.2f} s; target <= 1.5 x (a) + "
              f"constant = {target:.2f} s: {'met' if wall <= target else 'NOT met'}")

    from windcur.forecast import bbox_of

    k = np.linspace(0, len(lats) - 1, 2000)
    box = bbox_of(np.interp(k, np.arange(len(lats)), lats),
                  np.interp(k, np.arange(len(lons)), lons))
    _, _, last_h = passage_window()
    start = np.datetime64(DEPART.rstrip("Z"), "s")
    end = start + np.timedelta64(int(last_h * 3600), "s")
    read_cmd = [PY, "-c", (
        "from windcur.io.forecast import read_forecast; "
        f"read_forecast({grib!r}, bbox={box!r}, times=({str(start)!r}, {str(end)!r}))")]
    c, rss_c = min(run_child(read_cmd) for _ in range(args.repeat))
    base, rss0 = min(run_child([PY, "-c", "import numpy, eccodes"]) for _ in range(args.repeat))
    print(f"(c) read_forecast in a fresh process: {c:.2f} s (of which the interpreter with numpy "
          f"and eccodes: {base:.2f} s), peak RSS {rss_c:.0f} MB (target <= 400; interpreter "
          f"{rss0:.0f} MB)")
    d = sample_route(grib, lats, lons)
    print(f"(d) sampling 10^5 segments once decoded: {d:.3f} s (target <= 0.5 s): "
          f"{'met' if d <= 0.5 else 'NOT met'}")


def _sampled_steps(path):
    """The forecast steps [h] around the times a route run sampled (its forecast_time column):
    the step at or before the first and the step at or after the last."""
    import csv

    with open(path) as f:
        times = [r["forecast_time"] for r in csv.DictReader(f)]
    t0 = np.datetime64(DEPART.rstrip("Z"), "m")
    hours = [(np.datetime64(t.rstrip("Z"), "m") - t0) / np.timedelta64(1, "h") for t in times]
    lo = STEPS_H[STEPS_H <= min(hours)].max()
    hi = STEPS_H[STEPS_H >= max(hours)].min() if (STEPS_H >= max(hours)).any() else STEPS_H[-1]
    return float(lo), float(hi)


def _cli_has_forecast():
    """Whether ``windcur route`` takes --forecast (the CLI integration)."""
    out = subprocess.run([PY, "-m", "windcur", "route", "--help"], capture_output=True,
                         text=True, check=False, env={**os.environ, "PYTHONPATH": ROOT})
    return "--forecast" in out.stdout


if __name__ == "__main__":
    main()
