"""Cutting a glove session into single demonstrations, and dropping the bad ones.

Between signs the performer rests the arm, hand low; a sign raises it. A demonstration is
where the hand's height above a running rest level (a smoothed running minimum, which
follows the glove's drift) exceeds `trigger`; its ends are extended outward for as long as the
(tremor-smoothed) hand still rises into it or falls out of it faster than `rest_speed`, so
the whole rise and return counts and drift during the rest does not.

Bad-demonstration rule (stated so anyone can check it): a demonstration is bad when it is
shorter than `short_fraction` × the session's median demonstration (an aborted take), or
when the hand moves faster than `max_speed` body heights per second anywhere in it (a
tracking glitch: no hand moves that fast).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import minimum_filter1d, uniform_filter1d

from recognizers.hand_track import HandTrack


@dataclass(frozen=True)
class SegmenterSettings:
    trigger: float = 0.05      # body heights above rest that mean "signing"
    rest_speed: float = 0.15   # body heights per second: slower vertical motion is rest
    smooth_s: float = 0.2      # boxcar that removes 7–12 Hz tremor before taking speeds
    min_gap_s: float = 0.3     # pauses shorter than this stay inside a demonstration
    min_length_s: float = 0.25
    rest_window_s: float = 4.0
    short_fraction: float = 0.6
    max_speed: float = 5.0     # body heights per second


def segment(track: HandTrack, settings: SegmenterSettings = SegmenterSettings()
            ) -> list[tuple[int, int]]:
    """`(start, end)` frame ranges (end exclusive) of the demonstrations in a session."""
    z = track.location[:, 2]
    if len(z) == 0:
        return []
    window = max(int(settings.rest_window_s * track.fps), 3)
    rest = uniform_filter1d(minimum_filter1d(z, window, mode="nearest"), window,
                            mode="nearest")
    height = z - rest
    active = height > settings.trigger
    vz = np.gradient(uniform_filter1d(z, max(int(settings.smooth_s * track.fps), 1),
                                      mode="nearest")) * track.fps
    rising, falling = vz > settings.rest_speed, vz < -settings.rest_speed
    found: list[list[int]] = []
    i, n = 0, len(z)
    while i < n:
        if not active[i]:
            i += 1
            continue
        start = i
        gap = int(settings.min_gap_s * track.fps)
        into = active | rising
        out_of = active | falling
        while start > 0 and into[max(start - 1 - gap, 0):start].any():
            start -= 1 + int(np.argmax(into[max(start - 1 - gap, 0):start][::-1]))
        end = i
        while end < n and out_of[end:end + 1 + gap].any():
            end += 1 + int(np.flatnonzero(out_of[end:end + 1 + gap])[-1])
        if found and start - found[-1][1] <= settings.min_gap_s * track.fps:
            found[-1][1] = end
        else:
            found.append([start, end])
        i = end
    return [(s, e) for s, e in found if e - s >= settings.min_length_s * track.fps]


def bad_reasons(track: HandTrack, segments: list[tuple[int, int]],
                settings: SegmenterSettings = SegmenterSettings()) -> list[str]:
    """Per segment: "" if usable, else why it is dropped ("short" or "glitch")."""
    if not segments:
        return []
    median = float(np.median([e - s for s, e in segments]))
    speed = np.linalg.norm(np.diff(track.location, axis=0), axis=1) * track.fps
    out = []
    for s, e in segments:
        if e - s < settings.short_fraction * median:
            out.append("short")
        elif e - s > 1 and speed[s:e - 1].max() > settings.max_speed:
            out.append("glitch")
        else:
            out.append("")
    return out


def match_segments(found: list[tuple[int, int]], truth: list[tuple[int, int]],
                   tolerance: int) -> list[int | None]:
    """For each true segment, the index of the found one whose both ends lie within
    `tolerance` frames of it (each found segment used once), else None."""
    used: set[int] = set()
    out: list[int | None] = []
    for ts, te in truth:
        best = None
        for k, (fs, fe) in enumerate(found):
            if k in used or abs(fs - ts) > tolerance or abs(fe - te) > tolerance:
                continue
            if best is None or abs(fs - ts) + abs(fe - te) < abs(found[best][0] - ts) + abs(
                    found[best][1] - te):
                best = k
        if best is not None:
            used.add(best)
        out.append(best)
    return out


def precision_recall(n_found: int, n_truth: int, n_matched: int) -> tuple[float, float]:
    precision = n_matched / n_found if n_found else 0.0
    recall = n_matched / n_truth if n_truth else 0.0
    return precision, recall
