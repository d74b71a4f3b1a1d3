"""A passage: legs -> segments -> conditions -> wind current -> current triangle -> times.

:func:`plan` is the route computation: pure computation on arrays (pyproj's geodesics, the
model, the triangle); it reads no files and prints nothing. For conditions that do not depend
on time everything is one vectorised pass. A timed schedule makes a segment's conditions depend
on when the ship gets there, which depends on the speed over ground before it:
:func:`_timed_rows` walks forward through the schedule (:func:`windcur.walk.walk_forward`, in
vectorised blocks, O(N + rows) in all), and then the whole route is computed in one pass with
the rows found.

The result is a :class:`Passage`: ``segments`` (one element per segment, field names as the CSV
columns), ``legs`` (one element per leg) and ``summary`` (floats in hours, aware datetimes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from datetime import datetime, timedelta, timezone
from functools import cached_property

import numpy as np

from windcur import constants as K
from windcur import geodesy
from windcur.conditions import (
    SOURCES,
    Conditions,
    beyond_limits,
    forecast_values,
    given_anywhere,
    layer,
    origin,
    route_values,
    sea_state_notes,
)
from windcur.errors import (
    InfeasibleLegError,
    InputError,
    InvalidTimeError,
    InvalidValueError,
    MissingConditionError,
    MissingDepartureError,
    TooManySegmentsError,
)
from windcur.limits import (
    LEEWAY_COEFFICIENT,
    MAX_WAVE_STEEPNESS,
    PASSAGE_H,
    SHIP_SPEED_KN,
    WAVE_PERIOD_S,
    steepness,
)
from windcur.model import (
    BEYOND_PAPER,
    FLAGS,
    LAT_CLAMPED,
    LEEWAY,
    LEEWAY_LARGE,
    PEAK_PERIOD,
    TOTAL_SEA,
    WAVE_CAL_BELOW10,
    WAVE_SOURCES,
    WAVE_STOKES,
    Method,
    clamp_latitude,
    drag_held_text,
    flag_codes,
    summed_current,
    wave_angle,
)
from windcur.navigation import (
    LEEWAY_USUAL_MAX_DEG,
    current_triangle,
    dr_displacement,
    dr_offset,
    leeway,
    offset_polar,
)
from windcur.physics import wrap360
from windcur.walk import walk_forward

#: a forecast walk with at most this many segments x states evaluates every segment under every
#: state at once (about 2.5 µs and 120 bytes each); a longer one evaluates block by block (about
#: 3 ms a state in force), which is then as fast: benchmarks/walk.py measures both
WALK_TABLE_MAX = 2 ** 17


@dataclass(frozen=True)
class Ship:
    """The ship: speed through the water, departure and draught.

    Attributes
    ----------
    speed_kn : float or sequence of float
        Speed through the water [kn]: one for the whole route, or one per leg.
    depart : datetime or None
        When the ship leaves the first waypoint (timezone-aware).
    draught_m : float
        Draught [m]; the eq. 15 wave current is averaged over it (8 m: the paper's ship).
    leeway_coefficient : float or None
        The ship's leeway coefficient K [deg] of the handbook formula (docs/method.md §7c);
        None (the default): no leeway, the wind current alone, the paper's subject.
    """

    speed_kn: float | np.ndarray
    depart: datetime | None = None
    draught_m: float = K.CALIBRATION_DRAUGHT_M
    leeway_coefficient: float | None = None

    def __post_init__(self):
        v = self.speed_kn
        if isinstance(v, (list, tuple, np.ndarray)):
            arr = np.array(v, dtype=object if not isinstance(v, np.ndarray) else None)
            if arr.ndim != 1 or len(arr) == 0:
                raise InvalidValueError(v, "is not a usable speed: expected one speed, or one per leg")
            for x in arr.tolist():
                _check_speed(x)
            arr = np.asarray(arr, dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, "speed_kn", arr)
        else:
            _check_speed(v)
        if self.depart is not None and (not isinstance(self.depart, datetime)
                                        or self.depart.tzinfo is None):
            raise InvalidTimeError(f"{self.depart!r} has no time zone: expected an aware datetime "
                                   "(e.g. datetime(2027, 3, 1, tzinfo=timezone.utc))")
        k = self.leeway_coefficient
        if k is not None and (isinstance(k, bool) or not isinstance(k, (int, float, np.floating,
                                                                         np.integer))
                              or not LEEWAY_COEFFICIENT.contains(float(k))):
            raise InvalidValueError(k, f"is not a usable leeway coefficient: expected "
                                       f"{LEEWAY_COEFFICIENT.expected}")


def _check_speed(v):
    if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) \
            or not SHIP_SPEED_KN.contains(float(v)):
        raise InvalidValueError(v, f"is not a usable speed: expected {SHIP_SPEED_KN.expected}")


def leg_speeds(ship: Ship, n_legs: int) -> np.ndarray:
    """The ship's speed through the water on each leg [kn]."""
    v = ship.speed_kn
    if isinstance(v, np.ndarray):
        if len(v) != n_legs:
            raise InvalidValueError(f"{len(v)} speeds", f"for {n_legs} legs: expected one speed, or "
                                    "one per leg")
        return v
    return np.full(n_legs, float(v))


@dataclass(frozen=True)
class Segments:
    """One element per segment of a passage; the field names are those of the CSV columns.

    Conditions constant over the route are kept as broadcast views (no memory per segment).
    Decoded per segment by :meth:`flags` and :meth:`wave_current_source`.
    """

    leg: np.ndarray  #: 1-based leg
    segment: np.ndarray  #: 1-based segment within its leg
    segments_in_leg: np.ndarray  #: number of segments of its leg
    distance_nm: np.ndarray  #: [nm]
    course_deg: np.ndarray  #: track course at the midpoint [deg true]
    mid_lat_deg: np.ndarray  #: midpoint latitude [deg]
    mid_lon_deg: np.ndarray  #: midpoint longitude [deg, -180..180)
    wind_speed_ms: np.ndarray  #: U10 [m/s]
    wind_from_deg: np.ndarray  #: where the wind comes from [deg true]
    wave_height_m: np.ndarray  #: given wave height [m] (NaN: none)
    wave_period_s: np.ndarray  #: given wave period [s] (NaN: none)
    wave_current_kn: np.ndarray  #: the wave current used [kn]
    ekman_speed_kn: np.ndarray  #: Ekman surface current [kn]
    set_deg: np.ndarray  #: set of the wind current [deg true]
    drift_kn: np.ndarray  #: drift of the wind current [kn]
    current_set_deg: np.ndarray  #: background current given: set [deg true] (NaN: none)
    current_drift_kn: np.ndarray  #: background current given: drift [kn] (NaN: none)
    total_set_deg: np.ndarray  #: set of wind + background current [deg true]
    total_drift_kn: np.ndarray  #: drift of wind + background current [kn]
    along_kn: np.ndarray  #: current along the track [kn], + with the ship
    cross_kn: np.ndarray  #: current across the track [kn], + set to starboard
    cts_deg: np.ndarray  #: course to steer [deg true]
    sog_kn: np.ndarray  #: speed over ground [kn]
    time_h: np.ndarray  #: time on the segment at SOG [h]
    elapsed_h: np.ndarray  #: time from departure at the segment's end [h]
    eta: np.ndarray | None  #: datetime64[us] (UTC) at the segment's end; None without a departure
    dr_offset_nm: np.ndarray  #: current's offset from the DR position over the segment [nm]
    source_code: np.ndarray = field(repr=False, default=None)  #: index into WAVE_SOURCES
    flag_bits: np.ndarray = field(repr=False, default=None)  #: bitmask of model FLAGS
    schedule_line: np.ndarray | None = field(repr=False, default=None)  #: schedule row's line
    #: leeway [deg], + when the ship is set to starboard; None without a leeway coefficient
    leeway_deg: np.ndarray | None = None
    wave_from_deg: np.ndarray | None = None  #: where the waves come from [deg true]; forecasts
    wind_source: np.ndarray | None = field(repr=False, default=None)  #: index into SOURCES
    forecast_time: np.ndarray | None = field(repr=False, default=None)  #: datetime64[s] sampled

    def __len__(self):
        return len(self.leg)

    def flags(self, i: int) -> list[str]:
        """The assumption flags of segment ``i`` (0-based)."""
        return flag_codes(int(self.flag_bits[i]))

    def wind_source_name(self, i: int) -> str:
        """Where the wind of segment ``i`` came from: ``route``, ``schedule``, ``forecast`` or
        ``command-line`` (with a forecast; without one, the wind's source is not recorded)."""
        return SOURCES[int(self.wind_source[i])]

    def wave_current_source(self, i: int) -> str:
        """Where the wave current of segment ``i`` came from."""
        return WAVE_SOURCES[int(self.source_code[i])]

    def columns(self) -> dict:
        """Field name -> array, for the numeric fields (those of the CSV)."""
        return {f.name: getattr(self, f.name) for f in fields(self)
                if f.repr and getattr(self, f.name) is not None}


@dataclass(frozen=True)
class Legs:
    """One element per leg of a passage (a leg runs from one waypoint to the next)."""

    leg: np.ndarray  #: 1-based leg
    from_name: list  #: waypoint the leg starts at
    to_name: list  #: waypoint the leg reaches
    distance_nm: np.ndarray  #: [nm]
    course_deg: np.ndarray  #: distance-weighted mean track course [deg true]
    cts_deg: np.ndarray  #: distance-weighted mean course to steer [deg true]
    sog_kn: np.ndarray  #: leg distance / leg time [kn]
    speed_kn: np.ndarray  #: speed through the water [kn]
    time_h: np.ndarray  #: time on the leg at SOG [h]
    elapsed_h: np.ndarray  #: time from departure at the waypoint reached [h]
    eta: np.ndarray | None  #: datetime64[us] (UTC) at the waypoint reached; None without a departure
    set_deg: np.ndarray  #: time-weighted vector mean of the total current: set [deg true]
    drift_kn: np.ndarray  #: ... and drift [kn]
    wind_speed_ms: np.ndarray  #: time-weighted mean wind speed [m/s]
    wind_from_deg: np.ndarray  #: direction of the time-weighted mean wind vector [deg true]
    cts_correction_deg: np.ndarray = None  #: mean course to steer - mean track course [deg], + starboard
    #: where the ship is at the leg's end, relative to the waypoint, steering the leg's track
    #: courses from its start without correction: the vector sum of current x DR time [nm]
    leg_dr_offset_nm: np.ndarray = None
    leg_dr_offset_bearing_deg: np.ndarray = None  #: ... its bearing from the waypoint [deg true]
    leeway_deg: np.ndarray | None = None  #: distance-weighted mean leeway [deg]; None: no leeway

    def __len__(self):
        return len(self.leg)


@dataclass(frozen=True)
class Summary:
    """The passage as a whole. Hours are floats; times are timezone-aware ``datetime`` (UTC)."""

    route: str  #: the route's name
    waypoints: int
    legs: int
    segments: int
    speed_kn: float  #: speed through the water [kn]
    draught_m: float  #: [m]
    distance_nm: float  #: [nm]
    time_planned_h: float  #: distance / speed through the water: the DR plan [h]
    time_corrected_h: float  #: sum of segment times at SOG [h]
    eta_error_h: float  #: planned - corrected [h]; positive: the current makes the ship early
    eta_error_along_h: float  #: the part of the along-track current [h]
    eta_error_cross_h: float  #: the part of steering against the cross-track set [h]
    #: the along-track current c that makes Table 3's D/V - D/(V + c) give eta_error_along_h:
    #: D / sum(d_i / (V + a_i)) - V, the mean of the segments' along-track currents a_i weighted
    #: by their times d_i / (V + a_i) along the track [kn]
    mean_along_current_kn: float
    max_dr_offset_nm: float  #: largest leg-end DR offset (see :class:`Legs`) [nm]
    max_dr_offset_leg: int  #: ... at the end of this 1-based leg
    arrival_dr_offset_nm: float  #: offset at arrival with the whole passage steered uncorrected [nm]
    arrival_dr_offset_bearing_deg: float  #: ... its bearing from the last waypoint [deg true]
    depart: datetime | None = None
    eta_planned: datetime | None = None
    eta_corrected: datetime | None = None

    def as_dict(self) -> dict:
        """Field -> value (datetimes as they are)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


class Passage:
    """The result of :func:`plan`: a route computed for a ship under conditions.

    Attributes
    ----------
    route : Route
    ship : Ship
    conditions : Conditions
    max_leg_nm : float
    segments : Segments
    summary : Summary
    warnings : list of str
    rhumb : ndarray of bool
        Per leg: a rhumb line (True) or a geodesic (False).
    """

    def __init__(self, route, ship, conditions, max_leg_nm, segments, summary, warnings=None,
                 rhumb=None):
        self.route, self.ship, self.conditions = route, ship, conditions
        self.max_leg_nm, self.segments, self.summary = max_leg_nm, segments, summary
        self.warnings = list(warnings or [])
        #: per leg: True for a rhumb line, False for a geodesic (great circle)
        self.rhumb = np.zeros(route.legs, dtype=bool) if rhumb is None else np.asarray(rhumb, bool)

    def __repr__(self):
        s = self.summary
        return (f"<Passage {s.route!r}: {s.legs} legs, {s.distance_nm:.1f} nm at {s.speed_kn:g} kn, "
                f"ETA error {s.eta_error_h:+.2f} h>")

    @cached_property
    def legs(self) -> Legs:
        """One element per leg (computed on first use)."""
        return _legs(self)

    def flags(self, i: int) -> list[str]:
        """The assumption flags of segment ``i`` (0-based)."""
        return self.segments.flags(i)

    @staticmethod
    def flag_notes() -> dict[str, str]:
        """Every flag code -> its explanation."""
        return dict(FLAGS)

    def to_records(self) -> list[dict]:
        """The segment rows as JSON has them (numbers rounded, ETAs as ISO 8601 text)."""
        from windcur.report.records import segment_records

        return segment_records(self)

    def to_gpx(self) -> str:
        """GPX 1.1 for OpenCPN: the route with the corrected ETAs (see :mod:`windcur.io.export`)."""
        from windcur.io.export import to_gpx

        return to_gpx([self])

    def to_rtz(self, version: str = "1.2") -> str:
        """RTZ (1.0, 1.1 or 1.2) for ECDIS, with the corrected schedule."""
        from windcur.io.export import to_rtz

        return to_rtz(self, version)

    def to_geojson(self) -> str:
        """A GeoJSON FeatureCollection: the route, its segments, its waypoints."""
        from windcur.io.export import to_geojson

        return to_geojson([self])

    def plot(self, ax=None, *, forecast_wind=None):
        """A passage briefing figure (needs matplotlib: ``windcur[plot]``); see
        :func:`windcur.plot.plot_passage`."""
        from windcur.plot import plot_passage

        return plot_passage(self, ax, forecast_wind=forecast_wind)

    def to_pandas(self):
        """The segments as a pandas DataFrame (one row per segment; needs pandas)."""
        try:
            import pandas as pd
        except ImportError:
            from windcur.errors import MissingDependencyError

            raise MissingDependencyError("Passage.to_pandas() needs pandas, which is not "
                                         "installed: pip install pandas") from None
        cols = {k: np.asarray(v) for k, v in self.segments.columns().items()}
        names = np.asarray(self.route.names, dtype=object)
        legs = cols["leg"] - 1
        data = {"leg": cols.pop("leg"), "segment": cols.pop("segment"),
                "from": names[legs], "to": names[legs + 1], **cols}
        data["wave_current_source"] = np.asarray(WAVE_SOURCES, dtype=object)[
            np.broadcast_to(self.segments.source_code, legs.shape)]
        bits = np.broadcast_to(self.segments.flag_bits, legs.shape)
        uniq, inv = np.unique(bits, return_inverse=True)
        data["flags"] = np.asarray([flag_codes(int(u)) for u in uniq] + [None], dtype=object)[
            inv.ravel()]
        if self.segments.wind_source is not None:  # planned with a forecast
            data["wind_source"] = np.asarray(SOURCES + (None,), dtype=object)[
                self.segments.wind_source]
            data["forecast_time"] = self.segments.forecast_time
        return pd.DataFrame(data)


def _legs_text(legs, most=12):
    """'leg 3' / 'legs 3, 5-7' from 0-based leg indices; past ``most`` runs, '... (N legs)'."""
    legs = np.unique(np.asarray(legs, dtype=np.int64)) + 1
    if len(legs) == 0:
        return "no legs"
    cut = np.flatnonzero(np.diff(legs) != 1) + 1
    firsts = np.concatenate(([legs[0]], legs[cut]))
    lasts = np.concatenate((legs[cut - 1], [legs[-1]]))
    parts = [str(a) if a == b else f"{a}-{b}" for a, b in zip(firsts[:most].tolist(), lasts[:most].tolist())]
    if len(firsts) > most:
        parts.append(f"... ({len(legs)} legs in all)")
    return ("leg " if len(legs) == 1 else "legs ") + ", ".join(parts)


def _evaluate(lat, course, cond, ship, deflection, vs, method=None):
    """Wind current, background current, total and the triangle for segments with midpoints at
    latitudes ``lat`` on tracks ``course``, the ship making ``vs`` through the water [kn] (arrays
    that broadcast with the conditions: a table of schedule rows x segments for a departure
    sweep); ``method``: a variant of the method (docs/method.md §7b)."""
    lat_eval, near = clamp_latitude(lat)
    extra = {} if method is None else method.model_keywords()
    wave_from = cond.get("wave_from_deg")  # a forecast's wave direction (docs/method.md §7a)
    if wave_from is not None and np.any(~np.isnan(wave_from)):
        extra["wave_angle_deg"] = wave_angle(wave_from, cond["wind_from_deg"])
    wc = summed_current(lat_eval, cond["wind_speed_ms"], wave_height_m=cond["wave_height_m"],
                        wave_period_s=cond["wave_period_s"],
                        wave_current_ms=cond["wave_current_kn"] * K.MS_PER_KN,
                        draught_m=ship.draught_m, deflection_deg=deflection,
                        hs_equivalent=cond.get("wave_hs", False), **extra)
    shape = np.broadcast_shapes(np.shape(lat), np.shape(course), np.shape(wc.speed_ms),
                                np.shape(cond["wind_from_deg"]))
    wind_set = np.broadcast_to(wc.set_for(cond["wind_from_deg"]), shape)
    wind_drift = np.broadcast_to(wc.speed_kn, shape)
    bg_drift = np.nan_to_num(cond["current_drift_kn"], nan=0.0)
    if not np.any(bg_drift):  # no background current: the total is the wind current
        total_set, total_drift = wind_set, wind_drift
    else:
        bg_set = np.nan_to_num(cond["current_set_deg"], nan=0.0)
        east = wind_drift * np.sin(np.radians(wind_set)) + bg_drift * np.sin(np.radians(bg_set))
        north = wind_drift * np.cos(np.radians(wind_set)) + bg_drift * np.cos(np.radians(bg_set))
        total_drift, total_set = offset_polar(east, north)
        total_set = np.where(total_drift > 0, total_set, wind_set)
    tri = current_triangle(course, vs, total_set, total_drift)
    return {
        "wc": wc,
        "flags": wc.flag_bits | np.where(near, LAT_CLAMPED, 0),
        "set_deg": wind_set,
        "drift_kn": wind_drift,
        "total_set_deg": total_set,
        "total_drift_kn": total_drift,
        "tri": tri,
    }


def _sources(legs, conditions, route, schedule=None, rows=None, forecast=None):
    """The condition sources of segments on 0-based ``legs``, most specific first: the route's
    own columns for the leg, the schedule row in force, the forecast sampled there (values per
    segment), the values given for the whole route."""
    sources = [("route", route_values(route, legs))]
    if schedule is not None:
        sources.append(("schedule", schedule.rows_values(rows)))
    if forecast is not None:
        sources.append(("forecast", forecast))
    sources.append(("command-line", conditions.values()))
    return sources


def _conditions(legs, conditions, route, schedule=None, rows=None, method=None, forecast=None):
    """Per-segment conditions, layered from :func:`_sources` (docs/method.md §7); as ``method``
    uses them (a band variant may scale the wind or set wave inputs aside)."""
    cond = layer(_sources(legs, conditions, route, schedule, rows, forecast))
    return cond if method is None else method.apply(cond)


_FIELD_WORDS = {"wave_period_s": "wave period", "wave_from_deg": "wave direction"}


def _sea_state_warnings(sources, route, segs, schedule):
    """Warnings for the sea-state fields that a source gives but the layering leaves out (a
    sea state comes from one source: docs/method.md §7a)."""
    names = {"route": "the route's columns", "command-line": "the conditions for the whole route",
             "schedule": f"the schedule {schedule.source}" if schedule is not None else "",
             "forecast": "the forecast"}
    out = []
    for kind, name, other, f, where in sea_state_notes(sources):
        where = np.asarray(where)
        if where.ndim > 1:  # schedule rows x segments (a departure sweep): any row
            where = where.reshape(-1, where.shape[-1]).any(axis=0)
        legs = _legs_text(segs.leg[np.broadcast_to(where, segs.leg.shape)])
        what = _FIELD_WORDS.get(f, f)
        if kind == "alone":
            out.append(f"{route.source}: {legs}: a {what} without a wave height in "
                       f"{names.get(name, name)} is not used (a sea state comes from one source; "
                       "eq. 15 needs a height and a period)")
        else:
            out.append(f"{route.source}: {legs}: the wave height of {names.get(name, name)} has no "
                       f"{what} of its own: the {what} of {names.get(other, other)} is not "
                       "combined with it (a sea state comes from one source)"
                       + (", so eq. 16 gives its wave current" if f == "wave_period_s" else ""))
    return out


def plan(route, ship: Ship, conditions: Conditions | None = None, *, schedule=None,
         forecast=None, max_leg_nm=60.0, geometry="geodesic",
         method: Method | None = None) -> Passage:
    """Set and drift, course to steer, speed over ground and times for every segment of a route.

    Parameters
    ----------
    route : Route
        The waypoints (and any condition columns).
    ship : Ship
        Speed through the water, departure, draught.
    conditions : Conditions, optional
        Conditions for the whole route, under the schedule's and the route's own.
    schedule : Schedule, optional
        Rows by leg or by time (a timed schedule needs ``ship.depart``).
    forecast : Forecast, optional
        Gridded wind, waves and currents (:func:`windcur.read_forecast`; needs
        ``ship.depart``): sampled at each segment's midpoint at the time the ship gets there,
        under the route's columns and the schedule, over the conditions for the whole route.
        Where it has no data (outside its area or times, masked cells) the next source is used
        and a warning names the legs and why. Waves follow docs/method.md §7a.
    max_leg_nm : float
        Legs longer than this are split into equal segments along the geodesic [nm].
    geometry : {"geodesic", "rhumb"}
        The legs' shape: geodesics (great circles on the ellipsoid) or rhumb lines (constant
        course). A route that says for itself (``route.rhumb``, from an RTZ file's
        ``geometryType``) keeps its own.
    method : Method, optional
        A variant of the method (docs/method.md §7b); default today's method.

    Returns
    -------
    Passage

    Raises
    ------
    InputError
        A schedule that does not fit the route (a leg that does not exist, a first row after the
        departure), or waves that would break.
    MissingConditionError
        A segment left without wind.
    MissingDepartureError
        A timed schedule or a forecast without a departure.
    InfeasibleLegError
        A segment whose track the ship cannot hold against the current.
    NotReadError
        The passage reaches places or times a forecast's files cover but that were not read
        (it was read with a smaller ``bbox`` or ``times``).

    Notes
    -----
    With a forecast, the time at which a segment is sampled is the time the ship reaches its
    midpoint, found by the forward walk of a timed schedule (:func:`windcur.walk.walk_forward`,
    no iteration to a fixed point): each interval between two of the forecast's steps (and of
    the schedule's rows) is a state, in which the ship sails at the speed over ground of the
    forecast at the interval's middle; the midpoint is reached walking through every change on
    the way, and the walk goes on from a segment's end reached at its midpoint state's speed.
    There the forecast is sampled, linear in time, and the segment's speed over ground, time and
    ETA follow from those conditions: the ETAs and the walk's times differ by the change of the
    speed over ground within a forecast interval (a minute or so on an ocean passage).
    """
    conditions = Conditions() if conditions is None else conditions
    rhumb = _leg_geometry(route, geometry)
    try:
        segs = geodesy.split(route.lat, route.lon, max_leg_nm, rhumb=rhumb)
    except TooManySegmentsError as e:
        raise e.at(route.source) from None
    n = len(segs.leg)
    dist = segs.distance_nm
    vs = leg_speeds(ship, route.legs)[segs.leg]
    rows = fc = sample = t_mid = None
    warnings = []
    if forecast is not None:
        forecast, warnings = _one_member(forecast)
        rows, fc, sample, t_mid, steep = _forecast_walk(forecast, route, segs, ship, conditions,
                                                        schedule, vs, method)
        warnings += steep
    elif schedule is not None:
        rows = _schedule_rows(schedule, route, segs, ship, conditions, dist / vs, vs, method)
    sources = _sources(segs.leg, conditions, route, schedule, rows, fc)
    cond = layer(sources)
    if method is not None:
        cond = method.apply(cond)
    if forecast is not None:
        _check_forecast_values(sources, route, segs, t_mid, forecast)  # before a late leg's gap
        warnings += _forecast_coverage(sample, sources, route, segs, t_mid, forecast)
    _require_wind(cond, route, segs, schedule, conditions)
    _check_waves(cond, route, segs)
    warnings += _sea_state_warnings(sources, route, segs, schedule)
    res = _evaluate(segs.mid_lat_deg, segs.course_deg, cond, ship, conditions.deflection_deg, vs,
                    method)

    tri = res["tri"]
    if not tri.feasible.all():
        raise _infeasible(route, segs, res, vs, int(np.argmin(tri.feasible)))

    flags = res["flags"]
    if forecast is not None:
        flags = flags | _forecast_wave_flags(sample, cond, res["wc"], n)
    cts = tri.cts_deg
    leeway_deg = None
    if ship.leeway_coefficient is not None:
        wind = np.broadcast_to(cond["wind_speed_ms"], (n,)) / K.MS_PER_KN
        leeway_deg = leeway(ship.leeway_coefficient, wind, cond["wind_from_deg"], tri.cts_deg, vs)
        cts = wrap360(tri.cts_deg - leeway_deg)
        flags = flags | LEEWAY | np.where(np.abs(leeway_deg) > LEEWAY_USUAL_MAX_DEG, LEEWAY_LARGE, 0)
    gale = (flags & BEYOND_PAPER) != 0
    top = float(np.max(np.broadcast_to(cond["wind_speed_ms"], (n,))[gale])) if gale.any() else 0.0
    warnings += _flag_warnings(route, segs.leg, flags, top)

    hours = dist / tri.sog_kn
    dr_hours = dist / vs
    offset = dr_offset(res["total_drift_kn"], dr_hours)
    cum = np.cumsum(hours)
    _check_duration(route, ship, float(dr_hours.sum()), float(cum[-1]))
    wc = res["wc"]
    eta = None
    if ship.depart is not None:
        eta = _datetime64(ship.depart) + np.round(cum * 3.6e9).astype("timedelta64[us]")
    segments = Segments(
        leg=segs.leg + 1,
        segment=segs.segment,
        segments_in_leg=segs.count,
        distance_nm=dist,
        course_deg=segs.course_deg,
        mid_lat_deg=segs.mid_lat_deg,
        mid_lon_deg=segs.mid_lon_deg,
        wind_speed_ms=np.broadcast_to(cond["wind_speed_ms"], (n,)),
        wind_from_deg=np.broadcast_to(cond["wind_from_deg"], (n,)),
        wave_height_m=np.broadcast_to(cond["wave_height_m"], (n,)),
        wave_period_s=np.broadcast_to(cond["wave_period_s"], (n,)),
        wave_current_kn=_per_segment(wc.wave_current_ms / K.MS_PER_KN, n),
        ekman_speed_kn=_per_segment(wc.ekman_speed_ms / K.MS_PER_KN, n),
        set_deg=res["set_deg"],
        drift_kn=res["drift_kn"],
        current_set_deg=np.broadcast_to(cond["current_set_deg"], (n,)),
        current_drift_kn=np.broadcast_to(cond["current_drift_kn"], (n,)),
        total_set_deg=res["total_set_deg"],
        total_drift_kn=res["total_drift_kn"],
        along_kn=tri.along_kn,
        cross_kn=tri.cross_kn,
        cts_deg=cts,
        sog_kn=tri.sog_kn,
        time_h=hours,
        elapsed_h=cum,
        eta=eta,
        dr_offset_nm=offset,
        source_code=_per_segment(np.asarray(wc.source_code).astype(np.int8), n),
        flag_bits=_per_segment(flags.astype(np.int32), n),
        schedule_line=None if schedule is None else np.asarray(schedule.lines)[rows],
        leeway_deg=leeway_deg,
        wave_from_deg=None if forecast is None else np.broadcast_to(cond["wave_from_deg"], (n,)),
        wind_source=None if forecast is None else origin(sources, "wind_speed_ms", (n,)),
        forecast_time=None if forecast is None else
        np.datetime64(0, "s") + np.round(t_mid).astype("timedelta64[s]"),
    )
    if schedule is not None and schedule.kind == "time":
        warnings += _held_too_long(schedule, route, segments, rows, ship)
    summary = _summary(route, ship, segments, vs)
    return Passage(route, ship, conditions, max_leg_nm, segments, summary, warnings, rhumb)


def _leg_geometry(route, geometry):
    """Per leg: rhumb line or not; the route's own geometry (RTZ) wins."""
    own = getattr(route, "rhumb", None)
    if own is not None:
        return np.asarray(own, dtype=bool)
    if geometry not in ("geodesic", "rhumb"):
        raise InvalidValueError(geometry, "is not a leg geometry: expected 'geodesic' or 'rhumb'")
    return np.full(route.legs, geometry == "rhumb")


