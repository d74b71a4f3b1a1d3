"""Reading forecast fields: GRIB 1 and 2 through eccodes, NetCDF through netCDF4.

:func:`read_forecast` turns files into a :class:`windcur.forecast.Forecast`;
:func:`describe_forecast` says what windcur finds in them, for a navigator to check before a
run. The format is told by the file's first bytes, not by its name. eccodes and netCDF4 are the
optional extra ``windcur[forecast]``; they are imported only when a file needs them.

GRIB parameters are matched by discipline/category/number (GRIB 2) or by eccodes' ``paramId``
(GRIB 1), never by ``shortName`` alone: producers name the same field differently (ECMWF
``10u`` at 10 m above ground, WAVEWATCH III ``u`` at the surface, NCEP UGRD). NCEP packs U and V
in one multi-field message, so eccodes' multi-field support is turned on. Only regular
latitude/longitude grids are read (rows north→south or south→north, longitudes 0-360 or
-180-180); other grids are refused with one line naming the grid type.

Memory and time: only the messages of parameters used are decoded, and only those whose valid
time is inside ``times`` (with the step before and the step after as margin); each decoded
field is cropped to ``bbox`` plus one cell and kept as float32. A field in simple packing is
unpacked by windcur for the rows of the box alone (:mod:`windcur.io.simple_packing`); eccodes
decodes every other packing whole.

References
----------
.. [1] WMO Manual on Codes (WMO-No. 306), Volume I.2: FM 92 GRIB edition 2, code tables 4.2
   and 4.5; FM 92 GRIB edition 1, code table 2.
.. [2] ECMWF ecCodes parameter database, https://codes.ecmwf.int/grib/param-db/.
"""

from __future__ import annotations

import calendar
import contextlib
import datetime
import os
import sys
import tempfile
from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from windcur.errors import InputError, MissingDependencyError, show
from windcur.forecast import (
    CF_VARIABLES,
    GROUPS,
    MEAN_PERIOD,
    PEAK_PERIOD,
    TOTAL_SEA,
    WIND_SEA,
    Forecast,
    Piece,
    assemble,
    dataset_grid_problem,
    dataset_plans,
    duplicate_warning,
    grid_from_axes,
    read_plan,
    time_text,
    to_seconds,
    value_problem,
)
from windcur.forecast import DatasetView as _DatasetView
from windcur.io import simple_packing

EXTRA = "windcur[forecast]"
_MISSING = 1.0e35  #: missingValue set before decoding: masked points come back as this

_TS, _TP, _WS = TOTAL_SEA, PEAK_PERIOD, WIND_SEA
#: GRIB 2 (discipline, category, number) -> (group, slot, rank, name, provenance, level rule)
_GRIB2 = {
    (0, 2, 2): ("wind", 0, 0, "wind_u_ms", {}, "wind"),
    (0, 2, 3): ("wind", 1, 0, "wind_v_ms", {}, "wind"),
    (0, 2, 1): ("wind", 0, 2, "wind_speed_ms", {}, "wind"),
    (0, 2, 0): ("wind", 1, 2, "wind_from_deg", {}, "wind"),
    (10, 0, 5): ("wave_height", 0, 0, "wave_height_m", {"sea": _WS}, "sea"),
    (10, 0, 3): ("wave_height", 0, 1, "wave_height_m", {"sea": _TS}, "sea"),
    (10, 0, 6): ("wave_period", 0, 0, "wave_period_s", {"sea": _WS, "period": MEAN_PERIOD}, "sea"),
    (10, 0, 15): ("wave_period", 0, 1, "wave_period_s", {"sea": _TS, "period": MEAN_PERIOD}, "sea"),
    (10, 0, 25): ("wave_period", 0, 2, "wave_period_s", {"sea": _TS, "period": MEAN_PERIOD}, "sea"),
    (10, 0, 11): ("wave_period", 0, 3, "wave_period_s", {"sea": _TS, "period": _TP}, "sea"),
    (10, 0, 34): ("wave_period", 0, 4, "wave_period_s", {"sea": _TS, "period": _TP}, "sea"),
    (10, 0, 4): ("wave_direction", 0, 0, "wave_from_deg", {"sea": _WS}, "sea"),
    (10, 0, 75): ("wave_direction", 0, 1, "wave_from_deg", {"sea": _WS}, "sea"),
    (10, 0, 14): ("wave_direction", 0, 2, "wave_from_deg", {"sea": _TS}, "sea"),
    (10, 0, 10): ("wave_direction", 0, 3, "wave_from_deg", {"sea": _TS, "direction": "peak"},
                  "sea"),
    (10, 1, 2): ("current", 0, 0, "current_u_ms", {}, "ocean"),
    (10, 1, 3): ("current", 1, 0, "current_v_ms", {}, "ocean"),
}
_W = _GRIB2
#: GRIB 1 (table, indicatorOfParameter) -> the same; "wmo" is WMO code table 2 (table versions
#: below 128, as NCEP's), 128/140/151 are ECMWF's local tables
_GRIB1 = {
    ("wmo", 33): ("wind", 0, 0, "wind_u_ms", {}, "wind"),  # UGRD
    ("wmo", 34): ("wind", 1, 0, "wind_v_ms", {}, "wind"),  # VGRD
    ("wmo", 32): ("wind", 0, 2, "wind_speed_ms", {}, "wind"),  # WIND
    ("wmo", 31): ("wind", 1, 2, "wind_from_deg", {}, "wind"),  # WDIR
    ("wmo", 49): _W[(10, 1, 2)], ("wmo", 50): _W[(10, 1, 3)],  # UOGRD, VOGRD
    ("wmo", 100): _W[(10, 0, 3)], ("wmo", 102): _W[(10, 0, 5)],  # HTSGW, WVHGT
    ("wmo", 103): _W[(10, 0, 6)], ("wmo", 108): _W[(10, 0, 11)],  # WVPER, PERPW
    ("wmo", 101): _W[(10, 0, 4)], ("wmo", 107): _W[(10, 0, 10)],  # WVDIR, DIRPW
    (128, 165): ("wind", 0, 0, "wind_u_ms", {}, "any"),  # 10u
    (128, 166): ("wind", 1, 0, "wind_v_ms", {}, "any"),  # 10v
    (128, 131): ("wind", 0, 0, "wind_u_ms", {}, "wind"),  # u
    (128, 132): ("wind", 1, 0, "wind_v_ms", {}, "wind"),  # v
    (140, 234): _W[(10, 0, 5)], (140, 229): _W[(10, 0, 3)],  # shww, swh
    (140, 236): _W[(10, 0, 6)], (140, 232): _W[(10, 0, 15)],  # mpww, mwp
    (140, 220): _W[(10, 0, 25)], (140, 231): _W[(10, 0, 34)],  # mp1, pp1d
    (140, 235): _W[(10, 0, 75)], (140, 230): _W[(10, 0, 14)],  # mdww, mwd
    (151, 131): _W[(10, 1, 2)], (151, 132): _W[(10, 1, 3)],  # ocu, ocv
}
#: the usual short names of the parameters above (for messages of read_forecast, which does not
#: ask eccodes: its name lookups cost about 0.5 s the first time; describe_forecast gives the
#: file's own names)
_SHORT2 = {(0, 2, 2): "u", (0, 2, 3): "v", (0, 2, 1): "ws", (0, 2, 0): "wdir",
           (10, 0, 5): "shww", (10, 0, 3): "swh", (10, 0, 6): "mpww", (10, 0, 15): "mwp",
           (10, 0, 25): "mp1", (10, 0, 11): "perpw", (10, 0, 34): "pp1d", (10, 0, 4): "wvdir",
           (10, 0, 75): "mdww", (10, 0, 14): "mwd", (10, 0, 10): "dirpw", (10, 1, 2): "ucurr",
           (10, 1, 3): "vcurr"}
