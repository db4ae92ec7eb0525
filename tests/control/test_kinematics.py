"""PandaKinematics: FK against pybullet, Jacobian against finite differences, IK."""
from __future__ import annotations

import numpy as np
import pinocchio as pin
import pybullet as p
import pytest
from control_helpers import URDF, random_q

from bt_arbrain.control import JointLimits, PandaKinematics
from bt_arbrain.control.kinematics import wrist_friendly_yaw
from bt_arbrain.control.limits import FER_LOWER, FER_UPPER
from bt_arbrain.geometry import pose_from_xyzyaw, rotation_angle


def test_fk_matches_pybullet(kin):
    """Against pybullet's URDF frame of link 11 (panda_grasptarget), joints mapped by name."""
    cid = p.connect(p.DIRECT)
    try:
        uid = p.loadURDF(URDF, useFixedBase=True, physicsClientId=cid)
        index = {p.getJointInfo(uid, j, physicsClientId=cid)[1].decode(): j
                 for j in range(p.getNumJoints(uid, physicsClientId=cid))}
        link = index[kin.ee_frame]  # a fixed joint's index is its child link's index
        rng = np.random.default_rng(0)
        for _ in range(20):
            q = random_q(kin, rng)
            for name, v in zip(kin.joint_names, q):
                p.resetJointState(uid, index[name], float(v), physicsClientId=cid)
            s = p.getLinkState(uid, link, computeForwardKinematics=True, physicsClientId=cid)
            R_bullet = np.array(p.getMatrixFromQuaternion(s[5])).reshape(3, 3)
            T = kin.fk(q)
            assert np.linalg.norm(T[:3, 3] - np.array(s[4])) < 1e-6
            assert rotation_angle(T[:3, :3], R_bullet) < 1e-6
    finally:
        p.disconnect(cid)


def test_jacobian_is_local_world_aligned(kin):
    """Columns equal d/dq_i of [p; rotation vector] in base axes (finite differences)."""
    q = random_q(kin, np.random.default_rng(1))
    J = kin.jacobian(q)
    T0, h = kin.fk(q), 1e-6
    for i in range(7):
        dq = np.zeros(7)
        dq[i] = h
        T1 = kin.fk(q + dq)
        col = np.concatenate(((T1[:3, 3] - T0[:3, 3]) / h, pin.log3(T1[:3, :3] @ T0[:3, :3].T) / h))
        np.testing.assert_allclose(J[:, i], col, atol=1e-5)


def test_limits_are_the_real_fer_with_margin(kin):
    assert np.allclose(kin.limits.lower, FER_LOWER + 0.02)
    assert np.allclose(kin.limits.upper, FER_UPPER - 0.02)
    assert np.allclose(kin.limits.velocity[:4], 2.175 * 0.5)
    assert np.all(kin.limits.lower <= kin.nominal) and np.all(kin.nominal <= kin.limits.upper)


def test_joint_order_is_checked():
    with pytest.raises(ValueError):
        PandaKinematics(URDF, arm_joints=tuple(f"panda_joint{i}" for i in (2, 1, 3, 4, 5, 6, 7)))


@pytest.mark.parametrize("xyzyaw", [(0.5, 0.0, 0.2, 0.0), (0.4, -0.25, 0.03, 1.2), (0.65, 0.25, 0.3, -2.0)])
def test_ik_reaches_and_respects_limits(kin, xyzyaw):
    T = pose_from_xyzyaw(xyzyaw)
    q = kin.ik(T, kin.nominal)
    assert q is not None
    assert kin.limits.violation(q) == 0.0
    T_q = kin.fk(q)
    assert np.linalg.norm(T_q[:3, 3] - T[:3, 3]) <= 1e-3
    assert rotation_angle(T_q[:3, :3], T[:3, :3]) <= 1e-2


@pytest.mark.parametrize("xyzyaw", [(1.3, 0.0, 0.2, 0.0), (0.0, 0.0, -0.4, 0.0), (0.05, 0.0, 0.1, 0.0)])
def test_ik_returns_none_when_unreachable(kin, xyzyaw):
    assert kin.ik(pose_from_xyzyaw(xyzyaw), kin.nominal) is None


def test_ik_gives_up_after_a_bounded_search(kin, monkeypatch):
    """Plan selection calls IK per candidate, so an unreachable pose must cost a bounded
    search: two starts (the given posture, then the seeded one), max_iter iterations each.
    (Its speed is a benchmark figure, not a test: `arbrain bench planning` latencies.)"""
    calls = []
    dls = kin._dls
    monkeypatch.setattr(kin, "_dls", lambda T, q, tp, tr, it: calls.append(it) or dls(T, q, tp, tr, it))
    assert kin.ik(pose_from_xyzyaw((1.3, 0.0, 0.2, 0.0)), kin.nominal, max_iter=50) is None
    assert calls == [50, 50]


def test_tighter_limits_bind_ik():
    """A joint range that excludes every solution makes the target unreachable."""
    lim = JointLimits.fer()
    upper = lim.upper.copy()
    upper[0] = -1.0  # shoulder may only face y < 0
    kin = PandaKinematics(URDF, limits=JointLimits(lim.lower, upper, lim.velocity, lim.hard_lower, lim.hard_upper))
    assert kin.ik(pose_from_xyzyaw((0.3, 0.4, 0.2, 0.0)), kin.nominal) is None


def test_wrist_friendly_yaw_keeps_joint_7_central(kin):
    """Of the two equivalent yaws of a symmetric grasp, the chosen one has IK solutions with
    joint 7 well inside its range."""
    for yaw in np.linspace(-np.pi, np.pi, 9):
        chosen = wrist_friendly_yaw(yaw, 0.5, 0.2)
        assert abs((chosen - yaw) / np.pi - round((chosen - yaw) / np.pi)) < 1e-12
        q = kin.ik(pose_from_xyzyaw((0.5, 0.2, 0.1, chosen)))
        assert q is not None and abs(q[6]) < np.pi / 2 + 0.1
