"""A progress display on stderr (rich) for long renders: shown only on a terminal, and only
once the work has taken about a second."""

from __future__ import annotations

import contextlib
import sys
import time

DELAY_S = 1.0


@contextlib.contextmanager
def progress_reporter(delay: float = DELAY_S):
    """Yield ``step(message)``; after ``delay`` seconds on a TTY, steps show as a spinner."""
    start = time.monotonic()
    state: dict = {"status": None}
    tty = sys.stderr.isatty()

    def step(message: str) -> None:
        if not tty:
            return
        if state["status"] is None and time.monotonic() - start > delay:
            from rich.console import Console
            state["status"] = Console(stderr=True).status(message)
            state["status"].start()
        elif state["status"] is not None:
            state["status"].update(message)

    try:
        yield step
    finally:
        if state["status"] is not None:
            state["status"].stop()
