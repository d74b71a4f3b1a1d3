"""windcur.forecast: grids, sampling (bilinear in space, linear in time, vectors by components),
masked corners, reasons for no data, antimeridian and 0° meridian, ensembles.

Expected values are worked by hand in the comments or computed here independently of the
sampling code (plain formulas on the grid nodes)."""

from datetime import datetime, timezone

import numpy as np
import pytest

from windcur.forecast import (
    Forecast,
    Grid,
    NoData,
    bbox_of,
    cf_times,
    grid_from_axes,
    select_times,
    unit_factor,
)

T0 = np.datetime64("2027-03-01T00:00", "s")
HOURS = np.array([0, 6, 12, 24])
TIMES = T0 + HOURS.astype("timedelta64[h]")


def linear(lat, lon, hours):
    """A field linear in latitude, longitude and time, exact in float32 on the grids below
    (multiples of 1/8)."""
    return 2.0 * lat + 0.25 * lon + 0.5 * hours - 30.0


def _grid(lat, lon, hours=HOURS):
    t, y, x = np.meshgrid(hours, lat, lon, indexing="ij")
    return t, y, x


def test_linear_field_is_sampled_exactly():
    """Bilinear in space and linear in time reproduce a field linear in all three to rounding:
    the stored values are exact in float32 and the interpolation runs in float64."""
    lat = np.arange(10.0, 40.5, 0.5)[::-1]  # north to south, as most GRIB files
    lon = np.arange(-70.0, -9.5, 0.5)
    t, y, x = _grid(lat, lon)
    fc = Forecast.from_arrays(TIMES, lat, lon, wind_u_ms=linear(y, x, t),
                              wind_v_ms=np.zeros_like(t))
    rng = np.random.default_rng(7)
    n = 5000
    la, lo = rng.uniform(10, 40, n), rng.uniform(-70, -10, n)
    sec = rng.integers(0, 24 * 3600, n)
    s = fc.sample(la, lo, T0 + sec.astype("timedelta64[s]"))
    want = linear(la, lo, sec / 3600.0)
    assert np.all(s.no_data["wind"] == NoData.OK)
    assert np.max(np.abs(s.wind_u_ms - want)) < 1e-9


def test_posix_seconds_datetime64_and_datetime_agree():
    lat, lon = np.array([0.0, 10.0]), np.array([0.0, 10.0])
    t, y, x = _grid(lat, lon)
    fc = Forecast.from_arrays(TIMES, lat, lon, wave_height_m=linear(y, x, t) + 40)
    when = datetime(2027, 3, 1, 3, 0, tzinfo=timezone.utc)
    a = fc.sample(5.0, 5.0, when).wave_height_m
    b = fc.sample(5.0, 5.0, np.datetime64("2027-03-01T03:00")).wave_height_m
    c = fc.sample(5.0, 5.0, when.timestamp()).wave_height_m
    # 2*5 + 0.25*5 + 0.5*3 - 30 + 40 = 22.75
    assert a == b == c == pytest.approx(22.75, abs=1e-12)
    assert np.shape(a) == ()


def test_shapes_scalar_one_and_many_points_agree():
    lat, lon = np.array([0.0, 10.0]), np.array([0.0, 10.0])
    t, y, x = _grid(lat, lon)
    fc = Forecast.from_arrays(TIMES, lat, lon, wave_height_m=linear(y, x, t) + 40)
    one = fc.sample(2.0, 3.0, T0).wave_height_m
    arr1 = fc.sample([2.0], [3.0], T0).wave_height_m
    many = fc.sample([2.0, 2.0, 2.0], [3.0, 3.0, 3.0], T0).wave_height_m
    assert np.shape(arr1) == (1,) and np.shape(many) == (3,)
    assert one == arr1[0] == many[1]


