"""Progress of long work: a bar on a terminal, else (a log file, CI) a line every few
seconds with what is done, the rate and the ETA, so a redirected run is never silent."""

from __future__ import annotations

import contextlib
import signal
import threading
import time
from collections.abc import Callable, Iterator

from rich.console import Console

from arsim.cli.options import progress_bar

PROGRESS_EVERY_S = 5.0
"""Seconds between the progress lines printed when stderr is not a terminal."""


@contextlib.contextmanager
def progress_lines(label: str, unit: str, err: Console) -> Iterator[Callable[[int, int], None]]:
    """``progress(done, total)``: a bar on a terminal, else a line every few seconds."""
    if err.is_terminal:
        with progress_bar(label, unit, err, eta=True) as bar:
            task = bar.add_task(unit, total=None)
            yield lambda done, total: bar.update(task, completed=done, total=total)
        return
    lines = _ProgressLines(label, unit, err)
    try:
        yield lines.update
    finally:
        lines.stop()


class _ProgressLines:
    """Every PROGRESS_EVERY_S seconds, one line: units done of all, rate and ETA."""

    def __init__(self, label: str, unit: str, err: Console):
        self.label, self.unit, self.err = label, unit, err
        self.done = self.total = self.first = -1
        self.started = time.monotonic()
        self.lock = threading.Lock()
        self.stopped = threading.Event()
        self.thread = threading.Thread(target=self._run, name="arsim-progress", daemon=True)
        self.thread.start()

    def update(self, done: int, total: int) -> None:
        with self.lock:
            if self.first < 0:  # the cases already done when this run began
                self.first, self.started = done, time.monotonic()
            self.done, self.total = done, total

    def stop(self) -> None:
        self.stopped.set()
        self.thread.join()

    def _run(self) -> None:
        # a Ctrl-C is for the main thread (a pending one waits for it there)
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        while not self.stopped.wait(PROGRESS_EVERY_S):
            line = self.line()
            if line:
                self.err.print(line, markup=False, highlight=False, soft_wrap=True)

    def line(self) -> str | None:
        with self.lock:
            done, total, first = self.done, self.total, self.first
            elapsed = time.monotonic() - self.started
        if total < 0 or done >= total:
            return None
        rate = (done - first) / elapsed if elapsed > 0 else 0.0
        head = f"{self.label}: {done} of {total} {self.unit} ({100 * done / total:.0f} %)"
        if rate <= 0:
            return f"{head}, {_duration(elapsed)} in, rate and ETA to come"
        return f"{head}, {rate:.3g} {self.unit}/s, ETA {_duration((total - done) / rate)}"


def _duration(seconds: float) -> str:
    """``42 s``, ``7 min 5 s``, ``3 h 20 min``."""
    s = round(seconds)
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60} s"
    return f"{s // 3600} h {s % 3600 // 60} min"
