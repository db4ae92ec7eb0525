"""The registry of verification predicates: one signature, one dispatch.

A predicate is `fn(ctx: ConditionContext, **args) -> (ok, reason)`, registered under a
name with `@predicate(name)`. The plan's guards (a skill's conditions nu), the goals' checks
(v_k) and the run-level guards of the root tree are all predicates of this one registry;
a tree file's `Guard` names one, a `Condition(name, args)` refers to one. Its arguments
are typed `Param`s read off the function's signature, so tree files are checked before
the first tick and values read from the blackboard are checked when they arrive.
"""
from __future__ import annotations

import inspect
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Callable, Iterator, Mapping

from bt_arbrain.errors import ArbrainError
from bt_arbrain.params import Param
from bt_arbrain.types import Condition

from .context import ConditionContext

Result = tuple[bool, str]

#: Annotation (as written, `from __future__ import annotations`) -> parameter kind.
_KIND_OF_ANNOTATION = {"float": "float", "int": "int", "bool": "bool", "str": "str", "Sequence[float]": "numbers"}


class UnknownConditionError(ArbrainError, KeyError):
    """No predicate of that name is registered; the message lists the known ones."""

    def __str__(self) -> str:  # KeyError would print the message with quotes
        return str(self.args[0])


class ConditionArgumentError(ArbrainError, ValueError):
    """A condition's arguments do not fit its predicate's declared parameters."""


@dataclass(frozen=True)
class Predicate:
    """A registered verification predicate. needs_scene: it always decides from object
    state; scene_when: arguments whose presence makes it decide from the scene too (the
    compiler puts an Observe before such a guard)."""

    name: str
    fn: Callable[..., Result]
    needs_scene: bool = False
    scene_when: tuple[str, ...] = ()

    def wants_scene(self, args: Mapping[str, Any]) -> bool:
        """Whether evaluating with these args needs a refreshed scene."""
        return self.needs_scene or any(args.get(a) not in (None, "") for a in self.scene_when)

    @property
    def doc(self) -> str:
        """The docstring's first paragraph on one line."""
        return " ".join((self.fn.__doc__ or "").strip().split("\n\n")[0].split())

    @cached_property
    def params(self) -> tuple[Param, ...]:
        """The arguments after ctx, as typed parameters (kind from the annotation)."""
        out = []
        for p in list(inspect.signature(self.fn).parameters.values())[1:]:
            annotation = str(p.annotation)
            optional = annotation.endswith(" | None")
            kind = _KIND_OF_ANNOTATION.get(annotation.removesuffix(" | None"), "any")
            has_default = p.default is not inspect.Parameter.empty
            out.append(Param(p.name, kind, required=not has_default, default=p.default if has_default else None,
                             nullable=optional))
        return tuple(out)

    def signature(self) -> str:
        """`name(arg, arg=default, ...)` and what it checks, for docs and `arbrain skills`."""
        args = ", ".join(p.name if p.required else f"{p.name}={p.default!r}" for p in self.params)
        scene = " [needs a refreshed scene]" if self.needs_scene else ""
        return f"{self.name}({args}){scene}\n        {self.doc}"

    def problem(self, args: Mapping[str, Any], skip: Callable[[Any], bool] = lambda v: False) -> str:
        """Why `args` do not fit this predicate, or "". `skip(value)` marks values not
        known yet (a port read at tick time), whose type is checked when they arrive."""
        declared = {p.name: p for p in self.params}
        unknown = sorted(set(args) - set(declared))
        if unknown:
            return f"condition {self.name}: unknown argument {unknown[0]!r} (arguments: {', '.join(declared)})"
        for p in self.params:
            if p.name not in args:
                if p.required:
                    return f"condition {self.name}: missing argument {p.name!r}"
                continue
            value = args[p.name]
            if skip(value):
                continue
            why = p.problem(value)
            if why:
                return f"condition {self.name}: {why}"
        return ""

    def check_args(self, args: Mapping[str, Any]) -> None:
        """Raise ConditionArgumentError unless `args` fit (no motion needed to find out)."""
        why = self.problem(args)
        if why:
            raise ConditionArgumentError(why)

    def __call__(self, ctx: ConditionContext, **args: Any) -> Result:
        self.check_args(args)
        return self.fn(ctx, **args)


_PREDICATES: dict[str, Predicate] = {}


def predicate(name: str, needs_scene: bool = False,
              scene_when: tuple[str, ...] = ()) -> Callable[[Callable[..., Result]], Callable[..., Result]]:
    """Register `fn(ctx, **args) -> (ok, reason)` under `name` (a class decorator for
    functions); needs_scene / scene_when say when it decides from object state."""

    def deco(fn: Callable[..., Result]) -> Callable[..., Result]:
        if name in _PREDICATES and _PREDICATES[name].fn is not fn:
            raise ValueError(f"a condition named {name!r} is already registered")
        _PREDICATES[name] = Predicate(name, fn, needs_scene, scene_when)
        return fn

    return deco


def get(name: str) -> Predicate:
    """The predicate registered under `name` (UnknownConditionError lists the known ones)."""
    try:
        return _PREDICATES[name]
    except KeyError:
        raise UnknownConditionError(f"unknown condition {name!r}; known conditions: {', '.join(_PREDICATES)}") from None


def all_predicates() -> Iterator[Predicate]:
    """Every registered predicate, in registration order."""
    return iter(list(_PREDICATES.values()))


def evaluate(condition: Condition, ctx: ConditionContext) -> Result:
    """Evaluate one Condition(name, args) in `ctx`."""
    return get(condition.name)(ctx, **condition.args)


def needs_scene(condition: Condition) -> bool:
    """Whether the condition decides from object state (refresh perception first)."""
    return get(condition.name).wants_scene(condition.args)
