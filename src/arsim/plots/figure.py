"""Figure creation and saving through matplotlib's object API.

A ``matplotlib.figure.Figure`` made directly (not through pyplot) renders with its own
canvas, so arsim never switches the caller's backend (``matplotlib.use``) and draws the
same in a terminal, a notebook or a worker process.
"""

from __future__ import annotations

import io
import multiprocessing
import queue
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import IO, Any

from arsim.atomic import atomic_write, atomic_write_bytes

FORMATS = {".png": "png", ".pdf": "pdf", ".svg": "svg"}
"""Figure file formats by suffix."""

DPI = 130
"""Resolution of raster figures, dots per inch."""


def new_figure(**kwargs: Any) -> Any:
    """A matplotlib Figure with the constrained layout (keyword arguments as Figure's)."""
    from matplotlib.figure import Figure

    kwargs.setdefault("layout", "constrained")
    return Figure(**kwargs)


def _saver(fig: Any, fmt: str) -> Callable[[IO[bytes]], Any]:
    return lambda fh: fig.savefig(fh, format=fmt, dpi=DPI)


def save_as(fig: Any, out: Path) -> Path:
    """Write ``fig`` to ``out`` (.png, .pdf or .svg, by its suffix) through a temporary file."""
    return atomic_write(out, _saver(fig, FORMATS[out.suffix.lower()]))


def rendered(fig: Any) -> tuple[bytes, bytes]:
    """``fig`` as PNG and PDF bytes. The layout is solved once, for the PNG, and kept for
    the PDF (solving it is about a third of drawing a figure)."""
    png, pdf = io.BytesIO(), io.BytesIO()
    fig.savefig(png, format="png", dpi=DPI)
    fig.set_layout_engine("none")
    fig.savefig(pdf, format="pdf", dpi=DPI)
    return png.getvalue(), pdf.getvalue()


def save(fig: Any, out_stem: Path) -> list[Path]:
    """Write ``fig`` to ``out_stem``.png and .pdf, each through a temporary file."""
    return _write(out_stem, rendered(fig))


def _write(out_stem: Path, files: tuple[bytes, bytes]) -> list[Path]:
    return [
        atomic_write_bytes(out_stem.with_suffix(f".{fmt}"), data)
        for fmt, data in zip(("png", "pdf"), files, strict=True)
    ]


def save_figures(builders: Mapping[str, Callable[[], Any]], out: Path, jobs: int = 1) -> list[Path]:
    """Build each figure (``builders[name]()``) and write it to ``out``/name.png and .pdf,
    on ``jobs`` processes (see :class:`Figures`). The files, in that order, .png then .pdf."""
    figures = Figures(builders, jobs - 1)
    return figures.save(out)


class Figures:
    """Figures drawn by ``copies`` forked copies of this process while it goes on with
    other work: they inherit the builders and their data (nothing is pickled), each takes
    the next figure in the order given (put the slowest first) and sends back its bytes;
    :meth:`save` draws here the ones no copy took, and those given to it, then writes
    every file. Nothing is written before :meth:`save`, so a run that fails on the way
    leaves no figure of it behind.

    Where fork is not available, or a copy fails, the figures are drawn here, in turn (so
    the error of a figure that cannot be drawn is raised here).
    """

    def __init__(self, builders: Mapping[str, Callable[[], Any]], copies: int = 1):
        self.builders = dict(builders)
        names = list(self.builders)
        copies = min(copies, len(names) - 1)
        self._copies: list[Any] = []
        if copies < 1 or "fork" not in multiprocessing.get_all_start_methods():
            self._taken, self._results = None, None
            return
        # matplotlib is not imported here first: each copy imports it while this
        # process goes on (this one imports it when it draws).
        context = multiprocessing.get_context("fork")
        self._taken = context.Value("i", 0)
        self._results = context.Queue()
        self._copies = [context.Process(target=self._work, daemon=True) for _ in range(copies)]
        for copy in self._copies:
            copy.start()

    def _next(self) -> int:
        """The index of the next figure no process has taken (len(builders): none left)."""
        if self._taken is None:
            return len(self.builders)
        with self._taken.get_lock():
            i = int(self._taken.value)
            self._taken.value = i + 1
        return i

    def _work(self) -> None:  # in a copy
        names = list(self.builders)
        while (i := self._next()) < len(names):
            assert self._results is not None
            self._results.put((names[i], rendered(self.builders[names[i]]())))

    def save(
        self, out: Path, more: Mapping[str, Callable[[], Any]] | None = None
    ) -> list[Path]:
        """Draw what is left here and write every figure (those of ``more`` last) to
        ``out``/name.png and .pdf; the paths, in the builders' order."""
        names = list(self.builders)
        done: dict[str, tuple[bytes, bytes]] = {}
        while (i := self._next()) < len(names):
            done[names[i]] = rendered(self.builders[names[i]]())
        for name, build in (more or {}).items():
            done[name] = rendered(build())
        done.update(self._collect(len(names) + len(more or {}) - len(done)))
        for name in names:  # what a failed copy had taken
            if name not in done:
                done[name] = rendered(self.builders[name]())
        return [path for name in [*names, *(more or {})] for path in _write(out / name, done[name])]

    def _collect(self, expected: int) -> dict[str, tuple[bytes, bytes]]:
        """The figures the copies drew, until they are all in or every copy has ended."""
        got: dict[str, tuple[bytes, bytes]] = {}
        if self._results is None:
            return got
        while len(got) < expected:
            try:
                name, files = self._results.get(timeout=0.05)
                got[name] = files
            except queue.Empty:
                if not any(copy.is_alive() for copy in self._copies) and self._results.empty():
                    break
        for copy in self._copies:
            copy.join()
        return got
