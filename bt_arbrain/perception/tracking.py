"""Identity across steps: give this frame's detections the ids of the previous scene.

Detections are matched to previous objects of the same concept (and colour, where the
colour is part of the id) by greedy nearest matching on base-frame position: first
within a tight gate (objects that stayed), then the leftovers within a wide gate (an
object the robot moved keeps its id). A block whose colour was not seen (hidden in a
tower, colour UNKNOWN_COLOR) then takes the id and colour of the previous object of its
concept that stood there, of any colour; and a previous such block seen now in its colour
gives way to the coloured one, which keeps the id it had among its `aliases`. Unmatched
detections get new ids from the concept's id template; unmatched previous objects vanish,
unless something now stands in front of where they were (the arm, a block put on top of
them) -- then they are kept, flagged occluded.
"""
from __future__ import annotations

import itertools
from dataclasses import replace

import numpy as np

from ..types import RGBD, UNKNOWN_COLOR, ObjectDescriptor
from .concepts import ConceptModel

#: attrs key: the ids an object had before (an "unknown_block" of a tower renamed once its
#: colour was seen), oldest first, so a command read against an earlier scene finds it.
ALIASES = "aliases"
#: Gates (m) of the two matching rounds.
STAY_GATE = 0.04
MOVE_GATE = 1.0
#: A previous object is hidden when the observed surface above its centre is this much (m)
#: higher than its own top: something stands on or over it.
OCCLUSION_MARGIN = 0.01


def color_of(obj: ObjectDescriptor) -> str:
    """The colour name in an object's attrs ("" when it has none)."""
    return str(obj.attrs.get("color", ""))


def template_of(obj: ObjectDescriptor, models: dict[str, ConceptModel]) -> str:
    """The id template of an object's concept and colour."""
    return models[obj.concept].template(color_of(obj))


def group_key(obj: ObjectDescriptor, template: str) -> tuple[str, str]:
    """Objects only trade ids within a group: the concept, plus the colour when the id
    carries it ("{color}_block")."""
    return obj.concept, color_of(obj) if "{color}" in template else ""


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
    """True when the frame sees something higher than the object's top above its centre
    (or its centre is out of the image, which is not evidence that it is gone). Where the
    object still stood, its own top would be seen: so a block lifted off a tower, whose
    old place now shows the block below, is gone, not hidden."""
    half = 0.5 * np.abs(obj.pose[:3, :3]) @ obj.extent
    top = obj.position + np.array([0.0, 0.0, half[2]])
    T_cam_base = np.linalg.inv(rgbd.T_base_cam)
    p = T_cam_base[:3, :3] @ top + T_cam_base[:3, 3]
    if p[2] <= 0:
        return True
    u, v = (rgbd.K @ (p / p[2]))[:2]
    H, W = np.shape(rgbd.depth)
    iu, iv = int(round(u)), int(round(v))
    if not (0 <= iu < W and 0 <= iv < H):
        return True
    d = float(rgbd.depth[iv, iu])
    # Depth is along the optical axis; the camera looks down, so depth difference ~ height.
    return bool(np.isfinite(d) and 0 < d < p[2] - OCCLUSION_MARGIN)


def _rename(det: ObjectDescriptor, prev: ObjectDescriptor, stayed: bool) -> ObjectDescriptor:
    """A detection under a previous object's id; an unseen colour takes the previous one's.
    A box inferred hidden where a previous object stayed is where that one was seen: its
    xy and yaw are kept (the inference from the box on top is coarser), its height is the
    detection's."""
    out = replace(det, id=prev.id)
    if color_of(det) == UNKNOWN_COLOR and color_of(prev) != UNKNOWN_COLOR:
        out.attrs = {**det.attrs, "color": color_of(prev), "occluded": True}
    if prev.attrs.get(ALIASES):
        out.attrs = {**out.attrs, ALIASES: list(prev.attrs[ALIASES])}
    if stayed and det.attrs.get("inferred"):
        out.pose = prev.pose.copy()
        out.pose[2, 3] = det.pose[2, 3]
    return out


