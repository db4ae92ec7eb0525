"""Spatial relations R_t between perceived objects (base frame, metres).

on(a, b): a rests on b (a's bottom at b's top, footprints overlapping); supports(b, a) is
its converse for objects that bear others (the pyramid's support relations); in(a, bowl)
for objects resting inside a bowl's region, with the bowl's id, and for what stands on
them; near(a, b), both directions, for objects whose footprints are closer than NEAR_GAP.
"""
from __future__ import annotations

from itertools import combinations

import cv2
import numpy as np

from ..types import ObjectDescriptor, Relation
from .bowls import inside

#: Height mismatch (m) still counted as contact between a bottom and a top.
CONTACT_TOL = 0.012
#: Footprint overlap (fraction of the smaller footprint) needed for "on".
MIN_OVERLAP = 0.1
#: Edge-to-edge distance (m) below which two objects are "near".
NEAR_GAP = 0.03


def vertical_span(obj: ObjectDescriptor) -> tuple[float, float]:
    """(bottom, top) heights (m) of an object's oriented box."""
    half = 0.5 * np.abs(obj.pose[:3, :3]) @ obj.extent
    return float(obj.position[2] - half[2]), float(obj.position[2] + half[2])


def footprint(obj: ObjectDescriptor) -> tuple[tuple[float, float], tuple[float, float], float]:
    """OpenCV rotated rectangle (centre, size, angle deg) of the box seen from above, in mm."""
    R = obj.pose[:3, :3]
    # The horizontal sides: the extents of the two body axes closest to horizontal.
    axes = np.argsort(np.abs(R[2, :]))[:2]
    horiz = R[:2, axes[0]]
    size = (float(obj.extent[axes[0]] * 1e3), float(obj.extent[axes[1]] * 1e3))
    angle = float(np.degrees(np.arctan2(horiz[1], horiz[0])))
    return (float(obj.position[0] * 1e3), float(obj.position[1] * 1e3)), size, angle


def overlap_fraction(a: ObjectDescriptor, b: ObjectDescriptor) -> float:
    """Intersection of two footprints over the smaller one's area."""
    ra, rb = footprint(a), footprint(b)
    kind, pts = cv2.rotatedRectangleIntersection(ra, rb)
    if kind == cv2.INTERSECT_NONE or pts is None:
        return 0.0
    inter = cv2.contourArea(cv2.convexHull(pts))
    return float(inter / max(min(ra[1][0] * ra[1][1], rb[1][0] * rb[1][1]), 1e-9))


def rests_on(a: ObjectDescriptor, b: ObjectDescriptor) -> bool:
    """a's bottom touches b's top and their footprints overlap."""
    return abs(vertical_span(a)[0] - vertical_span(b)[1]) < CONTACT_TOL and overlap_fraction(a, b) > MIN_OVERLAP


def footprint_gap(a: ObjectDescriptor, b: ObjectDescriptor) -> float:
    """Edge-to-edge distance (m) of two footprints, 0 when they touch or overlap: for
    convex polygons the nearest points include a corner of one of them."""
    pa, pb = (cv2.boxPoints(footprint(o)).astype(np.float32) for o in (a, b))
    d = min(-cv2.pointPolygonTest(poly, (float(x), float(y)), True)
            for poly, corners in ((pb, pa), (pa, pb)) for x, y in corners)
    return max(d, 0.0) * 1e-3


def containing_bowl(obj: ObjectDescriptor, bowls: dict[str, dict]) -> str | None:
    """Id of the bowl whose inner radius holds an object's centre (xy), if any."""
    return next((bowl_id for bowl_id, region in sorted(bowls.items()) if inside(region, obj.position)), None)


def infer_relations(objects: dict[str, ObjectDescriptor], bowls: dict[str, dict] | None = None,
                    bearers: tuple[str, ...] = ("brick", "block", "board")) -> list[Relation]:
    """R_t over the objects; `bowls` are the bowl regions by bowl id: in(a, bowl) for the
    objects in state in_bowl, in the bowl that holds them, and for what stands on them."""
    rels: list[Relation] = []
    movable = [o for o in objects.values() if o.concept not in ("bowl",)]
    for a, b in combinations(sorted(movable, key=lambda o: o.id), 2):
        for top, bottom in ((a, b), (b, a)):
            if rests_on(top, bottom):
                rels.append(Relation("on", top.id, bottom.id))
                if bottom.concept in bearers:
                    rels.append(Relation("supports", bottom.id, top.id))
        if footprint_gap(a, b) < NEAR_GAP:
            rels += [Relation("near", a.id, b.id), Relation("near", b.id, a.id)]
    inside = {o.id: bowl for o in sorted(objects.values(), key=lambda o: o.id)
              if o.state == "in_bowl" and (bowl := containing_bowl(o, bowls or {})) is not None}
    # What stands on something in a bowl is in it too (a tower standing in it), as the goal
    # language's in() reads.
    on = [(r.subject, r.object) for r in rels if r.kind == "on"]
    grew = True
    while grew:
        grew = False
        for top, bottom in on:
            if bottom in inside and top not in inside:
                inside[top] = inside[bottom]
                grew = True
    return rels + [Relation("in", o, bowl) for o, bowl in sorted(inside.items())]


def support_of(obj: ObjectDescriptor, objects: dict[str, ObjectDescriptor], relations: list[Relation],
               bowls: dict[str, dict]) -> str | None:
    """What an object rests on, by id: its bowl (in_bowl, on the bowl's floor), the object
    it is on with the most footprint overlap (a brick across two), "table" for the table,
    None for an object resting on nothing seen (held)."""
    if obj.state == "in_bowl":
        return next((r.object for r in relations if r.kind == "in" and r.subject == obj.id), None)
    under = [objects[r.object] for r in relations if r.kind == "on" and r.subject == obj.id]
    if under:
        return max(under, key=lambda b: (overlap_fraction(obj, b), b.id)).id
    return "table" if obj.attrs.get("support_height") is not None else None
