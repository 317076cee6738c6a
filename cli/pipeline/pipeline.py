"""The Python API of the application: observer truths -> masses -> fused masses -> net -> decision.

One :class:`Pipeline` holds a run's choices (rule, params, net, reliabilities) and decides
frames (SPEC sections 2-5):

1. each present observer's truths are neutrosophicated (SPEC section 3, ``dsmt.neutro``) and
   discounted by its reliability α (Shafer discounting, SPEC section 2);
2. the present observers are fused with the run's rule (SPEC section 4, ``dsmt.rules``); no
   observer at all gives the vacuous mass, so the gate holds;
3. the fused masses are bound to the net's data places (each ``m(EXPR)`` read by its canonical
   element; absent elements count 0) and the net runs (``petri``); its outcome is
   ``Sp``/``Pa``/``Cy``/``hold``;
4. the decision is the outcome when it is a shape (a hypothesis of the frame file, SPEC
   section 10, whose grasp it takes, or the task's), else the previous decision (SPEC
   section 5); :meth:`Pipeline.sequence` adds the dwell semantics.

No decision logic lives here: the thresholds and comparisons are the net's (``nets/*.yaml``).

>>> p = Pipeline()
>>> d = p.decide([(0.5008, 0.5024, 0.4984), (0.4968, 0.4952, 0.504)])
>>> d.outcome, d.step, d.fired
('hold', 'gate', ('decision/gate_hold',))
>>> round(d.fused["Sp|Pa|Cy"], 4)
0.8999
>>> p.decide([(0.9, 0.1, 0.2), (0.8, 0.2, 0.1)], previous="Cy").decision
'Sp'
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence as SequenceABC
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np

import petri
import petri.batch as petri_batch
from cli.errors import CliError
from cli.netref import resolve as resolve_net
from cli.pipeline import frame as frame_file
from cli.pipeline.binder import MassBinder
from cli.pipeline.fastpath import (FAST_RULES, BatchOutput, FrameDecider, FrameKernel,
                                    MassView, NumbaProgram, run_batch)
from cli.pipeline.params import NEUTRO_PARAMS, check_ranges, validate
from cli.sequence import LabelColumn, Sequence, check_dwell, forward_fill
from dsmt.errors import DsmtError, excerpt as _excerpt
from dsmt.mass import USER_TOLERANCE, Mass, discount
from dsmt.neutro import check_params, check_truths, is_truth, neutrosophy, obs_elements
from dsmt.rules import RULES, coarsen, combine, models_for, target_elements

__all__ = ["Pipeline", "Decision", "FrameResults", "PipelineError", "Sequence", "RULES", "HOLD",
           "BACKENDS"]

#: The backends of :class:`Pipeline` (its ``backend`` keyword): ``interpreter`` runs every
#: frame through ``dsmt``'s masses and ``petri``'s interpreter (the reference); ``compiled``
#: the generated kernels and net code, numpy columns for many frames; ``numba`` the same,
#: many frames in one generated numba loop; ``auto`` takes numba where it serves, else
#: compiled, else (a rule without kernels) the interpreter.
BACKENDS = ("auto", "interpreter", "compiled", "numba")
#: The largest frame ``auto`` sends to numba (its compile time grows fast with n).
NUMBA_AUTO_MAX_N = 4
#: ``auto`` calls of :meth:`Pipeline.decide` before it takes the compiled single-frame kernel
#: (importing numba and loading its cache cost more than a short run of decisions saves).
SINGLE_WARMUP = 100

#: The outcome label of the gate's hold (the previous decision stays, SPEC section 5).
HOLD = "hold"


class PipelineError(CliError, ValueError):
    """A pipeline that cannot be built or an input it cannot decide: the Python API's error
    (a ``ValueError``; not a command-line usage error, though the CLI prints it as one line).
    ``param`` names the param an error is about, when it is about one."""

    def __init__(self, message: str, param: str | None = None) -> None:
        super().__init__(message)
        self.param = param


@dataclass(frozen=True)
class Decision:
    """The result of one frame (SPEC section 7).

    ``outcome`` is the net's (``Sp``/``Pa``/``Cy``/``hold``); ``decision`` the shape the hand
    acts on (the outcome when it is a shape, else the previous decision, ``None`` while
    undecided); ``shape`` and ``grasp`` describe ``decision``; ``step`` is the stage of the
    last labelled transition fired; ``fired`` the fired transition paths; ``observers`` each
    observer's masses on the seven observer elements (``None`` for a missing observer);
    ``fused`` the fused masses on every element of the rule's target model; ``trace`` the
    net's firing trace when asked for.
    """

    outcome: str
    decision: str | None
    shape: str | None
    grasp: Mapping[str, str] | None
    step: str | None
    fired: tuple[str, ...]
    observers: tuple[Mapping[str, float] | None, ...]
    fused: Mapping[str, float]
    trace: Any = field(default=None, compare=False, repr=False)

    def to_json(self) -> dict[str, Any]:
        """The JSON object of SPEC section 7 (stream and batch lines add ``line`` and ``t``)."""
        return {
            "outcome": self.outcome,
            "decision": self.decision,
            "shape": self.shape,
            "grasp": dict(self.grasp) if self.grasp is not None else None,
            "step": self.step,
            "fired": list(self.fired),
            "observers": [dict(o) if o is not None else None for o in self.observers],
            "fused": dict(self.fused),
        }


_DECISION_FIELDS = tuple(f.name for f in fields(Decision))


#: The single-frame fast path makes a Decision from one dict of its fields (no per-field
#: ``object.__setattr__`` of the frozen dataclass); the names must be Decision's.
_new = object.__new__
_set = object.__setattr__
if tuple(_DECISION_FIELDS) != ("outcome", "decision", "shape", "grasp", "step", "fired",
                               "observers", "fused", "trace"):  # pragma: no cover
    raise AssertionError("Pipeline.decide names Decision's fields")


class DeferredLabels(SequenceABC):
    """A :class:`cli.sequence.LabelColumn` made on first use: :meth:`Pipeline.run_frames`'
    decision column (its forward fill, SPEC section 5), which callers that read only the
    outcomes and masses never pay for.

    >>> col = DeferredLabels(lambda: LabelColumn(np.array([1, 0]), ("hold", "Sp")))
    >>> col[0], list(col), col == ["Sp", "hold"], col.labels
    ('Sp', ['Sp', 'hold'], True, ('hold', 'Sp'))
    """

    __slots__ = ("_make", "_column")

    def __init__(self, make: Any) -> None:
        self._make = make
        self._column: LabelColumn | None = None

    @property
    def column(self) -> LabelColumn:
        """The column (computed once)."""
        if self._column is None:
            self._column = self._make()
            self._make = None
        return self._column

    @property
    def codes(self) -> np.ndarray:
        return self.column.codes

    @property
    def labels(self) -> tuple[Any, ...]:
        return self.column.labels

    def __len__(self) -> int:
        return len(self.column)

    def __getitem__(self, index):  # type: ignore[override]
        return self.column[index]

    def __iter__(self):
        return iter(self.column)

    def tolist(self) -> list[Any]:
        return self.column.tolist()

    def __eq__(self, other: object) -> bool:
        return self.column == (other.column if isinstance(other, DeferredLabels) else other)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return repr(self.column)


@dataclass(frozen=True)
class FrameResults:
    """The results of :meth:`Pipeline.run_frames`, one entry per frame.

    ``observers`` is ``(F, O, 7)`` over :attr:`Pipeline.observer_elements` (NaN for a missing
    observer); ``fused`` is ``(F, E)`` over :attr:`Pipeline.fused_elements` (both ``None``
    from ``run_frames(masses=False)`` on the batch path). The label columns
    are sequences (on the batch path :class:`cli.sequence.LabelColumn`, codes into a table,
    so a million frames cost one int array each until iterated).
    """

    outcome: SequenceABC[str]
    decision: SequenceABC[str | None]
    step: SequenceABC[str | None]
    fired: SequenceABC[tuple[str, ...]]
    observers: np.ndarray | None
    fused: np.ndarray | None
    observer_elements: tuple[str, ...]
    fused_elements: tuple[str, ...]

    def __len__(self) -> int:
        return len(self.outcome)


class Pipeline:
    """Observers -> masses -> fused masses -> decision net -> outcome -> decision.

    Parameters
    ----------
    rule : str, optional
        The fusion rule (SPEC section 4); default the paper's (``paper``) for a frame of three
        hypotheses, ``classic`` otherwise (SPEC section 10).
    params : mapping NAME -> float, optional
        Overrides of the net's params (``hold``, ``t_A``, ``t_B``, ``t_C``, ``eps``) and of the
        neutrosophication's ``c_total``, ``c_pair``; an unknown name is an error.
    net : str or path, optional
        A shipped net's name (``decision``) or a YAML file; default the ``decision.yaml``
        beside the frame file, or the shipped one. It must read masses of the frame only.
    reliability : sequence of float, optional
        One α in [0, 1] per observer (Shafer discounting); default 1 for every observer.
    dwell : int
        The default dwell of :meth:`sequence` and :meth:`run_frames` (frames, default 1).
    frame : path or FrameSpec, optional
        The frame file (SPEC section 10); default the ``frame.yaml`` beside the net when
        there is one, else the shipped ``nets/frame.yaml``.
    task : str, optional
        A task of the frame (paper Table 1) whose grasps replace the shapes' own.
    backend : str
        One of :data:`BACKENDS` (default ``auto``): the same decisions on each.

    Every error is a :class:`PipelineError` (a ``ValueError``), never a command-line error.
    """

    def __init__(self, rule: str | None = None, params: Mapping[str, float] | None = None,
                 net: str | Path | None = None, reliability: SequenceABC[float] | None = None,
                 dwell: int = 1, *, frame: Any = None, task: str | None = None,
                 backend: str = "auto") -> None:
        try:
            self._setup(rule, params, net, reliability, dwell, frame, task, backend)
        except PipelineError:
            raise
        except (ValueError, TypeError, OverflowError) as exc:
            raise PipelineError(str(exc), param=getattr(exc, "param", None)) from None

    def _setup(self, rule: Any, params: Any, net: Any, reliability: Any, dwell: Any,
               frame: Any, task: Any, backend: Any) -> None:
        if not isinstance(backend, str) or backend not in BACKENDS:
            raise PipelineError(f"unknown backend {backend!r}; expected one of: "
                                f"{', '.join(BACKENDS)}")
        if net is not None and not isinstance(net, (str, Path)):
            raise PipelineError(f"net: expected a shipped net's name or a path; got {net!r}")
        self.spec = self._frame_spec(frame, net)
        self.frame = self.spec.frame
        if net is None:
            beside = (self.spec.path.parent / "decision.yaml") if self.spec.path else None
            if self.spec.path is None or self.spec.path == frame_file.DEFAULT_PATH.resolve():
                net = "decision"
            elif beside is not None and beside.is_file():
                net = beside
            else:
                raise PipelineError(f"frame {self.spec.path}: no decision.yaml beside it; give "
                                    "the net (--net) or write one with dsmt-grasp new-net")
        if rule is None:
            rule = "paper" if self.spec.n == 3 else "classic"
        if not isinstance(rule, str) or rule not in RULES:
            raise PipelineError(f"unknown rule {rule!r}; valid rules: {', '.join(RULES)}")
        if rule == "paper" and self.spec.n != 3:
            raise PipelineError(f"rule paper is defined for frames of 3 hypotheses; the frame "
                                f"{self._frame_name()} has {self.spec.n} "
                                f"({', '.join(self.spec.ids)}): use --rule classic")
        if backend in ("compiled", "numba") and rule not in FAST_RULES:
            raise PipelineError(f"backend {backend} has kernels for the rules "
                                f"{', '.join(FAST_RULES)} only; got rule {rule}")
        self.rule = rule
        self.backend = backend
        self.task = task
        self.grasps = self.spec.grasps(task)
        self.binder = MassBinder(self.frame)
        self.net_path = resolve_net(str(net))
        self.net = petri.load(self.net_path, binder=self.binder)
        self.machine = petri.compile(self.net, binder=self.binder)
        self._check_outcomes()
        self._reads = self._mass_reads()
        net_params = dict(self.machine.params)
        if params is not None and not isinstance(params, Mapping):
            raise PipelineError(f"params: expected a mapping NAME -> number; got "
                                f"{_excerpt(params)}")
        given = validate(params, list(net_params) + list(NEUTRO_PARAMS))
        self.params: dict[str, float] = {**net_params, **NEUTRO_PARAMS, **given}
        self._net_params = {k: self.params[k] for k in net_params}
        check_ranges(self._net_params, self.machine)
        self.c_total, self.c_pair = check_params(self.params["c_total"], self.params["c_pair"])
        self.reliability = self._check_reliability(reliability)
        self.dwell = check_dwell(dwell)
        self._obs_elements = tuple(str(e) for e in obs_elements(self.frame))
        self._fused_elements = tuple(str(e) for e in target_elements(self.frame, rule))
        self._fast = (FrameDecider(self.frame, rule, self.c_total, self.c_pair, self.reliability,
                                   self.machine, self._net_params,
                                   [element for _, element in self._reads])
                      if rule in FAST_RULES and backend != "interpreter" else None)
        if self._fast is not None and (self._fast.kernels.out_elements != self._fused_elements
                                       or self._fast.kernels.obs_elements != self._obs_elements):
            raise PipelineError("kernel element order differs from the pipeline's")  # pragma: no cover
        self._batch: petri_batch.BatchMachine | None = None
        self._frame_kernels: dict[int, FrameKernel | None] = {}
        self._calls = 0
        self._grasp_json = {s: row.to_json() for s, row in self.grasps.items()}
        self._names = {s: row.name for s, row in self.grasps.items()}
        self.last_backend: str | None = None

    @staticmethod
    def _frame_spec(frame: Any, net: Any) -> frame_file.FrameSpec:
        if isinstance(frame, frame_file.FrameSpec):
            return frame
        if frame is None:
            beside = None
            if net is not None and str(net).endswith((".yaml", ".yml")):
                beside = frame_file.frame_next_to(net)
            return frame_file.load(beside)
        if not isinstance(frame, (str, Path)):
            raise PipelineError(f"frame: expected a frame file's path or a FrameSpec; got "
                                f"{_excerpt(frame)}")
        return frame_file.load(frame)

    def _frame_name(self) -> str:
        return str(self.spec.path) if self.spec.path else self.spec.label

    @property
    def net_params(self) -> Mapping[str, float]:
        """The values of the net's params this pipeline runs with."""
        return self._net_params

    @property
    def mass_reads(self) -> tuple[tuple[str, str], ...]:
        """Each net input key with the canonical element whose fused mass it reads."""
        return self._reads

    # -- what the pipeline reads and writes ---------------------------------------------------
    @property
    def hypotheses(self) -> tuple[str, ...]:
        """The frame's hypothesis ids, in frame order."""
        return self.spec.ids

    @property
    def observer_elements(self) -> tuple[str, ...]:
        """The observer elements, in output order (singletons, pair unions, Θ)."""
        return self._obs_elements

    @property
    def fused_elements(self) -> tuple[str, ...]:
        """Every non-empty element of the rule's target model, canonical, in output order."""
        return self._fused_elements

    def is_shape(self, outcome: str | None) -> bool:
        """Whether ``outcome`` names a shape (a hypothesis of the frame), not ``hold``."""
        return outcome in self.grasps

    # -- single frames ------------------------------------------------------------------------
    def decide(self, observers: SequenceABC[Any], previous: str | None = None,
               trace: bool = False) -> Decision:
        """Decide one frame from observer truths: each a sequence of the frame's n truths in
        [0, 1] (or a mapping keyed by hypothesis id), or ``None`` for a missing observer."""
        if previous is not None:
            self._check_previous(previous)
        if self._fast is not None and not trace:
            kernel = (self._frame_kernels.get(len(observers), False)
                      if type(observers) in (list, tuple) else None)
            got = kernel.decide(observers) if kernel else None
            if got is None:
                fast = self._fast
                truths = self._fast_truths(observers)
                if kernel is False:
                    kernel = self._frame_kernel(len(truths))
                got = kernel.decide(truths) if kernel is not None else None
                if got is None:
                    masses = fast.masses(truths)
                    fused = fast.fuse(masses)
                    outcome, fired, stage = fast.run_net(fast.select(fused))
                    obs = self._obs_elements
                    got = (outcome, fired, stage,
                           tuple(MassView(obs, m) if m is not None else None for m in masses),
                           MassView(self._fused_elements, fused))
            outcome, fired, stage, masses, fused = got
            chosen = outcome if outcome in self._names else previous
            made = _new(Decision)  # Decision(...) without the frozen per-field setattr
            if chosen is None:
                _set(made, "__dict__", {"outcome": outcome, "decision": None, "shape": None,
                                        "grasp": None, "step": stage, "fired": fired,
                                        "observers": masses, "fused": fused, "trace": None})
            else:
                _set(made, "__dict__", {"outcome": outcome, "decision": chosen,
                                        "shape": self._names[chosen],
                                        "grasp": dict(self._grasp_json[chosen]), "step": stage,
                                        "fired": fired, "observers": masses, "fused": fused,
                                        "trace": None})
            return made
        masses = self.observer_masses(observers)
        present = [m for m in masses if m is not None]
        fused = combine(present, rule=self.rule) if present else Mass.vacuous(self.frame)
        fused_values = fused.to_dict(self._fused_elements)
        obs_out = tuple(m.to_dict(self._obs_elements) if m is not None else None for m in masses)
        return self._run(fused_values, obs_out, previous, trace)

    def _frame_kernel(self, count: int) -> FrameKernel | None:
        """The compiled single-frame kernel for ``count`` observers (built once), or None
        while ``auto`` warms up or where it cannot serve (then the Python fast path decides:
        the same results, :mod:`cli.pipeline.fastpath`)."""
        if self.backend == "auto":
            self._calls += 1
            if self._calls < SINGLE_WARMUP:
                return None
        kernel = None
        fast = self._fast
        if (fast is not None and count > 0 and self.backend in ("auto", "numba")
                and (self.backend == "numba" or self.spec.n <= NUMBA_AUTO_MAX_N)
                and (self.reliability is None or len(self.reliability) >= count)):
            if self._batch is None:
                self._batch = petri_batch.BatchMachine(self.machine, self._net_params)
            program = NumbaProgram.of(fast, self._batch)
            if not isinstance(program, str) and program.with_net:
                try:
                    kernel = FrameKernel(program, fast, self._batch, count)
                except Exception:  # numba could not compile it: the Python path serves
                    kernel = None
        self._frame_kernels[count] = kernel
        return kernel

    def _fast_truths(self, observers: Any) -> list[tuple[float, ...] | None]:
        """Observer truths as float tuples (the common case checked inline); anything else
        goes through :meth:`observer_masses`' checks."""
        n = self.spec.n
        if type(observers) in (list, tuple) and observers and (
                self.reliability is None or len(self.reliability) == len(observers)):
            out = []
            for item in observers:
                if item is None:
                    out.append(None)
                    continue
                if type(item) not in (list, tuple) or len(item) != n:
                    break
                for v in item:
                    if not (type(v) is float and 0.0 <= v <= 1.0):
                        break
                else:
                    out.append(tuple(item))
                    continue
                break
            else:
                return out
        self._check_observers(observers)
        return [None if item is None else self._truths(item, i + 1)
                for i, item in enumerate(observers)]

    def decide_masses(self, mapping: Mapping[str, float], previous: str | None = None,
                      trace: bool = False, tolerance: float = USER_TOLERANCE) -> Decision:
        """Decide from fused masses given directly (element expression -> mass; absent
        elements count 0; the sum must be 1 within ``tolerance``).

        Each element with a positive mass must be a non-empty element of the rule's target
        model (:attr:`fused_elements`, under any equivalent spelling on that model), so the
        result's ``fused`` has exactly those keys (SPEC section 7)."""
        if not isinstance(mapping, Mapping):
            raise PipelineError(f"masses: expected a mapping ELEMENT -> mass; got "
                                f"{_excerpt(mapping)}")
        if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)) or not (
                0.0 <= tolerance < 1.0):
            raise PipelineError(f"tolerance: expected a number in [0, 1); got {_excerpt(tolerance)}")
        self._check_previous(previous)
        model = models_for(self.frame, self.rule)[1]
        for key, value in mapping.items():
            if not isinstance(key, str):
                raise PipelineError(f"masses: element {_excerpt(key)} is not an expression "
                                    "(text such as 'Sp|Pa')")
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise PipelineError(f"masses: mass of {key!r} is {_excerpt(value)}; "
                                    "expected a number in [0, 1]")
            try:
                float(value)
            except OverflowError:
                raise PipelineError(f"masses: mass of {key!r} is too large "
                                    f"({_excerpt(value)}); expected a number in [0, 1]") from None
            self._check_in_model(key, value, model)
        try:
            mass = Mass.from_user(self.frame, mapping, tolerance=tolerance, model=model)
        except DsmtError as exc:
            raise PipelineError(str(exc)) from None
        values = mass.to_dict(self._fused_elements)
        return self._run(values, (), previous, trace)

    def _check_in_model(self, key: Any, value: Any, model: Any) -> None:
        """Refuse a positive mass on an element outside the rule's target model."""
        if not value > 0:
            return  # zero, or a bad value Mass.from_user reports
        try:
            element = model.canon(key)
        except DsmtError:
            return  # not an element: Mass.from_user reports it
        if str(element) in self._fused_elements:
            return
        if element.is_empty:
            raise PipelineError(f"element {key!r} is empty on the {model} model that rule "
                                f"{self.rule} fuses on; give masses on its "
                                f"{len(self._fused_elements)} elements "
                                f"({', '.join(self._fused_elements)}), or use --rule classic "
                                "(the free model)")
        if self.rule == "paper":
            kept = ", ".join(coarsen(Mass(self.frame, {key: 1.0})).to_dict())
            why, what = f"it coarsens {key} into {kept} (SPEC section 4)", f"give {kept} instead"
        else:
            why, what = "it puts no mass there", "give another element"
        raise PipelineError(f"element {key!r} is not one of the {len(self._fused_elements)} "
                            f"elements rule {self.rule} gives masses on: {why}; {what}, "
                            "or use --rule classic")

    def sequence(self, dwell: int | None = None, previous: str | None = None) -> Sequence:
        """A stateful :class:`~cli.sequence.Sequence` over this pipeline (SPEC section 5),
        starting undecided or from the decision ``previous``."""
        self._check_previous(previous)
        try:
            return Sequence(self, self.dwell if dwell is None else dwell, previous)
        except ValueError as exc:
            raise PipelineError(str(exc)) from None

    # -- many frames --------------------------------------------------------------------------
    def decide_frames(self, frames: SequenceABC[SequenceABC[Any]]) -> list[Decision]:
        """:meth:`decide` for many frames at once, each without memory (``previous`` none),
        on the batch path. Feed the results to :meth:`Sequence.push_decision` for the
        sequence semantics. A bad frame raises, as :meth:`decide` does."""
        if self._fast is None or not frames:
            return [self.decide(observers) for observers in frames]
        groups: dict[int, list[int]] = {}
        for i, observers in enumerate(frames):
            self._check_observers(observers)
            groups.setdefault(len(observers), []).append(i)
        out: list[Decision | None] = [None] * len(frames)
        n = self.spec.n
        for count, rows in groups.items():
            truths = np.full((len(rows), count, n), np.nan)
            for j, i in enumerate(rows):
                for o, item in enumerate(self._fast_truths(frames[i])):
                    if item is not None:
                        truths[j, o] = item
            for i, decision in zip(rows, self._decisions_of(self._run_batch(truths))):
                out[i] = decision
        return out  # type: ignore[return-value]

    def _decisions_of(self, out: BatchOutput) -> list[Decision]:
        result = self._batch.result_of(out.outcome, out.path)  # type: ignore[union-attr]
        obs, fused_elements = self._obs_elements, self._fused_elements
        names = self._names
        stages = [result.stage_labels[s] for s in result.stage.tolist()]
        decisions = []
        for code, path, stage, masses, fused in zip(out.outcome.tolist(), out.path.tolist(), stages,
                                                    out.observers.tolist(), out.fused.tolist()):
            outcome = result.outcome_labels[code]
            shape = names.get(outcome)
            decisions.append(Decision(
                outcome, outcome if shape else None, shape,
                dict(self._grasp_json[outcome]) if shape else None, stage, result.path_labels[path],
                tuple(None if m[0] != m[0] else dict(zip(obs, m)) for m in masses),
                dict(zip(fused_elements, fused))))
        return decisions

    def _run_batch(self, truths: np.ndarray, masses: bool = True) -> BatchOutput:
        """The one batch path: truths ``(F, O, n)`` through the pipeline's backend
        (``masses`` False: decisions only, see :func:`~cli.pipeline.fastpath.run_batch`)."""
        if self._batch is None:
            self._batch = petri_batch.BatchMachine(self.machine, self._net_params)
        if self.reliability is not None and len(self.reliability) < truths.shape[1]:
            raise PipelineError(f"{truths.shape[1]} observers but {len(self.reliability)} "
                                "reliabilities; give one per observer")
        batch = {"auto": "auto", "compiled": "numpy", "numba": "numba"}[self.backend]
        if batch == "auto" and self.spec.n > NUMBA_AUTO_MAX_N:
            batch = "numpy"  # numba takes minutes to compile the large kernels: ask for it by name
        try:
            out = run_batch(self._fast, self._batch, truths, backend=batch,  # type: ignore[arg-type]
                            masses=masses)
        except petri.RunError:
            raise  # the net's own run error (a conflict, the step bound), as on every path
        except (ValueError, RuntimeError) as exc:
            raise PipelineError(str(exc)) from None
        self.last_backend = out.backend
        return out

    def run_frames(self, truths: np.ndarray, dwell: int | None = None,
                   masses: bool = True) -> FrameResults:
        """Decide ``truths`` of shape ``(F, O, n)`` in order with the sequence semantics; a
        row of NaN is a missing observer. Runs on the batch path for the ``paper`` and
        ``classic`` rules; the results equal :meth:`sequence` frame by frame. ``masses``
        False: the caller needs no mass, the batch path stores none (``observers`` and
        ``fused`` are then ``None``; the labels are the same)."""
        try:
            array = np.asarray(truths, dtype=float)
        except (TypeError, ValueError, OverflowError):
            raise PipelineError("truths: expected an array of numbers (frames, observers, "
                                f"{self.spec.n})") from None
        if array.ndim != 3 or array.shape[2] != self.spec.n or array.shape[1] < 1:
            raise PipelineError(f"truths must have shape (frames, observers, {self.spec.n}); "
                                f"got {array.shape}")
        try:
            dwell = check_dwell(self.dwell if dwell is None else dwell)
        except ValueError as exc:
            raise PipelineError(str(exc)) from None
        if self._fast is None:
            return self._run_frames_single(array, dwell)
        out = self._run_batch(array, masses)
        result = self._batch.result_of(out.outcome, out.path)  # type: ignore[union-attr]
        labels = result.outcome_labels
        shape = np.array([self.is_shape(x) for x in labels], dtype=bool)
        decision = DeferredLabels(lambda: forward_fill(out.outcome, shape, labels, dwell))
        return FrameResults(LabelColumn(out.outcome, labels), decision,
                            LabelColumn(result.stage, result.stage_labels),
                            LabelColumn(out.path, result.path_labels), out.observers, out.fused,
                            self._obs_elements, self._fused_elements)

    def prepare_batch(self, observers: int | None = None, masses: bool = True) -> None:
        """Load the batch path's compiled code now rather than at the first
        :meth:`run_frames` (numba's import and cached machine code take about a second), so
        a caller can do it on a thread while it reads its input; ``observers`` the count it
        will give (default: one per reliability, else one), ``masses`` as it will ask
        :meth:`run_frames`. Errors wait for the real run."""
        if self._fast is None:
            return
        count = observers or (len(self.reliability) if self.reliability is not None else 1)
        try:
            self._run_batch(np.full((1, count, self.spec.n), np.nan), masses)
        except (ValueError, RuntimeError, petri.RunError):
            pass

    def _run_frames_single(self, array: np.ndarray, dwell: int) -> FrameResults:
        from dsmt.neutro import truth_rows

        frames, count, _ = array.shape
        try:
            missing = truth_rows(array)
        except ValueError as exc:
            raise PipelineError(str(exc)) from None
        seq = self.sequence(dwell)
        obs = np.full((frames, count, len(self._obs_elements)), np.nan)
        fused = np.zeros((frames, len(self._fused_elements)))
        out = FrameResults([], [], [], [], obs, fused, self._obs_elements, self._fused_elements)
        for i in range(frames):
            rows = [None if missing[i, j] else tuple(float(x) for x in row)
                    for j, row in enumerate(array[i])]
            d = seq.push(rows)
            out.outcome.append(d.outcome)
            out.decision.append(d.decision)
            out.step.append(d.step)
            out.fired.append(d.fired)
            for j, m in enumerate(d.observers):
                if m is not None:
                    obs[i, j] = [m[e] for e in self._obs_elements]
            fused[i] = [d.fused[e] for e in self._fused_elements]
        return out

    # -- the steps ----------------------------------------------------------------------------
    def _check_observers(self, observers: Any) -> None:
        ids = self.spec.ids
        if isinstance(observers, (str, bytes, Mapping)) or not isinstance(observers, SequenceABC):
            raise PipelineError("observers must be a list with one entry per observer: "
                                f"[{', '.join(h.lower() for h in ids)}], "
                                f"{{{', '.join(f'{chr(34)}{h}{chr(34)}: ..' for h in ids)}}} or null")
        if not observers:
            raise PipelineError(f"no observer given; expected at least one "
                                f"([{', '.join(h.lower() for h in ids)}] or null)")
        if self.reliability is not None and len(self.reliability) != len(observers):
            raise PipelineError(f"{len(observers)} observers but {len(self.reliability)} "
                                "reliabilities; give one per observer")

    def observer_masses(self, observers: SequenceABC[Any]) -> list[Mass | None]:
        """Each observer's (discounted) mass, ``None`` for a missing one (SPEC sections 2-3)."""
        self._check_observers(observers)
        masses: list[Mass | None] = []
        for index, item in enumerate(observers):
            if item is None:
                masses.append(None)
                continue
            truths = self._truths(item, index + 1)
            mass = neutrosophy(self.frame, truths, self.c_total, self.c_pair)
            alpha = self.reliability[index] if self.reliability is not None else 1.0
            masses.append(mass if alpha == 1.0 else discount(mass, alpha))
        return masses

    def bind(self, fused: Mapping[str, float]) -> dict[str, float]:
        """The net's input values from fused masses keyed by canonical element (absent = 0)."""
        return {key: fused.get(element, 0.0) for key, element in self._reads}

    def _check_previous(self, previous: Any) -> None:
        if previous is not None and (not isinstance(previous, str) or previous not in self.grasps):
            raise PipelineError(f"previous decision {_excerpt(previous)} is not a shape; "
                                f"expected one of {', '.join(self.grasps)} or none")

    def _run(self, fused_values: Mapping[str, float], observers: tuple, previous: str | None,
             trace: bool) -> Decision:
        result = self.machine.run(self.bind(fused_values), params=self._net_params, trace=trace)
        outcome = result.outcome
        decision = outcome if self.is_shape(outcome) else previous
        return self.describe(Decision(outcome, decision, None, None, result.stage,
                                      tuple(result.fired), observers, dict(fused_values),
                                      result.trace if trace else None))

    def describe(self, decision: Decision) -> Decision:
        """``decision`` with ``shape`` and ``grasp`` filled from the frame (and task) for its
        ``decision`` (used again after the sequence semantics change the decision)."""
        row = self.grasps.get(decision.decision) if decision.decision is not None else None
        return replace(decision, shape=row.name if row else None,
                       grasp=row.to_json() if row else None)

    # -- checks -------------------------------------------------------------------------------
    def _check_outcomes(self) -> None:
        """Refuse an outcome label that is neither a hypothesis of the frame nor ``hold``:
        a net made for another frame."""
        valid = (*self.spec.ids, HOLD)
        for name, place in self.machine.net.places.items():
            if place.outcome is not None and place.outcome not in valid:
                raise PipelineError(f"net {self.net_path}: outcome place {name!r} has label "
                                    f"{place.outcome!r}, which is neither a hypothesis of the "
                                    f"frame {self._frame_name()} nor {HOLD}; "
                                    f"expected one of: {', '.join(valid)}")

    def _mass_reads(self) -> tuple[tuple[str, str], ...]:
        reads = []
        for key in self.machine.inputs:
            try:
                element = self.binder.element(key)
            except ValueError:
                raise PipelineError(f"net {self.net_path}: reads {key!r}, which is not a mass "
                                    f"m(EXPR) of the frame {{{', '.join(self.frame.names)}}}; "
                                    "the pipeline binds fused masses only") from None
            reads.append((key, element))
        return tuple(reads)

    def _check_reliability(self, reliability: Any) -> tuple[float, ...] | None:
        if reliability is None:
            return None
        if isinstance(reliability, (str, bytes, Mapping)) or not isinstance(
                reliability, (SequenceABC, np.ndarray)):
            raise PipelineError(f"reliability: expected one number in [0, 1] per observer; "
                                f"got {_excerpt(reliability)}")
        values = tuple(reliability)
        for i, alpha in enumerate(values, 1):
            if not is_truth(alpha):
                raise PipelineError(f"reliability of observer {i} is {_excerpt(alpha)}; "
                                    "expected a number in [0, 1]")
        if not values:
            raise PipelineError("reliability: expected one number in [0, 1] per observer")
        return tuple(float(a) for a in values)

    def _truths(self, item: Any, number: int) -> tuple[float, ...]:
        names = self.frame.names
        if isinstance(item, Mapping):
            if set(item) != set(names):
                raise PipelineError(f"observer {number}: expected the keys {', '.join(names)}; "
                                    f"got {', '.join(map(str, item)) or 'none'}")
            item = [item[h] for h in names]
        if isinstance(item, (str, bytes)) or not isinstance(item, (SequenceABC, np.ndarray)):
            raise PipelineError(f"observer {number}: expected [{', '.join(names)}] truths "
                                f"or null; got {_excerpt(item)}")
        try:
            return check_truths(self.frame, item, f"observer {number}")
        except DsmtError as exc:
            raise PipelineError(str(exc)) from None

    def __repr__(self) -> str:
        return (f"Pipeline(rule={self.rule!r}, net={str(self.net_path)!r}, "
                f"reliability={self.reliability!r}, frame={self._frame_name()!r}, "
                f"backend={self.backend!r})")