def _flag_warnings(route, legs, flags, top_wind_ms=0.0):
    """One warning per flag that some segment has and that a reader must not miss, naming the
    legs (``legs``: 0-based leg of each element of ``flags``; ``top_wind_ms``: the strongest
    wind above the paper's tables, for their warning)."""
    held = drag_held_text(top_wind_ms)
    texts = ((LAT_CLAMPED, ("is within 10° of the equator, where eqs. 13-14 break down: "
                            "computed at the 10° limit")),
             (WAVE_CAL_BELOW10, ("has wind below the 10 m/s of the wave calibration: "
                                 "extrapolated linearly to zero at calm (windcur's "
                                 "assumption, not the paper's)")),
             (BEYOND_PAPER, (f"has wind above the {K.PAPER_WIND_MAX_MS:g} m/s of the "
                             f"paper's tables (up to {top_wind_ms:g} m/s): the figures are "
                             f"extrapolated{held} (docs/method.md §7d)")),
             (LEEWAY_LARGE, "has leeway above 10°, beyond the usual range of the handbook formula"))
    out = []
    flags = np.broadcast_to(flags, np.shape(legs))
    for bit, text in texts:
        hit = (flags & bit) != 0
        if hit.any():
            names = _legs_text(np.asarray(legs)[hit])
            verb = text
            if not names.startswith("leg "):  # the verb that begins the text, in the plural
                verb = ("are " + text[3:] if text.startswith("is ") else
                        "have " + text[4:] if text.startswith("has ") else text)
            out.append(f"{route.source}: {names} {verb}")
    return out


