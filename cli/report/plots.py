"""PNG plots of a simulation run, like the paper's Figures 8-12 (matplotlib, Agg backend).

- Figure 8: the observers' truths (template-matching values) over time.
- Figure 9: each observer's masses on its seven elements.
- Figure 10: observer 1 against observer 2, one panel per shape.
- Figure 11: the fused masses: singletons, unions, Θ, contradictions, partial contradictions.
- Figure 12: the decision over time (1 sphere, 2 parallelepiped, 3 cylinder), undecided shown
  apart, hold periods shaded, the stage that decided each frame in a strip below.

Every figure is written atomically (:mod:`cli.atomic`).
"""
from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from cli.atomic import atomic_path  # noqa: E402

if TYPE_CHECKING:  # pragma: no cover
    from cli.report.simulate import SimulationResult

__all__ = ["FIGURES", "plot_observers", "plot_observer_masses", "plot_observers_compared",
           "plot_fused_masses", "plot_decisions", "element_groups", "hold_spans"]

HYP_COLORS = {"Sp": "#1f77b4", "Pa": "#d62728", "Cy": "#2ca02c"}
STAGE_COLORS = {"gate": "#f2b134", "sub_p1": "#8e44ad", "sub_p2": "#e67e22",
                "sub_p3": "#16a085", "D": "#34495e"}
HOLD_COLOR = "#f6d58e"
UNDECIDED_COLOR = "#9e9e9e"
DPI = 110
_OUTSIDE = dict(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
_PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf"]


def _pretty(element: str) -> str:
    """A label: ``Sp|Pa`` -> ``Sp∪Pa``, ``Sp&Pa|Sp&Cy`` -> ``Sp∩(Pa∪Cy)`` (the paper's way)."""
    terms = [t.split("&") for t in element.split("|")]
    if len(terms) > 1 and all(len(t) == 2 for t in terms):
        common = set.intersection(*(set(t) for t in terms))
        if len(common) == 1:
            (c,) = common
            return f"{c}∩(" + "∪".join(a for t in terms for a in t if a != c) + ")"
    return "∪".join("∩".join(t) for t in terms)


def _color(element: str, k: int) -> str:
    return HYP_COLORS.get(element, _PALETTE[k % len(_PALETTE)])


def element_groups(elements: Sequence[str], hypotheses: Sequence[str]) -> list[tuple[str, list[str]]]:
    """Group canonical element names the way Figure 11 shows them (SPEC section 5's D, C,
    Θ, B, A), with anything else under "other elements"; empty groups are left out."""
    n = len(hypotheses)
    groups: dict[str, list[str]] = {"certainties (singletons)": [], "uncertainties (unions)": [],
                                    "total ignorance Θ": [], "contradictions (intersections)": [],
                                    "partial contradictions": [], "other elements": []}
    for e in elements:
        terms = [t.split("&") for t in e.split("|")]
        if all(len(t) == 1 for t in terms):
            key = ("certainties (singletons)" if len(terms) == 1 else
                   "total ignorance Θ" if len(terms) == n else "uncertainties (unions)")
        elif len(terms) == 1:
            key = "contradictions (intersections)"
        elif len(set.intersection(*(set(t) for t in terms))) == 1 and all(len(t) == 2 for t in terms):
            key = "partial contradictions"
        else:
            key = "other elements"
        groups[key].append(e)
    return [(k, v) for k, v in groups.items() if v]


def hold_spans(t: np.ndarray, outcome: Sequence[str]) -> list[tuple[float, float]]:
    """The time spans (start, end) of consecutive frames whose outcome is ``hold``, each
    widened by half a frame on both sides so single frames show."""
    half = (t[1] - t[0]) / 2 if len(t) > 1 else 0.005
    spans, start = [], None
    for i, o in enumerate(outcome):
        if o == "hold" and start is None:
            start = i
        if start is not None and (o != "hold" or i == len(outcome) - 1):
            end = i if o == "hold" else i - 1
            spans.append((float(t[start] - half), float(t[end] + half)))
            start = None
    return spans


def _save(fig: plt.Figure, path: str | os.PathLike[str]) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=DPI, format="png")
    plt.close(fig)
    return Path(path)


def _style(ax: plt.Axes, t: np.ndarray, ylabel: str = "", ylim: tuple[float, float] = (-0.02, 1.02)) -> None:
    ax.set_xlim(float(t[0]), float(t[-1]) if len(t) > 1 else float(t[0]) + 1)
    ax.set_ylim(*ylim)
    ax.grid(True, alpha=0.3, linewidth=0.6)
    ax.set_ylabel(ylabel)
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)


