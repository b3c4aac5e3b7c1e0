"""Compares the engine with the published numbers: the worked cases, the six charts and the JTSB impact
table. The CSVs are the steering side's (shared/validation/), bundled in data/ so that the running
service can show its own validation page; a test keeps the copies equal to shared/.

Reads those files (the only I/O here); the comparison itself is pure.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..method import Hull, SeatRow, build_chart, vertical_acceleration
from ..method.envelope import froude_number
from ..method.forward import coefficients, hull_amplitude_at_fp, reference_amplitudes, station_ratio
from ..method.impact import seat_impact

BUNDLED_DIR = Path(__file__).with_name("data")

BANDS_M = (0.5, 1.0, 1.5, 2.0)
VESSELS = tuple(f"exship{i}" for i in range(1, 7))


def _read(path: Path) -> list[dict[str, str]]:
    with path.open(newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


# Worked cases of §4.2.4.8.3: Lpp 18.1 m, Lpp/B 4.11, β 24°, ss 8, downward. The inputs the printed
# numbers were really computed with (docs/method.md, "Errata").
CASE_HULL = Hull(18.1, 18.1 / 4.11, 24.0)
CASE_SS = 8.0
CASES = {
    "1": {"speed_kn": 25.0, "t1_s": 5.5, "hs_m": (5.5 / 3.86) ** 2, "tied": True, "mitigation": False},
    "2": {"speed_kn": 20.0, "t1_s": 6.7, "hs_m": (6.7 / 3.86) ** 2, "tied": True, "mitigation": True},
    "3": {"speed_kn": 25.0, "t1_s": 6.7, "hs_m": 1.0, "tied": False, "mitigation": False},
}
CASE_MISPRINTS = {
    ("1", "LI_B"): 16.660419,  # printed 16.66872; case 3 prints the right value
    ("1", "sig_ge3"): 1.2959038,  # printed 1.295038, a digit dropped
    ("3", "Ap_LB_beta"): 6.484209208,  # printed 6.484208208; its own STEP 5 value needs ...209...
}
# The "ss ≤ 3.0" lines are not Eq. 4-2-23 and do not apply at ss = 8 (docs/method.md, "Errata"); the rest are inputs.
CASE_NOT_APPLICABLE = {"Ap_ss_le3", "step6_le3", "A_mean_le3", "sig_le3", "max1000_le3"}
CASE_INPUTS = {"U_kt", "T1_printed", "H_printed", "reduce"}


def case_study_values(case: str) -> dict[str, float]:
    """Every STEP value of a worked case, named as in case_studies.csv."""
    c = CASES[case]
    fn = froude_number(c["speed_kn"], CASE_HULL.lpp_m)
    x = 1.56 * c["t1_s"] ** 2 / CASE_HULL.lpp_m
    bc = coefficients("down", fn, "extended")
    values: dict[str, float] = {}
    for i, hull in enumerate(("A", "B", "C", "LI")):
        values[f"{hull}_B"], values[f"{hull}_C"] = float(bc[2 * i]), float(bc[2 * i + 1])
    amps = reference_amplitudes("down", fn, x)  # type: ignore[arg-type]  # scalars broadcast like arrays
    for hull, a in amps.items():
        values[f"Ap_{hull}"] = float(a)
    a_lb, a_lb_beta = hull_amplitude_at_fp(CASE_HULL, np.stack([amps[h] for h in ("A", "B", "C", "LI")], axis=-1))
    values["Ap_LB"], values["Ap_LB_beta"] = float(a_lb), float(a_lb_beta)
    values["Ap_ss_ge3"] = float(a_lb_beta * station_ratio("down", np.asarray(CASE_SS)))
    values["step6_ge3"] = values["Ap_ss_ge3"] * (0.9 if c["mitigation"] else 1.0)
    result = vertical_acceleration(
        CASE_HULL, CASE_SS, c["speed_kn"], c["hs_m"], None if c["tied"] else c["t1_s"], mitigation=bool(c["mitigation"])
    )
    values["A_mean_ge3"] = float(result.down.mean_g)
    values["sig_ge3"] = float(result.down.significant_g)
    values["max1000_ge3"] = float(result.down.max_1000_g)
    return values


@dataclass(frozen=True)
class CaseComparison:
    case: str
    quantity: str
    printed: float
    expected: float
    """The printed value, or its correction where it is a misprint."""
    computed: float | None
    """None for inputs and for the printed lines that do not apply."""
    note: str

    @property
    def relative_error(self) -> float | None:
        return None if self.computed is None else abs(self.computed - self.expected) / abs(self.expected)


def compare_cases(validation_dir: Path = BUNDLED_DIR) -> list[CaseComparison]:
    computed = {case: case_study_values(case) for case in CASES}
    out = []
    for r in _read(validation_dir / "case_studies.csv"):
        if r["case"] not in CASES:
            continue
        printed = float(r["published"])
        key = (r["case"], r["quantity"])
        applies = r["quantity"] not in CASE_INPUTS | CASE_NOT_APPLICABLE
        note = r["note"]
        if r["quantity"] in CASE_NOT_APPLICABLE:
            note = note or "not Eq. 4-2-23; does not apply at ss 8"
        out.append(
            CaseComparison(
                r["case"],
                r["quantity"],
                printed,
                CASE_MISPRINTS.get(key, printed),
                computed[r["case"]][r["quantity"]] if applies else None,
                note,
            )
        )
    return out


# Exact mode at the band's edge (the published procedure with exact roots) against the printed charts:
# the figure the README and the /validation page state.
EXACT_EDGE_TOLERANCE_KN = 0.25
# Band-worst and edge values closer than this print the same to 0.01 kn: not listed as differing.
SAME_CELL_KN = 0.005


@dataclass(frozen=True)
class ChartCellComparison:
    vessel: str
    seat_row: str
    ss: float
    band_m: float
    published: str
    jci2014: str
    exact: str
    """The chart's exact-mode cell: its band's worst case (R1)."""
    jci2014_kn: float | None
    exact_kn: float | None
    exact_edge: str
    """Exact mode at the band's upper edge, as the published procedure takes it."""
    exact_edge_kn: float | None
    worst_hs_m: float | None

    @property
    def jci2014_matches_digit(self) -> bool:
        return self.published == self.jci2014

    @property
    def exact_edge_within_tolerance(self) -> bool:
        if self.published in ("SERVICE", "LE5"):
            return self.exact_edge == self.published
        return (
            self.exact_edge_kn is not None
            and self.exact_edge not in ("SERVICE", "LE5")
            and abs(self.exact_edge_kn - float(self.published)) <= EXACT_EDGE_TOLERANCE_KN
        )

    @property
    def band_worst_lower_by_kn(self) -> float | None:
        """How much lower the band's worst case is than its edge value; None where they agree."""
        if self.exact_edge_kn is None or self.exact_kn is None:
            return None if self.exact == self.exact_edge else float("nan")
        diff = self.exact_edge_kn - self.exact_kn
        return diff if diff > SAME_CELL_KN or self.exact != self.exact_edge else None


