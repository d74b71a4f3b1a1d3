"""Forecasts as a condition source of ``windcur route`` and ``windcur current``: a uniform field
reproduces the constant-wind run to the last printed digit, a hand-worked case of the time at
which a segment is sampled, the layering (route columns, schedule, forecast, command line), the
fallbacks and their warnings, waves per docs/method.md §7a, the inspect command, bad input.

GRIB files are written here with eccodes from its built-in samples; expected values are worked
out in the tests (pyproj for leg lengths, the formulas written out)."""

import csv
import io
import json
import math
import sys
from datetime import datetime, timezone

import numpy as np
import pytest

eccodes = pytest.importorskip("eccodes")

from conftest import error_lines, invoke
from forecast_files import grid_keys, write_grib

import windcur
from windcur.forecast import NotReadError
from windcur.io.forecast import read_forecast

KN = 1852.0 / 3600.0  # m/s per knot
T0 = datetime(2027, 3, 1, tzinfo=timezone.utc)
DEPART = "2027-03-01T00:00Z"
ROUTE = "sample_routes/gibraltar-anegada.csv"
#: 1° over the North Atlantic, 10N-45N, 80W-1W (the sample route with a margin)
ATLANTIC = grid_keys(45.0, 280.0, 10.0, 359.0, 80, 36)
H10 = ("heightAboveGround", 10)


def uniform(grid, steps, **fields):
    """Messages of uniform fields: name -> value (or a function of the step [h]) for 10u, 10v,
    shww, mpww, wvdir, swh, perpw, dirpw, ucurr, vcurr."""
    codes = {"u": (165, H10), "v": (166, H10), "shww": ((10, 0, 5), ("surface", 1)),
             "mpww": ((10, 0, 6), ("surface", 1)), "wvdir": ((10, 0, 4), ("surface", 1)),
             "swh": ((10, 0, 3), ("surface", 1)), "perpw": ((10, 0, 11), ("surface", 1)),
             "dirpw": ((10, 0, 10), ("surface", 1)), "ucurr": ((10, 1, 2), ("surface", 1)),
             "vcurr": ((10, 1, 3), ("surface", 1))}
    shape = (grid["Nj"], grid["Ni"])
    out = []
    for step in steps:
        for name, value in fields.items():
            v = value(step) if callable(value) else value
            param, level = codes[name]
            out.append({"param": param, "level": level, "grid": grid, "step": step,
                        "values": np.full(shape, float(v))})
    return out


def rows(text):
    return list(csv.DictReader(io.StringIO(text)))


@pytest.fixture(params=["at once", "block by block"])
def both_walks(request, monkeypatch):
    """The forecast walk both ways: every segment under every state in one evaluation (short
    passages), or block by block (long ones; windcur.passage.WALK_TABLE_MAX)."""
    if request.param == "block by block":
        monkeypatch.setattr("windcur.passage.WALK_TABLE_MAX", 0)
    return request.param


@pytest.mark.usefixtures("both_walks")
def test_uniform_field_reproduces_the_constant_wind_run(tmp_path):
    """u = -9, v = -12 m/s: 15 m/s from atan2(9, 12) = 36.87°, exact in GRIB and float32."""
    path = tmp_path / "uniform.grib2"
    write_grib(path, uniform(ATLANTIC, range(0, 301, 6), u=-9.0, v=-12.0))
    frm = repr(float(np.degrees(np.arctan2(9.0, 12.0))))
    a = invoke("route", ROUTE, "--speed", "15", "--depart", DEPART, "--forecast", path,
               "--format", "csv")
    b = invoke("route", ROUTE, "--speed", "15", "--depart", DEPART, "--wind", "15",
               "--wind-from", frm, "--format", "csv")
    assert a.exit_code == 0 and b.exit_code == 0, a.stderr + b.stderr
    ra, rb = rows(a.stdout), rows(b.stdout)
    assert len(ra) == len(rb) == 59
    for x, y in zip(ra, rb):
        assert {k: x[k] for k in y} == y  # every column of the constant run, digit for digit
        assert x["wind_source"] == "forecast"
    assert a.stderr == b.stderr  # the same warnings (calibration, latitude)
    assert set(ra[0]) - set(rb[0]) == {"wind_source", "forecast_time", "wave_from_deg"}


