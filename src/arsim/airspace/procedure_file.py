"""The procedure file: YAML validated with pydantic, every mistake reported in one line.

Units in the file are those of the frame: metres, metres per second, degrees, seconds;
each field name carries its unit (``z_m``, ``speed_mps``, ``inbound_course_deg``).
``arsim procedure export lemg-rwy13 -o my.yaml`` writes a commented example.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from pathlib import Path
from typing import Any, Literal, get_args, get_origin

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from arsim.errors import ArsimUserError

NAME_PATTERN = r"^[A-Za-z0-9_-]{1,24}$"


class ProcedureFileError(ArsimUserError):
    """A procedure file that cannot be used: names the file, the field and the reason."""


class _Spec(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


Name = Field(pattern=NAME_PATTERN)


class OriginSpec(_Spec):
    """Geodetic origin of the local frame and the mapping to it (see arsim.airspace.frame)."""

    lat_deg: float = Field(gt=-90, lt=90)
    lon_deg: float = Field(ge=-180, le=180)
    projection: Literal["topocentric", "flat-earth"] = "topocentric"


class WaypointSpec(_Spec):
    """A named fix: x_m/y_m in the local frame or lat_deg/lon_deg, altitude and speed."""

    name: str = Name
    x_m: float | None = None
    y_m: float | None = None
    lat_deg: float | None = Field(None, gt=-90, lt=90)
    lon_deg: float | None = Field(None, ge=-180, le=180)
    z_m: float
    speed_mps: float = Field(gt=0)

    @model_validator(mode="after")
    def _one_position(self) -> WaypointSpec:
        local = (self.x_m is not None, self.y_m is not None)
        geo = (self.lat_deg is not None, self.lon_deg is not None)
        if any(local) and any(geo):
            raise ValueError("give either x_m and y_m or lat_deg and lon_deg, not both")
        if not (all(local) or all(geo)):
            missing = [n for n, given in zip(("x_m", "y_m"), local, strict=True) if not given]
            if any(geo):
                missing = [n for n, g in zip(("lat_deg", "lon_deg"), geo, strict=True) if not g]
            raise ValueError(f"missing coordinate {' and '.join(missing)}")
        return self


class RunwaySpec(_Spec):
    """The landing runway: designator and the waypoints of its threshold (LTP) and end."""

    name: str = Field(min_length=1, max_length=8)
    threshold: str
    end: str


class ClimbOutSpec(_Spec):
    """End of the straight climb on the runway track after the missed approach point."""

    name: str = Name
    distance_m: float = Field(gt=0)
    z_m: float
    speed_mps: float = Field(gt=0)


class HoldingSpec(_Spec):
    """Racetrack holding with its inbound leg ending at ``fix`` (see arsim.airspace.holding)."""

    fix: str
    inbound_course_deg: float = Field(ge=0, lt=360)
    turn: Literal["right", "left"] = "right"
    leg_time_s: float = Field(60.0, gt=0)
    turns: int = Field(1, ge=0, le=20)
    speed_mps: float | None = Field(None, gt=0)
    z_m: float | None = None
    bank_deg: float = Field(25.0, gt=0, lt=60)
    turn_rate_deg_s: float = Field(3.0, gt=0, le=10)


class MissedApproachSpec(_Spec):
    """The conventional missed approach, flown from the missed approach point (MAPt)."""

    decision_height_m: float = Field(60.96, gt=0)
    mapt_name: str = Field("MAPT", pattern=NAME_PATTERN)
    climb_out: ClimbOutSpec
    holding: HoldingSpec
    rejoin: str


class ProcedureSpec(_Spec):
    """A whole procedure file."""

    version: Literal[1] = 1
    name: str = Field(min_length=1, max_length=64)
    description: str = ""
    origin: OriginSpec
    waypoints: list[WaypointSpec] = Field(min_length=2)
    runway: RunwaySpec
    approach: list[str] = Field(min_length=2)
    entry: str | None = None
    iaf: str | None = None
    in_trail_from: str | None = None
    missed_approach: MissedApproachSpec


# --- reading -------------------------------------------------------------------------


class _UniqueKeyLoader(yaml.SafeLoader):
    """safe_load that refuses a mapping with the same key twice (YAML keeps the last)."""


def _construct_mapping(loader: yaml.SafeLoader, node: yaml.MappingNode) -> dict[Any, Any]:
    seen: set[Any] = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        seen.add(key)
    return loader.construct_mapping(node)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def parse_yaml(text: str, source: str) -> dict[str, Any]:
    """The YAML mapping in ``text``; any syntax error is one ProcedureFileError line."""
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)  # a SafeLoader
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = exc.problem or exc.context or "cannot be parsed"
        raise ProcedureFileError(f"invalid YAML{where}: {problem}", source=source) from None
    except yaml.YAMLError as exc:
        raise ProcedureFileError(f"invalid YAML: {exc}", source=source) from None
    if data is None:
        raise ProcedureFileError("the file is empty, expected a YAML mapping", source=source)
    if not isinstance(data, dict):
        kind = "a list" if isinstance(data, list) else f"a {type(data).__name__}"
        raise ProcedureFileError(
            f"a procedure file is a YAML mapping (name: ..., waypoints: ...), got {kind}",
            source=source,
        )
    return data


def validate(data: dict[str, Any], source: str) -> ProcedureSpec:
    """The validated spec, or the first pydantic error as one ProcedureFileError line."""
    try:
        return ProcedureSpec.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors(include_url=False)
        first = errors[0]
        loc = tuple(first["loc"])
        reason = _reason(first, loc)
        name = _waypoint_name(data, loc)
        if name:
            reason += f" (waypoint {name})"
        if len(errors) > 1:
            more = len(errors) - 1
            reason += f"; and {more} more error{'s' if more > 1 else ''}"
        raise ProcedureFileError(reason, source=source, field=format_loc(loc) or None) from None


def read_spec(path: Path, source: str | None = None) -> ProcedureSpec:
    """Read and validate a procedure file (syntax and field checks only)."""
    source = source or str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ProcedureFileError("no such file", source=source) from None
    except IsADirectoryError:
        raise ProcedureFileError("is a directory, not a procedure file", source=source) from None
    except UnicodeDecodeError:
        raise ProcedureFileError("not a text file (UTF-8 expected)", source=source) from None
    except OSError as exc:
        raise ProcedureFileError(exc.strerror or str(exc), source=source) from None
    return validate(parse_yaml(text, source), source)


# --- one-line error messages -----------------------------------------------------------


def format_loc(loc: Iterable[int | str]) -> str:
    """('waypoints', 3, 'speed_mps') -> 'waypoints[3].speed_mps'."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def _reason(error: Any, loc: tuple[int | str, ...]) -> str:
    kind = error["type"]
    if kind == "extra_forbidden":
        allowed = _allowed_fields(loc[:-1])
        hint = f"; allowed here: {', '.join(allowed)}" if allowed else ""
        return f"unknown field{hint}"
    if kind == "missing":
        return "required field is missing"
    message = str(error["msg"])
    message = re.sub(r"^(Value error|Assertion failed), ", "", message)
    message = message[:1].lower() + message[1:]
    value = error.get("input")
    if kind != "value_error" and isinstance(value, int | float | str | bool):
        message += f", got {value!r}"
    return message


def _allowed_fields(loc: tuple[int | str, ...]) -> list[str]:
    """Field names of the model at ``loc`` in ProcedureSpec, or [] when not a model."""
    model: Any = ProcedureSpec
    for part in loc:
        if isinstance(part, int):
            continue
        if not (isinstance(model, type) and issubclass(model, BaseModel)):
            return []
        info = model.model_fields.get(part)
        if info is None:
            return []
        model = info.annotation
        while get_origin(model) is not None:  # list[X] -> X, X | None -> X
            model = next((a for a in get_args(model) if a is not type(None)), None)
    if isinstance(model, type) and issubclass(model, BaseModel):
        return list(model.model_fields)
    return []


def _waypoint_name(data: dict[str, Any], loc: tuple[int | str, ...]) -> str | None:
    if len(loc) < 2 or loc[0] != "waypoints" or not isinstance(loc[1], int):
        return None
    items = data.get("waypoints")
    if not isinstance(items, list) or not 0 <= loc[1] < len(items):
        return None
    item = items[loc[1]]
    name = item.get("name") if isinstance(item, dict) else None
    return name if isinstance(name, str) and loc[2:] != ("name",) else None
