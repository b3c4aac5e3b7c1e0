"""Issue 24 item 9: yellow means one thing, the organisation's rule. "close" (the default): a yellow row is
closed. "min_speed" (JCI's sheet: 黄：10ノット以下で航行すべき範囲): it is sailed at the minimum speed or
less. Either way the other rule is shown as an option."""

import pytest

from safespeed.method import Hull, InvalidInput, SeatRow, build_chart
from safespeed.method.briefing import ChartCeiling, build_briefing

HULL = Hull(20.0, 4.0, 12.5)  # exship1
SEATS = [SeatRow(ss, str(i)) for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6), start=1)]
MIN_KN = 6.0


def _brief(rule: str | None, hs: float = 1.2, **kwargs) -> dict:
    extra = {} if rule is None else {"yellow_rule": rule}
    return build_briefing(HULL, SEATS, 34.5, hs, min_speed_kn=MIN_KN, route_length_km=30.0, **extra, **kwargs).as_dict()


def test_close_is_the_default_and_closes_yellow_rows():
    brief = _brief(None)
    assert brief["yellow_rule"] == "close" and brief == _brief("close")
    yellow = [r["label"] for r in brief["rows"] if r["status"] == "below_min"]
    assert yellow == ["1", "2", "3", "4", "5"] and all(r["close_at_crossing"] for r in brief["rows"][:5])
    own = [o for o in brief["options"] if not o["opens_yellow_rows"]]
    assert own and all(set(yellow) <= set(o["closed_rows"]) for o in own)
    # The other rule, always shown, last: every row open at the minimum speed.
    (other,) = [o for o in brief["options"] if o["opens_yellow_rows"]]
    assert brief["options"][-1] == other and other["closed_rows"] == [] and other["speed_kn"] == MIN_KN
    assert other["passage_min"] == pytest.approx(30_000 / (MIN_KN * 1852 / 3600) / 60)


def test_min_speed_keeps_yellow_rows_open_at_the_minimum_speed():
    brief = _brief("min_speed")
    assert brief["yellow_rule"] == "min_speed"
    for row in brief["rows"][:5]:
        assert row["status"] == "below_min" and row["max_speed_kn"] == MIN_KN and row["close_at_crossing"]
    first = brief["options"][0]
    assert first["closed_rows"] == [] and first["speed_kn"] == MIN_KN and first["opens_yellow_rows"]
    # The close rule's options are among its own: closing the yellow rows, at the open rows' speed.
    closing = [o for o in brief["options"] if not o["opens_yellow_rows"]]
    assert closing == [o for o in _brief("close")["options"] if not o["opens_yellow_rows"]]
    assert brief["verdict"] == "close_rows"


def test_every_row_yellow_suspends_under_close_and_sails_at_the_minimum_under_min_speed():
    closed = build_briefing(HULL, SEATS[:4], 34.5, 1.5, min_speed_kn=MIN_KN).as_dict()
    assert closed["verdict"] == "suspend" and closed["suspend_reason"] == "no_open_row"
    assert [(o["closed_rows"], o["speed_kn"]) for o in closed["options"]] == [([], MIN_KN)]
    sailed = build_briefing(HULL, SEATS[:4], 34.5, 1.5, min_speed_kn=MIN_KN, yellow_rule="min_speed").as_dict()
    assert sailed["verdict"] == "close_rows" and sailed["suspend_reason"] is None
    assert [(o["closed_rows"], o["speed_kn"]) for o in sailed["options"]] == [([], MIN_KN)]


def test_above_the_top_band_the_charts_min_speed_advice_follows_the_rule():
    chart = build_chart(HULL, SEATS, 34.5, seat_impact=False, over_top_band="min_speed", min_speed_kn=MIN_KN)
    ceilings = [ChartCeiling.from_chart(chart.as_dict(), "default")]
    closed = _brief("close", 2.5, ceilings=ceilings)
    assert closed["verdict"] == "suspend" and closed["suspend_reason"] == "above_top_band"
    sailed = _brief("min_speed", 2.5, ceilings=ceilings)
    assert sailed["verdict"] == "close_rows" and [o["speed_kn"] for o in sailed["options"]] == [MIN_KN]
    suspend_chart = build_chart(HULL, SEATS, 34.5, seat_impact=False, min_speed_kn=MIN_KN)
    suspended = _brief("min_speed", 2.5, ceilings=[ChartCeiling.from_chart(suspend_chart.as_dict(), "default")])
    assert suspended["verdict"] == "suspend" and suspended["options"] == []


def test_an_unknown_rule_is_refused_naming_it():
    with pytest.raises(InvalidInput) as err:
        _brief("sometimes")
    assert err.value.parameter == "yellow_rule" and "close" in err.value.allowed
