"""Gridded forecast fields (wind, waves, ocean currents) and their sampling at points in time.

A :class:`Forecast` holds fields on regular latitude/longitude grids with a time axis (and an
optional ensemble-member axis), in windcur's vocabulary:

=================  =========================================================================
``wind_u_ms``      10 m wind, eastward component [m/s] (speed and direction become u/v)
``wind_v_ms``      10 m wind, northward component [m/s]
``wave_height_m``  significant wave height Hs [m], of the wind sea or of the total sea
``wave_period_s``  wave period [s]: a mean period (Tm01, Tm-1,0) or the peak period Tp
``wave_from_deg``  wave direction, where the waves come FROM [deg true]
``current_u_ms``   surface current, eastward component [m/s]
``current_v_ms``   surface current, northward component [m/s]
=================  =========================================================================

Each field keeps its provenance (file, the file's own parameter names, level, and for waves
which sea and which period, docs/method.md §7a). :meth:`Forecast.sample` interpolates at points
and times: bilinear in space, linear in time, vectors (wind, current) and wave directions (as
unit vectors) by components, never as angles. A cell corner without data is left out and the
remaining weights renormalised; a point with no valid corner has no data, and the reason
(:class:`NoData`) is given per point so that a caller can fall back to another source and say
why.

Pure numpy. :meth:`Forecast.from_xarray` imports xarray inside; the GRIB and NetCDF readers are
in :mod:`windcur.io.forecast`. The variable-name and unit tables for NetCDF-like data sets (CF
``standard_name`` first, then common names) live here so that the NetCDF reader and
``from_xarray`` share one set of rules.

References
----------
.. [1] CF Conventions 1.11, sections 4 (coordinates), 4.4 (time), 5.6 (grid mappings) and the
   CF Standard Name Table, https://cfconventions.org.
.. [2] WMO Manual on Codes, FM 92 GRIB edition 2, code table 4.2 (discipline 0 category 2:
   momentum; discipline 10 categories 0: waves and 1: currents).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from datetime import datetime, timezone
from enum import IntEnum
from typing import Protocol

import numpy as np

from windcur import constants as K
from windcur.errors import InputError, MissingDependencyError, WindcurError
from windcur.physics import wrap360

FIELD_NAMES = ("wind_u_ms", "wind_v_ms", "wave_height_m", "wave_period_s", "wave_from_deg",
               "current_u_ms", "current_v_ms")

#: Sampling groups: a vector pair is sampled with one mask (a corner lacking either component
#: is left out of both).
GROUPS = {
    "wind": ("wind_u_ms", "wind_v_ms"),
    "wave_height": ("wave_height_m",),
    "wave_period": ("wave_period_s",),
    "wave_direction": ("wave_from_deg",),
    "current": ("current_u_ms", "current_v_ms"),
}

WIND_SEA, TOTAL_SEA = "wind-sea", "total-sea"
MEAN_PERIOD, PEAK_PERIOD = "mean", "peak"

_EPS_CELL = 1e-6  #: tolerance [cells] for a point on the edge of a grid (rounding of degrees)


class NotReadError(WindcurError):
    """A passage reaches places or times that a forecast's files cover but that were not read
    (the reader was given a smaller area or time window): read the files again with ``bbox``
    and ``times`` covering :attr:`bbox` and :attr:`times`.

    Attributes
    ----------
    bbox : tuple
        (west, south, east, north) [deg] of the places the passage samples.
    times : tuple
        (first, last) [POSIX s] of the times it samples.
    """

    def __init__(self, bbox, times):
        self.bbox, self.times = tuple(bbox), tuple(times)
        super().__init__(
            f"the passage samples the forecast at {time_text(times[0])} to "
            f"{time_text(times[1])} within {_lat_text(bbox[1])}-{_lat_text(bbox[3])} "
            f"{_lon_text(bbox[0])}-{_lon_text(bbox[2])}: beyond the area or times read from its "
            "files: expected them read with a larger area and time window")


class NoData(IntEnum):
    """Why a point has no value from a forecast field (0: it has one)."""

    OK = 0
    NOT_IN_FORECAST = 1  #: the forecast has no such field
    OUTSIDE_AREA = 2  #: outside the field's grid
    BEFORE_FIRST_STEP = 3  #: before the field's first valid time
    AFTER_LAST_STEP = 4  #: after the field's last valid time
    MASKED = 5  #: every cell corner around the point is masked (land, ice, no data)
    NOT_DECODED = 6  #: covered by the file, but outside the area or times that were read


# --------------------------------------------------------------------------------------------
# Grids
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Grid:
    """A regular latitude/longitude grid, rows south to north, columns west to east.

    Longitudes are taken modulo 360 from ``lon0_deg``, so a grid may start anywhere (0-360 or
    -180-180 conventions alike) and a regional grid may cross the antimeridian. ``wraps``: the
    columns go all the way round (a global grid), so the last column's east neighbour is the
    first column.
    """

    lat0_deg: float  #: latitude of the first (southernmost) row [deg]
    dlat_deg: float  #: row spacing, > 0 [deg] (any value for one row)
    nlat: int
    lon0_deg: float  #: longitude of the first (westernmost) column, in [-180, 180) [deg]
    dlon_deg: float  #: column spacing, > 0 [deg] (any value for one column)
    nlon: int
    wraps: bool = False

    @property
    def lat_deg(self) -> np.ndarray:
        """Row latitudes, south to north [deg]."""
        return self.lat0_deg + self.dlat_deg * np.arange(self.nlat)

    @property
    def lon_deg(self) -> np.ndarray:
        """Column longitudes, west to east, in [-180, 180) [deg]."""
        return wrap180(self.lon0_deg + self.dlon_deg * np.arange(self.nlon))

    @property
    def north_deg(self) -> float:
        return self.lat0_deg + self.dlat_deg * (self.nlat - 1)

    @property
    def east_deg(self) -> float:
        return float(wrap180(self.lon0_deg + self.dlon_deg * (self.nlon - 1)))

    def same_as(self, other: Grid) -> bool:
        """The same rows and columns, to a thousandth of a cell."""
        tol = 1e-3 * min(self.dlat_deg, self.dlon_deg, other.dlat_deg, other.dlon_deg)
        return (self.nlat == other.nlat and self.nlon == other.nlon
                and self.wraps == other.wraps
                and abs(self.lat0_deg - other.lat0_deg) <= tol
                and abs(float(wrap180(self.lon0_deg - other.lon0_deg))) <= tol
                and (self.nlat == 1 or abs(self.dlat_deg - other.dlat_deg) <= tol / self.nlat)
                and (self.nlon == 1 or abs(self.dlon_deg - other.dlon_deg) <= tol / self.nlon))

    def area_text(self) -> str:
        """The grid's area for a message, e.g. ``10.00N-40.00N 70.00W-10.00W`` or ``global``."""
        if self.nlat == 1 and self.nlon == 1:
            return f"{_lat_text(self.lat0_deg)} {_lon_text(self.lon0_deg)} (one point)"
        lat = f"{_lat_text(self.lat0_deg)}-{_lat_text(self.north_deg)}"
        if self.wraps:
            return f"{lat}, all longitudes"
        return f"{lat} {_lon_text(self.lon0_deg)}-{_lon_text(self.east_deg)}"

    def resolution_text(self) -> str:
        if self.nlat == 1 and self.nlon == 1:
            return "one point"
        return f"{self.dlat_deg:.4g}° × {self.dlon_deg:.4g}°"

    def crop(self, bbox):
        """Rows and columns covering ``bbox`` = (west, south, east, north) [deg] plus one cell
        of margin on each side; west > east crosses the antimeridian.

        Returns ``(rows, cols, grid)``: a slice of rows, an index array of columns (it may wrap
        round a global grid) and the cropped grid. An axis that does not meet the box is kept
        whole (its points are then outside the box anyway).
        """
        west, south, east, north = (float(v) for v in bbox)
        rows = slice(0, self.nlat)
        if self.nlat > 1:
            lo = int(np.floor((south - self.lat0_deg) / self.dlat_deg + _EPS_CELL)) - 1
            hi = int(np.ceil((north - self.lat0_deg) / self.dlat_deg - _EPS_CELL)) + 1
            lo, hi = max(lo, 0), min(hi, self.nlat - 1)
            if lo <= hi:
                rows = slice(lo, hi + 1)
        cols = np.arange(self.nlon)
        span = (east - west) % 360.0
        whole_round = span == 0.0 and east != west or span >= 360.0 - self.dlon_deg
        if self.nlon > 1 and not whole_round:
            start = ((west - self.lon0_deg) % 360.0) / self.dlon_deg
            if self.wraps:
                first = int(np.floor(start + _EPS_CELL)) - 1
                last = int(np.ceil(start + span / self.dlon_deg - _EPS_CELL)) + 1
                count = last - first + 1
                if count < self.nlon:
                    cols = (first + np.arange(count)) % self.nlon
            else:
                best = None
                width = (self.nlon - 1)
                for shift in (-360.0 / self.dlon_deg, 0.0):
                    a = start + shift
                    lo = max(int(np.floor(a + _EPS_CELL)) - 1, 0)
                    hi = min(int(np.ceil(a + span / self.dlon_deg - _EPS_CELL)) + 1, width)
                    if lo <= hi and (best is None or hi - lo > best[1] - best[0]):
                        best = (lo, hi)
                if best is not None:
                    cols = np.arange(best[0], best[1] + 1)
        nlat = rows.stop - rows.start
        wraps = self.wraps and len(cols) == self.nlon
        grid = Grid(self.lat0_deg + rows.start * self.dlat_deg, self.dlat_deg, nlat,
                    float(wrap180(self.lon0_deg + cols[0] * self.dlon_deg)), self.dlon_deg,
                    len(cols), wraps)
        return rows, cols, grid


