"""Physics and consistency properties over the applicability envelope (Hypothesis)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from safespeed.method import Criterion, Hull, SeatRow, build_chart, limit_speed, limit_wave_height, vertical_acceleration
from safespeed.method.constants import K0
from safespeed.method.envelope import froude_number

lpp = st.floats(13.0, 25.0)
lb = st.floats(3.0, 6.0)
beta = st.floats(10.0, 30.0)
station = st.floats(0.0, 10.0)
speed = st.floats(0.0, 45.0)
height = st.floats(0.05, 3.0)


def breaking_height_m(t1_s):
    return 9.807 * t1_s**2 / (2 * np.pi) / 7.0


@st.composite
def hulls(draw, lb=lb, beta=beta):
    length = draw(lpp)
    return Hull(length, length / draw(lb), draw(beta))


@settings(max_examples=200, deadline=None)
@given(hulls(), station, speed, height, st.booleans())
def test_no_nan_or_negative_anywhere_in_the_envelope(hull, ss, speed_kn, hs_m, mitigation):
    r = vertical_acceleration(hull, ss, speed_kn, hs_m, mitigation=mitigation)
    for value in (r.down.mean_g, r.down.max_1000_g, r.up.mean_g, r.up.max_1000_g):
        assert np.isfinite(value) and value >= 0.0


@settings(max_examples=150, deadline=None)
@given(hulls(lb=st.floats(3.3, 5.65), beta=st.floats(18.0, 24.0)), station, st.floats(0.5, 4.0))
def test_downward_acceleration_rises_with_speed_inside_the_data_range(hull, ss, wavelength_over_lpp):
    """Inside the tank data (Fn ≤ 1.36, λ/Lpp 0.5–4, Lpp/B and β between the reference hulls) the
    method is monotonic in speed. Outside it (β extrapolated below 18° or above 24°, very short waves)
    the fits can dip by a fraction of a percent: see test_deadrise_extrapolation_dips_are_small."""
    hs_m = wavelength_over_lpp * hull.lpp_m / K0
    fn_max_speed_kn = 1.36 * np.sqrt(9.807 * hull.lpp_m) / (1852 / 3600)
    speeds = np.linspace(0.0, fn_max_speed_kn, 200)
    down = vertical_acceleration(hull, ss, speeds, hs_m).down.max_1000_g
    assert np.all(np.diff(down) > 0.0)


@settings(max_examples=100, deadline=None)
@given(hulls(), station, height)
def test_deadrise_extrapolation_dips_are_small(hull, ss, hs_m):
    speeds = np.linspace(0.0, 45.0, 451)
    speeds = speeds[froude_number(speeds, hull.lpp_m) <= 1.36]
    down = vertical_acceleration(hull, ss, speeds, hs_m).down.max_1000_g
    assert np.all(np.diff(down) / down[1:] > -0.01)


@settings(max_examples=150, deadline=None)
@given(hulls(), station, speed, st.floats(2.0, 7.22), st.booleans())
def test_downward_acceleration_rises_with_wave_height_at_fixed_period(hull, ss, speed_kn, t1_s, mitigation):
    h_tied = (t1_s / 3.86) ** 2
    heights = np.linspace(0.05, min(3.0, float(breaking_height_m(t1_s))), 120)  # steeper seas break (R4)
    down = vertical_acceleration(hull, ss, speed_kn, heights, t1_s, mitigation=mitigation).down.max_1000_g
    if mitigation:
        assert np.all(np.diff(down) > 0.0)
    else:
        # The report's rule switches from A'·H/Lpp to A'·H²/(Lpp·H_tied) at H = 0.9·H_tied: rising on
        # each side, with the documented drop (×0.9) at the switch.
        for side in (heights < 0.9 * h_tied, heights >= 0.9 * h_tied):
            if side.sum() > 1:
                assert np.all(np.diff(down[side]) > 0.0)


def test_independent_sea_no_mitigation_is_discontinuous_at_0_9_h_tied():
    hull = Hull(20.0, 4.0, 18.0)
    t1 = 5.0
    h_switch = 0.9 * (t1 / 3.86) ** 2
    below = vertical_acceleration(hull, 8, 25, h_switch * (1 - 1e-9), t1, mitigation=False).down.mean_g
    above = vertical_acceleration(hull, 8, 25, h_switch, t1, mitigation=False).down.mean_g
    assert abs(float(above / below) - 0.9) < 1e-6


@settings(max_examples=60, deadline=None)
@given(hulls(), st.lists(station, min_size=1, max_size=4), st.floats(0.3, 3.0), st.floats(15.0, 45.0), st.booleans())
def test_forward_of_the_limit_speed_equals_the_criterion(hull, seats, hs_m, service, mitigation):
    limits = limit_speed(hull, np.array(seats), hs_m, service, mitigation=mitigation).speed_kn
    for ss, u in zip(seats, limits):
        if np.isnan(u):
            assert vertical_acceleration(hull, ss, service, hs_m, mitigation=mitigation).down.max_1000_g < 1.0 + 1e-9
        elif u > 0:
            at = vertical_acceleration(hull, ss, u, hs_m, mitigation=mitigation).down.max_1000_g
            assert abs(float(at) - 1.0) < 1e-6


@settings(max_examples=60, deadline=None)
@given(hulls(), station, st.floats(5.0, 40.0))
def test_forward_of_the_limit_wave_height_equals_the_criterion(hull, ss, speed_kn):
    h = float(limit_wave_height(hull, ss, speed_kn))
    if not np.isnan(h):
        assert abs(float(vertical_acceleration(hull, ss, speed_kn, h).down.max_1000_g) - 1.0) < 1e-6


@settings(max_examples=40, deadline=None)
@given(hulls(), station, st.floats(0.3, 3.0), st.sampled_from([5.0, 4.0, 3.0]))
def test_upward_criterion_root(hull, ss, hs_m, threshold_g):
    u = float(limit_speed(hull, ss, hs_m, 40.0, criterion=Criterion("upward", threshold_g)).speed_kn)
    if not np.isnan(u) and u > 0:
        assert abs(float(vertical_acceleration(hull, ss, u, hs_m).up.max_1000_g) - threshold_g) < 1e-6


@settings(max_examples=60, deadline=None)
@given(
    hulls(),
    st.lists(station, min_size=1, max_size=8),
    st.floats(15.0, 45.0),
    st.sampled_from(["exact", "jci2014"]),
    st.lists(st.floats(0.2, 3.0), min_size=1, max_size=6, unique=True),
)
def test_chart_cells_never_rise_with_wave_band(hull, seats, service, mode, bands):
    chart = build_chart(hull, [SeatRow(s) for s in seats], service, bands_m=sorted(bands), mode=mode)
    rank = {"service": 2, "limit": 1, "below_min": 0}
    for row in chart.rows:
        for before, after in zip(row.cells, row.cells[1:]):
            assert rank[after.status] <= rank[before.status]
            if before.speed_kn is not None:
                assert after.speed_kn is not None and after.speed_kn <= before.speed_kn
