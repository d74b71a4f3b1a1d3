"""Simple-packed GRIB fields unpacked by windcur (:mod:`windcur.io.simple_packing`, for the rows
a route needs) against eccodes' own decoding of the same messages (``codes_get_values``)."""

import os

import numpy as np
import pytest
from forecast_files import grid_keys, write_grib

from windcur.io import simple_packing
from windcur.io.forecast import read_forecast

pytestmark = pytest.mark.requires_eccodes

T0 = np.datetime64("2027-03-01T00:00", "s")


def one_message(edition, bits, values, decimal=0):
    """A GRIB message from eccodes' sample (Ni=37, Nj=23: rows end inside bytes), its handle."""
    import eccodes as ec

    h = ec.codes_grib_new_from_samples(f"regular_ll_sfc_grib{edition}")
    for k, v in grid_keys(60.0, -20.0, 16.0, 52.0, 37, 23).items():
        ec.codes_set(h, k, v)
    if decimal:  # eccodes then picks the width for that precision
        ec.codes_set(h, "decimalScaleFactor", decimal)
    else:
        ec.codes_set(h, "bitsPerValue", bits)
    ec.codes_set_values(h, values.ravel())
    return h


@pytest.mark.parametrize("edition", [1, 2])
@pytest.mark.parametrize("bits,decimal", [(1, 0), (5, 0), (8, 0), (12, 0), (16, 0), (17, 0),
                                          (24, 0), (31, 0), (32, 0), (None, 2), (None, 5),
                                          (None, -1)])
def test_rows_unpacked_as_eccodes_decodes_them(edition, bits, decimal):
    """Every width, byte-aligned or not; with a decimal scale factor eccodes picks the width."""
    import eccodes as ec

    rng = np.random.default_rng(bits)
    values = rng.uniform(-40.0, 35.0, (23, 37))
    h = one_message(edition, bits, values, decimal=decimal)
    try:
        assert ec.codes_get(h, "packingType") == "grid_simple"
        assert ec.codes_get_long(h, "decimalScaleFactor") == decimal
        if bits is None:
            bits = ec.codes_get_long(h, "bitsPerValue")
            assert 0 < bits < 32
        assert ec.codes_get_long(h, "bitsPerValue") == bits
        want = ec.codes_get_values(h)  # eccodes' decoding, float64
        message = ec.codes_get_message(h)
        at = ec.codes_get_long(h, "offsetBeforeData")
        keys = (ec.codes_get_double(h, "referenceValue"),
                ec.codes_get_long(h, "binaryScaleFactor"),
                ec.codes_get_long(h, "decimalScaleFactor"))
    finally:
        ec.codes_release(h)
    for first_row, n_rows in ((0, 23), (5, 3), (7, 1), (22, 1)):
        first, count = first_row * 37, n_rows * 37
        start, size = simple_packing.byte_span(first, count, bits)
        got = simple_packing.unpack(message[at + start:at + start + size], first, count, bits,
                                    *keys)
        # the same formula, in the same order and with the same powers as eccodes: equal
        np.testing.assert_array_equal(got, want[first:first + count])


@pytest.mark.parametrize("edition", [1, 2])
@pytest.mark.parametrize("decimal", [0, -1, 2])
def test_a_constant_field_has_no_bits(edition, decimal):
    """eccodes packs a constant in the reference value alone, unscaled by the decimal factor,
    and reads it back so: windcur reads it as eccodes does (7.3, not 7.3 x 10^-D)."""
    import eccodes as ec

    h = one_message(edition, 16, np.full((23, 37), 7.3), decimal=decimal)
    try:
        assert ec.codes_get_long(h, "bitsPerValue") == 0
        assert ec.codes_get_long(h, "decimalScaleFactor") == decimal
        want = ec.codes_get_values(h)
        got = simple_packing.unpack(b"", 40, 10, 0, ec.codes_get_double(h, "referenceValue"),
                                    ec.codes_get_long(h, "binaryScaleFactor"),
                                    ec.codes_get_long(h, "decimalScaleFactor"))
    finally:
        ec.codes_release(h)
    assert got.tolist() == want[40:50].tolist()
    assert got[0] == pytest.approx(7.3, rel=1e-6)


def test_wider_than_32_bits_is_left_to_eccodes():
    with pytest.raises(ValueError, match="at most 32"):
        simple_packing.unpack(b"", 0, 1, 40, 0.0, 0, 0)


def wind(grid, values, **extra):
    return [{"param": p, "level": ("heightAboveGround", 10), "grid": grid, "values": v,
             "step": 0, **extra} for p, v in ((165, values), (166, -values))]