def _held_too_long(schedule, route, segments, rows, ship):
    """A warning when a timed schedule's last row is held for longer than the spacing of its
    last two rows (a late departure, a short schedule): the legs and the hours."""
    keys = schedule.keys
    if len(keys) < 2:
        return []
    last, spacing = keys[-1], keys[-1] - keys[-2]
    t0 = ship.depart.timestamp()
    mids = t0 + (np.asarray(segments.elapsed_h) - 0.5 * np.asarray(segments.time_h)) * 3600.0
    beyond = (np.asarray(rows) == len(keys) - 1) & (mids > last + spacing)
    if not beyond.any():
        return []
    held_h = (t0 + float(segments.elapsed_h[-1]) * 3600.0 - last) / 3600.0
    when = _iso_minute(datetime.fromtimestamp(last, timezone.utc))
    return [(f"{schedule.source}:{schedule.lines[-1]}: the last row ({when}) is held for "
            f"{held_h:.1f} h, until the arrival, longer than the {spacing / 3600.0:.1f} h between "
            f"the last two rows: {_legs_text(np.asarray(segments.leg)[beyond] - 1)} of "
            f"{route.name} use it more than {spacing / 3600.0:.1f} h after its time; expected "
            "rows that reach the arrival")]


def _datetime64(t: datetime):
    """An aware datetime as numpy datetime64[us] in UTC."""
    return np.datetime64(t.astimezone(timezone.utc).replace(tzinfo=None), "us")


