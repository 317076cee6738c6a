"""Every public function of ``dsmt`` validates its arguments (issue 14, item 9).

Called with values of the wrong kind (None, a number, a string, an empty tuple, a huge
integer), a public function either works or raises the package's own error (a
``dsmt.DsmtError``, which is also a ``ValueError``), never a ``TypeError`` or
``AttributeError`` from deep inside. ``cli.errors.CliError`` is a ``ValueError`` too.
"""
from __future__ import annotations

import inspect

import pytest

import dsmt
from cli.errors import CliError, UsageError
from dsmt import DsmtError, Frame, Mass

FRAME = Frame(("Sp", "Pa", "Cy"))
MASS = Mass(FRAME, {"Sp": 0.6, "Sp|Pa": 0.4})
BAD = [None, 5, "abc", (), 10 ** 400, float("nan"), object()]
#: Test ids that are the same in every process (an object's repr names its address).
BAD_IDS = ["None", "5", "abc", "()", "10**400", "nan", "object()"]
FUNCTIONS = sorted(name for name in dsmt.__all__
                   if callable(getattr(dsmt, name)) and not inspect.isclass(getattr(dsmt, name)))
GOOD = {"frame": FRAME, "mass": MASS, "masses": [MASS, MASS], "element": "Sp", "rule": "classic",
        "model": None, "empty": (), "alpha": 0.5, "epsilon": 0.001, "in_elements": ["Sp", "Pa"],
        "elements": None, "truths": [[[0.9, 0.1, 0.2], [0.8, 0.2, 0.1]]]}
#: Where a function takes another kind of value under a common name (the array kernels).
GOOD_FOR = {"combine_batch": {"masses": dsmt.neutrosophy_batch(GOOD["truths"])}}


def _arguments(function):
    params = [p for p in inspect.signature(function).parameters.values()
              if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    return params


@pytest.mark.parametrize("name", FUNCTIONS)
@pytest.mark.parametrize("bad", BAD, ids=BAD_IDS)
def test_a_public_function_given_a_wrong_value_raises_the_packages_error(name, bad):
    function = getattr(dsmt, name)
    params = _arguments(function)
    for index, param in enumerate(params):
        args = []
        for other in params:
            if other is param:
                args.append(bad)
            elif other.name in GOOD:
                args.append(GOOD_FOR.get(name, {}).get(other.name, GOOD[other.name]))
            elif other.default is not inspect.Parameter.empty:
                args.append(other.default)
            else:
                args.append(FRAME)
        try:
            function(*args)
        except DsmtError:
            pass
        except Exception as exc:  # noqa: BLE001 - the point of the test
            pytest.fail(f"{name}({param.name}={bad!r}) raised {type(exc).__name__}: {exc}")


@pytest.mark.parametrize("bad", BAD, ids=BAD_IDS)
def test_frames_and_masses_refuse_wrong_values(bad):
    for make in (lambda: Frame(bad), lambda: Mass(FRAME, bad), lambda: Mass(bad, {"Sp": 1}),
                 lambda: FRAME.parse(bad), lambda: Mass(FRAME, {"Sp": bad})):
        try:
            make()
        except DsmtError:
            pass


def test_a_string_is_not_a_frame_of_its_characters():
    with pytest.raises(DsmtError, match="not the string 'abc'"):
        Frame("abc")
    assert Frame(("abc",)).names == ("abc",)


def test_cli_errors_are_value_errors():
    assert issubclass(CliError, ValueError) and issubclass(UsageError, CliError)
