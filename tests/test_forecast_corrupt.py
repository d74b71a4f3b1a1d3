"""GRIB files whose headers lie, byte-patched after eccodes wrote them: a data section shorter
than its bits per value say, dates and times that do not exist, a grid larger than its data.
Each is one ``Error:`` line naming the file (exit 1), whether the message is decoded while the
file is read or afterwards (the step before or after the times asked for); no eccodes line on
stderr, no traceback."""

import numpy as np
import pytest
from conftest import invoke
from forecast_files import grid_keys, write_grib

from windcur.errors import InputError
from windcur.io.forecast import read_forecast

pytestmark = pytest.mark.requires_eccodes

T0 = np.datetime64("2027-03-01T00:00", "s")
GRID = grid_keys(40.0, 340.0, 30.0, 354.0, 15, 11)  # 1°, 40N-30N, 20W-6W


def wind(tmp_path, edition=2, bits=8, steps=(0, 24, 48)):
    path = tmp_path / f"w.grib{edition}"
    values = np.linspace(-8.0, 8.0, 165).reshape(11, 15)
    write_grib(path, [{"param": p, "level": ("heightAboveGround", 10) if edition == 2 else
                       ("surface", 0), "grid": GRID, "values": values, "step": s, "bits": bits}
                      for s in steps for p in (165, 166)], edition=edition)
    return path


def patch(path, out, edits, only=None):
    """Copy of a GRIB file with bytes replaced in every message (or the messages numbered in
    ``only``, from 1): key -> bytes at the key's offset (eccodes' codes_get_offset)."""
    import eccodes as ec

    data = bytearray(path.read_bytes())
    with open(path, "rb") as f:
        number = 0
        while True:
            h = ec.codes_grib_new_from_file(f)
            if h is None:
                break
            number += 1
            if only is not None and number not in only:
                ec.codes_release(h)
                continue
            try:
                at = int(ec.codes_get_double(h, "offset"))
                for key, value in edits.items():
                    k = at + ec.codes_get_offset(h, key)
                    data[k:k + len(value)] = value
            finally:
                ec.codes_release(h)
    out.write_bytes(bytes(data))
    return out


def one_error(result, path):
    assert result.exit_code == 1, result.stdout
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"Error: {path}: "), result.stderr
    return lines[0]


@pytest.mark.parametrize("edition", [1, 2])
def test_a_data_section_shorter_than_its_bits_say(tmp_path, edition):
    """8 bits a value written, 16 claimed: eccodes refuses to decode it, and so does windcur
    (its own unpacking checks the section's length, not the message's)."""
    bad = patch(wind(tmp_path, edition), tmp_path / f"short.grib{edition}",
                {"bitsPerValue": bytes([16])})
    # GRIB 2 says how many values; GRIB 1's count follows from the section's length
    said = "cannot be decoded" if edition == 2 else "= 165 points, but the message has 82 values"
    for times in (None, (T0 + np.timedelta64(6, "h"),) * 2):  # read, or a margin step
        with pytest.raises(InputError, match=said):
            read_forecast(bad, times=times)
    r = invoke("current", "--forecast", bad, "--lat", "35N", "--lon", "10W", "--time",
               "2027-03-01T06:00Z")
    assert said in one_error(r, bad)


@pytest.mark.parametrize("edition", [1, 2])
@pytest.mark.parametrize("key,value,said", [
    ("day", 0, "reference date 20270300: expected a date as YYYYMMDD"),
    ("day", 30, "reference date 20270330"),  # March 30th exists: the control
    ("month", 2, None),
    ("month", 13, "reference date 20271301: expected a date as YYYYMMDD"),
    ("hour", 25, "reference time 2500: expected a time as HHMM"),
    ("minute", 75, "reference time 0075: expected a time as HHMM"),
])
def test_a_date_or_time_that_does_not_exist(tmp_path, edition, key, value, said):
    edits = {key: bytes([value])}
    if key == "month" and value == 2:  # February 30th
        edits["day"] = bytes([30])
    bad = patch(wind(tmp_path, edition), tmp_path / f"date.grib{edition}", edits)
    r = invoke("forecast", bad)
    if said == "reference date 20270330":
        assert r.exit_code == 0, r.stderr
        assert "valid 2027-03-30T00:00Z" in r.stdout
        return
    line = one_error(r, bad)
    assert line.endswith(f"GRIB message 1: {said or 'reference date 20270230: expected a date as YYYYMMDD'}")
    with pytest.raises(InputError, match="GRIB message 1: reference"):
        read_forecast(bad)


