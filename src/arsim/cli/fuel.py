"""``arsim fuel``: thrust and fuel flow of one flight state (the paper's Algorithms 1-2)."""

from __future__ import annotations

import json
import math
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from arsim.cli import options
from arsim.errors import InputRangeError
from arsim.units import FPM, FT, KT


def fuel(
    tas_kt: Annotated[float, typer.Option(help="True airspeed, kt.")],
    alt_ft: Annotated[float, typer.Option(help="Altitude (ISA pressure altitude), ft.")],
    vs_fpm: Annotated[float, typer.Option(help="Vertical speed, ft/min (< 0 descending).")] = 0.0,
    accel_kt_s: Annotated[float, typer.Option(help="Rate of change of TAS, kt/s.")] = 0.0,
    mass_kg: Annotated[
        float | None, typer.Option(help="Mass, kg (default: the model's reference mass).")
    ] = None,
    bank_deg: Annotated[float, typer.Option(help="Bank angle, degrees.")] = 0.0,
    isa_offset_k: Annotated[float, typer.Option(help="ISA temperature offset, K.")] = 0.0,
    aircraft: options.Aircraft = "A320",
    performance: options.Performance = "bada3",
    bada_dir: options.BadaDir = None,
    strict_paper: Annotated[
        bool, typer.Option(help="Algorithm 2 exactly as printed: no idle floor, no Cfcr.")
    ] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
) -> None:
    """Thrust and fuel flow of one flight state (BADA 3 total-energy model, or OpenAP)."""
    from arsim.performance import (
        CONFIG_NAMES,
        Bada3Performance,
        PerformanceModel,
        load_performance,
    )

    if performance == "bada3":
        perf: PerformanceModel = Bada3Performance.load(
            aircraft, bada_dir, strict_paper=strict_paper
        )
    elif strict_paper:
        raise InputRangeError("is an option of the bada3 model", field="--strict-paper")
    else:
        perf = load_performance(performance, aircraft, bada_dir)
    c = perf.coefficients
    mass = c.reference_mass if mass_kg is None else mass_kg
    _check(tas_kt > 0, "--tas-kt", f"must be positive, got {tas_kt:g}")
    _check(abs(vs_fpm * FPM) < tas_kt * KT, "--vs-fpm", "must be smaller than the airspeed")
    _check(
        -2000 <= alt_ft <= c.max_alt_ft,
        "--alt-ft",
        f"must be within -2000..{c.max_alt_ft:.0f} ft (the {c.aircraft} envelope)",
    )
    _check(
        c.min_mass <= mass <= c.max_mass,
        "--mass-kg",
        f"{mass:g} kg is outside the {c.aircraft} envelope {c.min_mass:.0f}-{c.max_mass:.0f} kg",
    )
    _check(abs(bank_deg) < 90, "--bank-deg", f"must be within -90..90 degrees, got {bank_deg:g}")
    _check(abs(isa_offset_k) <= 50, "--isa-offset-k", "must be within -50..50 K")
    for name, value in (("--accel-kt-s", accel_kt_s), ("--alt-ft", alt_ft), ("--vs-fpm", vs_fpm)):
        _check(math.isfinite(value), name, "must be a finite number")

    tas, alt, alt_rate = tas_kt * KT, alt_ft * FT, vs_fpm * FPM
    gamma = math.asin(alt_rate / tas)
    thrust = float(
        perf.thrust(
            tas, accel_kt_s * KT, gamma, alt, alt_rate, mass, math.radians(bank_deg), isa_offset_k
        )
    )
    flow = float(perf.fuel_flow(tas, alt, alt_rate, thrust))
    result = {
        "aircraft": c.aircraft,
        "bada_model": c.model,
        "data": c.source,
        "config": CONFIG_NAMES[int(perf.configuration(alt_rate))],
        "mass_kg": mass,
        "gamma_deg": math.degrees(gamma),
        "thrust_n": thrust,
        "fuel_kg_min": flow * 60.0,
        "fuel_kg_s": flow,
        "strict_paper": strict_paper,
    }
    if as_json:
        typer.echo(json.dumps(result))
        return
    table = Table(title=f"{c.aircraft} ({c.model}, {'demo' if c.is_demo else 'user'} BADA 3 data)")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_row("drag configuration", CONFIG_NAMES[int(perf.configuration(alt_rate))])
    table.add_row("mass", f"{mass:,.0f} kg")
    table.add_row("flight path angle", f"{math.degrees(gamma):.2f} deg")
    table.add_row("thrust", f"{thrust:,.0f} N")
    table.add_row("fuel flow", f"{flow * 60.0:.2f} kg/min")
    table.add_row("fuel flow", f"{flow:.4f} kg/s")
    Console().print(table)


def _check(ok: bool, option: str, reason: str) -> None:
    if not ok:
        raise InputRangeError(reason, field=option)
