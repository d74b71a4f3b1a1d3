"""``windcur current``: the wind current at one place."""

from __future__ import annotations

import click

from windcur.cli.messages import warn
from windcur.cli.options import (
    DEFLECTION,
    DEPTHS,
    DIRECTION,
    HEIGHT,
    PERIOD,
    WAVE_CURRENT,
    WIND,
    WIND_UNIT,
    IsoTime,
    Latitude,
    check_waves,
    output_options,
    resolve_format,
    sink,
    warn_beyond_paper,
    wind_ms,
)

FORMATS = ("table", "json", "csv", "tsv")


class Longitude(click.ParamType):
    """Signed decimal degrees (-180..360) or a navigator's form: -64.5, 64°30'W, 64 30.0 W."""

    name = "LON"

    def convert(self, value, param, ctx):
        from windcur.errors import InvalidValueError
        from windcur.io.positions import parse_longitude

        if isinstance(value, float):
            return value
        try:
            return parse_longitude(str(value))
        except InvalidValueError as e:
            self.fail(f"{e}", param, ctx)


@click.command()
@click.option("--lat", "lat", type=Latitude(min_abs=10.0), required=True,
              help="Latitude: 36.5, -33.9, 36N, 36°30'N, 36 30.0 S (|lat| ≥ 10°).")
@click.option("--wind", type=WIND, help="Wind speed U10 at 10 m (m/s; see --wind-unit); required "
              "unless --forecast gives it.")
@WIND_UNIT
@click.option("--wind-from", type=DIRECTION, help="Direction the wind blows FROM, degrees true; gives the set.")
@click.option("--wave-height", type=HEIGHT, help="Wave height h, m: with --wave-period eq. 15, alone eq. 16.")
@click.option("--wave-period", type=PERIOD,
              help="Wave period T, s (deep-water wavelength gT²/2π); alone, with --depth, the "
                   "wavelength of the wave current's decay below the surface.")
@click.option("--wave-current", type=WAVE_CURRENT,
              help="Wave current given directly, kn (takes precedence over height and period).")
@click.option("--depth", type=DEPTHS,
              help="Depths of an object in the water column, m, e.g. 0,5,10,20,50: prints the "
                   "profile (Ekman by eq. 3, wave by exp(-4π|Z|/λ), λ from --wave-period, else "
                   "that of a fully developed sea for the wind, flagged).")
@click.option("--deflection", type=DEFLECTION,
              help="Deflection γ of the Ekman current from downwind, degrees (default: Fig. 1 by latitude).")
@click.option("--forecast", "forecasts", multiple=True, type=click.Path(dir_okay=False),
              metavar="FILE", help="Forecast fields (GRIB 1/2, NetCDF; repeat for several files): "
              "wind, waves and surface current at --lat/--lon at --time; --wind and the other "
              "values are used only where the forecast has none. Needs the extra: pip install "
              "'windcur[forecast]'.")
@click.option("--lon", "lon", type=Longitude(), help="Longitude, with --forecast: -64.5, 64°30'W, "
              "295.5.")
