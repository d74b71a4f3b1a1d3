"""Every plausibility limit of an input, once: field, bounds, unit and the text of the message.

Not from the paper: bounds beyond which a value is a typing mistake, not a sea state, so that
windcur refuses it instead of printing overflowed or meaningless figures. The command-line types
(:mod:`windcur.cli.options`), the file readers (:mod:`windcur.io`) and the forecast readers all
check against these objects, so a limit and its message are written here only. Pure Python (no
numpy): imported on the command line's start-up path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from windcur.constants import MS_PER_KN, G


@dataclass(frozen=True)
class Limit:
    """The accepted range of one input.

    ``lo_open`` makes the lower bound exclusive. ``text`` overrides the generated description
    (``a wind speed from 0 to 50 m/s``) where a bare range reads badly (directions)."""

    field: str
    lo: float | None
    hi: float | None
    unit: str
    what: str
    lo_open: bool = False
    text: str | None = None
    note: str = ""  #: why the bound is where it is (for the docs and the help)

    @property
    def expected(self) -> str:
        """What a message says was expected: ``a wave height from 0 to 30 m``."""
        if self.text is not None:
            return self.text
        if self.lo is not None and self.hi is not None:
            low = f"> {self.lo:g}" if self.lo_open else f"from {self.lo:g}"
            joint = " and up to " if self.lo_open else " to "
            return f"{self.what} {low}{joint}{self.hi:g} {self.unit}".rstrip()
        if self.lo is not None:
            return f"{self.what} {'>' if self.lo_open else '≥'} {self.lo:g} {self.unit}".rstrip()
        return f"{self.what} ≤ {self.hi:g} {self.unit}".rstrip()

    def contains(self, x: float) -> bool:
        """Whether the finite number ``x`` lies inside (NaN and infinities never do)."""
        if not math.isfinite(x):
            return False
        if self.lo is not None and (x <= self.lo if self.lo_open else x < self.lo):
            return False
        return self.hi is None or x <= self.hi

    def scaled(self, factor: float, unit: str, field: str) -> Limit:
        """The same limit in another unit (a wind in knots from one in m/s)."""
        return Limit(field, None if self.lo is None else self.lo * factor,
                     None if self.hi is None else self.hi * factor, unit, self.what,
                     self.lo_open, None, self.note)


WIND_MAX_MS = 50.0
"""Strongest wind the method is used for [m/s]: the paper's tables stop at 25 m/s and the drag of
the sea levels off above about 33 m/s (docs/method.md §7d); beyond 50 m/s the figures would be
extrapolated twice over, so windcur refuses them as outside the method."""

WIND_BEYOND = "stronger winds are outside the method"
"""Why a wind above :data:`WIND_MAX_MS` is refused, for the messages."""

WIND_SPEED_MS = Limit("wind_speed_ms", 0.0, WIND_MAX_MS, "m/s", "a wind speed",
                      text=f"a wind speed from 0 to {WIND_MAX_MS:g} m/s ({WIND_BEYOND})",
                      note="outside the method above it: the paper's tables stop at 25 m/s and "
                           "the drag of the sea levels off above 33 m/s (docs/method.md §7d)")
WIND_SPEED_KN = Limit("wind_speed_kn", 0.0, WIND_MAX_MS / MS_PER_KN, "kn", "a wind speed",
                      text=f"a wind speed from 0 to {WIND_MAX_MS / MS_PER_KN:.0f} kn "
                           f"({WIND_BEYOND})")
DIRECTION = Limit("direction_deg", 0.0, 360.0, "°", "a direction",
                  text="a direction in degrees true, 0-360")
WAVE_HEIGHT_M = Limit("wave_height_m", 0.0, 30.0, "m", "a wave height",
                      note="about the highest individual waves measured")
WAVE_PERIOD_S = Limit("wave_period_s", 0.5, 30.0, "s", "a wave period",
                      note="no sea has waves shorter than 0.5 s; 30 s is beyond the longest swell")
WAVE_CURRENT_KN = Limit("wave_current_kn", 0.0, 20.0, "kn", "a wave current",
                        note="the fastest tidal races run at about 20 kn")
CURRENT_DRIFT_KN = Limit("current_drift_kn", 0.0, 20.0, "kn", "a drift",
                         note="the fastest tidal races run at about 20 kn")
#: the limits a forecast's values are held to where they are used: (field, words, unit, limit),
#: those of a typed value (a wind above 50 m/s is outside the method, from whatever source,
#: docs/method.md §7d), except that the period of a calm sea (no wave height) is not looked at
FORECAST_LIMITS = (("wind_speed_ms", "wind speed", "m/s", WIND_SPEED_MS),
                   ("wave_height_m", "wave height", "m", WAVE_HEIGHT_M),
                   ("wave_period_s", "wave period", "s", WAVE_PERIOD_S),
                   ("current_drift_kn", "current", "kn", CURRENT_DRIFT_KN))
SHIP_SPEED_KN = Limit("speed_kn", 0.1, 100.0, "kn", "a speed",
                      note="below 0.1 kn a passage takes years; above 100 kn is no ship")
DRAUGHT_M = Limit("draught_m", 0.0, 100.0, "m", "a draught", text="a draught in metres, 0-100")
DEPTH_M = Limit("depth_m", 0.0, 11000.0, "m", "a depth", note="the deepest ocean trench")
DEFLECTION_DEG = Limit("deflection_deg", 0.0, 180.0, "°", "a deflection",
                       text="a deflection angle in degrees, 0-180")
DISTANCE_NM = Limit("distance_nm", 0.0, 1e6, "nm", "a distance", lo_open=True,
                    text="a distance > 0 nm")
SEGMENT_NM = Limit("max_leg_nm", 0.01, 20000.0, "nm", "a segment length",
                   note="0.01 nm is 18 m; no leg on Earth is longer than 20 000 nm")

LEEWAY_COEFFICIENT = Limit("leeway_coefficient", 0.0, 10.0, "°", "a leeway coefficient",
                          text="a leeway coefficient K from 0 to 10 (degrees at W/V = 1)",
                          note="handbooks give K of about 0.5-1.5 for merchant ships; 10 would "
                               "give 10 degrees of leeway in a beam wind at the ship's own speed")

WIND_ERROR = Limit("wind_error", 0.0, 0.9, "", "a relative wind error",
                  text="a relative wind error from 0 to 0.9 (0.15: 15 %)")

MAX_DEPARTURES = 10_000
"""Most departures a departure window may give (a window of 10 days every minute is 14 400):
the sweep's tables grow with them."""

