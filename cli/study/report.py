"""Pictures and reports of ``sense --out`` and ``study --out`` (matplotlib, Agg backend).

- :func:`plot_depth`: each sensor's depth image (holes shown white);
- :func:`plot_fits`: each sensor's object points with the fitted sphere, box and cylinder;
- :func:`plot_confusion`: one confusion matrix per condition for a method;
- :func:`plot_accuracy`: accuracy per condition and method;
- :func:`write_study_report`, :func:`write_sense_report`: short Markdown reports.

Every file is written atomically (:mod:`cli.atomic`).
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from cli.atomic import atomic_path, atomic_write_text  # noqa: E402

__all__ = ["CONFUSION_METHODS", "study_pictures", "plot_depth", "plot_fits", "plot_confusion", "plot_accuracy", "write_study_report",
           "write_sense_report", "surface_of"]

#: The methods whose confusion matrices a study draws.
CONFUSION_METHODS = ("paper+net", "weighted")

DPI = 110
_COLORS = {"sphere": "#1f77b4", "box": "#d62728", "cylinder": "#2ca02c"}


def _save(fig, path: Path) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=DPI, format="png")
    plt.close(fig)
    return path


def plot_depth(views: Sequence[Any], path: Path) -> Path:
    """Each view's depth image side by side (metres; NaN = no measurement, white)."""
    fig, axes = plt.subplots(1, len(views), figsize=(5 * len(views), 3.8), squeeze=False)
    for ax, view in zip(axes[0], views):
        cmap = plt.get_cmap("viridis")
        cmap = cmap.with_extremes(bad="white")
        image = ax.imshow(np.ma.masked_invalid(view.depth), cmap=cmap)
        ax.set_title(f"{view.sensor} depth ({view.depth.shape[1]}x{view.depth.shape[0]}), "
                     f"sigma {view.sigma * 1000:.1f} mm")
        ax.set_xticks([])
        ax.set_yticks([])
        fig.colorbar(image, ax=ax, label="depth (m)", shrink=0.8)
    fig.tight_layout()
    return _save(fig, path)


def surface_of(solid, count: int = 24) -> np.ndarray:
    """Points on a solid's surface (for drawing): (M, 3)."""
    u = np.linspace(0, 2 * np.pi, count)
    if solid.kind == "sphere":
        v = np.linspace(0, np.pi, count // 2)
        local = np.stack([np.outer(np.cos(u), np.sin(v)).ravel(), np.outer(np.sin(u), np.sin(v)).ravel(),
                          np.outer(np.ones_like(u), np.cos(v)).ravel()], axis=1) * solid.size[0]
    elif solid.kind == "cylinder":
        r, h = solid.size
        z = np.linspace(-h, h, 6)
        local = np.stack([np.repeat(r * np.cos(u)[None], len(z), 0).ravel(),
                          np.repeat(r * np.sin(u)[None], len(z), 0).ravel(),
                          np.repeat(z[:, None], len(u), 1).ravel()], axis=1)
    else:
        corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
        edges = [(a, b) for a in range(8) for b in range(a + 1, 8)
                 if np.sum(corners[a] != corners[b]) == 1]
        t = np.linspace(0, 1, 8)[:, None]
        local = np.concatenate([corners[a] + t * (corners[b] - corners[a]) for a, b in edges])
        local = local * np.asarray(solid.size)
    return solid.center + local @ solid.R.T


def plot_fits(observations: Sequence[Any], path: Path, true_solid=None) -> Path:
    """Each sensor's object points and its three fitted shapes (the best drawn boldest)."""
    fig = plt.figure(figsize=(5.5 * len(observations), 4.8))
    for i, obs in enumerate(observations, 1):
        ax = fig.add_subplot(1, len(observations), i, projection="3d")
        if obs.cloud is None:
            ax.set_title(f"{obs.sensor}: no object seen")
            continue
        p = obs.cloud.points
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=1, c="0.35")
        best = max(obs.scores, key=obs.scores.get)
        for kind, solid in obs.fit.models.items():
            s = surface_of(solid)
            ax.scatter(s[:, 0], s[:, 1], s[:, 2], s=2 if kind != best else 5, c=_COLORS[kind],
                       alpha=1.0 if kind == best else 0.25,
                       label=f"{kind} {obs.scores[kind]:.2f}")
        ax.set_title(f"{obs.sensor}: {len(p)} points, best {best}")
        ax.legend(loc="upper left", fontsize=7)
        centre = (p.max(axis=0) + p.min(axis=0)) / 2
        half = float((p.max(axis=0) - p.min(axis=0)).max()) / 2 + 0.01
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_zlim(max(0.0, centre[2] - half), max(0.0, centre[2] - half) + 2 * half)
        ax.set_box_aspect((1, 1, 1))
    fig.tight_layout()
    return _save(fig, path)


