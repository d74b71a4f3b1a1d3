"""Reading routes: CSV, GPX 1.1 (as OpenCPN writes it) and GeoJSON, into plain arrays.

A route is waypoints in order (lat, lon in degrees, names), optionally a planned speed and, in a
CSV, condition columns per waypoint for the leg that starts there. Readers never compute; they
raise :class:`~windcur.errors.InputError` naming the file, the line or element, the field, the
value and what was expected, and collect warnings (skipped duplicates, unknown columns).
"""

from __future__ import annotations

import json
import math
import os
from array import array
from dataclasses import dataclass, field

import numpy as np

from windcur.errors import InputError, ValueProblem
from windcur.inputs import CONDITION_FIELDS, condition, csv_records, decode, read_bytes
from windcur.positions import parse_angle

ROUTE_EXTENSIONS = {".csv": "csv", ".txt": "csv", ".gpx": "gpx", ".geojson": "geojson", ".json": "geojson"}
FORMATS = ("csv", "gpx", "geojson")

_LAT_NAMES = ("lat", "latitude", "lat_deg")
_LON_NAMES = ("lon", "long", "lng", "longitude", "lon_deg")
_NAME_NAMES = ("name", "waypoint", "wpt", "id")


@dataclass
class Route:
    """Waypoints of one route, as read."""

    source: str  #: file path (or <stdin>) for messages
    name: str  #: the route's name in output
    lat: np.ndarray  #: [deg]
    lon: np.ndarray  #: [deg, -180..180)
    names: list  #: waypoint names
    where: list | None = None  #: per waypoint, its line or element in the source, for messages
    speed_kn: float | None = None  #: planned speed from the file (OpenCPN), [kn]
    conditions: dict = field(default_factory=dict)  #: column -> per-waypoint array, NaN = empty
    warnings: list = field(default_factory=list)

    @property
    def legs(self) -> int:
        return len(self.lat) - 1


def detect_format(path, text: str) -> str:
    """csv, gpx or geojson, from the extension, else from the first non-blank character."""
    if path != "-":
        ext = os.path.splitext(str(path))[1].lower()
        if ext in ROUTE_EXTENSIONS:
            return ROUTE_EXTENSIONS[ext]
    head = text.lstrip()[:1]
    if head == "<":
        return "gpx"
    if head in ("{", "["):
        return "geojson"
    return "csv"


def read_routes(path, input_format=None) -> list[Route]:
    """Every route in the file at ``path`` (``"-"``: stdin). GPX and GeoJSON may hold several."""
    data, label = read_bytes(path)
    text = decode(data, label)
    if not text.strip():
        raise InputError(label, expected="is empty: expected a route (CSV with lat,lon; GPX; GeoJSON)")
    form = input_format or detect_format(path, text)
    base = label if path == "-" else str(path)
    if form == "csv":
        routes = [read_csv(text, label, base)]
    elif form == "gpx":
        routes = read_gpx(text, label, base)
    else:
        routes = read_geojson(text, label, base)
    return routes


# --- CSV ---------------------------------------------------------------------------------


def _column(header, names):
    for i, h in enumerate(header):
        if h in names:
            return i
    return None


