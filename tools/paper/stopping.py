"""Ctrl-C and SIGTERM for the figure and report scripts: a signal stops the script with one
line on stderr and the usual exit status (130 for SIGINT, 143 for SIGTERM), never a
traceback, and never leaves a half-written file (write_atomically). A second signal ends
the process at once.

    stopping.install("figures")          # first thing, before the slow imports
    sys.exit(stopping.run(main, "figures"))
"""

from __future__ import annotations

import os
import signal
import sys
from typing import Callable

_name = "tools/paper"
_installed = False
_in_main = False


class Stopped(BaseException):
    """Raised in the main thread by the first SIGINT/SIGTERM inside `run` (a BaseException,
    so that a script's `except Exception` around one figure does not swallow it)."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def _exit_now(signum, _frame) -> None:
    sys.stderr.write(f"{_name}: stopped by {signal.Signals(signum).name}\n")
    sys.stderr.flush()
    os._exit(128 + signum)


def _first_signal(signum, frame) -> None:
    signal.signal(signal.SIGINT, _exit_now)
    signal.signal(signal.SIGTERM, _exit_now)
    if not _in_main:  # still importing: nothing is written yet
        _exit_now(signum, frame)
    raise Stopped(signum)


def install(name: str) -> None:
    """Handles SIGINT and SIGTERM from now on; `name` prefixes the message. Only the first
    call counts (report.py imports figures.py, which installs them too)."""
    global _name, _installed
    if _installed:
        return
    _installed = True
    _name = name
    signal.signal(signal.SIGINT, _first_signal)
    signal.signal(signal.SIGTERM, _first_signal)


def run(main: Callable[[], int], what_is_kept: str = "") -> int:
    """main()'s status, or 128 + signal after a stop, with `what_is_kept` in the message."""
    global _in_main
    _in_main = True
    try:
        return main()
    except Stopped as stop:
        kept = f"; {what_is_kept}" if what_is_kept else ""
        sys.stderr.write(f"{_name}: stopped by {signal.Signals(stop.signum).name}{kept}\n")
        return 128 + stop.signum
    finally:
        _in_main = False


def write_atomically(path: str, write: Callable[[str], None]) -> None:
    """write(temporary_path), then renames the temporary file to `path`: a stop leaves the
    old file or the new one, never a part."""
    temporary = f"{path}.partial"
    try:
        write(temporary)
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
