"""A broad training vocabulary: hundreds of pseudo-signs composed from Stokoe's parameters.

An embedder trained on the 12 paper signs of a fold learns those 12 instead of what makes
signs differ; one-shot recognition of a sign nobody trained on needs many signs to learn
from. A pseudo-sign is drawn like the paper's signs are written — a handshape, a palm
orientation, a location and a movement (with its direction, size and cycles, optionally a
handshape change) from the same alphabets in `performers.signs` — and kept only when it
is at least `min_distance` away from each of the 16 paper signs and every pseudo-sign
kept before it (`sign_distance`). The performers add their own style (speed, amplitude,
signing space, time warp, tremor, sloppiness, their glove) exactly as for the paper signs,
so the same people sign both vocabularies. Deterministic from the seed.
"""

from __future__ import annotations

import numpy as np

from performers.signs import HANDSHAPES, LOCATIONS, PALMS, REST_PALM, SIGNS, Sign
from performers.signs import sign_trajectory as trajectory

#: pseudo-signs are at least this far from the paper signs and from each other (see
#: `sign_distance`); one handshape finger fully bent vs straight is 1.0, a location 0.2
#: arm lengths away is 0.2, a palm turned by 90° about 0.6
MIN_DISTANCE = 0.3
#: phase samples a sign is compared on
SAMPLES = 32
MOVEMENT_WEIGHTS = {"static": 0.15, "path": 0.3, "circle": 0.15, "shake": 0.15,
                    "twist": 0.15, "flex": 0.1}
_AXES = np.eye(3)


def sign_profile(s: Sign) -> np.ndarray:
    """SAMPLES × 14 features of the sign as written (no performer): wrist location in arm
    lengths (3), finger direction and palm normal scaled by 0.5 (6; no quaternion double
    cover), flexion of the five fingers (5)."""
    u = np.linspace(0, 1, SAMPLES)
    location, rotation, flexion = trajectory(s, u)
    frames = rotation.as_matrix()
    return np.concatenate([location, 0.5 * frames[:, :, 0], -0.5 * frames[:, :, 2],
                           flexion], axis=1)


def sign_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Distance of two sign profiles: the root mean over phase of the squared Euclidean
    distance of their features, minimised over a small time shift (±1/8 of the sign), so
    the same movement half a beat later is not a new sign."""
    return float(sign_distances(a, b[None])[0])


def sign_distances(a: np.ndarray, others: np.ndarray) -> np.ndarray:
    """`sign_distance` from profile `a` to each of `others` (k × SAMPLES × 14) at once:
    the vocabulary's draw compares every candidate with every sign kept so far."""
    shift = SAMPLES // 8
    best = np.full(len(others), np.inf)
    for k in range(-shift, shift + 1):
        x, y = (a[k:], others[:, :SAMPLES - k]) if k >= 0 else (a[:k], others[:, -k:])
        best = np.minimum(best, np.sqrt(np.mean(np.sum((x - y) ** 2, axis=2), axis=1)))
    return best


def _draw(rng: np.random.Generator, name: str) -> Sign:
    """One random sign from the alphabets; sizes span what the paper signs use."""
    movement = str(rng.choice(list(MOVEMENT_WEIGHTS), p=list(MOVEMENT_WEIGHTS.values())))
    shapes = list(HANDSHAPES)
    palms = [p for p in PALMS if p != REST_PALM]
    handshape, palm = str(rng.choice(shapes)), str(rng.choice(palms))
    location = str(rng.choice(list(LOCATIONS)))
    axis = tuple(float(x) for x in _AXES[rng.integers(3)])
    end = None
    vector: tuple[float, float, float] = (0.0, 0.0, 0.0)
    size, cycles = 0.0, 0.0
    if movement == "path":
        direction = rng.normal(0, 1, 3)
        direction *= rng.uniform(0.15, 0.35) / np.linalg.norm(direction)
        vector, size = tuple(float(x) for x in direction), 1.0
        end = str(rng.choice(shapes)) if rng.random() < 0.3 else None
    elif movement in ("circle", "shake"):
        vector, size, cycles = axis, float(rng.uniform(0.07, 0.14)), float(rng.integers(2, 4))
    elif movement == "twist":
        vector, size, cycles = axis, float(rng.uniform(25, 45)), float(rng.integers(2, 4))
    elif movement == "flex":
        end, cycles = str(rng.choice([x for x in shapes if x != handshape])), float(
            rng.integers(2, 4))
    duration = float(rng.uniform(1.0, 1.1) if movement in ("static", "path")
                     else rng.uniform(1.3, 1.6))
    return Sign(name, handshape, palm, location, movement, vector, size, cycles, end,
                duration)


def pseudo_signs(count: int, seed: int = 0, min_distance: float = MIN_DISTANCE,
                 reference: tuple[Sign, ...] = SIGNS) -> tuple[Sign, ...]:
    """`count` pseudo-signs (`X001`, `X002`, …), each at least `min_distance` from every
    `reference` sign and every other pseudo-sign; deterministic from `seed`. Raises
    ValueError when the alphabets cannot give that many at that distance."""
    rng = np.random.default_rng([seed, 7919])
    kept: list[Sign] = []
    profiles = np.stack([sign_profile(s) for s in reference]) if reference else np.zeros(
        (0, SAMPLES, 14))
    tries = 0
    while len(kept) < count:
        tries += 1
        if tries > 200 * max(count, 1):
            raise ValueError(f"only {len(kept)} pseudo-signs at distance ≥ {min_distance}")
        candidate = _draw(rng, f"X{len(kept) + 1:03d}")
        profile = sign_profile(candidate)
        if (sign_distances(profile, profiles) >= min_distance).all():
            kept.append(candidate)
            profiles = np.concatenate([profiles, profile[None]])
    return tuple(kept)


def min_pairwise_distance(signs: tuple[Sign, ...]) -> float:
    """The smallest distance between any two of `signs` (what the generator guarantees)."""
    profiles = [sign_profile(s) for s in signs]
    return min(sign_distance(a, b) for i, a in enumerate(profiles) for b in profiles[i + 1:])