def read_csv(text: str, label: str, name: str) -> Route:
    """A CSV route: a header with ``lat`` and ``lon`` (optional ``name`` and condition columns)."""
    records = csv_records(text)
    try:
        first = next(records, None)
        if first is None:
            raise InputError(label, expected="has no CSV rows: expected a header with lat and lon")
        hline, raw = first
        header = [h.strip().lower() for h in raw]
        ilat, ilon, iname = _column(header, _LAT_NAMES), _column(header, _LON_NAMES), _column(header, _NAME_NAMES)
        if ilat is None or ilon is None:
            missing = "lat" if ilat is None else "lon"
            raise InputError(label, hline, message=f"the header {','.join(raw)[:60]!r} has no '{missing}' "
                                                   "column: expected a header with lat and lon (and optional name)")
        warnings = []
        conds = {}
        for i, h in enumerate(header):
            if h in CONDITION_FIELDS:
                conds[i] = h
            elif i not in (ilat, ilon, iname):
                warnings.append(f"{label}:{hline}: unknown column {raw[i].strip()!r} ignored")
        ncol = len(header)
        lats, lons, lines = array("d"), array("d"), array("l")
        names = []
        cvals = {i: array("d") for i in conds}
        for line, row in records:
            if len(row) != ncol:
                raise InputError(label, line, message=f"row has {len(row)} fields, the header has {ncol}: "
                                                      "expected one value per column")
            lats.append(_angle(row[ilat], "lat", label, line, header[ilat]))
            lons.append(_angle(row[ilon], "lon", label, line, header[ilon]))
            names.append(row[iname].strip() if iname is not None else "")
            lines.append(line)
            for i, f in conds.items():
                cvals[i].append(condition(row[i], label, line, f))
    except ValueError as e:
        if isinstance(e, ValueProblem):
            raise
        raise InputError(label, message=f"is not valid CSV: {e}") from None
    lat = np.frombuffer(lats, dtype=float) if lats else np.empty(0)
    lon = np.frombuffer(lons, dtype=float) if lons else np.empty(0)
    where = np.frombuffer(lines, dtype=np.int_) if lines else np.empty(0, dtype=np.int_)
    if len(lat) == 0:
        raise InputError(label, expected="has a header but no waypoints: expected at least 2")
    _check_ranges(lat, lon, label, where, header[ilat], header[ilon], [lats, lons])
    conditions = {f: np.frombuffer(cvals[i], dtype=float) for i, f in conds.items()}
    route = Route(label, name, lat, normalize_longitudes(lon), names, where, None, conditions, warnings)
    return _finish(route)


def _angle(text, kind, label, line, field):
    try:
        return float(text)  # fast path; range and finiteness are checked over the array
    except ValueError:
        pass
    try:
        return parse_angle(text.strip(), kind)
    except ValueProblem as e:
        raise InputError(label, line, field, text.strip(), e.expected) from None


def _check_ranges(lat, lon, label, where, lat_field, lon_field, raw):
    """Vectorised checks of every latitude and longitude; the first bad one is reported."""
    for values, fieldname, lo, hi, kind in ((lat, lat_field, -90.0, 90.0, "lat"),
                                              (lon, lon_field, -180.0, 360.0, "lon")):
        bad = ~np.isfinite(values) | (values < lo) | (values > hi)
        if bad.any():
            i = int(np.argmax(bad))
            v = values[i]
            text = "is not a finite number" if not math.isfinite(v) else f"is out of range [{lo:g}, {hi:g}]"
            shown = repr(v) if not math.isfinite(v) else f"{v:g}"
            raise InputError(label, where[i], fieldname, message=f"'{shown}' {text}")


def normalize_longitudes(lon):
    """Longitudes folded into [-180, 180) (values written 0..360 are accepted)."""
    lon = np.asarray(lon, dtype=float)
    out = lon.copy()
    wrap = (lon < -180.0) | (lon >= 180.0)
    if wrap.any():
        out[wrap] = np.mod(lon[wrap] + 180.0, 360.0) - 180.0
    return out


def _finish(route: Route) -> Route:
    """Drop consecutive duplicate waypoints (with a warning) and require at least two."""
    lat, lon = route.lat, route.lon
    if len(lat) >= 2:
        dup = np.zeros(len(lat), dtype=bool)
        dup[1:] = (lat[1:] == lat[:-1]) & (lon[1:] == lon[:-1])
        if dup.any():
            keep = ~dup
            for i in np.flatnonzero(dup)[:20]:
                name = route.names[i] or f"waypoint {i + 1}"
                route.warnings.append(f"{_where(route, i)}: waypoint {name!r} repeats the one before "
                                      "it: skipped")
            if dup.sum() > 20:
                route.warnings.append(f"{route.source}: {int(dup.sum()) - 20} more duplicate waypoints skipped")
            route.lat, route.lon = lat[keep], lon[keep]
            route.names = [n for n, k in zip(route.names, keep) if k]
            if route.where is not None:
                route.where = [w for w, k in zip(route.where, keep) if k] if isinstance(route.where, list) \
                    else route.where[keep]
            route.conditions = {f: v[keep] for f, v in route.conditions.items()}
    n = len(route.lat)
    if n < 2:
        raise InputError(route.source, expected=f"has {n} distinct waypoint{'s' if n != 1 else ''}: "
                                                "expected at least 2 to make a leg")
    route.names = [nm or f"WP{i + 1}" for i, nm in enumerate(route.names)]
    return route


