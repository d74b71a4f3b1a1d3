"""Output: rich tables for a terminal, CSV/TSV, JSON and NDJSON for pipelines.

The only module besides the CLI that knows rich (imported inside the functions that draw).
Writers take plain numbers and numpy arrays and a text stream; they compute nothing.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from contextlib import contextmanager

import numpy as np

CHUNK_ROWS = 65536


# --- numbers -----------------------------------------------------------------------------


def num(x, digits):
    """A float rounded for output, or None for NaN/None (JSON null, an empty CSV cell)."""
    if x is None:
        return None
    x = float(x)
    if math.isnan(x):
        return None
    r = round(x, digits)
    return 0.0 if r == 0 else r  # no "-0.0"


def nums(xs, digits):
    """A list of :func:`num` values."""
    return [num(x, digits) for x in np.asarray(xs, dtype=float).ravel()]


# --- delimited text ----------------------------------------------------------------------


class Column:
    """One output column: a header, the values, and how to print them.

    ``kind`` is ``"int"``, ``"str"`` or an int number of decimals for floats (NaN -> empty).
    """

    __slots__ = ("name", "values", "kind")

    def __init__(self, name, values, kind):
        self.name, self.values, self.kind = name, values, kind


def _quote_csv(s: str) -> str:
    if any(c in s for c in ',"\r\n'):
        return '"' + s.replace('"', '""') + '"'
    return s


def _quote_tsv(s: str) -> str:
    return s.replace("\t", " ").replace("\r", " ").replace("\n", " ")


def _cells(col: Column, quote, sep):
    """(printf spec, python list or None, constant text or None) for one column."""
    if col.kind == "str":
        vals = col.values
        if isinstance(vals, str):
            return None, None, quote(vals)
        return "%s", [quote(str(v)) for v in vals], None
    arr = np.asarray(col.values)
    if col.kind == "int":
        return "%d", arr.astype(np.int64).tolist(), None
    arr = arr.astype(float)
    nan = np.isnan(arr)
    if nan.all():
        return None, None, ""
    spec = f"%.{col.kind}f"
    if nan.any():
        return "%s", ["" if m else spec % v for v, m in zip(arr.tolist(), nan.tolist())], None
    return spec, np.round(arr, col.kind).tolist(), None


def write_delimited(columns, stream, sep=",", header=True):
    """Write columns as CSV (``sep=","``, RFC 4180 quoting) or TSV (``sep="\\t"``).

    Values are formatted a column at a time and written in chunks, so a million rows need no
    per-row Python objects beyond one formatted line.
    """
    quote = _quote_csv if sep == "," else _quote_tsv
    if header:
        stream.write(sep.join(quote(c.name) for c in columns) + "\n")
    n = None
    specs, lists = [], []
    for col in columns:
        spec, values, const = _cells(col, quote, sep)
        if const is not None:
            specs.append(const.replace("%", "%%"))
        else:
            specs.append(spec)
            lists.append(values)
            n = len(values)
    if n is None:  # every column constant: length from the first column's values
        n = len(columns[0].values) if columns and not isinstance(columns[0].values, str) else 0
        line = sep.join(specs).replace("%%", "%")
        for _ in range(n):
            stream.write(line + "\n")
        return
    fmt = sep.join(specs)
    for start in range(0, n, CHUNK_ROWS):
        rows = zip(*(v[start:start + CHUNK_ROWS] for v in lists))
        stream.write("\n".join([fmt % row for row in rows]) + "\n")


def dumps(obj) -> str:
    """Compact, stable JSON (no NaN: callers pass None for missing values)."""
    return json.dumps(obj, ensure_ascii=False, allow_nan=False)


def write_json(obj, stream):
    stream.write(json.dumps(obj, ensure_ascii=False, allow_nan=False, indent=2) + "\n")


# --- files -------------------------------------------------------------------------------


@contextmanager
def atomic_output(path):
    """A text stream for ``path`` that appears there only if the block succeeds.

    Writes to a temporary file in the same directory and renames it into place; on any error
    the temporary file is removed and ``path`` is left as it was.
    """
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".windcur-", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as stream:
            yield stream
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


# --- rich --------------------------------------------------------------------------------


def console(stream, width=None):
    """A rich Console on ``stream`` (colour only on a terminal)."""
    from rich.console import Console

    isatty = hasattr(stream, "isatty") and stream.isatty()
    return Console(file=stream, width=width or (None if isatty else 120), soft_wrap=False,
                   force_terminal=None if isatty else False, highlight=False)


def fmt(x, digits, unit=""):
    """Text of a number for a table cell ('—' for missing)."""
    v = num(x, digits)
    if v is None:
        return "—"
    return f"{v:.{digits}f}{unit}"


# --- `windcur current` -------------------------------------------------------------------

KN = 1852.0 / 3600.0


def current_record(query, surface, profile=None, wind_from_deg=None):
    """The JSON object of a one-off query.

    ``query`` holds the inputs (latitude_deg, wind_speed_ms, wave_height_m, wave_period_s,
    wave_current_kn, deflection_deg); ``surface`` is the :class:`~windcur.model.WindCurrent` at
    the surface; ``profile`` the one at the depths asked for, with ``query['depths_m']``.
    """
    from windcur.model import WAVE_SOURCES, flag_codes, flag_notes
    from windcur.physics import set_from_wind, wind_stress, friction_velocity

    u = query["wind_speed_ms"]
    mask = int(surface.flags)
    rec = {
        "latitude_deg": num(query["latitude_deg"], 6),
        "wind_speed_ms": num(u, 3),
        "wind_from_deg": num(wind_from_deg, 2),
        "wave_height_m": num(query.get("wave_height_m"), 3),
        "wave_period_s": num(query.get("wave_period_s"), 3),
        "drag_coefficient": num(surface.drag_coefficient, 7),
        "wind_stress_pa": num(wind_stress(u), 5),
        "friction_velocity_ms": num(friction_velocity(u), 5),
        "ekman_depth_m": num(surface.ekman_depth_m, 3),
        "ekman_speed_kn": num(surface.ekman_speed_ms / KN, 4),
        "deflection_deg": num(surface.deflection_deg, 2),
        "wave_current_kn": num(surface.wave_current_ms / KN, 4),
        "wave_current_source": WAVE_SOURCES[int(surface.wave_source)],
        "speed_kn": num(surface.speed_ms / KN, 4),
        "speed_ms": num(surface.speed_ms, 4),
        "angle_deg": num(surface.angle_deg, 2),
        "set_deg": None if wind_from_deg is None else num(set_from_wind(wind_from_deg, surface.angle_deg), 2),
        "handbook_speed_kn": num(surface.handbook_speed_ms / KN, 4),
    }
    if profile is not None:
        rows = []
        for i, z in enumerate(query["depths_m"]):
            mask |= int(profile.flags[i])
            rows.append({
                "depth_m": num(z, 3),
                "ekman_speed_kn": num(profile.ekman_speed_ms[i] / KN, 4),
                "wave_current_kn": num(profile.wave_current_ms[i] / KN, 4),
                "speed_kn": num(profile.speed_ms[i] / KN, 4),
                "angle_deg": num(profile.angle_deg[i], 2),
                "set_deg": None if wind_from_deg is None
                else num(set_from_wind(wind_from_deg, profile.angle_deg[i]), 2),
            })
        rec["profile"] = rows
    rec["flags"] = flag_codes(mask)
    rec["flag_notes"] = flag_notes(mask)
    return rec


_CURRENT_CSV = ("latitude_deg", "wind_speed_ms", "wind_from_deg", "drag_coefficient",
                "ekman_depth_m", "deflection_deg", "wave_current_source", "handbook_speed_kn")


def write_current(rec, stream, form):
    """Print a one-off query as ``table``, ``json``, ``csv`` or ``tsv``."""
    if form == "json":
        write_json(rec, stream)
        return
    rows = rec.get("profile") or [{
        "depth_m": 0.0, "ekman_speed_kn": rec["ekman_speed_kn"],
        "wave_current_kn": rec["wave_current_kn"], "speed_kn": rec["speed_kn"],
        "angle_deg": rec["angle_deg"], "set_deg": rec["set_deg"]}]
    if form in ("csv", "tsv"):
        names = list(_CURRENT_CSV[:6]) + ["depth_m", "ekman_speed_kn", "wave_current_kn",
                                          "wave_current_source", "speed_kn", "angle_deg",
                                          "set_deg", "handbook_speed_kn", "flags"]
        cols = []
        for name in names:
            if name in ("wave_current_source", "flags"):
                val = rec[name] if name != "flags" else ";".join(rec["flags"])
                cols.append(Column(name, [val] * len(rows), "str"))
            elif name in rows[0]:
                cols.append(Column(name, [_nan(r[name]) for r in rows], 6))
            else:
                cols.append(Column(name, [_nan(rec[name])] * len(rows), 7))
        write_delimited(cols, stream, sep="," if form == "csv" else "\t")
        return
    _table_current(rec, rows, stream)


def _nan(v):
    return float("nan") if v is None else v


def _table_current(rec, rows, stream):
    from rich.table import Table

    con = console(stream)
    hemi = "N" if rec["latitude_deg"] >= 0 else "S"
    side = "right" if hemi == "N" else "left"
    wind_from = rec["wind_from_deg"]
    title = (f"Wind current at {abs(rec['latitude_deg']):.2f}°{hemi}, wind {rec['wind_speed_ms']:.1f} m/s"
             + (f" from {wind_from:.0f}°T" if wind_from is not None else ""))
    t = Table(title=title, title_justify="left")
    t.add_column("component")
    t.add_column("speed kn", justify="right")
    t.add_column(f"angle from downwind ° (+ {side})" if hemi == "N" else "angle from downwind ° (− left)",
                 justify="right")
    t.add_column("set °T", justify="right")
    t.add_column("source")
    ek_angle = (1 if hemi == "N" else -1) * rec["deflection_deg"]
    ek_set = None if wind_from is None else (wind_from + 180 + ek_angle) % 360
    w_set = None if wind_from is None else (wind_from + 180) % 360
    t.add_row("Ekman (surface)", fmt(rec["ekman_speed_kn"], 3), fmt(ek_angle, 1), fmt(ek_set, 1),
              "eqs. 9, 13, 14; γ from Fig. 1" if "gamma-user" not in rec["flags"] else "eqs. 9, 13, 14; γ given")
    t.add_row("Wave", fmt(rec["wave_current_kn"], 3), fmt(0.0, 1), fmt(w_set, 1),
              rec["wave_current_source"])
    t.add_row("[bold]Summed[/bold]", f"[bold]{fmt(rec['speed_kn'], 3)}[/bold]", fmt(rec["angle_deg"], 1),
              fmt(rec["set_deg"], 1), "eqs. 17, 18 (corrected)")
    t.add_row("Handbook rule", fmt(rec["handbook_speed_kn"], 3), "18–40", "—",
              "eq. 1, for comparison")
    con.print(t)
    con.print(f"C_D = {rec['drag_coefficient']:.6f}   D_E = {rec['ekman_depth_m']:.1f} m   "
              f"γ = {rec['deflection_deg']:.1f}°   U* = {rec['friction_velocity_ms']:.4f} m/s")
    if rec.get("profile"):
        p = Table(title="Profile with depth (Ekman by eq. 3)", title_justify="left")
        for name in ("depth m", "Ekman kn", "wave kn", "speed kn", "angle °", "set °T"):
            p.add_column(name, justify="right")
        for r in rows:
            p.add_row(fmt(r["depth_m"], 1), fmt(r["ekman_speed_kn"], 3), fmt(r["wave_current_kn"], 3),
                      fmt(r["speed_kn"], 3), fmt(r["angle_deg"], 1), fmt(r["set_deg"], 1))
        con.print(p)
    _print_flags(con, rec["flag_notes"])


def _print_flags(con, notes):
    for code, note in notes.items():
        con.print(f"[dim]flag {code}: {note}[/dim]")


# --- `windcur table` ---------------------------------------------------------------------


def table_record(lats, winds, speed_kn, angle_deg, flags_mask):
    from windcur.model import flag_codes, flag_notes

    return {
        "latitudes_deg": nums(lats, 6),
        "wind_speeds_ms": nums(winds, 3),
        "speed_kn": [nums(row, 4) for row in speed_kn],
        "angle_deg": [nums(row, 2) for row in angle_deg],
        "flags": flag_codes(flags_mask),
        "flag_notes": flag_notes(flags_mask),
    }


def write_table(rec, stream, form):
    """Tables 1 and 2 of the paper for any grid."""
    if form == "json":
        write_json(rec, stream)
        return
    lats, winds = rec["latitudes_deg"], rec["wind_speeds_ms"]
    if form in ("csv", "tsv"):
        n, m = len(lats), len(winds)
        cols = [
            Column("latitude_deg", [la for la in lats for _ in winds], 6),
            Column("wind_speed_ms", [w for _ in lats for w in winds], 3),
            Column("speed_kn", [rec["speed_kn"][i][j] for i in range(n) for j in range(m)], 4),
            Column("angle_deg", [rec["angle_deg"][i][j] for i in range(n) for j in range(m)], 2),
        ]
        write_delimited(cols, stream, sep="," if form == "csv" else "\t")
        return
    from rich.table import Table

    con = console(stream)
    for key, title, digits in (
        ("speed_kn", "Table 1. Speed of the summed wind current, kn", 2),
        ("angle_deg", "Table 2. Angle of the summed current from downwind, °", 0),
    ):
        t = Table(title=title, title_justify="left")
        t.add_column("latitude °", justify="right")
        for w in winds:
            t.add_column(f"U10 {w:g} m/s", justify="right")
        for i, la in enumerate(lats):
            t.add_row(f"{la:g}", *[fmt(v, digits) for v in rec[key][i]])
        con.print(t)
    con.print("[dim]Ship of 8 m draught, as in the paper: Ekman current at the surface (eq. 14), "
              "wave current from the paper-table calibration; angles to the right in the north, "
              "to the left in the south.[/dim]")
    _print_flags(con, rec["flag_notes"])
