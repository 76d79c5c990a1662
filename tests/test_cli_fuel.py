"""``arsim fuel`` as a user runs it: numbers, JSON, and one-line errors with exit status 2."""

import json
import shutil
from pathlib import Path

import pytest

from arsim.cli import main
from arsim.performance import Bada3Performance
from arsim.units import FT, KT


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as stop:
        main(list(argv))
    out, err = capsys.readouterr()
    return int(stop.value.code or 0), out, err


def test_json_output_matches_the_library(
    capsys: pytest.CaptureFixture[str], a320: Bada3Performance
) -> None:
    code, out, _ = run(capsys, "fuel", "--tas-kt", "230", "--alt-ft", "3000", "--json")
    assert code == 0
    result = json.loads(out)
    assert {"config", "thrust_n", "fuel_kg_min", "fuel_kg_s"} <= result.keys()
    thrust = a320.thrust(230 * KT, 0.0, 0.0, 3000 * FT, 0.0, 58000.0)
    assert result["config"] == "CR"
    assert result["thrust_n"] == pytest.approx(thrust)
    assert result["fuel_kg_s"] == pytest.approx(a320.fuel_flow(230 * KT, 3000 * FT, 0.0, thrust))
    assert result["fuel_kg_min"] == pytest.approx(35.5, abs=0.15)  # PTF, FL30, nominal mass


def test_table_output_and_climb_configuration(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(
        capsys,
        "fuel",
        "--tas-kt",
        "180",
        "--alt-ft",
        "1500",
        "--vs-fpm",
        "1500",
        "--bank-deg",
        "15",
        "--mass-kg",
        "60000",
    )
    assert code == 0
    assert "IC" in out and "kg/min" in out and "demo" in out


def test_user_bada_directory(
    capsys: pytest.CaptureFixture[str], demo_dir: Path, tmp_path: Path
) -> None:
    shutil.copytree(demo_dir, tmp_path / "bada")
    code, out, _ = run(
        capsys,
        "fuel",
        "--tas-kt",
        "230",
        "--alt-ft",
        "3000",
        "--json",
        "--bada-dir",
        str(tmp_path / "bada"),
    )
    assert code == 0
    assert json.loads(out)["data"] == "user"


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["--tas-kt", "-5", "--alt-ft", "3000"], "--tas-kt: must be positive"),
        (["--tas-kt", "0", "--alt-ft", "3000"], "--tas-kt: must be positive"),
        (["--tas-kt", "abc", "--alt-ft", "3000"], "--tas-kt"),
        (
            ["--tas-kt", "230", "--alt-ft", "3000", "--mass-kg", "90000"],
            "--mass-kg: 90000 kg is outside",
        ),
        (["--tas-kt", "230", "--alt-ft", "3000", "--aircraft", "ZZZZ"], "--aircraft: ZZZZ"),
        (["--tas-kt", "230", "--alt-ft", "3000", "--bada-dir", "/nonexistent"], "--bada-dir"),
        (["--tas-kt", "230", "--alt-ft", "90000"], "--alt-ft"),
        (["--tas-kt", "230", "--alt-ft", "3000", "--bank-deg", "95"], "--bank-deg"),
        (["--tas-kt", "100", "--alt-ft", "3000", "--vs-fpm", "20000"], "--vs-fpm"),
        (["--alt-ft", "3000"], "--tas-kt"),
    ],
)
def test_user_mistakes_get_one_line_and_status_2(
    capsys: pytest.CaptureFixture[str], args: list[str], expected: str
) -> None:
    code, out, err = run(capsys, "fuel", *args)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("error: ")
    assert expected in err
    assert "Traceback" not in err


def test_malformed_bada_directory(
    capsys: pytest.CaptureFixture[str], demo_dir: Path, tmp_path: Path
) -> None:
    shutil.copytree(demo_dir, tmp_path / "bada")
    (tmp_path / "bada" / "J2M___.OPF").write_text("CD nothing useful\n")
    code, _, err = run(
        capsys, "fuel", "--tas-kt", "230", "--alt-ft", "3000", "--bada-dir", str(tmp_path / "bada")
    )
    assert code == 2
    assert "J2M___.OPF" in err and err.count("\n") == 1
