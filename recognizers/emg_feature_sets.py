"""The sEMG field's classic feature sets, vectorised over `[n, channels, W]` windows.

Each feature maps windows `[n, c, W]` (float64) to `[n, c]` (AR to `[n, c, order]`),
computed along the samples axis with numpy only, so a set costs a few tens of
microseconds per 8×100 window. Definitions follow LibEMG (Eddy et al., "LibEMG: an open
source library to facilitate the exploration of myoelectric control", IEEE Access 11,
2023), the field's open toolkit, with the sources it cites:

- `htd` — Hudgins' time-domain set: MAV, ZC, SSC, WL (Hudgins, Parker & Scott, "A new
  strategy for multifunction myoelectric control", IEEE Trans. Biomed. Eng. 40(1), 1993);
- `tdar` — the same plus 4th-order autoregressive coefficients (Burg's method, as
  LibEMG's `librosa.lpc`), the set of Hargrove, Englehart & Hudgins (2007) and many since;
- `ls9` — L-scale, maximum fractal length, mean squared ratio, Willison amplitude, ZC,
  RMS, IAV, DASDV, VAR (Phinyomark, Khushaba & Scheme, "Feature extraction and selection
  for myoelectric control based on wearable EMG sensors", Sensors 18(5) 1615, 2018; the
  single features as reviewed in Phinyomark, Phukpattaranont & Limsakul, "Feature
  reduction and selection for EMG signal classification", Expert Syst. Appl. 39, 2012);
- `tdpsd` — time-domain power spectral descriptors (Al-Timemy, Khushaba, Bugmann &
  Escudero, "Improving the performance against force variation of EMG controlled
  multifunctional upper-limb prostheses for transradial amputees", IEEE TNSRE 24(6),
  2016): log moments m0, m2, m4 (by Parseval, the spectrum's 0th, 2nd and 4th moments
  from the signal and its derivatives, power-normalised with λ = 0.1), sparseness,
  irregularity factor and waveform-length ratio, each taken of the window and of its
  log-power `log(x² + ε)` and combined as `-2·a·b / (a² + b²)`.

Where a count needs a level (ZC, SSC, WAMP), it is in the input's units (Myo counts).
Degenerate windows (one sample, a silent channel) give finite values, never NaN: a
logarithm or a ratio meets a floor where the textbook formula would divide by zero.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

AR_ORDER = 4
TINY = 1e-12
"""The floor under a logarithm's argument or a ratio's denominator."""


def mav(x: np.ndarray) -> np.ndarray:
    """Mean absolute value, (1/W) Σ|xᵢ|."""
    return np.abs(x).mean(axis=2)


def iav(x: np.ndarray) -> np.ndarray:
    """Integrated absolute value, Σ|xᵢ|."""
    return np.abs(x).sum(axis=2)


def rms(x: np.ndarray) -> np.ndarray:
    """Root mean square, √((1/W) Σxᵢ²)."""
    return np.sqrt((x * x).mean(axis=2))


def var(x: np.ndarray) -> np.ndarray:
    """Variance about the window's mean, (1/W) Σ(xᵢ − x̄)² (numpy's, as LibEMG)."""
    return x.var(axis=2)


def wl(x: np.ndarray) -> np.ndarray:
    """Waveform length, Σ|xᵢ₊₁ − xᵢ| (Hudgins 1993)."""
    return np.abs(np.diff(x, axis=2)).sum(axis=2)


def dasdv(x: np.ndarray) -> np.ndarray:
    """Difference absolute standard deviation value, √((1/(W−1)) Σ(xᵢ₊₁ − xᵢ)²)."""
    dx = np.diff(x, axis=2)
    return np.sqrt((dx * dx).sum(axis=2) / max(x.shape[2] - 1, 1))


def zc(x: np.ndarray, threshold: float = 0.0) -> np.ndarray:
    """Zero crossings: steps where the sign flips, xᵢ·xᵢ₊₁ < 0, by at least
    `threshold`, |xᵢ − xᵢ₊₁| ≥ threshold (Hudgins 1993; 0 is LibEMG's count)."""
    a, b = x[:, :, :-1], x[:, :, 1:]
    return ((a * b < 0) & (np.abs(a - b) >= threshold)).sum(axis=2).astype(np.float64)


def ssc(x: np.ndarray, threshold: float = 0.0) -> np.ndarray:
    """Slope sign changes: samples where (xᵢ − xᵢ₋₁)(xᵢ − xᵢ₊₁) ≥ `threshold` (Hudgins
    1993, LibEMG; the threshold is in squared input units). At 0 a sample with a flat
    side counts too, as in both: on integer Myo counts this differs from `emg-td-lda`'s
    strict turns, and is what reproduces LibEMG's figures."""
    before, after = x[:, :, 1:-1] - x[:, :, :-2], x[:, :, 1:-1] - x[:, :, 2:]
    return (before * after >= threshold).sum(axis=2).astype(np.float64)


def wamp(x: np.ndarray, threshold: float = 10.0) -> np.ndarray:
    """Willison amplitude: steps of at least `threshold`, |xᵢ₊₁ − xᵢ| ≥ threshold
    (Phinyomark et al. 2012)."""
    return (np.abs(np.diff(x, axis=2)) >= threshold).sum(axis=2).astype(np.float64)


def mfl(x: np.ndarray) -> np.ndarray:
    """Maximum fractal length, log₁₀ Σ|xᵢ₊₁ − xᵢ| (LibEMG's; Phinyomark et al. 2018 write
    the root of the summed squares inside the logarithm), floored for a flat window."""
    return np.log10(np.maximum(wl(x), TINY))


def msr(x: np.ndarray) -> np.ndarray:
    """Mean squared ratio, |(1/W) Σ√xᵢ| with the root of a negative sample imaginary
    (Phinyomark et al. 2018; LibEMG): the modulus of mean √x⁺ + i·mean √x⁻."""
    return np.hypot(np.sqrt(np.maximum(x, 0.0)).mean(axis=2),
                    np.sqrt(np.maximum(-x, 0.0)).mean(axis=2))


def ls(x: np.ndarray) -> np.ndarray:
    """L-scale, the second L-moment λ₂ = 2·b₁ − b₀ (Hosking 1990), with b₀ the mean and
    b₁ = (1/W) Σᵢ (i−1)/(W−1) · x₍ᵢ₎ over the sorted samples x₍₁₎ ≤ … ≤ x₍W₎."""
    w = x.shape[2]
    if w < 2:
        return np.zeros(x.shape[:2])
    weights = np.arange(w) / (w - 1)
    b1 = np.sort(x, axis=2) @ weights / w
    return 2.0 * b1 - x.mean(axis=2)


def ar(x: np.ndarray, order: int = AR_ORDER) -> np.ndarray:
    """`[n, c, order]` coefficients a₁…a_p of the prediction-error filter
    1 + a₁z⁻¹ + … + a_p z⁻ᵖ fitted by Burg's method (what LibEMG's `librosa.lpc` fits):
    each stage's reflection k = −2 Σ fᵢbᵢ / Σ(fᵢ² + bᵢ²) of the forward and backward
    errors, then the Levinson update a ← a + k·reverse(a)."""
    n, c, _ = x.shape
    a = np.zeros((n, c, order + 1))
    a[:, :, 0] = 1.0
    f, b = x[:, :, 1:], x[:, :, :-1]
    for m in range(order):
        num = (f * b).sum(axis=2)
        den = (f * f).sum(axis=2) + (b * b).sum(axis=2)
        k = np.where(den > TINY, -2.0 * num / np.maximum(den, TINY), 0.0)
        a[:, :, 1:m + 2] = a[:, :, 1:m + 2] + k[:, :, None] * a[:, :, m::-1]
        f, b = (f + k[:, :, None] * b)[:, :, 1:], (b + k[:, :, None] * f)[:, :, :-1]
    return a[:, :, 1:]


def _psd_descriptors(w: np.ndarray) -> np.ndarray:
    """`[6, n, c]`: log m0, log|m0 − m2|, log|m0 − m4|, log sparseness, log irregularity
    factor, log waveform-length ratio of one signal, as LibEMG computes them (m0 divided
    by W−1 outside its root, m2 and m4 inside, as there)."""
    steps = max(w.shape[2] - 1, 1)
    d1 = np.diff(w, axis=2)
    d2 = np.diff(d1, axis=2)
    lam = 0.1  # the power normalisation m ↦ m^λ / λ of Al-Timemy et al.
    m0 = (np.sqrt((w * w).sum(axis=2)) / steps) ** lam / lam
    m2 = np.sqrt((d1 * d1).sum(axis=2) / steps) ** lam / lam
    m4 = np.sqrt((d2 * d2).sum(axis=2) / steps) ** lam / lam
    sparseness = np.sqrt(np.abs((m0 - m2) * (m0 - m4))) / np.maximum(m0, TINY)
    irregularity = m2 / np.maximum(np.sqrt(m0 * m4), TINY)
    length_ratio = np.sqrt(np.abs(d1).sum(axis=2)
                           / np.maximum(np.abs(d2).sum(axis=2), TINY))
    parts = (m0, m0 - m2, m0 - m4, sparseness, irregularity, length_ratio)
    return np.log(np.maximum(np.abs(np.stack(parts)), TINY))


def tdpsd(x: np.ndarray, power_floor: float = 0.0) -> np.ndarray:
    """`[6, n, c]`: M0, M2, M4, SPARSI, IRF, WLF (Al-Timemy et al. 2016, as LibEMG), each
    −2·a·b / (a² + b²) of the descriptor `a` of the window and `b` of its log-power
    log(x² + ε). ε is LibEMG's `np.spacing(1)` unless `power_floor` is larger: on
    integer counts (Myo) every zero sample is then log ε ≈ −36, a spike that the
    derivative moments read as the signal; a floor of one count² (1.0) keeps it at 0."""
    a = _psd_descriptors(x)
    b = _psd_descriptors(np.log(x * x + max(power_floor, np.spacing(1))))
    return -2.0 * a * b / np.maximum(a * a + b * b, TINY)


def _htd(x: np.ndarray, threshold: float) -> list[np.ndarray]:
    return [mav(x), zc(x, threshold), ssc(x, threshold), wl(x)]


def htd_features(x: np.ndarray, threshold: float = 0.0, wamp_threshold: float = 10.0,
                 power_floor: float = 0.0) -> np.ndarray:
    """Hudgins' MAV, ZC, SSC, WL blocks (channel order within each): `[n, 4·c]`."""
    return np.concatenate(_htd(x, threshold), axis=1)


def tdar_features(x: np.ndarray, threshold: float = 0.0, wamp_threshold: float = 10.0,
                  power_floor: float = 0.0) -> np.ndarray:
    """Hudgins' set then AR(4) (a channel's four coefficients together): `[n, 8·c]`."""
    return np.concatenate([*_htd(x, threshold), ar(x).reshape(len(x), -1)], axis=1)


def ls9_features(x: np.ndarray, threshold: float = 0.0, wamp_threshold: float = 10.0,
                 power_floor: float = 0.0) -> np.ndarray:
    """LS, MFL, MSR, WAMP, ZC, RMS, IAV, DASDV, VAR blocks: `[n, 9·c]`."""
    return np.concatenate([ls(x), mfl(x), msr(x), wamp(x, wamp_threshold),
                           zc(x, threshold), rms(x), iav(x), dasdv(x), var(x)], axis=1)


def tdpsd_features(x: np.ndarray, threshold: float = 0.0, wamp_threshold: float = 10.0,
                   power_floor: float = 0.0) -> np.ndarray:
    """M0, M2, M4, SPARSI, IRF, WLF blocks: `[n, 6·c]`."""
    return np.concatenate(list(tdpsd(x, power_floor)), axis=1)


FeatureSet = Callable[..., np.ndarray]
FEATURE_SETS: dict[str, FeatureSet] = {"htd": htd_features, "tdar": tdar_features,
                                       "ls9": ls9_features, "tdpsd": tdpsd_features}
"""Feature set name → `f(windows [n, c, W], threshold, wamp_threshold, power_floor)
-> [n, k·c]` (each set reads the settings it has features for)."""
