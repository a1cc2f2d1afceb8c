"""The Leap service's hand model as its frames show it: what a faithful writer must emit.

Measured on real frames (`../shared/fixtures/real-formats/leap/`): one service 2.1+ frame
with bone data (leapjs `test/helpers/common.js`, `frameDump`) and the service 2.0
recordings of leapjs-playback:

* bones: metacarpal carp → mcp, proximal mcp → pip, intermediate pip → dip, distal
  dip → btip; the thumb's metacarpal has zero length (carp = mcp);
* `bases` (one per bone, rows x, y, z): z runs along the bone from its tip to its base
  (−bone direction); x is the finger's flexion axis, shared by the three phalanges
  (they bend in one plane), pointing toward the little finger on a right hand; y = z × x
  comes out of the back of the finger. Right-hand bases are right-handed (det +1); a
  left hand's mirror x (det −1), as the service's do. The thumb's zero-length metacarpal
  gets the hand's backward direction as its z, so its basis is defined, not arbitrary;
* `tipPosition` lies on the distal bone 77 % of the way from dip to btip (0.2300 of the
  bone short of btip in all five fingers of the real frame, to 1e-4);
* `direction` is the intermediate bone's (−z of its basis, exactly, in the real frame);
* `length` is 0.70 of proximal + intermediate + distal for a finger, 0.5 for the thumb
  (real: 0.70–0.71 and 0.49–0.53);
* `grabStrength` / `pinchStrength`: the service's estimators are not public; the ones
  here are fitted to the values the `grab` recording carries (within 0.02 and
  0.04 there).
"""

from __future__ import annotations

import numpy as np

TIP_FRACTION = 0.77
LENGTH_FRACTION = (0.5, 0.7, 0.7, 0.7, 0.7)
#: finger widths (mm) of the real 2.1+ frame, thumb … pinky
WIDTH_MM = (20.6, 19.7, 19.3, 18.4, 16.3)
_STRAIGHT = 0.05  # sin of the bend below which a finger's flexion axis is ill-defined


def _units(v: np.ndarray) -> np.ndarray:
    """Each row of `v[..., 3]` over its length; rows no longer than 1e-9 become zero."""
    n = _norms(v)[..., None]
    return np.divide(v, n, out=np.zeros_like(v), where=n > 1e-9)


def _norms(v: np.ndarray) -> np.ndarray:
    """Row lengths, summed as `np.linalg.norm` of one row sums them (bit for bit)."""
    return np.sqrt(np.sum(v * v, axis=-1))


def tip_position(joints: np.ndarray) -> np.ndarray:
    """`tipPosition` of fingers whose joints (`[..., 5, 3]`) are carp, mcp, pip, dip, btip."""
    return joints[..., 3, :] + TIP_FRACTION * (joints[..., 4, :] - joints[..., 3, :])


def btip_from_tip(dip: np.ndarray, tip: np.ndarray) -> np.ndarray:
    """The end of the distal bone of a frame that only gives `tipPosition` (service 2.0)."""
    return dip + (tip - dip) / TIP_FRACTION


def _phalanges(joints: np.ndarray) -> np.ndarray:
    """Proximal + intermediate + distal bone length of fingers `joints[..., 5, 3]`."""
    return _norms(np.diff(joints[..., 1:, :], axis=-2)).sum(axis=-1)


def finger_length(joints: np.ndarray) -> np.ndarray:
    """The `length` field of a hand's fingers `joints[..., 5 kinds, 5, 3]` (thumb …
    pinky): a fixed fraction of the three phalanges (see the module doc)."""
    return np.asarray(LENGTH_FRACTION) * _phalanges(joints)


def extended(joints: np.ndarray) -> np.ndarray:
    """The `extended` flag of fingers `joints[..., 5, 3]`: the tip is more than 0.9 of the
    phalanges' length from the knuckle."""
    return _phalanges(joints) * 0.9 < _norms(joints[..., 4, :] - joints[..., 1, :])


