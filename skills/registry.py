"""The atomic action library A_atom: skills join by registration, looked up by name."""
from __future__ import annotations

from typing import Iterator, TypeVar

from bt_arbrain import verification
from bt_arbrain.errors import ArbrainError

from .base import Skill


class UnknownSkillError(ArbrainError, KeyError):
    """No skill of that name is registered; the message lists the known ones."""

    def __str__(self) -> str:  # KeyError would print the message with quotes
        return str(self.args[0])


_SKILLS: dict[str, type[Skill]] = {}
S = TypeVar("S", bound=type[Skill])


def register(cls: S) -> S:
    """Add a Skill subclass to the library (usable as a class decorator).

    Registering a second, different class under a taken name is an error: a silent
    replacement would change what every plan means."""
    name = getattr(cls, "name", "")
    if not (isinstance(cls, type) and issubclass(cls, Skill)) or not name:
        raise TypeError(f"register() needs a Skill subclass with a name, got {cls!r}")
    existing = _SKILLS.get(name)
    if existing is not None and existing is not cls:
        raise ValueError(f"a skill named {name!r} is already registered ({existing.__module__})")
    _SKILLS[name] = cls
    return cls


def get(name: str) -> type[Skill]:
    """The skill class for an action kind rho, e.g. get("move")."""
    try:
        return _SKILLS[name]
    except KeyError:
        raise UnknownSkillError(f"unknown skill {name!r}; known skills: {', '.join(_SKILLS)}") from None


def all_skills() -> Iterator[type[Skill]]:
    """Every registered skill, in registration order."""
    return iter(list(_SKILLS.values()))


def names() -> tuple[str, ...]:
    """The registered action kinds."""
    return tuple(_SKILLS)


def describe() -> str:
    """The library as text for `arbrain skills`: each skill with its parameters (units,
    defaults), cost terms and verification conditions."""
    header = (
        "Atomic action library (poses [x, y, z, yaw] of the grasp frame, base frame, m / rad;\n"
        "cost terms: d = end-effector translation m, theta = yaw rotation rad, g = gripper operations)"
    )
    cards = [skill.describe() for skill in all_skills()]
    preds = "\n".join(f"    {p.signature()}" for p in verification.all_predicates())
    return "\n\n".join([header, *cards, "Verification predicates:\n" + preds])
