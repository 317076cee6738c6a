"""The pipeline room: frame + observer truths -> masses -> fused masses -> net -> decision.

:mod:`~cli.pipeline.pipeline` holds the Python API (:class:`Pipeline`); beside it the frame
file (:mod:`~cli.pipeline.frame`), the cascade it defines (:mod:`~cli.pipeline.cascade`) and
the nets written from it (:mod:`~cli.pipeline.netgen`), the binder that lets ``petri`` read
masses, the compiled and batch paths, params, the grasp rows, the paper's scenario and
``check``'s sampler of fused masses. The names below are imported on first use, so a command
that needs only a sibling module (``params``, ``binder``) does not load the whole pipeline.
"""
import importlib

_HOMES = {"Pipeline": "pipeline", "Decision": "pipeline", "FrameResults": "pipeline",
          "PipelineError": "pipeline", "Sequence": "pipeline", "RULES": "pipeline",
          "HOLD": "pipeline", "BACKENDS": "pipeline", "FrameSpec": "frame",
          "FrameFileError": "frame"}

__all__ = ["Pipeline", "Decision", "FrameResults", "PipelineError", "Sequence", "RULES", "HOLD",
           "BACKENDS", "FrameSpec", "FrameFileError"]


def __getattr__(name: str):
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{_HOMES[name]}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])
