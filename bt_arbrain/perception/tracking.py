"""Identity across steps: give this frame's detections the ids of the previous scene.

Detections are matched to previous objects of the same concept (and colour, where the
colour is part of the id) by greedy nearest matching on base-frame position: first
within a tight gate (objects that stayed), then the leftovers within a wide gate (an
object the robot moved keeps its id). Unmatched detections get new ids from the
concept's id template; unmatched previous objects vanish, unless something now stands in
front of where they were (the arm) -- then they are kept, flagged occluded.
"""
from __future__ import annotations

import itertools
from dataclasses import replace

import numpy as np

from ..types import RGBD, ObjectDescriptor

#: Gates (m) of the two matching rounds.
STAY_GATE = 0.04
MOVE_GATE = 1.0
#: A previous object is hidden when the observed depth at its centre is this much (m) shorter.
OCCLUSION_MARGIN = 0.02


def group_key(obj: ObjectDescriptor, template: str) -> tuple[str, str]:
    """Objects only trade ids within a group: the concept, plus the colour when the id
    carries it ("{color}_block")."""
    return obj.concept, str(obj.attrs.get("color", "")) if "{color}" in template else ""


def greedy_match(a: np.ndarray, b: np.ndarray, gate: float) -> list[tuple[int, int]]:
    """Pairs (i, j) of rows of a (n, 3) and b (m, 3), nearest first, each used once,
    distance below gate (m)."""
    if len(a) == 0 or len(b) == 0:
        return []
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    pairs, used_i, used_j = [], set(), set()
    for flat in np.argsort(d, axis=None):
        i, j = divmod(int(flat), d.shape[1])
        if d[i, j] >= gate:
            break
        if i not in used_i and j not in used_j:
            pairs.append((i, j))
            used_i.add(i)
            used_j.add(j)
    return pairs


def new_ids(template: str, color: str, taken: set[str]) -> "itertools.Iterator[str]":
    """Fresh ids for a template: "{color}_block" -> red_block, red_block_2, ...;
    "brick_{k}" -> the lowest free brick_k; plain names -> name, name_2, ..."""
    if "{k}" in template:
        candidates = (template.format(k=k, color=color) for k in itertools.count())
    else:
        base = template.format(color=color)
        candidates = itertools.chain([base], (f"{base}_{n}" for n in itertools.count(2)))
    return (c for c in candidates if c not in taken)


def occluded(obj: ObjectDescriptor, rgbd: RGBD) -> bool:
    """True when the frame sees something in front of the object's centre (or it is out
    of the image, which is not evidence that it is gone)."""
    T_cam_base = np.linalg.inv(rgbd.T_base_cam)
    p = T_cam_base[:3, :3] @ obj.position + T_cam_base[:3, 3]
    if p[2] <= 0:
        return True
    u, v = (rgbd.K @ (p / p[2]))[:2]
    H, W = np.shape(rgbd.depth)
    iu, iv = int(round(u)), int(round(v))
    if not (0 <= iu < W and 0 <= iv < H):
        return True
    d = float(rgbd.depth[iv, iu])
    return bool(np.isfinite(d) and 0 < d < p[2] - OCCLUSION_MARGIN)


def assign_ids(detections: list[ObjectDescriptor], templates: dict[str, str], previous: dict[str, ObjectDescriptor],
               rgbd: RGBD) -> dict[str, ObjectDescriptor]:
    """Objects by id: detections (ids unset) renamed to match `previous`, plus previous
    objects kept because they are occluded. `templates` maps concept -> id template."""
    out: dict[str, ObjectDescriptor] = {}
    prev_by_group: dict[tuple[str, str], list[ObjectDescriptor]] = {}
    for o in previous.values():
        if o.concept in templates:
            prev_by_group.setdefault(group_key(o, templates[o.concept]), []).append(o)
    det_by_group: dict[tuple[str, str], list[ObjectDescriptor]] = {}
    for o in detections:
        det_by_group.setdefault(group_key(o, templates[o.concept]), []).append(o)
    taken = set(previous)
    for key in sorted(set(prev_by_group) | set(det_by_group)):
        prev = sorted(prev_by_group.get(key, []), key=lambda o: o.id)
        # Deterministic order for new ids: by x, then y.
        dets = sorted(det_by_group.get(key, []), key=lambda o: (round(o.position[0], 3), round(o.position[1], 3)))
        P = np.array([o.position for o in prev]).reshape(-1, 3)
        D = np.array([o.position for o in dets]).reshape(-1, 3)
        pairs = greedy_match(D, P, STAY_GATE)
        free_d = [i for i in range(len(dets)) if i not in {i for i, _ in pairs}]
        free_p = [j for j in range(len(prev)) if j not in {j for _, j in pairs}]
        pairs += [(free_d[i], free_p[j]) for i, j in greedy_match(D[free_d], P[free_p], MOVE_GATE)]
        matched_p = {j for _, j in pairs}
        for i, j in pairs:
            out[prev[j].id] = replace(dets[i], id=prev[j].id)
        for i in sorted(set(range(len(dets))) - {i for i, _ in pairs}):
            det = dets[i]
            new_id = next(new_ids(templates[det.concept], str(det.attrs.get("color", "")), taken | set(out)))
            out[new_id] = replace(det, id=new_id)
        for j in sorted(set(range(len(prev))) - matched_p):
            if occluded(prev[j], rgbd):
                out[prev[j].id] = replace(prev[j], mask=None, score=prev[j].score * 0.5,
                                          attrs={**prev[j].attrs, "occluded": True})
    return out