_SHORT1 = {("wmo", 33): "u", ("wmo", 34): "v", ("wmo", 32): "ws", ("wmo", 31): "wdir",
           ("wmo", 49): "ucurr", ("wmo", 50): "vcurr", ("wmo", 100): "swh", ("wmo", 102): "shww",
           ("wmo", 103): "mpww", ("wmo", 108): "perpw", ("wmo", 101): "wvdir",
           ("wmo", 107): "dirpw", (128, 165): "10u", (128, 166): "10v", (128, 131): "u",
           (128, 132): "v", (140, 234): "shww", (140, 229): "swh", (140, 236): "mpww",
           (140, 232): "mwp", (140, 220): "mp1", (140, 231): "pp1d", (140, 235): "mdww",
           (140, 230): "mwd", (151, 131): "ocu", (151, 132): "ocv"}

#: level type codes (GRIB 2 code table 4.5, GRIB 1 code table 3) -> eccodes' typeOfLevel
_LEVELS2 = {1: "surface", 101: "meanSea", 102: "heightAboveSea", 103: "heightAboveGround",
            160: "depthBelowSea"}
_LEVELS1 = {1: "surface", 102: "meanSea", 103: "heightAboveSea", 105: "heightAboveGround",
            160: "depthBelowSea"}
#: time unit codes (GRIB code table 4.4 / GRIB 1 table 4) -> seconds
_TIME_UNITS = {0: 60, 1: 3600, 2: 86400, 10: 3 * 3600, 11: 6 * 3600, 12: 12 * 3600, 13: 1}

_GRID_NAMES = {
    "rotated_ll": "rotated latitude/longitude", "polar_stereographic": "polar stereographic",
    "mercator": "Mercator", "lambert": "Lambert conformal",
    "lambert_azimuthal_equal_area": "Lambert azimuthal equal-area",
    "reduced_gg": "reduced Gaussian", "regular_gg": "regular Gaussian",
    "reduced_ll": "reduced latitude/longitude", "rotated_gg": "rotated Gaussian",
    "sh": "spherical harmonics", "space_view": "space view", "unstructured_grid": "unstructured",
    "healpix": "HEALPix", "lambert_lam": "Lambert (limited area)", "mercator_lam": "Mercator",
}
_GROUP_WORDS = {"wind": "the wind", "wave_height": "the wave height",
                "wave_period": "the wave period", "wave_direction": "the wave direction",
                "current": "the current"}


def _eccodes():
    try:
        import eccodes
    except (ImportError, RuntimeError, OSError):
        raise MissingDependencyError(f"reading GRIB files needs eccodes: install {EXTRA}") from None
    return eccodes


def _netcdf4():
    try:
        import netCDF4
    except (ImportError, RuntimeError, OSError):
        raise MissingDependencyError(f"reading NetCDF files needs netCDF4: install {EXTRA}") \
            from None
    return netCDF4


def _paths(paths):
    if isinstance(paths, (str, os.PathLike)):
        return [os.fspath(paths)]
    out = [os.fspath(p) for p in paths]
    if not out:
        raise ValueError("no forecast files given")
    return out


def _window(times):
    if times is None:
        return None
    first, last = times
    return (None if first is None else float(to_seconds(first)),
            None if last is None else float(to_seconds(last)))


def sniff(path) -> str:
    """``'grib'`` or ``'netcdf'``, from the file's first bytes; an :class:`InputError` for
    anything else (or a file that cannot be read)."""
    try:
        # a pipe or FIFO could be read once only (windcur reads a forecast more than once), and
        # opening a FIFO waits for a writer: told before anything is opened
        if os.path.exists(path) and not os.path.isdir(path) and not os.path.isfile(path):
            raise InputError(path, message=(
                "is not a regular file (a pipe, FIFO or device): expected a GRIB or NetCDF file "
                "on disk (save a download or a pipe's output to a file first)"))
        with open(path, "rb") as f:
            head = f.read(65536)
    except FileNotFoundError:
        raise InputError(path, message="cannot be read: no such file") from None
    except IsADirectoryError:
        raise InputError(path, message="is a directory: expected a GRIB or NetCDF file") from None
    except PermissionError:
        raise InputError(path, message="cannot be read: permission denied") from None
    except OSError as e:
        raise InputError(path, message=f"cannot be read: {e.strerror or e}") from None
    if not head:
        raise InputError(path, message="is empty: expected a GRIB or NetCDF file")
    if head[:3] == b"CDF" and head[3:4] in (b"\x01", b"\x02", b"\x05"):
        return "netcdf"
    if head[:8] == b"\x89HDF\r\n\x1a\n":
        return "netcdf"
    at = head.find(b"GRIB")
    while at >= 0:
        if head[at + 7:at + 8] in (b"\x01", b"\x02"):
            return "grib"
        at = head.find(b"GRIB", at + 1)
    start = show(head[:8].decode("latin-1"))
    raise InputError(path, message=f"is not a GRIB or NetCDF file (it starts with {start}): "
                                   "expected GRIB 1, GRIB 2 or NetCDF")


# --------------------------------------------------------------------------------------------
# GRIB
# --------------------------------------------------------------------------------------------

@dataclass(eq=False)
class _RoleData:
    """One parameter (role) of one GRIB file: its grid, the fields decoded, what was seen."""

    role: tuple
    name: str
    file: str
    order: int  #: file position in the list given
    label: str
    provenance: dict
    geometry: tuple
    grid: object
    full_grid: object
    rows: np.ndarray
    cols: np.ndarray
    shape: tuple  #: (nj, ni, j consecutive)
    data: dict = field(default_factory=dict)  #: (member, time [s]) -> float32 (nlat, nlon)
    times: set = field(default_factory=set)  #: every valid time seen [s]
    refs: set = field(default_factory=set)  #: reference times [s]
    members: set = field(default_factory=set)
    missing: int = 0
    points: int = 0
    messages: int = 0
    dropped: bool = False
    edition: int = 2


