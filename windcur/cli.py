"""windcur's command line. Only click, the error classes and the position parser are imported at
start-up; numpy, pyproj and rich are imported inside the commands that use them, so that
``windcur --help`` stays fast."""

from __future__ import annotations

import math
import sys
from contextlib import contextmanager

import click

from windcur.errors import ExitStatus, ValueProblem, WindcurError
from windcur.positions import parse_latitude

MS_PER_KN = 1852.0 / 3600.0


# --- option types ------------------------------------------------------------------------


class Latitude(click.ParamType):
    """Signed decimal degrees or a navigator's form: 36.5, -33.9, 36N, 36°30'N, 36 30.0 S."""

    name = "LAT"

    def __init__(self, min_abs=None):
        self.min_abs = min_abs

    def convert(self, value, param, ctx):
        if isinstance(value, float):
            lat = value
        else:
            try:
                lat = parse_latitude(value)
            except ValueProblem as e:
                self.fail(f"{e}", param, ctx)
        if self.min_abs is not None and abs(lat) < self.min_abs:
            self.fail(f"{value!r} is within {self.min_abs:g}° of the equator, where Ekman theory and "
                      f"eqs. 13-14 break down (D_E and V0 grow without bound as sin φ → 0): expected "
                      f"|latitude| ≥ {self.min_abs:g}°", param, ctx)
        return lat


class Number(click.ParamType):
    """A finite float within [lo, hi] (either bound optional; ``lo_open`` makes lo exclusive)."""

    def __init__(self, lo=None, hi=None, lo_open=False, what="a number", metavar="NUM"):
        self.lo, self.hi, self.lo_open, self.what, self.name = lo, hi, lo_open, what, metavar

    def _one(self, text, param, ctx):
        try:
            x = float(text)
        except (TypeError, ValueError):
            self.fail(f"{str(text)!r} is not a number: expected {self.what}", param, ctx)
        bad = (not math.isfinite(x)
               or (self.lo is not None and (x <= self.lo if self.lo_open else x < self.lo))
               or (self.hi is not None and x > self.hi))
        if bad:
            self.fail(f"{str(text)!r} is out of range: expected {self.what}", param, ctx)
        return x

    def convert(self, value, param, ctx):
        if isinstance(value, float):
            return value
        return self._one(value, param, ctx)


class NumberList(Number):
    """Comma-separated numbers, each checked as :class:`Number`."""

    def convert(self, value, param, ctx):
        if isinstance(value, (list, tuple)):
            return list(value)
        items = [s.strip() for s in str(value).split(",")]
        if not items or any(s == "" for s in items):
            self.fail(f"{value!r} is not a comma-separated list: expected {self.what}", param, ctx)
        return [self._one(s, param, ctx) for s in items]


class LatitudeList(Latitude):
    """Comma-separated latitudes (decimal degrees; navigators' forms need no comma)."""

    def convert(self, value, param, ctx):
        if isinstance(value, (list, tuple)):
            return list(value)
        items = [s.strip() for s in str(value).split(",")]
        if any(s == "" for s in items):
            self.fail(f"{value!r} is not a comma-separated list of latitudes", param, ctx)
        return [Latitude.convert(self, s, param, ctx) for s in items]


WIND = Number(0, None, what="a wind speed ≥ 0", metavar="U10")
DIRECTION = Number(0, 360, what="a direction in degrees true, 0-360", metavar="DEG")
HEIGHT = Number(0, None, what="a wave height ≥ 0 m", metavar="M")
PERIOD = Number(0, None, lo_open=True, what="a wave period > 0 s", metavar="S")
SPEED = Number(0, None, lo_open=True, what="a speed > 0 kn", metavar="KN")
DRIFT = Number(0, None, what="a drift ≥ 0 kn", metavar="KN")
DEFLECTION = Number(0, 180, what="a deflection angle in degrees, 0-180", metavar="DEG")

