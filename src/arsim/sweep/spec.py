"""The sweep spec: which scenarios a sweep flies, as a YAML file validated with pydantic.

Every scenario parameter is a constant (``spacing_s: 90``), a list of values that is an
axis of the grid (``spacing_s: [90, 120, 150]``), or a distribution each Monte Carlo draw
samples: ``{uniform: [low, high]}``, ``{normal: [mean, sd]}`` (optionally
``within: [low, high]``, drawn again until inside), ``{integers: [low, high]}`` (both
included) or ``{choice: [a, b, ...]}`` (optionally ``weights``). The sweep's cases are
every grid point times ``draws`` draws. ``arsim sweep init`` writes a commented example.

Everything is bounded before any work (:mod:`arsim.bounds`, the ranges a scenario
accepts): at most ``MAX_SWEEP_CASES`` cases, and every value a parameter can take, its
grid values or its distribution's support, within the parameter's range. A normal
distribution needs ``within`` for that (nothing is clamped silently).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated, Any

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    SerializeAsAny,
    ValidationError,
    ValidationInfo,
    field_validator,
    model_validator,
)

from arsim import bounds, specfile
from arsim.errors import ArsimUserError
from arsim.performance.options import Bada3Options, PerformanceOptions
from arsim.wind import MAX_WIND_KT


class SweepSpecError(ArsimUserError):
    """A sweep spec that cannot be used: names the file, the field and the reason."""


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Uniform(_Model):
    """U(low, high)."""

    uniform: tuple[float, float]

    @model_validator(mode="after")
    def _ordered(self) -> Uniform:
        if not self.uniform[0] < self.uniform[1]:
            raise ValueError("uniform: [low, high] needs low < high")
        return self


class Normal(_Model):
    """N(mean, sd), drawn again while outside ``within`` when given."""

    normal: tuple[float, float]
    within: tuple[float, float] | None = None

    @model_validator(mode="after")
    def _valid(self) -> Normal:
        mean, sd = self.normal
        if not sd > 0:
            raise ValueError("normal: [mean, sd] needs sd > 0")
        if self.within is not None:
            low, high = self.within
            if not low < high:
                raise ValueError("within: [low, high] needs low < high")
            if not low - 3 * sd <= mean <= high + 3 * sd:
                raise ValueError("within: [low, high] is more than 3 sd from the mean")
        return self


class Integers(_Model):
    """A whole number from low to high, both included, each as likely."""

    integers: tuple[int, int]

    @model_validator(mode="after")
    def _ordered(self) -> Integers:
        if not self.integers[0] <= self.integers[1]:
            raise ValueError("integers: [low, high] needs low <= high")
        return self


class Choice(_Model):
    """One of the values, with the given weights (default: each as likely)."""

    choice: list[float] = Field(min_length=1)
    weights: list[float] | None = None

    @model_validator(mode="after")
    def _weights(self) -> Choice:
        if self.weights is not None:
            if len(self.weights) != len(self.choice):
                raise ValueError("weights needs one weight per value of choice")
            if any(not w >= 0 for w in self.weights) or not sum(self.weights) > 0:
                raise ValueError("weights must be 0 or more, and not all 0")
        return self


Distribution = Uniform | Normal | Integers | Choice
ParameterValue = float | list[float] | Distribution
_KEYS: dict[str, type[BaseModel]] = {
    "uniform": Uniform,
    "normal": Normal,
    "integers": Integers,
    "choice": Choice,
}
_FORMS = (
    "a number, a list of values (a grid axis), or one of {uniform: [low, high]}, "
    "{normal: [mean, sd]}, {integers: [low, high]}, {choice: [values]}"
)


def _parameter(value: Any) -> Any:
    """Pick the form of a parameter by its shape, so a mistake gets one plain message."""
    if isinstance(value, bool):
        raise ValueError(f"must be {_FORMS}")
    if isinstance(value, int | float):
        return float(value)
    if isinstance(value, list):
        if not value or not all(isinstance(v, int | float) and not isinstance(v, bool)
                                for v in value):  # fmt: skip
            raise ValueError("a list of values must be a non-empty list of numbers")
        return [float(v) for v in value]
    if isinstance(value, dict):
        kinds = [k for k in _KEYS if k in value]
        if len(kinds) != 1:
            raise ValueError(f"must be {_FORMS}")
        return _KEYS[kinds[0]].model_validate(value)
    raise ValueError(f"must be {_FORMS}")


Parameter = Annotated[ParameterValue, BeforeValidator(_parameter)]
WHOLE = ("aircraft_to_gap", "missed_index")
"""Parameters that are whole numbers."""
RANGES: dict[str, tuple[float, float, str]] = {
    "spacing_s": (1.0, bounds.MAX_SPACING_S, "s"),
    "aircraft_to_gap": (0, bounds.MAX_AIRCRAFT_TO_GAP, ""),
    "missed_index": (0, bounds.MAX_MISSED_INDEX, ""),
    "mass_kg": (1.0, 1e6, "kg"),
    "delta_temp_k": (-bounds.ISA_OFFSET_K, bounds.ISA_OFFSET_K, "K"),
    "spacing_jitter_s": (0.0, bounds.MAX_SPACING_S, "s"),
    "wind_speed_kt": (0.0, MAX_WIND_KT, "kt"),
    "wind_from_deg": (0.0, 360.0, "deg"),
}
"""(low, high, unit) of each parameter: the ranges a scenario accepts (the mass is also
checked against the aircraft's envelope, once its data is loaded)."""


def _num(value: float) -> str:
    """A number short enough for one line (no 309-digit integers)."""
    return f"{value:.6g}"


def support(value: ParameterValue | None) -> tuple[float, float] | None:
    """(lowest, highest) value a parameter can take; None for a normal without ``within``
    (unbounded) or for no value (the default mass)."""
    if value is None:
        return None
    if isinstance(value, float):
        return value, value
    if isinstance(value, list):
        return min(value), max(value)
    if isinstance(value, Uniform):
        return value.uniform
    if isinstance(value, Normal):
        return value.within
    if isinstance(value, Integers):
        return float(value.integers[0]), float(value.integers[1])
    return min(value.choice), max(value.choice)


def out_of_range(
    value: ParameterValue | None, low: float, high: float, unit: str, where: str = ""
) -> str | None:
    """Why the values ``value`` can take are not all within low..high, or None."""
    span = f"{_num(low)}..{_num(high)}{f' {unit}' if unit else ''}{where}"
    if isinstance(value, Normal) and value.within is None:
        return f"a normal distribution is unbounded: add within: [low, high] inside {span}"
    reach = support(value)
    if reach is None:
        return None
    bad = [v for v in reach if not (math.isfinite(v) and low <= v <= high)]
    if not bad:
        return None
    shown = _num(bad[0])
    if isinstance(value, float):
        return f"must be within {span}, got {shown}"
    if isinstance(value, list | Choice):
        return f"must be within {span}, got {shown} among the values"
    form = (
        "within"
        if isinstance(value, Normal)
        else "uniform"
        if isinstance(value, Uniform)
        else "integers"
    )
    return f"must be within {span}; {form}: [low, high] reaches {shown}"


class Parameters(_Model):
    """What varies from case to case (units in the names; see the module for the forms)."""

    spacing_s: Parameter = 90.0
    """Spacing Ts between arrivals, s."""
    aircraft_to_gap: Parameter = 4.0
    """k: aircraft between the aborting one and the gap."""
    missed_index: Parameter = 2.0
    """Which aircraft aborts: the number of aircraft that land before it."""
    mass_kg: Parameter | None = None
    """Mass of every aircraft of the flow, kg (default: the model's reference mass)."""
    delta_temp_k: Parameter = 0.0
    """ISA temperature offset, K."""
    spacing_jitter_s: Parameter = 0.0
    """Each aircraft enters an extra U(0, J) s after its predecessor, s."""
    wind_speed_kt: Parameter = 0.0
    """Uniform wind, kt (0: still air); drawn after the flow's seed, so a spec without
    wind draws the same cases as before it existed."""
    wind_from_deg: Parameter = 0.0
    """Direction the wind blows from, deg true."""

    @field_validator("*", mode="after")
    @classmethod
    def _bounded(cls, value: ParameterValue | None, info: ValidationInfo) -> Any:
        name = str(info.field_name)
        reason = out_of_range(value, *RANGES[name])
        if reason:
            raise ValueError(reason)
        return value

    @model_validator(mode="after")
    def _whole_numbers(self) -> Parameters:
        for name in WHOLE:
            value = getattr(self, name)
            values = (
                [value] if isinstance(value, float)
                else value if isinstance(value, list)
                else value.choice if isinstance(value, Choice)
                else None
            )  # fmt: skip
            if isinstance(value, Uniform | Normal) or (
                values is not None and any(v != int(v) for v in values)
            ):
                raise ValueError(
                    f"{name} takes whole numbers: a number, a list, {{integers: [low, high]}} "
                    "or {choice: [values]}"
                )
        return self


LATE_PARAMETERS = ("wind_speed_kt", "wind_from_deg")
"""Parameters drawn after the flow's seed (added later: earlier specs draw as before)."""


def _fleet(value: Any) -> Any:
    """A fleet mix (``{A320: 0.6, B738: 0.4}`` or ``"A320:0.6,B738:0.4"``) as a dict."""
    if value is None:
        return None
    from arsim.sim.fleet_mix import parse_fleet

    try:
        return dict(parse_fleet(value))
    except ArsimUserError as exc:
        raise ValueError(exc.reason) from None


FleetField = Annotated[dict[str, float] | None, BeforeValidator(_fleet)]


def _performance(value: Any) -> Any:
    """A model name or its options (``{model: bada3, bada_dir: ...}``), validated by the
    registered models' union (:func:`arsim.performance.model.performance_options`)."""
    from arsim.performance.model import performance_options

    try:
        return performance_options(value)
    except ArsimUserError as exc:
        option = (exc.field or "performance").removeprefix("performance").lstrip(".")
        raise ValueError(f"{option}: {exc.reason}" if option else exc.reason) from None


PerformanceField = Annotated[SerializeAsAny[PerformanceOptions], BeforeValidator(_performance)]
FLEET_DEFAULTS: dict[str, Any] = {
    "fleet": None, "missed_type": None, "wake": "recat-eu", "wind_file": None,
}  # fmt: skip
"""The fields added after the first specs (mixed fleet, wind file) and their defaults,
left out of a spec's fingerprint when at them, so a sweep made before still resumes."""


class SweepSpec(_Model):
    """A sweep: the model and procedure, the parameters, the draws and their seed."""

    name: str = Field("sweep", pattern=r"^[A-Za-z0-9_.-]{1,64}$")
    procedure: str = "lemg-rwy13"
    """Bundled procedure name, or a procedure file (relative to the spec's directory)."""
    aircraft: str = "A320"
    performance: PerformanceField = Field(default_factory=Bada3Options)
    """The model and its options: ``bada3`` or ``{model: bada3, bada_dir: my-bada}`` (a
    directory relative to the spec's; default: pyBADA's demo data), ``openap``, or a
    registered model's name and options. A spec may also give ``bada_dir`` beside
    ``performance: bada3``, as specs did before options."""
    seed: int = Field(0, ge=0)
    draws: int = Field(1, ge=1, le=1_000_000)
    """Monte Carlo draws per grid point."""
    chunk_size: int = Field(20, ge=1, le=10_000)
    """Cases per chunk: flown as one batch, written as one result file."""
    dt_s: float = Field(1.0, ge=bounds.MIN_DT_S, le=1.0)
    t1_s: float = Field(240.0, ge=0, le=bounds.MAX_T1_S)
    after_gap: int = Field(3, ge=1, le=bounds.MAX_AFTER_GAP)
    """Aircraft of the flow behind the gap."""
    parameters: Parameters = Field(default_factory=Parameters)
    fleet: FleetField = None
    """A mixed flow: type -> share (summing to 1), each case's types drawn with its flow
    seed; None: every aircraft is ``aircraft``."""
    missed_type: str | None = None
    """With a fleet, the aborting aircraft's type (None: drawn like the others')."""
    wake: str = "recat-eu"
    """Wake separation on final: recat-eu, icao or none."""
    wind_file: str | None = None
    """A table of wind by altitude every case flies (YAML or CSV, :mod:`arsim.wind`;
    relative to the spec's directory), instead of the parameters' uniform wind."""

    @model_validator(mode="after")
    def _one_wind(self) -> SweepSpec:
        if self.wind_file is not None and self.parameters.wind_speed_kt != 0.0:
            raise ValueError("wind_file: give a wind file or parameters.wind_speed_kt, not both")
        return self

    @model_validator(mode="before")
    @classmethod
    def _bada_dir_beside(cls, data: Any) -> Any:
        """``bada_dir: X`` beside ``performance: bada3`` is that model's option."""
        if not isinstance(data, dict) or "bada_dir" not in data:
            return data
        data = dict(data)
        folder = data.pop("bada_dir")
        if folder is None:
            return data
        performance = data.get("performance", "bada3")
        if isinstance(performance, str):
            data["performance"] = {"model": performance, "bada_dir": folder}
        elif isinstance(performance, dict) and "bada_dir" not in performance:
            data["performance"] = {**performance, "bada_dir": folder}
        else:
            raise ValueError("bada_dir is given twice: beside performance and in it")
        return data

    @model_validator(mode="after")
    def _fleet_fields(self) -> SweepSpec:
        from arsim.atc.separation.wake import SCHEMES, known_types

        if self.wake not in SCHEMES:
            raise ValueError(f"wake must be {', '.join(SCHEMES)}, got {self.wake!r}")
        if self.missed_type is not None:
            if self.fleet is None:
                raise ValueError("missed_type needs a fleet (all aircraft are one type)")
            if self.missed_type.strip().upper() not in known_types():
                raise ValueError(f"missed_type {self.missed_type!r} is not in the wake table")
        if self.fleet is not None and self.parameters.mass_kg is not None:
            raise ValueError("a fleet flies each type at its reference mass: no mass_kg")
        return self

    @model_validator(mode="after")
    def _few_enough_cases(self) -> SweepSpec:
        axes = [
            v for n in Parameters.model_fields if isinstance(v := getattr(self.parameters, n), list)
        ]
        cases = math.prod(len(v) for v in axes) * self.draws
        if cases > bounds.MAX_SWEEP_CASES:
            grid = " x ".join(str(len(v)) for v in axes)
            points = f"{grid} grid points times " if axes else ""
            raise ValueError(
                f"{points}{self.draws} draws make {_num(float(cases))} cases; at most "
                f"{bounds.MAX_SWEEP_CASES} (fewer draws or grid values, or several sweeps)"
            )
        return self

    def fingerprint(self) -> str:
        """The spec as canonical JSON: two specs with the same fingerprint fly the same cases."""
        data = self.model_dump(mode="json")
        data["performance"], data["bada_dir"] = _as_before_options(self.performance)
        if data["bada_dir"] is None and not isinstance(data["performance"], str):
            del data["bada_dir"]  # a model with options: nothing to be compatible with
        for name in LATE_PARAMETERS:  # still air: the fingerprint of a spec from before wind
            if data["parameters"].get(name) == 0.0:
                del data["parameters"][name]
        for name, default in FLEET_DEFAULTS.items():
            if data[name] == default:
                del data[name]
        return json.dumps(data, sort_keys=True)


def _as_before_options(options: PerformanceOptions) -> tuple[Any, str | None]:
    """(performance, bada_dir) as a spec's fingerprint held them before model options, so
    a sweep begun then still resumes: the name, and BADA 3's directory beside it."""
    dumped = options.model_dump(mode="json", exclude_defaults=True)
    folder = dumped.pop("bada_dir", None)
    dumped.pop("model", None)
    if options.model in ("bada3", "openap") and not dumped:
        return options.model, folder
    return {"model": options.model, **options.model_dump(mode="json")}, None


def validate_spec(data: dict[str, Any], source: str) -> SweepSpec:
    """The validated spec, or its first mistake as one SweepSpecError line."""
    try:
        return SweepSpec.model_validate(data)
    except ValidationError as exc:
        field, reason = specfile.first_error(exc, SweepSpec)
        raise SweepSpecError(reason, source=source, field=field or None) from None


def load_spec(path: Path) -> tuple[SweepSpec, Path]:
    """Read and validate a sweep spec; also returns the directory its paths are relative to."""
    source = str(path)
    text = specfile.read_text(path, source, kind="a sweep spec", error=SweepSpecError)
    data = specfile.parse_yaml(
        text, source, kind="a sweep spec (procedure: ..., parameters: ...)", error=SweepSpecError
    )
    return validate_spec(data, source), path.resolve().parent