def test_vectors_are_interpolated_by_components_not_angles():
    """Wind from 350° on one side, from 010° on the other, same speed: halfway the components
    give a wind from 000° (an average of angles would give 180°), slower (cos 10°)."""
    lat = np.array([0.0, 0.0 + 1.0])
    lon = np.array([20.0, 21.0])
    speed = 10.0
    u = np.empty((1, 2, 2))
    v = np.empty((1, 2, 2))
    for j, frm in enumerate((350.0, 10.0)):  # west column from 350, east column from 010
        u[:, :, j] = -speed * np.sin(np.radians(frm))
        v[:, :, j] = -speed * np.cos(np.radians(frm))
    fc = Forecast.from_arrays(TIMES[:1], lat, lon, wind_u_ms=u, wind_v_ms=v)
    s = fc.sample(0.5, 20.5, TIMES[0])
    assert float(s.wind_from_deg) % 360 == pytest.approx(0.0, abs=1e-9)
    assert float(s.wind_speed_ms) == pytest.approx(speed * np.cos(np.radians(10.0)), rel=1e-6)


def test_wave_direction_as_unit_vectors():
    """Waves from 340° and from 020° (equal weights): the mean of unit vectors is from 000°."""
    lat = np.array([0.0, 1.0])
    lon = np.array([0.0, 1.0])
    d = np.empty((1, 2, 2))
    d[:, :, 0], d[:, :, 1] = 340.0, 20.0
    fc = Forecast.from_arrays(TIMES[:1], lat, lon, wave_from_deg=d)
    # the corners' unit vectors are computed in float32: an angle of up to 2π rad carries
    # 2π * 2**-24 rad = 2.1e-5 deg of rounding, twice that through sin and cos
    tol = 5e-5
    s = fc.sample(0.5, 0.5, TIMES[0])
    assert (float(s.wave_from_deg) + 180) % 360 - 180 == pytest.approx(0.0, abs=tol)
    s = fc.sample(0.5, 0.25, TIMES[0])  # 3/4 of the weight on 340, 1/4 on 020
    e = 0.75 * np.sin(np.radians(340)) + 0.25 * np.sin(np.radians(20))
    n = 0.75 * np.cos(np.radians(340)) + 0.25 * np.cos(np.radians(20))
    assert float(s.wave_from_deg) == pytest.approx(np.degrees(np.arctan2(e, n)) % 360, abs=tol)


def test_current_set_is_where_the_water_goes():
    lat, lon = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    ones = np.ones((1, 2, 2))
    # u = +1 m/s (east), v = 0: the water goes to 090°, at 1 m/s = 1.943844 kn
    fc = Forecast.from_arrays(TIMES[:1], lat, lon, current_u_ms=ones, current_v_ms=0 * ones)
    s = fc.sample(0.5, 0.5, TIMES[0])
    assert float(s.current_set_deg) == pytest.approx(90.0)
    assert float(s.current_drift_kn) == pytest.approx(3600 / 1852, rel=1e-12)


def test_a_masked_corner_is_left_out_and_the_weights_renormalised():
    lat, lon = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    h = np.array([[[1.0, 2.0], [3.0, np.nan]]])  # rows south->north: (0,0)=1 (0,1)=2 (1,0)=3
    fc = Forecast.from_arrays(TIMES[:1], lat, lon, wave_height_m=h)
    # at (0.25, 0.25): weights 0.5625, 0.1875 (east), 0.1875 (north), 0.0625 (masked)
    # renormalised: (0.5625*1 + 0.1875*2 + 0.1875*3) / 0.9375 = 1.5 / 0.9375 = 1.6
    s = fc.sample(0.25, 0.25, TIMES[0])
    assert float(s.wave_height_m) == pytest.approx(1.6, abs=1e-12)
    assert s.no_data["wave_height"] == NoData.OK


def test_no_valid_corner_means_no_data():
    lat, lon = np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0, 2.0])
    h = np.ones((1, 3, 3))
    h[0, 1:, 1:] = np.nan  # the cell (1..2, 1..2) has all four corners masked
    fc = Forecast.from_arrays(TIMES[:1], lat, lon, wave_height_m=h)
    s = fc.sample([1.5, 0.5], [1.5, 0.5], TIMES[0])
    assert np.isnan(s.wave_height_m[0]) and s.no_data["wave_height"][0] == NoData.MASKED
    assert s.wave_height_m[1] == 1.0 and s.no_data["wave_height"][1] == NoData.OK
    assert "masked" in s.why("wave_height", s.no_data["wave_height"][0])