def grid_from_axes(lat_deg, lon_deg, what="the grid"):
    """A :class:`Grid` from 1-D coordinate axes (any order, any longitude convention) and the
    index orders that put data rows south→north and columns west→east.

    Raises ``ValueError`` with the reason when an axis is not evenly spaced.
    """
    lat = np.asarray(lat_deg, dtype=np.float64).ravel()
    lon = np.asarray(lon_deg, dtype=np.float64).ravel()
    if lat.size == 0 or lon.size == 0:
        raise ValueError(f"{what} has no rows or no columns")
    if not (np.isfinite(lat).all() and np.isfinite(lon).all()):
        raise ValueError(f"{what} has latitudes or longitudes that are not numbers")
    if np.abs(lat).max() > 90.0 + 1e-9:
        raise ValueError(f"{what} has latitudes beyond ±90°")
    row_order = np.arange(lat.size)
    if lat.size > 1 and lat[-1] < lat[0]:
        row_order = row_order[::-1]
        lat = lat[::-1]
    dlat = _spacing(lat, f"{what}: latitudes")
    col_order = np.arange(lon.size)
    if lon.size > 1:
        steps = np.diff(lon)
        if np.all(np.mod(-steps, 360.0) < 180.0) and not np.all(np.mod(steps, 360.0) < 180.0):
            col_order = col_order[::-1]  # east to west
            lon = lon[::-1]
        unwrapped = lon[0] + np.concatenate(([0.0], np.cumsum(np.mod(np.diff(lon), 360.0))))
        dlon = _spacing(unwrapped, f"{what}: longitudes")
        span = dlon * lon.size
        if span > 360.0 + 1e-3 * dlon:
            if abs(dlon * (lon.size - 1) - 360.0) <= 1e-3 * dlon:  # first column repeated last
                col_order = col_order[:-1]
                lon = lon[:-1]
            else:
                raise ValueError(f"{what}: longitudes go round more than once")
        wraps = abs(dlon * lon.size - 360.0) <= 1e-3 * dlon
    else:
        dlon, wraps = 1.0, False
    grid = Grid(float(lat[0]), dlat, lat.size, float(wrap180(lon[0])), dlon, lon.size, wraps)
    return grid, row_order, col_order


def _spacing(values, what):
    """The even spacing of increasing ``values`` (1.0 for a single value)."""
    if values.size == 1:
        return 1.0
    step = (values[-1] - values[0]) / (values.size - 1)
    if not step > 0:
        raise ValueError(f"{what} repeat: expected distinct values")
    if np.abs(np.diff(values) - step).max() > 1e-3 * step:
        raise ValueError(f"{what} are not evenly spaced: expected a regular "
                         "latitude/longitude grid")
    return float(step)


def wrap180(lon_deg):
    """Longitudes in [-180, 180) [deg]."""
    out = np.mod(np.asarray(lon_deg, dtype=np.float64) + 180.0, 360.0) - 180.0
    return out if out.ndim else float(out)


def _lat_text(lat):
    return f"{abs(lat):.2f}{'S' if lat < 0 else 'N'}"


def _lon_text(lon):
    lon = float(wrap180(lon))
    return f"{abs(lon):.2f}{'W' if lon < 0 else 'E'}"


def bbox_contains(outer, inner) -> bool:
    """Whether box ``inner`` lies within box ``outer`` (both (west, south, east, north) [deg],
    west > east across the antimeridian)."""
    w0, s0, e0, n0 = outer
    w1, s1, e1, n1 = inner
    if s1 < s0 or n1 > n0:
        return False
    return (w1 - w0) % 360.0 + (e1 - w1) % 360.0 <= (e0 - w0) % 360.0 + 1e-9


def bbox_union(a, b):
    """The smallest box holding boxes ``a`` and ``b`` (each less than half way round)."""
    return bbox_of([a[1], a[3], b[1], b[3]], [a[0], a[2], b[0], b[2]])


def position_text(lat_deg, lon_deg) -> str:
    """A position for a message, e.g. ``18.52N 60.12W``."""
    return f"{_lat_text(float(lat_deg))} {_lon_text(float(lon_deg))}"


def bbox_of(lat_deg, lon_deg):
    """The smallest box (west, south, east, north) [deg] holding the points; west > east when it
    crosses the antimeridian. The longitudes' largest gap is left outside the box."""
    lat = np.asarray(lat_deg, dtype=np.float64).ravel()
    lon = np.sort(np.mod(np.asarray(lon_deg, dtype=np.float64).ravel(), 360.0))
    if lat.size == 0:
        raise ValueError("no points")
    gaps = np.diff(np.concatenate((lon, [lon[0] + 360.0])))
    k = int(np.argmax(gaps))
    east, west = lon[k], lon[(k + 1) % lon.size]
    return (float(wrap180(west)), float(lat.min()), float(wrap180(east)), float(lat.max()))


# --------------------------------------------------------------------------------------------
# Times
# --------------------------------------------------------------------------------------------

_UNIT_SECONDS = {"s": 1, "sec": 1, "secs": 1, "second": 1, "seconds": 1,
                 "min": 60, "mins": 60, "minute": 60, "minutes": 60,
                 "h": 3600, "hr": 3600, "hrs": 3600, "hour": 3600, "hours": 3600,
                 "d": 86400, "day": 86400, "days": 86400}
_CF_EPOCH = re.compile(r"^\s*(\d{1,4})-(\d{1,2})-(\d{1,2})(?:[ T]+(\d{1,2}):(\d{1,2})"
                       r"(?::(\d{1,2}(?:\.\d*)?))?)?\s*(Z|UTC|GMT|[+-]\d{1,2}(?::?\d{2})?)?\s*$",
                       re.IGNORECASE)
_CALENDARS = ("standard", "gregorian", "proleptic_gregorian")


def cf_times(values, units, calendar=None):
    """CF time coordinate values (``<unit> since <epoch>``) as ``datetime64[s]`` UTC.

    Raises ``ValueError`` naming what could not be read (the unit, the epoch, the calendar).
    """
    if calendar is not None and str(calendar).strip().lower() not in _CALENDARS:
        raise ValueError(f"calendar {str(calendar)!r} is not one windcur reads: expected "
                         "standard, gregorian or proleptic_gregorian")
    m = re.match(r"^\s*(\w+)\s+since\s+(.+)$", str(units), re.IGNORECASE)
    if m is not None and m.group(1).lower().rstrip("s") in ("month", "year", "common_year"):
        raise ValueError(f"time units {str(units)!r}: {m.group(1)} have no fixed length: "
                         "expected seconds, minutes, hours or days since a time")
    if m is None or m.group(1).lower() not in _UNIT_SECONDS:
        raise ValueError(f"time units {str(units)!r} are not '<unit> since <time>': expected "
                         "e.g. 'hours since 1900-01-01 00:00:00'")
    scale = _UNIT_SECONDS[m.group(1).lower()]
    e = _CF_EPOCH.match(m.group(2))
    if e is None:
        raise ValueError(f"time units {str(units)!r}: the reference time is not a date: expected "
                         "e.g. 1970-01-01 00:00:00")
    y, mo, d, hh, mi, ss, zone = e.groups()
    sec = float(ss or 0)
    epoch = np.datetime64(f"{int(y):04d}-{int(mo):02d}-{int(d):02d}T{int(hh or 0):02d}:"
                          f"{int(mi or 0):02d}:{int(sec):02d}", "s")
    offset = 0
    if zone and zone.upper() not in ("Z", "UTC", "GMT"):
        z = zone.replace(":", "")
        sign = -1 if z[0] == "-" else 1
        digits = z[1:]
        hours, minutes = (int(digits[:-2] or 0), int(digits[-2:])) if len(digits) > 2 \
            else (int(digits), 0)
        offset = sign * (hours * 3600 + minutes * 60)
    v = np.asarray(values, dtype=np.float64) * scale + (sec - int(sec)) - offset
    if not np.isfinite(v).all():
        raise ValueError("time values that are not finite numbers (missing or infinite times)")
    far = np.abs(v) > _CF_SPAN_S  # beyond, int64 seconds would overflow without a word
    if far.any():
        raise ValueError(f"a time value of {float(np.asarray(values).ravel()[np.argmax(far)]):g} "
                         f"{m.group(1)} since {m.group(2).strip()} is more than 10 000 years "
                         "from it: expected times within a few centuries of the reference")
    return epoch + np.round(v).astype("timedelta64[s]")


_CF_SPAN_S = 10000 * 366 * 86400.0  #: 10 000 years [s], more than any forecast's span


def to_seconds(time) -> np.ndarray:
    """POSIX seconds [s] (float64) from ``datetime64`` values, POSIX seconds or aware
    ``datetime`` objects."""
    if isinstance(time, datetime):
        return np.float64(_aware(time).timestamp())
    a = np.asarray(time)
    if a.dtype.kind == "M":
        return (a - np.datetime64(0, "s")) / np.timedelta64(1, "s")
    if a.dtype == object:
        return np.vectorize(lambda t: _aware(t).timestamp(), otypes=[np.float64])(a)
    if a.dtype.kind == "U":  # ISO 8601 text, UTC ("Z" allowed)
        return to_seconds(np.char.rstrip(np.char.rstrip(a, "Z"), "z").astype("datetime64[s]"))
    return a.astype(np.float64)