def _where(route, i):
    if route.where is None:
        return route.source
    w = route.where[i]
    return f"{route.source}:{w}"


# --- GPX ---------------------------------------------------------------------------------


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _child(el, name):
    for c in el:
        if _local(c.tag) == name:
            return c
    return None


def _text(el, name):
    c = _child(el, name)
    return c.text.strip() if c is not None and c.text else None


def read_gpx(text: str, label: str, name: str) -> list[Route]:
    """GPX 1.0/1.1: each ``<rte>`` is a route (OpenCPN's ``opencpn:planned_speed`` is taken as
    its speed); with no route, the ``<wpt>`` waypoints in order; with neither, a track.

    Parsed with defusedxml: entity declarations (the "billion laughs" bomb) and external
    references are refused before anything is expanded.
    """
    from xml.etree.ElementTree import ParseError

    import defusedxml.ElementTree as DET
    from defusedxml import DefusedXmlException

    try:
        root = DET.fromstring(text)
    except DefusedXmlException as e:
        raise InputError(label, message=f"refused: the GPX declares XML entities or external references "
                                        f"({type(e).__name__}): expected plain GPX") from None
    except ParseError as e:
        line = e.position[0] if getattr(e, "position", None) else None
        raise InputError(label, line, message=f"is not well-formed XML ({_parse_msg(e)}): expected GPX") from None
    if _local(root.tag) != "gpx":
        raise InputError(label, message=f"has root element <{_local(root.tag)}>: expected <gpx>")
    routes = []
    rtes = [c for c in root if _local(c.tag) == "rte"]
    for r_i, rte in enumerate(rtes, 1):
        rname = _text(rte, "name")
        points = [c for c in rte if _local(c.tag) == "rtept"]
        speed = None
        ext = _child(rte, "extensions")
        if ext is not None:
            ps = _text(ext, "planned_speed")
            if ps is not None:
                try:
                    speed = float(ps)
                except ValueError:
                    speed = math.nan
                if not (math.isfinite(speed) and speed > 0):
                    raise InputError(label, f"rte {r_i}", "opencpn:planned_speed", ps,
                                     "is not a speed > 0 kn")
        full = name if len(rtes) == 1 else f"{name}#{rname or r_i}"
        routes.append(_gpx_points(points, "rtept", label, full, speed))
    if not routes:
        wpts = [c for c in root if _local(c.tag) == "wpt"]
        if wpts:
            routes.append(_gpx_points(wpts, "wpt", label, name, None))
    if not routes:
        trkpts = [p for trk in root if _local(trk.tag) == "trk"
                  for seg in trk if _local(seg.tag) == "trkseg"
                  for p in seg if _local(p.tag) == "trkpt"]
        if trkpts:
            routes.append(_gpx_points(trkpts, "trkpt", label, name, None))
    if not routes:
        raise InputError(label, expected="has no <rte>, <wpt> or <trk> points: expected a GPX route")
    return routes


def _parse_msg(e):
    msg = str(e)
    return msg.split(":")[0] if ":" in msg else msg


def _gpx_points(points, tag, label, name, speed):
    lats, lons, names, where = [], [], [], []
    for i, p in enumerate(points, 1):
        el = f"{tag} {i}"
        for attr, kind, out in (("lat", "lat", lats), ("lon", "lon", lons)):
            v = p.get(attr)
            if v is None:
                raise InputError(label, el, attr, message="is missing: expected lat and lon attributes")
            try:
                x = float(v)
            except ValueError:
                raise InputError(label, el, attr, v, "is not a number: expected decimal degrees") from None
            out.append(x)
        names.append(_text(p, "name") or "")
        where.append(el)
    lat, lon = np.asarray(lats, dtype=float), np.asarray(lons, dtype=float)
    if len(lat):
        _check_ranges(lat, lon, label, where, "lat", "lon", None)
    route = Route(label, name, lat, normalize_longitudes(lon), names, where, speed)
    return _finish(route)