class _Grib:
    """A scan of GRIB files, decoding (or, to describe, only listing) what windcur uses."""

    def __init__(self, bbox=None, window=None, describe=False):
        self.ec = _eccodes()
        self.ec.codes_grib_multi_support_off()  # a global setting of eccodes: start known
        self.multi = False  #: eccodes' multi-field support, on for files that need it
        self.bbox, self.window, self.describe = bbox, window, describe
        self.best = {}  #: (group, slot) -> best rank seen
        self.roles = {}  #: (file, role) -> _RoleData
        self.taken = {}  #: (role, member, time) -> file that gave it
        self.pending = {}  #: (role, member, 'before'|'after') -> (time, handle, _RoleData)
        self.dups = {}  #: (later file, earlier file) -> [labels, count]
        self.warnings = []
        self.files = []
        self._grids = {}
        self._grid_types = {}
        self._secs = {}  #: (date, time) -> POSIX seconds
        self._fd = None  #: the file being read (for :meth:`_simple_rows`)

    # ------------------------------------------------------------ scanning

    def read(self, path, order):
        """Scan one file. Multi-field support (NCEP packs U and V in one message) costs eccodes
        about 0.7 ms a message: the file is read without it and, at the first message with
        several fields, read again with it."""
        snapshot = (dict(self.best), set(self.taken), dict(self.dups), len(self.files),
                    len(self.warnings))
        try:
            self._read(path, order, multi=False)
        except _NeedMulti:
            self._roll_back(path, snapshot)
            self._read(path, order, multi=True)

    def _roll_back(self, path, snapshot):
        """Forget what a partial read of ``path`` added."""
        best, taken, dups, n_files, n_warnings = snapshot
        self.best = best
        self.taken = {k: v for k, v in self.taken.items() if k in taken}
        self.dups = dups
        del self.files[n_files:], self.warnings[n_warnings:]
        for key in [k for k in self.roles if k[0] == path]:
            del self.roles[key]
        for key in [k for k, v in self.pending.items() if v[2].file == path]:
            self.ec.codes_release(self.pending.pop(key)[1])

    def _read(self, path, order, multi):
        ec = self.ec
        if multi != self.multi:
            (ec.codes_grib_multi_support_on if multi else ec.codes_grib_multi_support_off)()
            self.multi = multi
        info = {"file": path, "format": set(), "messages": 0, "matched": 0, "regular": 0,
                "other_keys": {}, "other_names": {}, "refused": Counter(), "refused_params": []}
        self.files.append(info)
        try:
            with _quiet(ec), open(path, "rb") as f:
                number = 1
                # the file read from again, for the rows a field needs (not with multi-field
                # support: eccodes then gives each field its own message)
                self._fd = None if multi else f.fileno()
                try:
                    while True:
                        number = info["messages"] + 1
                        h = ec.codes_grib_new_from_file(f)
                        if h is None:
                            break
                        info["messages"] += 1
                        kept = False
                        try:
                            kept = self._message(h, path, order, info)
                        finally:
                            if not kept:
                                ec.codes_release(h)
                except ec.PrematureEndOfFileError:
                    raise InputError(path, message=(
                        f"is truncated: GRIB message {number} ends before its "
                        "declared length: expected complete GRIB messages")) from None
                except ec.GribInternalError as e:
                    raise InputError(path, message=(
                        f"cannot be decoded: GRIB message {number}: {e}")) from None
                except _BadTime as e:
                    raise InputError(path, message=f"GRIB message {number}: {e}") from None
                finally:
                    self._fd = None
                    ec.codes_grib_multi_support_reset_file(f)
        except OSError as e:
            raise InputError(path, message=f"cannot be read: {e.strerror or e}") from None
        if info["messages"] == 0:
            raise InputError(path, message="has no GRIB messages: expected GRIB 1 or GRIB 2")
        if info["matched"] == 0:
            self._nothing_usable(path, info)
        if info["refused_params"]:
            grids = ", ".join(sorted(info["refused"]))
            self.warnings.append(f"{path}: {', '.join(sorted(set(info['refused_params'])))} on "
                                 f"{grids} grids not used: windcur reads regular "
                                 "latitude/longitude grids only")

    def _nothing_usable(self, path, info):
        if info["refused_params"]:
            label = info["refused_params"][0]
            gt = info["refused_params_grid"]
            raise InputError(path, message=(
                f"{label} is on a {gt} grid ({_GRID_NAMES.get(gt, gt)}): windcur reads regular "
                "latitude/longitude grids only"))
        if info["refused"] and not info["regular"]:
            gt = info["refused"].most_common(1)[0][0]
            raise InputError(path, message=(
                f"{gt} grid ({_GRID_NAMES.get(gt, gt)}): windcur reads regular "
                "latitude/longitude grids only"))
        if self.describe:
            return
        keys = sorted(info["other_keys"], key=lambda k: -info["other_keys"][k])
        names = self._names_of(path, keys[:6])
        found = [f"{names[k][0]} at {names[k][2]}" for k in keys[:6]]
        more = len(keys) - len(found)
        also = f" and {more} more" if more > 0 else ""
        why = ""
        known = [k for k in keys if (_GRIB2 if k[0] == 2 else _GRIB1).get(k[1])]
        if known:  # a parameter windcur reads, but not as it is here
            k = known[0]
            name, _pid, level = names.get(k) or self._names_of(path, [k])[k]
            if k[4] not in ((0, 1) if k[0] == 2 else (0, 1, 10)):
                code = "product template" if k[0] == 2 else "time range indicator"
                why = (f" ({name} is not a field at a point in time: {code} {k[4]}, a "
                       "statistic, a partition or a probability)")
            else:
                why = (f" ({name} at {level} is not at a level windcur uses: the wind at 10 m "
                       "or the surface, waves and currents at the surface)")
        raise InputError(path, message=(
            f"has no parameter windcur uses (10 m wind, waves, surface current){why}: found "
            f"{', '.join(found)}{also}"))

    def _names_of(self, path, keys):
        """(shortName, paramId, level text) of messages with these cheap keys (a second pass
        over the file, for an error message only)."""
        ec = self.ec
        out = {}
        with _quiet(ec), open(path, "rb") as f:
            try:
                while len(out) < len(keys):
                    h = ec.codes_grib_new_from_file(f)
                    if h is None:
                        break
                    try:
                        key = _cheap_key(ec, h)
                        if key in keys and key not in out:
                            out[key] = self._names(h, key[0])
                    finally:
                        ec.codes_release(h)
            finally:
                ec.codes_grib_multi_support_reset_file(f)
        return out

    def _message(self, h, path, order, info):
        """Look at one message; decode it when needed. True when the handle is kept.

        Only plain coded keys are read for every message (eccodes' concept keys such as
        shortName, paramId or typeOfLevel cost milliseconds each); names are looked up once
        per parameter."""
        ec = self.ec
        gl = ec.codes_get_long
        ed = gl(h, "edition")
        info["format"].add(f"GRIB{ed}")
        if ed == 2:
            code = (gl(h, "discipline"), gl(h, "parameterCategory"),
                    gl(h, "parameterNumber"))
            # templates 0 and 1: a field at a point in time (1: an ensemble member); others are
            # statistics, partitions by period band (103), probabilities...
            template = gl(h, "productDefinitionTemplateNumber")
            spec = _GRIB2.get(code) if template in (0, 1) else None
            level_type = _LEVELS2.get(gl(h, "typeOfFirstFixedSurface"))
            grid_code = gl(h, "gridDefinitionTemplateNumber")
        else:
            table, number = gl(h, "table2Version"), gl(h, "indicatorOfParameter")
            code = ("wmo" if table < 128 else table, number)
            template = gl(h, "timeRangeIndicator")
            spec = _GRIB1.get(code) if template in (0, 1, 10) else None
            level_type = _LEVELS1.get(gl(h, "indicatorOfTypeOfLevel"))
            grid_code = gl(h, "dataRepresentationType")
        level = _level_value(ec, h, ed, level_type)
        rank = None if spec is None else _level_rank(spec, level_type, level)
        cheap = (ed, code, level_type, level, template)
        # template 0 with Ni missing is a reduced lat/lon grid: looked at for the parameters used
        regular = grid_code == 0 and (rank is None or not ec.codes_is_missing(h, "Ni"))
        if not regular:
            grid_type = self._grid_type(h, ed, grid_code)
            if grid_type == "regular_ll":  # template 0 with Ni missing: rows of other lengths
                grid_type = "reduced_ll"
            info["refused"][grid_type] += 1
            if rank is not None:
                info["refused_params"].append(self._label(h, ed))
                info.setdefault("refused_params_grid", grid_type)
            return False
        info["regular"] += 1
        if ed == 2 and not self.multi and _several_fields(ec, h):  # every message: a file
            raise _NeedMulti()  # may pack some steps of a parameter, and not others
        if rank is None:
            if cheap not in info["other_keys"]:
                info["other_keys"][cheap] = 0
                if self.describe:
                    info["other_names"][cheap] = self._names(h, ed)
            info["other_keys"][cheap] += 1
            return False
        info["matched"] += 1
        group, slot, _base, name, extra, _rule = spec
        role = (group, slot, rank)
        slot_key = (group, slot)
        if not self.describe:
            best = self.best.get(slot_key)
            if best is not None and best < rank:
                return False  # a better parameter for this slot is already in use
            if best is None or rank < best:
                self.best[slot_key] = rank
                self._drop_worse(slot_key, rank)
        rd = self.roles.get((path, role))
        if rd is None:
            geometry = _geometry(ec, h)
            rd = self._new_role(h, path, order, role, name, extra, ed, code, geometry)
            self.roles[(path, role)] = rd
        elif _geometry(ec, h) != rd.geometry:  # corners, size and scanning
            self.warnings.append(f"{path}: {rd.label} on a second grid not used (the first grid "
                                 f"{rd.full_grid.area_text()} is)")
            return False
        t, ref = _valid_time(ec, h, ed, self._secs)
        rd.times.add(t)
        rd.refs.add(ref)
        rd.messages += 1
        member = _member(ec, h, ed, template)
        if member is not None:
            rd.members.add(member)
        if self.describe:
            rd.points += gl(h, "numberOfDataPoints")
            if gl(h, "bitmapPresent"):
                rd.missing += gl(h, "numberOfMissing")
            return False
        key = (role, member, t)
        if key in self.taken:
            d = self.dups.setdefault((path, self.taken[key]), [set(), 0])
            d[0].add(rd.provenance["shortName"])
            d[1] += 1
            return False
        start, end = self.window if self.window is not None else (None, None)
        side = "before" if start is not None and t < start else \
            "after" if end is not None and t > end else None
        if side is None:
            rd.data[(member, t)] = self._decode(h, rd, t, self._fd)
            self.taken[key] = path
            return False
        slot = (role, member, side)
        old = self.pending.get(slot)
        if old is None or (t > old[0] if side == "before" else t < old[0]):
            if old is not None:
                ec.codes_release(old[1])
            self.pending[slot] = (t, h, rd)
            return True
        return False

    def _names(self, h, edition):
        """(shortName, paramId, ``typeOfLevel level``) of a message."""
        g = self.ec.codes_get
        short = g(h, "shortName")
        if short == "unknown" and edition == 2:
            short = (f"{g(h, 'discipline')}/{g(h, 'parameterCategory')}/"
                     f"{g(h, 'parameterNumber')}")
        return short, g(h, "paramId"), f"{g(h, 'typeOfLevel')} {g(h, 'level')}"

    def _label(self, h, edition):
        """``shortName (paramId N, typeOfLevel level)`` of a message, for messages."""
        short, pid, level = self._names(h, edition)
        return f"{short} (paramId {pid}, {level})"

    def _grid_type(self, h, edition, grid_code):
        key = (edition, grid_code)
        if key not in self._grid_types:
            self._grid_types[key] = self.ec.codes_get(h, "gridType")
        return self._grid_types[key]

    def _new_role(self, h, path, order, role, name, extra, edition, code, geometry):
        gl = self.ec.codes_get_long
        if edition == 2:
            code_text = f"discipline {code[0]}, category {code[1]}, number {code[2]}"
        else:
            code_text = f"table {gl(h, 'table2Version')}, parameter {code[1]}"
        if self.describe:  # the file's own names, from eccodes
            short, pid, level_text = self._names(h, edition)
            units = self.ec.codes_get(h, "units")
        else:
            short = (_SHORT2 if edition == 2 else _SHORT1)[code]
            if role[0] == "wind" and role[2][0] in (0, 2) and short in ("u", "v"):
                short = "10" + short
            level_type = (_LEVELS2 if edition == 2 else _LEVELS1).get(
                gl(h, "typeOfFirstFixedSurface" if edition == 2 else "indicatorOfTypeOfLevel"))
            level_text = f"{level_type} {_level_value(self.ec, h, edition, level_type):g}"
            pid, units = None, None
        label = f"{short} (paramId {pid}, {level_text})" if pid is not None else \
            f"{short} ({level_text})"
        ni, nj = geometry[0], geometry[1]
        count, what = gl(h, "numberOfDataPoints"), "data points"
        if ni * nj == count and not gl(h, "bitmapPresent"):  # then one packed value a point
            count, what = gl(h, "numberOfCodedValues"), "values"
        if ni * nj != count:  # before the grid's axes are made from Ni and Nj
            raise InputError(path, field=short, message=(
                f"{label}: a grid of Ni x Nj = {ni} x {nj} = {ni * nj} points, but the message "
                f"has {count} {what}: expected one per grid point"))
        grid_info = self._grids.get(geometry)
        if grid_info is None:
            try:
                grid_info = _grid(geometry)
            except ValueError as e:
                raise InputError(path, field=short, message=f"{label}: {e}") from None
            self._grids[geometry] = grid_info
        full, rows, cols = grid_info
        grid = full
        if self.bbox is not None:
            r, c, grid = full.crop(self.bbox)
            rows, cols = rows[r], cols[c]
        prov = {"label": short, "source": path, "shortName": short, "paramId": pid,
                "code": code_text, "level": level_text, "units": units, **extra}
        if name in ("wind_speed_ms", "wind_from_deg"):
            prov["given_as"] = "speed and direction"
        nj, ni, jcons = geometry[1], geometry[0], geometry[8]
        return _RoleData(role, name, path, order, label, prov, geometry, grid, full,
                         np.asarray(rows), np.asarray(cols), (nj, ni, jcons), edition=edition)

    def _decode(self, h, rd, t, fd=None):
        """The field of one message (valid at ``t``), cropped to ``rd``'s rows and columns
        [float32, NaN where masked]. A simple-packed field is unpacked here for the rows needed
        (:mod:`windcur.io.simple_packing`); any other is decoded whole by eccodes. ``fd``: the
        open file of the message (read without multi-field support), else its bytes are asked
        of eccodes. Its counts of points and values are checked first, every message: eccodes
        would allocate what a header claims."""
        ec = self.ec
        gl = ec.codes_get_long
        nj, ni, jcons = rd.shape
        masked = gl(h, "bitmapPresent")
        points, coded = gl(h, "numberOfDataPoints"), gl(h, "numberOfCodedValues")
        if points != nj * ni or (coded != points if not masked else coded > points):
            raise InputError(rd.file, field=rd.provenance["shortName"], message=(
                f"{rd.label} valid {time_text(t)} has {points} points and {coded} values for "
                f"a {ni} x {nj} grid: expected one value per grid point"))
        rows = _as_slice(rd.rows)
        band = self._simple_rows(h, rd, fd, masked)
        if band is not None:
            r0, block = band
            if isinstance(rows, slice):
                part = block[rows.start - r0:rows.stop - r0]
            else:
                part = block[rd.rows - r0]
            return part[:, rd.cols].astype(np.float32)
        if masked:  # (setting it costs eccodes a millisecond or more a field)
            ec.codes_set(h, "missingValue", _MISSING)
        try:
            values = ec.codes_get_values(h)  # float64: eccodes' float32 decoding is no faster
        except ec.GribInternalError as e:
            raise InputError(rd.file, field=rd.provenance["shortName"], message=(
                f"{rd.label} valid {time_text(t)} cannot be decoded ({e}): {coded} values of "
                f"{gl(h, 'bitsPerValue')} bits in {ec.codes_get(h, 'packingType')} packing do "
                "not fit its data section")) from None
        if values.size != nj * ni:
            raise InputError(rd.file, field=rd.provenance["shortName"], message=(
                f"{rd.label} has {values.size} values for a {ni} x {nj} grid: expected one per "
                "grid point"))
        grid2d = values.reshape(ni, nj).T if jcons else values.reshape(nj, ni)
        part = grid2d[rows][:, rd.cols]
        out = part.astype(np.float32)
        if masked:
            out[part == _MISSING] = np.nan
        return out

    def _simple_rows(self, h, rd, fd, masked):
        """(first file row, the file rows ``rd`` needs [float64, nrows x Ni]) of a message in
        simple packing with no bitmap and rows stored one after another, when they are at most
        a quarter of the field's; None for any other (left to eccodes)."""
        ec = self.ec
        gl = ec.codes_get_long
        nj, ni, jcons = rd.shape
        if jcons or not len(rd.rows) or not len(rd.cols):
            return None
        if rd.edition == 2:
            if gl(h, "dataRepresentationTemplateNumber") != 0:
                return None
        elif gl(h, "dataFlag") >> 4 != 0:  # spherical, complex, integer or extended packing
            return None
        bits = gl(h, "bitsPerValue")
        if masked or bits > simple_packing.MAX_BITS:  # (the counts are checked by _decode)
            return None
        data_at = gl(h, "offsetBeforeData")
        section = "7" if rd.edition == 2 else "4"  # the data section
        end = gl(h, f"offsetSection{section}") + gl(h, f"section{section}Length")
        if data_at + simple_packing.byte_span(0, nj * ni, bits)[1] > end:
            return None  # the data section is shorter than the grid: eccodes says why
        r0, r1 = int(rd.rows.min()), int(rd.rows.max())
        if (r1 - r0 + 1) * 4 > nj:  # eccodes decodes a whole field 1.5-4x faster than numpy
            return None
        first, count = r0 * ni, (r1 - r0 + 1) * ni
        start, size = simple_packing.byte_span(first, count, bits)
        if fd is not None:
            at = int(ec.codes_get_double(h, "offset"))
            try:
                if os.pread(fd, 4, at) != b"GRIB":
                    return None
                buf = os.pread(fd, size, at + data_at + start)
            except OSError:  # not a file that can be read at an offset: eccodes decodes it
                return None
        else:
            buf = ec.codes_get_message(h)[data_at + start:data_at + start + size]
        if len(buf) != size:
            return None
        values = simple_packing.unpack(buf, first, count, bits, ec.codes_get_double(
            h, "referenceValue"), gl(h, "binaryScaleFactor"), gl(h, "decimalScaleFactor"))
        return r0, values.reshape(r1 - r0 + 1, ni)

    def _drop_worse(self, slot_key, rank):
        """A better parameter for a slot was found: forget what worse ones gave."""
        for (_path, role), rd in self.roles.items():
            if role[:2] == slot_key and role[2] > rank and not rd.dropped:
                rd.dropped = True
                rd.data.clear()
        for key in [k for k in self.taken if k[0][:2] == slot_key and k[0][2] > rank]:
            del self.taken[key]
        for key in [k for k in self.pending if k[0][:2] == slot_key and k[0][2] > rank]:
            self.ec.codes_release(self.pending.pop(key)[1])

    # ------------------------------------------------------------ results

    def finish(self):
        """Decode the margin steps still wanted; the pieces (with their file order) and
        warnings."""
        start, end = self.window if self.window is not None else (None, None)
        pending, self.pending = self.pending, {}
        try:
            with _quiet(self.ec):
                for (role, member, side), (t, h, rd) in pending.items():
                    if rd.dropped:
                        continue
                    have = [k[2] for k in self.taken if k[0] == role and k[1] == member]
                    if side == "before" and any(x <= start for x in have):
                        continue
                    if side == "after" and any(x >= end for x in have):
                        continue
                    if (role, member, t) not in self.taken:
                        try:
                            rd.data[(member, t)] = self._decode(h, rd, t)
                        except self.ec.GribInternalError as e:
                            raise InputError(rd.file, message=(
                                f"cannot be decoded: {rd.label} valid {time_text(t)}: "
                                f"{e}")) from None
                        self.taken[(role, member, t)] = rd.file
        finally:
            for _t, h, _rd in pending.values():
                self.ec.codes_release(h)
        for (later, earlier), (labels, count) in self.dups.items():
            self.warnings.append(duplicate_warning(later, earlier, labels, count))
        available = {}
        for rd in self.roles.values():
            if rd.times:
                lo, hi = available.get(rd.role, (np.inf, -np.inf))
                available[rd.role] = (min(lo, min(rd.times)), max(hi, max(rd.times)))
        pieces = []
        for rd in self.roles.values():
            if rd.dropped or not rd.data:
                continue
            times = np.array(sorted({t for _m, t in rd.data}), dtype=np.float64)
            ms = sorted({m for m, _t in rd.data if m is not None})
            if ms and any(m is None for m, _t in rd.data):
                raise InputError(rd.file, field=rd.provenance["shortName"], message=(
                    f"{rd.label} has both ensemble members and a single forecast: expected one "
                    "kind"))
            members = np.array(ms, dtype=np.int64) if ms else None
            nm = len(ms) if ms else 1
            values = np.full((nm, len(times), rd.grid.nlat, rd.grid.nlon), np.nan,
                             dtype=np.float32)
            for (m, t), arr in rd.data.items():
                mi = 0 if members is None else int(np.searchsorted(members, m))
                values[mi, int(np.searchsorted(times, t))] = arr
            rd.data.clear()
            pieces.append((rd.order, Piece(rd.role, rd.name, rd.file, rd.grid, times, values,
                                           members, rd.provenance, rd.full_grid,
                                           available[rd.role])))
        return pieces, self.warnings


