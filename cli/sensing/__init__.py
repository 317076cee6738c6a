"""The sensing front end (SPEC section 11): scene, depth sensors, point clouds, shape fitting.

A room of its own: it imports neither ``petri`` nor the pipeline. Data walks one way,
:mod:`~cli.sensing.scene` (a seeded physics drop) -> :mod:`~cli.sensing.sensors` (depth images
with each sensor's noise) -> :mod:`~cli.sensing.clouds` (points, table removal, the object's
cluster, normals) -> :mod:`~cli.sensing.fitting` (a score per shape: that sensor's truths, and
its reliability). The heavy dependencies (pybullet for the drop, scipy for clouds and fits) are
the optional extra ``dsmt-grasp[sense]``; :func:`require` names it when they are missing.
"""
from __future__ import annotations

import importlib.util

from cli.errors import CliError

__all__ = ["SensingError", "MissingExtra", "require", "EXTRA_HINT"]

#: What to install for the sensing commands.
EXTRA_HINT = "pip install 'dsmt-grasp[sense]'"


class SensingError(CliError, ValueError):
    """A cloud, scene or shape the front end cannot work with (exit status 2)."""


class MissingExtra(CliError, ImportError):
    """An optional dependency is not installed (exit status 2); the message names the extra."""


def require(*modules: str, extra: str = "sense", what: str = "this command") -> None:
    """Raise :class:`MissingExtra` naming ``extra`` unless every module of ``modules`` imports.

    >>> require("numpy")
    >>> require("no_such_module_xyz", what="sense")
    Traceback (most recent call last):
    cli.sensing.MissingExtra: sense needs no_such_module_xyz: pip install 'dsmt-grasp[sense]'
    """
    missing = [m for m in modules if importlib.util.find_spec(m) is None]
    if missing:
        raise MissingExtra(f"{what} needs {', '.join(missing)}: "
                           f"pip install 'dsmt-grasp[{extra}]'")