def _printed(cell: dict) -> str:
    return {"service": "SERVICE", "below_min": "LE5"}.get(cell["status"]) or f"{cell['speed_kn']:.1f}"


def compare_charts(validation_dir: Path = BUNDLED_DIR) -> list[ChartCellComparison]:
    ships = {r["vessel"]: r for r in _read(validation_dir / "particulars.csv")}
    out = []
    for vessel in VESSELS:
        p = ships[vessel]
        rows = _read(validation_dir / f"limit_speed_{vessel}.csv")
        hull = Hull(float(p["Lpp_m"]), float(p["B_m"]), float(p["beta_deg"]))
        seats = [SeatRow(float(r["ss"]), r["seat_row"]) for r in rows]
        service = float(p["service_speed_kn"])
        charts = {
            "jci2014": build_chart(hull, seats, service, mode="jci2014").as_dict(),
            "exact": build_chart(hull, seats, service).as_dict(),
            "exact_edge": build_chart(hull, seats, service, band_rule="upper_edge").as_dict(),
        }
        for i, row in enumerate(rows):
            for j, band in enumerate(BANDS_M):
                cj, cx, ce = (charts[key]["rows"][i]["cells"][j] for key in ("jci2014", "exact", "exact_edge"))
                out.append(
                    ChartCellComparison(
                        vessel,
                        row["seat_row"],
                        float(row["ss"]),
                        band,
                        row[f"Hw_{band}"],
                        _printed(cj),
                        _printed(cx),
                        cj["speed_exact_kn"],
                        cx["speed_exact_kn"],
                        _printed(ce),
                        ce["speed_exact_kn"],
                        cx["worst_hs_m"],
                    )
                )
    return out


@dataclass(frozen=True)
class ImpactComparison:
    position: str
    accel_g: float
    published_mps: float | None
    computed_mps: float | None
    published_m: float | None
    computed_m: float | None


