"""The layers, declared once (LAYERS below; docs/architecture.md says what each is for), and checked as an
allow-list over every import of the package, read from the source:

- pure: the method and the analysis of recordings import only the standard library, numpy, scipy and the
  engine's identity (the analysis may use the method, not the other way round);
- kernel: what every domain uses (settings, database, problems, processes, the HTTP plumbing); it imports
  the pure layer and itself, no domain;
- domains, in order: each imports the pure layer, the kernel, itself and the domains before it. Inside a
  domain, its HTTP modules (`routes`, `deps`) and its command (`cli`) may use its services, never the
  other way round;
- no module imports a `routes` module but the app, which mounts them; the commands (`cli` modules and the
  top-level command modules) import anything else.
"""

from __future__ import annotations

import ast
import sys
from collections.abc import Iterable
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "backend" / "safespeed"

PURE = ("method", "analysis", "engine_identity", "")
"""The method, the analysis of recordings, and the engine's identity (the package's version, `""`, and the
hash of the method's source) that every chart carries."""
PURE_THIRD_PARTY = ("numpy", "scipy")
KERNEL = ("settings", "db", "reads", "problems", "processes", "api_types", "forecast_codes", "routing", "hardening", "web", "spa", "api_docs", "cli_args")
DOMAINS = ("validation", "audit", "accounts", "events", "vessels", "approvals", "recordings", "reports",
           "voyages", "forecasts")
COMMANDS = ("app", "all_models", "cli", "method_cli", "service_cli")
"""The top: the app (it mounts every router), the models' registry for Alembic, the commands."""
LAYERS = {"pure": PURE, "kernel": KERNEL, "domains": DOMAINS, "top": COMMANDS}
HTTP_MODULES = ("routes", "deps")
"""A domain's HTTP layer: its routes and its FastAPI dependencies."""


