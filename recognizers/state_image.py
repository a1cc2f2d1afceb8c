"""State images: a demonstration's 12 channels resampled to the paper's 12 × 50 matrix.

Rows follow Fig. 5 of the paper: location x, y, z; palm quaternion x, y, z, w; flexion of
thumb, index, middle, ring, little. `state_image_rgb` draws one as a grey picture like
Fig. 5 (each row mapped through a fixed range, so images are comparable), for the run
directory and the console.
"""

from __future__ import annotations

import cv2
import numpy as np

from common.errors import UserError
from recognizers.hand_track import CHANNELS

ROWS, COLUMNS = len(CHANNELS), 50
#: display range of each row for pictures (location in body heights, quaternion, flexion)
DISPLAY_RANGE = np.array([[-0.5, 0.5]] * 3 + [[-1.0, 1.0]] * 4 + [[0.0, 1.0]] * 5)


def state_image(series: np.ndarray, columns: int = COLUMNS) -> np.ndarray:
    """frames × 12 → 12 × `columns` (float32), by linear interpolation in normalised time."""
    series = np.asarray(series, dtype=float)
    if series.ndim != 2 or series.shape[1] != ROWS:
        raise UserError(f"a demonstration must be frames × {ROWS} channels, got "
                        f"{series.shape}")
    if len(series) < 2:
        raise UserError("a demonstration needs at least 2 frames")
    if not np.isfinite(series).all():
        raise UserError("a demonstration contains NaN or infinite values")
    old = np.linspace(0.0, 1.0, len(series))
    new = np.linspace(0.0, 1.0, columns)
    return np.stack([np.interp(new, old, series[:, r]) for r in range(ROWS)]).astype(
        np.float32)


def time_derivative(images: np.ndarray) -> np.ndarray:
    """(n, rows, columns) → each row's rate of change per sign duration (central
    differences). A sign's movement — a shake, a twist, a finger bending — is a small
    ripple on a position that varies more between people than the ripple does; its rate
    of change is large wherever the movement is, and, taken per duration, the same
    whether the sign was made fast or slowly."""
    images = np.asarray(images, dtype=np.float32)
    return (np.gradient(images, axis=2) * (images.shape[2] - 1)).astype(np.float32)


def state_image_rgb(image: np.ndarray, scale: int = 8) -> np.ndarray:
    """A state image as uint8[h, w, 3] grey levels (dark = low), each cell `scale` pixels,
    with a thin line between the location, orientation and handshape blocks."""
    lo, hi = DISPLAY_RANGE[:, :1], DISPLAY_RANGE[:, 1:]
    grey = np.clip((np.asarray(image) - lo) / (hi - lo), 0, 1)
    pixels = cv2.resize((grey * 255).astype(np.uint8), None, fx=scale, fy=scale,
                        interpolation=cv2.INTER_NEAREST)
    rgb = np.repeat(pixels[:, :, None], 3, axis=2)
    for row in (3, 7):
        rgb[row * scale, :] = (200, 60, 60)
    return rgb
