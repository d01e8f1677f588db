"""Vectorised support and containment tests (thesis 3.4, ``isOn`` and ``isIn``): for every free
object at once, the surface it lies on and the container it is in."""

from __future__ import annotations

import numpy as np

from .geometry import Body


def _arrays(bodies: list[Body]) -> dict:
    pos = np.array([b.position for b in bodies], dtype=float).reshape(-1, 3)
    half = np.array([b.half for b in bodies], dtype=float).reshape(-1, 3)
    ids = np.array([b.id for b in bodies], dtype=object)
    return {"pos": pos, "half": half, "yaw": np.array([b.yaw for b in bodies], dtype=float),
            "bottom": pos[:, 2] - half[:, 2], "top": pos[:, 2] + half[:, 2], "area": half[:, 0] * half[:, 1],
            "ids": ids, "other": lambda h: ids[:, None] != h["ids"][None, :]}


def _local(points: np.ndarray, h: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points (N,3) in each holder's frame: (N, H) arrays of x, y and z offsets."""
    d = points[:, None, :] - h["pos"][None, :, :]
    c, s = np.cos(-h["yaw"])[None, :], np.sin(-h["yaw"])[None, :]
    return c * d[..., 0] - s * d[..., 1], s * d[..., 0] + c * d[..., 1], d[..., 2]


def _best_holder(objects: list[Body], holders: list[Body], mask_of, by_gap: bool = False) -> list[Body | None]:
    """For each object, the holder (container or surface) the mask admits: the smallest container,
    or the surface whose top is nearest to the object's bottom."""
    if not objects or not holders:
        return [None] * len(objects)
    o, h = _arrays(objects), _arrays(holders)
    mask = mask_of(o, h)
    if by_gap:
        score = np.abs(o["bottom"][:, None] - h["top"][None, :])
    else:
        score = np.broadcast_to(h["area"][None, :], mask.shape)
    score = np.where(mask, score, np.inf)
    best = np.argmin(score, axis=1)
    ok = mask[np.arange(len(objects)), best]
    return [holders[j] if k else None for j, k in zip(best, ok)]
SAMPLES = 5