@pytest.mark.parametrize("edition", [1, 2])
def test_a_grid_larger_than_its_data_is_refused_before_it_is_made(tmp_path, edition):
    """Ni = Nj = 65534 (GRIB 1) or 2^31 - 1 (GRIB 2) over 165 values: refused before the grid's
    axes are allocated (gigabytes), naming the sizes."""
    big = (2 ** 31 - 1).to_bytes(4, "big") if edition == 2 else (65534).to_bytes(2, "big")
    bad = patch(wind(tmp_path, edition), tmp_path / f"huge.grib{edition}", {"Ni": big, "Nj": big})
    for command in (("forecast", bad), ("current", "--forecast", bad, "--lat", "35N", "--lon",
                                        "10W", "--time", "2027-03-01T06:00Z")):
        line = one_error(invoke(*command), bad)
        n = int.from_bytes(big, "big")
        what = "data points" if edition == 2 else "values"  # GRIB 1 counts points from Ni, Nj
        assert f"a grid of Ni x Nj = {n} x {n} = {n * n} points, but the message has 165 " \
               f"{what}: expected one per grid point" in line


@pytest.mark.parametrize("edition", [1, 2])
def test_infinite_values_and_negative_wind_speeds(tmp_path, edition):
    """A binary scale factor of 1024 overflows every value to infinity (eccodes too): that is
    bad data, not masked cells; a speed-and-direction wind with a negative speed is refused
    (it would become a wind from the opposite side)."""
    bad = patch(wind(tmp_path, edition), tmp_path / f"inf.grib{edition}",
                {"binaryScaleFactor": bytes([0x04, 0x00])})
    r = invoke("route", "sample_routes/gibraltar-anegada.csv", "--speed", "15", "--depart",
               "2027-03-01T00:00Z", "--forecast", bad, "--wind", "10", "--wind-from", "90")
    assert one_error(r, bad).endswith("10u has infinite values (the first valid "
                                      "2027-03-01T00:00Z): expected finite numbers, masked "
                                      "cells as missing data")
    ws = tmp_path / "ws.grib2"
    values = np.full((11, 15), -8.0)
    write_grib(ws, [{"param": (0, 2, n), "level": ("heightAboveGround", 10), "grid": GRID,
                     "values": values if n == 1 else values * 0 + 90.0, "step": s}
                    for s in (0, 24) for n in (1, 0)])
    r = invoke("current", "--forecast", ws, "--lat", "35N", "--lon", "10W", "--time",
               "2027-03-01T06:00Z")
    assert one_error(r, ws).endswith("ws has a negative wind speed (-8 m/s, valid "
                                     "2027-03-01T00:00Z): expected a wind speed ≥ 0")


def _message(param, step, values, **keys):
    import eccodes as ec

    h = ec.codes_grib_new_from_samples("regular_ll_sfc_grib2")
    for k, v in {**GRID, "discipline": param[0], "parameterCategory": param[1],
                 "parameterNumber": param[2], "typeOfFirstFixedSurface": 1, "stepUnits": 1,
                 "dataDate": 20270301, "dataTime": 0, "step": step, "bitsPerValue": 16,
                 **keys}.items():
        ec.codes_set(h, k, v)
    ec.codes_set_values(h, np.asarray(values, dtype=float).ravel())
    return h


def test_multi_field_messages_after_single_ones_are_read(tmp_path):
    """ucurr and vcurr one message each at step 0, then packed together (NCEP's multi-field
    messages) at 24 h and 48 h: windcur reads every step of both, as eccodes does."""
    import eccodes as ec

    path = tmp_path / "currents.grib2"
    with open(path, "wb") as f:
        for n, v in ((2, 0.5), (3, 0.5)):
            h = _message((10, 1, n), 0, np.full(165, v))
            ec.codes_write(h, f)
            ec.codes_release(h)
        for step in (24, 48):
            m = ec.codes_grib_multi_new()
            hu = _message((10, 1, 2), step, np.full(165, 0.5))
            hv = _message((10, 1, 3), step, np.full(165, -0.25))
            ec.codes_grib_multi_append(hu, 4, m)
            ec.codes_grib_multi_append(hv, 4, m)
            ec.codes_grib_multi_write(m, f)
            ec.codes_grib_multi_release(m)
            ec.codes_release(hu)
            ec.codes_release(hv)
    fc = read_forecast(path)
    assert fc.warnings == []
    v = fc.fields["current_v_ms"]
    assert ((v.time_s - v.time_s[0]) / 3600).tolist() == [0, 24, 48]
    assert v.values[0, :, 5, 5].tolist() == [0.5, -0.25, -0.25]


