"""BADA 3 coefficients of one aircraft, read with pyBADA's own parser.

Two sources: the BADA 3 demo release that pyBADA ships (the default; its SYNONYM.NEW maps
A320 to the dummy model J2M___), or a directory of the user's licensed BADA 3 files
(SYNONYM.NEW, BADA.GPF and the model's OPF/APF, or the XML layout pyBADA also reads).
Licensed files are only read from the directory the user names; nothing here copies or
prints their content, and errors name files, never values.
"""

from __future__ import annotations

import contextlib
import io
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from arsim.errors import BadaDataError

CONFIGS = ("CR", "IC", "TO", "AP", "LD")
"""BADA 3 aerodynamic configurations, in OPF order."""

OPF_RECORDS = 22
"""Data records ("CD" lines) of a BADA 3 ASCII OPF file: its format is fixed."""

EngineType = Literal["JET", "TURBOPROP", "PISTON", "ELECTRIC"]


@dataclass(frozen=True)
class Bada3Coefficients:
    """The BADA 3 model of one aircraft type in SI units where BADA gives them so.

    BADA's own units are kept, and named, for the fuel coefficients, since the BADA 3
    formulas are written in them: cf1 kg/(min kN), cf2 kt, cf3 kg/min, cf4 ft.
    """

    aircraft: str
    """The designator asked for (e.g. ``A320``)."""
    model: str
    """The BADA model file it maps to (e.g. ``J2M___``)."""
    source: Literal["demo", "user"]
    """``demo``: pyBADA's BADA 3 demo release; ``user``: the user's own directory."""
    directory: Path
    engine_type: EngineType
    n_engines: int
    wing_area: float
    """Reference wing surface S, m^2."""
    reference_mass: float
    """BADA reference mass, kg."""
    min_mass: float
    """Minimum mass of the envelope, kg."""
    max_mass: float
    """Maximum mass of the envelope, kg."""
    cd0: dict[str, float]
    """Parasitic drag coefficient by configuration (CR, IC, TO, AP, LD)."""
    cd2: dict[str, float]
    """Induced drag coefficient by configuration (CR, IC, TO, AP, LD)."""
    cd0_gear: float
    """Parasitic drag increment with the landing gear down."""
    vstall_kcas: dict[str, float]
    """Stall speed by configuration, kt CAS."""
    cf1: float
    """1st thrust specific fuel consumption coefficient, kg/(min kN) (jet)."""
    cf2: float
    """2nd thrust specific fuel consumption coefficient, kt (jet)."""
    cf3: float
    """1st descent (idle) fuel flow coefficient, kg/min."""
    cf4: float
    """2nd descent (idle) fuel flow coefficient, ft."""
    cfcr: float
    """Cruise fuel flow correction coefficient, dimensionless."""
    ctc: tuple[float, float, float, float, float]
    """Max climb thrust coefficients Ctc1..Ctc5 (jet: N, ft, 1/ft^2, K, 1/K)."""
    vmo_kcas: float
    mmo: float
    max_alt_ft: float
    """Maximum operating altitude hMO, ft."""

    @property
    def is_demo(self) -> bool:
        return self.source == "demo"

    def describe_source(self) -> str:
        """One line naming the data used, for reports (no coefficient values)."""
        if self.is_demo:
            return (
                f"BADA 3 demo data shipped with pyBADA (dummy model {self.model} for "
                f"{self.aircraft}; not the licensed BADA 3 {self.aircraft})"
            )
        return f"user's BADA 3 files in {self.directory} (model {self.model} for {self.aircraft})"


def demo_directory() -> Path:
    """The BADA 3 demo release inside the installed pyBADA package."""
    from pyBADA import configuration

    return Path(configuration.getBadaVersionPath(badaFamily="BADA3", badaVersion="DUMMY"))


def load_coefficients(
    aircraft: str = "A320", bada_dir: str | Path | None = None
) -> Bada3Coefficients:
    """Read the BADA 3 model of ``aircraft`` from pyBADA's demo data or from ``bada_dir``.

    Raises :class:`BadaDataError` naming the directory or file and the reason when the
    directory is missing, the aircraft is unknown or a file cannot be parsed.
    """
    if not aircraft or not aircraft.strip():
        raise BadaDataError("must be a non-empty aircraft designator", field="aircraft")
    aircraft = aircraft.strip().upper()
    if bada_dir is None:
        directory, source = demo_directory(), "demo"
    else:
        directory, source = Path(bada_dir).expanduser(), "user"
        if not directory.is_dir():
            raise BadaDataError(f"{directory} is not a directory", field="--bada-dir")
    model = _resolve_model(directory, aircraft, source)
    ac = _parse_with_pybada(directory, aircraft, model)
    return _coefficients_from(ac, aircraft, model, source, directory)  # type: ignore[arg-type]