@contextlib.contextmanager
def _quiet(ec):
    """eccodes' own log lines (``ECCODES ERROR : ...``) go to a scratch file while windcur reads,
    so that bad input gives windcur's one-line message and nothing else."""
    with tempfile.TemporaryFile("w+") as log:
        ec.codes_context_set_logging(log)
        try:
            yield
        finally:
            if sys.__stderr__ is not None:
                ec.codes_context_set_logging(sys.__stderr__)


class _NeedMulti(Exception):
    """A message with several fields, read without eccodes' multi-field support."""


def _several_fields(ec, h):
    """Whether a GRIB 2 message holds more than one field (its section 7 is not the last)."""
    gl = ec.codes_get_long
    try:
        return gl(h, "offsetSection7") + gl(h, "section7Length") + 4 != gl(h, "totalLength")
    except ec.GribInternalError:
        return False


def _level_rank(spec, level_type, level):
    """The rank of a matched parameter at a level (lower is better), or None if the level is
    not one windcur uses (a wind aloft, a swell partition...)."""
    rule, base = spec[5], spec[2]
    if rule == "any":
        return (base, 0.0)
    if rule == "wind":
        if level_type in ("heightAboveGround", "heightAboveSea") and level == 10.0:
            return (base, 0.0)
        if level_type == "surface":
            return (base + 1, 0.0)
        return None
    if rule == "sea":
        return (base, 0.0) if level_type in ("surface", "meanSea") else None
    if rule == "ocean":
        if level_type in ("surface", "meanSea"):
            return (base, 0.0)
        if level_type == "depthBelowSea":
            return (base, float(level))
        return None
    return None