def test_a_second_grid_with_the_same_first_point_and_size_is_not_mixed_in(tmp_path):
    """Step 24 h scans westward from the same first point, over the same number of points: it
    is another grid (30W-20W, not 20W-6W), left out with a warning."""
    import eccodes as ec

    path = tmp_path / "two-grids.grib2"
    lon = np.linspace(-20.0, -6.0, 15)
    with open(path, "wb") as f:
        for step, keys, lon_row in (
                (0, {}, lon),
                (24, {"iScansNegatively": 1, "longitudeOfLastGridPointInDegrees": 326.0},
                 np.linspace(-20.0, -34.0, 15))):
            for n in (2, 3):
                h = _message((0, 2, n), step, np.tile(lon_row + 15.0, (11, 1)),
                             typeOfFirstFixedSurface=103, scaleFactorOfFirstFixedSurface=0,
                             scaledValueOfFirstFixedSurface=10, **keys)
                ec.codes_write(h, f)
                ec.codes_release(h)
    fc = read_forecast(path)
    assert len(fc.fields["wind_u_ms"].time_s) == 1
    assert any("10u (heightAboveGround 10) on a second grid not used" in w for w in fc.warnings)
    # 35N 10W on the first grid: u = lon + 15 = 5
    assert float(fc.sample(35.0, -10.0, T0).wind_u_ms) == pytest.approx(5.0, abs=1e-3)


def test_a_fifo_is_refused_before_it_is_opened(tmp_path):
    """Opening a FIFO waits for a writer, and a pipe can be read once only: refused at once."""
    import os

    fifo = tmp_path / "forecast.grib2"
    os.mkfifo(fifo)
    for command in (("forecast", fifo), ("route", "sample_routes/gibraltar-anegada.csv",
                                         "--speed", "15", "--depart", "2027-03-01T00:00Z",
                                         "--forecast", fifo)):
        line = one_error(invoke(*command), fifo)
        assert line.endswith("is not a regular file (a pipe, FIFO or device): expected a GRIB "
                             "or NetCDF file on disk (save a download or a pipe's output to a "
                             "file first)")


def test_ni_missing_is_a_reduced_grid(tmp_path):
    """Template 0 with Ni missing is a reduced latitude/longitude grid (rows of different
    lengths), named so, not 'a regular_ll grid' refused as not regular."""
    bad = patch(wind(tmp_path), tmp_path / "reduced.grib2", {"Ni": b"\xff\xff\xff\xff"})
    line = one_error(invoke("forecast", bad), bad)
    assert line.endswith("10u (paramId 165, heightAboveGround 10) is on a reduced_ll grid "
                         "(reduced latitude/longitude): windcur reads regular "
                         "latitude/longitude grids only")


@pytest.mark.parametrize("edition,key,value,said", [
    # GRIB 1 counts its values from the section's length: 8 bits claimed over 12-bit data
    (1, "bitsPerValue", bytes([8]), "has 165 points and 247 values for a 15 x 11 grid"),
    (2, "numberOfValues", b"\xff\xff\xff\xff", "has 165 points and 4294967295 values"),
])
def test_a_later_message_that_lies_about_its_values(tmp_path, edition, key, value, said):
    """The message of 10v at 24 h only: its counts are checked before it is decoded (the
    first message's check does not cover it), in windcur's unpacking and in eccodes'."""
    bad = patch(wind(tmp_path, edition, bits=12), tmp_path / f"later.grib{edition}",
                {key: value}, only={4})
    for box in (None, (-15.0, 33.0, -10.0, 35.0)):  # eccodes decodes all; windcur the rows
        with pytest.raises(InputError, match=f"10v .*valid 2027-03-02T00:00Z {said}"):
            read_forecast(bad, bbox=box)


def test_a_time_unit_eccodes_cannot_turn_into_a_date(tmp_path):
    """Unit 255 ('missing'): eccodes' validityDate never returns; windcur asks it nothing."""
    bad = patch(wind(tmp_path), tmp_path / "unit.grib2",
                {"indicatorOfUnitOfTimeRange": bytes([255])}, only={1})
    line = one_error(invoke("forecast", bad), bad)
    assert line.endswith("GRIB message 1: unit of time range 255: expected minutes, hours, "
                         "days, 3, 6 or 12 hours, or seconds (GRIB 2 code table 4.4: 0, 1, 2, "
                         "10, 11, 12 or 13)")
    far = patch(wind(tmp_path), tmp_path / "far.grib2",
                {"forecastTime": (2 ** 31 - 1).to_bytes(4, "big")}, only={3})
    line = one_error(invoke("forecast", far), far)
    assert line.endswith("GRIB message 3: forecast time 2147483647 (unit 1) is more than "
                         "10 000 years from the reference time: expected a forecast step")


def test_ni_missing_beside_usable_messages_is_named_a_reduced_grid(tmp_path):
    bad = patch(wind(tmp_path), tmp_path / "mixed.grib2", {"Ni": b"\xff\xff\xff\xff"},
                only={5, 6})
    fc = read_forecast(bad)
    assert any("on reduced_ll grids not used: windcur reads regular latitude/longitude grids "
               "only" in w for w in fc.warnings), fc.warnings