def module_imports(package: Path = PACKAGE) -> dict[str, set[str]]:
    """Every module of the package (dotted, without `safespeed.`; the package itself is "") and what it
    imports: other modules of the package the same way, outside ones as `!name` (their top level)."""
    graph: dict[str, set[str]] = {}
    for path in sorted(package.rglob("*.py")):
        parts = list(path.relative_to(package).with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        if is_package:
            parts = parts[:-1]
        here = parts if is_package else parts[:-1]
        imported: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                imported |= {_absolute(alias.name) for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                base = _absolute(node.module or "")
                imported |= {base} if base.startswith("!") else {_join(base, a.name) for a in node.names}
            elif isinstance(node, ast.ImportFrom):
                base = here[: len(here) - node.level + 1] + ((node.module or "").split(".") if node.module else [])
                imported |= {_join(".".join(base), alias.name) for alias in node.names}
        graph[".".join(parts)] = imported
    # `from . import x` names a module when there is one, else an attribute of the package.
    return {m: {i if i in graph else i.rsplit(".", 1)[0] if "." in i else "" for i in imports if not i.startswith("!")}
            | {i for i in imports if i.startswith("!")} for m, imports in graph.items()}


def _absolute(name: str) -> str:
    if name == "safespeed":
        return ""
    return name.removeprefix("safespeed.") if name.startswith("safespeed.") else "!" + name.split(".")[0]


def _join(base: str, name: str) -> str:
    return f"{base}.{name}" if base else name


def _top(module: str) -> str:
    return module.split(".")[0]


def _is_http(module: str) -> bool:
    return module.rsplit(".", 1)[-1] in HTTP_MODULES


def _is_command(module: str) -> bool:
    return _top(module) in COMMANDS or module.rsplit(".", 1)[-1] == "cli"


def broken_rules(graph: dict[str, set[str]], stdlib: Iterable[str] = sys.stdlib_module_names) -> list[str]:
    standard = set(stdlib) | {"__future__"}
    broken = []
    for module, imports in sorted(graph.items()):
        top = _top(module)
        for target in sorted(imports):
            if target.startswith("!"):
                outside = target[1:]
                if top in PURE and outside not in standard and outside not in PURE_THIRD_PARTY:
                    broken.append(f"{module} imports {outside}: the pure layer imports the standard library, numpy, scipy")
                continue
            if target.rsplit(".", 1)[-1] == "routes" and module != "app":
                broken.append(f"{module} imports {target}: only the app imports a routes module")
                continue
            to = _top(target)
            if top in PURE:
                if to not in PURE or (top == "method" and to == "analysis"):
                    broken.append(f"{module} imports {target}: the pure layer imports only itself (the method not the analysis)")
            elif top in KERNEL:
                if to not in PURE and target not in KERNEL and to not in KERNEL:
                    broken.append(f"{module} imports {target}: the kernel imports no domain")
            elif top in DOMAINS:
                if to in DOMAINS and DOMAINS.index(to) > DOMAINS.index(top):
                    broken.append(f"{module} imports {target}: {top} comes before {to} (DOMAINS)")
                elif (to in COMMANDS or target in COMMANDS) and not _is_command(module):
                    broken.append(f"{module} imports {target}: a domain imports no command")
                elif not (_is_http(module) or _is_command(module)) and (_is_http(target) or _is_command(target)):
                    broken.append(f"{module} imports {target}: a domain's services import no HTTP module or command")
    return broken


def test_every_module_is_in_a_layer() -> None:
    declared = {name for names in LAYERS.values() for name in names}
    assert {_top(m) for m in module_imports()} - declared == set()


def test_the_package_keeps_its_layers() -> None:
    assert broken_rules(module_imports()) == []


def test_each_rule_can_fail() -> None:
    """The checker over a made-up package: each rule broken once, and the imports that are allowed."""
    graph = {
        "method.chart": {"!numpy", "!sqlalchemy", "analysis.parse", "method.forward"},
        "analysis.parse": {"!re", "method.errors"},
        "problems": {"method.errors", "vessels.models"},
        "vessels.charts": {"accounts.principal", "voyages.service", "accounts.deps", "processes"},
        "vessels.routes": {"vessels.charts", "accounts.deps"},
        "voyages.service": {"vessels.routes", "vessels.charts", "method_cli"},
        "app": {"vessels.routes"},
    }
    assert broken_rules(graph, stdlib={"re"}) == [
        "method.chart imports sqlalchemy: the pure layer imports the standard library, numpy, scipy",
        "method.chart imports analysis.parse: the pure layer imports only itself (the method not the analysis)",
        "problems imports vessels.models: the kernel imports no domain",
        "vessels.charts imports accounts.deps: a domain's services import no HTTP module or command",
        "vessels.charts imports voyages.service: vessels comes before voyages (DOMAINS)",
        "voyages.service imports method_cli: a domain imports no command",
        "voyages.service imports vessels.routes: only the app imports a routes module",
    ]


def role_comparisons(source: str) -> list[int]:
    """Lines that compare a principal's role string (`principal.role == …`, `… in (…, principal.role)`)."""
    lines = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Compare):
            operands = [node.left, *node.comparators]
            for operand in operands:
                for inner in ast.walk(operand):
                    if (isinstance(inner, ast.Attribute) and inner.attr == "role" and isinstance(inner.value, ast.Name)
                            and inner.value.id == "principal"):
                        lines.append(node.lineno)
    return sorted(set(lines))


def test_no_module_compares_a_principals_role_but_the_principal() -> None:
    """What a role may do is asked of the principal (accounts/principal.py: can_edit_vessels, …) and
    stated by the routes' dependencies; services and routes never compare role strings."""
    found = {
        str(path.relative_to(PACKAGE)): role_comparisons(path.read_text())
        for path in sorted(PACKAGE.rglob("*.py"))
        if path != PACKAGE / "accounts" / "principal.py"
    }
    assert {path: lines for path, lines in found.items() if lines} == {}
    assert role_comparisons('if principal.role != "org_admin":\n    pass\n') == [1]
    assert role_comparisons('if "system_admin" in (role, principal.role):\n    pass\n') == [1]
    assert role_comparisons("if principal.can_review:\n    pass\n") == []
