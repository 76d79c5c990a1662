"""The sweep summary on small hand-made result tables, checked against hand computations."""

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from arsim.atc.decision import CODES
from arsim.sweep.summary import (
    PARAMETERS,
    histogram_figure,
    sensitivity,
    summarize_sweep,
    summary_markdown,
    write_summary,
)

NAN = math.nan


def _table(rows: list[dict]) -> pd.DataFrame:
    """Result rows with default parameters: only what a test sets varies."""
    base = {
        "case": 0,
        "spacing_s": 120.0,
        "aircraft_to_gap": 3,
        "missed_index": 0,
        "mass_kg": NAN,
        "delta_temp_k": 0.0,
        "spacing_jitter_s": 0.0,
        "flow_seed": 1,
        "ars_feasible": True,
        "time_saving": NAN,
        "fuel_saving": NAN,
        "fuel_saved_kg": NAN,
        "co2_saved_kg": NAN,
        "fallback_code": None,
        "fallback_reason": None,
        "error": None,
    }
    filled = [{**base, "case": i, "flow_seed": 10 + i, **r} for i, r in enumerate(rows)]
    return pd.DataFrame(filled, columns=list(base)).astype({"ars_feasible": bool})


def _ok(saving: float, saved_kg: float, **kw: object) -> dict:
    return {
        "time_saving": saving + 0.1,
        "fuel_saving": saving,
        "fuel_saved_kg": saved_kg,
        "co2_saved_kg": 3.16 * saved_kg,
        **kw,
    }


def _no(code: str, **kw: object) -> dict:
    """An infeasible case: its code, and a message that is never read back."""
    return {"ars_feasible": False, "fallback_code": code, "fallback_reason": f"{code}: 42 s", **kw}


@pytest.fixture
def results() -> pd.DataFrame:
    return _table(
        [
            _ok(0.5, 100.0, aircraft_to_gap=2),
            _ok(0.6, 200.0, aircraft_to_gap=3),
            _ok(0.7, 300.0, aircraft_to_gap=4),
            _no("too_close", aircraft_to_gap=5),
            _no("search_limit", aircraft_to_gap=6),
            _no("search_limit", aircraft_to_gap=7),
            {"ars_feasible": False, "error": "boom", "aircraft_to_gap": 8},
        ]
    )


def test_counts_and_savings(results: pd.DataFrame) -> None:
    s = summarize_sweep(results)
    assert (s["cases"], s["failed"], s["ars_feasible"]) == (7, 1, 3)
    assert s["feasible_fraction"] == pytest.approx(3 / 6)  # the failed case is left out
    fuel = s["fuel_saving"]
    assert fuel["median"] == pytest.approx(0.6)
    assert fuel["mean"] == pytest.approx(0.6)
    assert fuel["p5"] == pytest.approx(0.5 + 0.05 * 2 * 0.1)  # linear: 0.51
    assert fuel["p95"] == pytest.approx(0.69)
    assert s["time_saving"]["median"] == pytest.approx(0.7)
    assert s["fuel_saved_kg"]["median"] == pytest.approx(200.0)
    assert s["co2_saved_kg"]["p95"] == pytest.approx(3.16 * 290.0)
    # 600 kg saved over 6 non-failed cases, the 3 infeasible saving 0
    expected = s["expected_per_missed_approach"]
    assert expected["fuel_saved_kg"] == pytest.approx(100.0)
    assert expected["co2_saved_kg"] == pytest.approx(316.0)


def test_infeasible_cases_are_counted_by_code_not_by_message(results: pd.DataFrame) -> None:
    summary = summarize_sweep(results)
    assert summary["fallback_codes"] == {"search_limit": 2, "too_close": 1}
    text = summary_markdown(summary, sensitivity(results))
    assert f"- 2 × search_limit: {CODES['search_limit']}" in text  # the code's meaning, once


def test_varied_lists_only_varied_parameters(results: pd.DataFrame) -> None:
    assert summarize_sweep(results)["varied"] == ["aircraft_to_gap"]
    two = results.assign(mass_kg=[NAN, 60000.0, *[NAN] * 5], delta_temp_k=range(7))
    assert summarize_sweep(two)["varied"] == ["aircraft_to_gap", "mass_kg", "delta_temp_k"]
    assert "flow_seed" not in PARAMETERS  # varies in every table, never listed


def test_sensitivity_of_a_monotonic_parameter(results: pd.DataFrame) -> None:
    table = sensitivity(results).set_index("parameter")
    assert list(table.index) == ["aircraft_to_gap"]
    row = table.loc["aircraft_to_gap"]
    assert row.spearman_fuel_saving == pytest.approx(1.0)
    assert row.spearman_time_saving == pytest.approx(1.0)
    # non-failed k = 2..7, median 4.5: low half 2, 3, 4 (all feasible), high 5, 6, 7 (none)
    assert row.feasible_fraction_low == pytest.approx(1.0)
    assert row.feasible_fraction_high == pytest.approx(0.0)
    assert row.fuel_saving_median_low == pytest.approx(0.6)
    assert math.isnan(row.fuel_saving_median_high)


def test_sensitivity_few_values_and_too_few_feasible() -> None:
    df = _table(
        [
            _ok(0.5, 1.0, spacing_s=90.0),
            _ok(0.4, 1.0, spacing_s=90.0),
            _no("x", spacing_s=90.0),
            _no("x", spacing_s=150.0),
        ]
    )
    row = sensitivity(df).iloc[0]
    assert row.parameter == "spacing_s"
    assert math.isnan(row.spearman_fuel_saving)  # 2 feasible cases only
    # median of 90, 90, 90, 150 is 90: low is <= 90 (2 of 3 feasible), high > 90
    assert row.feasible_fraction_low == pytest.approx(2 / 3)
    assert row.feasible_fraction_high == pytest.approx(0.0)
    assert row.fuel_saving_median_low == pytest.approx(0.45)


