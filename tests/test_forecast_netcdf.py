"""Reading NetCDF forecasts and reanalyses written here with netCDF4: ERA5 layouts (old CDS:
``time`` in hours since 1900 and packed shorts; new CDS: ``valid_time`` in seconds since 1970),
a CMEMS layout (``uo``/``vo`` with a depth axis), units, masks, projected grids, bad input.

Expected values are computed here from the numbers written (a bilinear interpolation written
out), not from windcur."""

import numpy as np
import pytest

netCDF4 = pytest.importorskip("netCDF4")

from windcur.errors import InputError
from windcur.forecast import NoData
from windcur.io.forecast import describe_forecast, read_forecast

T0 = np.datetime64("2027-03-01T00:00", "s")


def era5(path, *, old=False, units=None, lat=None, lon=None, hours=(0, 6, 12)):
    """An ERA5-like single-level file: u10, v10 on latitude 60..0 (north to south), longitude
    0..359 by 1°, and swh, mwp, mwd on the same grid."""
    lat = np.arange(60.0, -1.0, -1.0) if lat is None else lat
    lon = np.arange(0.0, 360.0, 1.0) if lon is None else lon
    units = units or {}
    with netCDF4.Dataset(path, "w") as ds:
        tname = "time" if old else "valid_time"
        ds.createDimension(tname, len(hours))
        ds.createDimension("latitude", len(lat))
        ds.createDimension("longitude", len(lon))
        t = ds.createVariable(tname, "i4", (tname,))
        if old:
            t.units = "hours since 1900-01-01 00:00:00.0"
            t.calendar = "gregorian"
            base = (T0 - np.datetime64("1900-01-01T00:00", "s")) / np.timedelta64(1, "h")
            t[:] = base + np.asarray(hours)
        else:
            t.units = "seconds since 1970-01-01"
            t.calendar = "proleptic_gregorian"
            t[:] = (T0 - np.datetime64(0, "s")) / np.timedelta64(1, "s") + np.asarray(hours) * 3600
        la = ds.createVariable("latitude", "f8", ("latitude",))
        la.units, la.standard_name = "degrees_north", "latitude"
        la[:] = lat
        lo = ds.createVariable("longitude", "f8", ("longitude",))
        lo.units, lo.standard_name = "degrees_east", "longitude"
        lo[:] = lon
        num = ds.createVariable("number", "i8", ())
        num[...] = 0
        tt, yy, xx = np.meshgrid(np.asarray(hours, float), lat, lon, indexing="ij")
        data = {
            "u10": 2.0 + 0.1 * yy + 0.01 * xx + 0.1 * tt,
            "v10": -1.0 + 0.05 * yy - 0.02 * xx,
            "swh": 1.0 + 0.02 * yy + 0.0 * xx,
            "mwp": 6.0 + 0.01 * xx,
            "mwd": (45.0 + 0.5 * xx) % 360.0,
        }
        default = {"u10": "m s**-1", "v10": "m s**-1", "swh": "m", "mwp": "s", "mwd": "Degree true"}
        for name, vals in data.items():
            if old:  # packed shorts, as the old CDS wrote them
                v = ds.createVariable(name, "i2", (tname, "latitude", "longitude"),
                                      fill_value=np.int16(-32767))
                lo_, hi = vals.min(), vals.max()
                v.scale_factor = (hi - lo_) / 60000.0 if hi > lo_ else 1.0
                v.add_offset = (hi + lo_) / 2
            else:
                v = ds.createVariable(name, "f4", (tname, "latitude", "longitude"),
                                      fill_value=np.float32(np.nan))
            v.units = units.get(name, default[name])
            if name == "swh":
                vals = vals.copy()
                vals[:, :5, :5] = np.nan  # land (masked) in the NW corner of the grid
                v[:] = np.ma.array(np.nan_to_num(vals), mask=np.isnan(vals))
            else:
                v[:] = vals
    return data


def bilinear_nodes(lat_nodes, lon_nodes, values, lat, lon):
    """Bilinear interpolation on increasing node axes, written out."""
    j = np.searchsorted(lat_nodes, lat) - 1
    i = np.searchsorted(lon_nodes, lon) - 1
    fy = (lat - lat_nodes[j]) / (lat_nodes[j + 1] - lat_nodes[j])
    fx = (lon - lon_nodes[i]) / (lon_nodes[i + 1] - lon_nodes[i])
    return ((1 - fy) * (1 - fx) * values[j, i] + (1 - fy) * fx * values[j, i + 1]
            + fy * (1 - fx) * values[j + 1, i] + fy * fx * values[j + 1, i + 1])


