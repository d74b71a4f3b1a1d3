"""Reading GRIB 1 and GRIB 2 forecasts written here with eccodes from its built-in samples:
parameters by paramId or discipline/category/number, NCEP and WAVEWATCH III conventions, grids
(0-360, -180-180, across the antimeridian, both scan orders), masked cells, several files, the
time window and the crop, bad input.

Expected values come from a bare eccodes read of the same file (``codes_get_values``) and a
bilinear interpolation written out in the test."""

import os

import numpy as np
import pytest

eccodes = pytest.importorskip("eccodes")

from forecast_files import bare_values, grid_keys, write_grib

from windcur.errors import InputError, MissingDependencyError
from windcur.forecast import NoData
from windcur.io.forecast import describe_forecast, read_forecast

T0 = np.datetime64("2027-03-01T00:00", "s")
H10 = ("heightAboveGround", 10)
SFC = ("surface", 0)


def field(lat, lon, step, k=0.0):
    """A smooth test field [m/s] on nodes (lat, lon in degrees), varying with the step [h]."""
    return 5.0 + 3.0 * np.cos(np.radians(lat)) * np.sin(np.radians(lon + 7 * step)) + k


def nodes(g):
    """Node latitudes and longitudes (scan order) of a grid_keys() grid."""
    ni, nj = g["Ni"], g["Nj"]
    lat = np.linspace(g["latitudeOfFirstGridPointInDegrees"],
                      g["latitudeOfLastGridPointInDegrees"], nj)
    di = g["iDirectionIncrementInDegrees"] * (-1 if g["iScansNegatively"] else 1)
    lon = g["longitudeOfFirstGridPointInDegrees"] + di * np.arange(ni)
    return np.meshgrid(lat, lon, indexing="ij")


def wind_messages(g, steps=(0, 6, 12), edition=2, params=(165, 166), level=H10, **extra):
    la, lo = nodes(g)
    out = []
    for s in steps:
        for k, p in enumerate(params):
            out.append(dict(param=p, level=level, grid=g, values=field(la, lo, s, k), step=s,
                            **extra))
    return out


def bilinear(values, lat1, dlat, lon1, dlon, lat, lon):
    """Bilinear interpolation written out: values (nj, ni) in scan order, rows from lat1 by
    dlat (signed), columns from lon1 by dlon; lon taken modulo 360 from lon1."""
    y = (lat - lat1) / dlat
    x = ((lon - lon1) % 360.0) / dlon
    j, i = int(np.floor(y)), int(np.floor(x))
    fy, fx = y - j, x - i
    ni = values.shape[1]
    i1 = (i + 1) % ni
    return ((1 - fy) * (1 - fx) * values[j, i] + (1 - fy) * fx * values[j, i1]
            + fy * (1 - fx) * values[j + 1, i] + fy * fx * values[j + 1, i1])


@pytest.fixture
def global_grid():
    return grid_keys(90.0, 0.0, -90.0, 358.0, 180, 91)  # 2°, 0-360, rows north to south


@pytest.mark.parametrize("edition,level", [(2, H10), (1, SFC)])
def test_ecmwf_10u_10v_sampled_against_a_bare_eccodes_read(tmp_path, global_grid, edition, level):
    path = tmp_path / f"wind.grib{edition}"
    write_grib(path, wind_messages(global_grid, edition=edition, level=level), edition=edition)
    fc = read_forecast(path)
    assert set(fc.fields) == {"wind_u_ms", "wind_v_ms"}
    assert fc.fields["wind_u_ms"].provenance["shortName"] == "10u"
    u6, keys = bare_values(path, 2)  # 10u at step 6
    v12, _ = bare_values(path, 5)  # 10v at step 12
    assert keys["shortName"] == "10u" and keys["validityTime"] == 600
    u6 = u6.reshape(91, 180)
    v12 = v12.reshape(91, 180)
    lat, lon = 47.3, -5.7  # between nodes, west of 0° (354.3° on the grid)
    su = fc.sample(lat, lon, T0 + np.timedelta64(6, "h"))
    want = bilinear(u6, 90.0, -2.0, 0.0, 2.0, lat, lon)
    assert float(su.wind_u_ms) == pytest.approx(want, rel=2 ** -23)  # float32 storage
    sv = fc.sample(lat, lon, T0 + np.timedelta64(12, "h"))
    assert float(sv.wind_v_ms) == pytest.approx(bilinear(v12, 90.0, -2.0, 0.0, 2.0, lat, lon),
                                                rel=2 ** -23)
    # halfway between steps 6 and 12: the mean of the two bilinear values
    u12 = bare_values(path, 4)[0].reshape(91, 180)
    mid = fc.sample(lat, lon, T0 + np.timedelta64(9, "h"))
    want = 0.5 * (bilinear(u6, 90, -2, 0, 2, lat, lon) + bilinear(u12, 90, -2, 0, 2, lat, lon))
    assert float(mid.wind_u_ms) == pytest.approx(want, rel=2 ** -22)