def _valid_seconds(time) -> np.ndarray:
    """:func:`to_seconds`, and a ValueError for a time that is NaT, NaN or infinite."""
    tsec = to_seconds(time)
    bad = ~np.isfinite(tsec)
    if np.any(bad):
        k = int(np.argmax(np.ravel(bad)))
        raise ValueError(f"time: {np.ravel(np.asarray(time))[k]} at position {k}: expected "
                         "valid times (datetime64, POSIX seconds or datetime)")
    return tsec


def _aware(t: datetime) -> datetime:
    """A datetime without a zone is taken as UTC."""
    return t if t.tzinfo is not None else t.replace(tzinfo=timezone.utc)


def time_text(seconds) -> str:
    """ISO 8601 UTC to the minute, rounded to the nearest minute: ``2027-03-08T00:00Z``."""
    t = np.datetime64(int(np.floor(float(seconds) / 60.0 + 0.5)), "m")
    return f"{np.datetime_as_string(t, unit='m')}Z"


# --------------------------------------------------------------------------------------------
# Fields
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Field:
    """One gridded quantity: ``values[member, time, row, column]`` (float32, NaN = no data)."""

    name: str  #: one of :data:`FIELD_NAMES`
    grid: Grid  #: the grid of ``values`` (cropped if the reader was given an area)
    time_s: np.ndarray  #: valid times, increasing, POSIX seconds [s] (float64)
    values: np.ndarray  #: float32, shape (members, times, nlat, nlon)
    members: np.ndarray | None = None  #: ensemble perturbation numbers, or None
    provenance: dict = field(default_factory=dict)
    full_grid: Grid | None = None  #: the grid in the file, before cropping
    available_s: tuple | None = None  #: (first, last) valid time in the files [s]

    def __post_init__(self):
        if self.full_grid is None:
            object.__setattr__(self, "full_grid", self.grid)
        if self.available_s is None and len(self.time_s):
            object.__setattr__(self, "available_s", (float(self.time_s[0]),
                                                     float(self.time_s[-1])))

    @property
    def times(self) -> np.ndarray:
        """Valid times as ``datetime64[s]``."""
        return np.datetime64(0, "s") + np.round(self.time_s).astype("timedelta64[s]")

    def range_text(self) -> str:
        first, last = self.available_s
        return time_text(first) if first == last else f"{time_text(first)} to {time_text(last)}"


@dataclass(frozen=True)
class Piece:
    """A part of one field as a reader found it (one variable of one file), before the pieces
    of several files are put together by :func:`assemble`.

    ``role`` is (group, slot, rank): the group (``wind``, ``wave_height``...), the slot within it
    (0/1 for a vector's components, or speed/direction for wind given so), and a rank: the
    lowest rank found is the one used (the wind-sea partition before the total sea, 10 m wind
    before surface wind before speed and direction, the shallowest current).
    """

    role: tuple  #: (group, slot, (rank, depth [m]))
    name: str  #: the field it becomes (``wind_u_ms``...), or ``wind_speed_ms``/``wind_from_deg``
    source: str
    grid: Grid
    time_s: np.ndarray
    values: np.ndarray  #: float32 (members, times, nlat, nlon)
    members: np.ndarray | None
    provenance: dict
    full_grid: Grid | None = None
    available_s: tuple | None = None


#: (group, slot) -> field name; wind given as speed and direction is converted to u/v.
_SLOT_NAMES = {("wind", 0): "wind_u_ms", ("wind", 1): "wind_v_ms",
               ("wave_height", 0): "wave_height_m", ("wave_period", 0): "wave_period_s",
               ("wave_direction", 0): "wave_from_deg",
               ("current", 0): "current_u_ms", ("current", 1): "current_v_ms"}


def duplicate_warning(later, earlier, names, count):
    """The warning for ``count`` valid times of parameters ``names`` in file ``later`` that an
    earlier file already gave (the first file given wins)."""
    what = ", ".join(sorted(set(names)))
    return (f"{later}: {count} field{'s' if count != 1 else ''} ({what}) at valid times also in "
            f"{earlier}: the first file's used")


def assemble(pieces, warnings=(), sources=()):
    """A :class:`Forecast` from the pieces readers found, in the order of the files given.

    Per group the best rank found is used (see :class:`Piece`); pieces of one role from several
    files are joined along time (and members) when their grids agree, the first file winning
    where two give the same valid time. A vector's components are kept at the valid times both
    have. Wind given as speed and direction becomes u/v.
    """
    warnings = list(warnings)
    by_role = {}
    for p in pieces:
        by_role.setdefault(p.role, []).append(p)
    fields = {}
    for group, slots in (("wind", (0, 1)), ("wave_height", (0,)), ("wave_period", (0,)),
                         ("wave_direction", (0,)), ("current", (0, 1))):
        ranks = sorted({r[2] for r in by_role if r[0] == group})
        chosen = None
        for rank in ranks:
            if all((group, s, rank) in by_role for s in slots):
                chosen = rank
                break
            have = [p for s in slots for p in by_role.get((group, s, rank), [])[:1]]
            lacking = [_SLOT_NAMES[(group, s)] for s in slots if (group, s, rank) not in by_role]
            warnings.append(f"{have[0].source}: {_label(have[0])} has no other component "
                            f"({lacking[0]}) in the files given: not used")
        if chosen is None:
            continue
        parts = [_join(by_role[(group, s, chosen)], warnings) for s in slots]
        if len(parts) == 2:
            parts = _align_pair(parts, warnings)
            if parts is None:
                continue
            if parts[0].name == "wind_speed_ms":
                parts = _speed_direction_to_uv(parts)
        for s, f in zip(slots, parts):
            fields[_SLOT_NAMES[(group, s)]] = f
    return Forecast(fields, warnings, tuple(sources))


def _join(pieces, warnings):
    """One :class:`Field` from the pieces of one role (several files, first wins)."""
    first = pieces[0]
    keep = [first]
    for p in pieces[1:]:
        if not p.grid.same_as(first.grid) or not p.full_grid.same_as(first.full_grid):
            warnings.append(f"{p.source}: {_label(p)} is on another grid "
                            f"({p.full_grid.resolution_text()}, {p.full_grid.area_text()}) than in "
                            f"{first.source} ({first.full_grid.resolution_text()}, "
                            f"{first.full_grid.area_text()}): not used")
            continue
        if (p.members is None) != (first.members is None):
            warnings.append(f"{p.source}: {_label(p)} mixes ensemble "
                            f"members and a single forecast with {first.source}: not used")
            continue
        keep.append(p)
    if len(keep) == 1:
        return _field_of(first, first.time_s, first.values, first.members,
                         first.available_s)
    times = np.unique(np.concatenate([p.time_s for p in keep]))
    members = None
    if first.members is not None:
        members = np.unique(np.concatenate([p.members for p in keep]))
    nm = 1 if members is None else len(members)
    out = np.full((nm, len(times), first.grid.nlat, first.grid.nlon), np.nan, dtype=np.float32)
    filled = np.zeros((nm, len(times)), dtype=bool)
    for p in keep:
        ti = np.searchsorted(times, p.time_s)
        mi = np.zeros(1, dtype=np.int64) if members is None else np.searchsorted(members, p.members)
        have = np.isfinite(p.values).any(axis=(2, 3))  # (pm, pt): a step the piece really gives
        clash = filled[np.ix_(mi, ti)] & have
        if clash.any():
            earlier = next(q.source for q in keep if q is not p)
            warnings.append(duplicate_warning(p.source, earlier,
                                              [_label(p)],
                                              int(clash.sum())))
        take = have & ~filled[np.ix_(mi, ti)]
        for a, b in zip(*np.nonzero(take)):
            out[mi[a], ti[b]] = p.values[a, b]
        filled[np.ix_(mi, ti)] |= take
    avail = (min(p.available_s[0] for p in keep), max(p.available_s[1] for p in keep))
    prov = dict(first.provenance)
    prov["files"] = list(dict.fromkeys(p.source for p in keep))
    return _field_of(replace(first, provenance=prov), times, out, members, avail)


def _field_of(piece, time_s, values, members, available_s):
    return Field(piece.name, piece.grid, np.asarray(time_s, dtype=np.float64),
                 np.ascontiguousarray(values, dtype=np.float32), members,
                 dict(piece.provenance), piece.full_grid or piece.grid, available_s)


def _align_pair(parts, warnings):
    """The two components at the valid times (and members) both have, on one grid."""
    a, b = parts
    if not a.grid.same_as(b.grid):
        warnings.append(f"{_where(a)}: {_label(a)} and {_label(b)} ({_where(b)}) are on "
                        "different grids: not used")
        return None
    common = np.intersect1d(a.time_s, b.time_s)
    if len(common) == 0:
        warnings.append(f"{_where(a)}: {_label(a)} and {_label(b)} ({_where(b)}) have no valid "
                        "time in common: not used")
        return None
    out = []
    for f, other in ((a, b), (b, a)):
        drop = np.setdiff1d(f.time_s, common)
        if len(drop):
            warnings.append(f"{_where(f)}: {_label(f)}: {len(drop)} valid time"
                            f"{'s' if len(drop) != 1 else ''} (first {time_text(drop[0])}) "
                            f"without {_label(other)}: not used")
        keep = np.isin(f.time_s, common)
        values = f.values[:, keep]
        members = f.members
        if a.members is not None and b.members is not None:
            mm = np.intersect1d(a.members, b.members)
            values = values[np.isin(f.members, mm)]
            members = mm
        out.append(Field(f.name, f.grid, f.time_s[keep], np.ascontiguousarray(values),
                         members, f.provenance, f.full_grid, f.available_s))
    return out