@pytest.mark.usefixtures("both_walks")
def test_the_time_a_segment_is_sampled_hand_worked(tmp_path):
    """Due north along 40°W at 10 kn, no wind, a forecast current setting north with a drift
    growing in time, c(t) = 1 + 0.25 t [kn, t in h], hourly steps: SOG = 10 + c.

    The rule (plan's Notes, windcur.walk.walk_forward): each hour between two steps is a state
    sailed at the SOG of the forecast at the middle of the hour, 10 + c(k - 0.5) = 10.875 +
    0.25 k in hour k; the ship is walked to a segment's midpoint hour by hour and, in the walk,
    goes on to the segment's end at the SOG of the midpoint's hour. The forecast is sampled at
    the midpoint, and the segment's own SOG (the output) is that of the sample. Segment 1
    (59.7789 nm): its first 29.8895 nm take hour 1 at 11.125 kn (11.125 nm), hour 2 at 11.375 kn
    (11.375 nm) and 7.3895 nm of hour 3 at 11.625 kn: the midpoint at 2.6357 h, where c = 1.6589
    and the SOG 11.6589 kn; in the walk the segment ends at 59.7789 / 11.625 = 5.1423 h. Segment 2
    from there: its midpoint at 7.5168 h."""
    path = tmp_path / "current.grib2"
    grid = grid_keys(30.0, 310.0, 15.0, 330.0, 21, 16)
    write_grib(path, uniform(grid, range(25), ucurr=0.0,
                             vcurr=lambda h: (1.0 + 0.25 * h) * KN))
    route = windcur.Route.from_points([20.0, 21.0, 22.0], [-40.0, -40.0, -40.0],
                                      names=["A", "B", "C"])
    from pyproj import Geod

    g = Geod(ellps="WGS84")
    dists = [g.inv(-40, 20, -40, 21)[2] / 1852.0, g.inv(-40, 21, -40, 22)[2] / 1852.0]

    def c(t):
        return 1.0 + 0.25 * t

    t, t_mid, sog = 0.0, [], []
    for d in dists:  # the walk, written out
        s_, half, k = t, d / 2.0, math.floor(t) + 1  # hour k runs from k - 1 to k
        while True:
            v = 10.0 + c(k - 0.5)
            if half <= v * (k - s_):
                s_ += half / v
                break
            half -= v * (k - s_)
            s_, k = float(k), k + 1
        t_mid.append(s_)
        sog.append(10.0 + c(s_))
        t += d / v  # the walk goes on at the midpoint's state
    assert t_mid == pytest.approx([2.63565, 7.51679], abs=1e-5)
    p = windcur.plan(route, windcur.Ship(10.0, depart=T0),
                     windcur.Conditions(wind_speed_ms=0.0, wind_from_deg=0.0),
                     forecast=read_forecast(path), max_leg_nm=100)
    s = p.segments
    got = (s.forecast_time - np.datetime64("2027-03-01T00:00", "s")) / np.timedelta64(1, "h")
    assert got == pytest.approx(t_mid, abs=0.5 / 3600)  # forecast_time is kept to the second
    # the currents are packed in 24 bits: 1e-7 kn
    assert s.current_drift_kn == pytest.approx([c(x) for x in t_mid], abs=1e-6)
    assert s.sog_kn == pytest.approx(sog, abs=1e-6)
    assert p.summary.time_corrected_h == pytest.approx(sum(d / v for d, v in zip(dists, sog)),
                                                       abs=1e-6)
    assert [s.wind_source_name(i) for i in range(2)] == ["command-line", "command-line"]