@click.option("--time", "when", type=IsoTime(), help="Time, with --forecast: ISO 8601 with a zone.")
@output_options(FORMATS)
def current(lat, wind, wind_unit, wind_from, wave_height, wave_period, wave_current, depth,
            deflection, forecasts, lon, when, form, output):
    """The wind current at one place: Ekman, wave and summed parts, and the handbook rule.

    With --forecast the wind, waves and background current come from the forecast at that
    place and time (waves as docs/method.md §7a: the wind sea when the file has it, eq. 15 with
    Hs/√2, the wave current along the waves' direction).

    Example: windcur current --lat 30N --wind 20 --wind-from 45
    """
    from windcur.model import wind_current
    from windcur.report.records import current_record, write_current

    if not forecasts and (lon is not None or when is not None):
        raise click.UsageError("--lon and --time go with --forecast: the place and time to read "
                               "it at")
    if forecasts and (lon is None or when is None):
        raise click.UsageError("--forecast needs --lon and --time (with --lat): where and when "
                               "to read it")
    if not forecasts and wind is None:
        raise click.UsageError("Missing option '--wind' (or give --forecast with --lon and "
                               "--time).")
    u10 = wind_ms(wind, wind_unit)
    # a period alone gives the wavelength with which the calibration decays below the surface
    period_for_depth = wave_period is not None and wave_height is None and wave_current is None
    if period_for_depth and not depth:
        raise click.UsageError("--wave-period needs --wave-height: eq. 15 takes both (the height "
                               "alone gives eq. 16), or --depth, below which a period alone gives "
                               "the wavelength of the wave current's decay")
    check_waves(wave_height, None if period_for_depth else wave_period)
    kw = {"wind_from_deg": wind_from, "wave_height_m": wave_height, "wave_period_s": wave_period,
          "wave_current_kn": wave_current, "deflection_deg": deflection}
    sampled = None
    if forecasts:
        sampled = _from_forecast(list(forecasts), lat, lon, when, u10, kw)
        u10 = sampled["wind_speed_ms"]
        kw.update(sampled["kw"])
    surface = wind_current(lat, u10, **kw)
    profile = wind_current(lat, u10, depth_m=depth, **kw) if depth else None
    query = {"latitude_deg": lat, "wave_height_m": kw["wave_height_m"],
             "wave_period_s": kw["wave_period_s"], "depths_m": depth}
    if sampled is not None:
        surface = _with_flags(surface, sampled["flags"])
    rec, extra = current_record(query, surface, profile)
    if sampled is not None:
        rec["forecast"] = _forecast_record(sampled, surface)
        if kw.get("wave_from_deg") is not None and kw.get("wind_from_deg") is not None:
            from windcur.model import wave_angle

            extra["wave_angle_deg"] = wave_angle(kw["wave_from_deg"], kw["wind_from_deg"])
    warn_beyond_paper(u10)
    form = resolve_format(form, output, FORMATS)
    warn((sampled or {}).get("warnings", []))
    with sink(output) as stream:
        write_current(rec, stream, form, extra)
        if sampled is not None and form == "table":
            stream.write(_forecast_line(rec["forecast"]) + "\n")


def _from_forecast(paths, lat, lon, when, u10, kw):
    """The conditions at (lat, lon) at ``when`` from the forecast, over the values given (used
    where the forecast has no data, with a warning saying why)."""
    import numpy as np

    from windcur.conditions import beyond_limits
    from windcur.errors import InputError
    from windcur.forecast import NoData, position_text, time_text
    from windcur.io.forecast import read_forecast
    from windcur.model import PEAK_PERIOD, TOTAL_SEA

    t = when.timestamp()
    fc = read_forecast(paths, bbox=(lon, lat, lon, lat), times=(t, t))
    if fc.members is not None:
        members = np.asarray(fc.members)
        fc = fc.select_member(0 if (members == 0).any() else int(members.min()))
    s = fc.sample(lat, lon, t)
    where = f"{position_text(lat, lon)} on {time_text(t)}"
    out = {"files": list(fc.sources), "time": time_text(t), "sample": s, "kw": {},
           "warnings": list(fc.warnings), "flags": 0, "sources": {}}

    def got(group):
        return int(s.no_data[group]) == NoData.OK

    if got("wind"):
        out["wind_speed_ms"] = float(s.wind_speed_ms)
        out["kw"]["wind_from_deg"] = float(s.wind_from_deg)
        out["sources"]["wind"] = "forecast"
    elif u10 is not None:
        out["wind_speed_ms"] = u10
        out["sources"]["wind"] = "command-line"
        out["warnings"].append(f"{where}: {s.why('wind', s.no_data['wind'])}: --wind used")
    else:
        raise InputError(", ".join(fc.sources), message=(
            f"has no wind at {where}: {s.why('wind', s.no_data['wind'])} (the forecast covers "
            f"{fc.area_text()}, {fc.range_text()}): expected a place and time inside it, or "
            "--wind"))
    if got("wave_height") and kw["wave_height_m"] is None and kw["wave_current_kn"] is None:
        period = float(s.wave_period_s) if got("wave_period") else None
        direction = float(s.wave_from_deg) if got("wave_direction") else None
        out["kw"].update(wave_height_m=float(s.wave_height_m), wave_period_s=period,
                         wave_from_deg=direction, hs_equivalent=True)
        out["sources"]["waves"] = "forecast"
        if s.wave_sea == "total-sea" or (period is not None and s.wave_period_sea ==
                                         "total-sea"):
            out["flags"] |= TOTAL_SEA
        if period is not None and s.wave_period_kind == "peak":
            out["flags"] |= PEAK_PERIOD
    elif fc.has_waves and not got("wave_height"):
        out["warnings"].append(f"{where}: {s.why('wave_height', s.no_data['wave_height'])}: "
                               "no waves from the forecast")
    if got("current"):
        out["current_set_deg"] = float(s.current_set_deg)
        out["current_drift_kn"] = float(s.current_drift_kn)
    values = {"wind_speed_ms": out.get("wind_speed_ms"), **out["kw"],
              "current_drift_kn": out.get("current_drift_kn")}
    values = {f: np.nan if v is None else v for f, v in values.items()}
    waves = out["sources"].get("waves") == "forecast"
    used = {"wind_speed_ms": out["sources"]["wind"] == "forecast", "wave_height_m": waves,
            "wave_period_s": waves, "current_drift_kn": got("current")}
    bad = beyond_limits(values, used)
    if bad is not None:
        f, what, unit, limit, _ = bad
        raise InputError(", ".join(fc.sources), field=f, message=(
            f"at {where}: the forecast's {what} is {values[f]:.6g} {unit}: expected "
            f"{limit.expected}"))
    return out


