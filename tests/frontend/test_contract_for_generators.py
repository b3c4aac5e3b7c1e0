"""The OpenAPI document as client generators read it (openapi-python-client dropped the chart, the
estimate and every PDF): each schema has a public, unique name (its title, which generators name their
models after, unique too; no module paths), every file or page response says what its body is, and each
operation is named after its endpoint, once."""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def document() -> dict:
    sys.path.insert(0, str(ROOT / "scripts"))
    from api_types import openapi_document

    return openapi_document()


def test_every_schema_has_a_public_unique_name_and_title(document):
    schemas = document["components"]["schemas"]
    assert [name for name in schemas if "__" in name or "." in name] == []
    titles = Counter(schema.get("title", name) for name, schema in schemas.items())
    assert [title for title, count in titles.items() if count > 1] == []


def test_every_response_body_has_a_schema(document):
    untyped = [
        (method, path, status, media_type)
        for path, operations in document["paths"].items()
        for method, operation in operations.items()
        for status, response in operation.get("responses", {}).items()
        for media_type, content in (response.get("content") or {}).items()
        if not content.get("schema")
    ]
    assert untyped == []
    pdf = document["paths"]["/api/v1/vessels/{vessel_id}/chart.pdf"]["get"]["responses"]["200"]["content"]
    assert pdf == {"application/pdf": {"schema": {"type": "string", "format": "binary"}}}


def test_operations_are_named_after_their_endpoints_once(document):
    ids = [op["operationId"] for operations in document["paths"].values() for op in operations.values()]
    assert [i for i, count in Counter(ids).items() if count > 1] == []
    assert document["paths"]["/api/v1/vessels/{vessel_id}/chart"]["get"]["operationId"] == "get_chart"
