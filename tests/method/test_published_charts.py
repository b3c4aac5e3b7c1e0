"""The six published bridge charts (JCI 2014 §5.5): JCI-2014 mode reproduces them, exact mode stays close."""

import pytest

from safespeed.method import Hull, SeatRow, build_chart

from tests.validation_data import PUBLISHED_BANDS_M, particulars, published_chart

VESSELS = [f"exship{i}" for i in range(1, 7)]
# The one cell whose printed digit differs (27.9 printed, 27.82 computed): consistent with the seat's
# station being printed rounded to 0.1 (ss 5.55–5.65 gives 28.09–27.55 kn).
PRINTED_DIGIT_MISMATCHES = {("exship6", 6, 1.0)}


def charts(mode: str) -> dict[str, dict]:
    out = {}
    for vessel in VESSELS:
        p = particulars()[vessel]
        rows = published_chart(vessel)
        chart = build_chart(
            Hull(p["lpp_m"], p["beam_m"], p["deadrise_deg"]),
            [SeatRow(float(r["ss"]), r["seat_row"]) for r in rows],
            p["service_speed_kn"],
            mode="jci2014" if mode == "jci2014" else "exact",
            band_rule="upper_edge" if mode == "exact_edge" else None,
        ).as_dict()
        out[vessel] = chart
    return out


CHARTS = {mode: charts(mode) for mode in ("jci2014", "exact", "exact_edge")}


def cells():
    for vessel in VESSELS:
        for i, row in enumerate(published_chart(vessel)):
            for j, band in enumerate(PUBLISHED_BANDS_M):
                yield pytest.param(vessel, i, j, row[f"Hw_{band}"], id=f"{vessel}-row{row['seat_row']}-{band}m")


def status_of(printed: str) -> str:
    return {"SERVICE": "service", "LE5": "below_min"}.get(printed, "limit")


@pytest.mark.parametrize(("vessel", "i", "j", "printed"), list(cells()))
def test_jci2014_mode_reproduces_every_cell(vessel, i, j, printed):
    cell = CHARTS["jci2014"][vessel]["rows"][i]["cells"][j]
    assert cell["status"] == status_of(printed)
    if cell["status"] == "limit":
        assert cell["speed_exact_kn"] == pytest.approx(float(printed), abs=0.1)


# The figure README.md and the /validation page state (EXACT_EDGE_TOLERANCE_KN).
README_EXACT_TOLERANCE_KN = 0.25


def test_the_readme_states_the_tolerance_this_file_asserts():
    from safespeed.validation.compare import EXACT_EDGE_TOLERANCE_KN
    from tests.validation_data import REPO_ROOT

    assert EXACT_EDGE_TOLERANCE_KN == README_EXACT_TOLERANCE_KN
    assert f"within {README_EXACT_TOLERANCE_KN} kn" in (REPO_ROOT / "README.md").read_text(encoding="utf-8")


@pytest.mark.parametrize(("vessel", "i", "j", "printed"), list(cells()))
def test_exact_mode_at_the_band_edge_within_the_stated_tolerance_and_same_status(vessel, i, j, printed):
    cell = CHARTS["exact_edge"][vessel]["rows"][i]["cells"][j]
    assert cell["status"] == status_of(printed)
    if cell["status"] == "limit":
        assert cell["speed_exact_kn"] == pytest.approx(float(printed), abs=README_EXACT_TOLERANCE_KN)


@pytest.mark.parametrize(("vessel", "i", "j", "printed"), list(cells()))
def test_exact_chart_is_never_more_permissive_than_its_edge_value(vessel, i, j, printed):
    worst = CHARTS["exact"][vessel]["rows"][i]["cells"][j]
    edge = CHARTS["exact_edge"][vessel]["rows"][i]["cells"][j]
    rank = {"service": 2, "limit": 1, "below_min": 0}
    assert rank[worst["status"]] <= rank[edge["status"]]
    if edge["speed_exact_kn"] is not None:
        assert worst["speed_exact_kn"] <= edge["speed_exact_kn"] + 1e-9


def test_jci2014_mode_matches_the_printed_digit_everywhere_but_one_cell():
    mismatches = set()
    for vessel in VESSELS:
        for i, row in enumerate(published_chart(vessel)):
            for j, band in enumerate(PUBLISHED_BANDS_M):
                printed = row[f"Hw_{band}"]
                cell = CHARTS["jci2014"][vessel]["rows"][i]["cells"][j]
                if status_of(printed) == "limit" and f"{cell['speed_kn']:.1f}" != printed:
                    mismatches.add((vessel, int(row["seat_row"]), band))
    assert mismatches == PRINTED_DIGIT_MISMATCHES


def test_exact_and_compatibility_modes_differ_by_at_most_0_4_kn():
    for vessel in VESSELS:
        for row_j, row_x in zip(CHARTS["jci2014"][vessel]["rows"], CHARTS["exact_edge"][vessel]["rows"]):
            for a, b in zip(row_j["cells"], row_x["cells"]):
                if a["status"] == b["status"] == "limit":
                    assert abs(a["speed_exact_kn"] - b["speed_exact_kn"]) <= 0.4


def test_printed_duplicate_column_is_a_duplicate():
    for vessel in VESSELS:
        for row in published_chart(vessel):
            assert row["Hw_2.0_dup"] == row["Hw_2.0"]


def test_flags_name_exactly_what_each_cell_used_beyond_the_envelope():
    """The six hulls are inside the hull envelope; a green cell used the speeds up to the service speed,
    so it carries the Fn > 1.36 flag exactly when the service speed is past Fn 1.36."""
    for vessel in VESSELS:
        chart = CHARTS["exact"][vessel]
        fn_service = chart["service_speed_kn"] * 1852 / 3600 / (9.807 * chart["hull"]["lpp_m"]) ** 0.5
        for row in chart["rows"]:
            for cell in row["cells"]:
                assert not {"lpp_m", "lpp_over_b", "deadrise_deg"} & set(cell["flags"])
                if cell["status"] == "service":
                    assert ("froude_extrapolated" in cell["flags"]) == (fn_service > 1.36)
                else:
                    assert "froude_extrapolated" not in cell["flags"]