@pytest.mark.parametrize("old", [False, True])
def test_era5_layouts(tmp_path, old):
    path = tmp_path / "era5.nc"
    era5(path, old=old)
    fc = read_forecast(path)
    assert set(fc.fields) == {"wind_u_ms", "wind_v_ms", "wave_height_m", "wave_period_s",
                              "wave_from_deg"}
    with netCDF4.Dataset(path) as ds:  # the numbers as netCDF4 unpacks them
        u6 = np.asarray(ds["u10"][1], dtype=float)[::-1]  # rows south to north
        lat = ds["latitude"][:][::-1]
        lon = ds["longitude"][:]
    s = fc.sample(33.3, 20.6, T0 + np.timedelta64(6, "h"))
    want = bilinear_nodes(lat, lon, u6, 33.3, 20.6)
    # the float32 kept: 2**-24 relative; old files are packed (the reference is unpacked too)
    assert float(s.wind_u_ms) == pytest.approx(want, rel=2 ** -23)
    # ERA5's swh has no wind-sea partition: the total sea; mwp is a mean period
    assert (s.wave_sea, s.wave_period_kind) == ("total-sea", "mean")
    assert fc.fields["wave_height_m"].provenance["variable"] == "swh"


def test_era5_masked_cells_and_the_antimeridian(tmp_path):
    path = tmp_path / "era5.nc"
    data = era5(path)
    fc = read_forecast(path)
    s = fc.sample([58.5, 30.0, 30.0], [2.5, 359.5, -0.5], T0)
    assert s.no_data["wave_height"][0] == NoData.MASKED  # inside the masked corner
    # between 359° and 0°: the two columns' mean (the field is 0.5° from each)
    want = 0.5 * (data["u10"][0, 30, 359] + data["u10"][0, 30, 0])
    assert s.wind_u_ms[1] == pytest.approx(want, rel=1e-6)
    assert s.wind_u_ms[2] == s.wind_u_ms[1]


def test_cmems_currents_shallowest_level(tmp_path):
    path = tmp_path / "cmems.nc"
    lat = np.arange(20.0, 30.01, 0.25)
    lon = np.arange(-40.0, -29.99, 0.25)
    depth = np.array([0.494, 1.541, 2.646])
    with netCDF4.Dataset(path, "w") as ds:
        for name, n in (("time", 2), ("depth", 3), ("latitude", len(lat)),
                        ("longitude", len(lon))):
            ds.createDimension(name, n)
        t = ds.createVariable("time", "f8", ("time",))
        t.units, t.standard_name = "hours since 1950-01-01", "time"
        t[:] = (T0 - np.datetime64("1950-01-01T00:00", "s")) / np.timedelta64(1, "h") + \
            np.array([0.0, 24.0])
        d = ds.createVariable("depth", "f4", ("depth",))
        d.units, d.positive, d.standard_name = "m", "down", "depth"
        d[:] = depth
        for name, vals in (("latitude", lat), ("longitude", lon)):
            v = ds.createVariable(name, "f4", (name,))
            v.standard_name = name
            v.units = "degrees_north" if name == "latitude" else "degrees_east"
            v[:] = vals
        for name, std, per_level in (("uo", "eastward_sea_water_velocity", (0.30, 0.5, 0.7)),
                                     ("vo", "northward_sea_water_velocity", (0.40, 0.1, 0.1))):
            v = ds.createVariable(name, "f4", ("time", "depth", "latitude", "longitude"),
                                  fill_value=np.float32(-9999.0))
            v.standard_name, v.units = std, "m s-1"
            vals = np.empty((2, 3, len(lat), len(lon)), dtype=np.float32)
            for k, x in enumerate(per_level):
                vals[:, k] = x
            vals[:, :, -4:, -4:] = -9999.0  # an island in the NE corner
            v[:] = np.ma.masked_equal(vals, -9999.0)
    fc = read_forecast(path)
    s = fc.sample([25.0, 29.9], [-35.0, -30.1], T0 + np.timedelta64(12, "h"))
    # the 0.494 m level: u 0.3, v 0.4 -> 0.5 m/s toward 036.87°
    assert s.current_set_deg[0] == pytest.approx(np.degrees(np.arctan2(0.3, 0.4)), abs=1e-4)
    assert s.current_drift_kn[0] == pytest.approx(0.5 * 3600 / 1852, rel=1e-6)
    assert s.no_data["current"][1] == NoData.MASKED
    assert fc.fields["current_u_ms"].provenance["level"] == "depth 0.494 m"