# --- GeoJSON -----------------------------------------------------------------------------


def read_geojson(text: str, label: str, name: str) -> list[Route]:
    """A LineString, a Feature holding one, or a FeatureCollection (each LineString feature a
    route; with none, the Point features in order as waypoints)."""
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(label, e.lineno, message=f"is not valid JSON ({e.msg}): expected GeoJSON") from None
    except RecursionError:
        raise InputError(label, message="is nested too deeply: expected GeoJSON") from None
    if not isinstance(doc, dict):
        raise InputError(label, message=f"is a JSON {type(doc).__name__}: expected a GeoJSON object")
    kind = doc.get("type")
    if kind == "FeatureCollection":
        feats = doc.get("features")
        if not isinstance(feats, list):
            raise InputError(label, "features", message="is not a list: expected GeoJSON features")
        lines = [(i, f) for i, f in enumerate(feats) if _geom_type(f) == "LineString"]
        if lines:
            return [_linestring(f["geometry"], label, f"features[{i}].geometry",
                                name if len(lines) == 1 else f"{name}#{_prop_name(f) or i}")
                    for i, f in lines]
        points = [(i, f) for i, f in enumerate(feats) if _geom_type(f) == "Point"]
        if points:
            return [_points(points, label, name)]
        kinds = sorted({str(_geom_type(f)) for f in feats}) or ["nothing"]
        raise InputError(label, "features", message=f"hold {', '.join(kinds)}: expected LineString "
                                                    "features (a route) or Point features (waypoints)")
    if kind == "Feature":
        g = doc.get("geometry")
        gt = g.get("type") if isinstance(g, dict) else None
        if gt != "LineString":
            raise InputError(label, "geometry", "type", str(gt), "is not a route: expected a LineString")
        return [_linestring(g, label, "geometry", _prop_name(doc) and f"{name}" or name)]
    if kind == "LineString":
        return [_linestring(doc, label, "", name)]
    raise InputError(label, None, "type", str(kind),
                     "is not a route: expected a LineString, a Feature or a FeatureCollection")


def _geom_type(f):
    if isinstance(f, dict) and isinstance(f.get("geometry"), dict):
        return f["geometry"].get("type")
    return None


def _prop_name(f):
    p = f.get("properties") if isinstance(f, dict) else None
    return p.get("name") if isinstance(p, dict) and isinstance(p.get("name"), str) else None


def _position(c, label, where):
    if not (isinstance(c, list) and len(c) >= 2):
        raise InputError(label, where, message=f"{json.dumps(c)[:40]} is not a position: expected [lon, lat]")
    lon, lat = c[0], c[1]
    for v, fname in ((lon, "lon"), (lat, "lat")):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise InputError(label, where, fname, json.dumps(v)[:40], "is not a number: expected decimal degrees")
    return float(lat), float(lon)


def _linestring(g, label, path, name):
    coords = g.get("coordinates")
    base = f"{path}.coordinates" if path else "coordinates"
    if not isinstance(coords, list):
        raise InputError(label, base, message="is missing or not a list: expected [[lon, lat], ...]")
    where = [f"{base}[{i}]" for i in range(len(coords))]
    pts = [_position(c, label, w) for c, w in zip(coords, where)]
    lat = np.asarray([p[0] for p in pts], dtype=float)
    lon = np.asarray([p[1] for p in pts], dtype=float)
    if len(lat):
        _check_ranges(lat, lon, label, where, "lat", "lon", None)
    return _finish(Route(label, name, lat, normalize_longitudes(lon), [""] * len(lat), where))


def _points(points, label, name):
    where, names, pts = [], [], []
    for i, f in points:
        w = f"features[{i}].geometry.coordinates"
        pts.append(_position(f["geometry"].get("coordinates"), label, w))
        names.append(_prop_name(f) or "")
        where.append(w)
    lat = np.asarray([p[0] for p in pts], dtype=float)
    lon = np.asarray([p[1] for p in pts], dtype=float)
    _check_ranges(lat, lon, label, where, "lat", "lon", None)
    return _finish(Route(label, name, lat, normalize_longitudes(lon), names, where))
