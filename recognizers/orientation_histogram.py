"""Orientation-histogram features of a gesture video (paper §3.1).

Each preprocessed frame is divided into grid cells (60×40 pixels by default); for every
cell one motion vector is found between frames I and I+1, either by dense Farneback optical
flow averaged over the cell or by block matching the cell into the next frame. The
directions of the cells that moved fill a histogram of 18 or 36 bins; the video's feature
is the histogram pooled over all frame pairs and normalised to sum to 1 (a video with no
motion at all gives the zero vector). Normalising keeps the feature a distribution of
directions, so a fast or large performer and a slow or small one give comparable vectors.

Angles are measured with y pointing up (θ = atan2(−dy, dx) in image coordinates), so
"moving right" is 0° and "moving up" is 90°. Bin k is centred on k·(360/bins)°, so a pure
horizontal or vertical motion never sits on a bin edge for 36 bins (for 18 bins, 90° is
the edge between bins 4 and 5 and falls in bin 5).

Motion is kept separate from the histogram (`video_motion`, then `motion_histogram`), so
18 and 36 bins are compared on the same flow without computing it twice.
"""

from __future__ import annotations

from collections.abc import Iterable

import cv2
import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin

from recognizers.isl_preprocess import preprocess

FLOW_METHODS = ("farneback", "block")


def grid_shape(height: int, width: int, cell_width: int, cell_height: int) -> tuple[int, int]:
    """Rows and columns of whole cells in a frame (partial cells at the edges are dropped)."""
    rows, cols = height // cell_height, width // cell_width
    if rows < 1 or cols < 1:
        raise ValueError(
            f"frame {width}×{height} is smaller than one {cell_width}×{cell_height} grid cell"
        )
    return rows, cols


def farneback_cells(prev: np.ndarray, nxt: np.ndarray, cell_width: int, cell_height: int,
                    flow_width: int = 320) -> np.ndarray:
    """Mean dense optical flow (Farneback) per cell → `float[rows, cols, 2]` (dx, dy) px.

    Frames wider than `flow_width` are first shrunk to that width (area averaging) and the
    vectors scaled back to full-resolution pixels: a cell's mean motion barely changes,
    and a 640×480 webcam stream is then processed in real time on one core.
    """
    rows, cols = grid_shape(*prev.shape, cell_width, cell_height)
    height, width = rows * cell_height, cols * cell_width
    prev, nxt = prev[:height, :width], nxt[:height, :width]
    scale = min(1.0, flow_width / width)
    if scale < 1.0:
        size = (max(1, round(width * scale)), max(1, round(height * scale)))
        prev = cv2.resize(prev, size, interpolation=cv2.INTER_AREA)
        nxt = cv2.resize(nxt, size, interpolation=cv2.INTER_AREA)
    flow = cv2.calcOpticalFlowFarneback(prev, nxt, None, 0.5, 3, 9, 2, 5, 1.1, 0)
    flow[..., 0] *= width / flow.shape[1]
    flow[..., 1] *= height / flow.shape[0]
    # area resize to one pixel per cell is the per-cell mean (exact when cells divide evenly)
    return cv2.resize(flow, (cols, rows), interpolation=cv2.INTER_AREA).astype(float)


def block_cells(prev: np.ndarray, nxt: np.ndarray, cell_width: int, cell_height: int,
                search: int = 8, min_texture: float = 4.0) -> np.ndarray:
    """Block matching per cell → `float[rows, cols, 2]` integer (dx, dy) px.

    The cell of frame I is searched in frame I+1 within ±`search` pixels by the sum of
    squared differences (`cv2.matchTemplate`). A cell without texture (standard deviation
    below `min_texture` gray levels, e.g. the dark background) has no measurable motion
    and gets (0, 0); ties prefer no motion, so a still cell never reports a shift.
    """
    rows, cols = grid_shape(*prev.shape, cell_width, cell_height)
    padded = cv2.copyMakeBorder(nxt, search, search, search, search, cv2.BORDER_REPLICATE)
    out = np.zeros((rows, cols, 2))
    for r in range(rows):
        for c in range(cols):
            y, x = r * cell_height, c * cell_width
            block = prev[y:y + cell_height, x:x + cell_width]
            if block.std() < min_texture:
                continue
            window = padded[y:y + cell_height + 2 * search, x:x + cell_width + 2 * search]
            cost = cv2.matchTemplate(window, block, cv2.TM_SQDIFF)
            best = np.unravel_index(int(np.argmin(cost)), cost.shape)
            if cost[best] < cost[search, search]:
                out[r, c] = (best[1] - search, best[0] - search)
    return out


