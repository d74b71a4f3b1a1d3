"""The forecast walk: every segment under every forecast state at once, or block by block.

Run by hand:  python benchmarks/walk.py [--repeat 3]

A forecast of wind varying in space and time (Forecast.from_arrays, 0.5° over the North
Atlantic, every 3 h for 10 days) drives the README passage (Gibraltar - Anegada, 3229 nm, 15 kn)
split into 50 to 2000 segments. For each split it times windcur.plan(...) both ways, best of
--repeat: the table (every segment under every state in force, in one vectorised evaluation)
and the blocks (walk.walk_forward asking for blocks of segments, about one evaluation a forecast
step), and checks that the two give the same ETA. plan() takes the table while segments x
states <= passage.WALK_TABLE_MAX; the target: the way plan() takes is the faster (or within
10 %) at every split.
"""

import argparse
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

import windcur
from windcur import passage

ROOT = Path(__file__).resolve().parent.parent


def forecast():
    lat = np.arange(10.0, 45.01, 0.5)
    lon = np.arange(-70.0, 0.01, 0.5)
    hours = np.arange(0, 241, 3)
    t = np.datetime64("2027-03-01T00:00", "s") + hours.astype("timedelta64[h]")
    ph = np.radians(lon[None, None, :] * 4.0 + 6.0 * hours[:, None, None])
    speed = 9.0 + 3.0 * np.sin(ph) * np.cos(np.radians(lat[None, :, None]))
    frm = np.radians(60.0 + 30.0 * np.cos(ph + np.radians(lat[None, :, None])))
    return windcur.Forecast.from_arrays(t, lat, lon, wind_u_ms=-speed * np.sin(frm),
                                        wind_v_ms=-speed * np.cos(frm))


def best(f, repeat):
    out = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        result = f()
        out = min(out, time.perf_counter() - t)
    return out, result


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    route = windcur.read_route(ROOT / "sample_routes" / "gibraltar-anegada.csv")
    ship = windcur.Ship(15.0, depart=datetime(2027, 3, 1, tzinfo=timezone.utc))
    fc = forecast()
    limit = passage.WALK_TABLE_MAX
    ok = True
    print(f"passage.WALK_TABLE_MAX = {limit}")
    for max_leg in (60.0, 20.0, 8.0, 4.0, 2.4, 1.6):
        times = {}
        for way, cap in (("table", 10 ** 12), ("blocks", 0)):
            passage.WALK_TABLE_MAX = cap
            times[way] = best(lambda m=max_leg: windcur.plan(route, ship, forecast=fc,
                                                             max_leg_nm=m), args.repeat)
        passage.WALK_TABLE_MAX = limit
        n = len(times["table"][1].segments.leg)
        states = len(fc.fields["wind_u_ms"].time_s) + 1
        eta = [times[w][1].summary.time_corrected_h for w in ("table", "blocks")]
        assert abs(eta[0] - eta[1]) < 1e-9, eta
        taken = "table" if n * states <= limit else "blocks"
        other = "blocks" if taken == "table" else "table"
        met = times[taken][0] <= 1.1 * times[other][0]
        ok &= met
        print(f"{n:5d} segments x {states} states = {n * states:7d}: table "
              f"{times['table'][0]:.3f} s, blocks {times['blocks'][0]:.3f} s; plan() takes the "
              f"{taken}: {'met' if met else 'NOT met'}")
    print("target (the way taken is the faster, within 10 %): " + ("met" if ok else "NOT met"))


if __name__ == "__main__":
    main()
