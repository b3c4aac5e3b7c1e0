"""R7, engine identity: engine_version = package version + a short hash of the method's source (its
coefficient tables included). The recorded hash below must be updated deliberately when the method
changes, which is when stored charts are re-issued (`safespeed reissue-charts`)."""

import shutil
from pathlib import Path

from safespeed import __version__
from safespeed.engine_identity import ENGINE_VERSION, METHOD_DIR, METHOD_SOURCE_HASH, method_source_hash
from safespeed.method import Hull, SeatRow, build_chart

RECORD = Path(__file__).with_name("engine_source_hash.txt")


def test_the_recorded_hash_is_the_methods():
    recorded = RECORD.read_text(encoding="utf-8").strip()
    assert METHOD_SOURCE_HASH == recorded, (
        f"the method's source changed (hash {METHOD_SOURCE_HASH}, recorded {recorded}): its charts change "
        f"engine version and will be re-issued. If that is meant, write {METHOD_SOURCE_HASH} into {RECORD.name}."
    )


def test_engine_version_is_the_package_version_and_the_hash():
    assert ENGINE_VERSION == f"{__version__}+{METHOD_SOURCE_HASH}" and len(METHOD_SOURCE_HASH) == 12
    chart = build_chart(Hull(20.0, 4.0, 12.5), [SeatRow(7.0)], 34.5).as_dict()
    assert chart["engine_version"] == ENGINE_VERSION


def test_any_change_to_a_source_file_or_a_coefficient_changes_the_hash(tmp_path):
    copy = tmp_path / "method"
    shutil.copytree(METHOD_DIR, copy, ignore=shutil.ignore_patterns("__pycache__"))
    assert method_source_hash(copy) == METHOD_SOURCE_HASH  # deterministic, wherever the files are
    table = copy / "coefficients.py"
    original = table.read_bytes()
    table.write_bytes(original.replace(b"(0.0, 12.31, -31.557, 35.062, 9.7237)", b"(0.0, 12.31, -31.557, 35.062, 9.7238)"))
    assert table.read_bytes() != original and method_source_hash(copy) != METHOD_SOURCE_HASH
    table.write_bytes(original.replace(b"\n", b"\r\n"))  # a checkout with CRLF line ends is the same engine
    assert method_source_hash(copy) == METHOD_SOURCE_HASH
    (copy / "new_part.py").write_text("X = 1\n", encoding="utf-8")
    assert method_source_hash(copy) != METHOD_SOURCE_HASH
