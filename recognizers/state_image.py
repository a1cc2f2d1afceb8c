"""State images: a demonstration's 12 channels resampled to the paper's 12 × 50 matrix.

Two gloves (the Auslan recordings' left and right hand) give 24 × 50: a glove's 12 rows each.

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
    """frames × 12 → 12 × `columns` (float32), by linear interpolation in normalised time
    (frames × 24, two gloves' channels side by side, → 24 × `columns`: one glove's rows
    above the other's)."""
    series = np.asarray(series, dtype=float)
    if series.ndim != 2 or not series.shape[1] or series.shape[1] % ROWS:
        raise UserError(f"a demonstration must be frames × {ROWS} channels (a glove), got "
                        f"{series.shape}")
    if len(series) < 2:
        raise UserError("a demonstration needs at least 2 frames")
    if not np.isfinite(series).all():
        raise UserError("a demonstration contains NaN or infinite values")
    old = np.linspace(0.0, 1.0, len(series))
    new = np.linspace(0.0, 1.0, columns)
    return np.stack([np.interp(new, old, series[:, r]) for r in range(series.shape[1])]
                    ).astype(np.float32)


def gloves(rows: int) -> list[slice]:
    """The row (or channel) block of each glove in a state image (or series) of `rows`."""
    return [slice(k, k + ROWS) for k in range(0, rows, ROWS)]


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
    with a thin line between the location, orientation and handshape blocks (and a
    brighter one between two gloves' rows)."""
    image = np.asarray(image)
    blocks = len(gloves(len(image)))
    lo, hi = np.tile(DISPLAY_RANGE[:, :1], (blocks, 1)), np.tile(DISPLAY_RANGE[:, 1:],
                                                                 (blocks, 1))
    grey = np.clip((image - lo) / (hi - lo), 0, 1)
    pixels = cv2.resize((grey * 255).astype(np.uint8), None, fx=scale, fy=scale,
                        interpolation=cv2.INTER_NEAREST)
    rgb = np.repeat(pixels[:, :, None], 3, axis=2)
    for block in range(blocks):
        for row in (3, 7):
            rgb[(block * ROWS + row) * scale, :] = (200, 60, 60)
        if block:
            rgb[block * ROWS * scale, :] = (240, 200, 60)
    return rgb
