"""Where an attempt connects (issue 26, 7): to the address its one lookup gave and that was checked,
never to what a second lookup says (DNS rebinding); a refusal in the delivery log names no address.
Names are answered by a stand-in resolver (loopback only: nothing is looked up outside)."""

from __future__ import annotations

import asyncio
import socket
import uuid

from tests.conftest import service_settings
from tests.events.conftest import FAST, in_own_thread
from tests.events.receiver import Receiver


def _resolver(monkeypatch, answers: dict[str, list[str]]) -> list[str]:
    """socket.getaddrinfo answering `answers[name]` in turn (the last again and again); returns the names asked."""
    real = socket.getaddrinfo
    asked: list[str] = []

    def getaddrinfo(host, port, *args, **kwargs):
        host = host.decode() if isinstance(host, bytes) else host  # anyio asks in IDNA bytes
        if host in answers:
            asked.append(host)
            address = answers[host][min(asked.count(host), len(answers[host])) - 1]
            return real(address, port, *args, **kwargs)
        return real(host, port, *args, **kwargs)

    monkeypatch.setattr(socket, "getaddrinfo", getaddrinfo)
    return asked


def _attempt(url: str, secret: str = "whsec_" + "A" * 44, **settings):
    from safespeed.events.delivery import Job, Sender

    job = Job(uuid.uuid4(), uuid.uuid4(), 0, url, secret, uuid.uuid4(), '{"id":"x"}', uuid.uuid4())

    async def attempt():
        sender = Sender(service_settings("sqlite://", **{**FAST, **settings}))
        try:
            return await sender.attempt(job)
        finally:
            await sender.aclose()

    return in_own_thread(asyncio.run, attempt())


def test_an_attempt_connects_to_the_address_it_looked_up_not_to_a_second_answer(monkeypatch):
    checked = Receiver()
    rebound = Receiver(address="127.0.0.2", port=checked.server.server_address[1])
    try:
        port = checked.server.server_address[1]
        asked = _resolver(monkeypatch, {"sms.rebind.test": ["127.0.0.1", "127.0.0.2"]})
        outcome = _attempt(f"http://sms.rebind.test:{port}/hook")
        assert outcome.status_code == 400  # the receiver knows no secret for it: answered, by the checked address
        assert (len(checked.requests), len(rebound.requests)) == (1, 0)
        assert checked.hosts == [f"sms.rebind.test:{port}"]  # the name, as the receiver expects it
        assert asked == ["sms.rebind.test"]  # looked up once
    finally:
        checked.close()
        rebound.close()


def test_a_refused_attempt_names_no_address_in_the_delivery_log(monkeypatch):
    receiver = Receiver()
    try:
        port = receiver.server.server_address[1]
        _resolver(monkeypatch, {"sms.internal-looking.test": ["127.0.0.1"]})
        outcome = _attempt(f"http://sms.internal-looking.test:{port}/hook", webhook_allow_private_networks=False)
        assert (outcome.ok, outcome.error) == (False, "refused: sms.internal-looking.test resolves to a non-public address")
        assert receiver.requests == []
        for form, host in (("2130706433", "2130706433"), ("[::ffff:127.0.0.1]", "::ffff:127.0.0.1")):
            refused = _attempt(f"http://{form}:{port}/hook", webhook_allow_private_networks=False)
            assert refused.error == f"refused: {host} is not a public address", refused.error
        assert receiver.requests == []
    finally:
        receiver.close()