def compare_impact(validation_dir: Path = BUNDLED_DIR) -> list[ImpactComparison]:
    out = []
    for r in _read(validation_dir / "seat_impact_nankyu10_table13_11.6kn.csv"):
        result = seat_impact(float(r["max_vertical_acc_G"]), 4.0, float(r["condition_value"]))
        out.append(
            ImpactComparison(
                r["position"],
                float(r["max_vertical_acc_G"]),
                float(r["collision_velocity_mps"]) if r["collision_velocity_mps"] else None,
                result.impact_velocity_mps,
                float(r["max_relative_distance_m"]) if r["max_relative_distance_m"] else None,
                result.max_separation_m,
            )
        )
    return out


def _fmt(x: float | None, digits: int = 2) -> str:
    return "—" if x is None else f"{x:.{digits}f}"


def markdown_tables(validation_dir: Path = BUNDLED_DIR) -> str:
    cells = compare_charts(validation_dir)
    lines = []
    n_limit = sum(1 for c in cells if c.published not in ("SERVICE", "LE5"))
    digit = sum(c.jci2014_matches_digit for c in cells)
    within = sum(c.exact_edge_within_tolerance for c in cells)
    worst = max(abs(c.exact_edge_kn - float(c.published)) for c in cells if c.published not in ("SERVICE", "LE5"))  # type: ignore[operator]  # a published limit has an edge
    differing = [c for c in cells if c.band_worst_lower_by_kn is not None]
    lines += [
        f"Published chart cells: {len(cells)} ({n_limit} with a speed). JCI-2014 mode prints the published "
        f"value in {digit}/{len(cells)} cells (every cell within 0.1 kn); exact mode at the band's edge (the "
        f"published procedure, exact roots) is within {EXACT_EDGE_TOLERANCE_KN} kn with the same status in "
        f"{within}/{len(cells)} (largest difference {worst:.2f} kn). The exact-mode chart takes each band's worst "
        f"case (rule R1), lower than the edge value in {len(differing)} cells (listed below the table).",
        "",
        "| vessel | row | ss | band m | published | JCI-2014 mode | exact, edge | exact, band worst |",
        "|---|---|---|---|---|---|---|---|",
    ]

    def shown(code: str, kn: float | None) -> str:
        return code if code in ("SERVICE", "LE5") else f"{kn:.2f}"

    for c in cells:
        mark = "" if c.jci2014_matches_digit else " ≠"
        lines.append(
            f"| {c.vessel} | {c.seat_row} | {c.ss:.1f} | {c.band_m:.1f} | {c.published} | {c.jci2014}{mark} | "
            f"{shown(c.exact_edge, c.exact_edge_kn)} | {shown(c.exact, c.exact_kn)} |"
        )
    lines += [
        "",
        "Cells where the band's worst case is below its edge value (exact mode):",
        "",
        "| vessel | row | band m | edge | band worst | at H1/3 m | lower by kn |",
        "|---|---|---|---|---|---|---|",
    ]
    for c in differing:
        lines.append(
            f"| {c.vessel} | {c.seat_row} | {c.band_m:.1f} | {shown(c.exact_edge, c.exact_edge_kn)} | "
            f"{shown(c.exact, c.exact_kn)} | {_fmt(c.worst_hs_m)} | {c.band_worst_lower_by_kn:.2f} |"
        )
    lines += [
        "",
        "Seat impact, JTSB Table 13 (T = 4 s, 11.6 kn, head seas):",
        "",
        "| position | accel G | impact m/s published | computed | separation m published | computed |",
        "|---|---|---|---|---|---|",
    ]
    for r in compare_impact(validation_dir):
        lines.append(
            f"| {r.position} | {r.accel_g:.2f} | {_fmt(r.published_mps)} | {_fmt(r.computed_mps)} | "
            f"{_fmt(r.published_m)} | {_fmt(r.computed_m)} |"
        )
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class Erratum:
    where: str
    printed: str
    used: str