def plot_observers(result: "SimulationResult", path: str | os.PathLike[str]) -> Path:
    """Figure 8: each observer's truth per hypothesis over time."""
    rows = result.observers
    fig, axes = plt.subplots(rows, 1, figsize=(11, 2.6 * rows), sharex=True, squeeze=False)
    for o in range(rows):
        ax = axes[o, 0]
        for h, hyp in enumerate(result.hypotheses):
            ax.plot(result.t, result.truths[:, o, h], color=_color(hyp, h), linewidth=1.4,
                    label=f"{hyp} ({result.name_of(hyp)})")
        _style(ax, result.t, "matching value")
        ax.set_title(f"({chr(97 + o)}) observer {o + 1}", loc="left", fontsize=10)
    axes[0, 0].legend(**_OUTSIDE)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle("Observer truths (paper Figure 8)", fontsize=12)
    fig.tight_layout()
    return _save(fig, path)


def plot_observer_masses(result: "SimulationResult", path: str | os.PathLike[str]) -> Path:
    """Figure 9: the generalized basic belief assignment of each observer, one panel per
    element (rows) and observer (columns)."""
    elems, cols = result.observer_elements, result.observers
    fig, axes = plt.subplots(len(elems), cols, figsize=(5.2 * cols, 1.25 * len(elems) + 1),
                             sharex=True, sharey=True, squeeze=False)
    for o in range(cols):
        for k, e in enumerate(elems):
            ax = axes[k, o]
            ax.fill_between(result.t, result.observer_masses[:, o, k], color=_color(e, k), alpha=0.25,
                            linewidth=0)
            ax.plot(result.t, result.observer_masses[:, o, k], color=_color(e, k), linewidth=1.0)
            _style(ax, result.t)
            ax.text(0.01, 0.9, f"m{o + 1}({_pretty(e)})", transform=ax.transAxes, fontsize=8,
                    va="top", bbox=dict(facecolor="white", edgecolor="none", alpha=0.8, pad=1))
        axes[0, o].set_title(f"observer {o + 1}", fontsize=10)
        axes[-1, o].set_xlabel("time [s]")
    fig.suptitle("Observer masses after neutrosophication (paper Figure 9)", fontsize=12)
    fig.tight_layout()
    return _save(fig, path)


def plot_observers_compared(result: "SimulationResult", path: str | os.PathLike[str]) -> Path:
    """Figure 10: per shape, every observer's singleton mass against the fused one."""
    hyps = result.hypotheses
    fig, axes = plt.subplots(len(hyps), 1, figsize=(11.5, 2.3 * len(hyps)), sharex=True, squeeze=False)
    styles = ["-", "--", ":", "-."]
    for h, hyp in enumerate(hyps):
        ax = axes[h, 0]
        k = result.observer_elements.index(hyp)
        for o in range(result.observers):
            ax.plot(result.t, result.observer_masses[:, o, k], linestyle=styles[o % 4],
                    color=["#555555", "#aaaaaa"][o % 2], linewidth=1.1, label=f"m{o + 1}({hyp})")
        if hyp in result.fused_elements:
            ax.plot(result.t, result.fused_of(hyp), color=_color(hyp, h), linewidth=1.6,
                    label=f"fused m({hyp})")
        _style(ax, result.t, "mass", (-0.02, 0.72))
        ax.set_title(f"({chr(97 + h)}) {result.name_of(hyp)}", loc="left", fontsize=10)
        ax.legend(**_OUTSIDE)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle("Observer 1 vs observer 2 per shape, and the fused mass (paper Figure 10)", fontsize=12)
    fig.tight_layout()
    return _save(fig, path)


def plot_fused_masses(result: "SimulationResult", path: str | os.PathLike[str]) -> Path:
    """Figure 11: the fused masses, one panel per kind of element."""
    groups = element_groups(result.fused_elements, result.hypotheses)
    zero = [e for e in result.fused_elements if not np.any(result.fused_of(e))]
    groups = [(title, elems) for title, elems in groups
              if not (title == "other elements" and set(elems) <= set(zero))]
    fig, axes = plt.subplots(len(groups), 1, figsize=(12, 2.2 * len(groups) + 0.6), sharex=True,
                             squeeze=False)
    for g, (title, elems) in enumerate(groups):
        ax = axes[g, 0]
        for spans in hold_spans(result.t, result.outcome):
            ax.axvspan(*spans, color=HOLD_COLOR, alpha=0.35, linewidth=0)
        top = 0.0
        for k, e in enumerate(elems):
            y = result.fused_of(e)
            top = max(top, float(np.max(y)) if len(y) else 0.0)
            ax.plot(result.t, y, color=_color(e, k), linewidth=1.2, label=f"m({_pretty(e)})")
        _style(ax, result.t, "mass", (-0.02, max(0.1, min(1.0, top * 1.1)) + 0.02))
        ax.set_title(f"({chr(97 + g)}) {title}", loc="left", fontsize=10)
        ax.legend(**_OUTSIDE)
    note = f"; always 0: {', '.join('m(' + _pretty(e) + ')' for e in zero)}" if zero else ""
    axes[-1, 0].set_xlabel(f"time [s]   (shaded: the gate holds{note})")
    fig.suptitle(f"Fused masses, rule '{result.settings.rule}' (paper Figure 11)", fontsize=12)
    fig.tight_layout()
    return _save(fig, path)


