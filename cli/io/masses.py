"""Reading a mass given on the command line: inline JSON, a JSON/YAML file, or ``-`` (stdin).

Shared by ``fuse --mass`` and ``decide --masses``.  The text is a plain mapping
``{ELEMENT: mass}`` or an object with a ``fused`` (or ``masses``) mapping, such as the output
of ``dsmt-grasp fuse --json``.  Every problem is one line naming the flag, the file and, where
there is one, the element, and saying what was expected (SPEC section 7).

>>> read_mass_arg('{"Sp": 0.6, "Sp|Pa": 0.4}')
{'Sp': 0.6, 'Sp|Pa': 0.4}
>>> read_mass_arg('{"fused": {"Pa|Cy": 1}}')
{'Pa|Cy': 1.0}
"""
from __future__ import annotations

import json
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from cli.jsonutil import unique_keys
from cli.errors import CliError
from dsmt import DsmtError, Frame, Mass, Model

__all__ = ["read_mass_arg", "mass_from_arg", "to_mass"]

_EXAMPLE = '{"Sp": 0.6, "Sp|Pa": 0.4}'


def _load(body: str, where: str, as_yaml: bool) -> Any:
    if not as_yaml:
        try:
            return json.loads(body, object_pairs_hook=unique_keys("element"))
        except json.JSONDecodeError as exc:
            raise CliError(f"{where}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}; "
                           f"expected e.g. {_EXAMPLE}") from None
        except ValueError as exc:
            raise CliError(f"{where}: {exc}") from None
    from petri.errors import LoadError
    from petri.yamlio import load_yaml

    try:  # petri's bounded safe reader: no tags, limited size, depth and aliases
        return load_yaml(body, where)
    except LoadError as exc:
        at = f":{exc.line}:{exc.column}" if exc.line is not None else ""
        raise CliError(f"{where}{at}: not valid JSON or YAML: {exc.message}") from None


def _inline(text: str) -> bool:
    """Whether the argument is JSON text rather than a path."""
    return text.strip()[:1] in ("{", "[")


def read_mass_arg(text: str, flag: str = "--mass") -> dict[str, float]:
    """The mapping ``{element text: mass}`` that ``text`` gives (inline JSON, a file, ``-``).

    Raises :class:`cli.errors.CliError` (exit status 2) with a one-line message.  Element
    names and the sum are checked later, against a frame, by :func:`to_mass`.
    """
    stripped = text.strip()
    if _inline(text):
        where, body, as_yaml = flag, stripped, False
    else:
        where = f"{flag} stdin" if text == "-" else f"{flag} {text}"
        from petri.errors import LoadError
        from petri.yamlio import DEFAULT_LIMITS, read_yaml_file

        try:
            if text == "-":
                body = sys.stdin.read(DEFAULT_LIMITS.max_bytes + 1)
                if len(body) > DEFAULT_LIMITS.max_bytes:
                    raise CliError(f"{where}: too large; expected at most "
                                   f"{DEFAULT_LIMITS.max_bytes} bytes")
            else:
                body = read_yaml_file(text)
        except OSError as exc:
            raise CliError(f"{where}: cannot read: {exc.strerror or exc}; expected a file, '-' "
                           f"or inline JSON such as {_EXAMPLE}") from None
        except UnicodeDecodeError:
            raise CliError(f"{where}: not UTF-8 text") from None
        except LoadError as exc:
            raise CliError(f"{where}: {exc.message}") from None
        if not body.strip():
            raise CliError(f"{where}: empty file; expected a mapping {{ELEMENT: mass}}, "
                           f"e.g. {_EXAMPLE}")
        as_yaml = Path(text).suffix.lower() in (".yaml", ".yml")
        if not as_yaml and Path(text).suffix.lower() != ".json":
            try:  # a file of any other name: JSON, else YAML
                data = _load(body, where, False)
            except CliError:
                as_yaml = True
            else:
                return _mapping(data, where)
    return _mapping(_load(body, where, as_yaml), where)


def _mapping(data: Any, where: str) -> dict[str, float]:
    if isinstance(data, Mapping):
        for key in ("fused", "masses"):
            if isinstance(data.get(key), Mapping):
                data = data[key]
                break
    if not isinstance(data, Mapping) or not data:
        raise CliError(f"{where}: expected a mapping {{ELEMENT: mass}}, e.g. {_EXAMPLE}, "
                       "or the output of 'fuse --json'")
    out: dict[str, float] = {}
    for key, value in data.items():
        if not isinstance(key, str):
            raise CliError(f"{where}: element {key!r} is not an expression text; "
                           "expected e.g. \"Sp|Pa\"")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise CliError(f"{where}: mass of {key!r} is {value!r}; expected a number in [0, 1]")
        try:
            out[key] = float(value)
        except OverflowError:   # an integer beyond any float
            raise CliError(f"{where}: mass of {key[:40]!r} is an integer of {len(str(value)) if value.bit_length() < 13000 else 'thousands of'} "
                           "digits, too large; expected a number in [0, 1]") from None
    return out


def to_mass(frame: Frame, mapping: Mapping[str, float], where: str,
            tolerance: float = 1e-6, model: Model | None = None) -> Mass:
    """A validated :class:`dsmt.Mass` from a user's mapping; errors become one-line CliErrors."""
    try:
        return Mass.from_user(frame, mapping, tolerance=tolerance, model=model)
    except DsmtError as exc:
        raise CliError(f"{where}: {exc}") from None


def mass_from_arg(frame: Frame, text: str, flag: str = "--mass", tolerance: float = 1e-6,
                  model: Model | None = None) -> Mass:
    """:func:`read_mass_arg` then :func:`to_mass`."""
    where = flag if _inline(text) else (
        f"{flag} stdin" if text == "-" else f"{flag} {text}")
    return to_mass(frame, read_mass_arg(text, flag), where, tolerance, model)