# Where the printed report disagrees with its own numbers, and what the engine does (docs/method.md, "Errata").
ERRATA: tuple[Erratum, ...] = (
    Erratum("STEP 4 deadrise formula", "A'_LI as the base", "A'(LB) as the base (all worked numbers use it)"),
    Erratum(
        "Table 4-2-5 Lpp/B of hulls A and B", "23.4/4.5, 14.95/4.5", "5.65 and 3.3 (the report's numbers use them)"
    ),
    Erratum("case 1 inputs", "T1 6.7 s, H 3.0 m", "T1 5.5 s, H = (5.5/3.86)² = 2.030 m, tied sea"),
    Erratum("case 2 inputs", "H 3.0 m", "H = (6.7/3.86)² = 3.0128 m, tied sea"),
    Erratum("case 1 hull LI, B", "16.66872", "16.660419 (as case 3 prints)"),
    Erratum("case 1 significant value", "1.295038", "1.2959038 (a digit dropped)"),
    Erratum("case 3 A'(LB, β)", "6.484208208", "6.484209208 (its own STEP 5 value needs it; found by this engine)"),
    Erratum(
        'the "ss ≤ 3.0" lines of the cases',
        "−0.8 × the ss ≥ 3 line",
        "not Eq. 4-2-23 (which gives −1.0 × at ss 8) and not applicable at ss 8: not reproduced",
    ),
    Erratum(
        "method 2 (Tables 4-2-8/4-2-9)",
        "quartics in x",
        "misprinted coefficients; reproduces 166/288 chart cells: not used",
    ),
    Erratum(
        "§5.5 limit-wave-height tables",
        "per-ship tables",
        "made by a program that converted the reference hulls' roots with each reference hull's own Lpp; they "
        "contradict §5.4 and the report's own limit-speed tables and reverse the effect of deadrise. The engine "
        "computes limit wave heights with the forward method of §3, so its second table differs from them",
    ),
    Erratum(
        "exship6 row 6 at 1.0 m",
        "27.9 kn",
        "27.82 kn in JCI-2014 mode: the seat's ss is printed to 0.1, and ss 5.55–5.65 gives 28.09–27.55 kn",
    ),
)


def numbers_markdown() -> str:
    """docs/method.md's table of the numbers the code uses, from the code's own constants (rule R8)."""
    from ..method import chart, domain, impact, inverse, roots
    from ..method import constants as k
    from ..method.envelope import LIMITS

    lim = {code: LIMITS[code] for code in LIMITS}
    low, high = domain.DEADRISE_DOMAIN_DEG
    rows = [
        (
            "Limit speed, exact mode: scan step",
            f"{inverse.SPEED_SCAN_STEP_KN:g} kn (at most; the scan divides 0 – service speed evenly)",
        ),
        (
            "Limit speed, exact mode: refinement",
            f"Illinois false position, up to {roots.ILLINOIS_STEPS} steps, then at most "
            f"{roots.BISECTION_STEPS} bisections; converged when the bracket is within {inverse.SPEED_REL_TOLERANCE:g} of the speed "
            f"(relative) or the residual within {roots.ROOT_TOLERANCE:g} G",
        ),
        ("Limit speed, JCI-2014 mode: grid", f"every {inverse.JCI_GRID_STEP_KN:g} kn, linear interpolation"),
        (
            "Band worst case (R1): samples per band",
            f"{chart.BAND_SAMPLES} evenly spaced up to the edge (more in bands wider "
            f"than {chart.BAND_SAMPLES * chart.BAND_SAMPLE_SPACING_M:g} m: at most {chart.BAND_SAMPLE_SPACING_M:g} m apart), plus the previous edge; "
            f"screened on a {inverse.SCREEN_SCAN_STEPS}-step speed scan, then the lowest and the parabola's vertex solved exactly",
        ),
        (
            "Band worst case (R1): tolerance",
            f"no height in the band gives a limit more than {chart.BAND_TOLERANCE_KN:g} kn lower (test)",
        ),
        (
            "Limit wave height: scan",
            f"{inverse.HS_SCAN_STEP_M:g} m steps up to {inverse.HS_SEARCH_MAX_M:g} m, then the same refinement "
            f"to {roots.ROOT_TOLERANCE:g} G / {roots.X_TOLERANCE:g} m relative",
        ),
        (
            "Seat impact: flight scan",
            f"{impact._SCAN_POINTS} points (quadratically spaced), roots to {impact._TOLERANCE:g}",
        ),
        ("Seat impact: danger line", f"impact faster than {impact.DANGER_IMPACT_MPS:g} m/s"),
        (
            "Seat impact: model range (R3)",
            f"accelerations up to {impact.IMPACT_ACCEL_MAX_G:g} G, separations up to "
            f"{impact.IMPACT_SEPARATION_MAX_M:g} m",
        ),
        ("Method domain (R5): deadrise", f"{low:g}–{high:g}° (the API's bound)"),
        (
            "Sea physics (R4): breaking limit",
            f"H/λ ≤ 1/{1 / k.BREAKING_STEEPNESS:g}, λ = g·T1²/2π = {k.DEEP_WATER_WAVELENGTH_PER_T1_SQ:.4f}·T1² m",
        ),
        (
            "Sea physics (R4): steep_sea above",
            f"H/λ = {k.TIED_SEA_STEEPNESS:.5f} (1/{1 / k.TIED_SEA_STEEPNESS:.2f}: T1 < {k.TIED_SEA_T1_PER_SQRT_H:g}·√H)",
        ),
        (
            "Envelope (flagged)",
            f"Lpp {lim['lpp_m'].low:g}–{lim['lpp_m'].high:g} m, Lpp/B {lim['lpp_over_b'].low:g}–{lim['lpp_over_b'].high:g}, "
            f"β {lim['deadrise_deg'].low:g}–{lim['deadrise_deg'].high:g}°, U ≤ {lim['speed_kn'].high:g} kn, "
            f"H1/3 ≤ {lim['hs_m'].high:g} m, T1 ≤ {lim['t1_s'].high:g} s, λ ≤ {lim['wavelength_m'].high:g} m, "
            f"Fn ≤ {lim['froude_extrapolated'].high:g}",
        ),
        (
            "Published charts: exact mode at the edge",
            f"within {EXACT_EDGE_TOLERANCE_KN:g} kn of every printed cell (test)",
        ),
    ]
    lines = ["| what | value in the code |", "|---|---|"] + [f"| {a} | {b} |" for a, b in rows]
    return "\n".join(lines) + "\n"