def _label(f):
    """A field's or piece's own name in its file (``10u``, ``u10``...)."""
    return f.provenance.get("label", f.name)


def _where(f):
    files = f.provenance.get("files")
    return files[0] if files else f.provenance.get("source", "the forecast")


def value_problem(piece: Piece) -> str | None:
    """What is wrong with the values of a piece, in words, or None: infinities (a masked cell
    is NaN, never infinite; a float64 beyond float32's range becomes one), negative wind
    speeds."""
    v = piece.values
    label = piece.provenance.get("label", piece.name)
    bad = np.isinf(v)
    if bad.any():
        t = piece.time_s[np.argwhere(bad)[0][1]]
        return (f"{label} has infinite values (the first valid {time_text(t)}): expected finite "
                "numbers, masked cells as missing data")
    if piece.name == "wind_speed_ms":
        with np.errstate(invalid="ignore"):
            bad = v < 0
        if bad.any():
            k = tuple(np.argwhere(bad)[0])
            return (f"{label} has a negative wind speed ({float(v[k]):.4g} m/s, valid "
                    f"{time_text(piece.time_s[k[1]])}): expected a wind speed ≥ 0")
    return None


def _speed_direction_to_uv(parts):
    """u, v [m/s] from wind speed [m/s] and the direction it comes FROM [deg true]."""
    speed, frm = parts
    rad = np.radians(frm.values.astype(np.float64))
    s = speed.values.astype(np.float64)
    u = (-s * np.sin(rad)).astype(np.float32)
    v = (-s * np.cos(rad)).astype(np.float32)
    prov = dict(speed.provenance)
    prov["converted"] = (f"from the wind speed ({speed.provenance.get('label', 'speed')}) and "
                         f"direction ({frm.provenance.get('label', 'direction')})")
    return [replace(speed, name="wind_u_ms", values=u, provenance=prov),
            replace(speed, name="wind_v_ms", values=v, provenance=prov)]


# --------------------------------------------------------------------------------------------
# The forecast and its sampling
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ForecastSample:
    """Conditions sampled from a forecast at points; NaN where there is no data, and why.

    Arrays have the shape of the points (a leading member axis when an ensemble forecast is
    sampled for all its members).
    """

    wind_u_ms: np.ndarray  #: [m/s]
    wind_v_ms: np.ndarray  #: [m/s]
    wind_speed_ms: np.ndarray  #: [m/s]
    wind_from_deg: np.ndarray  #: where the wind comes FROM [deg true]
    wave_height_m: np.ndarray  #: significant height Hs [m] (see ``wave_sea``)
    wave_period_s: np.ndarray  #: [s] (see ``wave_period_kind``)
    wave_from_deg: np.ndarray  #: where the waves come FROM [deg true]
    current_u_ms: np.ndarray  #: [m/s]
    current_v_ms: np.ndarray  #: [m/s]
    current_set_deg: np.ndarray  #: where the water goes TO [deg true]
    current_drift_kn: np.ndarray  #: [kn]
    no_data: dict  #: group (``wind``, ``wave_height``, ...) -> int8 array of :class:`NoData`
    wave_sea: str | None  #: ``wind-sea`` or ``total-sea`` (of the height), None without waves
    wave_period_sea: str | None
    wave_period_kind: str | None  #: ``mean`` or ``peak``
    wave_direction_sea: str | None
    forecast: Forecast = field(repr=False)

    def why(self, group: str, code) -> str:
        """Words for a :class:`NoData` code of a group, for a message."""
        return self.forecast.why(group, code)


