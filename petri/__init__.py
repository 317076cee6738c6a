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
_EXPORTS: dict[str, str] = {
    # loading and the model
    "load": "loader", "load_schema": "loader", "schema_path": "loader",
    "Limits": "yamlio", "DEFAULT_LIMITS": "yamlio",
    "Net": "model", "Place": "model", "DataPlace": "model", "Transition": "model",
    "Substitution": "model", "FlatNet": "model", "FlatTransition": "model",
    "Marking": "model", "Location": "model", "ParamRange": "model",
    # guards and binders
    "Guard": "guards", "compile_guard": "guards", "parse_guard": "guards",
    "Binder": "binders",
    # running
    "compile": "engine", "Machine": "engine", "RunResult": "engine", "Simulator": "engine",
    "DEFAULT_MAX_STEPS": "engine", "BoundMachine": "codegen",
    "BatchMachine": "batch", "BatchResult": "batch", "Runs": "batch", "run_many": "batch",
    "Trace": "trace", "Step": "trace",
    "is_enabled": "semantics", "fire": "semantics", "CHOICES": "semantics",
    # tools
    "check": "analysis", "check_path": "analysis", "Report": "analysis", "Finding": "analysis",
    "p_invariants": "invariants", "t_invariants": "invariants",
    "StateSpace": "statespace",
    "render_net": "render", "render_trace": "render", "write": "render",
    "to_pnml": "pnml", "write_pnml": "pnml", "from_pnml": "pnml", "read_pnml": "pnml",
    "run_file": "testing", "run_paths": "testing", "Summary": "testing",
    # errors
    "PetriError": "errors", "LoadError": "errors", "GuardError": "errors",
    "RunError": "errors", "InputError": "errors", "BinderNotFound": "errors",
    "BackendError": "errors", "ConflictError": "errors", "StepBoundError": "errors",
    "RenderError": "render",
}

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