def _cheap_key(ec, h):
    """(edition, parameter code, level type, level, template) from plain keys, as
    :meth:`_Grib._message` files messages."""
    gl = ec.codes_get_long
    ed = gl(h, "edition")
    if ed == 2:
        code = (gl(h, "discipline"), gl(h, "parameterCategory"), gl(h, "parameterNumber"))
        template = gl(h, "productDefinitionTemplateNumber")
        level_type = _LEVELS2.get(gl(h, "typeOfFirstFixedSurface"))
    else:
        table, number = gl(h, "table2Version"), gl(h, "indicatorOfParameter")
        code = ("wmo" if table < 128 else table, number)
        template = gl(h, "timeRangeIndicator")
        level_type = _LEVELS1.get(gl(h, "indicatorOfTypeOfLevel"))
    return (ed, code, level_type, _level_value(ec, h, ed, level_type), template)


def _level_value(ec, h, edition, level_type):
    """The level [m] of a message (0 at the surface); depths keep their decimals."""
    gl = ec.codes_get_long
    if level_type in (None, "surface", "meanSea"):
        return 0.0
    if edition == 2:
        if ec.codes_is_missing(h, "scaledValueOfFirstFixedSurface"):
            return 0.0
        value = gl(h, "scaledValueOfFirstFixedSurface")
        factor = 0 if ec.codes_is_missing(h, "scaleFactorOfFirstFixedSurface") else \
            gl(h, "scaleFactorOfFirstFixedSurface")
        return value / 10.0 ** factor
    return float(ec.codes_get(h, "level"))


