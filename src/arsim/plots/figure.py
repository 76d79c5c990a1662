"""Figure creation and saving through matplotlib's object API.

A ``matplotlib.figure.Figure`` made directly (not through pyplot) renders with its own
canvas, so arsim never switches the caller's backend (``matplotlib.use``) and draws the
same in a terminal, a notebook or a worker process.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import IO, Any

from arsim.atomic import atomic_write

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


def save(fig: Any, out_stem: Path) -> list[Path]:
    """Write ``fig`` to ``out_stem``.png and .pdf, each through a temporary file."""
    return [save_as(fig, out_stem.with_suffix(f".{fmt}")) for fmt in ("png", "pdf")]


def save_figures(builders: Mapping[str, Callable[[], Any]], out: Path, jobs: int = 1) -> list[Path]:
    """Build each figure (``builders[name]()``) and write it to ``out``/name.png and .pdf,
    on ``jobs`` processes: this one and ``jobs - 1`` forked copies of it (they inherit the
    builders and their data, nothing is pickled), each taking the next figure in the
    order given (put the slowest first). The files, in that order, .png then .pdf.

    Where fork is not available, or a copy fails, the figures are saved here, in turn
    (so the error of a figure that cannot be saved is raised here).
    """
    names = list(builders)
    paths = [out / f"{name}.{fmt}" for name in names for fmt in ("png", "pdf")]
    if jobs > 1 and len(names) > 1 and "fork" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("fork")
        taken = context.Value("i", 0)

        def work() -> None:
            while True:
                with taken.get_lock():
                    i = taken.value
                    taken.value += 1
                if i >= len(names):
                    return
                save(builders[names[i]](), out / names[i])

        copies = [context.Process(target=work) for _ in range(min(jobs, len(names)) - 1)]
        for copy in copies:
            copy.start()
        try:
            work()
        finally:
            for copy in copies:
                copy.join()
        if all(copy.exitcode == 0 for copy in copies):
            return paths
    for name in names:
        save(builders[name](), out / name)
    return paths
