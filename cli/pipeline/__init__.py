"""The pipeline room: frame + observer truths -> masses -> fused masses -> net -> decision.

:mod:`~cli.pipeline.pipeline` holds the Python API (:class:`Pipeline`); beside it the binder
that lets ``petri`` read masses, the compiled and batch paths, params, the grasp table, the
paper's scenario and ``check``'s sampler of fused masses.
"""
from cli.pipeline.pipeline import (HOLD, RULES, Decision, FrameResults, Pipeline, PipelineError,
                                   Sequence)

__all__ = ["Pipeline", "Decision", "FrameResults", "PipelineError", "Sequence", "RULES", "HOLD"]
