"""Shared input plumbing: reading a file or stdin as text, CSV rows with line numbers, and the
condition columns that routes and schedules share. Raises :class:`~windcur.errors.InputError`
with the file, line, field and value."""

from __future__ import annotations

import csv
import io
import math
import os
import sys

from windcur.errors import InputError

STDIN_LABEL = "<stdin>"
MAX_BYTES = 1 << 31  # 2 GiB: a route file larger than this is certainly not a route

# Condition columns: name -> (lo, hi, lo_open, expected text). Used per waypoint in a route CSV
# (for the leg that starts there) and per row in a schedule.
CONDITION_FIELDS = {
    "wind_speed_ms": (0.0, None, False, "a wind speed ≥ 0 m/s"),
    "wind_speed_kn": (0.0, None, False, "a wind speed ≥ 0 kn"),
    "wind_from_deg": (0.0, 360.0, False, "a direction in degrees true, 0-360"),
    "wave_height_m": (0.0, None, False, "a wave height ≥ 0 m"),
    "wave_period_s": (0.0, None, True, "a wave period > 0 s"),
    "wave_current_kn": (0.0, None, False, "a wave current ≥ 0 kn"),
    "current_set_deg": (0.0, 360.0, False, "a direction in degrees true, 0-360"),
    "current_drift_kn": (0.0, None, False, "a drift ≥ 0 kn"),
}


def read_bytes(path) -> tuple[bytes, str]:
    """The bytes of ``path`` (``"-"`` for stdin) and the label to use in messages."""
    if path == "-":
        return sys.stdin.buffer.read(), STDIN_LABEL
    label = str(path)
    try:
        if os.path.isdir(path):
            raise InputError(label, expected="is a directory: expected a file")
        with open(path, "rb") as f:
            data = f.read(MAX_BYTES + 1)
    except FileNotFoundError:
        raise InputError(label, expected="does not exist") from None
    except PermissionError:
        raise InputError(label, expected="cannot be read: permission denied") from None
    except OSError as e:
        raise InputError(label, expected=f"cannot be read: {e.strerror or e}") from None
    if len(data) > MAX_BYTES:
        raise InputError(label, expected="is larger than 2 GiB: expected a route file")
    return data, label


def decode(data: bytes, label: str) -> str:
    """UTF-8 text (a byte-order mark is dropped); binary data and other encodings are refused."""
    nul = data.find(b"\x00")
    if nul >= 0:
        line = data.count(b"\n", 0, nul) + 1
        raise InputError(label, line, message="contains a NUL byte: expected a text file (CSV, GPX or GeoJSON)")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        raise InputError(label, line, message=f"byte 0x{data[e.start]:02x} is not UTF-8: "
                                              "expected UTF-8 text") from None


def csv_records(text: str):
    """Yield (line number, fields) for each CSV record that is not blank or a ``#`` comment."""
    reader = csv.reader(io.StringIO(text, newline=""))
    line = 1
    try:
        for row in reader:
            start, line = line, reader.line_num + 1
            if not row or (len(row) == 1 and not row[0].strip()):
                continue
            if row[0].lstrip().startswith("#"):
                continue
            yield start, row
    except csv.Error as e:
        raise ValueError(f"line {reader.line_num}: {e}") from None


def number(text, label, line, field, lo=None, hi=None, lo_open=False, expected="a number"):
    """A finite float from a cell, checked against [lo, hi]."""
    try:
        if "_" in str(text):
            raise ValueError(text)
        x = float(text)
    except (TypeError, ValueError):
        raise InputError(label, line, field, str(text).strip(), f"is not a number: expected {expected}") from None
    if not math.isfinite(x):
        raise InputError(label, line, field, str(text).strip(), f"is not a finite number: expected {expected}")
    if (lo is not None and (x <= lo if lo_open else x < lo)) or (hi is not None and x > hi):
        raise InputError(label, line, field, str(text).strip(), f"is out of range: expected {expected}")
    return x


def condition(text, label, line, field):
    """A condition cell (see :data:`CONDITION_FIELDS`); empty -> NaN (not given)."""
    s = text.strip()
    if s == "":
        return math.nan
    lo, hi, lo_open, expected = CONDITION_FIELDS[field]
    return number(s, label, line, field, lo, hi, lo_open, expected)
