"""windcur's exceptions and exit statuses; only the CLI turns them into messages and exits."""

from __future__ import annotations

from enum import IntEnum


class ExitStatus(IntEnum):
    OK = 0
    DATA_ERROR = 1  #: a route, schedule or result could not be used
    USAGE_ERROR = 2  #: bad options or arguments


class WindcurError(Exception):
    """Base class: a one-line message for the user."""

    exit_status = ExitStatus.DATA_ERROR


class UsageProblem(WindcurError):
    """A combination of options that cannot work (exit status 2)."""

    exit_status = ExitStatus.USAGE_ERROR


class InputError(WindcurError):
    """A value read from a file (or stdin) that cannot be used.

    Formats as ``FILE:LINE: field 'lat': '91.5' is out of range [-90, 90]``; ``line`` may also be
    an element description such as ``rtept 3``.
    """

    def __init__(self, source, line=None, field=None, value=None, expected=None, message=None):
        self.source, self.line, self.field, self.value = source, line, field, value
        self.expected, self.message = expected, message
        super().__init__(str(self))

    def __str__(self):
        where = _printable(str(self.source))
        if self.line is not None:
            where += f":{self.line}"
        parts = [where]
        if self.field is not None:
            parts.append(f"field '{self.field}'")
        if self.message is not None:
            text = self.message
        elif self.value is not None:
            text = f"{_show(self.value)} {self.expected}"
        else:
            text = str(self.expected)
        parts.append(text)
        return ": ".join(parts)


class InfeasibleLeg(WindcurError):
    """The ship cannot hold the track of a segment against the current."""


class ValueProblem(ValueError):
    """A single value is wrong; the reader that caught it adds file, line and field."""

    def __init__(self, value, expected):
        self.value, self.expected = value, expected
        super().__init__(f"{_show(value)} {expected}")


def _printable(text: str) -> str:
    """A file name for a one-line message: control characters (a newline in a name) escaped."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def _show(value) -> str:
    text = str(value)
    if len(text) > 40:
        text = text[:37] + "..."
    return repr(text) if isinstance(value, str) else text
