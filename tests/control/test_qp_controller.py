"""CartesianQPController on the kinematic model (q <- q_next, no physics)."""
from __future__ import annotations

import numpy as np
import pytest

from bt_arbrain.control import CartesianQPController, ControlError
from bt_arbrain.control.solvers import BoxQPSolver
from bt_arbrain.geometry import pose_from_xyzyaw, rotation_angle

DT = 1e-3


def drive(ctrl: CartesianQPController, q: np.ndarray, T: np.ndarray, steps: int) -> tuple[np.ndarray, float, float]:
    """Run `steps` periods at a fixed target; return the final q and the worst position-limit
    and velocity-limit violations (rad)."""
    lim = ctrl.kin.limits
    worst_pos = worst_vel = 0.0
    for _ in range(steps):
        q_next = ctrl.step(q, T)
        worst_pos = max(worst_pos, lim.violation(q_next))
        worst_vel = max(worst_vel, float(np.max(np.abs(q_next - q) - lim.velocity * ctrl.dt)))
        q = q_next
    return q, worst_pos, worst_vel


@pytest.mark.parametrize("solver", ["daqp", "osqp"])
@pytest.mark.parametrize("xyzyaw", [(1.2, 0.3, 0.4, 0.0), (0.3, 0.0, -0.3, 3.0), (0.02, 0.0, 0.9, -2.5)])
def test_unreachable_target_never_breaks_limits(kin, solver, xyzyaw):
    ctrl = CartesianQPController(kin, DT, solver=solver)
    _, pos, vel = drive(ctrl, kin.nominal.copy(), pose_from_xyzyaw(xyzyaw), 2000)
    assert pos <= 1e-6 and vel <= 1e-6


def test_converges_on_the_kinematic_model(kin):
    ctrl = CartesianQPController(kin, DT)
    T = pose_from_xyzyaw((0.55, -0.15, 0.1, 0.6))
    q, _, _ = drive(ctrl, kin.nominal.copy(), T, 3000)
    T_q = kin.fk(q)
    assert np.linalg.norm(T_q[:3, 3] - T[:3, 3]) < 1e-4
    assert rotation_angle(T_q[:3, :3], T[:3, :3]) < 1e-3


def test_posture_term_stops_null_space_drift(kin):
    """Holding a pose for a long time leaves the redundant elbow where the posture term wants it."""
    ctrl = CartesianQPController(kin, DT)
    q0 = kin.nominal.copy()
    q, _, _ = drive(ctrl, q0, kin.fk(q0), 2000)
    assert np.max(np.abs(q - q0)) < 1e-6


def test_starting_beyond_a_limit_moves_back_or_holds(kin):
    """A measured q just outside the soft limits (inside the robot's own) is allowed: the
    joint may not move further out."""
    ctrl = CartesianQPController(kin, DT)
    q = kin.nominal.copy()
    q[3] = kin.limits.upper[3] + 0.01  # elbow stretched past the margin
    for _ in range(50):
        q_next = ctrl.step(q, pose_from_xyzyaw((0.9, 0.0, 0.5, 0.0)))  # pulls the elbow straight
        assert q_next[3] <= q[3] + 1e-12
        q = q_next


@pytest.mark.parametrize("bad", [np.nan, 3.5])
def test_invalid_joint_state_raises(kin, bad):
    ctrl = CartesianQPController(kin, DT)
    q = kin.nominal.copy()
    q[0] = bad
    with pytest.raises(ControlError):
        ctrl.step(q, kin.fk(kin.nominal))


class _Failing:
    name = "failing"

    def solve(self, H, f, lo, hi):
        return None


class _Overshooting:
    name = "overshooting"

    def solve(self, H, f, lo, hi):
        return hi + 1.0  # outside its box: must never reach the robot


@pytest.mark.parametrize("solver", [_Failing(), _Overshooting()])
def test_bad_solver_answers_raise(kin, solver: BoxQPSolver):
    ctrl = CartesianQPController(kin, DT, solver=solver)
    with pytest.raises(ControlError):
        ctrl.step(kin.nominal.copy(), pose_from_xyzyaw((0.5, 0.0, 0.2, 0.0)))


def test_feed_forward_is_followed(kin):
    """With the target moving at v_ff the end effector moves at v_ff (no lag from feedback)."""
    ctrl = CartesianQPController(kin, DT)
    q = kin.nominal.copy()
    T = kin.fk(q)
    v = np.array([0.1, 0.0, 0.0, 0.0, 0.0, 0.0])
    for _ in range(200):
        q = ctrl.step(q, T, v)  # the sample at t_k drives q_k -> q_k+1
        T = T.copy()
        T[0, 3] += v[0] * DT
    assert abs(kin.fk(q)[0, 3] - T[0, 3]) < 1e-5  # 0.01 mm at 0.1 m/s
