"""Run a sweep: its chunks on Dask (a LocalCluster, or the scheduler given), or serially.

Each chunk is flown by :func:`arsim.sweep.chunk.run_chunk` wherever Dask puts it and its
rows come back here, where they are written as the chunk's file the moment it lands
(workers need no access to the result directory). Chunks already in the directory are
skipped, so rerunning an interrupted sweep finishes it. A chunk's rows depend only on
the spec and its cases, so the dataset is bit-identical whatever the number of workers.
"""

from __future__ import annotations

import hashlib
import logging
import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pandas as pd

from arsim.airspace import ProcedureFileError, load_procedure
from arsim.errors import ArsimUserError
from arsim.performance import load_performance
from arsim.sweep import dataset
from arsim.sweep.cases import Chunk, chunks, expand
from arsim.sweep.chunk import resolve, run_chunk
from arsim.sweep.spec import SweepSpec

SERIAL = "serial"
LOCAL = "local"


def plan(spec: SweepSpec, base_dir: Path, source: str | None = None) -> list[Chunk]:
    """Every chunk of the sweep, validated here before any worker starts.

    The aircraft, its data and the procedure must load, and every case must make a
    scenario (its mass within the aircraft's envelope); a mistake names the spec's field.
    """
    procedure, bada_dir = resolve(spec, base_dir)
    try:
        performance = load_performance(spec.performance, spec.aircraft, bada_dir)
        load_procedure(procedure)
        cases = expand(spec, performance.coefficients)
    except ArsimUserError as exc:
        if isinstance(exc, ProcedureFileError) and exc.field is not None:
            raise  # a mistake inside the procedure file: its own file and field
        field = exc.field or ("procedure" if isinstance(exc, ProcedureFileError) else None)
        field = None if field is None else field.removeprefix("--").replace("-", "_")
        raise ArsimUserError(exc.reason, source=source, field=field) from None
    return chunks(spec, cases)


def run_sweep(
    spec: SweepSpec,
    base_dir: Path,
    out: Path,
    *,
    scheduler: str = LOCAL,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    connect_timeout_s: float = 10.0,
    source: str | None = None,
) -> pd.DataFrame:
    """Fly every unfinished chunk of the sweep into ``out``; all its results, case order.

    ``scheduler``: ``local`` (a LocalCluster of ``workers`` processes, default one per
    core), ``serial`` (in this process, no Dask), or a Dask scheduler's address.
    ``progress(cases done, cases in all)`` after each chunk, and once at the start.
    ``connect_timeout_s``: how long to try to reach a scheduler given by address;
    ``source``: the spec's file, for error messages.
    """
    if workers is not None and workers < 1:
        raise ArsimUserError(f"must be 1 or more, got {workers}", field="--workers")
    if workers is not None and scheduler not in (LOCAL, SERIAL):
        raise ArsimUserError(
            "sets the size of a local cluster, not of a scheduler's", field="--workers"
        )
    all_chunks = plan(spec, base_dir, source)
    done = dataset.prepare(out, spec, base_dir)
    todo = [c for c in all_chunks if c.index not in done]
    total = sum(len(c.cases) for c in all_chunks)
    count = total - sum(len(c.cases) for c in todo)
    if progress:
        progress(count, total)
    for chunk, rows in _fly(spec, base_dir, todo, scheduler, workers, connect_timeout_s):
        dataset.write_chunk(out, chunk, rows)
        count += len(chunk.cases)
        if progress:
            progress(count, total)
    return dataset.read_results(out)


def _fly(
    spec: SweepSpec,
    base_dir: Path,
    todo: list[Chunk],
    scheduler: str,
    workers: int | None,
    timeout_s: float,
) -> Iterator[tuple[Chunk, pd.DataFrame]]:
    """(chunk, rows) as each chunk finishes."""
    if not todo:
        return
    if scheduler == SERIAL:
        for chunk in todo:
            yield chunk, run_chunk(spec, chunk.cases, base_dir)
        return
    from dask.distributed import as_completed

    tag = hashlib.sha256(spec.fingerprint().encode()).hexdigest()[:12]
    with _client(scheduler, workers, timeout_s) as client:
        futures = {
            client.submit(run_chunk, spec, chunk.cases, base_dir, key=f"arsim-{tag}-{chunk.index}"):
            chunk
            for chunk in todo
        }  # fmt: skip
        for future in as_completed(futures):
            yield futures[future], future.result()


@contextmanager
def _client(scheduler: str, workers: int | None, timeout_s: float) -> Iterator[Any]:
    """A Dask client on a new LocalCluster (closed afterwards) or on the scheduler given."""
    from dask.distributed import Client, LocalCluster

    if scheduler == LOCAL:
        n = workers or os.cpu_count() or 1
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        )
        with cluster, Client(cluster) as client:
            yield client
        return
    try:
        client = Client(scheduler, timeout=f"{timeout_s}s")
    except (OSError, TimeoutError, ValueError) as exc:
        reason = " ".join(str(exc).split()) or type(exc).__name__
        raise ArsimUserError(f"cannot reach {scheduler}: {reason}", field="--scheduler") from None
    with client:
        yield client
