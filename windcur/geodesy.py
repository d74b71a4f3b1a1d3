"""Legs and segments on the WGS84 ellipsoid through pyproj's ``Geod`` (Karney's geodesics).

Everything is vectorised: one ``Geod.inv`` for all legs, one ``Geod.fwd`` for all segment
midpoints. Distances in nautical miles, azimuths in degrees true [0, 360).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from windcur.constants import METRES_PER_NM


@lru_cache(maxsize=1)
def wgs84():
    from pyproj import Geod

    return Geod(ellps="WGS84")


def _wrap360(a):
    a = np.mod(a, 360.0)
    return np.where(a >= 360.0, 0.0, a)


def legs(lat_deg, lon_deg):
    """Initial azimuth [deg true] and length [nm] of each leg between consecutive waypoints."""
    lat = np.asarray(lat_deg, dtype=float)
    lon = np.asarray(lon_deg, dtype=float)
    az12, _, dist_m = wgs84().inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
    return _wrap360(np.asarray(az12)), np.asarray(dist_m) / METRES_PER_NM


@dataclass(frozen=True)
class Segments:
    """Legs split into equal segments along the geodesic; one element per segment."""

    leg: np.ndarray  #: 0-based leg index
    segment: np.ndarray  #: 1-based segment number within its leg
    count: np.ndarray  #: number of segments of its leg
    distance_nm: np.ndarray  #: segment length [nm]
    mid_lat_deg: np.ndarray  #: midpoint latitude [deg]
    mid_lon_deg: np.ndarray  #: midpoint longitude [deg, -180..180)
    course_deg: np.ndarray  #: geodesic azimuth at the midpoint: the segment's track [deg true]
    leg_distance_nm: np.ndarray  #: length of each leg [nm] (one element per leg)


def split(lat_deg, lon_deg, max_leg_nm):
    """Split each leg longer than ``max_leg_nm`` into the fewest equal segments no longer than it.

    The current of a segment is evaluated at its midpoint, where its course is the geodesic
    azimuth (on a long leg the azimuth changes along the way; the midpoint's is the mean).
    """
    lat = np.asarray(lat_deg, dtype=float)
    lon = np.asarray(lon_deg, dtype=float)
    geod = wgs84()
    az12, _, dist_m = geod.inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
    az12 = np.asarray(az12)
    dist_m = np.asarray(dist_m)
    dist_nm = dist_m / METRES_PER_NM
    count = np.maximum(1, np.ceil(dist_nm / max_leg_nm - 1e-9)).astype(np.int64)
    if (count == 1).all():  # no leg to split: no index arrays to gather through
        leg = np.arange(len(dist_m))
        k = np.zeros(len(dist_m), dtype=np.int64)
        seg_m = dist_m
        mid_lon, mid_lat, back_az = geod.fwd(lon[:-1], lat[:-1], az12, 0.5 * dist_m)
    else:
        leg = np.repeat(np.arange(len(dist_m)), count)
        first = np.cumsum(count) - count
        k = np.arange(int(count.sum())) - np.repeat(first, count)
        seg_m = (dist_m / count)[leg]
        mid_lon, mid_lat, back_az = geod.fwd(lon[:-1][leg], lat[:-1][leg], az12[leg], (k + 0.5) * seg_m)
    course = _wrap360(np.asarray(back_az) + 180.0)
    return Segments(
        leg=leg,
        segment=k + 1,
        count=count[leg],
        distance_nm=seg_m / METRES_PER_NM,
        mid_lat_deg=np.asarray(mid_lat),
        mid_lon_deg=np.asarray(mid_lon),
        course_deg=course,
        leg_distance_nm=dist_nm,
    )
