import math

import pytest

from safespeed.method.constants import DOWN_MAX1000_PER_MEAN, DOWN_SIGNIFICANT_PER_MEAN
from safespeed.method.errors import InvalidInput
from safespeed.method.exposure import encounter_count, expected_max_over_significant


def test_factor_at_1000_encounters_is_the_chart_criterion():
    assert float(expected_max_over_significant(1000)) == pytest.approx(1.933, abs=5e-4)
    assert float(expected_max_over_significant(1000)) == pytest.approx(
        DOWN_MAX1000_PER_MEAN / DOWN_SIGNIFICANT_PER_MEAN, rel=2e-3
    )


def test_encounter_count_by_hand():
    # 30 km at 25 kn in a 4.5 s sea, head on.
    u = 25 * 1852 / 3600
    omega = 2 * math.pi / 4.5
    omega_e = omega + omega**2 * u / 9.807
    expected = (30_000 / u) / (2 * math.pi / omega_e)
    assert float(encounter_count(30.0, 25.0, 4.5)) == pytest.approx(expected, rel=1e-12)
    assert expected == pytest.approx(1467.5, abs=0.1)


def test_longer_routes_expect_larger_maxima():
    n = [float(encounter_count(km, 25.0, 4.5)) for km in (5, 20, 80)]
    f = [float(expected_max_over_significant(x)) for x in n]
    assert f[0] < f[1] < f[2]


def test_invalid_route_length():
    with pytest.raises(InvalidInput) as err:
        encounter_count(0.0, 25.0, 4.5)
    assert err.value.parameter == "route_length_km"
