"""A sweep's result directory: the spec it holds, one Parquet file per finished chunk.

``DIR/sweep.json`` is the spec (canonical JSON) the results belong to, with the arsim
version that flew them and the directory the spec's relative paths start from; a rerun
with another spec or version is refused rather than mixed in.
``DIR/results/part-NNNNN.parquet`` holds chunk NNNNN's rows, written atomically (a
temporary file, then a rename), so a file that exists is complete and a killed sweep
loses at most the chunks it was flying.
``DIR/results`` reads as one Parquet dataset (``pandas.read_parquet(DIR / "results")``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from arsim import __version__
from arsim.atomic import atomic_write, atomic_write_bytes
from arsim.errors import ArsimUserError
from arsim.sweep.cases import Chunk
from arsim.sweep.chunk import TEXT_COLUMNS
from arsim.sweep.spec import SweepSpec

SPEC_FILE = "sweep.json"
RESULTS = "results"
PART_GLOB = "part-*.parquet"


def prepare(out: Path, spec: SweepSpec, base_dir: Path) -> set[int]:
    """Create ``out`` for ``spec``'s results, or check it holds them; the chunks finished."""
    if out.exists() and not out.is_dir():
        raise ArsimUserError(f"{out} exists and is not a directory", field="--out")
    out.mkdir(parents=True, exist_ok=True)
    (out / RESULTS).mkdir(exist_ok=True)
    stored = out / SPEC_FILE
    wanted = {"arsim_version": __version__, "spec": json.loads(spec.fingerprint())}
    if stored.exists():
        held = _read_json(stored)
        held = {key: held.get(key) for key in wanted}  # where the spec was is no matter
        if held != wanted:
            keys = _differences(held, wanted)
            differ = f"{', '.join(keys)} differ{'s' if len(keys) == 1 else ''}"
            raise ArsimUserError(
                f"{out} holds the results of another sweep ({differ}); give another "
                "directory, or the spec it was made with",
                field="--out",
            )
    elif finished(out):
        raise ArsimUserError(f"{out} holds result files but no {SPEC_FILE}", field="--out")
    else:
        data = {**wanted, "base_dir": str(base_dir.resolve())}
        atomic_write_bytes(stored, (json.dumps(data, indent=2, sort_keys=True) + "\n").encode())
    for stale in (out / RESULTS).glob(".part-*.tmp"):  # left by a sweep killed while writing
        stale.unlink(missing_ok=True)
    return finished(out)


def stored_spec(out: Path) -> tuple[SweepSpec, Path, str]:
    """The spec of the sweep in ``out``, its base directory and the arsim version it used."""
    if not (out / SPEC_FILE).is_file():
        raise ArsimUserError(f"{out} is not a sweep's result directory (no {SPEC_FILE})")
    data = _read_json(out / SPEC_FILE)
    try:
        spec = SweepSpec.model_validate(data["spec"])
        return spec, Path(data["base_dir"]), str(data["arsim_version"])
    except (KeyError, TypeError, ValueError):
        raise ArsimUserError("is not a sweep spec", source=str(out / SPEC_FILE)) from None


def finished(out: Path) -> set[int]:
    """Indices of the chunks whose result file exists."""
    return {int(p.stem.removeprefix("part-")) for p in (out / RESULTS).glob(PART_GLOB)}


def write_chunk(out: Path, chunk: Chunk, rows: pd.DataFrame) -> Path:
    """Write one chunk's rows atomically, the text columns as strings even when all None

    (so that every file of the dataset has the same schema)."""
    table = pa.Table.from_pandas(rows, preserve_index=False)
    for name in TEXT_COLUMNS:
        i = table.schema.get_field_index(name)
        table = table.set_column(i, name, table.column(i).cast(pa.large_string()))
    return atomic_write(out / RESULTS / chunk.file_name, lambda fh: pq.write_table(table, fh))


def read_results(out: Path) -> pd.DataFrame:
    """Every finished case of the sweep in ``out``, in case order (one row per case)."""
    if not (out / SPEC_FILE).is_file():
        raise ArsimUserError(f"{out} is not a sweep's result directory (no {SPEC_FILE})")
    parts = sorted((out / RESULTS).glob(PART_GLOB))
    if not parts:
        raise ArsimUserError(f"{out} holds no finished chunk yet")
    df = pd.concat([pd.read_parquet(p) for p in parts], ignore_index=True)
    if df["case"].duplicated().any():
        raise ArsimUserError(
            f"{out} holds case {df['case'][df['case'].duplicated()].iloc[0]} twice"
        )
    return df.sort_values("case", kind="stable").reset_index(drop=True)


def _read_json(path: Path) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ArsimUserError(f"cannot be read: {exc}", source=str(path)) from None
    if not isinstance(data, dict):
        raise ArsimUserError("is not a sweep spec", source=str(path))
    return data


def _differences(a: Any, b: Any, prefix: str = "") -> list[str]:
    """The dotted paths of the keys where two JSON values differ."""
    if not (isinstance(a, dict) and isinstance(b, dict)):
        return [prefix.rstrip(".") or "the spec"]
    out: list[str] = []
    for key in sorted(set(a) | set(b)):
        if a.get(key) != b.get(key):
            out += _differences(a.get(key), b.get(key), f"{prefix}{key}.")
    return out
