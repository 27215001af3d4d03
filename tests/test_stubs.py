"""The type stubs of the compiled module (python/kitevtol/_core.pyi) match it: mypy's
stubtest imports kitevtol._core and compares every name, signature and base class."""

from __future__ import annotations

import pathlib
import subprocess
import sys

import pytest


@pytest.mark.slow
def test_core_stubs_match_the_extension() -> None:
    allowlist = pathlib.Path(__file__).with_name("stubtest_allowlist.txt")
    out = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "kitevtol._core", "--allowlist", str(allowlist)], capture_output=True, text=True, timeout=900
    )
    assert out.returncode == 0, out.stdout + out.stderr
