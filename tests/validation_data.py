"""Access to the steering side's published numbers (../shared/ beside the repository)."""

from __future__ import annotations

import csv
import os
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]
SHARED_DIR = Path(os.environ.get("SAFESPEED_SHARED_DIR", REPO_ROOT.parent / "shared"))
VALIDATION_DIR = SHARED_DIR / "validation"
METHOD_DIR = SHARED_DIR / "method"


def read_csv(path: Path) -> list[dict[str, str]]:
    if not path.exists():
        # Never skip: the published numbers are what the engine is judged by.
        raise FileNotFoundError(f"{path} is missing; set SAFESPEED_SHARED_DIR to the shared/ folder")
    with path.open(newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def particulars() -> dict[str, dict[str, float]]:
    return {
        row["vessel"]: {
            "lpp_m": float(row["Lpp_m"]),
            "beam_m": float(row["B_m"]),
            "deadrise_deg": float(row["beta_deg"]),
            "service_speed_kn": float(row["service_speed_kn"]),
        }
        for row in read_csv(VALIDATION_DIR / "particulars.csv")
    }


def published_chart(vessel: str) -> list[dict[str, str]]:
    return read_csv(VALIDATION_DIR / f"limit_speed_{vessel}.csv")


PUBLISHED_BANDS_M = (0.5, 1.0, 1.5, 2.0)
