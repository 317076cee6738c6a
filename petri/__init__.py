"""A small, generic Petri-net engine: YAML nets with safe guards, sub-nets, traces.

One module per concern (docs/internals.md); names are imported on first use, so ``import
petri`` (and the pytest plugin) stays cheap. Nothing here knows DSmT: keyed reads such as
``m(Sp&Pa)`` are resolved by the caller's binder.

>>> import petri
>>> machine = petri.compile(petri.load('''
... net: gate
... reads: {x: null}
... places: {start: {tokens: 1}, open: {outcome: open}, shut: {outcome: shut}}
... transitions:
...   - {id: o, in: [start], out: [open], guard: x >= 0.5}
...   - {id: s, in: [start], out: [shut], guard: x < 0.5}
... '''))
>>> machine.run({"x": 0.9}).outcome
'open'
"""
from __future__ import annotations

import importlib
from typing import Any

# ``petri.flatten`` is both a module and its function: bind the function now, so that a later
# ``import petri.flatten`` cannot leave the module object under the public name.
from petri.flatten import flatten
from petri.statespace import statespace  # the same: module and function share the name

#: Public name -> the module that defines it.
_EXPORTS: dict[str, str] = {name: module for module, names in {
    "loader": "load load_schema schema_path",  # loading and the model
    "yamlio": "Limits DEFAULT_LIMITS",
    "model": "Net Place DataPlace Transition Substitution FlatNet FlatTransition Marking "
             "Location ParamRange",
    "guards": "Guard compile_guard parse_guard",  # guards and binders
    "binders": "Binder",
    "engine": "compile Machine RunResult Simulator DEFAULT_MAX_STEPS",  # running
    "codegen": "BoundMachine",
    "batch": "BatchMachine BatchResult Runs run_many",  # BatchResult: the old name of Runs
    "trace": "Trace Step",
    "semantics": "is_enabled fire CHOICES",
    "analysis": "check check_path Report Finding",  # tools
    "invariants": "p_invariants t_invariants",
    "statespace": "StateSpace",
    "render": "render_net render_trace write RenderError",
    "pnml": "to_pnml write_pnml from_pnml read_pnml",
    "testing": "run_file run_paths Summary",
    "errors": "PetriError LoadError GuardError RunError InputError BinderNotFound BackendError "
              "ConflictError StepBoundError",
}.items() for name in names.split()}

__all__ = ["flatten", "statespace", *_EXPORTS]


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'petri' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"petri.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
