"""Shared test setup: tests marked ``mesa`` need Mesa (PyOpenGL + OSMesa).

Without Mesa they are skipped, with the reason, unless ``FFLIGHT_REQUIRE_MESA=1``: then
each of them fails with the reason (a CI job that means to run the conformance tests must
not pass by skipping them).  OpenGL is imported only when a ``mesa`` test is about to run.
"""

import os

import pytest

REQUIRE_MESA = os.environ.get("FFLIGHT_REQUIRE_MESA", "") == "1"


def _mesa_missing(item):
    """The reason Mesa cannot be used, for an item marked ``mesa``; None otherwise."""
    if item.get_closest_marker("mesa") is None:
        return None
    from fflight.oracle import mesa
    return mesa.unavailable_reason()


def pytest_runtest_setup(item):
    reason = _mesa_missing(item)
    if reason is not None and not REQUIRE_MESA:
        pytest.skip(f"Mesa is unavailable: {reason}")


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_call(item):
    # Failing here, in the call phase, reports the test as FAILED (not a setup error).
    # The mesa tests therefore use no fixture that touches GL.
    reason = _mesa_missing(item)
    if reason is not None:
        pytest.fail(f"FFLIGHT_REQUIRE_MESA=1 but Mesa is unavailable: {reason}", pytrace=False)


def pytest_collection_modifyitems(session, config, items):
    """Run the tests that draw with OSMesa last: an EGL context made after OSMesa has drawn
    in the same process corrupts Mesa's memory (Mesa 22.3), whatever order the files are named in."""
    items.sort(key=lambda item: item.get_closest_marker("osmesa_draw") is not None)
