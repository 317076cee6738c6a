"""The interpreter: compile a net once, then run it on input values, or step through it.

The firing rule is :mod:`petri.semantics`, guards are evaluated by the operator table
(:mod:`petri.guards`). Data places are read-only, so a guard's value is fixed for a run:
each guard is evaluated at most once per run and cached.
"""
from __future__ import annotations

import dataclasses
import random
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from itertools import compress
from typing import Any

from petri.binders import Binder
from petri.codegen import BoundMachine, NetTables, TransitionTable, acyclic_state_machine, build_run
from petri.errors import ConflictError, InputError, LoadError, RunError, StepBoundError
from petri.flatten import flatten
from petri.guards import split_keyed_read
from petri.model import FlatNet, FlatTransition, Marking, Net, ParamRange, format_number, frozen_map
from petri.semantics import CHOICES, TOKEN_TESTS, capacities, choose, conditions
from petri.trace import Step, Trace

__all__ = ["compile", "Machine", "BoundMachine", "RunResult", "Simulator", "DEFAULT_MAX_STEPS",
           "run_stage"]

DEFAULT_MAX_STEPS = 10_000
"""Default bound on the number of firings of one run."""
_BIND_LIMIT = 64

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
    """What one run ended with (many runs: :class:`petri.batch.Runs`).

    ``end`` is ``outcome`` (the label ``outcome`` of the one marked outcome place
    ``outcome_place``), ``dead`` or ``steps`` (nothing enabled, or the step bound, in a net
    without outcome places) or ``until`` (``Simulator.run(until=...)``). ``fired``: the paths
    in order; ``stage``: that of the last fired transition with one; ``trace`` if asked.
    """

    outcome: str | None
    outcome_place: str | None
    marking: Marking
    fired: tuple[str, ...]
    stage: str | None
    trace: Trace | None = None
    end: str = "outcome"

    @property
    def steps(self) -> int:
        """The number of firings."""
        return len(self.fired)

    def to_json(self) -> dict[str, Any]:
        """The keys of ``dsmt-grasp run --json`` (SPEC section 9): ``end``, ``outcome``,
        ``fired``, ``marking`` (non-zero places only), ``steps``."""
        return {"end": self.end, "outcome": self.outcome, "fired": list(self.fired),
                "marking": self.marking.to_dict(), "steps": self.steps}


def run_stage(fired: Sequence[Any]) -> str | None:
    """A run's stage: that of its last fired transition with one (``None`` if none has)."""
    return next((t.stage for t in reversed(fired) if t.stage is not None), None)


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
    net: Net | FlatNet, binder: Binder | None = None, *, max_steps: int | None = None,
    choice: str | None = None, seed: int = 0,
) -> "Machine":  # noqa: A001 - petri.compile is the public name
    """Compile a net (flattened first when hierarchical) into a :class:`Machine`.

    ``binder`` recomputes the input keys of keyed reads; ``max_steps`` bounds each run's
    firings, ``choice`` overrides the net's, ``seed`` is the runs' default seed.

    Examples
    --------
    >>> from petri.loader import load
    >>> machine = compile(load(_TINY))
    >>> machine.inputs, dict(machine.params)
    (('x',), {'t': 0.5})
    >>> r = machine.run({"x": 0.7})
    >>> r.outcome, r.fired, r.stage
    ('high', ('tiny/up',), 'cmp')
    >>> machine.run({"x": 0.7}, params={"t": 0.9}).outcome
    'low'
    """
    if not isinstance(net, (Net, FlatNet)):
        raise InputError(f"petri.compile needs a Net or FlatNet (from petri.load), got "
                         f"{type(net).__name__}")
    if binder is not None and not hasattr(binder, "functions"):
        raise InputError(f"binder must be a petri Binder, got {type(binder).__name__}")
    if max_steps is not None and (isinstance(max_steps, bool) or not isinstance(max_steps, int)
                                  or max_steps < 0):
        raise InputError(f"max_steps must be an integer >= 0, got {max_steps!r}")
    if choice is not None and choice not in CHOICES:
        raise InputError(f"unknown choice {choice!r}: expected one of {', '.join(CHOICES)}")
    flat = flatten(net) if isinstance(net, Net) else net
    if binder is not None:
        flat = _rekey(flat, binder)
    if choice is not None:
        flat = dataclasses.replace(flat, choice=choice)
    return Machine(flat, max_steps=max_steps, seed=seed)


