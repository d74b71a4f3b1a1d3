"""Forecast files written by the tests: GRIB 1/2 with eccodes from its built-in samples
(``regular_ll_sfc_grib1``, ``regular_ll_sfc_grib2``), NetCDF with netCDF4.

Only helpers (no tests): the test modules ``test_forecast_*.py`` import it.
"""

from __future__ import annotations

import numpy as np

MISSING = 9999.0


def grid_keys(lat1, lon1, lat2, lon2, ni, nj, *, i_negative=False, j_positive=None):
    """eccodes grid keys for a regular_ll grid given by its first and last points, scanning
    as the corner latitudes say unless ``j_positive`` is given."""
    if j_positive is None:
        j_positive = lat2 > lat1
    di = abs(((lon1 - lon2) if i_negative else (lon2 - lon1)) % 360.0) / max(ni - 1, 1)
    dj = abs(lat2 - lat1) / max(nj - 1, 1)
    return {"Ni": ni, "Nj": nj,
            "latitudeOfFirstGridPointInDegrees": lat1, "longitudeOfFirstGridPointInDegrees": lon1,
            "latitudeOfLastGridPointInDegrees": lat2, "longitudeOfLastGridPointInDegrees": lon2,
            "iDirectionIncrementInDegrees": di or 1.0, "jDirectionIncrementInDegrees": dj or 1.0,
            "iScansNegatively": int(i_negative), "jScansPositively": int(j_positive)}


def write_grib(path, messages, *, edition=2, append=False):
    """Write GRIB messages. Each message is a dict with

    ``param``: a paramId (int), or (discipline, category, number) for GRIB 2, or
    ("table", table2Version, indicatorOfParameter) for GRIB 1; ``level``: (typeOfLevel, level);
    ``grid``: :func:`grid_keys` output; ``values``: (nj, ni) array in scanning order (NaN =
    masked, written with a bitmap); ``date`` (YYYYMMDD), ``time`` (HHMM), ``step`` [h];
    optional ``centre``, ``bits`` (bitsPerValue, default 24), ``member`` (perturbation number,
    GRIB 2 template 1), ``packing`` (eccodes' packingType; default the sample's grid_simple).
    """
    import eccodes as ec

    with open(path, "ab" if append else "wb") as f:
        for m in messages:
            h = ec.codes_grib_new_from_samples(f"regular_ll_sfc_grib{edition}")
            try:
                if "centre" in m:
                    ec.codes_set(h, "centre", m["centre"])
                if m.get("member") is not None:
                    ec.codes_set(h, "productDefinitionTemplateNumber", 1)
                    ec.codes_set(h, "typeOfEnsembleForecast", 3)
                    ec.codes_set(h, "perturbationNumber", m["member"])
                    ec.codes_set(h, "numberOfForecastsInEnsemble", 10)
                for k, v in m["grid"].items():
                    ec.codes_set(h, k, v)
                param = m["param"]
                if isinstance(param, int):
                    ec.codes_set(h, "paramId", param)
                elif param[0] == "table":
                    ec.codes_set(h, "table2Version", param[1])
                    ec.codes_set(h, "indicatorOfParameter", param[2])
                else:
                    ec.codes_set(h, "discipline", param[0])
                    ec.codes_set(h, "parameterCategory", param[1])
                    ec.codes_set(h, "parameterNumber", param[2])
                level_type, level = m["level"]
                ec.codes_set(h, "typeOfLevel", level_type)
                ec.codes_set(h, "level", level)
                ec.codes_set(h, "dataDate", m.get("date", 20270301))
                ec.codes_set(h, "dataTime", m.get("time", 0))
                ec.codes_set(h, "stepUnits", 1)
                ec.codes_set(h, "step", m.get("step", 0))
                ec.codes_set(h, "bitsPerValue", m.get("bits", 24))
                if "packing" in m:
                    ec.codes_set(h, "packingType", m["packing"])
                values = np.asarray(m["values"], dtype=np.float64)
                if np.isnan(values).any():
                    ec.codes_set(h, "bitmapPresent", 1)
                    ec.codes_set(h, "missingValue", MISSING)
                    values = np.where(np.isnan(values), MISSING, values)
                ec.codes_set_values(h, values.ravel())
                ec.codes_write(h, f)
            finally:
                ec.codes_release(h)


def bare_values(path, index=0):
    """(values, keys) of message ``index`` of a GRIB file, read with eccodes alone
    (``codes_get_values``), multi-field support on: the independent reading the tests compare
    windcur with."""
    import eccodes as ec

    ec.codes_grib_multi_support_on()
    with open(path, "rb") as f:
        k = 0
        try:
            while True:
                h = ec.codes_grib_new_from_file(f)
                if h is None:
                    raise IndexError(index)
                try:
                    if k == index:
                        keys = {key: ec.codes_get(h, key) for key in (
                            "shortName", "Ni", "Nj", "latitudeOfFirstGridPointInDegrees",
                            "longitudeOfFirstGridPointInDegrees",
                            "latitudeOfLastGridPointInDegrees",
                            "longitudeOfLastGridPointInDegrees", "iScansNegatively",
                            "jScansPositively", "validityDate", "validityTime", "missingValue",
                            "bitmapPresent")}
                        return ec.codes_get_values(h), keys
                finally:
                    ec.codes_release(h)
                k += 1
        finally:
            ec.codes_grib_multi_support_reset_file(f)


def messages_of(path, wanted, first=None):
    """Indices of the messages whose shortName and typeOfLevel/level are ``wanted``
    ((shortName, typeOfLevel, level) tuples), by a bare eccodes scan (stopping once each has
    ``first`` indices, if given)."""
    import eccodes as ec

    ec.codes_grib_multi_support_on()
    out = {}
    with open(path, "rb") as f:
        k = 0
        try:
            while True:
                h = ec.codes_grib_new_from_file(f)
                if h is None:
                    break
                key = (ec.codes_get(h, "shortName"), ec.codes_get(h, "typeOfLevel"),
                       ec.codes_get(h, "level"))
                if key in wanted:
                    out.setdefault(key, []).append(k)
                ec.codes_release(h)
                k += 1
                if first is not None and len(out) == len(wanted) and \
                        all(len(v) >= first for v in out.values()):
                    break
        finally:
            ec.codes_grib_multi_support_reset_file(f)
    return out
