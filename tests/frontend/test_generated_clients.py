"""Clients that safety-management systems generate from /api/v1/openapi.json (issue 25 item 5): two
mainstream generators read the document with no warning, and what they make compiles with the chart,
the briefing, the departures and the events typed. The Python client talking to a live server is
tests/browser/test_sms_client.py."""

from __future__ import annotations

import subprocess
import textwrap
from pathlib import Path

import pytest

from .generators import OPENAPI_TYPESCRIPT, ROOT, generate_python_client, write_document


@pytest.fixture(scope="module")
def document(tmp_path_factory) -> Path:
    return write_document(tmp_path_factory.mktemp("openapi") / "openapi.json")


def test_openapi_python_client_reads_the_document_with_no_warning(document, tmp_path):
    made = generate_python_client(document, tmp_path / "client")
    output = made.stdout + made.stderr
    assert made.returncode == 0, output
    assert "warning" not in output.lower() and "skipping" not in output.lower(), output
    # The typed models, as a script would use them, checked by mypy: the chart's rows and cells, the
    # briefing's rows, the departures, the events' union, a PDF as bytes.
    use = tmp_path / "client" / "use.py"
    use.write_text(textwrap.dedent(
        """
        from uuid import UUID

        from safespeed_client import AuthenticatedClient
        from safespeed_client.api.charts import vessel_chart_pdf
        from safespeed_client.api.forecasts_and_departures import departures
        from safespeed_client.api.vessels import get_chart
        from safespeed_client.models import ChartOut, DeparturesOut, EventPage, SubmissionApproved
        from safespeed_client.types import File


        def first_limit_kn(client: AuthenticatedClient, vessel_id: UUID) -> float | None:
            chart = get_chart.sync(vessel_id, client=client)
            assert isinstance(chart, ChartOut)
            return chart.rows[0].cells[0].speed_kn


        def chart_pdf(client: AuthenticatedClient, vessel_id: UUID) -> bytes:
            sheet = vessel_chart_pdf.sync(vessel_id, client=client)
            assert isinstance(sheet, File)
            return sheet.payload.read()


        def first_departure_verdict(plan: DeparturesOut) -> str:
            return plan.departures[0].verdict.value


        def approvals(page: EventPage) -> list[str]:
            return [e.data.approval_number or "" for e in page.items if isinstance(e, SubmissionApproved)]
        """
    ), encoding="utf-8")
    mypy = [str(ROOT / ".venv" / "bin" / "mypy"), "--strict", "--no-incremental", "--follow-imports=silent"]
    typed = subprocess.run([*mypy, "use.py"], cwd=use.parent, capture_output=True, text=True, timeout=300)
    assert typed.returncode == 0, typed.stdout + typed.stderr
    # and a field that is not there is an error, not a dict lookup
    use.write_text(use.read_text() + "\n\ndef wrong(chart: ChartOut) -> object:\n    return chart.rows[0].speed_kn\n")
    typo = subprocess.run([*mypy, "use.py"], cwd=use.parent, capture_output=True, text=True, timeout=300)
    assert typo.returncode == 1 and '"ChartRowOut" has no attribute "speed_kn"' in typo.stdout, typo.stdout


def test_openapi_typescript_reads_the_document_with_no_warning_and_compiles(document, tmp_path):
    types = tmp_path / "api.ts"
    made = subprocess.run([str(OPENAPI_TYPESCRIPT), str(document), "-o", str(types)], capture_output=True,
                          text=True, timeout=120)
    output = made.stdout + made.stderr
    assert made.returncode == 0, output
    assert "warn" not in output.lower() and "⚠" not in output, output
    (tmp_path / "use.ts").write_text(textwrap.dedent(
        """
        import type { components } from "./api";
        type Chart = components["schemas"]["ChartOut"];
        type Briefing = components["schemas"]["BriefingOut"];
        export function firstLimit(chart: Chart): number | null {
          return chart.rows[0].cells[0].speed_kn;
        }
        export function verdict(b: Briefing): "sail" | "close_rows" | "suspend" {
          return b.verdict;
        }
        """
    ), encoding="utf-8")
    tsc = ROOT / "frontend" / "node_modules" / ".bin" / "tsc"
    compiled = subprocess.run([str(tsc), "--noEmit", "--strict", "--target", "es2022", "--module", "es2022",
                               "--moduleResolution", "bundler", str(tmp_path / "use.ts")],
                              capture_output=True, text=True, timeout=300)
    assert compiled.returncode == 0, compiled.stdout + compiled.stderr