def test_grib1_and_grib2_of_the_same_numbers_agree(tmp_path, global_grid):
    write_grib(tmp_path / "a.grib2", wind_messages(global_grid, level=H10), edition=2)
    write_grib(tmp_path / "a.grib1", wind_messages(global_grid, level=SFC, edition=1), edition=1)
    a = read_forecast(tmp_path / "a.grib2").sample([10.0, -33.3], [181.0, 15.5],
                                                   T0 + np.timedelta64(4, "h"))
    b = read_forecast(tmp_path / "a.grib1").sample([10.0, -33.3], [181.0, 15.5],
                                                   T0 + np.timedelta64(4, "h"))
    # both packed with 24 bits over a range of 6 m/s: 6 / 2**24 = 3.6e-7 m/s
    assert a.wind_u_ms == pytest.approx(b.wind_u_ms, abs=1e-6)


def test_minus_180_to_180_grid_gives_the_numbers_of_the_0_to_360_grid(tmp_path):
    a = grid_keys(60.0, 0.0, 0.0, 357.5, 144, 25)
    b = grid_keys(60.0, -180.0, 0.0, 177.5, 144, 25)
    write_grib(tmp_path / "a.grib2", wind_messages(a, steps=(0,)))
    write_grib(tmp_path / "b.grib2", wind_messages(b, steps=(0,)))
    pts = (np.array([30.1, 45.0, 12.0, 59.0]), np.array([-179.0, 0.3, 179.9, -2.4]))
    sa = read_forecast(tmp_path / "a.grib2").sample(*pts, T0)
    sb = read_forecast(tmp_path / "b.grib2").sample(*pts, T0)
    assert (sa.no_data["wind"] == 0).all()
    assert sa.wind_u_ms == pytest.approx(sb.wind_u_ms, abs=1e-6)


def test_regional_grid_across_the_antimeridian(tmp_path):
    g = grid_keys(-10.0, 170.0, -40.0, -170.0, 21, 16)  # 170E..170W by 1°, 2° rows
    write_grib(tmp_path / "pac.grib2", wind_messages(g, steps=(0,)))
    fc = read_forecast(tmp_path / "pac.grib2")
    grid = fc.fields["wind_u_ms"].grid
    assert (grid.lon0_deg, grid.nlon, grid.wraps) == (170.0, 21, False)
    vals = bare_values(tmp_path / "pac.grib2", 0)[0].reshape(16, 21)
    s = fc.sample([-25.5, -25.5, -25.5], [179.5, -179.5, 168.0], T0)
    assert s.wind_u_ms[0] == pytest.approx(bilinear(vals, -10, -2, 170, 1, -25.5, 179.5),
                                           rel=2 ** -23)
    assert s.wind_u_ms[1] == pytest.approx(bilinear(vals, -10, -2, 170, 1, -25.5, -179.5),
                                           rel=2 ** -23)
    assert s.no_data["wind"][2] == NoData.OUTSIDE_AREA
    assert fc.area_text() == "40.00S-10.00S 170.00E-170.00W"


def test_both_scan_orders_give_the_same_numbers(tmp_path):
    north_first = grid_keys(50.0, -30.0, 20.0, 0.0, 31, 16)
    south_first = grid_keys(20.0, -30.0, 50.0, 0.0, 31, 16)
    east_first = grid_keys(50.0, 0.0, 20.0, -30.0, 31, 16, i_negative=True)
    paths = []
    for name, g in (("n", north_first), ("s", south_first), ("e", east_first)):
        paths.append(tmp_path / f"{name}.grib2")
        write_grib(paths[-1], wind_messages(g, steps=(0,)))
    pts = (np.array([21.3, 35.0, 49.9]), np.array([-29.1, -14.2, -0.5]))
    got = [read_forecast(p).sample(*pts, T0).wind_u_ms for p in paths]
    assert got[0] == pytest.approx(got[1], abs=1e-6)
    assert got[0] == pytest.approx(got[2], abs=1e-6)
    d = describe_forecast(paths[1])["parameters"][0]["grid"]
    assert d["scan"] == "rows south to north, columns west to east"
    assert describe_forecast(paths[2])["parameters"][0]["grid"]["scan"] == \
        "rows north to south, columns east to west"