def _iso_minute(t: datetime) -> str:
    """ISO 8601 UTC to the minute, rounded to the nearest minute (for messages)."""
    t = t.astimezone(timezone.utc) + timedelta(seconds=30)
    return t.strftime("%Y-%m-%dT%H:%MZ")


def _check_duration(route, ship, planned_h, corrected_h):
    """Refuse a passage longer than :data:`~windcur.limits.PASSAGE_H` (or one whose ETA a
    datetime cannot hold), so that no time or ETA printed is overflowed or ``NaT``."""
    longest = max(planned_h, corrected_h)
    what = "planned" if planned_h >= corrected_h else "corrected"
    if not PASSAGE_H.contains(longest):
        raise InputError(route.source, field="time_h", message=(
            f"the {what} passage takes {longest:,.0f} h ({longest / 8766:,.0f} years) at "
            f"{_speed_text(ship.speed_kn)}: expected {PASSAGE_H.expected}: a shorter route or a "
            "higher speed"))
    if ship.depart is not None:
        try:
            ship.depart + timedelta(hours=longest)
        except OverflowError:
            raise InputError(route.source, field="eta", message=(
                f"the {what} ETA, {longest:,.0f} h after the departure {_iso_second(ship.depart)}, "
                "is after the year 9999: expected an ETA a datetime can hold")) from None


