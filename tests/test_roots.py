"""arsim.roots.brentq against scipy.optimize.brentq: the same points visited, the same root."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq as scipy_brentq

from arsim.roots import brentq

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)


def _visits(solver, f, a, b, **kw):
    """The root ``solver`` returns and every point at which it asked for f."""
    seen: list[float] = []

    def g(x: float) -> float:
        seen.append(x)
        return f(x)

    return solver(g, a, b, **kw), seen


@settings(max_examples=300, deadline=None)
@given(
    c=st.lists(finite, min_size=4, max_size=4),
    a=finite,
    width=st.floats(1e-3, 1e3),
    xtol=st.sampled_from([2e-12, 1e-6, 0.01, 0.5]),
)
def test_same_visits_and_root_as_scipy(c, a, width, xtol):
    def f(x: float) -> float:  # a cubic, and a kink as the planner's mismatch has
        return ((c[0] * x + c[1]) * x + c[2]) * x + c[3] + 5.0 * abs(x - a - width / 3.0)

    b = a + width
    if f(a) * f(b) > 0:
        return
    mine = _visits(brentq, f, a, b, xtol=xtol)
    theirs = _visits(scipy_brentq, f, a, b, xtol=xtol)
    assert mine == theirs  # bit for bit: the same floats in the same order


def test_planner_like_brackets_and_tolerances():
    """A bracket given high to low, as the planner gives it, and a root at an end."""
    f = math.tanh
    assert brentq(f, 3.0, -2.0, xtol=0.5) == scipy_brentq(f, 3.0, -2.0, xtol=0.5)
    assert brentq(lambda x: x, 0.0, 1.0) == 0.0
    assert brentq(lambda x: x - 1.0, 0.0, 1.0) == 1.0


@pytest.mark.parametrize(
    ("f", "kw", "error", "match"),
    [
        (lambda x: x * x + 1.0, {}, ValueError, "different signs"),
        (lambda x: math.nan if x > 0.1 else x - 0.5, {}, ValueError, "NaN"),
        (lambda x: x, {"xtol": 0.0}, ValueError, "xtol"),
        (lambda x: x, {"rtol": 1e-17}, ValueError, "rtol"),
        (lambda x: x - 0.3, {"maxiter": 1, "xtol": 1e-15}, RuntimeError, "convergence"),
    ],
)
def test_refusals(f, kw, error, match):
    with pytest.raises(error, match=match):
        brentq(f, -1.0, 1.0, **kw)