def test_masked_cells_are_missing_data(tmp_path):
    g = grid_keys(10.0, 0.0, 0.0, 10.0, 11, 11)
    la, lo = nodes(g)
    h = 1.0 + 0.1 * la + 0.01 * lo
    h[:3, :3] = np.nan  # rows 10N-8N, columns 0-2E are land
    write_grib(tmp_path / "w.grib2", [{"param": (10, 0, 3), "level": ("surface", 1), "grid": g,
                                           "values": h, "centre": 7}])
    bare, keys = bare_values(tmp_path / "w.grib2")
    assert keys["bitmapPresent"] == 1 and (bare == keys["missingValue"]).sum() == 9
    fc = read_forecast(tmp_path / "w.grib2")
    s = fc.sample([9.0, 7.5, 2.0], [1.0, 2.5, 5.0], T0)
    assert np.isnan(s.wave_height_m[0]) and s.no_data["wave_height"][0] == NoData.MASKED
    # (7.5N, 2.5E): corners (8,2) masked, (8,3), (7,2), (7,3) valid with weight 1/4 each
    assert s.wave_height_m[1] == pytest.approx((h[2, 3] + h[3, 2] + h[3, 3]) / 3, rel=1e-6)
    assert s.wave_height_m[2] == pytest.approx(1.0 + 0.1 * 2 + 0.01 * 5, rel=1e-6)
    assert describe_forecast(tmp_path / "w.grib2")["parameters"][0]["masked_share"] == \
        round(9 / 121, 4)


def ncep_messages(g, steps=(0, 3)):
    """NCEP GFS + GFS-Wave style: UGRD/VGRD at 10 m, HTSGW, WVHGT, WVPER, WVDIR, PERPW, DIRPW,
    UOGRD/VOGRD at two depths; discipline/category/number, centre kwbc."""
    la, lo = nodes(g)
    out = []
    for s in steps:
        def m(param, level, values, s=s):
            return {"param": param, "level": level, "grid": g, "values": values, "step": s,
                    "centre": 7}
        out += [m((0, 2, 2), H10, field(la, lo, s)), m((0, 2, 3), H10, field(la, lo, s, 1)),
                m((10, 0, 3), ("surface", 1), 2.5 + 0 * la),  # HTSGW (total)
                m((10, 0, 5), ("surface", 1), 1.5 + 0 * la),  # WVHGT (wind sea)
                m((10, 0, 6), ("surface", 1), 5.0 + 0 * la),  # WVPER
                m((10, 0, 4), ("surface", 1), 60.0 + 0 * la),  # WVDIR
                m((10, 0, 11), ("surface", 1), 11.0 + 0 * la),  # PERPW (peak, total)
                m((10, 0, 10), ("surface", 1), 300.0 + 0 * la),  # DIRPW
                m((10, 1, 2), ("depthBelowSea", 15), 0.9 + 0 * la),
                m((10, 1, 2), ("depthBelowSea", 5), 0.3 + 0 * la),
                m((10, 1, 3), ("depthBelowSea", 5), -0.3 + 0 * la),
                m((10, 1, 3), ("depthBelowSea", 15), -0.9 + 0 * la)]
    return out


def test_ncep_wind_waves_and_currents(tmp_path):
    g = grid_keys(40.0, 300.0, 10.0, 340.0, 41, 31)
    path = tmp_path / "gfs.grib2"
    write_grib(path, ncep_messages(g))
    fc = read_forecast(path)
    s = fc.sample(25.0, -40.0, T0 + np.timedelta64(1, "h"))
    # the wind-sea partition, preferred to the total sea (docs/method.md §7a)
    assert float(s.wave_height_m) == pytest.approx(1.5)
    assert float(s.wave_period_s) == pytest.approx(5.0)
    assert float(s.wave_from_deg) == pytest.approx(60.0, abs=1e-4)
    assert (s.wave_sea, s.wave_period_kind, s.wave_direction_sea) == ("wind-sea", "mean",
                                                                      "wind-sea")
    # the shallowest current (5 m): u = 0.3, v = -0.3 -> to 135°, 0.4243 m/s
    assert float(s.current_set_deg) == pytest.approx(135.0)
    assert float(s.current_drift_kn) == pytest.approx(np.hypot(0.3, 0.3) * 3600 / 1852, rel=1e-6)
    assert fc.fields["current_u_ms"].provenance["level"] == "depthBelowSea 5"
    d = describe_forecast(path)
    used = {(p["name"], p["shortName"]): p["used"] for p in d["parameters"]}
    assert used[("wave_height_m", "shww")] and not used[("wave_height_m", "swh")]
    assert used[("wave_period_s", "mpww")] and not used[("wave_period_s", "perpw")]
    notes = [p["note"] for p in d["parameters"] if p["shortName"] == "swh"]
    assert notes == ["not used: the wave height comes from shww"]
    assert d["missing"] == []


