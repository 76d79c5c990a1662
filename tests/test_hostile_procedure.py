"""Hostile procedure files (issue 17): each case ends in seconds with one line, exit 2.

Cases are built by editing the bundled procedure, exported to ``tmp_path``; each test
runs the CLI in-process under a time bound (:mod:`hostile`).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from arsim.airspace import bundled_text
from arsim.bounds import MAX_INPUT_FILE_BYTES
from arsim.specfile import parse_yaml
from arsim.sweep.spec import load_spec
from hostile import arsim

GOOD = bundled_text("lemg-rwy13")
LOJAS = "{name: LOJAS,  x_m:  32115.94, y_m:  57950.47,"


def write(tmp_path: Path, *edits: tuple[str, str], text: str = GOOD) -> Path:
    """The bundled procedure with each (old, new) replaced once, as tmp_path/proc.yaml."""
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new, 1)
    path = tmp_path / "proc.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def check(tmp_path: Path, *edits: tuple[str, str]):  # type: ignore[no-untyped-def]
    path = write(tmp_path, *edits)
    return arsim("procedure", "check", str(path), cwd=tmp_path, seconds=10)


# --- what is read ------------------------------------------------------------------------


def test_dev_zero_is_refused_not_read(tmp_path: Path) -> None:
    arsim("procedure", "check", "/dev/zero", cwd=tmp_path, seconds=5).refused(
        "/dev/zero", "character device", "only regular files"
    )


def test_fifo_is_refused_not_opened(tmp_path: Path) -> None:
    fifo = tmp_path / "proc.yaml"
    os.mkfifo(fifo)
    arsim("procedure", "check", str(fifo), cwd=tmp_path, seconds=5).refused("FIFO")
    arsim("simulate", "--procedure", str(fifo), "--out", "o", cwd=tmp_path, seconds=5).refused(
        "FIFO"
    )


def test_file_above_the_size_limit_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "proc.yaml"
    with path.open("wb") as f:
        f.truncate(MAX_INPUT_FILE_BYTES + 1)  # sparse: no 10 MiB written
    arsim("procedure", "check", str(path), cwd=tmp_path, seconds=5).refused("too large", "MiB")


def test_sweep_spec_fifo_is_refused(tmp_path: Path) -> None:
    fifo = tmp_path / "spec.yaml"
    os.mkfifo(fifo)
    arsim("sweep", "run", str(fifo), "--out", "o", cwd=tmp_path, seconds=5).refused("FIFO")


# --- YAML 1.2 numbers -------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "value"),
    [("1e3", 1000.0), ("1E-2", 0.01), ("+2e2", 200.0), ("1.5e3", 1500.0), ("12", 12)],
)
def test_yaml_1_2_floats_are_numbers(text: str, value: float) -> None:
    data = parse_yaml(f"a: {text}\nb: 1e\n", "t", kind="a test")
    assert data == {"a": value, "b": "1e"}
    assert type(data["a"]) is type(value)


def test_sweep_spec_accepts_exponent_without_dot(tmp_path: Path) -> None:
    path = tmp_path / "spec.yaml"
    path.write_text("name: s\nprocedure: lemg-rwy13\ndraws: 1\nparameters:\n  spacing_s: 9e1\n")
    spec, _ = load_spec(path)
    assert spec.parameters.spacing_s == 90.0