def _speed_text(speed_kn) -> str:
    """'15 kn', or '6-15 kn' for speeds by leg (for messages)."""
    v = np.asarray(speed_kn, dtype=float)
    if v.ndim == 0 or v.min() == v.max():
        return f"{float(v.ravel()[0]):g} kn"
    return f"{v.min():g}-{v.max():g} kn"


def _iso_second(t: datetime) -> str:
    """ISO 8601 UTC to the second (for messages that compare two times: to the minute, 00:00:50
    would be "after" 00:00:30 and print as the same time)."""
    return t.astimezone(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def _per_segment(values, n):
    """``values`` for n segments, kept as one broadcast value when it is the same everywhere
    (a constant wind gives one wave current): saves a full array per such column."""
    values = np.asarray(values)
    if values.ndim == 0 or (values.size and values.strides[0] == 0):
        return np.broadcast_to(values.ravel()[:1].reshape(()), (n,))
    if n and (values == values[0]).all():
        return np.broadcast_to(values[0], (n,))
    return values


def _summary(route, ship, seg: Segments, vs) -> Summary:
    dist = seg.distance_nm
    total = float(dist.sum())
    planned = float((dist / vs).sum())
    corrected = float(seg.time_h.sum())
    along_ok = (vs + seg.along_kn > 0).all()
    along_only = float((dist / (vs + seg.along_kn)).sum()) if along_ok else math.nan
    v_mean = total / planned if planned > 0 else float(vs[0])  # D / planned time [kn]
    east, north = _leg_displacements(ship, seg, route.legs)
    leg_offset, _ = offset_polar(east, north)
    i = int(np.argmax(leg_offset))
    arrival, arrival_bearing = offset_polar(east.sum(), north.sum())
    depart = eta_planned = eta_corrected = None
    if ship.depart is not None:
        depart = ship.depart.astimezone(timezone.utc)
        eta_planned = depart + timedelta(hours=planned)
        eta_corrected = depart + timedelta(hours=corrected)
    return Summary(
        route=route.name,
        waypoints=len(route.lat),
        legs=route.legs,
        segments=len(dist),
        speed_kn=v_mean,
        draught_m=ship.draught_m,
        distance_nm=total,
        time_planned_h=planned,
        time_corrected_h=corrected,
        eta_error_h=planned - corrected,
        eta_error_along_h=planned - along_only,
        eta_error_cross_h=along_only - corrected,
        mean_along_current_kn=(total / along_only - v_mean) if along_ok else math.nan,
        max_dr_offset_nm=float(leg_offset[i]),
        max_dr_offset_leg=i + 1,
        arrival_dr_offset_nm=float(arrival),
        arrival_dr_offset_bearing_deg=float(arrival_bearing),
        depart=depart,
        eta_planned=eta_planned,
        eta_corrected=eta_corrected,
    )


def _leg_displacements(ship, seg, n_legs):
    """Per leg, the east and north parts [nm] of the current's displacement from the DR track
    over the leg steered uncorrected: the vector sum over its segments of current x DR time."""
    leg = np.asarray(seg.leg) - 1
    east, north = dr_displacement(np.broadcast_to(seg.total_set_deg, leg.shape),
                                  np.broadcast_to(seg.total_drift_kn, leg.shape),
                                  seg.distance_nm / leg_speeds(ship, n_legs)[leg])
    return np.bincount(leg, east, n_legs), np.bincount(leg, north, n_legs)


def _vector_mean(weights, speed, direction_deg, leg, n_legs):
    """Per leg: the weighted mean of vectors (speed toward/from a direction): (speed, dir)."""
    rad = np.radians(direction_deg)
    east = np.bincount(leg, weights * speed * np.sin(rad), n_legs)
    north = np.bincount(leg, weights * speed * np.cos(rad), n_legs)
    total = np.bincount(leg, weights, n_legs)
    length, bearing = offset_polar(east, north)
    with np.errstate(invalid="ignore", divide="ignore"):
        return length / total, bearing


def _legs(p: Passage) -> Legs:
    """The per-leg table of a passage, from its segments (vectorised over segments)."""
    s = p.segments
    n_legs = p.route.legs
    leg = np.asarray(s.leg) - 1
    dist = s.distance_nm
    time = np.bincount(leg, s.time_h, n_legs)
    distance = np.bincount(leg, dist, n_legs)
    _, course = _vector_mean(dist, np.ones_like(dist), s.course_deg, leg, n_legs)
    _, cts = _vector_mean(dist, np.ones_like(dist), s.cts_deg, leg, n_legs)
    drift, set_ = _vector_mean(s.time_h, np.broadcast_to(s.total_drift_kn, leg.shape),
                               np.broadcast_to(s.total_set_deg, leg.shape), leg, n_legs)
    wind = np.broadcast_to(s.wind_speed_ms, leg.shape)
    wind_mean = np.bincount(leg, s.time_h * wind, n_legs) / time
    _, wind_from = _vector_mean(s.time_h, wind, np.broadcast_to(s.wind_from_deg, leg.shape),
                                leg, n_legs)
    elapsed = np.cumsum(time)
    eta = None
    if p.ship.depart is not None:
        eta = _datetime64(p.ship.depart) + np.round(elapsed * 3.6e9).astype("timedelta64[us]")
    names = p.route.names
    east, north = _leg_displacements(p.ship, s, n_legs)
    offset, bearing = offset_polar(east, north)
    leeway_mean = None
    if s.leeway_deg is not None:
        leeway_mean = np.bincount(leg, dist * s.leeway_deg, n_legs) / distance
    return Legs(
        leg=np.arange(1, n_legs + 1),
        from_name=list(names[:-1]),
        to_name=list(names[1:]),
        distance_nm=distance,
        course_deg=course,
        cts_deg=cts,
        sog_kn=distance / time,
        speed_kn=leg_speeds(p.ship, n_legs),
        time_h=time,
        elapsed_h=elapsed,
        eta=eta,
        set_deg=set_,
        drift_kn=drift,
        wind_speed_ms=wind_mean,
        wind_from_deg=wind_from,
        cts_correction_deg=np.mod(cts - course + 180.0, 360.0) - 180.0,
        leg_dr_offset_nm=offset,
        leg_dr_offset_bearing_deg=bearing,
        leeway_deg=leeway_mean,
    )


def _schedule_rows(schedule, route, segs, ship, conditions, dr_hours, vs, method=None,
                   check_only=False):
    """The schedule row of each segment, after checking that the schedule fits the route
    (``check_only``: a timed schedule is only checked; a forecast's walk finds its rows)."""
    line0 = schedule.lines[0]
    if schedule.kind == "leg":
        too_far = schedule.keys > route.legs
        if too_far.any():
            i = int(np.argmax(too_far))
            raise InputError(schedule.source, schedule.lines[i], "leg", f"{schedule.keys[i]:g}",
                             f"is out of range: the route {route.name} has {route.legs} legs")
        if schedule.keys[0] > 1:
            k = int(schedule.keys[0])
            raise InputError(schedule.source, line0, "leg", f"{k}",
                             f"leaves {_legs_text(range(k - 1))} of {route.name} without conditions: "
                             "expected a first row for leg 1")
        return np.searchsorted(schedule.keys, segs.leg + 1, side="right") - 1
    if ship.depart is None:
        raise MissingDepartureError("a timed schedule", file=schedule.source)
    t0 = ship.depart.timestamp()
    if schedule.keys[0] > t0:
        first = datetime.fromtimestamp(schedule.keys[0], timezone.utc)
        dep = ship.depart.astimezone(timezone.utc)
        start = np.concatenate(([0.0], np.cumsum(dr_hours)))
        reached = start[:-1] * 3600.0 + t0 < schedule.keys[0]
        legs = np.unique(segs.leg[reached])
        cell = schedule.texts[0] if schedule.texts else _iso_second(first)  # as written
        raise InputError(schedule.source, line0, "time", cell,
                         f"is after the departure {_iso_second(dep)}: {_legs_text(legs)} of {route.name} "
                         f"(from {route.names[0]}) would have no conditions from {_iso_second(dep)} to "
                         f"{_iso_second(first)}: expected a first row at or before the departure")
    if check_only:
        return None
    return _timed_rows(schedule, route, segs, ship, conditions, t0, vs, method)


def _timed_rows(schedule, route, segs, ship, conditions, t0, vs, method=None):
    """Schedule rows of a timed schedule: each segment takes the row in force when the ship
    reaches its midpoint, walking forward through every row change on the way at the speed over
    ground of the row in force in each piece (:func:`windcur.walk.walk_forward`; row r is the
    walk's state r). Segments are evaluated in vectorised blocks: O(segments + schedule rows).
    """

    def sog_kn(row, sl):
        cond = _conditions(segs.leg[sl], conditions, route, schedule, row, method)
        res = _evaluate(segs.mid_lat_deg[sl], segs.course_deg[sl], cond, ship,
                        conditions.deflection_deg, vs[sl], method)
        sog = res["tri"].sog_kn
        # an infeasible segment is reported by the final pass; here it moves at its DR speed
        return np.where(np.isfinite(sog), sog, vs[sl])

    return walk_forward(segs.distance_nm, t0, schedule.keys[1:], sog_kn).state


def _check_waves(cond, route, segs):
    """Refuse breaking waves (H / lambda > 1/7: eq. 15 does not hold). A period without a height
    never reaches here: the layering leaves it out, and :func:`_sea_state_warnings` says so."""
    shape = segs.leg.shape
    h = np.broadcast_to(cond["wave_height_m"], shape)
    t = np.broadcast_to(cond["wave_period_s"], shape)
    both = ~np.isnan(h) & ~np.isnan(t)
    if both.any():
        # eq. 15's height: a forecast's Hs/√2 (docs/method.md §7a), a given height as it is
        h15 = np.where(np.broadcast_to(cond.get("wave_hs", False), shape), h / math.sqrt(2.0), h)
        with np.errstate(invalid="ignore", divide="ignore"):
            steep = np.where(both, steepness(h15, np.where(both, t, 1.0)), 0.0)
        bad = steep > MAX_WAVE_STEEPNESS
        if bad.any():
            i = int(np.argmax(bad))
            raise InputError(route.source, message=(
                f"{_legs_text(segs.leg[bad])}: a wave of {h[i]:g} m with a period of {t[i]:g} s "
                f"is steeper (H/λ = {steep[i]:.2f}) than the 1/7 at which waves break: expected a "
                "longer period or a lower wave"))


def _require_wind(cond, route, segs, schedule, conditions):
    """Every segment needs a wind speed and direction: none from any source, or a gap in a
    schedule or in the route's columns, is a :class:`MissingConditionError` naming the legs."""
    for f, what in (("wind_speed_ms", "wind speed"), ("wind_from_deg", "wind direction")):
        missing = np.broadcast_to(np.isnan(cond[f]), segs.leg.shape)
        if not missing.any():
            continue
        legs = np.unique(segs.leg[missing])
        if not given_anywhere(route, schedule, conditions, f):
            raise MissingConditionError(f"{route.source}: no {what}: none given for the route, "
                                        f"and no schedule or route column {f}",
                                        file=route.source, field=f, legs=legs, anywhere=False)
        i = int(np.argmax(missing))
        leg = int(segs.leg[i])
        several = len(legs) > 1
        why = (f" (the schedule {schedule.source} has no {f} column)"
               if schedule is not None and f not in schedule.fields else "")
        raise MissingConditionError(
            f"{route.source}: {_legs_text(legs)} ({route.names[leg]} → {route.names[leg + 1]}"
            f"{', first' if several else ''}) {'have' if several else 'has'} no {what}{why}",
            file=route.source, field=f, legs=legs, leg=leg + 1)


def _infeasible(route, segs, res, vs, i):
    """The error for segment i, whose track the ship cannot hold: with the figures."""
    tri = res["tri"]
    leg = int(segs.leg[i])
    where = (f"{route.source}: leg {leg + 1} segment {int(segs.segment[i])} "
             f"({route.names[leg]} → {route.names[leg + 1]}, course {segs.course_deg[i]:.0f}°)")
    cross = abs(float(tri.cross_kn[i]))
    if not np.isfinite(cross):  # not reachable with the inputs' limits; never print a NaN
        return InfeasibleLegError(f"{where}: the current could not be computed from the conditions "
                                  "there: expected plausible wind and wave values", leg=leg + 1)
    v = float(vs[i])
    if cross >= v:
        text = (f"the cross-track current {cross:.2f} kn reaches the ship's speed {v:.2f} kn: "
                "the track cannot be held")
    else:
        beta = np.arcsin(tri.cross_kn[i] / v)
        sog = v * np.cos(beta) + tri.along_kn[i]
        text = (f"the speed over ground would be {sog:.2f} kn against a current of "
                f"{res['total_drift_kn'][i]:.2f} kn setting {res['total_set_deg'][i]:.0f}°: "
                "the ship cannot make way along the track")
    return InfeasibleLegError(f"{where}: {text}", leg=leg + 1, file=route.source)


# --- forecasts ---------------------------------------------------------------------------

def forecast_window(route, ship: Ship, max_leg_nm=60.0, margin=0.03, geometry="geodesic"):
    """The area and times of a forecast a passage needs: ``(bbox, (first, last))`` for
    :func:`windcur.read_forecast`.

    The box (west, south, east, north) [deg] holds the segments' midpoints (a geodesic leg
    bulges poleward of its ends); the times run from the departure to the arrival at the speed
    through the water, plus ``margin`` of the passage time (a head current makes it longer; a
    passage that needs more raises :class:`~windcur.forecast.NotReadError`).
    """
    from windcur.forecast import bbox_of

    if ship.depart is None:
        raise MissingDepartureError("a forecast", file=route.source)
    segs = geodesy.split(route.lat, route.lon, max_leg_nm,
                         rhumb=_leg_geometry(route, geometry))
    planned_h = float((segs.distance_nm / leg_speeds(ship, route.legs)[segs.leg]).sum())
    t0 = ship.depart.timestamp()
    return (bbox_of(segs.mid_lat_deg, segs.mid_lon_deg),
            (t0, t0 + planned_h * (1.0 + margin) * 3600.0))


def _one_member(forecast):
    """An ensemble forecast plans with one member (the control, 0, when there is one)."""
    if forecast.members is None:
        return forecast, []
    members = np.asarray(forecast.members)
    k = 0 if (members == 0).any() else int(members.min())
    name = ", ".join(forecast.sources) or "the forecast"
    text = (f"{name}: an ensemble of {len(members)} members: member {k} used (the spread is "
            "not used here)")
    return forecast.select_member(k), [text]


def _forecast_walk(forecast, route, segs, ship, conditions, schedule, vs, method):
    """When the ship reaches each midpoint, under the forecast (and a schedule): the forward
    walk of :func:`windcur.walk.walk_forward` with a state for each interval between the
    forecast's steps and the schedule's rows (see :func:`plan`'s Notes).

    Returns (schedule rows or None, the forecast's values per segment, the sample, the
    midpoint times [POSIX s], warnings)."""
    if ship.depart is None:
        raise MissingDepartureError("a forecast", file=", ".join(forecast.sources) or "forecast")
    t0 = ship.depart.timestamp()
    steps = [f.time_s for f in forecast.fields.values()]
    timed = schedule is not None and schedule.kind == "time"
    leg_rows = None
    if schedule is not None:
        if timed:  # the schedule's own checks (a first row after the departure...)
            _schedule_rows(schedule, route, segs, ship, conditions, segs.distance_nm / vs, vs,
                           method, check_only=True)
        else:
            leg_rows = _schedule_rows(schedule, route, segs, ship, conditions,
                                      segs.distance_nm / vs, vs, method)
    change = np.unique(np.concatenate(steps + ([schedule.keys[1:]] if timed else [])))
    lo = np.concatenate(([-np.inf], change))
    hi = np.concatenate((change, [np.inf]))
    rep_t = np.where(np.isfinite(lo) & np.isfinite(hi), 0.5 * (lo + hi),
                     np.where(np.isfinite(lo), lo + 1.0, hi - 1.0))  # each state's sampling time
    state_rows = (np.searchsorted(schedule.keys, rep_t, side="right") - 1) if timed else None

    points = forecast.sampler(segs.mid_lat_deg, segs.mid_lon_deg)

    def evaluate(states, sl, t, unread_ok=False):
        """SOGs [kn] of segments ``sl`` (a slice or indices) under ``states`` sampled at ``t``,
        and which points lie where the forecast was not read."""
        fc, _sample, _, unread = _sampled(points, segs, t, route, sl, unread_ok=unread_ok)
        rows = state_rows[states] if timed else (None if leg_rows is None else leg_rows[sl])
        cond = _conditions(segs.leg[sl], conditions, route, schedule, rows, method, fc)
        with np.errstate(invalid="ignore"):
            sog = _evaluate(segs.mid_lat_deg[sl], segs.course_deg[sl], cond, ship,
                            conditions.deflection_deg, vs[sl], method)["tri"].sog_kn
        # no wind yet, or a track that cannot be held: the final pass says so
        return np.where(np.isfinite(sog) & (sog > 0), sog, vs[sl]), unread

    n, n_states = len(segs.leg), len(change) + 1
    if n * n_states <= WALK_TABLE_MAX:
        # every segment under every state in one vectorised evaluation (a walk through many
        # forecast steps would otherwise evaluate a few segments at a time, once a step)
        every = np.tile(np.arange(n), n_states)
        state_of = np.repeat(np.arange(n_states), n)
        table, unread = (a.reshape(n_states, n) for a in evaluate(
            state_of, every, rep_t[state_of], unread_ok=True))

        def sog_kn(state, sl):
            if unread[state, sl].any():
                _not_read(segs, sl, rep_t[state])
            return table[state, sl]
    else:
        def sog_kn(state, sl):
            return evaluate(state, sl, rep_t[state])[0]

    walk = walk_forward(segs.distance_nm, t0, change, sog_kn)
    fc, sample, steep, _ = _sampled(points, segs, walk.mid_s, route)
    rows = state_rows[walk.state] if timed else leg_rows
    return rows, fc, sample, walk.mid_s, steep


def _not_read(segs, sl, t_mid):
    """Raise the :class:`~windcur.forecast.NotReadError` of segments ``sl`` sampled at
    ``t_mid``: the places and times to read the forecast again for."""
    from windcur.forecast import NotReadError, bbox_of

    raise NotReadError(bbox_of(segs.mid_lat_deg[sl], segs.mid_lon_deg[sl]),
                       (float(np.min(t_mid)), float(np.max(t_mid))))


def _sampled(points, segs, t_mid, route, sl=slice(None), unread_ok=False):
    """The forecast's condition values at the midpoints of segments ``sl`` (a slice or
    indices) at times ``t_mid`` (``points``: a :class:`~windcur.forecast.PointSampler` of all
    the midpoints); a sea that would break in eq. 15 (Hs/√2 over λ above 1/7) loses its period
    (eq. 16 is used), with a warning.

    Returns (values, sample, warnings, where the forecast was not read). A point where it was
    not read raises :class:`~windcur.forecast.NotReadError` unless ``unread_ok``."""
    from windcur.forecast import NoData

    sample = points.sample(t_mid, sl)
    unread = np.zeros(len(segs.mid_lat_deg[sl]), dtype=bool)
    for code in sample.no_data.values():
        unread |= code == NoData.NOT_DECODED
    if unread.any() and not unread_ok:
        _not_read(segs, sl, t_mid)
    fc = forecast_values(sample)
    warnings = []
    if "wave_period_s" in fc:
        h, t = fc["wave_height_m"] / math.sqrt(2.0), fc["wave_period_s"]
        with np.errstate(invalid="ignore"):
            steep = steepness(h, np.where(np.isnan(t), 1.0, t)) > MAX_WAVE_STEEPNESS
        # a period below any sea's is bad data, refused where used (_check_forecast_values)
        steep &= ~np.isnan(h) & ~np.isnan(t) & ~(t < WAVE_PERIOD_S.lo)
        if steep.any():
            fc["wave_period_s"] = np.where(steep, np.nan, t)
            warnings.append(f"{route.source}: {_legs_text(segs.leg[sl][steep])}: the forecast's "
                            "sea is steeper than the 1/7 at which waves break: eq. 16 used with "
                            "its height")
    return fc, sample, warnings, unread


_COVER = (("wind", "wind_speed_ms", "wind"), ("wave_height", "wave_height_m", "waves"),
          ("current", "current_drift_kn", "current"))


def _forecast_coverage(sample, sources, route, segs, t_mid, forecast):
    """Warnings for segments where the forecast has no data and another source is used (or
    none, for waves and current); a :class:`MissingConditionError` where nothing gives the
    wind, naming the first such leg, its position and time, and the forecast's coverage."""
    from windcur.forecast import NoData, position_text, time_text

    n = len(segs.leg)
    k_forecast = SOURCES.index("forecast")
    warnings = []
    for group, f, what in _COVER:
        code = np.asarray(sample.no_data[group])
        lacking = (code != NoData.OK) & (code != NoData.NOT_IN_FORECAST)
        if not lacking.any():
            continue
        used = origin(sources, f, (n,))
        lacking &= (used == -1) | (used > k_forecast)  # not where a route or schedule gives it
        if group == "wind" and (lacking & (used == -1)).any():
            i = int(np.argmax(lacking & (used == -1)))
            leg = int(segs.leg[i])
            f0, f1 = sample.forecast.fields["wind_u_ms"].available_s
            raise MissingConditionError(
                f"{route.source}: leg {leg + 1} ({route.names[leg]} → {route.names[leg + 1]}) at "
                f"{position_text(segs.mid_lat_deg[i], segs.mid_lon_deg[i])} on "
                f"{time_text(t_mid[i])} is {sample.why('wind', code[i])}, and no other source "
                f"gives the wind (the forecast covers {forecast.area_text('wind_u_ms')} from "
                f"{time_text(f0)} to {time_text(f1)})",
                file=route.source, field="wind_speed_ms", legs=np.unique(segs.leg[lacking]),
                anywhere=True, leg=leg + 1)
        for c in np.unique(code[lacking]).tolist():
            for fallback in (True, False):
                hit = lacking & (code == c) & ((used >= 0) if fallback else (used == -1))
                if not hit.any():
                    continue
                if fallback:
                    then = f"command-line {what} used"
                elif group == "wave_height":
                    then = "no waves from another source: the wave current from the calibration"
                else:
                    then = "no background current there"
                warnings.append(f"{route.source}: {_legs_text(segs.leg[hit])}: "
                                f"{sample.why(group, c)}: {then}")
    return warnings


def _check_forecast_values(sources, route, segs, t_mid, forecast):
    """An :class:`InputError` for a forecast value used on a segment outside what windcur takes
    from any source (:func:`windcur.conditions.beyond_limits`: a wind above 50 m/s, a negative
    wave height...), naming the file, the first leg, its position and time, and the value."""
    from windcur.forecast import position_text, time_text

    n = len(segs.leg)
    k_forecast = SOURCES.index("forecast")
    given = dict(sources)["forecast"]
    used = {f: origin(sources, f, (n,)) == k_forecast for f in given}
    bad = beyond_limits(given, used)
    if bad is None:
        return
    f, what, unit, limit, (i,) = bad
    leg = int(segs.leg[i])
    v = float(np.broadcast_to(given[f], (n,))[i])
    raise InputError(", ".join(forecast.sources) or "the forecast", field=f, leg=leg + 1,
                     message=(f"leg {leg + 1} ({route.names[leg]} → {route.names[leg + 1]}) at "
                              f"{position_text(segs.mid_lat_deg[i], segs.mid_lon_deg[i])} on "
                              f"{time_text(t_mid[i])}: the forecast's {what} is {v:.6g} {unit}: "
                              f"expected {limit.expected}"))


def _forecast_wave_flags(sample, cond, wc, n):
    """The §7a flags of segments whose waves came from the forecast: ``total-sea`` (no
    wind-sea partition for the height, or for the period or direction used) and
    ``peak-period`` (eq. 15 with a peak period); ``hs-equivalent-height`` the model sets."""
    from windcur.forecast import PEAK_PERIOD as PEAK
    from windcur.forecast import TOTAL_SEA as TOTAL

    hs = np.broadcast_to(np.asarray(cond["wave_hs"], dtype=bool), (n,))
    if not hs.any():
        return 0
    eq15 = np.broadcast_to(np.asarray(wc.source_code) == WAVE_STOKES, (n,))
    direction = ~np.isnan(np.broadcast_to(cond["wave_from_deg"], (n,)))
    total = np.zeros(n, dtype=bool)
    if sample.wave_sea == TOTAL:
        total |= hs
    if sample.wave_period_sea == TOTAL:
        total |= hs & eq15
    if sample.wave_direction_sea == TOTAL:
        total |= hs & direction
    bits = np.where(total, TOTAL_SEA, 0)
    if sample.wave_period_kind == PEAK:
        bits = bits | np.where(hs & eq15, PEAK_PERIOD, 0)
    return bits
