"""What the tests share: the command-line renderer built beside the package."""

import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture
def caustic_binary():
    """The path of the `caustic` binary (``$CAUSTIC_BIN``, else target/release/caustic).

    Missing, it skips the test, or fails it under CI, which builds the binary first.
    """
    exe = os.environ.get("CAUSTIC_BIN") or str(ROOT / "target" / "release" / "caustic")
    if not os.path.exists(exe):
        if os.environ.get("CI"):
            pytest.fail(f"no caustic binary at {exe} (CI builds it before these tests)")
        pytest.skip(f"no caustic binary at {exe}: build it with cargo build --release")
    return exe