WIND_UNIT = click.option("--wind-unit", type=click.Choice(["ms", "kn"]), default="ms",
                         show_default=True, help="Unit of --wind: m/s (as in the paper) or knots.")


# --- output ------------------------------------------------------------------------------

_EXT_FORMATS = {".json": "json", ".ndjson": "ndjson", ".jsonl": "ndjson", ".tsv": "tsv",
                ".csv": "csv", ".txt": "table"}


def output_options(formats):
    """Add --format (with ``auto``) and --output to a command that prints results."""

    def deco(f):
        f = click.option("-o", "--output", type=click.Path(dir_okay=False, writable=True),
                         help="Write to FILE (through a temporary file renamed into place; "
                              "nothing is left behind if the run fails). Stdout stays empty.")(f)
        f = click.option("--format", "form", type=click.Choice(("auto",) + tuple(formats)),
                         default="auto", show_default=True,
                         help="auto: a table on a terminal, CSV in a pipe (or by the --output "
                              "file's extension).")(f)
        return f

    return deco


def resolve_format(form, output, formats):
    if form != "auto":
        return form
    if output:
        import os

        guess = _EXT_FORMATS.get(os.path.splitext(output)[1].lower(), "csv")
        return guess if guess in formats else "csv"
    return "table" if sys.stdout.isatty() else "csv"


@contextmanager
def sink(output):
    """The stream to write results to: an atomic file for --output, else stdout."""
    if output:
        from windcur.report import atomic_output

        with atomic_output(output) as stream:
            yield stream
    else:
        yield sys.stdout


# --- the group ---------------------------------------------------------------------------


