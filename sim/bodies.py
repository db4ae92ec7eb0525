"""Primitive bodies built from catalog dimensions (metres, kilograms, base frame).

Every builder returns the pybullet body id. Friction is bullet's lateral friction; bullet
multiplies the two bodies' coefficients at a contact.
"""
from __future__ import annotations

import math
from typing import Sequence

import pybullet as p

from bt_arbrain.catalog import BowlModel

#: Named RGBA colours: saturated, well apart in hue so perception can threshold them.
COLORS: dict[str, tuple[float, float, float, float]] = {
    "red": (0.85, 0.10, 0.10, 1.0),
    "green": (0.10, 0.70, 0.15, 1.0),
    "blue": (0.10, 0.25, 0.90, 1.0),
    "yellow": (0.95, 0.85, 0.10, 1.0),
    "orange": (1.00, 0.50, 0.05, 1.0),
    "purple": (0.55, 0.15, 0.75, 1.0),
    "cyan": (0.10, 0.80, 0.85, 1.0),
    "pink": (0.98, 0.45, 0.70, 1.0),
    "brown": (0.42, 0.22, 0.08, 1.0),
    "gray": (0.38, 0.38, 0.40, 1.0),  # darker than the table; height tells it from the table
    "tan": (0.72, 0.50, 0.28, 1.0),  # bricks
    "dark": (0.12, 0.12, 0.14, 1.0),  # eraser
    "white": (0.96, 0.96, 0.96, 1.0),  # board, bowl
    "lightblue": (0.65, 0.82, 0.95, 1.0),  # pyramid target area
}

Vec3 = Sequence[float]
Quat = Sequence[float]
IDENTITY: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)