@pytest.mark.usefixtures("both_walks")
def test_layering_route_columns_then_schedule_then_forecast(tmp_path):
    path = tmp_path / "uniform.grib2"
    write_grib(path, uniform(ATLANTIC, range(0, 301, 6), u=-9.0, v=-12.0))
    route = tmp_path / "route.csv"
    with open(ROUTE) as f:
        lines = f.read().splitlines()
    route.write_text("\n".join([lines[0] + ",wind_speed_ms,wind_from_deg"]
                               + [lines[1] + ",20,90"] + [ln + ",," for ln in lines[2:]]) + "\n")
    sched = tmp_path / "sched.csv"
    sched.write_text("leg,wind_speed_ms,wind_from_deg\n1,,\n4,18,100\n6,,\n")
    r = invoke("route", route, "--speed", "15", "--depart", DEPART, "--forecast", path,
               "--schedule", sched, "--wind", "5", "--wind-from", "0", "--format", "csv")
    assert r.exit_code == 0, r.stderr
    by_leg = {}
    for row in rows(r.stdout):
        by_leg.setdefault(int(row["leg"]), set()).add((row["wind_source"], row["wind_speed_ms"]))
    assert by_leg[1] == {("route", "20.00")}
    assert by_leg[4] == by_leg[5] == {("schedule", "18.00")}
    assert by_leg[2] == by_leg[3] == by_leg[6] == {("forecast", "15.00")}


@pytest.mark.usefixtures("both_walks")
def test_after_the_last_step_falls_to_the_command_line_with_a_warning(tmp_path):
    path = tmp_path / "short.grib2"
    write_grib(path, uniform(ATLANTIC, range(0, 121, 6), u=-9.0, v=-12.0))  # 5 days
    r = invoke("route", ROUTE, "--speed", "15", "--depart", DEPART, "--forecast", path,
               "--wind", "10", "--wind-from", "60", "--format", "csv")
    assert r.exit_code == 0, r.stderr
    got = rows(r.stdout)
    late = [x for x in got if x["wind_source"] == "command-line"]
    assert late and all(x["forecast_time"] > "2027-03-06T00:00Z" for x in late)
    assert all(x["wind_speed_ms"] == "10.00" for x in late)
    legs = sorted({int(x["leg"]) for x in late})
    text = f"legs {legs[0]}-11" if legs[0] < 11 else "leg 11"
    assert (f"Warning: {ROUTE}: {text}: after the forecast's last step 2027-03-06T00:00Z: "
            "command-line wind used") in r.stderr.splitlines()


def test_nothing_to_fall_to_is_one_error_naming_the_leg_and_the_coverage(tmp_path):
    path = tmp_path / "short.grib2"
    write_grib(path, uniform(ATLANTIC, range(0, 121, 6), u=-9.0, v=-12.0))
    r = invoke("route", ROUTE, "--speed", "15", "--depart", DEPART, "--forecast", path)
    assert r.exit_code == 1 and r.stdout == ""
    (line,) = error_lines(r)
    assert line.startswith(f"Error: {ROUTE}: leg 7 (")
    assert " on 2027-03-06T" in line and "is after the forecast's last step 2027-03-06T00:00Z" \
        in line
    assert ("no other source gives the wind (the forecast covers 10.00N-45.00N 80.00W-1.00W "
            "from 2027-03-01T00:00Z to 2027-03-06T00:00Z)") in line
    assert r.stderr.count("\n") == 1  # that line and nothing else


