"""A webhook receiver on loopback, as an SMS would write one: it verifies every request's signature with
the standardwebhooks library, and processes each webhook-id once (a repeat is acknowledged, not
processed again). It can fail its first requests, or be slow, to test retries and crashes."""

from __future__ import annotations

import select
import socket
import threading
import time
from collections import Counter
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

from standardwebhooks import Webhook, WebhookVerificationError


class Receiver:
    def __init__(self, fail_first: int = 0, delay_s: float = 0.0, status: int = 204, trickle: tuple[str, ...] = (),
                 address: str = "127.0.0.1", port: int = 0) -> None:
        self.secrets: dict[str, str] = {}
        self.hosts: list[str] = []  # each request's Host header
        self.trickle = trickle
        self.trickling: dict[int, float] = {}  # a trickled request in progress → when it came (monotonic)
        self.trickled: list[tuple[str, float]] = []  # (path, seconds until the client hung up), once it did
        self.most_trickling = 0  # the most trickled requests in progress at once
        self.arrived_s: dict[tuple[str, str], float] = {}  # (path, webhook-id) → when first processed (monotonic)
        self.closed = threading.Event()
        self.fail_first = fail_first
        self.delay_s = delay_s
        self.status = status
        self.lock = threading.Lock()
        self.requests: list[tuple[str, str, bool]] = []  # (path, webhook-id, signature valid)
        self.processed: list[tuple[str, dict]] = []  # (path, payload), each (path, id) once, in arrival order
        self._seen: set[tuple[str, str]] = set()
        self.acknowledged: Counter[tuple[str, str]] = Counter()  # 2xx answers per (path, webhook-id)
        receiver = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, *args) -> None:
                pass

            def do_POST(self) -> None:
                body = self.rfile.read(int(self.headers.get("Content-Length", "0")))
                receiver.hosts.append(self.headers.get("Host", ""))
                if self.path in receiver.trickle:
                    receiver._trickle(self.path, self.connection, self.wfile)
                    return
                self.send_response(receiver._handle(self.path, dict(self.headers.items()), body))
                self.send_header("Content-Length", "0")
                self.end_headers()

        self.server = ThreadingHTTPServer((address, port), Handler)
        self.server.daemon_threads = True
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)
        self.thread.start()

    def url(self, path: str) -> str:
        return f"http://127.0.0.1:{self.server.server_address[1]}{path}"

    def _handle(self, path: str, headers: dict[str, str], body: bytes) -> int:
        if self.delay_s:
            time.sleep(self.delay_s)
        secret = self.secrets.get(path)
        try:
            payload = Webhook(secret).verify(body, headers) if secret else None
            valid = payload is not None
        except WebhookVerificationError:
            valid, payload = False, None
        msg_id = next((v for k, v in headers.items() if k.lower() == "webhook-id"), "")
        with self.lock:
            self.requests.append((path, msg_id, valid))
            if not valid:
                return 400
            if self.fail_first > 0:
                self.fail_first -= 1
                return 503
            if (path, msg_id) not in self._seen:
                assert payload["id"] == msg_id
                self._seen.add((path, msg_id))
                self.processed.append((path, payload))
                self.arrived_s[(path, msg_id)] = time.monotonic()
            self.acknowledged[(path, msg_id)] += 1
        return self.status

    def _trickle(self, path: str, connection: socket.socket, out) -> None:
        """One byte of a status line and endless headers a second, until the client hangs up (seen at once:
        the connection turns readable with nothing to read)."""
        started = time.monotonic()
        key = id(out)
        with self.lock:
            self.trickling[key] = started
            self.most_trickling = max(self.most_trickling, len(self.trickling))
        answer = b"HTTP/1.1 200 OK\r\n" + b"X-Slow: " + b"." * 10_000
        try:
            for byte in answer:
                out.write(bytes([byte]))
                out.flush()
                readable, _, _ = select.select([connection], [], [], 1.0)
                if self.closed.is_set() or (readable and not connection.recv(1, socket.MSG_PEEK)):
                    return
        except OSError:  # the client hung up while a byte went out
            pass
        finally:
            with self.lock:
                del self.trickling[key]
                self.trickled.append((path, time.monotonic() - started))

    def processed_ids(self, path: str) -> list[str]:
        with self.lock:
            return [p["id"] for q, p in self.processed if q == path]

    def wait_for(self, path: str, count: int, timeout_s: float = 30.0) -> list[dict]:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self.lock:
                got = [p for q, p in self.processed if q == path]
            if len(got) >= count:
                return got
            time.sleep(0.02)
        raise AssertionError(f"{path}: {len(got)} of {count} events after {timeout_s} s; requests: {len(self.requests)}")

    def close(self) -> None:
        self.closed.set()
        self.server.shutdown()
        self.server.server_close()
