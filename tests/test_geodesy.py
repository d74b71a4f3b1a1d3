"""Legs and segments (windcur.geodesy) against pyproj and published geodesic distances.

Tolerances: against pyproj's own ``Geod.inv`` / ``Geod.fwd`` (the same Karney algorithm, so
agreement to rounding: 1e-9 relative, 1e-9 degree); against a published figure, half a unit in
the last digit it is printed with.
"""

import csv
import math
from pathlib import Path

import numpy as np
import pytest
from pyproj import Geod

from windcur import geodesy

GEOD = Geod(ellps="WGS84")
NM = 1852.0  # metres per international nautical mile (by definition)
SAMPLES = Path(__file__).resolve().parent.parent / "sample_routes"


def read_latlon(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    return np.array([float(r["lat"]) for r in rows]), np.array([float(r["lon"]) for r in rows])


def angdiff(a, b):
    """a - b folded into [-180, 180)."""
    return (np.asarray(a) - np.asarray(b) + 180.0) % 360.0 - 180.0


# --- legs against pyproj ------------------------------------------------------------------


@pytest.mark.parametrize("name", ["gibraltar-anegada.csv", "cape-town-fremantle.csv",
                                  "auckland-nukualofa.csv"])
def test_legs_equal_pyproj_inv(name):
    lat, lon = read_latlon(SAMPLES / name)
    az, dist_nm = geodesy.legs(lat, lon)
    az12, _, dist_m = GEOD.inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
    np.testing.assert_allclose(dist_nm, np.asarray(dist_m) / NM, rtol=1e-9, atol=0)
    np.testing.assert_allclose(angdiff(az, az12), 0.0, atol=1e-9)
    assert ((az >= 0.0) & (az < 360.0)).all()


def test_legs_shapes():
    """Two waypoints give one leg; n waypoints n - 1; numbers agree between the calls."""
    lat, lon = read_latlon(SAMPLES / "gibraltar-anegada.csv")
    az_all, d_all = geodesy.legs(lat, lon)
    assert az_all.shape == d_all.shape == (len(lat) - 1,)
    for i in range(len(lat) - 1):
        az, d = geodesy.legs(lat[i:i + 2], lon[i:i + 2])
        assert az.shape == d.shape == (1,)
        assert d[0] == pytest.approx(d_all[i], rel=1e-12)
        assert az[0] == pytest.approx(az_all[i], abs=1e-9)


# --- published distances ------------------------------------------------------------------


def test_wellington_salamanca_geographiclib():
    # GeographicLib documentation, the Geodesic.Inverse example (Python, JavaScript, C++ docs):
    # Wellington, NZ (41.32S, 174.81E) to Salamanca, Spain (40.96N, 5.50W) on WGS84:
    # "The distance is 19959679.267 m." (azi1 = 161.06766998616 deg in the Python docs).
    az, d_nm = geodesy.legs([-41.32, 40.96], [174.81, -5.50])
    assert d_nm[0] * NM == pytest.approx(19959679.267, abs=5e-4)
    assert az[0] == pytest.approx(161.06766998616, abs=1e-9)


def test_jfk_heathrow_geographiclib():
    # GeographicLib example-Geodesic-small.cpp: JFK (40.6N, 73.8W) to LHR (51.6N, 0.5W),
    # printed "5551.76 km" (cout, 6 significant digits): half a unit is 5 m.
    _, d_nm = geodesy.legs([40.6, 51.6], [-73.8, -0.5])
    assert d_nm[0] * NM / 1000.0 == pytest.approx(5551.76, abs=0.005)


@pytest.mark.parametrize("lat, km", [(0.0, 110.574), (45.0, 111.132)])
def test_degree_of_latitude(lat, km):
    # Length of 1 degree of latitude on WGS84 (the standard table of meridian arc per degree,
    # e.g. Wikipedia "Latitude", after Torge & Müller, Geodesy): 110.574 km at the equator
    # (59.71 nm), 111.132 km at 45 deg; printed to the metre, so 0.5 m. The 1-degree arc centred
    # on the latitude differs from the table's M(phi) pi/180 by far less than that.
    az, d_nm = geodesy.legs([lat - 0.5, lat + 0.5], [10.0, 10.0])
    assert d_nm[0] * NM / 1000.0 == pytest.approx(km, abs=5e-4)
    assert az[0] == pytest.approx(0.0, abs=1e-9)


def test_degree_of_longitude_on_the_equator():
    # The equator is a geodesic for arcs shorter than (1 - f) 180 deg: 1 degree of it is
    # a pi / 180 with the WGS84 semi-major axis a = 6378137 m (exact by definition, NIMA TR8350.2)
    # = 111319.490793 m = 60.107716 nm.
    az, d_nm = geodesy.legs([0.0, 0.0], [10.0, 11.0])
    assert d_nm[0] * NM == pytest.approx(6378137.0 * math.pi / 180.0, abs=1e-6)
    assert d_nm[0] == pytest.approx(60.107716, abs=5e-7)
    assert az[0] == pytest.approx(90.0, abs=1e-9)


# --- the antimeridian ---------------------------------------------------------------------


@pytest.mark.parametrize("lon1, lon2", [(179.5, -179.5), (179.5, 180.5), (-180.5, -179.5)])
def test_leg_across_the_antimeridian_is_one_degree(lon1, lon2):
    # 179.5E to 179.5W on the equator: 1 degree east (60.107716 nm, as above), not 359 west
    az, d_nm = geodesy.legs([0.0, 0.0], [lon1, lon2])
    assert d_nm[0] == pytest.approx(60.107716, abs=5e-7)
    assert az[0] == pytest.approx(90.0, abs=1e-9)
    az, d_nm = geodesy.legs([0.0, 0.0], [lon2, lon1])
    assert d_nm[0] == pytest.approx(60.107716, abs=5e-7)
    assert az[0] == pytest.approx(270.0, abs=1e-9)


def test_auckland_0_360_equals_minus180_180():
    """sample_routes/auckland-nukualofa.csv is written in 0..360 longitudes (to 184.80E)."""
    lat, lon360 = read_latlon(SAMPLES / "auckland-nukualofa.csv")
    assert lon360.max() > 180.0
    lon180 = (lon360 + 180.0) % 360.0 - 180.0
    a1, d1 = geodesy.legs(lat, lon360)
    a2, d2 = geodesy.legs(lat, lon180)
    np.testing.assert_allclose(d1, d2, rtol=1e-12)
    np.testing.assert_allclose(angdiff(a1, a2), 0.0, atol=1e-9)
    # the whole route is about 1097 nm (sample_routes/README.md), no leg is near 180 deg long
    assert d1.sum() == pytest.approx(1097.1, abs=0.05)
    assert d1.max() < 600.0
    s1 = geodesy.split(lat, lon360, 60.0)
    s2 = geodesy.split(lat, lon180, 60.0)
    np.testing.assert_array_equal(s1.leg, s2.leg)
    np.testing.assert_allclose(s1.distance_nm, s2.distance_nm, rtol=1e-12)
    np.testing.assert_allclose(s1.mid_lat_deg, s2.mid_lat_deg, atol=1e-9)
    np.testing.assert_allclose(angdiff(s1.mid_lon_deg, s2.mid_lon_deg), 0.0, atol=1e-9)
    np.testing.assert_allclose(angdiff(s1.course_deg, s2.course_deg), 0.0, atol=1e-9)
    for s in (s1, s2):
        assert ((s.mid_lon_deg >= -180.0) & (s.mid_lon_deg <= 180.0)).all()


# --- splitting ----------------------------------------------------------------------------


def _endpoint(lat, lon, az, metres):
    lon2, lat2, _ = GEOD.fwd(lon, lat, az, metres)
    return lat2, lon2


@pytest.mark.parametrize("length_nm, max_leg, count", [
    (59.9, 60.0, 1), (60.0, 60.0, 1), (60.5, 60.0, 2), (120.0, 60.0, 2), (120.001, 60.0, 3),
    (1000.0, 60.0, 17), (1000.0, 100.0, 10), (1000.0, 1000.0, 1), (5.0, 60.0, 1),
])
def test_split_count_is_ceil(length_nm, max_leg, count):
    # the fewest equal segments no longer than max_leg: ceil(length / max_leg)
    lat2, lon2 = _endpoint(33.0, -20.0, 250.0, length_nm * NM)
    s = geodesy.split([33.0, lat2], [-20.0, lon2], max_leg)
    assert len(s.leg) == count
    np.testing.assert_array_equal(s.segment, np.arange(1, count + 1))
    np.testing.assert_array_equal(s.count, count)
    np.testing.assert_allclose(s.distance_nm, length_nm / count, rtol=1e-9)
    assert (s.distance_nm <= max_leg * (1 + 1e-12)).all()
    assert s.leg_distance_nm[0] == pytest.approx(length_nm, rel=1e-9)


@pytest.mark.parametrize("name, max_leg", [("gibraltar-anegada.csv", 60.0),
                                           ("cape-town-fremantle.csv", 100.0),
                                           ("auckland-nukualofa.csv", 25.0)])
def test_split_midpoints_lie_on_the_geodesic(name, max_leg):
    lat, lon = read_latlon(SAMPLES / name)
    s = geodesy.split(lat, lon, max_leg)
    az12, _, leg_m = GEOD.inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
    az12, leg_m = np.asarray(az12), np.asarray(leg_m)
    count = np.ceil(leg_m / NM / max_leg).astype(int)
    np.testing.assert_array_equal(np.bincount(s.leg, minlength=len(leg_m)), count)
    np.testing.assert_allclose(s.leg_distance_nm, leg_m / NM, rtol=1e-9)
    # equal segments that add up to the leg
    np.testing.assert_allclose(np.bincount(s.leg, weights=s.distance_nm), leg_m / NM, rtol=1e-9)
    np.testing.assert_allclose(s.distance_nm, (leg_m / count / NM)[s.leg], rtol=1e-9)
    # segment k (1-based) of n: its midpoint is (k - 1/2) L / n along the geodesic from the start,
    # i.e. seen from the leg's start in the leg's initial azimuth at that distance
    i = s.leg
    az_s, _, d_s = GEOD.inv(lon[:-1][i], lat[:-1][i], s.mid_lon_deg, s.mid_lat_deg)
    np.testing.assert_allclose(np.asarray(d_s), (s.segment - 0.5) * leg_m[i] / count[i], rtol=1e-9)
    np.testing.assert_allclose(angdiff(az_s, az12[i]), 0.0, atol=1e-7)
    # and the rest of the leg runs on from it: distances add up, the course at the midpoint is
    # the geodesic azimuth there, toward the leg's end
    az_e, _, d_e = GEOD.inv(s.mid_lon_deg, s.mid_lat_deg, lon[1:][i], lat[1:][i])
    np.testing.assert_allclose(np.asarray(d_s) + np.asarray(d_e), leg_m[i], rtol=1e-9)
    np.testing.assert_allclose(angdiff(s.course_deg, az_e), 0.0, atol=1e-7)
    assert ((s.course_deg >= 0.0) & (s.course_deg < 360.0)).all()


def test_course_changes_along_a_long_leg():
    # a great-circle leg from 35N 10W to 20N 60W: the azimuth turns along it; each segment's
    # course is the azimuth at its own midpoint, not the leg's initial one
    s = geodesy.split([35.0, 20.0], [-10.0, -60.0], 60.0)
    az0, _, _ = GEOD.inv(-10.0, 35.0, -60.0, 20.0)
    assert abs(angdiff(s.course_deg[0], az0)) < 1.0
    assert abs(angdiff(s.course_deg[-1], s.course_deg[0])) > 10.0
    assert np.all(np.diff(s.course_deg) < 0)  # turning steadily to port, heading SW then W


def test_split_without_splitting_keeps_legs():
    lat = [50.0, 50.1, 50.3, 50.2]
    lon = [-1.0, -1.1, -1.0, -0.8]
    s = geodesy.split(lat, lon, 60.0)
    np.testing.assert_array_equal(s.leg, [0, 1, 2])
    np.testing.assert_array_equal(s.segment, [1, 1, 1])
    _, d_nm = geodesy.legs(lat, lon)
    np.testing.assert_allclose(s.distance_nm, d_nm, rtol=1e-12)
