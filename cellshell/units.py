"""Unit parsing into the canonical system (length µm, time s, force nN).

Derived canonical units: pressure / moduli kPa (= nN/µm²), tension and adhesion energy nN/µm
(= mN/m), viscosity kPa·s, friction coefficients kPa·s/µm, energy nN·µm.

A config value is either a number (taken as already canonical), a numeric string (``"15"``,
``"1e-3"``, ``"1/3"``) or a string with units (``"250 Pa"``, ``"50 nm"``, ``"1.0 Pa*s"``,
``"0.4 mN/m"``, ``"25 Pa/s"``) converted once, at load time, with pint::

    >>> to_canonical("250 Pa", "kPa")
    0.25
    >>> to_canonical("3 m", "kPa")
    Traceback (most recent call last):
    ...
    cellshell.units.UnitError: '3 m' is a length; expected a pressure in kPa (e.g. 15 or "15 kPa")

:func:`Quantity` builds a pydantic field annotation that does this conversion and records the
unit (read back by :func:`unit_of`, e.g. for help texts, README tables and Parquet metadata).
"""

from __future__ import annotations

import math
import numbers
import typing
from dataclasses import dataclass
from typing import Annotated, Any

import annotated_types
import pint
from pydantic import BeforeValidator

#: The one unit registry of the package.
ureg = pint.UnitRegistry()

#: Converted values are rounded to this many significant digits, so that "0.4 mN/m", "400 pN/um"
#: and 0.4 give the same float (and hence the same sweep-point hash).
SIGNIFICANT_DIGITS = 12

#: Canonical units by name (the strings are pint-parseable and used verbatim in metadata).
CANONICAL = {
    "length": "um",
    "time": "s",
    "force": "nN",
    "pressure": "kPa",
    "tension": "nN/um",
    "viscosity": "kPa*s",
    "friction": "kPa*s/um",
    "energy": "nN*um",
}

_PRETTY = {"um": "µm", "kPa*s": "kPa·s", "kPa*s/um": "kPa·s/µm", "nN/um": "nN/µm",
           "kPa/um": "kPa/µm", "um/s": "µm/s", "nN*um": "nN·µm", "um**2": "µm²", "um**3": "µm³",
           "um^2": "µm²", "um^3": "µm³"}


class UnitError(ValueError):
    """A value that cannot be read as a quantity of the expected dimension."""


def pretty_unit(unit: str) -> str:
    """Human spelling of a canonical unit string (``"kPa*s/um"`` -> ``"kPa·s/µm"``)."""
    if unit in _PRETTY:
        return _PRETTY[unit]
    return unit.replace("um", "µm").replace("*", "·")


def _dims(unit: str):
    return ureg.Quantity(1.0, unit or "dimensionless").dimensionality


def _dimension_table() -> dict[Any, str]:
    names = {
        "um": "length", "s": "time", "nN": "force", "kPa": "pressure", "nN/um": "tension",
        "kPa*s": "viscosity", "kPa*s/um": "friction coefficient", "kPa/um": "stiffness per area",
        "kPa/s": "pressure rate", "nN/s": "force rate", "nN*s/um": "drag coefficient", "1/s": "rate", "um/s": "speed",
        "um**2": "area", "um**3": "volume", "nN*um": "energy", "": "dimensionless number",
        "kg": "mass", "K": "temperature",
    }
    return {_dims(u): name for u, name in names.items()}


_DIMENSION_NAMES = _dimension_table()


def dimension_name(unit: str) -> str:
    """Name of the physical dimension of ``unit`` (``"kPa"`` -> ``"pressure"``)."""
    dims = _dims(unit)
    return _DIMENSION_NAMES.get(dims, f"quantity of dimension {dims}")


def _article(word: str) -> str:
    return "an" if word[:1] in "aeiou" else "a"


def _expected(unit: str) -> str:
    if not unit:
        return 'expected a dimensionless number (e.g. 0.5 or "1/3")'
    name = dimension_name(unit)
    return f'expected {_article(name)} {name} in {pretty_unit(unit)} (e.g. 15 or "15 {unit}")'


def _rounded(x: float) -> float:
    if x == 0.0 or not math.isfinite(x):
        return x
    return float(f"{x:.{SIGNIFICANT_DIGITS}g}")


