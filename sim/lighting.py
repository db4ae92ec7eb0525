"""The light the simulated camera renders with, and seeded variations of it.

pybullet's tiny renderer lights a scene with one directional light: a direction, an RGB
colour, a distance (for shadows) and ambient / diffuse / specular coefficients. `Lighting`
holds those; `DEFAULT_LIGHTING` is what the perception models were tuned under (docs/sim.md).
`random_lighting` draws what a lab's lights vary in: where the light comes from, how
bright it is, its colour temperature and whether objects cast shadows.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

#: The renderer's default coefficients (pybullet's TinyRenderer).
AMBIENT, DIFFUSE, SPECULAR = 0.6, 0.35, 0.05
#: Colour temperature of the default light (K): white.
NEUTRAL_KELVIN = 6500.0


def kelvin_rgb(kelvin: float) -> tuple[float, float, float]:
    """The RGB colour (each 0..1, brightest channel 1) of a black body at `kelvin`, relative
    to 6500 K, by Tanner Helland's published fit of the CIE data (1000-40000 K)."""
    t = min(max(kelvin, 1000.0), 40000.0) / 100.0

    def rgb(temp: float) -> np.ndarray:
        r = 255.0 if temp <= 66 else 329.698727446 * (temp - 60) ** -0.1332047592
        g = 99.4708025861 * math.log(temp) - 161.1195681661 if temp <= 66 else \
            288.1221695283 * (temp - 60) ** -0.0755148492
        b = 255.0 if temp >= 66 else (0.0 if temp <= 19 else 138.5177312231 * math.log(temp - 10) - 305.0447927307)
        return np.clip([r, g, b], 1.0, 255.0)

    c = rgb(t) / rgb(NEUTRAL_KELVIN / 100.0)
    c = c / c.max()
    return (float(c[0]), float(c[1]), float(c[2]))


@dataclass(frozen=True)
class Lighting:
    """One light: direction (towards the light, base frame), colour (RGB 0..1), intensity
    (scales the ambient and diffuse terms; 1 = default), colour temperature (K, for the
    record), shadows on or off."""

    direction: tuple[float, float, float] = (0.4, 0.3, 1.0)
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    kelvin: float = NEUTRAL_KELVIN
    shadow: bool = False

    def render_args(self) -> dict[str, Any]:
        """Keyword arguments of p.getCameraImage for this light."""
        return {"lightDirection": list(self.direction), "lightColor": list(self.color),
                "lightDistance": 2.0, "shadow": int(self.shadow),
                "lightAmbientCoeff": AMBIENT * self.intensity, "lightDiffuseCoeff": DIFFUSE * self.intensity,
                "lightSpecularCoeff": SPECULAR}

    def to_dict(self) -> dict[str, Any]:
        return {"direction": [round(v, 4) for v in self.direction], "color": [round(v, 4) for v in self.color],
                "intensity": round(self.intensity, 4), "kelvin": round(self.kelvin, 1), "shadow": self.shadow}


DEFAULT_LIGHTING = Lighting()


def random_lighting(rng: np.random.Generator, max_intensity_change: float = 0.4,
                    kelvin_range: tuple[float, float] = (3500.0, 8000.0)) -> Lighting:
    """A seeded light: from anywhere in the upper hemisphere at least 30 degrees above the
    table, intensity 1 +- max_intensity_change, colour temperature in kelvin_range (warm
    tungsten to overcast daylight), shadows on or off with equal odds."""
    azimuth = rng.uniform(-math.pi, math.pi)
    elevation = rng.uniform(math.radians(30.0), math.radians(90.0))
    direction = (math.cos(elevation) * math.cos(azimuth), math.cos(elevation) * math.sin(azimuth),
                 math.sin(elevation))
    kelvin = float(rng.uniform(*kelvin_range))
    return replace(DEFAULT_LIGHTING, direction=tuple(round(v, 6) for v in direction), color=kelvin_rgb(kelvin),
                   intensity=float(rng.uniform(1.0 - max_intensity_change, 1.0 + max_intensity_change)),
                   kelvin=kelvin, shadow=bool(rng.random() < 0.5))