def _valid_time(ec, h, edition, cache):
    """(valid time, reference time) [POSIX s] of a message (``cache``: date, time -> s).

    The reference time is read from its octets (year, month, day, hour, minute): eccodes'
    ``dataDate`` and ``dataTime`` print a warning of their own on a date that does not exist,
    which windcur refuses in its own words."""
    gl = ec.codes_get_long
    if edition == 2:
        year = gl(h, "year")
    else:
        year = (gl(h, "centuryOfReferenceTimeOfData") - 1) * 100 + gl(h, "yearOfCentury")
    key = (year * 10000 + gl(h, "month") * 100 + gl(h, "day"),
           gl(h, "hour") * 100 + gl(h, "minute"))
    ref = cache.get(key)
    if ref is None:
        ref = cache[key] = _seconds(*key)
    if edition == 2:  # templates 0 and 1: forecastTime in indicatorOfUnitOfTimeRange
        code = gl(h, "indicatorOfUnitOfTimeRange")
        unit = _TIME_UNITS.get(code)
        if unit is None:  # (eccodes' validityDate never returns for some, 255 among them)
            raise _BadTime(f"unit of time range {code}: expected minutes, hours, days, 3, 6 or "
                           "12 hours, or seconds (GRIB 2 code table 4.4: 0, 1, 2, 10, 11, 12 "
                           "or 13)")
        step = gl(h, "forecastTime") * unit
        if abs(step) > _SPAN_S:
            raise _BadTime(f"forecast time {gl(h, 'forecastTime')} (unit {code}) is more than "
                           "10 000 years from the reference time: expected a forecast step")
        return ref + step, ref
    return _seconds(gl(h, "validityDate"), gl(h, "validityTime"), "validity"), ref


_SPAN_S = 10000 * 366 * 86400.0  #: 10 000 years [s], more than any forecast's span


def _geometry(ec, h):
    gl = ec.codes_get_long
    corners = ("latitudeOfFirstGridPointInDegrees", "longitudeOfFirstGridPointInDegrees",
               "latitudeOfLastGridPointInDegrees", "longitudeOfLastGridPointInDegrees")
    out = (gl(h, "Ni"), gl(h, "Nj"), *(ec.codes_get_double(h, k) for k in corners),
           gl(h, "iScansNegatively"), gl(h, "jScansPositively"), gl(h, "jPointsAreConsecutive"))
    if ec.codes_is_defined(h, "alternativeRowScanning") and gl(h, "alternativeRowScanning"):
        out += ("alternating",)
    return out


def _grid(geometry):
    """(Grid, rows, cols) of a regular_ll GRIB grid: file rows and columns in the order that
    puts them south→north and west→east."""
    ni, nj, lat1, lon1, lat2, lon2, ineg, jpos, _jcons = geometry[:9]
    if len(geometry) > 9:
        raise ValueError("rows scanned in alternating directions: not read")
    lat = np.linspace(lat1, lat2, nj) if nj > 1 else np.array([lat1], dtype=float)
    if ni > 1:
        span = (lon1 - lon2) if ineg else (lon2 - lon1)
        if span <= 0:
            span += 360.0
        step = span / (ni - 1)
        lon = lon1 + (-step if ineg else step) * np.arange(ni)
    else:
        lon = np.array([lon1], dtype=float)
    if (jpos and nj > 1 and lat2 < lat1) or (not jpos and nj > 1 and lat2 > lat1):
        pass  # the scan flag and the corner latitudes disagree: the corners are trusted
    return grid_from_axes(lat, lon, "the grid")


def _as_slice(idx):
    idx = np.asarray(idx)
    if len(idx) and np.all(np.diff(idx) == 1):
        return slice(int(idx[0]), int(idx[-1]) + 1)
    return idx


class _BadTime(ValueError):
    """A GRIB date or time that is no date or time (the message says which)."""


def _seconds(date, hhmm, what="reference"):
    """POSIX seconds of a GRIB date (YYYYMMDD) and time (HHMM); :class:`_BadTime` for a day,
    month, hour or minute that does not exist."""
    y, m, d = date // 10000, date // 100 % 100, date % 100
    hh, mm = hhmm // 100, hhmm % 100
    try:
        day = datetime.date(y, m, d)
    except (ValueError, OverflowError):
        raise _BadTime(f"{what} date {date}: expected a date as YYYYMMDD") from None
    if not (0 <= hh < 24 and 0 <= mm < 60):
        raise _BadTime(f"{what} time {hhmm:04d}: expected a time as HHMM") from None
    return float(calendar.timegm(day.timetuple()) + hh * 3600 + mm * 60)