def test_total_sea_and_peak_period_are_flagged(tmp_path):
    g = grid_keys(40.0, 300.0, 10.0, 340.0, 41, 31)
    keep = [m for m in ncep_messages(g) if m["param"] in ((10, 0, 3), (10, 0, 11), (10, 0, 10))]
    write_grib(tmp_path / "total.grib2", keep)
    s = read_forecast(tmp_path / "total.grib2").sample(25.0, -40.0, T0)
    assert (float(s.wave_height_m), float(s.wave_period_s)) == pytest.approx((2.5, 11.0))
    assert (s.wave_sea, s.wave_period_kind) == ("total-sea", "peak")
    missing = describe_forecast(tmp_path / "total.grib2")["missing"]
    assert "no 10 m wind: the wind will come from the route, a schedule or the values given " \
           "for the whole route" in missing
    assert "no wind-sea partition: the total sea is used (flagged total-sea)" in missing
    assert "no mean wave period: the peak period is used in eq. 15 (flagged peak-period)" \
        in missing


def test_wavewatch_wind_at_the_surface_and_speed_direction(tmp_path):
    g = grid_keys(40.0, 300.0, 10.0, 340.0, 41, 31)
    la, _lo = nodes(g)
    def m(number, value):
        return {"param": (0, 2, number), "level": ("surface", 1), "grid": g,
                "values": value + 0 * la, "centre": 7}

    ws, wd, u, v = m(1, 10.0), m(0, 90.0), m(2, -3.0), m(3, -4.0)
    write_grib(tmp_path / "ww3.grib2", [ws, wd, u, v])
    s = read_forecast(tmp_path / "ww3.grib2").sample(20.0, -40.0, T0)
    assert float(s.wind_speed_ms) == pytest.approx(5.0)  # u/v preferred to ws/wdir
    write_grib(tmp_path / "sd.grib2", [ws, wd])
    fc = read_forecast(tmp_path / "sd.grib2")
    s = fc.sample(20.0, -40.0, T0)
    assert float(s.wind_speed_ms) == pytest.approx(10.0, rel=1e-6)
    assert float(s.wind_from_deg) == pytest.approx(90.0, abs=1e-4)
    assert float(s.wind_u_ms) == pytest.approx(-10.0, rel=1e-6)  # from the east: blows west


def test_upper_air_wind_is_not_the_10_m_wind(tmp_path):
    g = grid_keys(40.0, 300.0, 10.0, 340.0, 41, 31)
    write_grib(tmp_path / "500.grib2", wind_messages(g, steps=(0,), params=((0, 2, 2), (0, 2, 3)),
                                                     level=("isobaricInhPa", 500)))
    with pytest.raises(InputError, match=r"has no parameter windcur uses \(10 m wind, waves, "
                                         r"surface current\) \(u at isobaricInhPa 500 is not at "
                                         "a level windcur uses: the wind at 10 m or the "
                                         r"surface, .*\): found u at isobaricInhPa 500"):
        read_forecast(tmp_path / "500.grib2")
    # a 10 m wind that is a statistic (template 8, e.g. a 6-hour mean) is no field at a time
    import eccodes as ec

    path = tmp_path / "mean.grib2"
    write_grib(path, wind_messages(g, steps=(0,)))
    data = bytearray()
    with open(path, "rb") as f:
        while (h := ec.codes_grib_new_from_file(f)) is not None:
            ec.codes_set(h, "productDefinitionTemplateNumber", 8)
            data += ec.codes_get_message(h)
            ec.codes_release(h)
    path.write_bytes(bytes(data))
    with pytest.raises(InputError, match=r"10u is not a field at a point in time: product "
                                         "template 8, a statistic"):
        read_forecast(path)


