"""The pipeline room: frame + observer truths -> masses -> fused masses -> net -> decision.

:mod:`~cli.pipeline.pipeline` holds the Python API (:class:`Pipeline`); beside it the frame
file (:mod:`~cli.pipeline.frame`), the cascade it defines (:mod:`~cli.pipeline.cascade`) and
the nets written from it (:mod:`~cli.pipeline.netgen`), the binder that lets ``petri`` read
masses, the compiled and batch paths, params, the grasp rows, the paper's scenario and
``check``'s sampler of fused masses.
"""
from cli.pipeline.frame import FrameFileError, FrameSpec
from cli.pipeline.pipeline import (BACKENDS, HOLD, RULES, Decision, FrameResults, Pipeline,
                                   PipelineError, Sequence)

__all__ = ["Pipeline", "Decision", "FrameResults", "PipelineError", "Sequence", "RULES", "HOLD",
           "BACKENDS", "FrameSpec", "FrameFileError"]