@pytest.mark.usefixtures("both_walks")
def test_outside_the_area_and_masked_cells(tmp_path):
    north = grid_keys(45.0, 280.0, 30.0, 359.0, 80, 16)  # only north of 30N
    path = tmp_path / "north.grib2"
    write_grib(path, uniform(north, range(0, 301, 6), u=-9.0, v=-12.0))
    r = invoke("route", ROUTE, "--speed", "15", "--depart", DEPART, "--forecast", path,
               "--wind", "10", "--wind-from", "60", "--format", "csv")
    assert r.exit_code == 0
    assert any(ln.endswith(": outside the forecast's area 30.00N-45.00N 80.00W-1.00W: "
                           "command-line wind used") for ln in r.stderr.splitlines())
    # masked: the wind-sea height missing west of 50W
    _la, lo = np.meshgrid(np.linspace(45, 10, 36), 280 + np.arange(80), indexing="ij")
    msgs = uniform(ATLANTIC, range(0, 301, 6), u=-9.0, v=-12.0)
    for step in range(0, 301, 6):
        h = np.where(lo < 310, np.nan, 1.5)
        msgs.append({"param": (10, 0, 5), "level": ("surface", 1), "grid": ATLANTIC,
                     "step": step, "values": h})
    write_grib(tmp_path / "masked.grib2", msgs)
    r = invoke("route", ROUTE, "--speed", "15", "--depart", DEPART, "--forecast",
               tmp_path / "masked.grib2", "--format", "csv")
    assert r.exit_code == 0
    assert any(ln.endswith(": on masked cells of the forecast (no data there): no waves from "
                           "another source: the wave current from the calibration")
               for ln in r.stderr.splitlines())
    got = rows(r.stdout)
    assert {x["wave_current_source"] for x in got} == {"empirical-eq16", "paper-calibration"}


def _one_segment_plan(path, frm_wind=90.0):
    route = windcur.Route.from_points([30.0, 30.0], [-40.0, -41.0], names=["A", "B"])
    return windcur.plan(route, windcur.Ship(12.0, depart=T0), forecast=read_forecast(path),
                        max_leg_nm=100)


def test_wind_sea_waves_eq15_with_hs_over_root_two(tmp_path):
    path = tmp_path / "waves.grib2"
    write_grib(path, uniform(ATLANTIC, range(0, 49, 6), u=-15.0, v=0.0, shww=2.0, mpww=6.0,
                             wvdir=90.0))
    p = _one_segment_plan(path)
    s = p.segments
    assert s.wave_current_source(0) == "stokes-eq15"
    assert p.flags(0) == ["hs-equivalent-height"]  # (30N: gamma from Fig. 1, not held)
    # eq. 15 (corrected) with H = 2/√2 m, T = 6 s, averaged over the 8 m draught, written out
    g = 9.80665
    lam = g * 36 / (2 * math.pi)  # 56.2 m
    h = 2 / math.sqrt(2)
    v0 = (math.pi * h / lam) ** 2 * math.sqrt(g * lam / (2 * math.pi))
    mean = v0 * lam / (4 * math.pi * 8) * (1 - math.exp(-4 * math.pi * 8 / lam))
    assert float(s.wave_current_kn[0]) == pytest.approx(mean / KN, rel=1e-6)
    assert float(s.wave_height_m[0]) == pytest.approx(2.0)
    assert float(s.wave_from_deg[0]) == pytest.approx(90.0, abs=1e-4)


def test_total_sea_and_peak_period_flagged(tmp_path):
    path = tmp_path / "total.grib2"
    write_grib(path, uniform(ATLANTIC, range(0, 49, 6), u=-15.0, v=0.0, swh=2.0, perpw=9.0,
                             dirpw=90.0))
    p = _one_segment_plan(path)
    assert p.flags(0) == ["total-sea", "hs-equivalent-height", "peak-period"]


def test_the_wave_current_runs_along_the_waves(tmp_path):
    """Waves from 120° under a wind from 090°: the wave part turns by 30° and the total is the
    vector sum, worked out from the downwind case (same Ekman part, same wave speed)."""
    common = {"u": -15.0, "v": 0.0, "shww": 2.0, "mpww": 6.0}
    write_grib(tmp_path / "a.grib2", uniform(ATLANTIC, range(0, 49, 6), wvdir=90.0, **common))
    write_grib(tmp_path / "b.grib2", uniform(ATLANTIC, range(0, 49, 6), wvdir=120.0, **common))
    a, b = (_one_segment_plan(tmp_path / f).segments for f in ("a.grib2", "b.grib2"))
    vw = float(a.wave_current_kn[0])
    assert float(b.wave_current_kn[0]) == pytest.approx(vw, rel=1e-12)

    def vec(speed, to_deg):
        return np.array([speed * math.sin(math.radians(to_deg)),
                         speed * math.cos(math.radians(to_deg))])

    ekman = vec(float(a.drift_kn[0]), float(a.set_deg[0])) - vec(vw, 270.0)  # waves downwind
    want = ekman + vec(vw, 300.0)  # waves from 120 go to 300
    # the wave direction is interpolated as float32 unit vectors: 2.1e-5° (see the sampling
    # tests), 3.7e-7 rad of the wave part
    assert float(b.drift_kn[0]) == pytest.approx(float(np.hypot(*want)), abs=vw * 4e-7)
    assert float(b.set_deg[0]) == pytest.approx(math.degrees(math.atan2(*want)) % 360, abs=1e-4)


