"""``arsim --version`` prints the package version and exits 0."""

import pytest

import arsim
from arsim.cli import main


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code in (0, None)
    assert capsys.readouterr().out.strip() == f"arsim {arsim.__version__}"