@pytest.mark.parametrize("edition,j_positive", [(2, False), (2, True), (1, False)])
def test_read_forecast_takes_the_rows_of_the_box_without_eccodes_decoding(
        tmp_path, monkeypatch, edition, j_positive):
    """A simple-packed file read with codes_get_values disabled gives the numbers of the same
    file decoded by eccodes (reading at an offset disabled); a complex-packed copy (eccodes
    decodes it) gives them too."""
    import eccodes as ec

    lat1, lat2 = (-10.0, 70.0) if j_positive else (70.0, -10.0)
    grid = grid_keys(lat1, 340.0, lat2, 60.0, 81, 41, j_positive=j_positive)  # 1°, across 0°
    lat = np.linspace(lat1, lat2, 41)[:, None]
    lon = (340.0 + np.arange(81))[None, :]
    values = 5.0 + 0.1 * lat + 0.01 * lon + np.sin(np.radians(3.0 * lon)) * np.cos(
        np.radians(lat))
    path = tmp_path / f"w.grib{edition}"
    write_grib(path, wind(grid, values, bits=13), edition=edition)
    box = (-12.5, 30.2, 15.0, 37.7)  # rows 28N-40N: 7 of the 41
    pts = (np.array([30.3, 34.0, 37.6]), np.array([-12.0, 0.4, 14.9]))

    def no_pread(*a):
        raise OSError(29, "Illegal seek")

    def refuse(*a, **k):
        raise AssertionError("decoded whole by eccodes")

    with monkeypatch.context() as m:  # a file that cannot be read at an offset: eccodes decodes
        m.setattr(os, "pread", no_pread)
        by_eccodes = read_forecast(path, bbox=box).sample(*pts, T0)
    with monkeypatch.context() as m:  # the rows unpacked by windcur, eccodes never decoding
        m.setattr(ec, "codes_get_values", refuse)
        by_windcur = read_forecast(path, bbox=box).sample(*pts, T0)
    assert by_windcur.wind_u_ms.tolist() == by_eccodes.wind_u_ms.tolist()
    assert by_windcur.wind_v_ms.tolist() == by_eccodes.wind_v_ms.tolist()
    with monkeypatch.context() as m:  # more than a quarter of the rows: eccodes decodes them
        m.setattr(simple_packing, "unpack", refuse)
        wide = read_forecast(path, bbox=(-12.5, 10.0, 15.0, 41.7)).sample(*pts, T0)
    assert wide.wind_u_ms.tolist() == by_eccodes.wind_u_ms.tolist()
    if edition == 2:  # the same field in complex packing: left to eccodes, the same numbers
        other = tmp_path / "complex.grib2"
        write_grib(other, wind(grid, values, bits=13,
                               packing="grid_complex_spatial_differencing"))
        assert bare_packing(other) == "grid_complex_spatial_differencing"
        got = read_forecast(other, bbox=box).sample(*pts, T0)
        assert got.wind_u_ms == pytest.approx(by_eccodes.wind_u_ms, abs=1e-6)
    # and the numbers are the field's (to its 13-bit packing and the float32 storage)
    ji = ((pts[0] - lat1) / (lat2 - lat1) * 40.0, (pts[1] % 360.0 - 340.0) % 360.0)
    want = [bilinear(values, j, i) for j, i in zip(*ji)]
    assert by_eccodes.wind_u_ms == pytest.approx(want, abs=2e-3)


def bilinear(values, j, i):
    j0, i0 = int(j), int(i)
    fy, fx = j - j0, i - i0
    j1, i1 = min(j0 + 1, values.shape[0] - 1), min(i0 + 1, values.shape[1] - 1)
    return ((1 - fy) * (1 - fx) * values[j0, i0] + (1 - fy) * fx * values[j0, i1]
            + fy * (1 - fx) * values[j1, i0] + fy * fx * values[j1, i1])


def bare_packing(path):
    import eccodes as ec

    with open(path, "rb") as f:
        h = ec.codes_grib_new_from_file(f)
        try:
            return ec.codes_get(h, "packingType")
        finally:
            ec.codes_release(h)


def test_scale_factors_out_of_range_give_what_eccodes_gives_not_an_exception():
    buf = np.array([1, 2, 255, 65535], dtype=">u2").tobytes()
    big = simple_packing.unpack(buf, 0, 4, 16, 1.0, 32767, 0)  # 2^32767: inf
    assert np.isinf(big).all()
    tiny = simple_packing.unpack(buf, 0, 4, 16, 1.0, 0, 32767)  # 10^-32767: 0
    assert tiny.tolist() == [0.0] * 4