def test_a_vector_corner_missing_one_component_is_left_out_of_both():
    lat, lon = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    u = np.array([[[1.0, 1.0], [1.0, 100.0]]])
    v = np.array([[[0.0, 0.0], [0.0, np.nan]]])
    fc = Forecast.from_arrays(TIMES[:1], lat, lon, wind_u_ms=u, wind_v_ms=v)
    s = fc.sample(0.5, 0.5, TIMES[0])
    assert float(s.wind_u_ms) == pytest.approx(1.0)  # the 100 at the NE corner is not used


def test_reasons_outside_area_before_and_after():
    lat, lon = np.array([10.0, 20.0]), np.array([-30.0, -20.0])
    fc = Forecast.from_arrays(TIMES, lat, lon, wind_u_ms=np.ones((4, 2, 2)),
                              wind_v_ms=np.ones((4, 2, 2)))
    s = fc.sample([15, 25, 15, 15], [-25, -25, -25, -25],
                  [TIMES[1], TIMES[1], T0 - np.timedelta64(1, "h"),
                   TIMES[-1] + np.timedelta64(1, "s")])
    assert s.no_data["wind"].tolist() == [NoData.OK, NoData.OUTSIDE_AREA,
                                          NoData.BEFORE_FIRST_STEP, NoData.AFTER_LAST_STEP]
    assert np.isnan(s.wind_speed_ms[1:]).all()
    assert s.why("wind", NoData.AFTER_LAST_STEP) == \
        "after the forecast's last step 2027-03-02T00:00Z"
    assert s.why("wind", NoData.BEFORE_FIRST_STEP) == \
        "before the forecast's first step 2027-03-01T00:00Z"
    assert s.why("wind", NoData.OUTSIDE_AREA) == \
        "outside the forecast's area 10.00N-20.00N 30.00W-20.00W"
    assert s.no_data["wave_height"].tolist() == [NoData.NOT_IN_FORECAST] * 4
    # the last step itself and the grid's edges are inside
    edge = fc.sample([10.0, 20.0], [-30.0, -20.0], TIMES[-1])
    assert edge.no_data["wind"].tolist() == [NoData.OK, NoData.OK]


def test_global_grid_wraps_across_0_and_the_antimeridian():
    """A global 0-360 grid: between 359° and 0° (the 0° meridian), and at ±180°, the
    columns wrap: a point takes the two neighbouring columns, whatever the sign of its
    longitude."""
    lat = np.array([-10.0, 10.0])
    lon = np.arange(0.0, 360.0, 1.0)
    val = np.broadcast_to(lon, (1, 2, 360)).astype(float)  # value = node longitude 0..359
    fc = Forecast.from_arrays(TIMES[:1], lat, lon, wave_height_m=val)
    assert fc.fields["wave_height_m"].grid.wraps
    s = fc.sample([0.0, 0.0, 0.0, 0.0], [-0.25, 359.75, 180.0, -179.5], TIMES[0])
    # -0.25 = 359.75 lies between column 359 (value 359) and column 0 (value 0), 3/4 of the
    # way to column 0: 0.25 * 359 = 89.75; at -179.5 = 180.5 between 180 and 181
    assert s.wave_height_m.tolist() == pytest.approx([0.25 * 359, 0.25 * 359, 180.0, 180.5],
                                                     abs=1e-12)
    assert (s.no_data["wave_height"] == NoData.OK).all()


def test_minus_180_to_180_and_0_to_360_grids_give_the_same_numbers():
    lat = np.array([30.0, 31.0, 32.0])
    lon_a = np.arange(-180.0, 180.0, 2.0)
    lon_b = np.mod(lon_a, 360.0)
    order_b = np.argsort(lon_b)
    t, y, x = _grid(lat, lon_a, HOURS[:2])
    vals = np.sin(np.radians(x)) * y + t
    fa = Forecast.from_arrays(TIMES[:2], lat, lon_a, wave_height_m=vals)
    fb = Forecast.from_arrays(TIMES[:2], lat, lon_b[order_b], wave_height_m=vals[:, :, order_b])
    pts = np.array([-179.0, -1.0, 0.5, 179.9, 359.0, 181.0])
    sa = fa.sample(31.3, pts, TIMES[0] + np.timedelta64(2, "h")).wave_height_m
    sb = fb.sample(31.3, pts, TIMES[0] + np.timedelta64(2, "h")).wave_height_m
    assert sa == pytest.approx(sb, abs=1e-12)  # the longitudes differ by 360 in rounding only
    assert np.isfinite(sa).all()