@pytest.mark.usefixtures("both_walks")
def test_a_passage_longer_than_the_window_read_is_read_again(tmp_path):
    """A 3 kn head current: 600 nm at 10 kn take 86 h, not the 66 h first read."""
    path = tmp_path / "head.grib2"
    grid = grid_keys(40.0, 310.0, 15.0, 330.0, 21, 26)
    write_grib(path, uniform(grid, range(0, 121, 3), ucurr=0.0, vcurr=-3.0 * KN))
    route = windcur.Route.from_points([20.0, 30.0], [-40.0, -40.0], names=["A", "B"])
    ship = windcur.Ship(10.0, depart=T0)
    cond = windcur.Conditions(wind_speed_ms=0.0, wind_from_deg=0.0)
    from windcur.passage import forecast_window

    bbox, times = forecast_window(route, ship)
    with pytest.raises(NotReadError):
        windcur.plan(route, ship, cond, forecast=read_forecast(path, bbox=bbox, times=times))
    csv_path = tmp_path / "route.csv"
    csv_path.write_text("name,lat,lon\nA,20,-40\nB,30,-40\n")
    r = invoke("route", csv_path, "--speed", "10", "--depart", DEPART, "--forecast", path,
               "--wind", "0", "--wind-from", "0", "--format", "csv")
    assert r.exit_code == 0 and "Error" not in r.stderr
    last = rows(r.stdout)[-1]
    assert last["forecast_time"] > "2027-03-04T06:00Z" and last["sog_kn"] == "7.0000"


