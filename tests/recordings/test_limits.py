"""Uploads over the size limits, sent through the application's ASGI interface in 1 MiB chunks: the test
repeats one chunk object, so a 65 MiB body costs it 1 MiB (the server side holds what it must).

- a body over the upload path's limit (RequestLimits `uploads=`, max_recording_body_bytes = 65 MiB), whether
  it states its length or streams chunked: 413 problem+json;
- a body within it whose file is over the file limit (64 MiB): 422 at `file`, code file_too_large;
and in each case nothing is stored: no recording, file, leg or audit row."""

from __future__ import annotations

import json
from collections.abc import Iterator

import anyio
import pytest

from safespeed.analysis import MAX_FILE_BYTES

from .test_api import _counts

CHUNK = b"0.0,1.0\n" * (2**20 // 8)  # 1 MiB of CSV rows
BOUNDARY = "----safespeed-limit-test"


def _asgi_post(app, client, path: str, chunks: Iterator[bytes], content_type: str,
               length: int | None) -> tuple[int, dict[str, str], bytes]:
    """POST `chunks` as the body, one receive() each, with the client's session cookie and CSRF header."""
    headers = [(b"host", b"testserver"), (b"content-type", content_type.encode()),
               (b"x-csrf-token", client.headers["X-CSRF-Token"].encode()),
               (b"cookie", "; ".join(f"{k}={v}" for k, v in client.cookies.items()).encode())]
    headers.append((b"content-length", str(length).encode()) if length is not None else (b"transfer-encoding", b"chunked"))
    scope = {"type": "http", "asgi": {"version": "3.0"}, "http_version": "1.1", "method": "POST", "scheme": "http",
             "path": path, "raw_path": path.encode(), "query_string": b"", "root_path": "", "headers": headers,
             "client": ("127.0.0.1", 50000), "server": ("testserver", 80)}
    answered: dict = {"body": b""}

    async def run() -> None:
        done = anyio.Event()
        body = iter(chunks)
        ahead: list = []  # one chunk read ahead, to say whether more follow; none before the app asks

        async def receive() -> dict:
            if not ahead:
                ahead.append(next(body, None))
            chunk = ahead[0]
            if chunk is None:
                await done.wait()  # the body is complete: the next message is the client leaving
                return {"type": "http.disconnect"}
            ahead[0] = next(body, None)
            return {"type": "http.request", "body": chunk, "more_body": ahead[0] is not None}

        async def send(message: dict) -> None:
            if message["type"] == "http.response.start":
                answered["status"] = message["status"]
                answered["headers"] = {k.decode(): v.decode() for k, v in message["headers"]}
            elif message["type"] == "http.response.body":
                answered["body"] += message.get("body", b"")
                if not message.get("more_body"):
                    done.set()

        await app(scope, receive, send)

    # In a thread of its own: an event loop left on this thread by an earlier test (the browser tests'
    # Playwright) must not be in the way.
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(1) as thread:
        thread.submit(anyio.run, run).result(timeout=300)
    return answered["status"], answered["headers"], answered["body"]


def _multipart(file_bytes: int) -> tuple[Iterator[bytes], int]:
    head = (f"--{BOUNDARY}\r\nContent-Disposition: form-data; name=\"seat_row\"\r\n\r\nrow 1\r\n"
            f"--{BOUNDARY}\r\nContent-Disposition: form-data; name=\"file\"; filename=\"big.csv\"\r\n"
            "Content-Type: text/csv\r\n\r\nt,az\n").encode()
    tail = f"\r\n--{BOUNDARY}--\r\n".encode()
    whole, rest = divmod(file_bytes - len(b"t,az\n"), len(CHUNK))

    def chunks() -> Iterator[bytes]:
        yield head
        for _ in range(whole):
            yield CHUNK
        yield CHUNK[:rest] + tail

    return chunks(), len(head) + whole * len(CHUNK) + rest + len(tail)


@pytest.fixture
def upload(factory, db):
    operator = factory.operator()
    vessel = factory.vessel(operator)
    return operator, f"/api/v1/vessels/{vessel['id']}/recordings"


def _problem(status: int, headers: dict[str, str], body: bytes) -> dict:
    assert headers["content-type"].startswith("application/problem+json"), headers
    problem = json.loads(body)
    assert problem["status"] == status
    return problem


def test_a_body_over_the_upload_limit_is_413_and_stores_nothing(factory, db, upload, settings):
    operator, path = upload
    limit = settings.max_recording_body_bytes
    assert limit == 65 * 2**20
    before = _counts(db)
    # Chunked (no length stated): refused once the body passes the limit, not after reading all of it.
    sent = []

    def over() -> Iterator[bytes]:
        for _ in range(limit // len(CHUNK) + 8):
            sent.append(1)
            yield CHUNK

    status, headers, body = _asgi_post(factory.app, operator, path, over(), f"multipart/form-data; boundary={BOUNDARY}", None)
    assert status == 413, body[:300]
    assert "limited to 68157440 bytes" in _problem(413, headers, body)["detail"]
    # it stopped reading one chunk past the limit (plus the one chunk the test reads ahead)
    assert len(sent) == limit // len(CHUNK) + 2
    # A stated length over the limit: refused before any of the body is read.
    sent.clear()
    status, headers, body = _asgi_post(factory.app, operator, path, over(), f"multipart/form-data; boundary={BOUNDARY}",
                                       limit + 1)
    assert status == 413 and _problem(413, headers, body)["title"] == "Content Too Large"
    assert sent == []
    assert _counts(db) == before
    assert operator.get(path).json()["total"] == 0


def test_a_file_over_the_file_limit_is_422_file_too_large_and_stores_nothing(factory, db, upload, settings):
    operator, path = upload
    chunks, length = _multipart(MAX_FILE_BYTES + 1)
    assert length <= settings.max_recording_body_bytes  # past the body limit, into the route
    before = _counts(db)
    status, headers, body = _asgi_post(factory.app, operator, path, chunks, f"multipart/form-data; boundary={BOUNDARY}",
                                       length)
    assert status == 422, body[:300]
    (error,) = _problem(422, headers, body)["errors"]
    assert error["field"] == "file" and error["code"] == "file_too_large"
    assert error["params"] == {"size_bytes": MAX_FILE_BYTES + 1, "max_bytes": MAX_FILE_BYTES}
    assert _counts(db) == before