def test_regional_grid_across_the_antimeridian():
    lat = np.array([-30.0, -20.0])
    lon = np.array([170.0, 175.0, 180.0, -175.0, -170.0])  # written as the file has them
    g, _rows, _cols = grid_from_axes(lat, lon)
    assert not g.wraps and g.nlon == 5 and g.lon0_deg == 170.0 and g.dlon_deg == 5.0
    val = np.broadcast_to(np.arange(5.0), (1, 2, 5))  # column index
    fc = Forecast.from_arrays(TIMES[:1], lat, lon, wave_height_m=val)
    s = fc.sample(-25.0, [177.5, -177.5, 182.5, 169.0, -169.0], TIMES[0])
    assert s.wave_height_m[:3].tolist() == pytest.approx([1.5, 2.5, 2.5])
    assert s.no_data["wave_height"].tolist() == [0, 0, 0, NoData.OUTSIDE_AREA,
                                                 NoData.OUTSIDE_AREA]
    assert fc.area_text() == "30.00S-20.00S 170.00E-170.00W"


def test_rows_north_to_south_and_south_to_north_agree():
    lat = np.arange(0.0, 5.0)
    lon = np.arange(0.0, 5.0)
    _t, y, x = _grid(lat, lon, HOURS[:1])
    vals = y * 10 + x
    fa = Forecast.from_arrays(TIMES[:1], lat, lon, wave_height_m=vals)
    fb = Forecast.from_arrays(TIMES[:1], lat[::-1], lon, wave_height_m=vals[:, ::-1])
    fc = Forecast.from_arrays(TIMES[:1], lat, lon[::-1], wave_height_m=vals[:, :, ::-1])
    p = (np.array([0.5, 3.25]), np.array([1.75, 4.0]))
    a = fa.sample(*p, TIMES[0]).wave_height_m
    assert a.tolist() == pytest.approx([5 + 1.75, 32.5 + 4])
    assert np.array_equal(a, fb.sample(*p, TIMES[0]).wave_height_m)
    assert np.array_equal(a, fc.sample(*p, TIMES[0]).wave_height_m)


def test_speed_and_direction_become_u_and_v():
    lat, lon = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    fc = Forecast.from_arrays(TIMES[:1], lat, lon, wind_speed_ms=np.full((1, 2, 2), 12.0),
                              wind_from_deg=np.full((1, 2, 2), 45.0))
    s = fc.sample(0.5, 0.5, TIMES[0])
    # wind from 045 at 12 m/s: u = v = -12 sin 45 = -8.485281
    assert float(s.wind_u_ms) == pytest.approx(-12 * np.sqrt(0.5), abs=1e-5)
    assert float(s.wind_from_deg) == pytest.approx(45.0, abs=1e-4)
    assert "converted" in fc.fields["wind_u_ms"].provenance


def test_ensemble_members():
    lat, lon = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    h = np.stack([np.full((1, 2, 2), 1.0 + k) for k in range(3)])
    fc = Forecast.from_arrays(TIMES[:1], lat, lon, member=[0, 1, 2], wave_height_m=h)
    all_members = fc.sample([0.5, 0.2], [0.5, 0.2], TIMES[0])
    assert all_members.wave_height_m.shape == (3, 2)
    assert all_members.wave_height_m[:, 0].tolist() == [1.0, 2.0, 3.0]
    one = fc.sample([0.5, 0.2], [0.5, 0.2], TIMES[0], member=2)
    assert one.wave_height_m.tolist() == [3.0, 3.0]
    assert fc.select_member(1).sample(0.5, 0.5, TIMES[0]).wave_height_m == 2.0
    with pytest.raises(ValueError, match="no ensemble member 7"):
        fc.sample(0.5, 0.5, TIMES[0], member=7)


def test_single_step_forecast_has_data_only_at_its_time():
    lat, lon = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    fc = Forecast.from_arrays(TIMES[1:2], lat, lon, wave_height_m=np.ones((1, 2, 2)))
    s = fc.sample(0.5, 0.5, [TIMES[1], TIMES[1] + np.timedelta64(1, "h")])
    assert s.no_data["wave_height"].tolist() == [NoData.OK, NoData.AFTER_LAST_STEP]