class Forecast:
    """Gridded wind, waves and currents with a time axis; see the module docstring.

    Parameters
    ----------
    fields : dict
        Field name (:data:`FIELD_NAMES`) -> :class:`Field`. A vector's two components must be
        on one grid with one time axis.
    warnings : list of str
        What the readers had to say (duplicates, parameters left out...).
    sources : tuple of str
        The files (or data sets) it was read from, in order.
    """

    def __init__(self, fields, warnings=(), sources=()):
        unknown = set(fields) - set(FIELD_NAMES)
        if unknown:
            raise ValueError(f"unknown forecast fields {sorted(unknown)}: expected {FIELD_NAMES}")
        for group, names in GROUPS.items():
            present = [n for n in names if n in fields]
            if 0 < len(present) < len(names):
                raise ValueError(f"{group}: {present[0]} without "
                                 f"{next(n for n in names if n not in fields)}")
            if len(present) == 2:
                a, b = fields[names[0]], fields[names[1]]
                if not (a.grid.same_as(b.grid) and np.array_equal(a.time_s, b.time_s)
                        and a.values.shape == b.values.shape):
                    raise ValueError(f"{names[0]} and {names[1]} must share one grid, one time "
                                     "axis and the same members")
        members = [f.members for f in fields.values() if f.members is not None]
        for m in members[1:]:
            if not np.array_equal(m, members[0]):
                raise ValueError("fields with different ensemble members")
        self.fields = dict(fields)
        self.warnings = list(warnings)
        self.sources = tuple(sources)
        self.members = members[0] if members else None

    def __contains__(self, name):
        return name in self.fields

    def __repr__(self):
        names = ", ".join(self.fields) or "no fields"
        return f"Forecast({names}; from {', '.join(self.sources) or 'arrays'})"

    @property
    def has_wind(self) -> bool:
        return "wind_u_ms" in self.fields

    @property
    def has_waves(self) -> bool:
        return "wave_height_m" in self.fields

    @property
    def has_current(self) -> bool:
        return "current_u_ms" in self.fields

    def group_field(self, group: str) -> Field | None:
        """The (first) field of a sampling group, or None."""
        return self.fields.get(GROUPS[group][0])

    def _main_field(self, name=None):
        if name is not None:
            return self.fields[name]
        for n in ("wind_u_ms", "wave_height_m", "current_u_ms", "wave_period_s", "wave_from_deg"):
            if n in self.fields:
                return self.fields[n]
        raise ValueError("the forecast has no fields")

    def area(self, name=None) -> Grid:
        """The grid of a field as the file has it (before any cropping); by default the wind's,
        else the waves', else the current's."""
        return self._main_field(name).full_grid

    def area_text(self, name=None) -> str:
        return self.area(name).area_text()

    def time_range(self, name=None) -> tuple:
        """(first, last) valid time in the files, ``datetime64[s]``."""
        first, last = self._main_field(name).available_s
        return (np.datetime64(round(first), "s"), np.datetime64(round(last), "s"))

    def range_text(self, name=None) -> str:
        return self._main_field(name).range_text()

    def why(self, group: str, code) -> str:
        """Words for a :class:`NoData` code of a group, e.g. ``after the forecast's last step
        2027-03-08T00:00Z``."""
        code = NoData(int(code))
        f = self.group_field(group)
        if code == NoData.NOT_IN_FORECAST or f is None:
            return f"the forecast has no {group.replace('_', ' ')}"
        if code == NoData.OUTSIDE_AREA:
            return f"outside the forecast's area {f.full_grid.area_text()}"
        if code == NoData.BEFORE_FIRST_STEP:
            return f"before the forecast's first step {time_text(f.available_s[0])}"
        if code == NoData.AFTER_LAST_STEP:
            return f"after the forecast's last step {time_text(f.available_s[1])}"
        if code == NoData.MASKED:
            return "on masked cells of the forecast (no data there)"
        if code == NoData.NOT_DECODED:
            return "outside the area and times read from the forecast"
        return "in the forecast"

    def extended(self, later: Forecast) -> Forecast | None:
        """This forecast with the valid times of ``later`` (read from the same files for
        later times, on the same crop) joined on; this one wins where both have a time. None
        when a field's grid differs (read the files again instead)."""
        fields = dict(self.fields)
        for name, g in later.fields.items():
            f = fields.get(name)
            if f is None:
                fields[name] = g
                continue
            if not (f.grid == g.grid and f.full_grid == g.full_grid
                    and f.values.shape[0] == g.values.shape[0]):
                return None
            new = ~np.isin(g.time_s, f.time_s)
            times = np.concatenate((f.time_s, g.time_s[new]))
            order = np.argsort(times, kind="stable")
            values = np.concatenate((f.values, g.values[:, new]), axis=1)[:, order]
            available = (min(f.available_s[0], g.available_s[0]),
                         max(f.available_s[1], g.available_s[1]))
            fields[name] = replace(f, time_s=times[order], values=np.ascontiguousarray(values),
                                   available_s=available)
        try:
            return Forecast(fields, self.warnings, self.sources)
        except ValueError:  # a vector's components no longer on one time axis
            return None

    def select_member(self, member) -> Forecast:
        """The forecast of one ensemble member (its perturbation number)."""
        if self.members is None:
            raise ValueError("the forecast has no ensemble members")
        out = {}
        for n, f in self.fields.items():
            if f.members is None:
                out[n] = f
                continue
            k = np.flatnonzero(f.members == member)
            if len(k) == 0:
                raise ValueError(f"no ensemble member {member}: the forecast has "
                                 f"{f.members.tolist()}")
            out[n] = replace(f, values=f.values[k[0]:k[0] + 1], members=None)
        return Forecast(out, self.warnings, self.sources)

    # ---------------------------------------------------------------- construction

    @classmethod
    def from_arrays(cls, time, lat, lon, *, member=None, wave_sea=TOTAL_SEA,
                    wave_period_kind=MEAN_PERIOD, source="arrays", **fields):
        """A forecast from numpy arrays on one regular grid.

        Parameters
        ----------
        time : array_like
            Valid times, ``datetime64`` or POSIX seconds, increasing.
        lat, lon : array_like
            Evenly spaced row latitudes and column longitudes [deg], in either order; longitudes
            in any convention (0-360, -180-180, or across the antimeridian).
        member : array_like, optional
            Ensemble perturbation numbers; fields then have a leading member axis.
        wave_sea : {'total-sea', 'wind-sea'}
            Which sea ``wave_height_m``, ``wave_period_s`` and ``wave_from_deg`` describe.
        wave_period_kind : {'mean', 'peak'}
        **fields
            Arrays of shape (time, lat, lon) (or (member, time, lat, lon)), named as in
            :data:`FIELD_NAMES`; the wind may instead be ``wind_speed_ms`` with
            ``wind_from_deg``. NaN marks missing data.
        """
        if wave_sea not in (WIND_SEA, TOTAL_SEA):
            raise ValueError(f"wave_sea {wave_sea!r}: expected {WIND_SEA!r} or {TOTAL_SEA!r}")
        if wave_period_kind not in (MEAN_PERIOD, PEAK_PERIOD):
            raise ValueError(f"wave_period_kind {wave_period_kind!r}: expected {MEAN_PERIOD!r} "
                             f"or {PEAK_PERIOD!r}")
        allowed = set(FIELD_NAMES) | {"wind_speed_ms", "wind_from_deg"}
        unknown = sorted(set(fields) - allowed)
        if unknown:
            raise ValueError(f"unknown field {unknown[0]!r}: expected one of {sorted(allowed)}")
        if ("wind_speed_ms" in fields or "wind_from_deg" in fields) and \
                ("wind_u_ms" in fields or "wind_v_ms" in fields):
            raise ValueError("the wind as u/v and as speed and direction: expected one of them")
        for group, names in (("wind", ("wind_u_ms", "wind_v_ms")),
                             ("wind", ("wind_speed_ms", "wind_from_deg")),
                             ("current", ("current_u_ms", "current_v_ms"))):
            given = [n for n in names if n in fields]
            if len(given) == 1:
                other = next(n for n in names if n not in fields)
                raise ValueError(f"{given[0]} without {other}: expected both")
        tsec = _valid_seconds(np.asarray(time)).ravel()
        order = np.argsort(tsec, kind="stable")
        if len(tsec) == 0 or np.any(np.diff(tsec[order]) == 0):
            raise ValueError("time: expected one or more distinct valid times")
        grid, rows, cols = grid_from_axes(lat, lon, "lat/lon")
        members = None if member is None else np.asarray(member).ravel()
        shape = ((len(members),) if members is not None else ()) + (len(tsec), len(np.ravel(lat)),
                                                                    len(np.ravel(lon)))
        zero = (0, 0.0)
        roles = {"wind_u_ms": ("wind", 0, zero), "wind_v_ms": ("wind", 1, zero),
                 "wind_speed_ms": ("wind", 0, (2, 0.0)), "wind_from_deg": ("wind", 1, (2, 0.0)),
                 "wave_height_m": ("wave_height", 0, zero),
                 "wave_period_s": ("wave_period", 0, zero),
                 "wave_from_deg": ("wave_direction", 0, zero),
                 "current_u_ms": ("current", 0, zero), "current_v_ms": ("current", 1, zero)}
        pieces = []
        for name, arr in fields.items():
            a = np.asarray(arr, dtype=np.float64)
            if a.shape != shape:
                raise ValueError(f"{name} has shape {a.shape}: expected {shape} "
                                 "((member,) time, lat, lon)")
            if members is None:
                a = a[None]
            a = a[:, order][:, :, rows][:, :, :, cols]
            prov = {"label": name, "source": source}
            if name.startswith("wave_"):
                prov["sea"] = wave_sea
                if name == "wave_period_s":
                    prov["period"] = wave_period_kind
            with np.errstate(over="ignore"):  # beyond float32: infinite, refused just below
                values = a.astype(np.float32)
            pieces.append(Piece(roles[name], name, source, grid, tsec[order], values, members,
                                prov))
            problem = value_problem(pieces[-1])
            if problem is not None:
                raise ValueError(problem)
        return assemble(pieces, sources=(source,))

    @classmethod
    def from_xarray(cls, ds, *, bbox=None, times=None, source="xarray dataset"):
        """A forecast from an ``xarray.Dataset`` (for example ERA5 in Zarr through Dask).

        Variables are found as in NetCDF files (CF ``standard_name`` first, then common names;
        see :data:`CF_VARIABLES`), units checked and converted; only the part inside ``bbox``
        (west, south, east, north) [deg] and ``times`` (first, last) (± one step) is loaded, so
        a data set larger than memory can drive a passage.
        """
        try:
            import xarray  # noqa: F401
        except ImportError:
            raise MissingDependencyError("reading an xarray data set needs xarray: install "
                                         "xarray (it is not a dependency of windcur)") from None
        if not hasattr(ds, "data_vars"):
            raise TypeError(f"expected an xarray.Dataset, not {type(ds).__name__} (a DataArray "
                            "becomes one with .to_dataset())")
        view = _XarrayView(ds)
        pieces, warnings = pieces_from_dataset(view, source, bbox=bbox, times=times)
        for p in pieces:
            problem = value_problem(p)
            if problem is not None:
                raise ValueError(f"{source}: {problem}")
        return assemble(pieces, warnings, (source,))

    # ---------------------------------------------------------------- sampling

    def sample(self, lat_deg, lon_deg, time, *, member=None) -> ForecastSample:
        """Conditions at points and times, vectorised.

        Parameters
        ----------
        lat_deg, lon_deg : array_like
            Positions [deg]; broadcast together with ``time``.
        time : array_like
            ``datetime64`` values, POSIX seconds [s] or an aware ``datetime``.
        member : int, optional
            For an ensemble forecast: the perturbation number to sample; by default every
            member, along a leading axis.

        Returns
        -------
        ForecastSample
            Bilinear in space, linear in time; vectors and wave directions by components. A
            masked corner is left out and the weights renormalised; with no valid corner the
            point has no data (NaN) and ``no_data`` says why.
        """
        lat, lon, tsec = np.broadcast_arrays(np.asarray(lat_deg, dtype=np.float64),
                                             np.asarray(lon_deg, dtype=np.float64),
                                             _valid_seconds(time))
        return self._sample(lat, lon, tsec, member, None)

    def sampler(self, lat_deg, lon_deg) -> PointSampler:
        """A :class:`PointSampler` for these points: the same numbers as :meth:`sample`, with
        the spatial part of the interpolation done once (for sampling at many times)."""
        return PointSampler(self, lat_deg, lon_deg)

    def _sample(self, lat, lon, tsec, member, spaces):
        """:meth:`sample` on broadcast arrays; ``spaces(field)``: the field's precomputed
        spatial part for these points, or None."""
        shape = lat.shape
        lat, lon, tsec = lat.ravel(), lon.ravel(), tsec.ravel()
        m_index = None
        if self.members is not None:
            if member is None:
                m_index = np.arange(len(self.members))
            else:
                k = np.flatnonzero(self.members == member)
                if len(k) == 0:
                    raise ValueError(f"no ensemble member {member}: the forecast has "
                                     f"{self.members.tolist()}")
                m_index = k[:1]
        out_shape = shape if m_index is None or member is not None else (len(m_index),) + shape
        cache = []
        values, no_data = {}, {}
        for group, names in GROUPS.items():
            f = self.fields.get(names[0])
            if f is None:
                for n in names:
                    values[n] = np.full(out_shape, np.nan)
                no_data[group] = np.full(out_shape, NoData.NOT_IN_FORECAST, dtype=np.int8)
                continue
            for other, located in cache:  # fields on one grid and time axis share the corners
                if (other.grid == f.grid and other.full_grid == f.full_grid
                        and other.available_s == f.available_s
                        and other.values.shape[:2] == f.values.shape[:2]
                        and np.array_equal(other.time_s, f.time_s)):
                    break
            else:
                space = None if spaces is None else spaces(f)
                located = _locate(f, lat, lon, tsec, m_index, space)
                cache.append((f, located))
            idx, w, code = located
            comps = [self.fields[n].values.reshape(-1) for n in names]
            if group == "wave_direction":
                # unit vectors of the corners' directions (float32 trigonometry: 1e-7 rad)
                rad = np.radians(comps[0][idx])
                res, ok = _weighted(w, [np.sin(rad), np.cos(rad)])
                deg = np.where(ok, wrap360(np.degrees(np.arctan2(res[0], res[1]))), np.nan)
                values[names[0]] = deg
            else:
                res, ok = _weighted(w, [c[idx] for c in comps])  # float32 corners
                for n, r in zip(names, res):
                    values[n] = r
            code = np.where((code == NoData.OK) & ~ok, np.int8(NoData.MASKED), code)
            for n in names:
                values[n] = np.where(code == NoData.OK, values[n], np.nan).reshape(out_shape)
            no_data[group] = code.astype(np.int8).reshape(out_shape)
        u, v = values["wind_u_ms"], values["wind_v_ms"]
        cu, cv = values["current_u_ms"], values["current_v_ms"]
        speed = np.hypot(u, v)
        frm = np.where(np.isfinite(speed), wrap360(np.degrees(np.arctan2(-u, -v))), np.nan)
        drift = np.hypot(cu, cv)
        set_deg = np.where(np.isfinite(drift), wrap360(np.degrees(np.arctan2(cu, cv))), np.nan)
        prov = {n: self.fields[n].provenance for n in ("wave_height_m", "wave_period_s",
                                                      "wave_from_deg") if n in self.fields}
        return ForecastSample(
            wind_u_ms=u, wind_v_ms=v, wind_speed_ms=speed, wind_from_deg=frm,
            wave_height_m=values["wave_height_m"], wave_period_s=values["wave_period_s"],
            wave_from_deg=values["wave_from_deg"], current_u_ms=cu, current_v_ms=cv,
            current_set_deg=set_deg, current_drift_kn=drift / K.MS_PER_KN, no_data=no_data,
            wave_sea=prov.get("wave_height_m", {}).get("sea"),
            wave_period_sea=prov.get("wave_period_s", {}).get("sea"),
            wave_period_kind=prov.get("wave_period_s", {}).get("period"),
            wave_direction_sea=prov.get("wave_from_deg", {}).get("sea"),
            forecast=self)