def plot_confusion(methods: Mapping[str, Mapping[str, Any]], method: str, path: Path) -> Path:
    """The confusion matrices of ``method``, one per condition (rows: true shape)."""
    conditions = list(methods)
    fig, axes = plt.subplots(1, len(conditions), figsize=(3.4 * len(conditions), 3.3), squeeze=False)
    for ax, condition in zip(axes[0], conditions):
        conf = methods[condition][method]["confusion"]
        ids = list(conf)  # the frame's hypothesis ids, in order
        cols = [*ids, "hold"]
        grid = np.array([[conf[h][c] for c in cols] for h in ids], dtype=float)
        ax.imshow(grid, cmap="Blues")
        for (r, c), value in np.ndenumerate(grid):
            ax.text(c, r, f"{int(value)}", ha="center", va="center", fontsize=9)
        ax.set_xticks(range(len(cols)), cols)
        ax.set_yticks(range(len(ids)), ids)
        ax.set_xlabel("decided")
        ax.set_ylabel("true")
        ax.set_title(f"{condition}\naccuracy {methods[condition][method]['accuracy']:.3f}", fontsize=9)
    fig.suptitle(method)
    fig.tight_layout()
    return _save(fig, path)


def plot_accuracy(methods: Mapping[str, Mapping[str, Any]], path: Path) -> Path:
    """Grouped bars: accuracy of each method under each condition."""
    conditions = list(methods)
    names = list(next(iter(methods.values())))
    fig, ax = plt.subplots(figsize=(10, 4))
    width = 0.8 / len(names)
    for j, name in enumerate(names):
        values = [methods[c][name]["accuracy"] for c in conditions]
        ax.bar(np.arange(len(conditions)) + j * width, values, width, label=name)
    ax.set_xticks(np.arange(len(conditions)) + 0.4 - width / 2, conditions)
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("accuracy")
    ax.legend(ncol=4, fontsize=8, loc="lower left")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    return _save(fig, path)


def _table(methods: Mapping[str, Mapping[str, Any]], key: str, fmt: str) -> list[str]:
    conditions = list(methods)
    names = list(next(iter(methods.values())))
    lines = ["| method | " + " | ".join(conditions) + " |",
             "|---|" + "---|" * len(conditions)]
    for name in names:
        lines.append(f"| {name} | " + " | ".join(format(methods[c][name][key], fmt)
                                                for c in conditions) + " |")
    return lines


def study_pictures(methods: Mapping[str, Mapping[str, Any]]) -> list[str]:
    """The pictures a study writes: the accuracy, and the confusion matrices of ``paper+net``
    (frames of three hypotheses only) and ``weighted`` where those methods ran.

    >>> study_pictures({"clean": {"classic+net": {}, "weighted": {}}})
    ['accuracy.png', 'confusion_weighted.png']
    """
    ran = next(iter(methods.values()), {})
    return ["accuracy.png", *(f"confusion_{m}.png" for m in CONFUSION_METHODS if m in ran)]


def write_study_report(summary: Mapping[str, Any], folder: Path) -> Path:
    """``report.md`` of a study: the set-up, accuracy, hold rate and CPU per object."""
    methods = summary["methods"]
    text = [
        "# Fusion study", "",
        f"{summary['objects']} objects (seed {summary['seed']}), depth images "
        f"{summary['resolution'][0]}x{summary['resolution'][1]}, {summary['workers']} worker(s); "
        f"wall time {summary['wall_s']:.1f} s, sensing CPU {summary['cpu_s']:.1f} s.", "",
        "## Accuracy (no decision counts as wrong)", "", *_table(methods, "accuracy", ".3f"), "",
        "## Hold rate (no decision: the gate held, or no sensor saw the object)", "",
        *_table(methods, "hold_rate", ".3f"), "",
        "## CPU per object (ms: the sensing the method needs, plus its decisions)", "",
        *_table(methods, "ms_per_object", ".1f"), "",
        "Pictures: " + ", ".join(f"`{name}`" for name in study_pictures(methods)) + "; "
        "labelled frames for `calibrate`: `frames.csv`.", ""]
    path = folder / "report.md"
    atomic_write_text(path, "\n".join(text))
    return path


def write_sense_report(result: Mapping[str, Any], folder: Path) -> Path:
    """``report.md`` of one sensed scene (truths named by the frame's ids)."""
    ids = next((list(o["truths"]) for o in result["observers"] if o["truths"]), [])
    lines = ["# One scene", "", f"True shape: {result['true_shape']}; decision: "
             f"{result['decision']} (outcome {result['outcome']}, step {result['step']}).", "",
             f"| sensor | points | reliability | truths ({', '.join(ids)}) |", "|---|---|---|---|"]
    for o in result["observers"]:
        truths = ", ".join(f"{o['truths'][h]:.3f}" for h in ids) if o["truths"] else "none"
        lines.append(f"| {o['sensor']} | {o['points']} | {o['reliability']:.3f} | {truths} |")
    lines += ["", "Pictures: `depth.png` (depth images), `fit.png` (points and fitted shapes).", ""]
    path = folder / "report.md"
    atomic_write_text(path, "\n".join(lines))
    return path
