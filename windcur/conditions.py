"""Conditions on a route and their layering per segment.

A segment's wind, waves and background current can come from several sources. They are layered
most specific first, cell by cell: a value a more specific source leaves empty (NaN) is filled
by the next one. Today's sources, in that order:

1. ``route``: the route's own columns, per waypoint, for the leg that starts there;
2. ``schedule``: the :class:`Schedule` row in force on the segment (by leg, or by the time the
   ship reaches the segment's midpoint);
3. ``forecast``: a :class:`~windcur.forecast.Forecast` sampled at the segment's midpoint at the
   time the ship gets there (:func:`forecast_values`);
4. ``command-line``: the :class:`Conditions` given for the whole route.

The sea state is one unit: wave height, period and direction come together from the most
specific source that gives a height (:data:`SEA_STATE`), never a height from one source with a
period from another; :func:`sea_state_notes` says where a source's period is left out.

A source is a name and a mapping of condition field -> values (a 0-d value for the whole route
or one value per segment, NaN where it gives nothing); a gridded forecast sampled at the
segments' midpoints is one more such mapping, put in the list where it belongs. Pure numpy: no
files, no terminals.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from windcur import constants as K

#: Condition fields a segment carries (units in the names); wind speed in knots is converted.
#: ``wave_from_deg`` (where the waves come from) is given by forecasts.
FIELDS = ("wind_speed_ms", "wind_from_deg", "wave_height_m", "wave_period_s", "wave_from_deg",
          "wave_current_kn", "current_set_deg", "current_drift_kn")
#: Source names, most specific first; a segment's ``wind_source`` is an index into it.
SOURCES = ("route", "schedule", "forecast", "command-line")


@dataclass(frozen=True)
class Conditions:
    """Conditions for the whole route; None = not given.

    Attributes
    ----------
    wind_speed_ms : float or None
        U10, the wind at 10 m [m/s].
    wind_from_deg : float or None
        Where the wind comes FROM [deg true].
    wave_height_m, wave_period_s : float or None
        Significant wave height [m] and period [s] (docs/method.md §7a).
    wave_current_kn : float or None
        The wave current given directly [kn].
    current_set_deg, current_drift_kn : float or None
        A background current (pilot charts, a current atlas): where it goes [deg true] and its
        speed [kn], added to the wind current as a vector.
    deflection_deg : float or None
        Override of the Fig. 1 deflection gamma [deg].
    """

    wind_speed_ms: float | None = None
    wind_from_deg: float | None = None
    wave_height_m: float | None = None
    wave_period_s: float | None = None
    wave_current_kn: float | None = None
    current_set_deg: float | None = None
    current_drift_kn: float | None = None
    deflection_deg: float | None = None

    def values(self) -> dict:
        """Field -> 0-d float value (NaN where not given), a source for :func:`layer`."""
        return {f: np.float64(np.nan if getattr(self, f, None) is None else getattr(self, f))
                for f in FIELDS}


@dataclass
class Schedule:
    """Rows of conditions that apply from a time or from a leg, each until the next.

    Attributes
    ----------
    source : str
        The file it came from, for messages.
    kind : {"time", "leg"}
        What the rows are keyed by.
    keys : ndarray
        POSIX seconds (kind ``time``) or 1-based leg numbers (kind ``leg``), increasing.
    lines : list of int
        The source line of each row.
    fields : dict
        Condition field -> per-row array (NaN: not given); wind speed in m/s.
    warnings : list of str
    texts : list of str or None
        Each row's time or leg as written in the file, for messages (None: not from a file).
    """

    source: str
    kind: str
    keys: np.ndarray
    lines: list
    fields: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    texts: list | None = None

    def rows_values(self, rows) -> dict:
        """Field -> values of the given row index (or array of indices), a source for
        :func:`layer`."""
        return {f: v[rows] for f, v in self.fields.items()}


def route_values(route, legs) -> dict:
    """Field -> per-segment values of a route's own columns, for segments on 0-based ``legs``;
    a ``wind_speed_kn`` column fills what ``wind_speed_ms`` leaves empty."""
    wp = dict(route.conditions)
    if "wind_speed_kn" in wp:
        kn = wp.pop("wind_speed_kn") * K.MS_PER_KN
        wp["wind_speed_ms"] = np.where(np.isnan(wp["wind_speed_ms"]), kn, wp["wind_speed_ms"]) \
            if "wind_speed_ms" in wp else kn
    return {f: v[legs] for f, v in wp.items()}


#: The fields of a sea state, taken together from one source (docs/method.md §7a): the most
#: specific source that gives a wave height gives the period and direction with it, or none.
SEA_STATE = ("wave_height_m", "wave_period_s", "wave_from_deg")


def _overlay(sources, f):
    """Field ``f`` cell by cell from the most specific source that gives it (NaN: none)."""
    arr = np.float64(np.nan)
    for _, values in reversed(sources):  # least specific first, each overlaid by the next
        v = values.get(f)
        if v is not None:
            arr = v if np.ndim(arr) == 0 and np.isnan(arr) and np.ndim(v) == 0 \
                else np.where(np.isnan(v), arr, v)
    return arr


def _sea_state(sources, f):
    """Sea-state field ``f`` cell by cell from the most specific source that gives a height."""
    arr = np.float64(np.nan)
    for _, values in reversed(sources):
        h = values.get("wave_height_m")
        if h is None:
            continue
        v = values.get(f, np.float64(np.nan))
        if np.ndim(h) == 0 and np.ndim(v) == 0:
            arr = arr if np.isnan(h) else v
        else:
            arr = np.where(np.isnan(h), arr, v)
    return arr


def layer(sources) -> dict:
    """Per-segment conditions from ``sources``, most specific first.

    Every field is taken cell by cell from the most specific source that gives it, except the
    sea state (:data:`SEA_STATE`): height, period and direction come together from the most
    specific source that gives a height, so that a height from one source never meets a period
    from another (which would turn eq. 16 into eq. 15). :func:`sea_state_notes` says where a
    period was left out so.

    Parameters
    ----------
    sources : sequence of (name, mapping)
        Each mapping is field -> values (0-d or per segment), NaN where it gives nothing.

    Returns
    -------
    dict
        Field -> values for every field of :data:`FIELDS`. A condition that is the same on every
        segment stays a 0-d value (NaN when no source gives it), so the model computes it once
        instead of once per segment. ``wave_hs`` says where the sea state is a forecast's
        significant height (eq. 15 then takes Hs/√2, docs/method.md §7a): a bool array, or
        False.
    """
    out = {f: _sea_state(sources, f) if f in SEA_STATE and f != "wave_height_m"
           else _overlay(sources, f) for f in FIELDS}
    out["wave_hs"] = False
    names = [name for name, _ in sources]
    if "forecast" in names:
        k = names.index("forecast")
        h = sources[k][1].get("wave_height_m")
        if h is not None:
            use = ~np.isnan(h)
            for _, values in sources[:k]:
                use = use & np.isnan(values.get("wave_height_m", np.float64(np.nan)))
            out["wave_hs"] = use
    return out


def origin(sources, f, shape) -> np.ndarray:
    """Per segment, the index in :data:`SOURCES` of the source that gives field ``f`` (the most
    specific one with a value), or -1 where none does."""
    code = np.full(shape, -1, dtype=np.int8)
    for name, values in reversed(sources):
        v = values.get(f)
        if v is not None:
            code = np.where(np.isnan(np.broadcast_to(v, shape)), code,
                            np.int8(SOURCES.index(name)))
    return code


def forecast_values(sample) -> dict:
    """Condition field -> per-point values of a :class:`~windcur.forecast.ForecastSample`
    (NaN where the forecast has no data). A wave period or direction without a height at the
    same point is left out (the sea state is one unit)."""
    h = sample.wave_height_m
    out = {"wind_speed_ms": sample.wind_speed_ms, "wind_from_deg": sample.wind_from_deg,
           "current_set_deg": sample.current_set_deg,
           "current_drift_kn": sample.current_drift_kn}
    if sample.forecast.has_waves:
        out["wave_height_m"] = h
        out["wave_period_s"] = np.where(np.isnan(h), np.nan, sample.wave_period_s)
        out["wave_from_deg"] = np.where(np.isnan(h), np.nan, sample.wave_from_deg)
    return out


def sea_state_notes(sources) -> list:
    """Where a sea-state field of a source is not used, for the warnings of a passage.

    Returns
    -------
    list of (kind, name, other, field, where)
        ``kind`` is ``"alone"``: source ``name`` gives ``field`` without a wave height (``other``
        None); or ``"not-combined"``: the sea state comes from ``name``, whose height has no
        ``field``, while the less specific source ``other`` gives a height and that field, not
        combined with it. ``where`` is a bool mask (0-d or per segment) of the cells concerned.
    """
    nan = np.float64(np.nan)
    notes = []
    fields = [f for f in SEA_STATE if f != "wave_height_m"]
    for k, (name, values) in enumerate(sources):
        h = values.get("wave_height_m", nan)
        for f in fields:
            v = values.get(f)
            if v is None:
                continue
            alone = np.isnan(h) & ~np.isnan(v)
            if np.any(alone):
                notes.append(("alone", name, None, f, alone))
        # where this source gives the sea state, without some of its fields
        chosen = ~np.isnan(h)
        for more in sources[:k]:
            chosen = chosen & np.isnan(more[1].get("wave_height_m", nan))
        if not np.any(chosen):
            continue
        for f in fields:
            lacking = chosen & np.isnan(values.get(f, nan))
            for other, ovalues in sources[k + 1:]:
                lost = lacking & ~np.isnan(ovalues.get("wave_height_m", nan)) \
                    & ~np.isnan(ovalues.get(f, nan))
                if np.any(lost):
                    notes.append(("not-combined", name, other, f, lost))
                    lacking = lacking & ~lost
    return notes


def given_anywhere(route, schedule, conditions, f) -> bool:
    """Whether any source could give field ``f`` at all (else it is missing everywhere)."""
    if getattr(conditions, f) is not None or (schedule is not None and f in schedule.fields):
        return True
    return f in route.conditions or (f == "wind_speed_ms" and "wind_speed_kn" in route.conditions)


def beyond_limits(values: dict, used: dict):
    """The first forecast value used that windcur takes from no source
    (:data:`windcur.limits.FORECAST_LIMITS`): ``(field, words, unit, limit, index)``, or None.

    ``values``: field -> per-point values; ``used``: field -> where they are used (bool, the
    same shape). Both bounds are checked (a NaN is no value; an infinity is beyond), except
    the period of a calm sea (no wave height), which is not looked at."""
    from windcur.limits import FORECAST_LIMITS

    for f, what, unit, limit in FORECAST_LIMITS:
        where = np.asarray(used.get(f, False), dtype=bool)
        if not where.any():
            continue
        v = np.broadcast_to(np.asarray(values[f], dtype=float), where.shape)
        with np.errstate(invalid="ignore"):
            low = v < limit.lo
            if f == "wave_period_s":
                low &= np.broadcast_to(np.asarray(values.get("wave_height_m", np.nan),
                                                  dtype=float), where.shape) > 0
            bad = where & (low | (v > limit.hi) | np.isinf(v))
        if bad.any():
            return f, what, unit, limit, np.unravel_index(int(np.argmax(bad)), bad.shape)
    return None

