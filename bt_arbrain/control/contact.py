"""Contact mode: follow a path in a horizontal plane while regulating the normal force.

Under position control a fixed press depth gives about 60 N per mm (MEASURED.md), far too
stiff to set a force by depth. Instead the commanded height is an admittance state:

    z_ref' = k (F_meas - F_des),     F_meas = measured force along base +z on the hand (N)

so the hand sinks while the surface pushes back less than F_des and rises when it pushes
back more. Starting above the surface, the same law descends at k F_des (20 mm/s with the
defaults) until contact. The path's x, y and orientation are tracked as usual; its z is
ignored. Frames: base frame, z up (the board lies flat on the table).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ControlError
from .jitter import ForceWatch, Spread
from .qp_controller import CartesianQPController

#: Stiffness (N/m) of a surface pressed under position control: about 60 N per mm of
#: depth (MEASURED.md), what the admittance loop's gain multiplies.
PRESS_STIFFNESS = 60_000.0
#: Largest admittance loop gain k * PRESS_STIFFNESS * dt per control period. The loop is
#: a discrete integrator, e' = (1 - g) e: it rings at g near 1 and diverges past 2, sooner
#: with the force filter's lag. The defaults at 240 Hz give 0.5; at 120 Hz the same k gives
#: 1.0, and the wiping force was measured swinging 0-28 N around its 10 N target (40 % of
#: periods without contact), so a longer period lowers k instead.
MAX_LOOP_GAIN = 0.5


@dataclass(frozen=True)
class ContactParams:
    """force: F_des (N); admittance: k ((m/s)/N); max_force: safe-stop bound on the filtered
    force (N), judged on a low-pass that lengthens with the measured force noise
    (control.jitter.ForceWatch); max_depth: how far below `z_contact` the reference may sink before the surface
    counts as missing (m); max_speed: cap on |z_ref'| (m/s); filter_tau: time constant of the
    first-order low-pass on the measured force (s), which takes out contact-solver jitter."""

    force: float = 10.0
    admittance: float = 0.002
    max_force: float = 30.0
    max_depth: float = 0.01
    max_speed: float = 0.05
    filter_tau: float = 0.01


def admittance_for(admittance: float, dt: float) -> float:
    """`admittance` ((m/s)/N), or the largest one whose loop gain per period of dt (s)
    stays within MAX_LOOP_GAIN (with 0.2 % of slack, so that a period whose gain is at the bound
    -- the defaults at 240 Hz -- keeps its own value exactly)."""
    bound = MAX_LOOP_GAIN / (PRESS_STIFFNESS * dt)
    return admittance if admittance <= bound * 1.002 else bound


class ContactController:
    """Wraps a CartesianQPController: replaces the target's z (and the twist's v_z) by the
    admittance state. `z_contact` (m) is the expected grasp-frame height at first contact;
    `force_noise`, shared across a run's contact motions, measures the force noise."""

    def __init__(
        self, controller: CartesianQPController, z_contact: float, params: ContactParams = ContactParams(),
        force_noise: Spread | None = None,
    ) -> None:
        if not 0.0 < params.force < params.max_force:
            raise ValueError("need 0 < force < max_force")
        self.controller = controller
        self.z_contact = float(z_contact)
        self.params = params
        #: Commanded grasp-frame height (m); None until the first step sets it from q.
        self.z_ref: float | None = None
        #: Low-passed normal force (N).
        self.force = 0.0
        #: Where the bound is judged: the same force, averaged as long as its noise needs.
        # Pressing once the filtered force first comes near its target: from then on its
        # spread is the contact's noise.
        self.watch = ForceWatch(controller.dt, params.filter_tau, params.max_force - params.force, force_noise,
                                pressing_at=0.5 * params.force)
        #: The admittance k actually used ((m/s)/N): params.admittance, lowered where the
        #: control period would make the loop ring (MAX_LOOP_GAIN).
        self.admittance = admittance_for(params.admittance, controller.dt)

    @property
    def force_error(self) -> float:
        """Filtered normal force minus its target (N): near 0 once contact is established."""
        return self.force - self.params.force

    def target(self, T_path: np.ndarray, twist: np.ndarray, normal_force: float) -> tuple[np.ndarray, np.ndarray]:
        """Advance the admittance state one period with the measured normal force (N) and
        return the pose target and twist to track."""
        p = self.params
        judged = self.watch.add(normal_force)
        self.force = self.watch.fast  # the watch's fast average is the filtered force
        if judged > p.max_force:
            raise ControlError(f"contact force {judged:.1f} N over its bound {p.max_force:.1f} N "
                               f"(averaged over {self.watch.tau * 1e3:.0f} ms)")
        z_rate = float(np.clip(self.admittance * (self.force - p.force), -p.max_speed, p.max_speed))
        self.z_ref += z_rate * self.controller.dt
        if self.z_ref < self.z_contact - p.max_depth:
            raise ControlError(
                f"no contact {p.max_depth * 1e3:.0f} mm below the expected surface (z = {self.z_contact:.3f} m)"
            )
        T = T_path.copy()
        T[2, 3] = self.z_ref
        v = twist.copy()
        v[2] = z_rate
        return T, v

    def step(self, q: np.ndarray, T_path: np.ndarray, twist: np.ndarray, force: np.ndarray) -> np.ndarray:
        """Next joint position (rad) from q, given the path sample and the measured contact
        force on the hand (3,) N in the base frame (positive z pushes the hand up)."""
        if self.z_ref is None:
            self.z_ref = float(self.controller.kin.fk(q)[2, 3])
        T, v = self.target(T_path, twist, float(force[2]))
        return self.controller.step(q, T, v)