def test_grib1_ncep_currents_from_the_wmo_table(tmp_path):
    g = grid_keys(40.0, 300.0, 10.0, 340.0, 41, 31)
    la, _ = nodes(g)
    write_grib(tmp_path / "cur.grib1", [
        {"param": ("table", 2, 49), "level": SFC, "grid": g, "values": 0.5 + 0 * la, "centre": 7},
        {"param": ("table", 2, 50), "level": SFC, "grid": g, "values": 0.0 * la, "centre": 7}],
        edition=1)
    s = read_forecast(tmp_path / "cur.grib1").sample(20.0, -40.0, T0)
    assert float(s.current_set_deg) == pytest.approx(90.0)


def test_one_file_per_step_is_one_file_with_all_steps(tmp_path, global_grid):
    msgs = wind_messages(global_grid, steps=(0, 6, 12))
    write_grib(tmp_path / "all.grib2", msgs)
    per_step = []
    for k in range(3):
        per_step.append(tmp_path / f"f{k:03d}.grib2")
        write_grib(per_step[-1], msgs[2 * k:2 * k + 2])
    pts = (np.array([10.0, 20.0, -40.0]), np.array([5.0, 200.0, 300.0]))
    when = T0 + np.array([1, 7, 11]).astype("timedelta64[h]")
    a = read_forecast(tmp_path / "all.grib2").sample(*pts, when)
    b = read_forecast(per_step[::-1]).sample(*pts, when)  # any order of the files
    assert np.array_equal(a.wind_u_ms, b.wind_u_ms)


def test_wind_and_waves_from_two_files_and_duplicates_first_wins(tmp_path, global_grid):
    la, _lo = nodes(global_grid)
    write_grib(tmp_path / "wind.grib2", wind_messages(global_grid, steps=(0, 6)))
    write_grib(tmp_path / "wind_b.grib2", [dict(m, values=m["values"] + 100) for m in
                                           wind_messages(global_grid, steps=(6, 12))])
    write_grib(tmp_path / "waves.grib2", [{"param": 140229, "level": SFC, "grid": global_grid,
                                               "values": 2.0 + 0 * la, "step": s} for s in (0, 6)])
    fc = read_forecast([tmp_path / "wind.grib2", tmp_path / "wind_b.grib2",
                        tmp_path / "waves.grib2"])
    assert {"wind_u_ms", "wave_height_m"} <= set(fc.fields)
    assert fc.fields["wind_u_ms"].time_s.size == 3
    at6 = fc.sample(0.0, 0.0, T0 + np.timedelta64(6, "h"))
    assert float(at6.wind_u_ms) < 50  # step 6 from the first file
    at12 = fc.sample(0.0, 0.0, T0 + np.timedelta64(12, "h"))
    assert float(at12.wind_u_ms) > 50  # step 12 only in the second
    dup = [w for w in fc.warnings if "also in" in w]
    assert dup == [(f"{tmp_path / 'wind_b.grib2'}: 2 fields (10u, 10v) at valid times also in "
                    f"{tmp_path / 'wind.grib2'}: the first file's used")]


def test_ensemble_members(tmp_path, global_grid):
    msgs = []
    for member in (0, 1, 2):
        msgs += [dict(m, values=m["values"] + member) for m in
                 wind_messages(global_grid, steps=(0,), member=member)]
    write_grib(tmp_path / "ens.grib2", msgs)
    fc = read_forecast(tmp_path / "ens.grib2")
    assert fc.members.tolist() == [0, 1, 2]
    s = fc.sample(10.0, 10.0, T0)
    assert s.wind_u_ms.shape == (3,)
    assert np.diff(s.wind_u_ms) == pytest.approx([1.0, 1.0], abs=1e-5)