def test_spearman_nan_when_saving_constant() -> None:
    df = _table([_ok(0.5, 1.0, delta_temp_k=float(t)) for t in range(4)])
    row = sensitivity(df).iloc[0]
    assert row.parameter == "delta_temp_k"
    assert math.isnan(row.spearman_fuel_saving)


def test_write_summary(results: pd.DataFrame, tmp_path: Path) -> None:
    out = tmp_path / "summary"
    paths = write_summary(results, out)
    names = ["summary.json", "summary.md", "sensitivity.csv"]
    names += ["savings_histogram.png", "savings_histogram.pdf"]
    assert paths == [out / n for n in names]
    assert all(p.stat().st_size > 0 for p in paths)
    summary = json.loads((out / "summary.json").read_text(), parse_constant=_reject)
    assert summary == summarize_sweep(results)
    md = (out / "summary.md").read_text()
    assert "| fuel saving (%) | 60.0 | 51.0 | 69.0 | 60.0 |" in md
    assert "| aircraft_to_gap | 1.00 (p < 0.001, n 3) | 1.00 | 100.0 | 0.0 | 60.0 | - | - |" in md
    csv = pd.read_csv(out / "sensitivity.csv")
    assert list(csv.parameter) == ["aircraft_to_gap"]
    assert not list(out.glob(".*.tmp"))


def _reject(name: str) -> None:
    raise AssertionError(f"{name} in strict JSON")


NO_FEASIBLE = {
    "all-infeasible": _table([_no("t1", spacing_s=90.0), _no("conflict", spacing_s=150.0)]),
    "empty-rows": _table([]),
    "no-columns": pd.DataFrame(),
}


@pytest.mark.parametrize("name", list(NO_FEASIBLE))
def test_no_feasible_case(name: str) -> None:
    df = NO_FEASIBLE[name]
    summary = summarize_sweep(df)
    json.dumps(summary, allow_nan=False)
    assert summary["ars_feasible"] == 0
    assert summary["fuel_saving"] == {"median": None, "p5": None, "p95": None, "mean": None}
    fuel = summary["expected_per_missed_approach"]["fuel_saved_kg"]
    assert fuel == (0.0 if name == "all-infeasible" else None)
    assert "| fuel saving (%) | - | - | - | - |" in summary_markdown(summary, sensitivity(df))
    fig = histogram_figure(df)
    assert [t.get_text() for ax in fig.axes for t in ax.texts] == ["no feasible case"] * 3


def test_write_summary_without_feasible_case(tmp_path: Path) -> None:
    paths = write_summary(NO_FEASIBLE["all-infeasible"], tmp_path)
    assert len(paths) == 5
    summary = json.loads((tmp_path / "summary.json").read_text(), parse_constant=_reject)
    assert summary["feasible_fraction"] == 0.0
    assert summary["fallback_codes"] == {"t1": 1, "conflict": 1}


def test_sensitivity_gives_p_and_n_and_marks_confounded_parameters() -> None:
    """Mass drawn in step with k over the feasible cases: both are marked confounded, and
    the p-value is scipy's for Spearman's ρ at that n."""
    from scipy.stats import spearmanr

    from arsim.sweep.summary import sensitivity

    k = np.array([1, 2, 3, 4, 5, 6, 7, 8] * 5, dtype=float)
    rng = np.random.default_rng(7)
    mass = 55000.0 + 1000.0 * k + rng.normal(0.0, 300.0, k.size)
    jitter = rng.uniform(0.0, 20.0, k.size)
    fuel = 0.9 - 0.02 * k + rng.normal(0.0, 0.01, k.size)
    results = pd.DataFrame({
        "aircraft_to_gap": k, "mass_kg": mass, "spacing_jitter_s": jitter,
        "ars_feasible": True, "fuel_saving": fuel, "time_saving": fuel, "error": None,
    })  # fmt: skip
    table = sensitivity(results).set_index("parameter")
    assert table.loc["mass_kg", "confounded_with"] == "aircraft_to_gap"
    assert table.loc["aircraft_to_gap", "confounded_with"] == "mass_kg"
    assert table.loc["spacing_jitter_s", "confounded_with"] == ""
    assert table.loc["mass_kg", "n_feasible"] == 40
    expected = spearmanr(jitter, fuel).pvalue
    assert table.loc["spacing_jitter_s", "p_fuel_saving"] == pytest.approx(expected, rel=1e-9)


def test_spearman_rho_and_p_are_scipys_to_the_bit() -> None:
    from scipy.stats import spearmanr

    from arsim.sweep.summary import _spearman_p

    rng = np.random.default_rng(7)
    for n, ties in ((3, False), (12, True), (200, False), (500, True)):
        x = rng.normal(size=n)
        y = 0.4 * x + rng.normal(size=n)
        if ties:  # ranks averaged over equal values
            x, y = np.round(x, 1), np.round(y, 1)
        rho, p = _spearman_p(pd.Series(x), pd.Series(y))
        assert (rho, p) == (float(spearmanr(x, y).statistic), float(spearmanr(x, y).pvalue))
        assert rho == float(pd.Series(x).corr(pd.Series(y), method="spearman"))
    assert _spearman_p(pd.Series([1.0, 2.0, 3.0]), pd.Series([2.0, 4.0, 6.0]))[1] == 0.0