def yaw_quat(yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) quaternion of a rotation by yaw (rad) about z."""
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def _finish(cid: int, uid: int, friction: float) -> int:
    # Rolling/spinning friction stay zero: boxes rest on faces, and the sphere should roll.
    p.changeDynamics(uid, -1, lateralFriction=friction, physicsClientId=cid)
    return uid


def box(cid: int, size: Vec3, mass: float, rgba: Sequence[float], pos: Vec3, quat: Quat = IDENTITY,
        friction: float = 1.0, anchored: bool = False) -> int:
    """A box of full side lengths `size` (m); mass 0 makes it static. `anchored`: its
    resting contacts hold where they are (a friction anchor), for objects built into rows
    and stacks that must not creep; an object meant to slide in use (the eraser) is not."""
    half = [s / 2.0 for s in size]
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=cid)
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=list(rgba), physicsClientId=cid)
    uid = p.createMultiBody(mass, col, vis, list(pos), list(quat), physicsClientId=cid)
    if anchored:
        # Without an anchor, boxes at rest in contact with each other creep: two bricks end
        # to end with a third across them moved 10-22 mm in a minute in a pyramid scene, and
        # a touching pair of a pyramid's base row slid 15 mm out of its slot in 40 s of a
        # trial (under 0.3 mm a minute anchored; tests/sim/test_resting_contacts.py). While
        # sliding, an anchored contact sticks and slips: an anchored eraser's wiping force
        # swung 1-17 N about its 10 N.
        p.changeDynamics(uid, -1, frictionAnchor=1, physicsClientId=cid)
    return _finish(cid, uid, friction)


def cylinder(cid: int, radius: float, height: float, mass: float, rgba: Sequence[float], pos: Vec3,
             quat: Quat = IDENTITY, friction: float = 1.0) -> int:
    """An upright cylinder (axis along its z) of radius and full height (m)."""
    col = p.createCollisionShape(p.GEOM_CYLINDER, radius=radius, height=height, physicsClientId=cid)
    vis = p.createVisualShape(p.GEOM_CYLINDER, radius=radius, length=height, rgbaColor=list(rgba),
                              physicsClientId=cid)
    uid = p.createMultiBody(mass, col, vis, list(pos), list(quat), physicsClientId=cid)
    return _finish(cid, uid, friction)


def sphere(cid: int, radius: float, mass: float, rgba: Sequence[float], pos: Vec3, friction: float = 1.0) -> int:
    """A sphere of radius (m)."""
    col = p.createCollisionShape(p.GEOM_SPHERE, radius=radius, physicsClientId=cid)
    vis = p.createVisualShape(p.GEOM_SPHERE, radius=radius, rgbaColor=list(rgba), physicsClientId=cid)
    uid = p.createMultiBody(mass, col, vis, list(pos), physicsClientId=cid)
    # A little rolling friction so a nudged sphere stops within the workspace.
    p.changeDynamics(uid, -1, rollingFriction=0.001, physicsClientId=cid)
    return _finish(cid, uid, friction)


def shape(cid: int, concept: str, extent: Sequence[float], mass: float, rgba: Sequence[float], pos: Vec3,
          quat: Quat = IDENTITY) -> int:
    """A primitive by concept: "cylinder" (diameter extent[0], height extent[2], upright),
    "sphere" (diameter extent[0]), anything else a box of full sides `extent` (m)."""
    if concept == "cylinder":
        return cylinder(cid, extent[0] / 2.0, extent[2], mass, rgba, pos, quat)
    if concept == "sphere":
        return sphere(cid, extent[0] / 2.0, mass, rgba, pos)
    return box(cid, extent, mass, rgba, pos, quat)


#: Width / length of the bowl's floor boxes: four such boxes at 45-degree steps cover a disk
#: of their half-length (the worst direction, 22.5 degrees off, still reaches 1.08 r).
FLOOR_BOX_ASPECT = 0.42


def bowl(cid: int, model: BowlModel, mass: float, rgba: Sequence[float], pos: Vec3, segments: int = 20) -> int:
    """An open bowl as ONE rigid body: a disk floor plus a ring of wall boxes.

    The body origin is the centre of its bounding box (pos z = wall_height / 2 puts it on
    the table), so the rim is at origin z + wall_height / 2.
    """
    r_mid = model.inner_radius + model.wall_thickness / 2.0
    # Each wall box spans its ring sector with a little overlap so the ring is closed.
    chord = 2.0 * (model.inner_radius + model.wall_thickness) * math.tan(math.pi / segments) * 1.05
    # The walls stop 1 mm above the floor's underside: only the floor touches the table,
    # which keeps the bowl's contact manifold (and the physics step) small.
    lift = 0.001
    wall_half = [model.wall_thickness / 2.0, chord / 2.0, (model.wall_height - lift) / 2.0]
    bottom = -model.wall_height / 2.0
    # The floor is four boxes turned by 45 degrees (their union covers the disk of radius
    # r_mid): a block resting on a cylinder floor kept wobbling (about 0.2 rad/s) in bullet,
    # so it never came to rest; box-on-box contact settles.
    floor_half = [r_mid, FLOOR_BOX_ASPECT * r_mid, model.floor_thickness / 2.0]
    floor_z = bottom + model.floor_thickness / 2.0
    types, halves, radii, lengths = [p.GEOM_BOX] * 4, [floor_half] * 4, [0.0] * 4, [0.0] * 4
    positions = [[0.0, 0.0, floor_z]] * 4
    quats = [list(p.getQuaternionFromEuler((0.0, 0.0, k * math.pi / 4))) for k in range(4)]
    for k in range(segments):
        a = 2.0 * math.pi * k / segments
        types.append(p.GEOM_BOX)
        halves.append(wall_half)
        radii.append(0.0)
        lengths.append(0.0)
        positions.append([r_mid * math.cos(a), r_mid * math.sin(a), lift / 2.0])
        quats.append(list(p.getQuaternionFromEuler((0.0, 0.0, a))))
    col = p.createCollisionShapeArray(types, radii=radii, halfExtents=halves, lengths=lengths,
                                      collisionFramePositions=positions, collisionFrameOrientations=quats,
                                      physicsClientId=cid)
    vis = p.createVisualShapeArray(types, radii=radii, halfExtents=halves, lengths=lengths,
                                   visualFramePositions=positions, visualFrameOrientations=quats, physicsClientId=cid)
    uid = p.createMultiBody(mass, col, vis, list(pos), list(IDENTITY), physicsClientId=cid)
    p.changeVisualShape(uid, -1, rgbaColor=list(rgba), physicsClientId=cid)
    return _finish(cid, uid, 0.8)


def marker(cid: int, size: Sequence[float], rgba: Sequence[float], pos: Vec3, quat: Quat = IDENTITY) -> int:
    """A visual-only thin rectangle (no collision): a region painted on the table.

    size = (lx, ly) (m); it is drawn 0.5 mm thick with its underside on the table.
    """
    half = [size[0] / 2.0, size[1] / 2.0, 0.00025]
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=list(rgba), physicsClientId=cid)
    return p.createMultiBody(0.0, -1, vis, [pos[0], pos[1], pos[2] + half[2]], list(quat), physicsClientId=cid)


def board(cid: int, size: Sequence[float], rgba: Sequence[float], pos: Vec3, quat: Quat = IDENTITY,
          friction: float = 0.5) -> tuple[int, int]:
    """A static whiteboard: a box (the body, centre at pos) plus a textured quad on its top
    face as link 0, because pybullet's box UVs do not span a face. Returns (body, quad link).

    The quad's UVs run u along the board's +x and v along its +y.
    """
    lx, ly, h = size[0] / 2.0, size[1] / 2.0, size[2] / 2.0
    z = h + 1e-4  # just above the box top so the renderer never mixes the two surfaces
    verts = [[-lx, -ly, z], [lx, -ly, z], [lx, ly, z], [-lx, ly, z]]
    quad = p.createVisualShape(p.GEOM_MESH, vertices=verts, indices=[0, 1, 2, 0, 2, 3],
                               uvs=[[0, 0], [1, 0], [1, 1], [0, 1]], normals=[[0, 0, 1]] * 4, physicsClientId=cid)
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=[lx, ly, h], physicsClientId=cid)
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[lx, ly, h], rgbaColor=list(rgba), physicsClientId=cid)
    uid = p.createMultiBody(0.0, col, vis, list(pos), list(quat), linkMasses=[0.0], linkCollisionShapeIndices=[-1],
                            linkVisualShapeIndices=[quad], linkPositions=[[0, 0, 0]], linkOrientations=[list(IDENTITY)],
                            linkInertialFramePositions=[[0, 0, 0]], linkInertialFrameOrientations=[list(IDENTITY)],
                            linkParentIndices=[0], linkJointTypes=[p.JOINT_FIXED], linkJointAxis=[[0, 0, 1]],
                            physicsClientId=cid)
    return _finish(cid, uid, friction), 0