def test_units_converted_and_unknown_units_refused(tmp_path):
    era5(tmp_path / "kn.nc", units={"u10": "knots", "v10": "knots"})
    era5(tmp_path / "ms.nc")
    kn = read_forecast(tmp_path / "kn.nc").sample(20.0, 20.0, T0)
    ms = read_forecast(tmp_path / "ms.nc").sample(20.0, 20.0, T0)
    assert float(kn.wind_u_ms) == pytest.approx(float(ms.wind_u_ms) * 1852 / 3600, rel=1e-6)
    era5(tmp_path / "bad.nc", units={"swh": "fathoms"})
    with pytest.raises(InputError) as e:
        read_forecast(tmp_path / "bad.nc")
    assert str(e.value) == (f"{tmp_path / 'bad.nc'}: field 'swh': has units 'fathoms', which "
                            "windcur cannot convert: expected m, cm or ft")


def test_projected_and_curvilinear_grids_are_refused(tmp_path):
    path = tmp_path / "lambert.nc"
    with netCDF4.Dataset(path, "w") as ds:
        for name, n in (("time", 1), ("y", 4), ("x", 5)):
            ds.createDimension(name, n)
        t = ds.createVariable("time", "f8", ("time",))
        t.units = "seconds since 1970-01-01"
        t[:] = [0]
        for name in ("x", "y"):
            v = ds.createVariable(name, "f8", (name,))
            v.standard_name, v.units = f"projection_{name}_coordinate", "m"
            v[:] = np.arange(ds.dimensions[name].size) * 2500.0
        p = ds.createVariable("projection_lambert", "i4", ())
        p.grid_mapping_name = "lambert_conformal_conic"
        u = ds.createVariable("x_wind_10m", "f4", ("time", "y", "x"))
        u.standard_name, u.units, u.grid_mapping = "x_wind", "m/s", "projection_lambert"
        u[:] = 1.0
    with pytest.raises(InputError, match=r"lambert.nc: field 'x_wind_10m': is on a Lambert "
                                         r"conformal conic \(projected\) grid"):
        read_forecast(path)
    path = tmp_path / "roms.nc"
    with netCDF4.Dataset(path, "w") as ds:
        for name, n in (("ocean_time", 1), ("eta_rho", 3), ("xi_rho", 4)):
            ds.createDimension(name, n)
        t = ds.createVariable("ocean_time", "f8", ("ocean_time",))
        t.units = "seconds since 1970-01-01"
        t[:] = [0]
        la = ds.createVariable("lat_rho", "f8", ("eta_rho", "xi_rho"))
        la.standard_name, la.units = "latitude", "degree_north"
        la[:] = 60.0
        z = ds.createVariable("zeta", "f4", ("ocean_time", "eta_rho", "xi_rho"))
        z[:] = 0.0
    with pytest.raises(InputError, match=r"roms.nc: is on a curvilinear \(2-D "
                                         r"latitude/longitude\) grid: windcur reads regular"):
        read_forecast(path)