def test_one_point_grid():
    fc = Forecast.from_arrays(TIMES[:2], [41.0], [288.75],
                              wave_height_m=np.array([[[2.0]], [[4.0]]]))
    s = fc.sample([41.0, 41.0], [-71.25, -71.0], TIMES[0] + np.timedelta64(3, "h"))
    assert s.wave_height_m[0] == pytest.approx(3.0)
    assert s.no_data["wave_height"].tolist() == [NoData.OK, NoData.OUTSIDE_AREA]


def test_wave_provenance_flags():
    lat, lon = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    ones = np.ones((1, 2, 2))
    fc = Forecast.from_arrays(TIMES[:1], lat, lon, wave_height_m=ones, wave_period_s=ones,
                              wave_sea="wind-sea", wave_period_kind="peak")
    s = fc.sample(0.5, 0.5, TIMES[0])
    assert (s.wave_sea, s.wave_period_sea, s.wave_period_kind) == ("wind-sea", "wind-sea", "peak")
    assert Forecast.from_arrays(TIMES[:1], lat, lon, wave_height_m=ones).sample(
        0.5, 0.5, TIMES[0]).wave_sea == "total-sea"


def test_from_arrays_refuses_bad_input():
    lat, lon = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    with pytest.raises(ValueError, match="shape"):
        Forecast.from_arrays(TIMES[:1], lat, lon, wave_height_m=np.ones((2, 2, 2)))
    with pytest.raises(ValueError, match="unknown field 'wind_ms'"):
        Forecast.from_arrays(TIMES[:1], lat, lon, wind_ms=np.ones((1, 2, 2)))
    with pytest.raises(ValueError, match="without wind_v_ms"):
        Forecast.from_arrays(TIMES[:1], lat, lon, wind_u_ms=np.ones((1, 2, 2)))
    with pytest.raises(ValueError, match="not evenly spaced"):
        Forecast.from_arrays(TIMES[:1], [0.0, 1.0, 3.0], lon, wave_height_m=np.ones((1, 3, 2)))
    # beyond float32 is infinite, and an infinity is no masked cell
    with pytest.raises(ValueError, match="wave_height_m has infinite values"):
        Forecast.from_arrays(TIMES[:1], lat, lon, wave_height_m=np.full((1, 2, 2), 3e39))
    with pytest.raises(ValueError, match=r"negative wind speed \(-8 m/s"):
        Forecast.from_arrays(TIMES[:1], lat, lon, wind_speed_ms=np.full((1, 2, 2), -8.0),
                             wind_from_deg=np.zeros((1, 2, 2)))


def test_bbox_of_points_across_the_antimeridian():
    assert bbox_of([-30, -20, -25], [175.0, -175.0, 179.0]) == (175.0, -30.0, -175.0, -20.0)
    assert bbox_of([10, 20], [-60.0, -5.0]) == (-60.0, 10.0, -5.0, 20.0)


def test_crop_keeps_one_cell_of_margin_and_wraps_round_a_global_grid():
    g = Grid(-90.0, 0.5, 361, 0.0, 0.5, 720, True)
    rows, cols, c = g.crop((-10.0, 30.0, 10.0, 40.0))  # 10W-10E, 30N-40N
    assert (rows.start, rows.stop) == (239, 262)  # 29.5N to 40.5N
    assert c.lat0_deg == 29.5 and c.north_deg == 40.5
    assert c.lon0_deg == -10.5 and c.east_deg == 10.5 and not c.wraps
    assert cols[0] == 699 and cols[-1] == 21  # through the seam of the 0-360 columns
    _rows, _cols, whole = g.crop((-180.0, -10.0, 180.0, 10.0))
    assert whole.wraps and whole.nlon == 720


def test_select_times_one_step_of_margin():
    t = np.arange(0.0, 100.0, 10.0)
    assert select_times(t, (25.0, 45.0)).tolist() == [2, 3, 4, 5]
    assert select_times(t, (20.0, 40.0)).tolist() == [2, 3, 4]
    assert select_times(t, (None, 5.0)).tolist() == [0, 1]
    assert select_times(t, (200.0, 300.0)).tolist() == [9]


