"""Typed parameters: the one declaration system of skills, tree nodes and predicates.

A skill declares its `xi` / `kappa` parameters, a tree node type its parameters and ports,
a verification predicate its arguments, each as `Param`s; validation, `arbrain skills`,
`arbrain tree nodes` and the port type checks all read these declarations.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

#: Parameter kinds and what a value of each looks like.
KINDS = {
    "float": "a finite number",
    "int": "an integer",
    "bool": "true or false",
    "str": "a string",
    "pose": "[x, y, z, yaw] (m, rad)",
    "point": "[x, y, z] (m)",
    "path": "a non-empty list of [x, y, z, yaw] poses",
    "numbers": "a list of numbers",
    "list": "a list",
    "dict": "a mapping",
    "any": "any value",
}


@dataclass(frozen=True)
class Param:
    """One typed parameter.

    kind: one of KINDS; group: where a skill parameter lives ("xi" geometric, "kappa"
    gripper / contact; "" for tree nodes and predicates); unit: for docs; low / high:
    bounds of a number; choices: the allowed strings (empty: any); nullable: None is a
    valid value too.
    """

    name: str
    kind: str
    group: str = ""
    unit: str = ""
    required: bool = True
    default: Any = None
    doc: str = ""
    low: float | None = None
    high: float | None = None
    choices: tuple[str, ...] = ()
    nullable: bool = False

    def __post_init__(self) -> None:
        if self.kind not in KINDS:  # a programming error in a declaration
            raise TypeError(f"parameter {self.name}: unknown kind {self.kind!r}")

    @property
    def qualified(self) -> str:
        """"group.name" for skill parameters, the name otherwise."""
        return f"{self.group}.{self.name}" if self.group else self.name

    def problem(self, value: Any) -> str:
        """Why `value` does not fit this parameter, or "" when it does."""
        return value_problem(self, value)

    def describe(self) -> str:
        """One line for the command line's listings: name, kind, unit, default and meaning."""
        unit = f" [{self.unit}]" if self.unit else ""
        if self.low is not None and self.high is not None:
            bounds = f" in [{self.low}, {self.high}]"
        elif self.low is not None or self.high is not None:
            bounds = f" >= {self.low}" if self.low is not None else f" <= {self.high}"
        else:
            bounds = ""
        choice = f" one of {'/'.join(self.choices)}" if self.choices else ""
        default = "required" if self.required else "optional" if self.default is None else f"default {self.default!r}"
        return f"{self.qualified}: {self.kind}{unit}{bounds}{choice}, {default} - {self.doc}"


def is_sequence(value: Any) -> bool:
    return isinstance(value, (list, tuple, np.ndarray))


def is_number(value: Any) -> bool:
    """A finite int or float (bool excluded)."""
    return isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, bool) \
        and math.isfinite(float(value))


def _vector(value: Any, n: int) -> bool:
    if not is_sequence(value) or len(value) != n:
        return False
    return all(is_number(v) for v in value)


def value_problem(p: Param, value: Any) -> str:
    """Why `value` is not a valid `p`, or "" (the reason names the parameter and unit)."""
    where, unit = p.qualified, f" ({p.unit})" if p.unit else ""
    if p.kind == "any" or (value is None and p.nullable):
        return ""
    if p.kind in ("float", "int"):
        if not is_number(value) or (p.kind == "int" and not isinstance(value, (int, np.integer))):
            return f"{where} must be {KINDS[p.kind]}{unit}, got {value!r}"
        if p.low is not None and value < p.low or p.high is not None and value > p.high:
            return f"{where}={value} is outside [{p.low}, {p.high}]{unit}"
        return ""
    if p.kind == "pose":
        return "" if _vector(value, 4) else f"{where} must be [x, y, z, yaw] (m, rad), got {value!r}"
    if p.kind == "point":
        return "" if _vector(value, 3) else f"{where} must be [x, y, z] (m), got {value!r}"
    if p.kind == "path":
        if not is_sequence(value) or len(value) < 1:
            return f"{where} must be a non-empty list of [x, y, z, yaw] poses"
        return next((why for i, pose in enumerate(value)
                     if (why := value_problem(replace(p, kind="pose", name=f"{p.name}[{i}]"), pose))), "")
    if p.kind == "numbers":
        ok = is_sequence(value) and all(is_number(v) for v in value)
        return "" if ok else f"{where} must be a list of numbers{unit}, got {value!r}"
    if p.kind == "str":
        if not isinstance(value, str):
            return f"{where} must be a string, got {value!r}"
        if p.choices and value not in p.choices:
            return f"{where}={value!r} must be one of {', '.join(p.choices)}"
        return ""
    if p.kind == "bool":
        return "" if isinstance(value, bool) else f"{where} must be true or false, got {value!r}"
    if p.kind == "list":
        return "" if isinstance(value, list) else f"{where} must be a list, got {value!r}"
    return "" if isinstance(value, dict) else f"{where} must be a mapping, got {value!r}"