def _member(ec, h, edition, template):
    """The ensemble perturbation number, or None for a single forecast."""
    g, gl = ec.codes_get, ec.codes_get_long
    if edition == 2:
        if template == 1 and ec.codes_is_defined(h, "perturbationNumber"):
            return int(gl(h, "perturbationNumber"))
        return None
    if ec.codes_is_defined(h, "type") and g(h, "type") in ("pf", "cf") \
            and ec.codes_is_defined(h, "perturbationNumber"):
        return int(gl(h, "perturbationNumber"))
    return None


# --------------------------------------------------------------------------------------------
# NetCDF
# --------------------------------------------------------------------------------------------

class _NetCDFView(_DatasetView):
    def __init__(self, ds):
        self.ds = ds
        self.variables = {}
        for name, v in ds.variables.items():
            attrs = {k: v.getncattr(k) for k in v.ncattrs()}
            self.variables[name] = (tuple(v.dimensions), tuple(v.shape), attrs)

    def read(self, name, index):
        v = self.ds.variables[name]
        v.set_auto_maskandscale(True)
        a = v[index]
        return np.ma.filled(np.ma.asarray(a).astype(np.float64), np.nan)

    def coordinate(self, name):
        v = self.ds.variables.get(name)
        if v is None or v.ndim != 1 or v.dtype.kind not in "iuf":
            return None
        v.set_auto_maskandscale(True)
        return np.ma.filled(np.ma.asarray(v[:]).astype(np.float64), np.nan)


def _open_netcdf(path):
    nc = _netcdf4()
    try:
        return nc.Dataset(path, "r")
    except (OSError, RuntimeError, ValueError) as e:
        raise InputError(path, message=f"cannot be read as NetCDF: {e}") from None


def _netcdf_nothing(path, view):
    problem = dataset_grid_problem(view)
    if problem is not None:
        raise InputError(path, message=(f"is on a {problem} grid: windcur reads regular "
                                        "latitude/longitude grids only"))
    names = [n for n, (d, _s, _a) in view.variables.items() if len(d) > 1][:8]
    wanted = sorted({n for row in CF_VARIABLES for n in row[3]})[:6]
    raise InputError(path, message=(
        "has no variable windcur uses (10 m wind, waves, surface current: a CF standard_name "
        f"or a name such as {', '.join(wanted)}): found {', '.join(names) or 'none'}"))


def _read_netcdf(path, bbox, window):
    ds = _open_netcdf(path)
    try:
        view = _NetCDFView(ds)
        times = None if window is None else window
        try:
            plans, warnings = dataset_plans(view, path, bbox=bbox, times=times)
            if not plans:
                _netcdf_nothing(path, view)
            pieces = [read_plan(view, path, p) for p in plans if len(p.t_index)]
        except (OSError, RuntimeError, IndexError) as e:
            raise InputError(path, message=f"cannot be read as NetCDF: {e}") from None
        return pieces, warnings
    finally:
        ds.close()


# --------------------------------------------------------------------------------------------
# Public functions
# --------------------------------------------------------------------------------------------

def check_files(paths):
    """Tell each file's format and import the library it needs, before any reading: an
    :class:`InputError` for a file that is not GRIB or NetCDF (or cannot be opened), a
    :class:`MissingDependencyError` when eccodes or netCDF4 is not installed."""
    kinds = {sniff(p) for p in _paths(paths)}
    if "grib" in kinds:
        _eccodes()
    if "netcdf" in kinds:
        _netcdf4()


def read_forecast(paths, *, bbox=None, times=None) -> Forecast:
    """Read forecast files (GRIB 1/2, NetCDF; told by content) into a :class:`Forecast`.

    Parameters
    ----------
    paths : str or os.PathLike, or a sequence of them
        Files in order of precedence: where two give the same parameter at the same valid time,
        the first wins (with a warning in ``forecast.warnings``). Wind, waves and currents may
        come from different files; one file per forecast step is as good as one with all.
    bbox : tuple, optional
        (west, south, east, north) [deg]; west > east crosses the antimeridian. Fields are
        cropped to it plus one cell of margin.
    times : tuple, optional
        (first, last) valid time (``datetime64``, POSIX seconds, aware ``datetime``; either may
        be None): only steps inside it, and the step before and after, are decoded.

    Raises
    ------
    InputError
        A file that is not GRIB or NetCDF, truncated, on a grid windcur does not read, with no
        usable parameter, or with units that cannot be converted.
    MissingDependencyError
        eccodes (GRIB) or netCDF4 (NetCDF) is not installed.
    """
    paths = _paths(paths)
    window = _window(times)
    kinds = [sniff(p) for p in paths]
    grib = _Grib(bbox, window) if "grib" in kinds else None
    ordered, warnings = [], []
    for order, (path, kind) in enumerate(zip(paths, kinds)):
        if kind == "grib":
            grib.read(path, order)
        else:
            pieces, w = _read_netcdf(path, bbox, window)
            ordered += [(order, p) for p in pieces]
            warnings += w
    if grib is not None:
        pieces, w = grib.finish()
        ordered += pieces
        warnings = w + warnings
    ordered.sort(key=lambda op: op[0])
    for _o, p in ordered:
        problem = value_problem(p)
        if problem is not None:
            raise InputError(p.source, field=p.provenance.get("shortName", p.name),
                             message=problem)
    forecast = assemble([p for _o, p in ordered], warnings, paths)
    if not forecast.fields:
        raise _nothing_read(paths, [p for _o, p in ordered], window, forecast.warnings)
    return forecast


def _nothing_read(paths, pieces, window, warnings):
    """The error for files that gave no usable field."""
    if window is not None and not pieces:
        first, last = window
        span = " to ".join(time_text(t) for t in (first, last) if t is not None)
        return InputError(paths[0], message=(f"has no valid time in or next to {span}: expected "
                                             "a forecast covering the passage"))
    if pieces:
        p = pieces[0]
        label = p.provenance.get("label", p.name)
        return InputError(p.source, message=(
            f"{label} has no other component in the files given: expected both components "
            f"of {_GROUP_WORDS[p.role[0]]} (e.g. 10u and 10v, u10 and v10), in this file or "
            "another one given with it"))
    detail = f" ({warnings[-1]})" if warnings else ""
    return InputError(paths[0], message=f"has no usable field{detail}: expected 10 m wind, "
                                        "waves or surface current")