class PointSampler:
    """Samples a forecast again and again at fixed points (the forward walk of a passage): the
    spatial part of the interpolation (cells, weights, inside the grid or not) is computed once
    per grid, each call only does the time part. ``sample(time, sl)`` gives
    :meth:`Forecast.sample` of the points ``sl`` at ``time``."""

    def __init__(self, forecast, lat_deg, lon_deg):
        self.forecast = forecast
        self.lat = np.asarray(lat_deg, dtype=np.float64).ravel()
        self.lon = np.asarray(lon_deg, dtype=np.float64).ravel()
        self._spaces = {}

    def sample(self, time, sl=slice(None)) -> ForecastSample:
        lat, lon = self.lat[sl], self.lon[sl]
        tsec = np.broadcast_to(_valid_seconds(time), lat.shape)

        def spaces(f):
            key = (f.grid, f.full_grid)
            if key not in self._spaces:
                self._spaces[key] = _space_part(f, self.lat, self.lon)
            in_crop, (j0, j1, wy), (i0, i1, wx), in_file = self._spaces[key]
            return (in_crop[sl], (j0[sl], j1[sl], wy[sl]), (i0[sl], i1[sl], wx[sl]),
                    in_file[sl])

        return self.forecast._sample(lat, lon, tsec, None, spaces)


def _space_part(f: Field, lat, lon):
    """The spatial part of :func:`_locate`: inside the decoded grid, its rows and columns,
    inside the file's grid."""
    in_crop, rows, cols = _space(f.grid, lat, lon)
    in_file = in_crop if f.full_grid is f.grid else _space(f.full_grid, lat, lon)[0]
    return in_crop, rows, cols, in_file


def _axis(pos, n, inside):
    """Lower index, upper index and weight of the upper one along an axis of n points, for
    fractional positions ``pos`` (already known to be inside where ``inside``)."""
    if n == 1:
        zero = np.zeros(pos.shape, dtype=np.int64)
        return zero, zero, np.zeros(pos.shape)
    lo = np.clip(np.floor(pos), 0, n - 2).astype(np.int64)
    w = np.clip(pos - lo, 0.0, 1.0)
    return lo, lo + 1, np.where(inside, w, 0.0)


def _locate(f: Field, lat, lon, tsec, m_index, space=None):
    """Flat indices (8, [M,] N) of the cell corners around each point at the two valid times
    around it, their weights, and the NoData code from area and time (before masking);
    ``space``: :func:`_space_part` for the points, when already known."""
    g = f.grid
    code = np.zeros(lat.shape, dtype=np.int8)

    # time
    t = f.time_s
    nt = len(t)
    first, last = f.available_s
    with np.errstate(invalid="ignore"):
        before_file = tsec < first
        after_file = tsec > last
        not_read_t = ((tsec < t[0]) | (tsec > t[-1])) & ~before_file & ~after_file
    if nt == 1:
        k0 = k1 = np.zeros(lat.shape, dtype=np.int64)
        wt = np.zeros(lat.shape)
        not_read_t |= (tsec != t[0]) & ~before_file & ~after_file
    else:
        k0 = np.clip(np.searchsorted(t, tsec, side="right") - 1, 0, nt - 2)
        k1 = k0 + 1
        with np.errstate(invalid="ignore"):
            wt = np.clip((tsec - t[k0]) / (t[k1] - t[k0]), 0.0, 1.0)
        wt = np.nan_to_num(wt)

    # space, in the decoded grid and in the file's grid
    if space is None:
        space = _space_part(f, lat, lon)
    in_crop, (j0, j1, wy), (i0, i1, wx), in_file = space

    code[~in_file] = NoData.OUTSIDE_AREA
    rest = code == NoData.OK
    code[rest & before_file] = NoData.BEFORE_FIRST_STEP
    code[rest & after_file] = NoData.AFTER_LAST_STEP
    rest = code == NoData.OK
    code[rest & (~in_crop | not_read_t)] = NoData.NOT_DECODED

    ny, nx = g.nlat, g.nlon
    if m_index is None:
        base = np.zeros(1, dtype=np.int64)[:, None] * 0
    else:
        base = (np.asarray(m_index, dtype=np.int64) * nt)[:, None]
    idx, w = [], []
    for kk, a in ((k0, 1.0 - wt), (k1, wt)):
        for jj, b in ((j0, 1.0 - wy), (j1, wy)):
            for ii, c in ((i0, 1.0 - wx), (i1, wx)):
                idx.append(((base + kk) * ny + jj) * nx + ii)
                w.append(np.broadcast_to(a * b * c, idx[-1].shape))
    idx = np.stack(idx)
    w = np.stack(w)
    if m_index is None:
        idx, w = idx[:, 0], w[:, 0]
    else:
        code = np.broadcast_to(code, idx.shape[1:])
    return idx, w, code


def _space(g: Grid, lat, lon):
    """Inside-the-grid mask and the (lo, hi, weight) of rows and columns."""
    eps = _EPS_CELL
    known = np.isfinite(lat) & np.isfinite(lon)  # a NaN position is outside every grid
    lat, lon = np.where(known, lat, g.lat0_deg), np.where(known, lon, g.lon0_deg)
    y = (lat - g.lat0_deg) / g.dlat_deg
    with np.errstate(invalid="ignore"):
        in_lat = (y >= -eps) & (y <= g.nlat - 1 + eps)
    period = 360.0 / g.dlon_deg
    x = np.mod(lon - g.lon0_deg, 360.0) / g.dlon_deg
    if g.wraps:
        fx = np.floor(x)
        i0 = np.mod(fx, g.nlon).astype(np.int64)
        i0 = np.where(i0 >= g.nlon, 0, i0)
        i1 = np.mod(i0 + 1, g.nlon)
        wx = np.clip(x - fx, 0.0, 1.0)
        in_lon = np.isfinite(x)
        cols = (i0, i1, wx)
    else:
        x = np.where(x > period - eps, x - period, x)
        with np.errstate(invalid="ignore"):
            in_lon = (x >= -eps) & (x <= g.nlon - 1 + eps)
        cols = _axis(x, g.nlon, in_lon)
    inside = in_lat & in_lon & known
    rows = _axis(y, g.nlat, inside)
    return inside, rows, cols


def _weighted(w, corner_values):
    """Weighted means of corner values (each (8, ...)), leaving out corners where any of them is
    NaN and renormalising; ``ok`` is False where no corner with weight is valid.

    The corners are summed one after another (not by a reduction whose order depends on the
    array's size), so one point gives the same digits alone as among many."""
    valid = np.isfinite(corner_values[0])
    for v in corner_values[1:]:
        valid &= np.isfinite(v)
    ww = w if valid.all() else np.where(valid, w, 0.0)
    total = ww[0].copy()
    for k in range(1, len(ww)):
        total += ww[k]
    ok = total > 0.0
    den = np.where(ok, total, 1.0)
    out = []
    for v in corner_values:
        if ww is not w:
            v = np.where(valid, v, 0.0)
        acc = ww[0] * v[0]
        for k in range(1, len(ww)):
            acc += ww[k] * v[k]
        out.append(np.where(ok, acc / den, np.nan))
    return out, ok


# --------------------------------------------------------------------------------------------
# NetCDF-like data sets (netCDF4 files through windcur.io.forecast, xarray data sets)
# --------------------------------------------------------------------------------------------