def test_only_the_steps_and_the_area_needed_are_decoded(tmp_path, global_grid):
    path = tmp_path / "long.grib2"
    write_grib(path, wind_messages(global_grid, steps=range(0, 49, 6)))
    start, end = T0 + np.timedelta64(9, "h"), T0 + np.timedelta64(20, "h")
    fc = read_forecast(path, bbox=(-20.0, 30.0, 10.0, 50.0), times=(start, end))
    f = fc.fields["wind_u_ms"]
    # steps 12 and 18 inside, 6 before and 24 after as margin
    assert (f.time_s - f.time_s[0]).tolist() == [0, 6 * 3600, 12 * 3600, 18 * 3600]
    assert f.times[0] == T0 + np.timedelta64(6, "h")
    assert f.values.dtype == np.float32
    # rows 28N-52N, columns 22W-12E: the box and one 2° cell each side
    assert (f.grid.lat0_deg, f.grid.north_deg, f.grid.lon0_deg, f.grid.east_deg) == \
        (28.0, 52.0, -22.0, 12.0)
    full = read_forecast(path)
    pts = (np.array([31.0, 49.0]), np.array([-19.0, 9.0]))
    when = T0 + np.timedelta64(15, "h")
    # the same nodes; positions are found from another first column (rounding only)
    assert fc.sample(*pts, when).wind_u_ms == pytest.approx(full.sample(*pts, when).wind_u_ms,
                                                            rel=1e-12)
    s = fc.sample([40.0, 40.0], [100.0, 0.0], [when, T0 + np.timedelta64(40, "h")])
    assert s.no_data["wind"].tolist() == [NoData.NOT_DECODED, NoData.NOT_DECODED]
    assert fc.range_text() == "2027-03-01T00:00Z to 2027-03-03T00:00Z"


def test_bad_input_is_one_line_naming_the_file(tmp_path, global_grid, capfd):
    good = tmp_path / "good.grib2"
    write_grib(good, wind_messages(global_grid, steps=(0,)))
    data = good.read_bytes()
    cut = tmp_path / "cut.grib2"
    cut.write_bytes(data[: len(data) * 3 // 4])
    with pytest.raises(InputError) as e:
        read_forecast(cut)
    assert str(e.value) == (f"{cut}: is truncated: GRIB message 2 ends before its declared "
                            "length: expected complete GRIB messages")
    assert capfd.readouterr().err == ""  # eccodes' own log lines are kept out of the terminal
    t2m = tmp_path / "t2m.grib2"
    write_grib(t2m, [{"param": 167, "level": ("heightAboveGround", 2), "grid": global_grid,
                          "values": np.full((91, 180), 280.0)}])
    with pytest.raises(InputError, match=r"t2m.grib2: has no parameter windcur uses \(10 m wind, "
                                         r"waves, surface current\): found 2t at "
                                         r"heightAboveGround 2$"):
        read_forecast(t2m)
    text = tmp_path / "route.grib"
    text.write_text("name,lat,lon\nA,1,2\n")
    with pytest.raises(InputError, match=r"route.grib: is not a GRIB or NetCDF file \(it starts "
                                         r"with 'name,lat'\)"):
        read_forecast(text)
    empty = tmp_path / "empty.grib2"
    empty.write_bytes(b"")
    with pytest.raises(InputError, match="empty.grib2: is empty"):
        read_forecast(empty)
    with pytest.raises(InputError, match="nothing.grib2: cannot be read: no such file"):
        read_forecast(tmp_path / "nothing.grib2")
    for err in (e.value,):
        assert "\n" not in str(err)


def test_outside_the_times_asked_for(tmp_path, global_grid):
    path = tmp_path / "w.grib2"
    write_grib(path, wind_messages(global_grid, steps=(0, 6)))
    # a window after the last step still reads the last step (the margin), which then says why
    fc = read_forecast(path, times=(T0 + np.timedelta64(30, "h"), T0 + np.timedelta64(40, "h")))
    s = fc.sample(0.0, 0.0, T0 + np.timedelta64(30, "h"))
    assert s.no_data["wind"] == NoData.AFTER_LAST_STEP
    assert s.why("wind", s.no_data["wind"]) == "after the forecast's last step 2027-03-01T06:00Z"


def test_without_eccodes_the_extra_is_named(tmp_path, global_grid, monkeypatch):
    path = tmp_path / "w.grib2"
    write_grib(path, wind_messages(global_grid, steps=(0,)))
    monkeypatch.setitem(__import__("sys").modules, "eccodes", None)
    with pytest.raises(MissingDependencyError, match=r"install windcur\[forecast\]"):
        read_forecast(path)


def test_format_is_told_by_content_not_name(tmp_path, global_grid):
    path = tmp_path / "forecast.nc"  # a GRIB file with a NetCDF name
    write_grib(path, wind_messages(global_grid, steps=(0,)))
    assert set(read_forecast(path).fields) == {"wind_u_ms", "wind_v_ms"}
    described = describe_forecast(os.fspath(path))
    assert described["files"][0]["format"] == "GRIB2"