def test_no_usable_variable_and_a_truncated_file(tmp_path):
    path = tmp_path / "t2m.nc"
    with netCDF4.Dataset(path, "w") as ds:
        ds.createDimension("time", 1)
        ds.createDimension("lat", 2)
        ds.createDimension("lon", 2)
        for name, vals in (("lat", [0.0, 1.0]), ("lon", [0.0, 1.0]), ("time", [0.0])):
            v = ds.createVariable(name, "f8", (name,))
            v[:] = vals
        ds["time"].units = "hours since 2027-03-01"
        ds.createVariable("t2m", "f4", ("time", "lat", "lon"))[:] = 280.0
    with pytest.raises(InputError, match=r"t2m.nc: has no variable windcur uses .*: found t2m$"):
        read_forecast(path)
    era5(tmp_path / "whole.nc")
    data = (tmp_path / "whole.nc").read_bytes()
    (tmp_path / "cut.nc").write_bytes(data[: len(data) // 3])
    with pytest.raises(InputError) as e:
        read_forecast(tmp_path / "cut.nc")
    assert str(e.value).startswith(f"{tmp_path / 'cut.nc'}: cannot be read as NetCDF")
    assert "\n" not in str(e.value)


def test_times_and_area_read_are_cropped(tmp_path):
    path = tmp_path / "era5.nc"
    era5(path, hours=tuple(range(0, 73, 6)))
    fc = read_forecast(path, bbox=(350.0, 20.0, 10.0, 30.0),
                       times=(T0 + np.timedelta64(13, "h"), T0 + np.timedelta64(23, "h")))
    f = fc.fields["wind_u_ms"]
    assert f.times.tolist()[0].isoformat() == "2027-03-01T12:00:00"
    assert len(f.time_s) == 3  # 12, 18 and 24 h
    assert (f.grid.lat0_deg, f.grid.north_deg, f.grid.lon0_deg, f.grid.east_deg) == \
        (19.0, 31.0, -11.0, 11.0)
    whole = read_forecast(path)
    p = (np.array([21.2, 29.9]), np.array([-9.5, 9.9]))
    when = T0 + np.timedelta64(20, "h")
    # the same nodes; positions are found from another first column (rounding only)
    assert fc.sample(*p, when).wind_u_ms == pytest.approx(whole.sample(*p, when).wind_u_ms,
                                                          rel=1e-12)


def test_wind_from_grib_and_waves_from_netcdf(tmp_path):
    pytest.importorskip("eccodes")
    from forecast_files import grid_keys, write_grib

    g = grid_keys(60.0, 0.0, 0.0, 359.0, 360, 61)
    la = np.zeros((61, 360))
    write_grib(tmp_path / "wind.grib2", [
        {"param": 165, "level": ("heightAboveGround", 10), "grid": g, "values": la + 3.0},
        {"param": 166, "level": ("heightAboveGround", 10), "grid": g, "values": la + 4.0}])
    era5(tmp_path / "waves.nc")
    fc = read_forecast([tmp_path / "wind.grib2", tmp_path / "waves.nc"])
    s = fc.sample(30.0, 30.0, T0)
    assert float(s.wind_speed_ms) == pytest.approx(5.0)  # the GRIB file, given first, wins
    assert float(s.wave_height_m) == pytest.approx(1.0 + 0.02 * 30, rel=1e-6)
    assert any("also in" in w for w in fc.warnings)


def test_describe_netcdf(tmp_path):
    era5(tmp_path / "era5.nc")
    d = describe_forecast(tmp_path / "era5.nc")
    assert d["files"][0]["format"].startswith("NetCDF")
    by = {p["variable"]: p for p in d["parameters"]}
    assert by["u10"]["name"] == "wind_u_ms" and by["u10"]["units"] == "m s**-1"
    assert by["u10"]["grid"]["scan"] == "rows north to south, columns west to east"
    assert by["u10"]["grid"]["global"] is True
    assert by["swh"]["masked_share"] == round(25 / (61 * 360), 4)
    assert by["u10"]["valid_from"] == "2027-03-01T00:00Z" and by["u10"]["step_h"] == [6.0]
    assert "no surface current: no background current unless one is given" in d["missing"]


def test_a_time_thousands_of_years_away_is_refused(tmp_path):
    """1e300 hours after the reference overflows int64 seconds: refused, not read as garbage."""
    path = tmp_path / "far.nc"
    with netCDF4.Dataset(path, "w") as ds:
        for name, n in (("time", 3), ("latitude", 3), ("longitude", 3)):
            ds.createDimension(name, n)
        t = ds.createVariable("time", "f8", ("time",))
        t.units = "hours since 2027-03-01 00:00:00"
        t[:] = [0.0, 1e300, 48.0]
        for name, values in (("latitude", [30.0, 31.0, 32.0]), ("longitude", [0.0, 1.0, 2.0])):
            ds.createVariable(name, "f8", (name,))[:] = values
        for name in ("u10", "v10"):
            v = ds.createVariable(name, "f4", ("time", "latitude", "longitude"))
            v.units = "m s**-1"
            v[:] = np.ones((3, 3, 3))
    with pytest.raises(InputError, match="a time value of 1e.300 hours since .* is more than "
                                         "10 000 years from it"):
        read_forecast(path)