def _resolve_model(directory: Path, aircraft: str, source: str) -> str:
    """BADA model file of ``aircraft``: from SYNONYM.NEW/.xml, else the name padded with '_'."""
    from pyBADA.bada3 import Parser

    where = "pyBADA's BADA 3 demo data" if source == "demo" else str(directory)
    has_gpf = (directory / "BADA.GPF").is_file() or (directory / "GPF.xml").is_file()
    if not has_gpf:
        raise BadaDataError(
            "has no BADA.GPF (or GPF.xml): not a BADA 3 directory", source=str(directory)
        )
    try:
        with _quiet():
            model = Parser.parseSynonym(str(directory), aircraft)
    except Exception as exc:  # pyBADA raises bare exceptions on malformed synonym files
        raise BadaDataError(
            f"cannot be read as a BADA 3 synonym file ({type(exc).__name__})",
            source=str(directory / "SYNONYM.NEW"),
        ) from None
    candidates = [model] if model else []
    candidates.append(aircraft.ljust(6, "_"))
    for name in candidates:
        if _model_files_exist(directory, name):
            return name
    if model:
        raise BadaDataError(
            f"{aircraft} maps to {model}, but neither {model}.OPF/{model}.APF "
            f"nor {model}/{model}.xml is in {where}",
            field="--aircraft",
        )
    raise BadaDataError(
        f"{aircraft} is not in the synonym file of {where} and has no model file of its own",
        field="--aircraft",
    )


def _model_files_exist(directory: Path, model: str) -> bool:
    ascii_files = (directory / f"{model}.OPF").is_file() and (directory / f"{model}.APF").is_file()
    return ascii_files or (directory / model / f"{model}.xml").is_file()


def _parse_with_pybada(directory: Path, aircraft: str, model: str) -> Any:
    from pyBADA.bada3 import Bada3Aircraft

    opf = directory / f"{model}.OPF"
    if opf.is_file():
        # pyBADA's OPF reader never returns on a file with too few records: count them first.
        with opf.open(encoding="latin-1") as f:
            records = sum(1 for line in f if line.startswith("CD"))
        if records < OPF_RECORDS:
            raise BadaDataError(
                f"has {records} data records, a BADA 3 OPF has {OPF_RECORDS}: truncated or "
                "not an OPF file",
                source=str(opf),
            )
    try:
        with _quiet():
            ac = Bada3Aircraft(badaVersion="user", acName=aircraft, filePath=str(directory))
    except Exception as exc:  # pyBADA's parsers fail with IndexError, ValueError, IOError...
        raise BadaDataError(
            f"cannot be parsed as BADA 3 model {model} ({type(exc).__name__})",
            source=str(directory / f"{model}.OPF"),
        ) from None
    if not getattr(ac, "ACModelAvailable", False) and getattr(ac, "S", None) is None:
        raise BadaDataError(f"pyBADA found no usable model {model}", source=str(directory))
    return ac


def _coefficients_from(
    ac: Any, aircraft: str, model: str, source: Literal["demo", "user"], directory: Path
) -> Bada3Coefficients:
    where = str(directory / f"{model}.OPF")
    try:
        cd0 = {c: float(ac.CD0[c]) for c in CONFIGS}
        cd2 = {c: float(ac.CD2[c]) for c in CONFIGS}
        values = dict(
            engine_type=str(ac.engineType).upper(),
            n_engines=int(ac.numberOfEngines),
            wing_area=float(ac.S),
            reference_mass=float(ac.MREF),
            min_mass=float(ac.mass["minimum"]),
            max_mass=float(ac.mass["maximum"]),
            cd0_gear=float(ac.CD0.get("GEAR_DOWN", 0.0)),
            vstall_kcas={c: float(ac.Vstall[c]) for c in CONFIGS},
            cf1=float(ac.Cf[0]),
            cf2=float(ac.Cf[1]),
            cf3=float(ac.CfDes[0]),
            cf4=float(ac.CfDes[1]),
            cfcr=float(ac.CfCrz),
            ctc=tuple(float(v) for v in ac.Ct[:5]),
            vmo_kcas=float(ac.VMO),
            mmo=float(ac.MMO),
            max_alt_ft=float(ac.hmo),
        )
    except (AttributeError, KeyError, IndexError, TypeError, ValueError):
        raise BadaDataError(f"lacks coefficients arsim needs for {model}", source=where) from None
    coefficients = Bada3Coefficients(
        aircraft=aircraft,
        model=model,
        source=source,
        directory=directory,
        cd0=cd0,
        cd2=cd2,
        **values,  # type: ignore[arg-type]
    )
    if coefficients.engine_type not in ("JET", "TURBOPROP", "PISTON", "ELECTRIC"):
        raise BadaDataError(f"unknown engine type {coefficients.engine_type!r}", source=where)
    for name in ("wing_area", "reference_mass", "min_mass", "max_mass"):
        if not getattr(coefficients, name) > 0:
            raise BadaDataError(f"{name} must be positive", source=where)
    if coefficients.engine_type == "JET" and not coefficients.cf2 > 0:
        raise BadaDataError("Cf2 must be positive for a jet", source=where)
    return coefficients


@contextlib.contextmanager
def _quiet() -> Any:
    """Keep pyBADA's prints (it prints some parse warnings) off the user's terminal."""
    with contextlib.redirect_stdout(io.StringIO()):
        yield