def to_canonical(value: Any, unit: str) -> float:
    """Return ``value`` as a float in the canonical ``unit`` (e.g. ``"kPa"``; ``""`` = dimensionless).

    Numbers pass through unchanged (they are canonical by definition); numeric strings are read
    as numbers; strings with units and :class:`pint.Quantity` objects are converted.

    Raises:
        UnitError: unparseable string, or a quantity of the wrong dimension.
    """
    if isinstance(value, bool):
        raise UnitError(f"{value!r} is a boolean; {_expected(unit)}")
    if isinstance(value, numbers.Real):
        return float(value)
    if isinstance(value, str):
        text = value.strip()
        try:
            return float(text)
        except ValueError:
            pass
        if not text:
            raise UnitError(f"empty value; {_expected(unit)}")
        if not any(ch.isdigit() for ch in text):   # a bare unit ("a" is pint's year, "m" a metre)
            raise UnitError(f"{value!r} is not a number; {_expected(unit)}")
        try:
            q = ureg.Quantity(text)
        except Exception:  # pint raises several error types (undefined unit, syntax, ...)
            raise UnitError(f"cannot read {value!r} as a number or quantity; {_expected(unit)}") from None
    elif isinstance(value, pint.Quantity):
        q = value
    else:
        raise UnitError(f"{value!r} ({type(value).__name__}) is not a number; {_expected(unit)}")
    if not isinstance(q, pint.Quantity):  # e.g. "2*3" may parse to a plain number
        return float(q)
    if q.units == ureg.dimensionless:  # "1/3" or "2*3": plain arithmetic, taken as canonical (no rounding)
        return float(q.magnitude)
    if q.dimensionless and unit:
        raise UnitError(f"{value!r} is a dimensionless number; {_expected(unit)}")
    try:
        return _rounded(float(q.to(unit or "dimensionless").magnitude))
    except pint.DimensionalityError:
        given = dimension_name(str(q.units))
        raise UnitError(f"{value!r} is {_article(given)} {given}; {_expected(unit)}") from None


def finite_canonical(value: Any, unit: str) -> float:
    """:func:`to_canonical`, rejecting inf and NaN (a physical value is a finite number)."""
    x = to_canonical(value, unit)
    if not math.isfinite(x):
        raise UnitError(f"got {value!r}, which is not a finite number; {_expected(unit)}")
    return x


@dataclass(frozen=True)
class Unit:
    """Field metadata marker: the canonical unit of a config field (``""`` = dimensionless)."""

    unit: str

    @property
    def pretty(self) -> str:
        return pretty_unit(self.unit)


def Quantity(unit: str, *, gt: float | None = None, ge: float | None = None,  # noqa: N802
             lt: float | None = None, le: float | None = None) -> Any:
    """Pydantic annotation for a float field in canonical ``unit`` with optional bounds.

    Example::

        class Cell(BaseModel):
            E_c: Quantity("kPa", gt=0) = 15.0   # accepts 15, "15", "15 kPa", "15000 Pa"
    """
    meta: list[Any] = [BeforeValidator(lambda v: finite_canonical(v, unit))]
    for bound, cls in ((gt, annotated_types.Gt), (ge, annotated_types.Ge),
                       (lt, annotated_types.Lt), (le, annotated_types.Le)):
        if bound is not None:
            meta.append(cls(bound))
    meta.append(Unit(unit))
    return Annotated[(float, *meta)]


def unit_of(annotation: Any, metadata: typing.Iterable[Any] = ()) -> str | None:
    """The canonical unit recorded by :func:`Quantity` in a field's annotation/metadata, if any.

    Looks through ``metadata`` (pydantic ``FieldInfo.metadata``) and, recursively, through
    ``Annotated``/``Optional``/``list`` arguments of ``annotation``.
    """
    for m in metadata:
        if isinstance(m, Unit):
            return m.unit
    if typing.get_origin(annotation) is Annotated:
        base, *extra = typing.get_args(annotation)
        found = unit_of(None, extra)
        return found if found is not None else unit_of(base)
    for arg in typing.get_args(annotation) if annotation is not None else ():
        found = unit_of(arg)
        if found is not None:
            return found
    return None


__all__ = ["ureg", "CANONICAL", "UnitError", "Unit", "Quantity", "to_canonical", "finite_canonical", "unit_of",
           "pretty_unit", "dimension_name"]