def bone_bases(joints: np.ndarray, hand_direction: np.ndarray, palm_normal: np.ndarray,
               right: np.ndarray) -> np.ndarray:
    """`float[n, 4, 3, 3]`: each bone's basis (rows x, y, z) as the service reports it, for
    `n` fingers at once — `joints[n, 5, 3]`, their hands' `direction` and `palmNormal`
    `[n, 3]`, `right[n]` for a right hand — since a finger at a time is slow in Python."""
    bones = np.diff(joints, axis=1)
    lengths = _norms(bones)
    zs = -_units(bones)
    zs = np.where(zs.any(axis=2)[..., None], zs, -_units(hand_direction)[:, None])
    lateral = np.cross(zs[:, 1], palm_normal)  # toward the little finger of a right hand
    flexion = np.cross(bones[:, 1], bones[:, 3])
    bent = _norms(flexion) > _STRAIGHT * lengths[:, 1] * lengths[:, 3]
    axis = np.where(bent[:, None], flexion, lateral)
    axis = np.where((np.sum(axis * lateral, axis=1) < 0)[:, None], -axis, axis)
    x = _units(axis[:, None] - np.sum(axis[:, None] * zs, axis=2)[..., None] * zs)
    # where the axis lies along the bone any perpendicular will do
    other = np.where((np.abs(zs[..., 1]) < 0.9)[..., None],
                     _units(np.cross(zs, [0.0, 1.0, 0.0])), _units(np.cross(zs, [1.0, 0.0, 0.0])))
    x = np.where(x.any(axis=2)[..., None], x, other)
    y = np.cross(zs, x)
    return np.stack([np.where(right[:, None, None], x, -x), y, zs], axis=2)


def grab_strength(hand_direction: np.ndarray, joints: np.ndarray,
                  order: np.ndarray) -> np.ndarray:
    """0 open … 1 fist per hand, from how far the four fingers' distal bones turn from
    the hand's direction (the service's dead zone: 0 until they average about 60°).

    `joints[h, 5, 5, 3]` by finger kind; `order[h, 4]`: the kinds (1–4) the hand has, in
    the order its fingers are listed (the turns are summed so), −1 padded."""
    distal = _units(joints[:, :, 4] - joints[:, :, 3])
    turns = (1.0 - np.sum(distal * _units(hand_direction)[:, None], axis=2)) / 2
    listed = np.where(order < 0, 0.0, np.take_along_axis(turns, np.maximum(order, 0), axis=1))
    count = np.sum(order >= 0, axis=1)
    mean = np.sum(listed, axis=1) / np.maximum(count, 1)
    return np.where(count > 0, np.clip((mean - 0.27) / 0.57, 0.0, 1.0), 0.0)


def pinch_strength(joints: np.ndarray, present: np.ndarray) -> np.ndarray:
    """0 … 1 per hand as the thumb tip comes from 65 mm to within 15 mm of another finger's
    tip; `joints[h, 5, 5, 3]` by finger kind, `present[h, 5]` which the hand has."""
    tips = tip_position(joints)
    gaps = np.where(present[:, 1:], _norms(tips[:, 1:] - tips[:, :1]), np.inf)
    pinch = np.clip((65.0 - gaps.min(axis=1, initial=np.inf)) / 50.0, 0.0, 1.0)
    return np.where(present[:, 0] & present[:, 1:].any(axis=1), pinch, 0.0)


def palm_width(joints: np.ndarray, present: np.ndarray) -> np.ndarray:
    """1.4 × the index-to-pinky knuckle distance per hand (the real frame: 92.5 mm over
    66 mm), 85 mm without both (arguments as `pinch_strength`)."""
    width = 1.4 * _norms(joints[:, 1, 1] - joints[:, 4, 1])
    return np.where(present[:, 1] & present[:, 4], width, 85.0)