def test_bad_forecasts_are_one_error_line(tmp_path, monkeypatch):
    good = tmp_path / "good.grib2"
    write_grib(good, uniform(ATLANTIC, range(0, 301, 6), u=-9.0, v=-12.0))
    data = good.read_bytes()
    cut = tmp_path / "cut.grib2"
    cut.write_bytes(data[: len(data) // 2 + 7])
    t2m = tmp_path / "t2m.grib2"
    write_grib(t2m, [{"param": 167, "level": ("heightAboveGround", 2), "grid": ATLANTIC,
                      "values": np.full((36, 80), 280.0)}])
    pacific = tmp_path / "pacific.grib2"
    write_grib(pacific, uniform(grid_keys(40.0, 150.0, 10.0, 200.0, 51, 31), range(0, 301, 6),
                                u=-9.0, v=-12.0))
    cases = [
        (cut, "is truncated: GRIB message"),
        (t2m, ("has no parameter windcur uses (10 m wind, waves, surface current): found 2t at "
               "heightAboveGround 2")),
        (pacific, "is outside the forecast's area 10.00N-40.00N 150.00E-160.00W"),
    ]
    for path, text in cases:
        r = invoke("route", ROUTE, "--speed", "15", "--depart", DEPART, "--forecast", path)
        assert r.exit_code == 1, (path, r.stderr)
        (line,) = error_lines(r)
        assert text in line and r.stdout == "", line
        assert "Traceback" not in r.stderr
    r = invoke("route", ROUTE, "--speed", "15", "--forecast", good)
    assert r.exit_code == 2 and "--forecast needs --depart" in r.stderr
    monkeypatch.setitem(sys.modules, "eccodes", None)
    r = invoke("route", ROUTE, "--speed", "15", "--depart", DEPART, "--forecast", good)
    assert r.exit_code == 2
    assert error_lines(r) == [("Error: reading GRIB files needs eccodes: install "
                               "windcur[forecast]")]


def test_netcdf_with_unknown_units_is_one_error_line(tmp_path):
    netCDF4 = pytest.importorskip("netCDF4")
    path = tmp_path / "bad.nc"
    with netCDF4.Dataset(path, "w") as ds:
        for name, n in (("time", 1), ("latitude", 2), ("longitude", 2)):
            ds.createDimension(name, n)
        t = ds.createVariable("time", "f8", ("time",))
        t.units = "hours since 2027-03-01"
        t[:] = [0]
        for name, vals, units in (("latitude", [10, 45], "degrees_north"),
                                  ("longitude", [-80, -1], "degrees_east")):
            v = ds.createVariable(name, "f8", (name,))
            v.units = units
            v[:] = vals
        u = ds.createVariable("u10", "f4", ("time", "latitude", "longitude"))
        u.units = "furlongs per fortnight"
        u[:] = 1.0
    r = invoke("route", ROUTE, "--speed", "15", "--depart", DEPART, "--forecast", path)
    assert r.exit_code == 1
    assert error_lines(r) == [(f"Error: {path}: field 'u10': has units 'furlongs per "
                               "fortnight', which windcur cannot convert: expected m s-1, knots, "
                               "cm s-1 or km h-1")]


def test_the_sample_forecast_drives_the_sample_route():
    r = invoke("route", ROUTE, "--speed", "15", "--depart", DEPART, "--forecast",
               "sample_routes/forecasts/gibraltar-anegada.grib2", "--format", "json")
    assert r.exit_code == 0, r.stderr
    segs = json.loads(r.stdout)["segments"]
    assert {s["wind_source"] for s in segs} == {"forecast"}
    assert all(s["wave_current_source"] == "stokes-eq15" for s in segs)
    assert all("hs-equivalent-height" in s["flags"] for s in segs)


def test_forecast_command_describes_and_refuses(tmp_path):
    r = invoke("forecast", "sample_routes/forecasts/gibraltar-anegada.grib2")
    assert r.exit_code == 0
    lines = r.stdout.splitlines()
    assert lines[0] == ("sample_routes/forecasts/gibraltar-anegada.grib2: GRIB2, 245 messages, "
                        "245 with parameters windcur reads")
    assert lines[1].startswith("  wind_u_ms      10u (paramId 165; discipline 0, category 2, "
                               "number 2; heightAboveGround 10): used")
    assert lines[-2:] == ["For a route run:",
                          "  no surface current: no background current unless one is given"]
    r = invoke("forecast", "sample_routes/forecasts/gibraltar-anegada.grib2", "--format", "json")
    d = json.loads(r.stdout)
    assert [p["shortName"] for p in d["parameters"]] == ["10u", "10v", "shww", "mpww", "mdww"]
    assert d["parameters"][0]["steps"] == 49 and d["parameters"][0]["step_h"] == [6.0]
    text = tmp_path / "notes.grib"
    text.write_text("not a forecast\n")
    r = invoke("forecast", text)
    assert r.exit_code == 1 and len(error_lines(r)) == 1 and r.stdout == ""


def test_current_from_a_forecast(tmp_path):
    path = tmp_path / "uniform.grib2"
    write_grib(path, uniform(ATLANTIC, range(0, 49, 6), u=-9.0, v=-12.0, ucurr=0.5 * KN,
                             vcurr=0.0))
    frm = repr(float(np.degrees(np.arctan2(9.0, 12.0))))
    a = invoke("current", "--forecast", path, "--lat", "25N", "--lon", "40W", "--time",
               "2027-03-01T09:00Z", "--format", "json")
    b = invoke("current", "--lat", "25N", "--wind", "15", "--wind-from", frm, "--format", "json")
    assert a.exit_code == 0 and b.exit_code == 0, a.stderr
    ra, rb = json.loads(a.stdout), json.loads(b.stdout)
    for key in ("wind_speed_ms", "wind_from_deg", "speed_kn", "set_deg", "flags"):
        assert ra[key] == rb[key], key
    f = ra["forecast"]
    assert f["sources"] == {"wind": "forecast"} and f["time"] == "2027-03-01T09:00Z"
    assert (f["current_set_deg"], f["current_drift_kn"]) == (90.0, 0.5)
    # the total: the wind current plus 0.5 kn toward 090, written out
    east = rb["speed_kn"] * math.sin(math.radians(rb["set_deg"])) + 0.5
    north = rb["speed_kn"] * math.cos(math.radians(rb["set_deg"]))
    assert f["total_drift_kn"] == pytest.approx(math.hypot(east, north), abs=2e-4)
    r = invoke("current", "--forecast", path, "--lat", "25N", "--lon", "40W", "--time",
               "2027-04-01T00:00Z")
    assert r.exit_code == 1 and "after the forecast's last step 2027-03-03T00:00Z" in r.stderr
    r = invoke("current", "--forecast", path, "--lat", "25N")
    assert r.exit_code == 2 and "--forecast needs --lon and --time" in r.stderr


def test_forecast_help_imports_no_heavy_module():
    from test_startup import HEAVY, _imported

    for args in (["forecast", "--help"], ["route", "--help"], ["current", "--help"]):
        names, out = _imported(args)
        assert "--format" in out or "FILE" in out
        assert not names & set(HEAVY) and "eccodes" not in names and "netCDF4" not in names


def test_readme_forecast_block_is_what_the_command_prints(monkeypatch):
    """The README's Forecasts section: its command, run on a pretend terminal 132 columns wide,
    prints every line of the README's block, in order (the block leaves legs out at '...')."""
    import re
    import shlex
    from pathlib import Path

    from conftest import pretend_terminal

    root = Path(__file__).resolve().parents[1]
    text = root.joinpath("README.md").read_text(encoding="utf-8")
    section = text[text.index("## Forecasts"):]
    command = re.search(r"windcur (route [^\n]*\\\n[^\n]*)", section).group(1)
    args = shlex.split(command.replace("\\\n", " "))
    block = re.search(r"```text\n(.*?)```", section, re.DOTALL).group(1)
    shown = [ln.rstrip() for ln in block.splitlines() if ln.strip() and ln != "..."]
    monkeypatch.chdir(root)
    r = invoke(*args, terminal=pretend_terminal(132))
    assert r.exit_code == 0 and r.stderr == ""
    printed = [ln.rstrip() for ln in re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", r.stdout).splitlines()]
    k = 0
    for line in shown:
        while k < len(printed) and printed[k] != line:
            k += 1
        assert k < len(printed), f"README line not printed (in order): {line!r}"
        k += 1


@pytest.mark.usefixtures("both_walks")
def test_a_timed_schedule_over_the_forecast(tmp_path):
    """A timed schedule row from 2027-03-05T00:00Z on overrides the forecast from then on; the
    row before it gives nothing, so the forecast is used until then."""
    path = tmp_path / "uniform.grib2"
    write_grib(path, uniform(ATLANTIC, range(0, 301, 6), u=-9.0, v=-12.0))
    sched = tmp_path / "sched.csv"
    sched.write_text("time,wind_speed_ms,wind_from_deg\n2027-03-01T00:00Z,,\n"
                     "2027-03-05T00:00Z,20,90\n")
    r = invoke("route", ROUTE, "--speed", "15", "--depart", DEPART, "--forecast", path,
               "--schedule", sched, "--format", "csv")
    assert r.exit_code == 0, r.stderr
    for row in rows(r.stdout):
        if row["forecast_time"] < "2027-03-04T22:00Z":
            assert (row["wind_source"], row["wind_speed_ms"]) == ("forecast", "15.00")
        elif row["forecast_time"] > "2027-03-05T02:00Z":
            assert (row["wind_source"], row["wind_speed_ms"]) == ("schedule", "20.00")


def test_an_ensemble_plans_with_its_control_member(tmp_path):
    msgs = []
    for member, u in ((0, -9.0), (1, -3.0)):
        for m in uniform(ATLANTIC, range(0, 301, 6), u=u, v=-12.0):
            msgs.append({**m, "member": member})
    write_grib(tmp_path / "ens.grib2", msgs)
    route = windcur.read_route(ROUTE)
    p = windcur.plan(route, windcur.Ship(15, depart=T0),
                     forecast=read_forecast(tmp_path / "ens.grib2"))
    assert float(p.segments.wind_speed_ms[0]) == pytest.approx(15.0)  # member 0: -9, -12
    assert any("an ensemble of 2 members: member 0 used" in w for w in p.warnings)


def test_a_forecast_wind_above_50_m_s_is_refused_where_it_is_used(tmp_path):
    """docs/method.md §7d: winds above 50 m/s are outside the method, from a forecast too; a
    route whose wind comes from its own columns does not use the forecast's."""
    path = tmp_path / "storm.grib2"
    write_grib(path, uniform(ATLANTIC, range(0, 301, 6), u=-30.36, v=-40.48))  # 50.6 m/s
    r = invoke("route", ROUTE, "--speed", "15", "--depart", DEPART, "--forecast", path)
    assert r.exit_code == 1
    (line,) = error_lines(r)
    head, on, tail = line.partition(" on 2027-03-01T00:")
    assert on
    assert head == (f"Error: {path}: field 'wind_speed_ms': leg 1 (Gibraltar Strait → Strait W "
                    "exit (Spartel-Trafalgar)) at 35.94N 5.98W")  # its midpoint, ~8 nm out
    assert tail[2:] == ("Z: the forecast's wind speed is 50.6 m/s: expected a wind speed from 0 "
                        "to 50 m/s (stronger winds are outside the method)")
    route = tmp_path / "route.csv"
    with open(ROUTE) as f:
        lines = f.read().splitlines()
    route.write_text("\n".join([lines[0] + ",wind_speed_ms,wind_from_deg"]
                               + [ln + ",12,80" for ln in lines[1:]]) + "\n")
    r = invoke("route", route, "--speed", "15", "--depart", DEPART, "--forecast", path)
    assert r.exit_code == 0, r.stderr
    r = invoke("current", "--forecast", path, "--lat", "30", "--lon", "-30", "--time",
               "2027-03-03T00:00Z")
    assert r.exit_code == 1
    assert error_lines(r) == [
        (f"Error: {path}: field 'wind_speed_ms': at 30.00N 30.00W on 2027-03-03T00:00Z: the "
        "forecast's wind speed is 50.6 m/s: expected a wind speed from 0 to 50 m/s (stronger "
        "winds are outside the method)")]


@pytest.mark.parametrize("fields,said", [
    ({"shww": -2.0, "mpww": 6.0}, ("the forecast's wave height is -2 m: expected a wave height "
                                  "from 0 to 30 m")),
    ({"shww": 2.0, "mpww": 0.2}, ("the forecast's wave period is 0.2 s: expected a wave period "
                                 "from 0.5 to 30 s")),
    ({"shww": 2.0, "mpww": 40.0}, ("the forecast's wave period is 40 s: expected a wave period "
                                  "from 0.5 to 30 s")),
    ({"shww": 0.0, "mpww": 0.0}, None),  # a calm sea: its period is not looked at
    ({"ucurr": 13.0, "vcurr": 0.0}, ("the forecast's current is 25.27 kn: expected a drift "
                                    "from 0 to 20 kn")),
])
def test_forecast_values_beyond_any_sea_state(tmp_path, fields, said):
    path = tmp_path / "sea.grib2"
    write_grib(path, uniform(ATLANTIC, range(0, 301, 6), u=-5.0, v=-5.0, **fields))
    for command in (("route", ROUTE, "--speed", "15", "--depart", DEPART, "--forecast", path),
                    ("current", "--forecast", path, "--lat", "30", "--lon", "-30", "--time",
                     "2027-03-03T00:00Z")):
        r = invoke(*command)
        if said is None:
            assert r.exit_code == 0, r.stderr
            continue
        assert r.exit_code == 1
        (line,) = error_lines(r)
        assert line.startswith(f"Error: {path}: field ") and line.endswith(said)
