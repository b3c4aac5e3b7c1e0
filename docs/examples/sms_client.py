"""A safety-management system's morning round with the Python client generated from the OpenAPI
document (docs/clients.md): the fleet, each vessel's chart, today's briefing, the new events, and the
approval number printed on a sheet checked.

    SAFESPEED_URL=https://safespeed.example SAFESPEED_TOKEN=... python sms_client.py [APPROVAL_NUMBER]
"""

from __future__ import annotations

import os
import sys

import httpx
from safespeed_client import AuthenticatedClient, Client
from safespeed_client.api.approvals import verify
from safespeed_client.api.events import events_feed
from safespeed_client.api.routes_and_briefing import briefing
from safespeed_client.api.vessels import get_chart, list_vessels
from safespeed_client.models import BriefingOut, ChartOut, EventPage, PageVesselOut, VerificationOut

TODAYS_SEA_HS_M = 1.5
TODAYS_SEA_T1_S = 5.0


def main() -> int:
    url, token = os.environ["SAFESPEED_URL"], os.environ["SAFESPEED_TOKEN"]
    # A chart not computed before takes seconds; the PDFs longer.
    timeout = httpx.Timeout(60.0)
    client = AuthenticatedClient(base_url=url, token=token, timeout=timeout, raise_on_unexpected_status=True)
    fleet = list_vessels.sync(client=client)
    assert isinstance(fleet, PageVesselOut), fleet
    for vessel in fleet.items:
        chart = get_chart.sync(vessel.id, client=client)
        assert isinstance(chart, ChartOut), chart
        print(f"{vessel.name}: chart {chart.digest[:12]}, bands {chart.bands_m} m")
        for row in chart.rows:
            cells = ", ".join(f"{c.status.value}{'' if c.speed_kn is None else f' {c.speed_kn} kn'}" for c in row.cells)
            print(f"  row {row.label} (ss {row.ss}): {cells}")
        today = briefing.sync(vessel.id, client=client, hs=TODAYS_SEA_HS_M, t1=TODAYS_SEA_T1_S)
        assert isinstance(today, BriefingOut), today
        print(f"  today at {TODAYS_SEA_HS_M} m / {TODAYS_SEA_T1_S} s: {today.verdict.value}")
        for row in today.rows:
            print(f"    row {row.label}: {row.status.value}, at most {row.max_speed_kn} kn")
    events = events_feed.sync(client=client)
    assert isinstance(events, EventPage), events
    for event in events.items:
        print(f"event {event.type_}: {event.at}")
    for number in sys.argv[1:]:
        # Verification is public: a plain client, no token.
        checked = verify.sync(number, client=Client(base_url=url, timeout=timeout, raise_on_unexpected_status=True))
        assert isinstance(checked, VerificationOut), checked
        print(f"approval {number}: {checked.status.value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
