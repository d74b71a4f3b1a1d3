"""The current triangle and the ETA error (windcur.navigation) against hand-worked triangles.

METHOD section 8: track course C, speed through the water Vs, set S, drift c;
    cross = c sin(S - C),  along = c cos(S - C),
    beta = asin(cross / Vs),  CTS = C - beta,  SOG = Vs cos(beta) + along = sqrt(Vs² - cross²) + along.
Every expected value below is worked by hand in the comment above it and hard-coded to 6 or 7
decimals; the tolerance is half a unit in the last digit written (TOL), not a recomputation.
"""

import math

import numpy as np
import pytest

from windcur.navigation import (
    along_cross,
    current_triangle,
    dr_offset,
    eta_error_following,
)

TOL = 5e-7  # half of the 6th decimal of the hard-coded figures


def one(tri):
    """Scalars of a one-element Triangle."""
    return (float(tri.cts_deg), float(tri.sog_kn), float(tri.crab_deg), bool(tri.feasible))


def test_following_current():
    # C 090, S 090, c 1, Vs 10: cross = 0, beta = 0 -> CTS 090; SOG = 10 + 1 = 11
    cts, sog, crab, ok = one(current_triangle(90.0, 10.0, 90.0, 1.0))
    assert ok
    assert cts == pytest.approx(90.0, abs=TOL)
    assert sog == pytest.approx(11.0, abs=TOL)
    assert crab == pytest.approx(0.0, abs=TOL)


def test_head_current():
    # C 090, S 270, c 1, Vs 10: cross = sin(180°) ≈ 0 -> CTS 090; SOG = 10 - 1 = 9
    cts, sog, _, ok = one(current_triangle(90.0, 10.0, 270.0, 1.0))
    assert ok
    assert cts == pytest.approx(90.0, abs=TOL)
    assert sog == pytest.approx(9.0, abs=TOL)


def test_beam_current_from_port():
    # C 090, S 180 (the water goes south: it comes from the north, the port side), c 2, Vs 10:
    # cross = 2 sin 90° = +2 (to starboard), along = 0
    # beta = asin(2/10) = asin(0.2) = 11.536959°, CTS = 90 - 11.536959 = 078.463041
    # SOG = sqrt(100 - 4) = sqrt(96) = 9.797959
    tri = current_triangle(90.0, 10.0, 180.0, 2.0)
    cts, sog, crab, ok = one(tri)
    assert ok
    assert crab == pytest.approx(11.536959, abs=TOL)
    assert cts == pytest.approx(78.463041, abs=TOL)
    assert sog == pytest.approx(9.797959, abs=TOL)
    assert float(tri.cross_kn) == pytest.approx(2.0, abs=TOL)
    assert float(tri.along_kn) == pytest.approx(0.0, abs=TOL)


def test_beam_current_from_starboard():
    # the mirror: S 000 on C 090, c 2: cross = 2 sin(-90°) = -2 (to port),
    # beta = -11.536959°, CTS = 90 + 11.536959 = 101.536959, SOG = sqrt(96) = 9.797959
    cts, sog, crab, ok = one(current_triangle(90.0, 10.0, 0.0, 2.0))
    assert ok
    assert crab == pytest.approx(-11.536959, abs=TOL)
    assert cts == pytest.approx(101.536959, abs=TOL)
    assert sog == pytest.approx(9.797959, abs=TOL)


def test_oblique_head_current():
    # C 045, S 180, c 3, Vs 12: S - C = 135°
    # cross = 3 sin 135° = 2.121320, along = 3 cos 135° = -2.121320
    # beta = asin(2.121320 / 12) = asin(0.176777) = 10.182067°, CTS = 45 - 10.182067 = 034.817933
    # SOG = sqrt(144 - 4.5) - 2.121320 = 11.811012 - 2.121320 = 9.689691
    cts, sog, _, ok = one(current_triangle(45.0, 12.0, 180.0, 3.0))
    assert ok
    assert cts == pytest.approx(34.817933, abs=1e-6)
    assert sog == pytest.approx(9.689691, abs=1e-6)


def test_wraparound_through_north_to_port():
    # C 005, S 090, c 2, Vs 10: S - C = 85°
    # cross = 2 sin 85° = 2 x 0.9961947 = 1.9923894, along = 2 cos 85° = 0.1743115
    # beta = asin(0.19923894) = 11.492458°, CTS = 5 - 11.492458 = -6.492458 -> 353.507542
    # SOG = sqrt(100 - 1.9923894²) + 0.1743115 = 9.7995094 + 0.1743115 = 9.9738209
    cts, sog, _, ok = one(current_triangle(5.0, 10.0, 90.0, 2.0))
    assert ok
    assert cts == pytest.approx(353.507542, abs=1e-6)
    assert sog == pytest.approx(9.973821, abs=1e-6)