class WindcurGroup(click.Group):
    """Turns every error into one ``Error: ...`` line on stderr and an exit status."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        try:
            rv = super().main(args=args, prog_name=prog_name or "windcur",
                              complete_var=complete_var, standalone_mode=False, **extra)
        except click.exceptions.Exit as e:
            code = e.exit_code
        except click.ClickException as e:
            click.echo(f"Error: {e.format_message()}", err=True)
            code = e.exit_code
        except click.exceptions.Abort:
            click.echo("Error: aborted", err=True)
            code = 130
        except WindcurError as e:
            click.echo(f"Error: {e}", err=True)
            code = int(e.exit_status)
        except BrokenPipeError:
            _silence_stdout()
            code = ExitStatus.DATA_ERROR
        except KeyboardInterrupt:
            click.echo("Error: interrupted", err=True)
            code = 130
        else:
            code = rv if isinstance(rv, int) else 0
        if standalone_mode:
            sys.exit(code)
        return code


def _silence_stdout():
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


CONTEXT = {"help_option_names": ["-h", "--help"], "max_content_width": 100}


@click.group(cls=WindcurGroup, context_settings=CONTEXT, invoke_without_command=True)
@click.version_option(package_name="windcur", prog_name="windcur")
@click.pass_context
def cli(ctx):
    """Dead-reckoning correction for wind-generated currents.

    The method of Kryukov & Shmatkov, "Account of wind currents in navigation": the Ekman
    surface current from the wind stress (eqs. 9, 13, 14), the wave current (eqs. 15, 16), the
    deflection from the wind by latitude (Fig. 1) and their vector sum (eqs. 17, 18).

    Bearings are degrees true: wind direction is where the wind comes FROM, current set is where
    the water goes TO. Wind speed U10 is at 10 m, in m/s unless --wind-unit kn.
    """
    if ctx.invoked_subcommand is None:
        click.echo(ctx.get_help())


def main():
    """Console-script entry point."""
    cli.main(prog_name="windcur")


# --- windcur current ---------------------------------------------------------------------


@cli.command()
@click.option("--lat", "lat", type=Latitude(min_abs=10.0), required=True,
              help="Latitude: 36.5, -33.9, 36N, 36°30'N, 36 30.0 S (|lat| ≥ 10°).")
@click.option("--wind", type=WIND, required=True, help="Wind speed U10 at 10 m (m/s; see --wind-unit).")
@WIND_UNIT
@click.option("--wind-from", type=DIRECTION, help="Direction the wind blows FROM, degrees true; gives the set.")
@click.option("--wave-height", type=HEIGHT, help="Wave height h, m: with --wave-period eq. 15, alone eq. 16.")
@click.option("--wave-period", type=PERIOD, help="Wave period T, s (deep-water wavelength gT²/2π).")
@click.option("--wave-current", type=DRIFT,
              help="Wave current given directly, kn (takes precedence over height and period).")
@click.option("--depth", type=NumberList(0, None, what="depths ≥ 0 m, comma-separated", metavar="M[,M...]"),
              help="Depths of an object in the water column, m, e.g. 0,5,10,20,50: prints the "
                   "profile (Ekman by eq. 3, wave by exp(-4π|Z|/λ) when λ is known).")
@click.option("--deflection", type=DEFLECTION,
              help="Deflection γ of the Ekman current from downwind, degrees (default: Fig. 1 by latitude).")
@output_options(("table", "json", "csv", "tsv"))
def current(lat, wind, wind_unit, wind_from, wave_height, wave_period, wave_current, depth,
            deflection, form, output):
    """The wind current at one place: Ekman, wave and summed parts, and the handbook rule.

    Example: windcur current --lat 30N --wind 20 --wind-from 45
    """
    from windcur.model import wind_current
    from windcur.report import current_record, write_current

    u10 = wind * MS_PER_KN if wind_unit == "kn" else wind
    vw = None if wave_current is None else wave_current * MS_PER_KN
    kw = dict(wave_height_m=wave_height, wave_period_s=wave_period, wave_current_ms=vw,
              deflection_deg=deflection)
    surface = wind_current(lat, u10, **kw)
    profile = wind_current(lat, u10, depth_m=depth, **kw) if depth else None
    query = {"latitude_deg": lat, "wind_speed_ms": u10, "wave_height_m": wave_height,
             "wave_period_s": wave_period, "depths_m": depth}
    rec = current_record(query, surface, profile, wind_from_deg=None if wind_from is None else wind_from % 360)
    form = resolve_format(form, output, ("table", "json", "csv", "tsv"))
    with sink(output) as stream:
        write_current(rec, stream, form)


# --- windcur table -----------------------------------------------------------------------


@cli.command()
@click.option("--lat", "lats", type=LatitudeList(min_abs=10.0), default="25,30,35", show_default=True,
              help="Latitudes, comma-separated (|lat| ≥ 10°).")
@click.option("--wind", "winds", type=NumberList(0, None, what="wind speeds ≥ 0, comma-separated", metavar="U10[,...]"),
              default="10,15,20,25", show_default=True, help="Wind speeds U10, comma-separated.")
@WIND_UNIT
@click.option("--deflection", type=DEFLECTION, help="Deflection γ, degrees (default: Fig. 1 by latitude).")
@output_options(("table", "json", "csv", "tsv"))
def table(lats, winds, wind_unit, deflection, form, output):
    """Tables 1 and 2 of the paper for any grid: summed speed (kn) and angle from downwind (°).

    As in the paper, for a ship of 8 m draught: the Ekman current at the surface and the wave
    current from the calibration that the paper's tables imply.
    """
    import numpy as np

    from windcur.model import wind_current
    from windcur.report import table_record, write_table

    u = np.asarray(winds) * (MS_PER_KN if wind_unit == "kn" else 1.0)
    r = wind_current(np.asarray(lats)[:, None], u[None, :], deflection_deg=deflection)
    mask = int(np.bitwise_or.reduce(r.flags.ravel()))
    rec = table_record(lats, u, r.speed_kn, r.angle_deg, mask)
    form = resolve_format(form, output, ("table", "json", "csv", "tsv"))
    with sink(output) as stream:
        write_table(rec, stream, form)
