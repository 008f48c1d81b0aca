"""Parameters of a family: names with exact optional bounds (the box), validated.

Layer: ``verify.symbolic``, above :mod:`verify.exact.expressions` (parameter names) and
:mod:`verify.exact.algebraic` (membership of a real algebraic value in the box).

Examples
--------
>>> from verify.symbolic.parameters import Parameter
>>> Parameter("k", Fraction(0), Fraction(1)).bounds_text()
'k in [0, 1]'

References
----------
``eq:Obs_matrix_DoS`` (the families whose parameters these are).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Iterable, Mapping

from verify.exact.algebraic import RealAlgebraic
from verify.exact.expressions import validate_parameter_names
from verify.exact.numbers import format_rational, parse_rational
from verify.runtime.errors import InvalidArgument, SystemFileError

__all__ = ["Parameter", "PARAMETRIC_KEYS"]

#: Keys of a parametric system file (a ``[design]`` table and continuous time are not supported).
PARAMETRIC_KEYS = ("name", "description", "time", "parameters", "A", "B", "C")
_BOUND_KEYS = ("min", "max")


@dataclass(frozen=True)
class Parameter:
    """A real parameter with optional exact inclusive bounds.

    >>> Parameter("k", Fraction(-2), Fraction(2)).contains(Fraction(3))
    False
    """

    name: str
    min: Fraction | None = None
    max: Fraction | None = None

    def contains(self, value: Any) -> bool:
        """``min <= value <= max`` (exact; ``value`` a rational or a :class:`RealAlgebraic`)."""
        if not isinstance(value, RealAlgebraic):
            value = RealAlgebraic.from_rational(value)
        if self.min is not None and value.compare(self.min) < 0:
            return False
        if self.max is not None and value.compare(self.max) > 0:
            return False
        return True

    def bounds_text(self) -> str:
        lo = "-inf" if self.min is None else format_rational(self.min)
        hi = "inf" if self.max is None else format_rational(self.max)
        return f"{self.name} in [{lo}, {hi}]"


def _parameters(parameters: Any, where: str = "") -> tuple[Parameter, ...]:
    """Names or :class:`Parameter` objects or a ``{name: {min, max}}`` table, validated."""
    prefix = f"{where}: " if where else ""
    if isinstance(parameters, str):
        parameters = [parameters]
    if isinstance(parameters, Mapping):
        names = validate_parameter_names(list(parameters), f"{prefix}parameters")
        return tuple(_bounded(name, parameters[name], where) for name in names)
    items = list(parameters)
    names = validate_parameter_names([p.name if isinstance(p, Parameter) else p for p in items],
                                     f"{where}: parameters" if where else "parameters")
    return tuple(p if isinstance(p, Parameter) else Parameter(n) for p, n in zip(items, names))


def _bounded(name: str, table: Any, where: str) -> Parameter:
    prefix = f"{where}: " if where else ""
    if isinstance(table, Parameter):
        return table
    if table is None:
        table = {}
    if not isinstance(table, Mapping):
        raise SystemFileError(f"{prefix}parameter {name!r} must be a table {{ min = ..., max = ... }} "
                              f"(possibly empty), got {table!r}")
    unknown = sorted(set(table) - set(_BOUND_KEYS))
    if unknown:
        raise SystemFileError(f"{prefix}parameter {name!r}: unknown key(s) {', '.join(map(repr, unknown))}; "
                              "valid keys are min, max")
    lo = parse_rational(table["min"], f"{prefix}parameter {name}, min") if "min" in table else None
    hi = parse_rational(table["max"], f"{prefix}parameter {name}, max") if "max" in table else None
    if lo is not None and hi is not None and lo > hi:
        raise SystemFileError(f"{prefix}parameter {name!r}: min > max ({format_rational(lo)} > "
                              f"{format_rational(hi)})")
    return Parameter(name, lo, hi)


def _names(parameters: Any) -> list[str]:
    if isinstance(parameters, str):
        return [parameters]
    if isinstance(parameters, bytes) or not isinstance(parameters, Iterable):
        raise InvalidArgument("parameters must be a name or a sequence of names, got "
                              f"{type(parameters).__name__} {parameters!r}")
    return [p.name if isinstance(p, Parameter) else p for p in parameters]