def describe_forecast(paths) -> dict:
    """What windcur finds in forecast files, for the ``windcur forecast`` command.

    Returns
    -------
    dict
        ``files`` (format, messages), ``parameters`` (each with windcur's ``name``, the file's
        own ``shortName``/``paramId``/``code``/``level`` or NetCDF ``variable``/
        ``standard_name``/``units``, the ``grid`` (type, area, resolution, points, scan order,
        longitudes), ``valid_from``/``valid_to``/``steps``/``step_h``, ``reference_times``,
        ``members``, ``masked_share``, and whether it is ``used``), ``other_parameters`` (GRIB
        messages windcur does not use), ``missing`` (what a route run will take from elsewhere)
        and ``warnings``.

    Raises
    ------
    InputError
        As :func:`read_forecast`, except that a file on a regular grid with no usable parameter
        is described (with an empty parameter list) rather than refused.
    """
    paths = _paths(paths)
    kinds = [sniff(p) for p in paths]
    params, files, other, warnings = [], [], [], []
    grib = _Grib(describe=True) if "grib" in kinds else None
    for path, kind in zip(paths, kinds):
        if kind == "grib":
            grib.read(path, 0)
            info = grib.files[-1]
            files.append({"file": path, "format": "+".join(sorted(info["format"])),
                          "messages": info["messages"], "used_messages": info["matched"]})
            for key, n in sorted(info["other_keys"].items(), key=lambda kv: -kv[1]):
                short, pid, level = info["other_names"][key]
                other.append({"file": path, "shortName": short, "paramId": pid, "level": level,
                              "messages": n})
            for rd in [r for (p, _role), r in grib.roles.items() if p == path]:
                params.append(_describe_grib_role(rd))
        else:
            ds = _open_netcdf(path)
            try:
                view = _NetCDFView(ds)
                plans, w = dataset_plans(view, path)
                if not plans and dataset_grid_problem(view) is not None:
                    _netcdf_nothing(path, view)
                warnings += w
                files.append({"file": path, "format": f"NetCDF ({ds.data_model})",
                              "variables": len(view.variables), "used_variables": len(plans)})
                for plan in plans:
                    params.append(_describe_plan(view, path, plan))
            finally:
                ds.close()
    if grib is not None:
        warnings = grib.warnings + warnings
    _mark_used(params)
    return {"files": files, "parameters": params, "other_parameters": other,
            "missing": _missing(params), "warnings": warnings}


def _grid_dict(full, scan_rows, scan_cols, lon_first, lon_last, kind="regular_ll"):
    return {"type": kind, "area": full.area_text(),
            "resolution_deg": [round(full.dlat_deg, 6), round(full.dlon_deg, 6)]
            if full.nlat > 1 or full.nlon > 1 else None,
            "points": [full.nlat, full.nlon],
            "scan": "one point" if full.nlat == full.nlon == 1 else
            f"{'rows ' if full.nlat > 1 else ''}{scan_rows}, "
            f"{'columns ' if full.nlon > 1 else ''}{scan_cols}",
            "longitudes": f"{lon_first:g} to {lon_last:g}", "global": full.wraps}


def _times_dict(times_s, refs_s=()):
    t = np.array(sorted(times_s), dtype=np.float64)
    steps = np.unique(np.round(np.diff(t) / 3600.0, 4)).tolist() if len(t) > 1 else []
    return {"valid_from": time_text(t[0]), "valid_to": time_text(t[-1]), "steps": len(t),
            "step_h": steps,
            "reference_times": [time_text(r) for r in sorted(refs_s)][:5]}


def _describe_grib_role(rd):
    ni, nj, lat1, lon1, lat2, lon2, ineg, _jpos, _jcons = rd.geometry[:9]
    rows = "north to south" if lat1 > lat2 else "south to north" if nj > 1 else "one row"
    cols = "east to west" if ineg else "west to east" if ni > 1 else "one column"
    d = {"name": rd.name, "group": rd.role[0], "rank": list(rd.role[2]), "slot": rd.role[1],
         "file": rd.file, "shortName": rd.provenance["shortName"],
         "paramId": rd.provenance["paramId"], "code": rd.provenance["code"],
         "level": rd.provenance["level"], "units": rd.provenance["units"],
         "sea": rd.provenance.get("sea"), "period": rd.provenance.get("period"),
         "grid": _grid_dict(rd.full_grid, rows, cols, lon1, lon2),
         **_times_dict(rd.times, rd.refs),
         "members": len(rd.members) or None, "messages": rd.messages,
         "masked_share": round(rd.missing / rd.points, 4) if rd.points else 0.0}
    return d


def _describe_plan(view, path, plan):
    lat = np.asarray(view.coordinate(plan.dims[plan.axes["lat"]]))
    lon = np.asarray(view.coordinate(plan.dims[plan.axes["lon"]]))
    rows = "north to south" if len(lat) > 1 and lat[0] > lat[-1] else \
        "south to north" if len(lat) > 1 else "one row"
    piece = read_plan(view, path, plan, t_index=[int(np.argmin(plan.time_s))])
    masked = float(np.isnan(piece.values).mean()) if piece.values.size else 0.0
    p = plan.provenance
    return {"name": plan.name, "group": plan.role[0], "rank": list(plan.role[2]),
            "slot": plan.role[1], "file": path, "variable": plan.variable,
            "standard_name": p.get("standard_name"), "units": p.get("units"),
            "level": p.get("level"), "sea": p.get("sea"), "period": p.get("period"),
            "grid": _grid_dict(plan.full_grid, rows, "west to east", float(lon[0]),
                               float(lon[-1]), "regular latitude/longitude"),
            **_times_dict(plan.time_s),
            "members": None if plan.members is None else len(plan.members),
            "masked_share": round(masked, 4), "masked_share_at": "first step"}


def _mark_used(params):
    """Which parameters a route run uses: per group the best rank with every component."""
    for group, names in GROUPS.items():
        mine = [p for p in params if p["group"] == group]
        ranks = sorted({tuple(p["rank"]) for p in mine})
        slots = range(len(names))
        chosen = next((r for r in ranks
                       if all(any(tuple(p["rank"]) == r and p["slot"] == s for p in mine)
                              for s in slots)), None)
        used = [p for p in mine if tuple(p["rank"]) == chosen]
        for p in mine:
            p["used"] = chosen is not None and tuple(p["rank"]) == chosen
            if not p["used"]:
                if used:
                    by = ", ".join(dict.fromkeys(_own_name(q) for q in used))
                    p["note"] = f"not used: {_GROUP_WORDS[group]} comes from {by}"
                else:
                    p["note"] = "not used: its other component is missing"
            elif p["name"] in ("wind_speed_ms", "wind_from_deg"):
                p["note"] = "speed and direction, turned into wind_u_ms/wind_v_ms"
            elif p.get("sea") == TOTAL_SEA:
                p["note"] = "the total sea (no wind-sea partition): flagged total-sea"
            if p["used"] and p.get("period") == PEAK_PERIOD:
                p["note"] = "the peak period (no mean period): flagged peak-period"


def _own_name(p):
    return p.get("shortName") or p.get("variable")


def _missing(params):
    used = {p["name"] for p in params if p.get("used")}
    sea = {p.get("sea") for p in params if p.get("used") and p["group"] == "wave_height"}
    out = []
    if not ({"wind_u_ms", "wind_speed_ms"} & used):
        out.append("no 10 m wind: the wind will come from the route, a schedule or the values "
                   "given for the whole route")
    if "wave_height_m" not in used:
        out.append("no waves: the wave current will come from the calibration")
    else:
        if TOTAL_SEA in sea:
            out.append("no wind-sea partition: the total sea is used (flagged total-sea)")
        if "wave_period_s" not in used:
            out.append("no wave period: eq. 15 cannot be used; the wave current comes from "
                       "eq. 16 with the wave height")
        elif any(p.get("period") == PEAK_PERIOD for p in params
                 if p.get("used") and p["name"] == "wave_period_s"):
            out.append("no mean wave period: the peak period is used in eq. 15 (flagged "
                       "peak-period)")
        if "wave_from_deg" not in used:
            out.append("no wave direction: the wave current is taken downwind")
    if "current_u_ms" not in used:
        out.append("no surface current: no background current unless one is given")
    return out