def test_wraparound_through_north_to_starboard():
    # C 355, S 270, c 2, Vs 10: S - C = -85°: cross = -1.9923894, beta = -11.492458°
    # CTS = 355 + 11.492458 = 366.492458 -> 006.492458; SOG as above = 9.9738209
    cts, sog, _, ok = one(current_triangle(355.0, 10.0, 270.0, 2.0))
    assert ok
    assert cts == pytest.approx(6.492458, abs=1e-6)
    assert sog == pytest.approx(9.973821, abs=1e-6)


def test_cts_in_0_360():
    tri = current_triangle(np.array([0.0, 359.9, 0.1]), 10.0, np.array([0.0, 180.0, 0.0]), 0.0)
    assert ((tri.cts_deg >= 0.0) & (tri.cts_deg < 360.0)).all()
    np.testing.assert_allclose(tri.cts_deg, [0.0, 359.9, 0.1], atol=1e-12)


@pytest.mark.parametrize("drift", [10.0, 12.0])
def test_cross_current_at_or_above_speed_is_infeasible(drift):
    # C 090, S 180: cross = drift >= Vs = 10: no beta with sin(beta) = cross / Vs < 1
    tri = current_triangle(90.0, 10.0, 180.0, drift)
    assert not bool(tri.feasible)
    assert math.isnan(float(tri.sog_kn))
    assert math.isnan(float(tri.cts_deg))
    assert math.isnan(float(tri.crab_deg))


@pytest.mark.parametrize("drift", [10.0, 12.0])
def test_head_current_at_or_above_speed_is_infeasible(drift):
    # C 090, S 270: cross 0, SOG = 10 - drift <= 0: the ship makes no way along the track
    tri = current_triangle(90.0, 10.0, 270.0, drift)
    assert not bool(tri.feasible)
    assert math.isnan(float(tri.sog_kn))
    assert math.isnan(float(tri.cts_deg))


def test_vectorised_mixture():
    """A scalar, a 1-element and an n-element call give the same numbers (to a few ulps: numpy's
    SIMD loops may round differently from its scalar ones); infeasible elements do not spoil the
    others."""
    courses = np.array([90.0, 90.0, 90.0, 5.0])
    sets = np.array([180.0, 180.0, 270.0, 90.0])
    drifts = np.array([2.0, 11.0, 12.0, 2.0])
    tri = current_triangle(courses, 10.0, sets, drifts)
    np.testing.assert_array_equal(tri.feasible, [True, False, False, True])
    assert tri.cts_deg[0] == pytest.approx(78.463041, abs=TOL)
    assert tri.sog_kn[3] == pytest.approx(9.973821, abs=1e-6)
    for i in range(4):
        s = current_triangle(courses[i], 10.0, sets[i], drifts[i])
        a = current_triangle(courses[i:i + 1], 10.0, sets[i:i + 1], drifts[i:i + 1])
        for x, y in ((s.cts_deg, tri.cts_deg[i]), (a.cts_deg[0], tri.cts_deg[i]),
                     (s.sog_kn, tri.sog_kn[i]), (a.sog_kn[0], tri.sog_kn[i])):
            assert (math.isnan(x) and math.isnan(y)) or x == pytest.approx(y, rel=1e-12)


def test_along_cross_signs():
    # C 000: a current setting 090 (east) is +c to starboard; 270 is to port; 180 is against
    along, cross = along_cross(0.0, np.array([90.0, 270.0, 180.0, 0.0]), 2.0)
    np.testing.assert_allclose(cross, [2.0, -2.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(along, [0.0, 0.0, -2.0, 2.0], atol=1e-12)


def test_dr_offset():
    # c t: 0.5 kn for 6 h carries the ship 3 nm from its DR position
    assert float(dr_offset(0.5, 6.0)) == pytest.approx(3.0, abs=1e-12)
    np.testing.assert_allclose(dr_offset([0.5, 1.2], [6.0, 2.5]), [3.0, 3.0], atol=1e-12)


def test_eta_error_following_table3_form():
    # Table 3 form: D/V - D/(V + c); D 3174 nm, V 15 kn, c 0.5 kn:
    # 3174/15 = 211.6 h, 3174/15.5 = 204.774194 h -> 6.825806 h (early)
    assert float(eta_error_following(3174.0, 15.0, 0.5)) == pytest.approx(6.825806, abs=1e-6)
    # D 150, V 10, c 5: 15 - 10 = 5 h; c 0: no error; a head current (c -5): 15 - 30 = -15 h
    np.testing.assert_allclose(eta_error_following(150.0, 10.0, [5.0, 0.0, -5.0]),
                               [5.0, 0.0, -15.0], atol=1e-12)


def test_eta_error_is_not_the_rejected_forms():
    # METHOD section 6: D/(V - c) - D/V and D c / V² do not reproduce Table 3; with D 3174,
    # V 15, c 1: D/V - D/(V+c) = 211.6 - 198.375 = 13.225; D/(V-c) - D/V = 226.714 - 211.6 =
    # 15.114; D c / V² = 14.107
    err = float(eta_error_following(3174.0, 15.0, 1.0))
    assert err == pytest.approx(13.225, abs=5e-4)
    assert abs(err - 15.114) > 1.0
    assert abs(err - 14.107) > 0.5
