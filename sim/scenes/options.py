"""Scene options from strings (`--scene-opt KEY=VALUE`): parsers and validation.

Every parser takes the option's name and its string value and returns the typed value or
raises SceneOptionError with a one-line reason.
"""
from __future__ import annotations

from typing import Any, Callable, Mapping

Parser = Callable[[str, str], Any]


class SceneOptionError(ValueError):
    """An unknown scene, an unknown option or a bad option value (one-line message)."""


def integer(lo: int, hi: int) -> Parser:
    """An integer in [lo, hi]."""
    def parse(name: str, value: str) -> int:
        try:
            n = int(value)
        except ValueError:
            raise SceneOptionError(f"option {name}={value!r}: expected an integer in [{lo}, {hi}]") from None
        if not lo <= n <= hi:
            raise SceneOptionError(f"option {name}={value!r}: must be in [{lo}, {hi}]")
        return n
    return parse


def real(lo: float, hi: float) -> Parser:
    """A finite number in [lo, hi]."""
    def parse(name: str, value: str) -> float:
        try:
            x = float(value)
        except ValueError:
            raise SceneOptionError(f"option {name}={value!r}: expected a number in [{lo}, {hi}]") from None
        if not lo <= x <= hi:  # also rejects nan
            raise SceneOptionError(f"option {name}={value!r}: must be in [{lo}, {hi}]")
        return x
    return parse


def boolean(name: str, value: str) -> bool:
    """1/0, true/false, yes/no, on/off."""
    v = value.strip().lower()
    if v in ("1", "true", "yes", "on"):
        return True
    if v in ("0", "false", "no", "off"):
        return False
    raise SceneOptionError(f"option {name}={value!r}: expected a boolean (1/0, true/false, on/off)")


def choice(*allowed: str) -> Parser:
    """One of the allowed words."""
    def parse(name: str, value: str) -> str:
        if value not in allowed:
            raise SceneOptionError(f"option {name}={value!r}: expected one of {', '.join(allowed)}")
        return value
    return parse


def words(allowed: tuple[str, ...], lo: int, hi: int, empty: str | None = None) -> Parser:
    """A comma-separated list of lo..hi words from `allowed` (repeats allowed); the word
    `empty` (e.g. "none"), if given, is the empty list."""
    def parse(name: str, value: str) -> list[str]:
        if empty is not None and value.strip() == empty:
            value = ""
        items = [w.strip() for w in value.split(",") if w.strip()]
        bad = [w for w in items if w not in allowed]
        if bad:
            raise SceneOptionError(f"option {name}={value!r}: unknown {bad[0]!r}, expected from {', '.join(allowed)}")
        if not lo <= len(items) <= hi:
            raise SceneOptionError(f"option {name}={value!r}: expected {lo} to {hi} comma-separated items")
        return items
    return parse


def chains(lo: int, hi: int, most: int) -> Parser:
    """`A/B[/C...][+D/E...]`: up to `most` chains of lo..hi names each, separated by "+",
    the names of one chain by "/" (e.g. stacks=red/green+blue/yellow). Returns the chains
    as lists of names; what the names mean is the scene's to check."""
    def parse(name: str, value: str) -> list[list[str]]:
        out = []
        for chain in value.split("+"):
            items = [w.strip() for w in chain.split("/")]
            if not all(items) or not lo <= len(items) <= hi:
                size = f"{lo}" if lo == hi else f"{lo} to {hi}"
                raise SceneOptionError(f"option {name}={value!r}: expected {size} names joined by '/' "
                                       f"per chain, chains joined by '+', got {chain.strip()!r}")
            out.append(items)
        if len(out) > most:
            raise SceneOptionError(f"option {name}={value!r}: at most {most} chains")
        return out
    return parse


def point(x_range: tuple[float, float], y_range: tuple[float, float]) -> Parser:
    """`x,y` (m) inside the given ranges."""
    def parse(name: str, value: str) -> tuple[float, float]:
        try:
            x, y = (float(v) for v in value.split(","))
        except ValueError:
            raise SceneOptionError(f"option {name}={value!r}: expected x,y in metres") from None
        if not (x_range[0] <= x <= x_range[1] and y_range[0] <= y <= y_range[1]):
            raise SceneOptionError(f"option {name}={value!r}: must lie in x {list(x_range)}, y {list(y_range)}")
        return (x, y)
    return parse


def points(x_range: tuple[float, float], y_range: tuple[float, float], most: int) -> Parser:
    """`x,y[+x,y...]`: up to `most` points (m), each as `point` reads it."""
    one = point(x_range, y_range)

    def parse(name: str, value: str) -> list[tuple[float, float]]:
        out = [one(name, v.strip()) for v in value.split("+")]
        if len(out) > most:
            raise SceneOptionError(f"option {name}={value!r}: at most {most} points")
        return out
    return parse


def named_points(x_range: tuple[float, float], y_range: tuple[float, float], most: int) -> Parser:
    """`NAME:x,y[+NAME:x,y...]`: up to `most` names, each with a point (m) as `point` reads
    it. Returns [(name, (x, y))]; what the names mean is the scene's to check."""
    one = point(x_range, y_range)

    def parse(name: str, value: str) -> list[tuple[str, tuple[float, float]]]:
        out = []
        for part in value.split("+"):
            label, sep, xy = part.partition(":")
            if not sep or not label.strip():
                raise SceneOptionError(f"option {name}={value!r}: expected NAME:x,y per item, items joined by '+', "
                                       f"got {part.strip()!r}")
            try:
                out.append((label.strip(), one(name, xy.strip())))
            except SceneOptionError as exc:  # name the whole item, not just its point
                raise SceneOptionError(f"option {name}={value!r}: {label.strip()}: {str(exc).split(': ', 1)[-1]}") \
                    from None
        if len(out) > most:
            raise SceneOptionError(f"option {name}={value!r}: at most {most} items")
        return out
    return parse


def resolution(name: str, value: str) -> tuple[int, int]:
    """`WxH` pixels, each in [64, 1920]."""
    try:
        w, h = (int(v) for v in value.lower().split("x"))
    except ValueError:
        raise SceneOptionError(f"option {name}={value!r}: expected WIDTHxHEIGHT, e.g. 640x480") from None
    if not (64 <= w <= 1920 and 64 <= h <= 1920):
        raise SceneOptionError(f"option {name}={value!r}: width and height must be in [64, 1920]")
    return (w, h)


def parse_options(scene: str, options: Mapping[str, str] | None,
                  spec: Mapping[str, tuple[Parser, Any]]) -> dict[str, Any]:
    """Typed options: spec maps name -> (parser, default); unknown names are an error."""
    given = dict(options or {})
    unknown = sorted(set(given) - set(spec))
    if unknown:
        raise SceneOptionError(f"scene {scene!r} has no option {unknown[0]!r} (known: {', '.join(sorted(spec))})")
    out = {}
    for name, (parse, default) in spec.items():
        out[name] = parse(name, str(given[name]).strip()) if name in given else default
    return out