def number(value: Any, what: str) -> float:
    """``value`` as a float, or an :class:`InputError` naming ``what``."""
    try:
        if not isinstance(value, (str, bytes, bool)) and value is not None:
            return float(value)
    except (TypeError, ValueError):
        pass
    raise InputError(f"{what} must be a number, got {value!r}")


class Machine:
    """A compiled net: index tables and guard closures built once, :meth:`run` many times."""

    def __init__(self, net: FlatNet, *, max_steps: int | None = None, seed: int = 0) -> None:
        self.net = net
        self.max_steps = DEFAULT_MAX_STEPS if max_steps is None else max_steps
        self.seed = seed
        #: The flat place names, in marking order.
        self.places: tuple[str, ...] = tuple(net.places)
        index = {name: i for i, name in enumerate(self.places)}
        self._initial = tuple(net.places[n].tokens for n in self.places)
        self.inputs: tuple[str, ...] = tuple(dict.fromkeys(d.key for d in net.data.values()))
        self.params: Mapping[str, float] = frozen_map(net.params)
        self._defaults = tuple(self.params.values())
        #: The declared range of each param (an override outside it is an InputError).
        self.param_ranges: Mapping[str, ParamRange] = frozen_map(net.param_ranges)
        self._outcomes = tuple((index[n], n, p.outcome) for n, p in net.places.items()
                               if p.outcome is not None)
        self.choice = net.choice
        capacity = capacities(net)
        slot = ({key: ("p", i) for i, key in enumerate(self.params)}  # an env key's leaf
                | {key: ("v", i) for i, key in enumerate(self.inputs)})
        ts = tuple(self._table(k, t, index, capacity, slot) for k, t in enumerate(net.transitions))
        self._transitions = ts
        self._path_index = {t.path: t for t in ts}
        self._order = tuple(sorted(ts, key=lambda t: (t.priority, t.k)))
        self._watch = _watch_lists(self._order, len(self.places))
        if max_steps is None and len(ts) >= self.max_steps and \
                acyclic_state_machine(self.codegen_tables()):
            self.max_steps = len(ts) + 1  # a token visiting each place once always stops
        self._fast: Callable[..., RunResult] | None = None
        self._bound: dict[tuple[float, ...], BoundMachine] = {}

    def _table(self, k: int, t: FlatTransition, index: Mapping[str, int],
               capacity: Mapping[str, int], slot: Mapping[str, tuple[str, int]]
               ) -> TransitionTable:
        lookup = {text: self.net.data[flat].key if flat in self.net.data else flat
                  for text, flat in t.names.items()}
        g = t.guard
        operands = tuple((o, lookup[o]) for o in g.operands()) if g else ()
        return TransitionTable(
            k, t.priority, tuple((index[p], w) for p, w in t.inputs.items()),
            tuple((index[p], w) for p, w in t.outputs.items()), None if g is None else g.tree,
            {text: slot[key] for text, key in operands},
            tuple((index[p], op, b) for p, op, b in conditions(t, capacity)),
            t.path, t.stage, None if g is None else g.compile(lookup),
            None if g is None else g.text, operands, f" ({t.loc})" if t.loc else "")

    def codegen_tables(self) -> NetTables:
        """The net as :mod:`petri.codegen`, :mod:`petri.batch` and :mod:`petri.jit` read it."""
        return NetTables(self._initial, self._transitions, len(self.inputs), len(self.params),
                         self.max_steps, self.choice)

    def result_of(self, marking: Sequence[int], fired: Sequence[int],
                  end: str | None = None) -> RunResult:
        """The :class:`RunResult` of a run that ended in ``marking`` after firing the
        transitions with indices ``fired``; ``end`` defaults to the end of a dead marking
        (``outcome``: a :class:`RunError` unless one outcome place is marked, or ``dead``)."""
        final = Marking(dict(zip(self.places, marking)))
        end = end or ("outcome" if self._outcomes else "dead")
        place, label = self._outcome(list(marking), final) if end == "outcome" else (None, None)
        ts = [self._transitions[k] for k in fired]
        return RunResult(label, place, final, tuple(t.path for t in ts), run_stage(ts), None, end)

    def replay(self, fired: Sequence[str]) -> RunResult:
        """The :class:`RunResult` of firing the paths ``fired`` from the initial marking."""
        m = list(self._initial)
        ts = [self._path_index[path] for path in fired]
        for t in ts:
            _move(m, t)
        return self.result_of(m, [t.k for t in ts])

    def __repr__(self) -> str:
        return (f"<Machine {self.net.name}: {len(self.places)} places, "
                f"{len(self._transitions)} transitions>")

    def run(self, values: Mapping[str, Any] | None = None,
            params: Mapping[str, Any] | None = None, *, trace: bool = False,
            max_steps: int | None = None, choice: str | None = None,
            seed: int | None = None) -> RunResult:
        """Run the net on ``values`` (input key -> number; extra keys are ignored).

        ``params`` overrides param defaults by name (within their ranges); ``trace=True``
        adds a :class:`~petri.trace.Trace`. Without ``trace``, ``max_steps``, ``choice`` and
        ``seed`` the run is the code of :mod:`petri.codegen` (same results, same errors).
        """
        if trace or max_steps not in (None, self.max_steps) or \
                choice not in (None, self.choice) or seed not in (None, self.seed):
            return self.interpret(values, params, trace=trace, max_steps=max_steps,
                                  choice=choice, seed=seed)
        p = self._param_values(params)
        try:
            x = [values[k] for k in self.inputs]
        except (KeyError, TypeError):
            return self.interpret(values, params)  # raises the interpreter's error
        if any(type(v) is not float for v in x):
            x = [number(v, f"input {k!r}") for k, v in zip(self.inputs, x)]
        try:
            if self._fast is None:
                self._fast = build_run(self, None, lambda r: r)
            return self._fast(x, p)
        except (MemoryError, RecursionError) as exc:
            raise _limit_error(self, exc) from None

    def bind(self, params: Mapping[str, Any] | None = None) -> BoundMachine:
        """A :class:`~petri.codegen.BoundMachine` with ``params`` fixed (cached per values).

        Examples
        --------
        >>> from petri.loader import load
        >>> m = compile(load(_TINY))
        >>> m.bind({"t": 0.6}).run_vector([0.7])
        ('high', ('tiny/up',), 'cmp')
        >>> m.run_vector([0.5])
        ('low', ('tiny/down',), None)
        """
        p = self._param_values(params)
        bound = self._bound.get(p)
        if bound is None:
            bound = BoundMachine(self, dict(zip(self.params, p)))
            if len(self._bound) >= _BIND_LIMIT:  # forget the oldest
                del self._bound[next(iter(self._bound))]
            self._bound[p] = bound
        return bound

    def run_vector(self, x: Sequence[float], params: Mapping[str, Any] | None = None
                   ) -> tuple[str, tuple[str, ...], str | None]:
        """Run on input values given in :attr:`inputs` order: ``(outcome, fired, stage)``."""
        return self.bind(params).run_vector(x)

    def values_of(self, x: Sequence[Any]) -> dict[str, Any]:
        """Input values given in :attr:`inputs` order, by key (an InputError unless as many)."""
        try:
            items = list(x)
        except TypeError:
            raise InputError(f"input values must be a sequence of {len(self.inputs)} numbers "
                             f"({', '.join(self.inputs)}); got {x!r}") from None
        if len(items) != len(self.inputs):
            raise InputError(f"expected {len(self.inputs)} input values "
                             f"({', '.join(self.inputs)}); got {len(items)}")
        return dict(zip(self.inputs, items))

    def simulate(self, values: Mapping[str, Any] | None = None,
                 params: Mapping[str, Any] | None = None, *, choice: str | None = None,
                 seed: int = 0, marking: Mapping[str, int] | None = None) -> "Simulator":
        """A :class:`Simulator` from ``marking`` (default: the initial marking)."""
        return Simulator(self, values, params, choice=choice, seed=seed, marking=marking)

    def enabled(self, marking: Mapping[str, int] | None = None,
                values: Mapping[str, Any] | None = None,
                params: Mapping[str, Any] | None = None) -> tuple[str, ...]:
        """The paths that may fire at ``marking`` (:meth:`Simulator.enabled`)."""
        return self.simulate(values, params, marking=marking).enabled()

    def fire(self, marking: Mapping[str, int] | None, transition: str,
             values: Mapping[str, Any] | None = None,
             params: Mapping[str, Any] | None = None) -> Marking:
        """The marking after ``transition`` (a path) fires at ``marking``; a
        :class:`~petri.errors.RunError` unless it may fire there."""
        sim = self.simulate(values, params, marking=marking)
        sim.fire(transition)
        return sim.marking

    def interpret(self, values: Mapping[str, Any] | None = None,
                  params: Mapping[str, Any] | None = None, *, trace: bool = False,
                  max_steps: int | None = None, choice: str | None = None,
                  seed: int | None = None) -> RunResult:
        """Run on the reference interpreter (the semantics the generated code follows)."""
        try:
            sim = Simulator(self, values, params, choice=choice,
                            seed=self.seed if seed is None else seed, record=trace)
            return sim.run(max_steps=self.max_steps if max_steps is None else max_steps)
        except (MemoryError, RecursionError) as exc:
            raise _limit_error(self, exc) from None

    def _param_values(self, params: Mapping[str, Any] | None) -> tuple[float, ...]:
        """All param values in :attr:`params` order, ``params`` overriding the defaults."""
        if params is None or (type(params) is dict and not params):
            return self._defaults
        if not isinstance(params, Mapping):
            raise InputError(f"params must be a mapping of name -> number, got "
                             f"{type(params).__name__}")
        env = dict(self.params)
        for name, value in params.items():
            if name not in self.params:
                raise InputError(f"unknown param {name!r} for net {self.net.name!r}; expected "
                                 f"one of: {', '.join(self.params) or 'none'}")
            v = env[name] = number(value, f"param {name!r}")
            rng = self.param_ranges.get(name)
            if rng is not None and v not in rng:
                raise InputError(f"param {name!r} = {format_number(v)} is outside its range "
                                 f"{rng} for net {self.net.name!r}")
        return tuple(env.values())

    def _env(self, values: Mapping[str, Any] | None, params: Mapping[str, Any] | None
             ) -> dict[str, float]:
        if values is not None and not isinstance(values, Mapping):
            raise InputError(f"input values must be a mapping of input key -> number, got "
                             f"{type(values).__name__}")
        env = dict(zip(self.params, self._param_values(params)))
        values = values or {}
        for key in self.inputs:
            try:
                env[key] = number(values[key], f"input {key!r}")
            except KeyError:
                raise InputError(f"missing input value {key!r} for net {self.net.name!r}; "
                                 f"expected values for: {', '.join(self.inputs)}") from None
        return env

    def _guard(self, t: TransitionTable, env: Mapping[str, float], failed: bool | None = None
               ) -> bool:
        if t.evaluate is None:
            return True
        try:
            return bool(t.evaluate(env))
        except (ArithmeticError, ValueError) as exc:  # a function's domain (sqrt of -1 ...)
            if failed is not None:
                return failed
            what = ("division by zero" if isinstance(exc, ZeroDivisionError) else
                    "numeric overflow" if isinstance(exc, OverflowError) else str(exc))
            raise RunError(f"{what} in the guard of transition {t.path!r}{t.where}: "
                           f"{t.text}") from None

    def _outcome(self, m: list[int], marking: Marking) -> tuple[str, str]:
        marked = [(n, label) for i, n, label in self._outcomes if m[i] > 0]
        if len(marked) == 1:
            return marked[0]
        if not marked:
            places = ", ".join(n for _, n, _ in self._outcomes) or "none declared"
            raise RunError(f"run of net {self.net.name!r} ended in no outcome place: final "
                           f"marking {marking.to_dict()}; expected a token on one of: {places}")
        raise RunError(f"run of net {self.net.name!r} ended in several outcome places: "
                       f"{', '.join(n for n, _ in marked)}; expected exactly one")

    def guard_values(self, values: Mapping[str, Any] | None = None,
                     params: Mapping[str, Any] | None = None, *, failed: bool | None = None
                     ) -> tuple[bool, ...]:
        """Each transition's guard at ``values`` and ``params``, in file order (a constant for
        given inputs: guards read only data places and params). A guard that fails to
        evaluate (division by zero, a function's domain) is a RunError, or ``failed`` if given.
        """
        env = self._env(values, params)
        return tuple(self._guard(t, env, failed) for t in self._transitions)


