"""The interpreter: compile a net once, then run it on input values.

Firing rule of place/transition nets with guards: a transition is enabled when each input
place holds at least the arc weight and its guard is true. Among the enabled transitions the
lowest ``priority`` fires; two enabled at that priority are an error. A run stops when nothing
is enabled (or at the step bound, an error) and must end with exactly one marked outcome place.

Data places are read-only, so a guard's value is fixed for a run: each guard is evaluated at
most once per run and cached.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Callable

from petri.binders import Binder
from petri.codegen import NetTables, TransitionTable
from petri.compiled import BoundMachine, FastPath, number as _number, param_value
from petri.errors import InputError, LoadError, RunError
from petri.flatten import flatten
from petri.guards import split_keyed_read
from petri.model import FlatNet, FlatTransition, Marking, Net, ParamRange, frozen_map
from petri.trace import Step, Trace

__all__ = ["compile", "Machine", "BoundMachine", "RunResult", "DEFAULT_MAX_STEPS"]

DEFAULT_MAX_STEPS = 10_000
"""Default bound on the number of firings of one run."""

_TINY = """\
net: tiny
params: {t: 0.5}
reads: {x: null}
places: {start: {tokens: 1}, hi: {outcome: high}, lo: {outcome: low}}
transitions:
  - {id: up, in: [start], out: [hi], guard: x > t, stage: cmp}
  - {id: down, in: [start], out: [lo], priority: 1}