def plot_decisions(result: "SimulationResult", path: str | os.PathLike[str]) -> Path:
    """Figure 12: the held decision (1 sphere, 2 parallelepiped, 3 cylinder; undecided at 0),
    hold periods shaded, and a strip with the stage that produced each frame's outcome."""
    t = result.t
    hyps = result.hypotheses
    level = {h: i + 1 for i, h in enumerate(hyps)}
    y = np.array([np.nan if d is None else level.get(d, np.nan) for d in result.decision])
    fig, (ax, strip) = plt.subplots(2, 1, figsize=(10, 4.9), sharex=True,
                                    gridspec_kw={"height_ratios": [5, 0.7]})
    for spans in hold_spans(t, result.outcome):
        ax.axvspan(*spans, color=HOLD_COLOR, alpha=0.6, linewidth=0)
    ax.step(t, y, where="post", color="#263238", linewidth=1.5)
    for h in hyps:
        mask = np.array([d == h for d in result.decision])
        ax.scatter(t[mask], y[mask], s=4, color=HYP_COLORS.get(h, "k"), zorder=3)
    undecided = np.array([d is None for d in result.decision])
    if undecided.any():
        ax.step(t, np.where(undecided, 0.0, np.nan), where="post", color=UNDECIDED_COLOR,
                linewidth=4, solid_capstyle="butt", zorder=3)
        ax.scatter(t[undecided], np.zeros(int(undecided.sum())), s=10, marker="s",
                   color=UNDECIDED_COLOR, zorder=3)
    ax.set_yticks([0] + [level[h] for h in hyps],
                  ["undecided"] + [f"{level[h]} {result.name_of(h)}" for h in hyps])
    _style(ax, t, "decision", (-0.4, len(hyps) + 0.4))
    ax.legend(handles=[Patch(color=HOLD_COLOR, label="gate holds (decision kept)"),
                       Patch(color=UNDECIDED_COLOR, label="undecided (start pose)")]
              + [Patch(color=HYP_COLORS.get(h, "k"), label=result.name_of(h)) for h in hyps],
              loc="lower center", bbox_to_anchor=(0.5, 1.0), fontsize=8, frameon=False,
              ncol=2 + len(hyps))
    dwell = f", dwell {result.settings.dwell}" if result.settings.dwell != 1 else ""
    fig.suptitle(f"Decision over time (paper Figure 12){dwell}", fontsize=12)
    stages = list(STAGE_COLORS)
    codes = np.array([[stages.index(s) if s in stages else len(stages) for s in result.step]])
    from matplotlib.colors import ListedColormap
    cmap = ListedColormap([STAGE_COLORS[s] for s in stages] + ["#ffffff"])
    half = (t[1] - t[0]) / 2 if len(t) > 1 else 0.005
    strip.imshow(codes, aspect="auto", cmap=cmap, vmin=-0.5, vmax=len(stages) + 0.5,
                 extent=(float(t[0] - half), float(t[-1] + half), 0, 1), interpolation="nearest")
    strip.set_yticks([])
    strip.set_ylabel("stage", rotation=0, ha="right", va="center")
    strip.set_xlabel("time [s]   (stage: which stage of the net produced the outcome)")
    strip.legend(handles=[Patch(color=STAGE_COLORS[s], label=s) for s in stages],
                 loc="upper center", bbox_to_anchor=(0.5, -1.7), ncol=len(stages), fontsize=8,
                 frameon=False)
    fig.tight_layout()
    return _save(fig, path)


FIGURES: tuple[tuple[str, Callable[["SimulationResult", str | os.PathLike[str]], Path]], ...] = (
    ("fig08_observers.png", plot_observers),
    ("fig09_observer_masses.png", plot_observer_masses),
    ("fig10_observers_compared.png", plot_observers_compared),
    ("fig11_fused_masses.png", plot_fused_masses),
    ("fig12_decisions.png", plot_decisions),
)