#: Condition columns of a route CSV (per waypoint, for the leg that starts there) and of a
#: schedule (per row): column -> limit.
CONDITION_LIMITS = {
    "wind_speed_ms": WIND_SPEED_MS,
    "wind_speed_kn": WIND_SPEED_KN,
    "wind_from_deg": DIRECTION,
    "wave_height_m": WAVE_HEIGHT_M,
    "wave_period_s": WAVE_PERIOD_S,
    "wave_current_kn": WAVE_CURRENT_KN,
    "current_set_deg": DIRECTION,
    "current_drift_kn": CURRENT_DRIFT_KN,
}

MAX_WAVE_STEEPNESS = 1.0 / 7.0
"""Largest H / lambda accepted [-]: a deep-water wave breaks at about 1/7 (Michell 1893), and
eq. 15, a small-amplitude result, does not hold near it."""


def steepness(height_m, period_s):
    """H / lambda of a deep-water wave, lambda = g T^2 / (2 pi) [-]; floats or numpy arrays."""
    return height_m / (G * period_s**2 / (2.0 * math.pi))


# --- sizes: how much work one input may ask for ----------------------------------------------

MAX_SEGMENTS = 10_000_000
"""Most segments one route is split into (legs / the segment length). 10^7 segments take about
3 GB while computed (some 30 float columns); a route of 10^6 legs at the default 60 nm is still
far below, and nothing a navigator plans needs 0.01 nm segments on an ocean passage of more than
100 000 nm."""

MAX_COLUMNS = 10_000
"""Most columns in the header of a route or schedule CSV (a route has a few dozen at most);
a wider header is refused before any per-column work."""

MAX_NAME_CHARS = 256
"""Longest waypoint or route name accepted [characters]: OpenCPN and ECDIS names are a few
dozen; output rows repeat names, so a longer one would make every row that long."""

PASSAGE_H = Limit("time_h", 0.0, 1e6, "h", "a passage time",
                  text="a passage of at most 1,000,000 h (114 years)",
                  note="10^6 h is 114 years: no passage lasts that long, and every time and ETA "
                       "within it can be printed (ETAs stay within the years a datetime holds)")