def cell_motion(prev: np.ndarray, nxt: np.ndarray, cell_width: int = 60, cell_height: int = 40,
                method: str = "farneback") -> np.ndarray:
    """One motion vector per grid cell between two preprocessed gray frames."""
    if method == "farneback":
        return farneback_cells(prev, nxt, cell_width, cell_height)
    if method == "block":
        return block_cells(prev, nxt, cell_width, cell_height)
    raise ValueError(f"unknown flow method {method!r} (choices: {', '.join(FLOW_METHODS)})")


def direction_histogram(vectors: np.ndarray, bins: int, min_magnitude: float) -> np.ndarray:
    """Counts of vectors per direction bin, over vectors at least `min_magnitude` px long.

    `vectors` is `float[..., 2]` of (dx, dy) in image coordinates (y down). The counts sum
    to the number of vectors that moved.
    """
    v = np.asarray(vectors, dtype=float).reshape(-1, 2)
    moving = np.hypot(v[:, 0], v[:, 1]) >= min_magnitude
    theta = np.degrees(np.arctan2(-v[moving, 1], v[moving, 0])) % 360.0
    width = 360.0 / bins
    index = np.floor((theta + width / 2) / width).astype(int) % bins
    return np.bincount(index, minlength=bins).astype(float)


def video_motion(frames: Iterable[np.ndarray], cell_width: int = 60, cell_height: int = 40,
                 method: str = "farneback", sigma: float = 1.0) -> np.ndarray:
    """Cell motion for every consecutive frame pair → `float[pairs, rows, cols, 2]`."""
    motions = []
    prev = None
    for frame in frames:
        gray = preprocess(frame, sigma)
        if prev is not None:
            motions.append(cell_motion(prev, gray, cell_width, cell_height, method))
        prev = gray
    if not motions:
        raise ValueError("a gesture video needs at least two frames")
    return np.stack(motions)


def motion_histogram(motion: np.ndarray, bins: int, min_magnitude: float) -> np.ndarray:
    """The video's feature: direction counts pooled over all pairs, normalised to sum 1."""
    counts = direction_histogram(motion, bins, min_magnitude)
    total = counts.sum()
    return counts / total if total > 0 else counts


class OrientationHistogramFeatures(BaseEstimator, TransformerMixin):
    """Videos (`uint8[n, h, w, 3]` each) → orientation-histogram features `float[n, bins]`.

    A scikit-learn transformer, so `Pipeline([features, NearestMeanClassifier()])` is the
    paper's whole recogniser. It learns nothing: `fit` only checks its parameters.
    """

    def __init__(self, bins: int = 18, cell_width: int = 60, cell_height: int = 40,
                 flow: str = "farneback", min_magnitude: float = 2.0, sigma: float = 1.0):
        self.bins = bins
        self.cell_width = cell_width
        self.cell_height = cell_height
        self.flow = flow
        self.min_magnitude = min_magnitude
        self.sigma = sigma

    def fit(self, X: Iterable[np.ndarray], y: object = None) -> OrientationHistogramFeatures:
        if self.flow not in FLOW_METHODS:
            raise ValueError(f"flow must be one of {FLOW_METHODS}, got {self.flow!r}")
        if self.bins < 2:
            raise ValueError(f"bins must be at least 2, got {self.bins}")
        return self

    def motion(self, video: Iterable[np.ndarray]) -> np.ndarray:
        return video_motion(video, self.cell_width, self.cell_height, self.flow, self.sigma)

    def transform(self, X: Iterable[Iterable[np.ndarray]]) -> np.ndarray:
        return np.stack([
            motion_histogram(self.motion(video), self.bins, self.min_magnitude) for video in X
        ])