"""


@dataclass(frozen=True)
class RunResult:
    """What a run ended with.

    ``outcome`` is the label of the one marked outcome place ``outcome_place``; ``fired`` the
    paths of the fired transitions in order; ``stage`` the stage label of the last fired
    transition that has one; ``trace`` a :class:`~petri.trace.Trace` when asked for.
    """

    outcome: str
    outcome_place: str
    marking: Marking
    fired: tuple[str, ...]
    stage: str | None
    trace: Trace | None = None


@dataclass(frozen=True)
class _T:
    """A transition with its arcs as index tables and its guard as a closure."""

    k: int
    path: str
    priority: int
    stage: str | None
    inputs: tuple[tuple[int, int], ...]
    outputs: tuple[tuple[int, int], ...]
    guard: Callable[[Mapping[str, float]], bool] | None
    guard_text: str | None
    operands: tuple[tuple[str, str], ...]  # (operand text, env key)
    where: str


def _rekey(flat: FlatNet, binder: Binder) -> FlatNet:
    """Recompute the input keys of keyed reads with ``binder``."""
    data = {}
    for name, d in flat.data.items():
        parts = split_keyed_read(d.read) if d.read is not None else None
        if parts is not None and parts[0] in binder.functions:
            try:
                key = binder.key(*parts)
            except ValueError as exc:
                raise LoadError.at(f"invalid keyed read {d.read}: {exc}", d.loc) from None
            d = dataclasses.replace(d, key=key)
        data[name] = d
    return dataclasses.replace(flat, data=frozen_map(data))


def compile(
    net: Net | FlatNet, binder: Binder | None = None, *, max_steps: int = DEFAULT_MAX_STEPS
) -> "Machine":
    """Compile a net (flattened first when hierarchical) into a :class:`Machine`.

    ``binder``, when given, recomputes the input keys of keyed reads (for a net loaded
    without one).

    Examples
    --------
    >>> from petri.loader import load
    >>> machine = compile(load('''
    ... net: tiny
    ... params: {t: 0.5}
    ... reads: {x: null}
    ... places: {start: {tokens: 1}, hi: {outcome: high}, lo: {outcome: low}}
    ... transitions:
    ...   - {id: up, in: [start], out: [hi], guard: x > t, stage: cmp}
    ...   - {id: down, in: [start], out: [lo], priority: 1}
    ... '''))
    >>> machine.inputs, dict(machine.params)
    (('x',), {'t': 0.5})
    >>> r = machine.run({"x": 0.7})
    >>> r.outcome, r.fired, r.stage
    ('high', ('tiny/up',), 'cmp')
    >>> machine.run({"x": 0.7}, params={"t": 0.9}).outcome
    'low'
    """
    flat = flatten(net) if isinstance(net, Net) else net
    if binder is not None:
        flat = _rekey(flat, binder)
    return Machine(flat, max_steps=max_steps)


class Machine:
    """A compiled net: index tables and guard closures built once, :meth:`run` many times."""

    def __init__(self, net: FlatNet, *, max_steps: int = DEFAULT_MAX_STEPS) -> None:
        self.net = net
        self.max_steps = max_steps
        self._places = tuple(net.places)
        index = {name: i for i, name in enumerate(self._places)}
        self._initial = tuple(net.places[n].tokens for n in self._places)
        self.inputs: tuple[str, ...] = tuple(dict.fromkeys(d.key for d in net.data.values()))
        self.params: Mapping[str, float] = frozen_map(net.params)
        #: The declared range of each param written ``{default, min, max, doc}``; an override
        #: outside it is an :class:`~petri.errors.InputError`.
        self.param_ranges: Mapping[str, ParamRange] = frozen_map(net.param_ranges)
        self._outcomes = tuple(
            (index[n], n, p.outcome) for n, p in net.places.items() if p.outcome is not None
        )
        ts = [self._compile_transition(k, t, index) for k, t in enumerate(net.transitions)]
        self._transitions = tuple(ts)
        self._order = tuple(sorted(ts, key=lambda t: (t.priority, t.k)))
        self._fast = FastPath(self)

    def _compile_transition(self, k: int, t: FlatTransition, index: Mapping[str, int]) -> _T:
        lookup = {}
        for text, flat in t.names.items():
            lookup[text] = self.net.data[flat].key if flat in self.net.data else flat
        guard = t.guard
        return _T(
            k=k,
            path=t.path,
            priority=t.priority,
            stage=t.stage,
            inputs=tuple((index[p], w) for p, w in t.inputs.items()),
            outputs=tuple((index[p], w) for p, w in t.outputs.items()),
            guard=None if guard is None else guard.compile(lookup),
            guard_text=None if guard is None else guard.text,
            operands=tuple((o, lookup[o]) for o in guard.operands()) if guard else (),
            where=f" ({t.loc})" if t.loc else "",
        )

    @property
    def places(self) -> tuple[str, ...]:
        """The flat place names, in marking order."""
        return self._places

    def codegen_tables(self) -> NetTables:
        """The net as :mod:`petri.codegen` and :mod:`petri.batch` read it (index tables)."""
        inputs = {k: i for i, k in enumerate(self.inputs)}
        params = {k: i for i, k in enumerate(self.params)}
        ts = []
        for t in self._transitions:
            leaf = {text: ("v", inputs[key]) if key in inputs else ("p", params[key])
                    for text, key in t.operands}
            tree = self.net.transitions[t.k].guard
            ts.append(TransitionTable(t.k, t.priority, t.inputs, t.outputs,
                                      None if tree is None else tree.tree, leaf))
        return NetTables(self._initial, tuple(ts), len(self.inputs), len(self.params),
                         self.max_steps)

    def result_of(self, marking: Sequence[int], fired: Sequence[int]) -> RunResult:
        """The :class:`RunResult` of a run that ended in ``marking`` after firing the
        transitions with indices ``fired`` (a :class:`RunError` when the outcome is not one)."""
        final = Marking(dict(zip(self._places, marking)))
        place, label = self._outcome(list(marking), final)
        ts = [self._transitions[k] for k in fired]
        stage = next((t.stage for t in reversed(ts) if t.stage is not None), None)
        return RunResult(label, place, final, tuple(t.path for t in ts), stage)

    def __repr__(self) -> str:
        return f"<Machine {self.net.name}: {len(self._places)} places, {len(self._transitions)} transitions>"

    # -- running -----------------------------------------------------------

    def _env(self, values: Mapping[str, Any], params: Mapping[str, Any] | None) -> dict[str, float]:
        env = dict(self.params)
        if params:
            for name, v in params.items():
                env[name] = param_value(self, name, v)
        for key in self.inputs:
            try:
                v = values[key]
            except KeyError:
                raise InputError(
                    f"missing input value {key!r} for net {self.net.name!r}; "
                    f"expected values for: {', '.join(self.inputs)}"
                ) from None
            env[key] = _number(v, f"input {key!r}")
        return env

    def run(
        self,
        values: Mapping[str, Any],
        params: Mapping[str, Any] | None = None,
        trace: bool = False,
        *,
        max_steps: int | None = None,
    ) -> RunResult:
        """Run the net on ``values`` (input key -> number; extra keys are ignored).

        ``params`` overrides param defaults by name (an unknown name, or a value outside the
        param's declared range, is an :class:`~petri.errors.InputError`). With ``trace=True`` the
        result carries a :class:`~petri.trace.Trace`. Without a trace the run goes through
        the code generated by :mod:`petri.codegen` (same results, same errors).
        """
        if trace or (max_steps is not None and max_steps != self.max_steps):
            return self.interpret(values, params, trace, max_steps=max_steps)
        return self._fast.run(values, params)

    def bind(self, params: Mapping[str, Any] | None = None) -> BoundMachine:
        """A :class:`~petri.compiled.BoundMachine` with ``params`` fixed (cached per values).

        Examples
        --------
        >>> from petri.loader import load
        >>> m = compile(load(_TINY))
        >>> m.bind({"t": 0.6}).run_vector([0.7])
        ('high', ('tiny/up',), 'cmp')
        >>> m.run_vector([0.5])
        ('low', ('tiny/down',), None)
        """
        return self._fast.bind(params)

    def run_vector(self, x: Sequence[float], params: Mapping[str, Any] | None = None
                   ) -> tuple[str, tuple[str, ...], str | None]:
        """Run on input values given in :attr:`inputs` order: ``(outcome, fired, stage)``."""
        return self._fast.bind(params).run_vector(x)

    def interpret(
        self,
        values: Mapping[str, Any],
        params: Mapping[str, Any] | None = None,
        trace: bool = False,
        *,
        max_steps: int | None = None,
    ) -> RunResult:
        """Run on the reference interpreter (the semantics the generated code follows)."""
        env = self._env(values, params)
        bound = self.max_steps if max_steps is None else max_steps
        m = list(self._initial)
        cache: list[bool | None] = [None] * len(self._transitions)
        fired: list[_T] = []
        steps: list[Step] = []
        order = self._order
        for step in range(bound + 1):
            chosen: _T | None = None
            for t in order:
                if chosen is not None and t.priority > chosen.priority:
                    break
                ok = True
                for i, w in t.inputs:
                    if m[i] < w:
                        ok = False
                        break
                if not ok:
                    continue
                g = cache[t.k]
                if g is None:
                    g = cache[t.k] = self._guard(t, env)
                if not g:
                    continue
                if chosen is None:
                    chosen = t
                else:
                    raise RunError(
                        f"conflict in net {self.net.name!r}: transitions {chosen.path!r} and "
                        f"{t.path!r} are both enabled at priority {t.priority}; expected one "
                        "(give them different priorities or exclusive guards)"
                    )
            if chosen is None:
                break
            if step == bound:
                raise RunError(self._bound_message(fired, bound))
            for i, w in chosen.inputs:
                m[i] -= w
            for i, w in chosen.outputs:
                m[i] += w
            fired.append(chosen)
            if trace:
                steps.append(self._step(len(fired), chosen, env, m))
        marking = Marking(dict(zip(self._places, m)))
        place, label = self._outcome(m, marking)
        stage = next((t.stage for t in reversed(fired) if t.stage is not None), None)
        paths = tuple(t.path for t in fired)
        tr = None
        if trace:
            tr = Trace(
                net=self.net.name,
                steps=tuple(steps),
                outcome=label,
                outcome_place=place,
                inputs={k: env[k] for k in self.inputs},
                params={k: env[k] for k in self.params},
                initial=Marking(dict(zip(self._places, self._initial))),
            )
        return RunResult(label, place, marking, paths, stage, tr)

    def _guard(self, t: _T, env: Mapping[str, float]) -> bool:
        if t.guard is None:
            return True
        try:
            return bool(t.guard(env))
        except ZeroDivisionError:
            raise RunError(
                f"division by zero in the guard of transition {t.path!r}{t.where}: {t.guard_text}"
            ) from None
        except OverflowError:
            raise RunError(
                f"numeric overflow in the guard of transition {t.path!r}{t.where}: {t.guard_text}"
            ) from None
        except (ArithmeticError, ValueError) as exc:  # a function's domain (sqrt of -1 ...)
            raise RunError(
                f"{exc} in the guard of transition {t.path!r}{t.where}: {t.guard_text}"
            ) from None

    def _step(self, index: int, t: _T, env: Mapping[str, float], m: list[int]) -> Step:
        return Step(
            index=index,
            transition=t.path,
            stage=t.stage,
            guard=t.guard_text,
            operands={text: env[key] for text, key in t.operands},
            consumed={self._places[i]: w for i, w in t.inputs},
            produced={self._places[i]: w for i, w in t.outputs},
            marking=Marking(dict(zip(self._places, m))),
        )

    def _outcome(self, m: list[int], marking: Marking) -> tuple[str, str]:
        marked = [(n, label) for i, n, label in self._outcomes if m[i] > 0]
        if len(marked) == 1:
            return marked[0]
        if not marked:
            places = ", ".join(n for _, n, _ in self._outcomes) or "none declared"
            raise RunError(
                f"run of net {self.net.name!r} ended in no outcome place: final marking "
                f"{marking.to_dict()}; expected a token on one of: {places}"
            )
        names = ", ".join(n for n, _ in marked)
        raise RunError(
            f"run of net {self.net.name!r} ended in several outcome places: {names}; "
            "expected exactly one"
        )

    def _bound_message(self, fired: list[_T], bound: int) -> str:
        paths = [t.path for t in fired]
        cycle: list[str] = []
        for period in range(1, min(len(paths) // 2, 1000) + 1):
            if paths[-period:] == paths[-2 * period : -period]:
                cycle = paths[-period:]
                break
        if not cycle:
            cycle = list(dict.fromkeys(paths[-100:]))
        return (
            f"net {self.net.name!r} did not stop within {bound} steps; it cycles through: "
            f"{' -> '.join(cycle)}; expected a run that ends (check the cycle's guards and arcs)"
        )
