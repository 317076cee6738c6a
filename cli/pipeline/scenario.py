"""The paper's simulated scenario (SPEC section 2; paper Section 6, Figure 8).

Two observers, each a template-matching truth per hypothesis (Sp, Pa, Cy) that follows a sine:

    obs1(t) = 0.5 + 0.5 * (sin 1t, sin 3t, sin 2t)
    obs2(t) = 0.5 + 0.5 * (sin 4t, sin 6t, sin 5t)

and for a frame of n != 3 hypotheses obs1_i(t) = 0.5 + 0.5 sin((i + 1) t),
obs2_i(t) = 0.5 + 0.5 sin((n + i + 1) t) (SPEC section 10),

on the time grid of SPEC section 5: ``frames = round(t_end / dt) + 1``, ``t_i = round(i dt, 9)``.

>>> t = time_grid(0.02, 0.01)
>>> t.tolist()
[0.0, 0.01, 0.02]
>>> paper_observers(t).shape
(3, 2, 3)
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["FREQUENCIES", "MAX_FRAMES", "frame_count", "time_grid", "paper_observers",
           "frequencies", "scenario_observers"]

# Angular frequency (rad/s) per observer and hypothesis, in frame order (Sp, Pa, Cy).
FREQUENCIES = ((1.0, 3.0, 2.0), (4.0, 6.0, 5.0))
# A guard against a typo such as --dt 1e-9 filling the disk (10 million frames).
MAX_FRAMES = 10_000_000


def frame_count(t_end: float, dt: float) -> int:
    """The number of frames ``round(t_end / dt) + 1`` (SPEC section 5), validated."""
    for name, value in (("t_end", t_end), ("dt", dt)):
        if not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ValueError(f"{name} must be a finite number of seconds, got {value!r}")
    if dt <= 0:
        raise ValueError(f"dt must be > 0 s, got {dt!r}")
    if t_end < 0:
        raise ValueError(f"t_end must be >= 0 s, got {t_end!r}")
    frames = round(t_end / dt) + 1
    if frames > MAX_FRAMES:
        raise ValueError(f"t_end / dt gives {frames} frames, more than the limit {MAX_FRAMES}")
    return frames


def time_grid(t_end: float = 10.0, dt: float = 0.01) -> np.ndarray:
    """The frame times ``t_i = round(i * dt, 9)`` for ``i = 0 .. round(t_end / dt)``."""
    frames = frame_count(t_end, dt)
    return np.round(np.arange(frames, dtype=np.float64) * dt, 9)


def frequencies(n: int = 3) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The two observers' angular frequencies for a frame of ``n`` hypotheses: the paper's
    for n = 3, else ``(i + 1)`` and ``(n + i + 1)`` for the i-th hypothesis (SPEC section 10).

    >>> frequencies(4)
    ((1.0, 2.0, 3.0, 4.0), (5.0, 6.0, 7.0, 8.0))
    """
    if n == 3:
        return FREQUENCIES
    return (tuple(float(i + 1) for i in range(n)), tuple(float(n + i + 1) for i in range(n)))


def scenario_observers(t: np.ndarray, n: int = 3) -> np.ndarray:
    """Observer truths at times ``t``: an array (frames, 2 observers, n hypotheses)."""
    t = np.asarray(t, dtype=np.float64).reshape(-1)
    omega = np.asarray(frequencies(n), dtype=np.float64)           # (O, n)
    return 0.5 + 0.5 * np.sin(t[:, None, None] * omega[None, :, :])


def paper_observers(t: np.ndarray) -> np.ndarray:
    """The paper's observer truths at times ``t``: an array (frames, 2 observers, 3 hypotheses)."""
    return scenario_observers(t, 3)
