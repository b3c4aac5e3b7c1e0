"""Service sub-commands of `safespeed`: serve, migrate, create-org, create-user, create-token,
reissue-charts, reseal-webhook-secrets, deliver-events, seed-demo and demo (what `make run` calls)."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable
from pathlib import Path

from pydantic import ValidationError

from .problems import Problem

DEMO_OPERATOR = "Demo Ferry"
DEMO_INSPECTOR = "JCI"
DEMO_OPERATOR_EMAIL = "operator@demo.example"
DEMO_REVIEWER_EMAIL = "reviewer@jci.example"
DEMO_DEVELOPMENT_PASSWORD = "demo-password-2026"
DEMO_VESSEL_NAME = "Demo Ferry 1"
# Validation vessel exship1 (JCI 2014 report Table 5-5-1) and its six published seat rows.
DEMO_VESSEL = {
    "name": DEMO_VESSEL_NAME,
    "registration_number": "DEMO-0001",
    "hull_type_note": "planing monohull, like validation vessel exship1",
    "particulars": {"lpp_m": 20.0, "beam_m": 4.0, "deadrise_deg": 12.5, "service_speed_kn": 34.5, "min_speed_kn": 5.0},
    "seat_rows": [
        {"label": str(i + 1), "seats": 6, "position": {"ref": "ss", "value": ss}}
        for i, ss in enumerate((7.6, 7.2, 6.8, 6.4, 6.0, 5.6))
    ],
}
DEMO_HOST, DEMO_PORT = "127.0.0.1", 8000


def _settings():
    from .accounts.security import configure_password_hashing
    from .settings import Settings

    settings = Settings()
    configure_password_hashing(settings.password_hash_time_cost, settings.password_hash_memory_kib)
    return settings


def _session(settings):
    from .db import make_engine, make_session_factory

    return make_session_factory(make_engine(settings.database_url))()


def _fail(message: str) -> int:
    print(f"safespeed: error: {message}", file=sys.stderr)
    return 2


def _problem_guard(func: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
    def run(args: argparse.Namespace) -> int:
        try:
            return func(args)
        except Problem as problem:
            detail = problem.detail or problem.title
            if problem.errors:
                detail = "; ".join(
                    f"{e.field}: {e.message}" + (f" (allowed: {e.allowed})" if e.allowed else "")
                    for e in problem.errors
                )
            return _fail(detail)
        except FileNotFoundError as exc:
            return _fail(str(exc))
        except ValidationError as exc:  # the settings refusing a configuration
            return _fail("; ".join(f"{'.'.join(map(str, e['loc'])) or 'settings'}: {e['msg']}" for e in exc.errors()))

    return run


def cmd_migrate(args: argparse.Namespace) -> int:
    from .db import migrate

    migrate(_settings())
    print("database migrated to the newest schema")
    return 0


class _ProgressBar:
    """A one-line bar redrawn in place, for a terminal only (a log or a pipe gets the summary alone)."""

    WIDTH = 30

    def __init__(self, stream) -> None:
        self.stream = stream
        self.shown: tuple[int, bool] | None = None

    def __call__(self, done: int, total: int) -> None:
        filled = self.WIDTH * done // total if total else self.WIDTH
        if (filled, done == total) == self.shown and done not in (0, total) and done % 100:
            return  # redraw on a change of the bar, every 100 charts, and at the ends
        self.shown = (filled, done == total)
        self.stream.write(f"\r[{'#' * filled}{'.' * (self.WIDTH - filled)}] {done}/{total} charts")
        if done == total:
            self.stream.write("\n")
        self.stream.flush()


def cmd_reissue_charts(args: argparse.Namespace) -> int:
    import time

    from .engine_identity import ENGINE_VERSION
    from .vessels.stored_charts import reissue_charts

    with _session(_settings()) as db:
        started = time.process_time()
        made = reissue_charts(db, _ProgressBar(sys.stdout) if sys.stdout.isatty() else None)
        print(f"charts issued: {made} ({time.process_time() - started:.1f} s CPU, engine {ENGINE_VERSION})")
    return 0


def cmd_reseal_webhook_secrets(args: argparse.Namespace) -> int:
    from .events.sealing import reseal_all

    settings = _settings()
    with _session(settings) as db:
        count = reseal_all(db, settings)
        db.commit()
    print(f"webhook secrets sealed under the first key: {count}")
    return 0


def cmd_deliver_events(args: argparse.Namespace) -> int:
    import signal

    from .events.delivery import DeliveryWorker

    settings = _settings()
    worker = DeliveryWorker(settings)
    if args.until_idle:
        worker.run(until_idle=True)
        worker.stop()
        return 0
    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, lambda *_: worker.request_stop())
    print("delivering webhook events; stop with SIGTERM or Ctrl-C", file=sys.stderr, flush=True)
    worker.run()
    worker.stop()
    return 0


def _serve(host: str, port: int, workers: int, access_log: bool = False) -> int:
    import uvicorn

    # The app believes X-Forwarded-* from SAFESPEED_FORWARDED_ALLOW_IPS only (hardening.install); uvicorn's
    # own proxy_headers would trust loopback whatever that setting says. No access log by default: the
    # proxy in front logs requests, and a line per request is a large part of a cached read's cost.
    uvicorn.run(
        "safespeed.app:create_app",
        factory=True,
        host=host,
        port=port,
        workers=workers,
        proxy_headers=False,
        access_log=access_log,
    )
    return 0


def cmd_serve(args: argparse.Namespace) -> int:
    from .db import migrate

    settings = _settings()  # a bad configuration stops here, before any worker starts
    if not args.no_migrate:
        migrate(settings)
    return _serve(args.host, args.port, args.workers, args.access_log)


def cmd_create_org(args: argparse.Namespace) -> int:
    from .accounts.service import create_organisation

    with _session(_settings()) as db:
        org = create_organisation(db, args.name, args.kind)
        db.commit()
        print(f"created {org.kind} organisation {org.name!r} ({org.id})")
    return 0


def cmd_create_user(args: argparse.Namespace) -> int:
    from .accounts.service import create_user, organisation_by_name

    if not args.password_stdin:
        return _fail("give the password on standard input with --password-stdin (never on the command line)")
    password = sys.stdin.readline().rstrip("\r\n")
    with _session(_settings()) as db:
        org = organisation_by_name(db, args.org)
        user = create_user(db, org, args.email, args.role, password)
        db.commit()
        print(f"created user {user.email} ({user.role}) in {org.name!r}")
    return 0


def cmd_create_token(args: argparse.Namespace) -> int:
    from .accounts.service import create_token, organisation_by_name

    with _session(_settings()) as db:
        org = organisation_by_name(db, args.org)
        _token, secret = create_token(db, None, org, args.name, args.role)
        db.commit()
    print(secret)
    print("this token is shown once; store it now", file=sys.stderr)
    return 0


def demo_password(settings) -> str:
    if settings.demo_password:
        return settings.demo_password
    if settings.environment == "development":
        return DEMO_DEVELOPMENT_PASSWORD
    raise Problem(
        400, "Bad Request", "set SAFESPEED_DEMO_PASSWORD (a default demo password exists only in development)"
    )


def seed_demo(db, settings) -> dict[str, str]:
    """Create the demo organisations, users and vessel unless they exist (safe to run again)."""
    from sqlalchemy import select

    from .accounts.models import Organisation, User
    from .accounts.principal import Principal
    from .accounts.service import create_organisation, create_user
    from .vessels.models import Vessel, VesselRevision
    from .vessels.schemas import VesselCreate
    from .vessels.service import create_vessel

    password = demo_password(settings)

    def organisation(name: str, kind: str) -> Organisation:
        return db.scalar(select(Organisation).where(Organisation.name == name)) or create_organisation(db, name, kind)

    def user(org: Organisation, email: str, role: str) -> None:
        if db.scalar(select(User).where(User.organisation_id == org.id, User.email == email)) is None:
            create_user(db, org, email, role, password)

    operator = organisation(DEMO_OPERATOR, "operator")
    inspector = organisation(DEMO_INSPECTOR, "inspector")
    user(operator, DEMO_OPERATOR_EMAIL, "org_admin")
    user(inspector, DEMO_REVIEWER_EMAIL, "reviewer")
    db.commit()
    has_vessel = db.scalar(
        select(Vessel.id)
        .join(VesselRevision, VesselRevision.vessel_id == Vessel.id)
        .where(Vessel.organisation_id == operator.id, VesselRevision.name == DEMO_VESSEL_NAME)
    )
    if has_vessel is None:
        seeder = Principal(operator.id, operator.name, operator.kind, "org_admin", email="seed-demo")
        create_vessel(db, seeder, VesselCreate.model_validate(DEMO_VESSEL))
    return {DEMO_OPERATOR_EMAIL: password, DEMO_REVIEWER_EMAIL: password}


def _print_logins(logins: dict[str, str]) -> None:
    for email, password in logins.items():
        print(f"  {email}  password: {password}")


def cmd_seed_demo(args: argparse.Namespace) -> int:
    settings = _settings()
    with _session(settings) as db:
        logins = seed_demo(db, settings)
    print(f"demo data ready: {DEMO_OPERATOR!r} with vessel {DEMO_VESSEL_NAME!r}, {DEMO_INSPECTOR!r}; logins:")
    _print_logins(logins)
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    from .db import migrate

    database = Path(args.database).resolve()
    # The server processes read their settings from the environment, so set it for them too.
    os.environ["SAFESPEED_ENVIRONMENT"] = "development"
    os.environ["SAFESPEED_DATABASE_URL"] = f"sqlite:///{database}"
    os.environ.setdefault("SAFESPEED_PUBLIC_BASE_URL", f"http://{args.host}:{args.port}")
    settings = _settings()
    migrate(settings)
    with _session(settings) as db:
        logins = seed_demo(db, settings)
    print(f"safespeed demo: open http://{args.host}:{args.port}/")
    print(f"  database: {settings.database_url}")
    _print_logins(logins)
    sys.stdout.flush()
    return _serve(args.host, args.port, 1)


def register(subparsers) -> None:
    p = subparsers.add_parser("serve", help="migrate the database, then serve the web app and API")
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--port", type=int, default=8000)
    p.add_argument("--workers", type=int, default=1, help="uvicorn worker processes (the app is stateless)")
    p.add_argument(
        "--no-migrate", action="store_true", help="skip migrating (when a separate step runs `safespeed migrate`)"
    )
    p.add_argument("--access-log", action="store_true", help="log every request (off by default; the proxy logs them)")
    p.set_defaults(func=_problem_guard(cmd_serve))

    p = subparsers.add_parser("migrate", help="bring the database (SAFESPEED_DATABASE_URL) to the newest schema")
    p.set_defaults(func=_problem_guard(cmd_migrate))

    p = subparsers.add_parser("create-org", help="create an organisation")
    p.add_argument("--name", required=True)
    p.add_argument("--kind", required=True, choices=("operator", "inspector"))
    p.set_defaults(func=_problem_guard(cmd_create_org))

    p = subparsers.add_parser("create-user", help="create a user; the password is read from standard input")
    p.add_argument("--org", required=True, help="organisation name")
    p.add_argument("--email", required=True)
    p.add_argument("--role", required=True, choices=("viewer", "editor", "org_admin", "reviewer", "system_admin"))
    p.add_argument("--password-stdin", action="store_true", help="read the password from the first line of stdin")
    p.set_defaults(func=_problem_guard(cmd_create_user))

    p = subparsers.add_parser("create-token", help="create an API token for an organisation; prints it once")
    p.add_argument("--org", required=True, help="organisation name")
    p.add_argument("--name", required=True, help="what the token is for")
    p.add_argument("--role", default="viewer", choices=("viewer", "editor"))
    p.set_defaults(func=_problem_guard(cmd_create_token))

    p = subparsers.add_parser(
        "reissue-charts",
        help="issue the default chart of every current revision for this engine version (not submitted/approved ones)",
    )
    p.set_defaults(func=_problem_guard(cmd_reissue_charts))

    p = subparsers.add_parser(
        "reseal-webhook-secrets",
        help="seal every webhook signing secret again under the first of SAFESPEED_WEBHOOK_SECRET_KEYS (key rotation)",
    )
    p.set_defaults(func=_problem_guard(cmd_reseal_webhook_secrets))

    p = subparsers.add_parser(
        "deliver-events", help="deliver webhook events from the outbox (as each app process does) until stopped"
    )
    p.add_argument(
        "--until-idle",
        action="store_true",
        help="exit when nothing is due or in flight (for a cron job; a dead worker's leases are waited out)",
    )
    p.set_defaults(func=_problem_guard(cmd_deliver_events))

    p = subparsers.add_parser("seed-demo", help="create the demo organisations, users and vessel (idempotent)")
    p.set_defaults(func=_problem_guard(cmd_seed_demo))

    p = subparsers.add_parser(
        "demo", help="migrate a SQLite file under ./var/, seed the demo and serve (default 127.0.0.1:8000)"
    )
    p.add_argument("--database", default="var/safespeed-demo.db", help="SQLite file (default var/safespeed-demo.db)")
    p.add_argument("--host", default=DEMO_HOST, help=f"address to listen on (default {DEMO_HOST})")
    p.add_argument("--port", type=int, default=DEMO_PORT, help=f"port to listen on (default {DEMO_PORT})")
    p.set_defaults(func=_problem_guard(cmd_demo))