def assign_ids(detections: list[ObjectDescriptor], models: dict[str, ConceptModel],
               previous: dict[str, ObjectDescriptor], rgbd: RGBD) -> dict[str, ObjectDescriptor]:
    """Objects by id: detections (ids unset) renamed to match `previous`, plus previous
    objects kept because they are occluded. `models` are the concept models by name (id
    templates)."""
    out: dict[str, ObjectDescriptor] = {}
    prev_by_group: dict[tuple[str, str], list[ObjectDescriptor]] = {}
    for o in previous.values():
        if o.concept in models:
            prev_by_group.setdefault(group_key(o, template_of(o, models)), []).append(o)
    det_by_group: dict[tuple[str, str], list[ObjectDescriptor]] = {}
    for o in detections:
        det_by_group.setdefault(group_key(o, template_of(o, models)), []).append(o)
    taken = set(previous)
    free_dets: list[ObjectDescriptor] = []
    free_prev: list[ObjectDescriptor] = []
    for key in sorted(set(prev_by_group) | set(det_by_group)):
        prev = sorted(prev_by_group.get(key, []), key=lambda o: o.id)
        # Deterministic order for new ids: by x, then y.
        dets = sorted(det_by_group.get(key, []), key=lambda o: (round(o.position[0], 3), round(o.position[1], 3)))
        P = np.array([o.position for o in prev]).reshape(-1, 3)
        D = np.array([o.position for o in dets]).reshape(-1, 3)
        pairs = greedy_match(D, P, STAY_GATE)
        stayed = len(pairs)
        fd = [i for i in range(len(dets)) if i not in {i for i, _ in pairs}]
        fp = [j for j in range(len(prev)) if j not in {j for _, j in pairs}]
        # Objects of an unseen colour move only with the robot, which sees them first.
        if key[1] != UNKNOWN_COLOR:
            pairs += [(fd[i], fp[j]) for i, j in greedy_match(D[fd], P[fp], MOVE_GATE)]
        for n, (i, j) in enumerate(pairs):
            out[prev[j].id] = _rename(dets[i], prev[j], n < stayed)
        free_dets += [dets[i] for i in sorted(set(range(len(dets))) - {i for i, _ in pairs})]
        free_prev += [prev[j] for j in sorted(set(range(len(prev))) - {j for _, j in pairs})]
    # An unseen colour on either side matches any colour of its concept where it stood.
    wild = sorted(((float(np.linalg.norm(d.position - p.position)), i, j) for i, d in enumerate(free_dets)
                   for j, p in enumerate(free_prev) if d.concept == p.concept
                   and UNKNOWN_COLOR in (color_of(d), color_of(p)) and "{color}" in template_of(d, models)))
    paired_d: set[int] = set()
    used_p: set[int] = set()
    renamed: set[int] = set()
    gave_way: dict[int, ObjectDescriptor] = {}
    for dist, i, j in wild:
        if dist >= STAY_GATE:
            break
        if i in paired_d or j in used_p:
            continue
        paired_d.add(i)
        used_p.add(j)
        if color_of(free_dets[i]) == UNKNOWN_COLOR:
            renamed.add(i)
            out[free_prev[j].id] = _rename(free_dets[i], free_prev[j], True)
        else:  # the block is seen in its colour now: it takes that colour's id (below)
            gave_way[i] = free_prev[j]
    for i, det in enumerate(free_dets):
        if i not in renamed:
            new_id = next(new_ids(template_of(det, models), color_of(det), taken | set(out)))
            out[new_id] = replace(det, id=new_id)
            if i in gave_way:  # it was that one: what was said about it then still means it
                old = gave_way[i]
                out[new_id].attrs = {**det.attrs, ALIASES: [*old.attrs.get(ALIASES, []), old.id]}
    for j, prev_obj in enumerate(free_prev):
        if j not in used_p and occluded(prev_obj, rgbd):
            out[prev_obj.id] = replace(prev_obj, mask=None, score=prev_obj.score * 0.5,
                                       attrs={**prev_obj.attrs, "occluded": True})
    return out