#: role -> (name, CF standard names, common variable names, quantity, extra provenance).
#: Roles are (group, slot, rank) as in :class:`Piece`; lower ranks are used first. The ranks
#: are those of the GRIB reader's table (windcur.io.forecast), so that the same quantity from
#: a GRIB and a NetCDF file is one field: 0 wind-sea / 10 m wind, 1 total-sea height or mean
#: period / surface wind, 2 wind speed and direction / total-sea mean direction, 3 peak.
CF_VARIABLES = (
    (("wind", 0, 0), "wind_u_ms", ("eastward_wind",), ("u10", "U10", "u10m", "uwnd", "10u"),
     "speed", {}),
    (("wind", 1, 0), "wind_v_ms", ("northward_wind",), ("v10", "V10", "v10m", "vwnd", "10v"),
     "speed", {}),
    (("wind", 0, 1), "wind_u_ms", ("x_wind",), (), "speed", {}),
    (("wind", 1, 1), "wind_v_ms", ("y_wind",), (), "speed", {}),
    (("wind", 0, 2), "wind_speed_ms", ("wind_speed",), ("si10", "ws", "wind_speed"), "speed", {}),
    (("wind", 1, 2), "wind_from_deg", ("wind_from_direction",), ("wdir", "wind_dir"),
     "direction", {}),
    (("wave_height", 0, 0), "wave_height_m", ("sea_surface_wind_wave_significant_height",),
     ("shww", "VHM0_WW"), "length", {"sea": WIND_SEA}),
    (("wave_height", 0, 1), "wave_height_m", ("sea_surface_wave_significant_height",),
     ("swh", "VHM0", "hs", "Hs", "HTSGW"), "length", {"sea": TOTAL_SEA}),
    (("wave_period", 0, 0), "wave_period_s",
     ("sea_surface_wind_wave_mean_period",
      "sea_surface_wind_wave_mean_period_from_variance_spectral_density_first_frequency_moment",
      "sea_surface_wind_wave_mean_period_from_variance_spectral_density_inverse_frequency_moment"),
     ("mpww", "VTM01_WW"), "period", {"sea": WIND_SEA, "period": MEAN_PERIOD}),
    (("wave_period", 0, 1), "wave_period_s",
     ("sea_surface_wave_mean_period",
      "sea_surface_wave_mean_period_from_variance_spectral_density_first_frequency_moment",
      "sea_surface_wave_mean_period_from_variance_spectral_density_inverse_frequency_moment"),
     ("mwp", "mp1", "VTM01", "VTM10"), "period", {"sea": TOTAL_SEA, "period": MEAN_PERIOD}),
    (("wave_period", 0, 3), "wave_period_s",
     ("sea_surface_wave_period_at_variance_spectral_density_maximum",),
     ("pp1d", "VTPK", "perpw", "PERPW"), "period", {"sea": TOTAL_SEA, "period": PEAK_PERIOD}),
    (("wave_direction", 0, 0), "wave_from_deg", ("sea_surface_wind_wave_from_direction",),
     ("mdww", "VMDR_WW"), "direction", {"sea": WIND_SEA}),
    (("wave_direction", 0, 2), "wave_from_deg", ("sea_surface_wave_from_direction",),
     ("mwd", "VMDR"), "direction", {"sea": TOTAL_SEA}),
    (("wave_direction", 0, 3), "wave_from_deg",
     ("sea_surface_wave_from_direction_at_variance_spectral_density_maximum",),
     ("dirpw", "VPED"), "direction", {"sea": TOTAL_SEA, "direction": "peak"}),
    (("current", 0, 0), "current_u_ms",
     ("eastward_sea_water_velocity", "surface_eastward_sea_water_velocity"),
     ("uo", "ucur", "ocu", "UOGRD"), "speed", {}),
    (("current", 1, 0), "current_v_ms",
     ("northward_sea_water_velocity", "surface_northward_sea_water_velocity"),
     ("vo", "vcur", "ocv", "VOGRD"), "speed", {}),
)

#: quantity -> unit (normalised: lower case, single spaces) -> factor to windcur's unit
UNITS = {
    "speed": dict.fromkeys(("m s-1", "m/s", "m s**-1", "m s^-1", "m.s-1", "ms-1", "meter second-1",
                            "meters second-1", "metre second-1", "metres second-1",
                            "meter/second", "meters/second", "metre/second", "metres/second",
                            "meters per second", "metres per second", "m sec-1", "m/sec"), 1.0)
    | dict.fromkeys(("knot", "knots", "kt", "kts", "kn"), K.MS_PER_KN)
    | dict.fromkeys(("cm s-1", "cm/s", "cm s**-1"), 0.01)
    | dict.fromkeys(("km h-1", "km/h", "kph"), 1 / 3.6),
    "length": dict.fromkeys(("m", "meter", "meters", "metre", "metres"), 1.0)
    | dict.fromkeys(("cm", "centimeter", "centimeters", "centimetre", "centimetres"), 0.01)
    | dict.fromkeys(("ft", "foot", "feet"), 0.3048),
    "period": dict.fromkeys(("s", "sec", "secs", "second", "seconds"), 1.0),
    "direction": dict.fromkeys(("degree", "degrees", "degree_true", "degrees_true", "degree true",
                                "degrees true", "deg", "°"), 1.0)
    | dict.fromkeys(("radian", "radians", "rad"), 180.0 / np.pi),
}
_EXPECTED_UNITS = {"speed": "m s-1, knots, cm s-1 or km h-1", "length": "m, cm or ft",
                   "period": "s", "direction": "degrees or radians"}


def unit_factor(units, quantity):
    """The factor that converts ``units`` of a quantity to windcur's (m/s, m, s, deg), or a
    ``ValueError`` naming the unit and what was expected."""
    if units is None:
        raise ValueError(f"has no units attribute: expected {_EXPECTED_UNITS[quantity]}")
    u = " ".join(str(units).strip().lower().split())
    if u not in UNITS[quantity]:
        raise ValueError(f"has units {str(units)!r}, which windcur cannot convert: expected "
                         f"{_EXPECTED_UNITS[quantity]}")
    return UNITS[quantity][u]


_LAT_UNITS = ("degrees_north", "degree_north", "degree_n", "degrees_n", "degreen", "degreesn")
_LON_UNITS = ("degrees_east", "degree_east", "degree_e", "degrees_e", "degreee", "degreese")
_MEMBER_NAMES = ("number", "member", "realization", "ensemble", "ens")
_VERTICAL_NAMES = ("depth", "height", "level", "lev", "z", "deptht", "elevation")
_PROJECTED = {"rotated_latitude_longitude": "rotated latitude/longitude",
              "lambert_conformal_conic": "Lambert conformal conic (projected)",
              "polar_stereographic": "polar stereographic (projected)",
              "stereographic": "stereographic (projected)",
              "mercator": "Mercator (projected)",
              "transverse_mercator": "transverse Mercator (projected)",
              "lambert_azimuthal_equal_area": "Lambert azimuthal equal-area (projected)",
              "albers_conical_equal_area": "Albers equal-area (projected)",
              "lambert_cylindrical_equal_area": "Lambert cylindrical equal-area (projected)",
              "orthographic": "orthographic (projected)",
              "geostationary": "geostationary (projected)"}


class DatasetView(Protocol):
    """What :func:`pieces_from_dataset` needs of a NetCDF-like data set (netCDF4 or xarray)."""

    variables: dict  #: name -> (dims tuple, shape tuple, attrs dict)

    def read(self, name, index) -> np.ndarray:
        """Values of variable ``name`` at an orthogonal ``index`` (one slice or int array per
        dimension), float64 with NaN for missing data."""

    def coordinate(self, name):
        """1-D values of a coordinate variable (times already decoded as ``datetime64`` when
        the view decodes them), or None."""


class _XarrayView(DatasetView):
    def __init__(self, ds):
        self.ds = ds
        self.variables = {}
        for name, v in ds.variables.items():
            attrs = dict(v.attrs)
            enc = getattr(v, "encoding", {}) or {}
            for k in ("units", "calendar"):
                if k not in attrs and k in enc:
                    attrs[k] = enc[k]
            self.variables[str(name)] = (tuple(str(d) for d in v.dims), tuple(v.shape), attrs)

    def read(self, name, index):
        v = self.ds[name].variable
        sel = {d: i for d, i in zip(v.dims, index)}
        return np.asarray(v.isel(sel).values, dtype=np.float64)

    def coordinate(self, name):
        if name not in self.ds.variables:
            return None
        return np.asarray(self.ds.variables[name].values)


@dataclass
class DatasetPlan:
    """What to read of one variable of a NetCDF-like data set (see :func:`dataset_plans`)."""

    role: tuple
    name: str  #: the windcur field it gives
    variable: str
    dims: tuple
    index: list  #: per dimension: a slice or an increasing index array
    axes: dict  #: 'time', 'lat', 'lon', 'member' -> dimension position
    rows: np.ndarray  #: file rows, in the order of ``grid`` (south to north)
    cols: np.ndarray  #: file columns, west to east
    time_s: np.ndarray  #: all valid times of the variable [s], in file order
    t_index: np.ndarray  #: file time positions to read (increasing)
    grid: Grid
    full_grid: Grid
    members: np.ndarray | None
    factor: float
    offset: float
    quantity: str
    provenance: dict


def pieces_from_dataset(view: DatasetView, source, *, bbox=None, times=None):
    """The :class:`Piece` objects of a NetCDF-like data set, and warnings.

    Variables are matched by CF ``standard_name`` first, then by the common names of
    :data:`CF_VARIABLES`; a variable must have time, latitude and longitude axes (1-D, evenly
    spaced); a depth axis gives the shallowest level, an ensemble axis the members. Projected and
    curvilinear grids are refused, units converted or refused.

    Raises
    ------
    InputError
        Units that cannot be converted, a projected or curvilinear grid, times that cannot be
        read.
    """
    plans, warnings = dataset_plans(view, source, bbox=bbox, times=times)
    return [read_plan(view, source, plan) for plan in plans if len(plan.t_index)], warnings


def dataset_plans(view: DatasetView, source, *, bbox=None, times=None):
    """The variables windcur uses in a data set and what to read of each; and warnings."""
    warnings = []
    plans = []
    taken = set()
    by_std = {}
    for name, (_dims, _shape, attrs) in view.variables.items():
        std = attrs.get("standard_name")
        if std is not None:
            by_std.setdefault(str(std), []).append(name)
    window = None if times is None else tuple(
        None if t is None else float(to_seconds(t)) for t in times)
    for role, wname, stds, names, quantity, extra in CF_VARIABLES:
        found = [n for s in stds for n in by_std.get(s, [])]
        found += [n for n in names if n in view.variables and n not in found]
        found = [n for n in found if n not in taken and len(view.variables[n][0]) > 1]
        if not found:
            continue
        name = found[0]
        taken.add(name)
        plan = _dataset_plan(view, source, name, role, wname, quantity, extra, bbox, window,
                             warnings)
        if plan is not None:
            if len(plan.t_index) == 0:
                warnings.append(f"{source}: {name} has no valid time in or next to the times "
                                "asked for: not read")
            plans.append(plan)
    return plans, warnings