def _limit_error(machine: Machine, exc: BaseException) -> RunError:
    """Python's memory or recursion limit met while running, as a RunError."""
    if isinstance(exc, MemoryError):
        return RunError(f"out of memory running net {machine.net.name!r}")
    return RunError(f"net {machine.net.name!r} is nested too deeply to run (Python's "
                    "recursion limit)")


def _move(m: list[int], t: TransitionTable) -> None:
    """Fire ``t`` on the marking list ``m`` (:func:`petri.semantics.effect`)."""
    for i, w in t.inputs:
        m[i] -= w
    for i, w in t.outputs:
        m[i] += w


_WATCH_MIN = 32
"""From this many transitions on, a step looks only at those whose watched place is marked."""


def _watch_lists(order: Sequence[TransitionTable], places: int
                 ) -> tuple[tuple[int, ...], list[tuple[int, ...]]] | None:
    """The positions in ``order`` of the transitions without an input arc (always looked at),
    and per place those whose first input place it is (they cannot fire while it is empty)."""
    if len(order) < _WATCH_MIN:
        return None
    free: list[int] = []
    watched: list[list[int]] = [[] for _ in range(places)]
    for j, t in enumerate(order):
        first = next((i for i, test, bound in t.tests if test == ">=" and bound >= 1), None)
        (free if first is None else watched[first]).append(j)
    return tuple(free), [tuple(w) for w in watched]