def test_cf_times_and_units():
    t = cf_times([0, 36], "hours since 1900-01-01 00:00:00.0")
    assert t.tolist()[1].isoformat() == "1900-01-02T12:00:00"
    t = cf_times([3600], "seconds since 1970-01-01 00:00:00 +01:00")
    assert str(t[0]) == "1970-01-01T00:00:00"
    with pytest.raises(ValueError, match="calendar '360_day'"):
        cf_times([0], "days since 2000-01-01", "360_day")
    with pytest.raises(ValueError, match="fortnights"):
        cf_times([0], "fortnights since 2000-01-01")
    with pytest.raises(ValueError, match="months have no fixed length"):
        cf_times([0], "months since 2000-01-01")
    with pytest.raises(ValueError, match="not finite numbers .missing or infinite times"):
        cf_times([0, np.inf], "hours since 2000-01-01")
    assert unit_factor("knots", "speed") == pytest.approx(1852 / 3600)
    assert unit_factor("m s**-1", "speed") == 1.0
    assert unit_factor("Degree true", "direction") == 1.0
    with pytest.raises(ValueError, match="'furlong/fortnight'"):
        unit_factor("furlong/fortnight", "speed")
    with pytest.raises(ValueError, match="no units attribute"):
        unit_factor(None, "length")


def test_point_sampler_gives_the_numbers_of_sample():
    lat = np.arange(10.0, 40.5, 0.5)
    lon = np.arange(-70.0, -9.5, 0.5)
    t, y, x = _grid(lat, lon)
    fc = Forecast.from_arrays(TIMES, lat, lon, wind_u_ms=np.sin(y) + t, wind_v_ms=np.cos(x),
                              wave_height_m=1 + 0 * t, wave_from_deg=np.mod(10 * x, 360))
    rng = np.random.default_rng(5)
    la, lo = rng.uniform(10, 40, 50), rng.uniform(-70, -10, 50)
    points = fc.sampler(la, lo)
    for when, sl in ((T0 + np.timedelta64(7, "h"), slice(3, 20)), (T0, slice(None))):
        a = points.sample(when, sl)
        b = fc.sample(la[sl], lo[sl], when)
        for name in ("wind_u_ms", "wind_v_ms", "wave_height_m", "wave_from_deg"):
            assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_a_forecast_extended_with_later_steps():
    lat, lon = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    t, y, x = _grid(lat, lon)
    whole = Forecast.from_arrays(TIMES, lat, lon, wave_height_m=linear(y, x, t) + 40)
    early = Forecast.from_arrays(TIMES[:2], lat, lon, wave_height_m=(linear(y, x, t) + 40)[:2])
    late = Forecast.from_arrays(TIMES[1:], lat, lon, wave_height_m=(linear(y, x, t) + 40)[1:])
    joined = early.extended(late)
    when = T0 + np.array([1, 9, 20]).astype("timedelta64[h]")
    assert np.array_equal(joined.sample(0.5, 0.5, when).wave_height_m,
                          whole.sample(0.5, 0.5, when).wave_height_m)
    other = Forecast.from_arrays(TIMES[1:], [0.0, 2.0], lon, wave_height_m=np.ones((3, 2, 2)))
    assert early.extended(other) is None  # another grid: read again instead


def test_nan_positions_have_no_data_and_nan_times_are_refused():
    lat, lon = np.array([0.0, 1.0]), np.array([0.0, 1.0])
    fc = Forecast.from_arrays(TIMES[:2], lat, lon, wave_height_m=np.ones((2, 2, 2)))
    s = fc.sample([np.nan, 0.5, 0.5], [0.5, np.inf, 0.5], TIMES[0])
    assert s.no_data["wave_height"].tolist() == [NoData.OUTSIDE_AREA, NoData.OUTSIDE_AREA,
                                                 NoData.OK]
    assert np.isnan(s.wave_height_m[:2]).all() and s.wave_height_m[2] == 1.0
    with pytest.raises(ValueError, match="time: NaT at position 1: expected valid times"):
        fc.sample(0.5, 0.5, np.array([TIMES[0], "NaT"], dtype="datetime64[s]"))
    with pytest.raises(ValueError, match="time: NaT at position 0"):
        fc.sampler([0.5], [0.5]).sample(np.datetime64("NaT"))
    with pytest.raises(ValueError, match="time: nan at position 0"):
        Forecast.from_arrays([np.nan, 0.0], lat, lon, wave_height_m=np.ones((2, 2, 2)))