def dataset_grid_problem(view: DatasetView):
    """Why the data set's grid is not a regular latitude/longitude one (for a file in which no
    variable was found), or None."""
    for _dims, _shape, attrs in view.variables.values():
        gm = attrs.get("grid_mapping_name")
        if gm is not None and str(gm) != "latitude_longitude":
            return _PROJECTED.get(str(gm), f"{gm} (projected)")
    for name, (dims, _shape, attrs) in view.variables.items():
        if _is_lat(name, attrs) and len(dims) == 2:
            return "curvilinear (2-D latitude/longitude)"
        if str(attrs.get("standard_name", "")) in ("projection_x_coordinate",
                                                    "grid_longitude"):
            return "projected (x/y coordinates)"
    return None


def _is_lat(name, attrs):
    return (str(attrs.get("standard_name", "")) == "latitude"
            or str(attrs.get("units", "")).strip().lower() in _LAT_UNITS
            or (name.lower() in ("lat", "latitude", "nav_lat") and "units" not in attrs))


def _is_lon(name, attrs):
    return (str(attrs.get("standard_name", "")) == "longitude"
            or str(attrs.get("units", "")).strip().lower() in _LON_UNITS
            or (name.lower() in ("lon", "longitude", "nav_lon") and "units" not in attrs))


def _is_time(name, attrs):
    return (str(attrs.get("standard_name", "")) == "time" or str(attrs.get("axis", "")) == "T"
            or " since " in str(attrs.get("units", "")) or name.lower() in ("time", "valid_time"))


def _is_member(name, attrs):
    return str(attrs.get("standard_name", "")) == "realization" or name.lower() in _MEMBER_NAMES


def _is_vertical(name, attrs):
    return (str(attrs.get("standard_name", "")) in ("depth", "height", "altitude")
            or str(attrs.get("axis", "")) == "Z" or "positive" in attrs
            or name.lower() in _VERTICAL_NAMES)


def _dataset_plan(view, source, name, role, wname, quantity, extra, bbox, window, warnings):
    dims, shape, attrs = view.variables[name]
    gm = attrs.get("grid_mapping")
    if gm is not None and str(gm) in view.variables:
        gname = view.variables[str(gm)][2].get("grid_mapping_name")
        if gname is not None and str(gname) != "latitude_longitude":
            kind = _PROJECTED.get(str(gname), f"{gname} (projected)")
            raise InputError(source, field=name, message=(
                f"is on a {kind} grid (grid_mapping_name {gname}): windcur reads regular "
                "latitude/longitude grids only"))
    axes = {}
    other = []
    for axis, d in enumerate(dims):
        coord = view.variables.get(d)
        cattrs = coord[2] if coord is not None else {}
        if coord is not None and len(coord[0]) == 1:
            for kind, test in (("time", _is_time), ("lat", _is_lat), ("lon", _is_lon),
                               ("member", _is_member), ("vertical", _is_vertical)):
                if kind not in axes and test(d, cattrs):
                    axes[kind] = axis
                    break
            else:
                other.append(axis)
        elif _is_member(d, {}):
            axes["member"] = axis
        else:
            other.append(axis)
    if "lat" not in axes or "lon" not in axes:
        problem = dataset_grid_problem(view) or "non-latitude/longitude"
        raise InputError(source, field=name, message=(
            f"is on a {problem} grid (dimensions {', '.join(dims)}): windcur reads regular "
            "latitude/longitude grids only"))
    if "time" not in axes:
        warnings.append(f"{source}: {name} has no time axis: not used")
        return None
    index = [slice(None)] * len(dims)
    for axis in other:
        if shape[axis] != 1:
            warnings.append(f"{source}: {name} has a dimension {dims[axis]} of {shape[axis]} "
                            "that is not time, latitude, longitude, depth or ensemble member: "
                            "not used")
            return None
        index[axis] = slice(0, 1)
    level, depth = None, 0.0
    if "vertical" in axes:
        axis = axes.pop("vertical")
        z = np.asarray(view.coordinate(dims[axis]), dtype=np.float64).ravel()
        zattrs = view.variables[dims[axis]][2]
        if shape[axis] == 1:
            k = 0
        elif role[0] == "current":
            k = int(np.argmin(np.abs(z)))
        else:
            warnings.append(f"{source}: {name} is on {shape[axis]} levels of {dims[axis]}: "
                            "windcur needs one level (10 m wind, the sea surface): not used")
            return None
        index[axis] = slice(k, k + 1)
        if role[0] == "current":
            depth = abs(float(z[k]))
        unit = f" {zattrs['units']}" if "units" in zattrs else ""
        level = f"{dims[axis]} {float(z[k]):g}{unit}"
    try:
        factor = unit_factor(attrs.get("units"), quantity)
    except ValueError as e:
        raise InputError(source, field=name, message=str(e)) from None
    std = str(attrs.get("standard_name", ""))
    offset = 180.0 if std.endswith("_to_direction") else 0.0

    lat_name, lon_name, time_name = dims[axes["lat"]], dims[axes["lon"]], dims[axes["time"]]
    try:
        grid, rows, cols = grid_from_axes(view.coordinate(lat_name), view.coordinate(lon_name),
                                          f"{name}'s grid")
    except ValueError as e:
        raise InputError(source, field=name, message=str(e)) from None
    tvals = np.asarray(view.coordinate(time_name))
    tattrs = view.variables[time_name][2]
    if tvals.dtype.kind == "M":
        tsec = to_seconds(tvals.astype("datetime64[s]"))
    else:
        try:
            tsec = to_seconds(cf_times(tvals, tattrs.get("units"), tattrs.get("calendar")))
        except ValueError as e:
            raise InputError(source, field=time_name, message=str(e)) from None
    tsec = np.asarray(tsec, dtype=np.float64).ravel()
    t_order = np.argsort(tsec, kind="stable")
    if len(tsec) > 1 and np.any(np.diff(tsec[t_order]) == 0):
        raise InputError(source, field=time_name, message="repeats a valid time: expected "
                         "distinct times")
    t_index = np.sort(t_order[select_times(tsec[t_order], window)])
    full = grid
    if bbox is not None:
        r, c, grid = grid.crop(bbox)
        rows, cols = rows[r], cols[c]
    members = None
    if "member" in axes:
        m = view.coordinate(dims[axes["member"]])
        members = (np.arange(shape[axes["member"]]) if m is None
                   else np.asarray(m).astype(np.int64).ravel())
    prov = {"label": name, "source": source, "variable": name, "standard_name": std or None,
            "units": attrs.get("units"), "level": level, **extra}
    role = (role[0], role[1], (role[2], depth))
    return DatasetPlan(role, wname, name, dims, index, axes, np.asarray(rows), np.asarray(cols),
                       tsec, t_index, grid, full, members, factor, offset, quantity, prov)


def read_plan(view: DatasetView, source, plan: DatasetPlan, t_index=None) -> Piece:
    """Read a variable as a :data:`DatasetPlan` says (or only the time positions ``t_index``)."""
    t_idx = plan.t_index if t_index is None else np.sort(np.asarray(t_index))
    r_sorted, c_sorted = np.sort(plan.rows), np.sort(plan.cols)
    index = list(plan.index)
    index[plan.axes["time"]] = _as_index(t_idx)
    index[plan.axes["lat"]] = _as_index(r_sorted)
    index[plan.axes["lon"]] = _as_index(c_sorted)
    data = view.read(plan.variable, tuple(index))
    # to (member, time, lat, lon): drop the length-1 axes, put the rest in that order
    keep_axes = [plan.axes.get("member"), plan.axes["time"], plan.axes["lat"], plan.axes["lon"]]
    squeeze = tuple(a for a in range(len(plan.dims)) if a not in keep_axes)
    data = data.squeeze(axis=squeeze) if squeeze else data
    remaining = [a for a in range(len(plan.dims)) if a not in squeeze]
    data = np.transpose(data, [remaining.index(a) for a in keep_axes if a is not None])
    if plan.members is None:
        data = data[None]
    tsel = plan.time_s[t_idx]
    data = data[:, np.argsort(tsel, kind="stable")]
    data = data[:, :, np.searchsorted(r_sorted, plan.rows)]
    data = data[:, :, :, np.searchsorted(c_sorted, plan.cols)]
    values = data * plan.factor + plan.offset
    if plan.quantity == "direction":
        values = np.mod(values, 360.0)
    available = (float(plan.time_s.min()), float(plan.time_s.max()))
    return Piece(plan.role, plan.name, source, plan.grid, np.sort(tsel),
                 values.astype(np.float32), plan.members, dict(plan.provenance), plan.full_grid,
                 available)


def _as_index(idx):
    """A slice for increasing contiguous indices, else the (increasing) index array."""
    idx = np.asarray(idx)
    if len(idx) and np.all(np.diff(idx) == 1):
        return slice(int(idx[0]), int(idx[-1]) + 1)
    return idx


def select_times(sorted_s, window):
    """Positions of the increasing valid times ``sorted_s`` [s] to read for ``window`` =
    (first, last) [s] (None: no limit): those inside, plus the last one before and the first one
    after (one step of margin each side)."""
    n = len(sorted_s)
    if window is None:
        return np.arange(n)
    first, last = window
    lo = 0 if first is None else max(int(np.searchsorted(sorted_s, first, side="right")) - 1, 0)
    hi = n - 1 if last is None else min(int(np.searchsorted(sorted_s, last, side="left")), n - 1)
    if lo > hi:
        return np.arange(0)
    return np.arange(lo, hi + 1)