def errata_markdown() -> str:
    lines = ["| # | where | printed | what the engine uses |", "|---|---|---|---|"]
    lines += [f"| {i} | {e.where} | {e.printed} | {e.used} |" for i, e in enumerate(ERRATA, start=1)]
    return "\n".join(lines) + "\n"


def _cases_markdown(validation_dir: Path) -> str:
    rows = compare_cases(validation_dir)
    checked = [r for r in rows if r.computed is not None]
    worst = max(r.relative_error for r in checked)  # type: ignore[type-var]  # computed rows have an error
    lines = [
        f"Worked cases 1–3 (§4.2.4.8.3): {len(checked)} STEP values computed, all within {worst:.1e} relative of "
        'the printed (or corrected) value; inputs and the inapplicable "ss ≤ 3" lines are listed but not computed.',
        "",
        "| case | quantity | printed | expected | computed | note |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        computed = "—" if r.computed is None else f"{r.computed:.10g}"
        lines.append(f"| {r.case} | {r.quantity} | {r.printed:.10g} | {r.expected:.10g} | {computed} | {r.note} |")
    return "\n".join(lines) + "\n"


def markdown_report(validation_dir: Path = BUNDLED_DIR) -> str:
    """docs/validation.md: every published number against the engine, with the errata explained."""
    return "\n".join(
        [
            "# Validation: every published number against the engine",
            "",
            "Generated by `make docs` from the published numbers (bundled in `backend/safespeed/validation/data/`) by "
            "the same code as the app's /validation page "
            "(`backend/safespeed/validation/compare.py`). Engine: the JCI 2014 simplified method as described in "
            "`docs/method.md`.",
            "",
            "## Worked cases",
            "",
            _cases_markdown(validation_dir),
            "## Published charts and the seat-impact table",
            "",
            markdown_tables(validation_dir),
            "## Errata",
            "",
            errata_markdown(),
        ]
    )


# The /validation page speaks Japanese too: each note and erratum in Japanese, keyed by its English text.
NOTES_JA = {
    "not Eq. 4-2-23; does not apply at ss 8": "式4-2-23ではなく、ss 8 には適用されない",
    "misprint: 1.2959038 (digit 9 dropped)": "誤植：1.2959038（数字の9が脱落）",
    "numbers were computed with T1=5.5 s and H=(T1/3.86)^2=2.030 m": "数値は T1=5.5 秒、H=(T1/3.86)²=2.030 m で計算されている",
    "computed with H=(6.7/3.86)^2=3.0128 m (relation), not 3.0": "H=3.0 ではなく、関係式による H=(6.7/3.86)²=3.0128 m で計算されている",
    "misprint: 16.660419 (as in case 3)": "誤植：16.660419（ケース3の記載どおり）",
}
ERRATA_JA = {
    "STEP 4 deadrise formula": ("STEP 4 のデッドライズ角の式", "A'(LB) を基準とする（計算例はすべてこれを使用）"),
    "Table 4-2-5 Lpp/B of hulls A and B": ("表4-2-5 船型A・BのLpp/B", "5.65 と 3.3（報告書の数値はこれを使用）"),
    "case 1 inputs": ("ケース1の入力", "T1 5.5 秒、H = (5.5/3.86)² = 2.030 m、風浪の関係"),
    "case 2 inputs": ("ケース2の入力", "H = (6.7/3.86)² = 3.0128 m、風浪の関係"),
    "case 1 hull LI, B": ("ケース1の船型 LI・B", "16.660419（ケース3の記載どおり）"),
    "case 1 significant value": ("ケース1の有義値", "1.2959038（数字が脱落）"),
    "case 3 A'(LB, β)": (
        "ケース3の A'(LB, β)",
        "6.484209208（同ケースの STEP 5 の値がこれを必要とする。本エンジンが発見）",
    ),
    'the "ss ≤ 3.0" lines of the cases': (
        "各ケースの「ss ≤ 3.0」の行",
        "式4-2-23（ss 8 で −1.0 倍）ではなく、ss 8 には適用されない：再現しない",
    ),
    "method 2 (Tables 4-2-8/4-2-9)": (
        "方法2（表4-2-8・4-2-9）",
        "係数に誤植があり、166/288セルしか再現しない：使用しない",
    ),
    "§5.5 limit-wave-height tables": (
        "§5.5 の限界波高の表",
        "基準船型ごとの根を各基準船自身の Lpp で換算するプログラムで作られており、§5.4 や報告書自身の制限速力の表と矛盾し、デッドライズ角の効果も逆になっている。本エンジンは §3 の順計算で限界波高を求めるため、表2はそれらと異なる",
    ),
    "exship6 row 6 at 1.0 m": (
        "exship6 第6列・1.0 m",
        "JCI-2014 モードで 27.82 kn：座席の ss は0.1刻みで記載されており、ss 5.55–5.65 では 28.09–27.55 kn",
    ),
}


def validation_report(validation_dir: Path = BUNDLED_DIR) -> dict:
    """The same comparison as JSON, for the /validation page."""
    cases = compare_cases(validation_dir)
    cells = compare_charts(validation_dir)
    return {
        "cases": [
            {
                "case": c.case,
                "quantity": c.quantity,
                "printed": c.printed,
                "expected": c.expected,
                "computed": c.computed,
                "relative_error": c.relative_error,
                "note": c.note,
                "note_ja": NOTES_JA.get(c.note, c.note),
            }
            for c in cases
        ],
        "charts": [
            {
                "vessel": c.vessel,
                "seat_row": c.seat_row,
                "ss": c.ss,
                "band_m": c.band_m,
                "published": c.published,
                "jci2014": c.jci2014,
                "exact": c.exact,
                "jci2014_kn": c.jci2014_kn,
                "exact_kn": c.exact_kn,
                "exact_edge": c.exact_edge,
                "exact_edge_kn": c.exact_edge_kn,
                "worst_hs_m": c.worst_hs_m,
                "band_worst_lower_by_kn": c.band_worst_lower_by_kn,
                "jci2014_matches": c.jci2014_matches_digit,
                "exact_within_tolerance": c.exact_edge_within_tolerance,
            }
            for c in cells
        ],
        "impact": [
            {
                "position": r.position,
                "accel_g": r.accel_g,
                "published_mps": r.published_mps,
                "computed_mps": r.computed_mps,
                "published_m": r.published_m,
                "computed_m": r.computed_m,
            }
            for r in compare_impact(validation_dir)
        ],
        "errata": [
            {
                "where": e.where,
                "printed": e.printed,
                "used": e.used,
                "where_ja": ERRATA_JA.get(e.where, (e.where, e.used))[0],
                "used_ja": ERRATA_JA.get(e.where, (e.where, e.used))[1],
            }
            for e in ERRATA
        ],
        "summary": {
            "chart_cells": len(cells),
            "jci2014_matches": sum(c.jci2014_matches_digit for c in cells),
            "exact_tolerance_kn": EXACT_EDGE_TOLERANCE_KN,
            "exact_within_tolerance": sum(c.exact_edge_within_tolerance for c in cells),
            "band_worst_differs": sum(c.band_worst_lower_by_kn is not None for c in cells),
            "case_values": sum(c.computed is not None for c in cases),
        },
    }
