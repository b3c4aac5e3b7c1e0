"""The batch path (re-issuing a fleet) gives the single-vessel charts."""

import numpy as np
import pytest

from safespeed.method import ChartRequest, Criterion, Hull, SeatRow, build_chart, build_charts


def fleet(n: int, seed: int = 7, fn_max: float = 10.0) -> list[ChartRequest]:
    rng = np.random.default_rng(seed)
    requests = []
    for i in range(n):
        lpp = rng.uniform(13, 25)
        seats = [SeatRow(float(s), str(k)) for k, s in enumerate(np.sort(rng.uniform(3, 9, 3 + i % 4))[::-1])]
        bands = (0.5, 1.0, 1.5, 2.0) if i % 3 else (0.75, 1.25, 2.5)
        periods = None if i % 5 else [3.0 + 0.5 * j for j in range(len(bands))]
        # JCI-2014 mode's raw quartics go negative past Fn 1.36 (refused, R5): its fleet stays below.
        service = min(rng.uniform(20, 45), fn_max * (9.807 * lpp) ** 0.5 * 3600 / 1852)
        requests.append(
            ChartRequest(Hull(lpp, lpp / rng.uniform(3, 6), rng.uniform(10, 30)), seats, service,
                         bands_m=bands, band_t1_s=periods)
        )
    return requests


def assert_same_chart(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for key in a:
        if key in ("rows", "limit_wave"):
            continue
        assert a[key] == b[key], key
    for row_a, row_b in zip(a["rows"], b["rows"], strict=True):
        for ca, cb in zip(row_a["cells"], row_b["cells"], strict=True):
            assert (ca["status"], ca["speed_kn"], ca["color"], ca["flags"]) == (
                cb["status"], cb["speed_kn"], cb["color"], cb["flags"])
            assert ca["speed_exact_kn"] == pytest.approx(cb["speed_exact_kn"], abs=1e-7)
            if ca["impact"] is not None:
                assert ca["impact"]["risk"] == cb["impact"]["risk"]
                assert ca["impact"]["accel_g"] == pytest.approx(cb["impact"]["accel_g"], rel=1e-12)
                assert ca["impact"]["impact_velocity_mps"] == pytest.approx(cb["impact"]["impact_velocity_mps"], abs=1e-6)
    np.testing.assert_allclose(
        np.array(a["limit_wave"]["limit_hs_m"], dtype=float), np.array(b["limit_wave"]["limit_hs_m"], dtype=float),
        rtol=1e-9,
    )


@pytest.mark.parametrize("mode", ["exact", "jci2014"])
def test_batch_equals_single(mode):
    requests = fleet(40, fn_max=1.2 if mode == "jci2014" else 10.0)
    batch = build_charts(requests, mode=mode)
    for request, chart in zip(requests, batch):
        single = build_chart(request.hull, request.seats, request.service_speed_kn, bands_m=request.bands_m,
                             band_t1_s=request.band_t1_s, mode=mode)
        assert_same_chart(single.as_dict(), chart.as_dict())


def test_batch_with_route_criterion_and_no_impact():
    requests = fleet(12, seed=3)
    route = Criterion(route_length_km=25.0)
    for request, chart in zip(requests, build_charts(requests, criterion=route, seat_impact=False)):
        single = build_chart(request.hull, request.seats, request.service_speed_kn, bands_m=request.bands_m,
                             band_t1_s=request.band_t1_s, criterion=route, seat_impact=False)
        assert_same_chart(single.as_dict(), chart.as_dict())
        assert all(c["encounters"] > 0 for r in chart.as_dict()["rows"] for c in r["cells"])


def test_empty_batch():
    assert build_charts([]) == []