class Simulator:
    """One run, step by step (the style of SNAKES and pm4py).

    Examples
    --------
    >>> from petri.loader import load
    >>> sim = compile(load(_TINY)).simulate({"x": 0.7})
    >>> sim.enabled()
    ('tiny/up',)
    >>> sim.step().transition, dict(sim.marking), sim.enabled()
    ('tiny/up', {'hi': 1}, ())
    >>> r = sim.run()
    >>> r.end, r.outcome, r.fired, len(sim.history)
    ('outcome', 'high', ('tiny/up',), 1)
    """

    def __init__(self, machine: Machine, values: Mapping[str, Any] | None = None,
                 params: Mapping[str, Any] | None = None, *, choice: str | None = None,
                 seed: int = 0, marking: Mapping[str, int] | None = None,
                 record: bool = True) -> None:
        choice = machine.choice if choice is None else choice
        if choice not in CHOICES:
            raise InputError(f"unknown choice {choice!r}: expected one of {', '.join(CHOICES)}")
        if isinstance(seed, bool) or not isinstance(seed, int):
            raise InputError(f"seed must be an integer, got {seed!r}")
        self.machine = machine
        self.choice = choice
        self.env = machine._env(values, params)
        self._rng = random.Random(seed)
        self._m = list(machine._initial) if marking is None else self._marking_list(marking)
        self._start = self.marking
        self._cache: list[bool | None] = [None] * len(machine._transitions)
        self._fired: list[TransitionTable] = []
        self._record = record
        self.history: list[Step] = []
        """The :class:`~petri.trace.Step` of each firing so far (kept when ``record``)."""

    def _marking_list(self, marking: Mapping[str, int]) -> list[int]:
        index = {p: i for i, p in enumerate(self.machine.places)}
        m = [0] * len(index)
        for p, n in dict(marking).items():
            if p not in index:
                raise InputError(f"unknown place {p!r} in the marking; expected places of net "
                                 f"{self.machine.net.name!r}")
            if isinstance(n, bool) or not isinstance(n, int) or n < 0:
                raise InputError(f"place {p!r}: token count must be an integer >= 0, got {n!r}")
            m[index[p]] = n
        return m

    @property
    def marking(self) -> Marking:
        """The current marking."""
        return Marking(dict(zip(self.machine.places, self._m)))

    @property
    def fired(self) -> tuple[str, ...]:
        """The paths fired so far."""
        return tuple(t.path for t in self._fired)

    def enabled(self) -> tuple[str, ...]:
        """The paths that may fire now (lowest enabled priority, file order)."""
        return tuple(t.path for t in self._candidates(None))

    def _candidates(self, limit: int | None) -> list[TransitionTable]:
        """The transitions that may fire now: token conditions and guard, lowest enabled
        priority only, in file order; at most ``limit`` of them."""
        machine, m, cache = self.machine, self._m, self._cache
        order: Sequence[TransitionTable] = machine._order
        if machine._watch is not None:
            free, watched = machine._watch
            at = set(free).union(*(watched[i] for i in compress(range(len(m)), m)))
            order = [order[j] for j in sorted(at)]
        found: list[TransitionTable] = []
        for t in order:
            if found and t.priority > found[0].priority:
                break
            if not all(TOKEN_TESTS[op](m[i], b) for i, op, b in t.tests):
                continue
            if cache[t.k] is None:
                cache[t.k] = machine._guard(t, self.env)
            if cache[t.k]:
                found.append(t)
                if len(found) == limit:
                    break
        return found

    def fire(self, transition: str) -> Step:
        """Fire ``transition`` (a path); a RunError unless it may fire now."""
        t = next((t for t in self._candidates(None) if t.path == transition), None)
        if t is None:
            raise RunError(f"transition {transition!r} may not fire at {self.marking.to_dict()}; "
                           f"enabled: {', '.join(self.enabled()) or 'none'}")
        return self._fire(t)

    def _fire(self, t: TransitionTable) -> Step:
        _move(self._m, t)
        self._fired.append(t)
        if not self._record:
            return None  # type: ignore[return-value]
        places = self.machine.places
        step = Step(index=len(self._fired), transition=t.path, stage=t.stage, guard=t.text,
                    operands={text: self.env[key] for text, key in t.operands},
                    consumed={places[i]: w for i, w in t.inputs},
                    produced={places[i]: w for i, w in t.outputs}, marking=self.marking)
        self.history.append(step)
        return step

    def step(self) -> Step | None:
        """Fire what the net's rule picks (``choice``); ``None`` at a dead marking. A
        :class:`~petri.errors.ConflictError` for several under ``choice: error``."""
        t = self._pick()
        return None if t is None else self._fire(t)

    def _pick(self) -> TransitionTable | None:
        cands = self._candidates({"first": 1, "error": 2}.get(self.choice))
        if not cands:
            return None
        t = choose(cands, self.choice, self._rng)
        if t is None:
            raise ConflictError(
                f"conflict in net {self.machine.net.name!r}: transitions {cands[0].path!r} and "
                f"{cands[1].path!r} are both enabled at priority {cands[1].priority}; expected one "
                "(give them different priorities or exclusive guards, or set choice: first "
                "or random)", transitions=tuple(c.path for c in self._candidates(None)),
                marking=self.marking)
        return t

    def _bound_error(self, bound: int) -> StepBoundError:
        """The step bound met by a net with outcome places, naming the cycle it repeats."""
        paths, name = list(self.fired), self.machine.net.name
        period = next((n for n in range(1, min(len(paths) // 2, 1000) + 1)
                       if paths[-n:] == paths[-2 * n:-n]), 0)
        if not period:  # no repetition: a long run, not a cycle
            return StepBoundError(
                f"net {name!r} did not stop within {bound} steps and repeats no cycle "
                f"(last fired: {paths[-1] if paths else 'none'}); expected a run that ends "
                "(raise the step bound with max_steps=N or --steps N)", steps=bound)
        return StepBoundError(
            f"net {name!r} did not stop within {bound} steps; it cycles through: "
            f"{' -> '.join(paths[-period:])}; expected a run that ends (check the cycle's guards "
            "and arcs)", steps=bound, cycle=tuple(paths[-period:]))

    def run(self, until: Callable[["Simulator"], bool] | str | None = None, *,
            max_steps: int | None = None) -> RunResult:
        """Fire until the marking is dead, ``until`` holds (a callable of the simulator, or a
        place name: that place is marked) or after ``max_steps``; the whole run's result."""
        machine = self.machine
        bound = machine.max_steps if max_steps is None else max_steps
        if isinstance(until, str):
            if until not in machine.places:
                raise InputError(f"until: unknown place {until!r}")
            place = machine.places.index(until)
            until = lambda sim: sim._m[place] > 0  # noqa: E731
        end = None  # a dead marking: result_of says which end
        for n in range(bound + 1):
            if until is not None and until(self):
                end = "until"
                break
            t = self._pick()
            if t is None:
                break
            if n == bound:
                if machine._outcomes:
                    raise self._bound_error(bound)
                end = "steps"
                break
            self._fire(t)
        result = machine.result_of(self._m, [t.k for t in self._fired], end)
        if not self._record:
            return result
        trace = Trace(net=machine.net.name, steps=tuple(self.history), outcome=result.outcome,
                      outcome_place=result.outcome_place,
                      inputs={k: self.env[k] for k in machine.inputs},
                      params={k: self.env[k] for k in machine.params}, initial=self._start)
        return dataclasses.replace(result, trace=trace)
