"""``arsim report``: the HTML page, opened in a real headless browser where one is installed."""

import shutil
from html.parser import HTMLParser
from pathlib import Path

import pytest

from arsim.cli import main

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMEDRIVER = shutil.which("chromedriver")


@pytest.fixture(scope="module")
def ars_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("ars")
    with pytest.raises(SystemExit):
        main(["simulate", "--missed-approach", "ars", "--out", str(out)])
    with pytest.raises(SystemExit) as stop:
        main(["report", str(out)])
    assert stop.value.code in (0, None)
    return out


class _External(HTMLParser):
    """Collects the resources a page would fetch: script src, link href, img src."""

    def __init__(self) -> None:
        super().__init__()
        self.fetched: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        for name, value in attrs:
            if name in ("src", "href") and value and not value.startswith("data:"):
                self.fetched.append(f"{tag} {value}")


def test_the_page_is_self_contained(ars_dir: Path) -> None:
    page = (ars_dir / "report.html").read_text()
    parser = _External()
    parser.feed(page)
    assert parser.fetched == []  # no script, stylesheet or image from elsewhere: opens offline
    assert page.count('class="plotly-graph-div"') == 2  # top view and 3D view
    assert "ARS waypoints" in page and "ghost" in page
    assert "MAPt to MAPt 450 s" in page


def test_bad_directories_get_one_line(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    for args in (["report", str(tmp_path / "missing")], ["report", str(tmp_path)]):
        with pytest.raises(SystemExit) as stop:
            main(args)
        err = capsys.readouterr().err
        assert stop.value.code == 2 and err.startswith("error: ") and err.count("\n") == 1
    assert not (tmp_path / "report.html").exists()


@pytest.mark.skipif(not (CHROMIUM and CHROMEDRIVER), reason="needs chromium and chromedriver")
def test_the_page_draws_in_a_headless_browser(ars_dir: Path, tmp_path: Path) -> None:
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.support.ui import WebDriverWait

    options = Options()
    options.binary_location = str(CHROMIUM)
    for flag in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-sync",
        "--disable-component-update",
        "--disable-dev-shm-usage",
        f"--user-data-dir={tmp_path / 'profile'}",
    ):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(str(CHROMEDRIVER)), options=options)
    try:
        driver.set_window_size(1200, 900)
        driver.get((ars_dir / "report.html").as_uri())
        count = "return document.querySelectorAll('.js-plotly-plot .main-svg').length"
        # plotly draws after the page has loaded: wait (bounded) for both plots
        WebDriverWait(driver, 60).until(lambda d: d.execute_script(count) >= 2)
        drawn = driver.execute_script(count)
        errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
        shot = tmp_path / "report.png"
        driver.save_screenshot(str(shot))
    finally:
        driver.quit()
    assert drawn >= 2
    assert errors == []
    assert shot.stat().st_size > 20_000
