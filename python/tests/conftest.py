"""Shared test helpers: the repository's reference files, and the `cascade` binary."""

from __future__ import annotations

import csv
import os
import shutil
from pathlib import Path
from typing import Dict, List, Optional

import pytest

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "crates" / "cascade" / "tests" / "data"


def rows(name: str) -> List[Dict[str, str]]:
    """The rows of a reference CSV of crates/cascade/tests/data ('#' lines are comments)."""
    with open(DATA / name, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def num(r: Dict[str, str], key: str) -> Optional[float]:
    v = r.get(key, "")
    return float(v) if v not in ("", None) else None


def binary() -> Optional[str]:
    """The cascade binary: $CASCADE_BIN, else the workspace's release build."""
    b = os.environ.get("CASCADE_BIN") or str(REPO / "target" / "release" / "cascade")
    return b if os.path.exists(b) else shutil.which("cascade")


@pytest.fixture
def cascade_bin() -> str:
    b = binary()
    if b is None:
        pytest.skip("no cascade binary (cargo build --release, or set CASCADE_BIN)")
    return b