def _with_flags(surface, bits):
    """The result with the forecast's §7a flags added."""
    from dataclasses import replace

    return replace(surface, flag_bits=surface.flag_bits | bits) if bits else surface


def _forecast_record(sampled, surface):
    """What the forecast gave, and the total with its background current."""
    import numpy as np

    from windcur.report.numbers import num

    s = sampled["sample"]
    rec = {"files": sampled["files"], "time": sampled["time"], "sources": sampled["sources"],
           "wind_speed_ms": num(s.wind_speed_ms, 3), "wind_from_deg": num(s.wind_from_deg, 2),
           "wave_height_m": num(s.wave_height_m, 3), "wave_period_s": num(s.wave_period_s, 3),
           "wave_from_deg": num(s.wave_from_deg, 2), "wave_sea": s.wave_sea,
           "wave_period_kind": s.wave_period_kind,
           "current_set_deg": num(sampled.get("current_set_deg"), 2),
           "current_drift_kn": num(sampled.get("current_drift_kn"), 4)}
    drift = sampled.get("current_drift_kn")
    if drift is not None and np.isfinite(surface.set_deg):
        a, b = np.radians(float(surface.set_deg)), np.radians(sampled["current_set_deg"])
        east = float(surface.speed_kn) * np.sin(a) + drift * np.sin(b)
        north = float(surface.speed_kn) * np.cos(a) + drift * np.cos(b)
        rec["total_set_deg"] = num(np.degrees(np.arctan2(east, north)) % 360.0, 2)
        rec["total_drift_kn"] = num(np.hypot(east, north), 4)
    return rec


def _forecast_line(f):
    """One line under the table: what the forecast gave."""
    parts = [f"Forecast at {f['time']}:"]
    if f["sources"].get("wind") == "forecast":
        parts.append(f"wind {f['wind_speed_ms']:.1f} m/s from {f['wind_from_deg']:.0f}°")
    if f["sources"].get("waves") == "forecast":
        wave = f"waves {f['wave_height_m']:.2f} m"
        if f["wave_period_s"] is not None:
            wave += f" {f['wave_period_s']:.1f} s ({f['wave_period_kind']} period)"
        if f["wave_from_deg"] is not None:
            wave += f" from {f['wave_from_deg']:.0f}°"
        parts.append(f"{wave}, {f['wave_sea']}")
    if f["current_drift_kn"] is not None:
        parts.append(f"current {f['current_drift_kn']:.2f} kn to {f['current_set_deg']:.0f}°; "
                     f"total {f.get('total_drift_kn', 0.0):.2f} kn to "
                     f"{f.get('total_set_deg', 0.0):.0f}°")
    return " ".join(parts[:1]) + " " + "; ".join(parts[1:])
