"""The frame file (SPEC section 10): the hypotheses, their names and grasps, the pair order
and the tasks of the paper's Table 1, read once and used by every room.

The shipped file ``nets/frame.yaml`` describes Θ = {Sp, Pa, Cy}. A frame names everything
the application says about shapes: CSV columns ``obsK.ID``, JSON keys, plot labels, the
grasp of each outcome, the cascade :mod:`cli.pipeline.cascade` writes.

>>> spec = load()
>>> spec.ids, spec.names
(('Sp', 'Pa', 'Cy'), ('sphere', 'parallelepiped', 'cylinder'))
>>> spec.pairs
(('Sp', 'Pa'), ('Sp', 'Cy'), ('Cy', 'Pa'))
>>> spec.grasps()["Pa"].grasp, spec.grasps("pour")["Pa"].grasp
('prismatic', 'lateral')
"""
from __future__ import annotations

import itertools
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Any

import yaml

import nets
from cli.errors import CliError
from cli.pipeline.grasps import Grasp
from dsmt.frame import Frame

__all__ = ["FrameSpec", "FrameFileError", "load", "DEFAULT_PATH", "DEFAULT_TASK", "frame_next_to"]

#: The shipped frame file.
DEFAULT_PATH: Path = nets.table("frame")
#: The task whose grasps are the hypotheses' own (the paper's mapping, SPEC section 5).
DEFAULT_TASK = "default"

_ID = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_TOP = {"frame", "doc", "hypotheses", "pairs", "tasks"}
_HYPOTHESIS = {"id", "name", "grasp", "doc"}
_GRASP = {"type", "family"}
_RESERVED = {"hold", "pass", "undecided", "start", "enter", "p1", "p2", "p3", "pD"}


class FrameFileError(CliError, ValueError):
    """A frame file that cannot be used: the message names the file and the key (exit 2)."""


@dataclass(frozen=True)
class FrameSpec:
    """A frame as the application uses it (immutable).

    ``ids`` the hypothesis ids in frame order, ``names`` their shape names, ``pairs`` the
    ordered pairs of SPEC section 10 (``(x, y)``: on a tie the second wins), ``tasks`` task ->
    id -> :class:`Grasp` overriding the hypotheses' own grasps.
    """

    label: str
    ids: tuple[str, ...]
    names: tuple[str, ...]
    own_grasps: Mapping[str, Grasp]
    pairs: tuple[tuple[str, str], ...]
    tasks: Mapping[str, Mapping[str, Grasp]]
    path: Path | None = field(default=None, compare=False)
    doc: str = field(default="", compare=False)

    def __hash__(self) -> int:
        return hash((self.label, self.ids, self.names, self.pairs))

    @property
    def n(self) -> int:
        """The number of hypotheses."""
        return len(self.ids)

    @property
    def frame(self) -> Frame:
        """The ``dsmt`` frame of the ids."""
        return _dsmt_frame(self.ids)

    @property
    def theta(self) -> str:
        """The canonical spelling of Θ (``Sp|Pa|Cy``)."""
        return "|".join(self.ids)

    def name_of(self, hypothesis: str) -> str:
        """The shape name of a hypothesis id."""
        return self.names[self.ids.index(hypothesis)]

    def grasps(self, task: str | None = None) -> Mapping[str, Grasp]:
        """id -> :class:`Grasp` for ``task`` (default: the hypotheses' own grasps).

        Raises :class:`FrameFileError` listing the frame's tasks for an unknown task.
        """
        if task is None or task == DEFAULT_TASK:
            return self.own_grasps
        if not isinstance(task, str) or task not in self.tasks:
            where = f"{self.path}: " if self.path else ""
            raise FrameFileError(f"{where}unknown task {task!r}; the frame's tasks: "
                                 f"{', '.join((DEFAULT_TASK, *self.tasks))}")
        return MappingProxyType({**self.own_grasps, **self.tasks[task]})

    def to_yaml(self) -> str:
        """The frame as a frame file (what ``new-net`` copies into ``DIR/frame.yaml``)."""
        if self.path is not None:
            return self.path.read_text(encoding="utf-8")
        return yaml.safe_dump(self.to_data(), sort_keys=False)  # pragma: no cover

    def to_data(self) -> dict[str, Any]:
        """The frame file's mapping."""
        return {"frame": self.label,
                "hypotheses": [{"id": h, "name": self.names[i],
                                "grasp": self.own_grasps[h].to_json()}
                               for i, h in enumerate(self.ids)],
                "pairs": [list(p) for p in self.pairs],
                "tasks": {t: {h: g.to_json() for h, g in rows.items()}
                          for t, rows in self.tasks.items()}}


@lru_cache(maxsize=32)
def _dsmt_frame(ids: tuple[str, ...]) -> Frame:
    return Frame(ids)


def _fail(source: Any, key: str, message: str) -> FrameFileError:
    return FrameFileError(f"{source}: {key}: {message}")


def _grasp(source: Any, key: str, shape: str, name: str, value: Any) -> Grasp:
    if not isinstance(value, Mapping) or set(value) != _GRASP or not all(
            isinstance(v, str) and v for v in value.values()):
        raise _fail(source, key, "expected a mapping {type: TEXT, family: TEXT}; got "
                    f"{_excerpt(value)}")
    return Grasp(shape, name, value["type"], value["family"])


def _excerpt(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def parse(data: Any, source: Any = "<frame>") -> FrameSpec:
    """A :class:`FrameSpec` from a frame file's mapping (``source`` names the file)."""
    if not isinstance(data, Mapping):
        raise _fail(source, "frame", "expected a mapping with the keys frame, hypotheses, "
                    "pairs (optional), tasks (optional)")
    unknown = sorted(map(str, set(data) - _TOP))
    if unknown:
        raise _fail(source, unknown[0], f"unknown key; expected: {', '.join(sorted(_TOP))}")
    label = data.get("frame", "frame")
    if not isinstance(label, str) or not label:
        raise _fail(source, "frame", f"expected a name (text); got {_excerpt(label)}")
    rows = data.get("hypotheses")
    if not isinstance(rows, list):
        raise _fail(source, "hypotheses", "expected a list of {id, name, grasp: {type, family}}")
    if len(rows) < 2:
        raise _fail(source, "hypotheses", f"a frame needs at least two hypotheses; got {len(rows)}")
    ids: list[str] = []
    names: list[str] = []
    grasps: dict[str, Grasp] = {}
    for i, row in enumerate(rows):
        key = f"hypotheses[{i}]"
        if not isinstance(row, Mapping):
            raise _fail(source, key, "expected a mapping {id, name, grasp: {type, family}}")
        extra = sorted(map(str, set(row) - _HYPOTHESIS))
        if extra:
            raise _fail(source, f"{key}.{extra[0]}", "unknown key; expected: doc, grasp, id, name")
        hid, name = row.get("id"), row.get("name")
        if not isinstance(hid, str) or not _ID.match(hid):
            raise _fail(source, f"{key}.id", f"expected an identifier (letters, digits, _); "
                        f"got {_excerpt(hid)}")
        if hid in _RESERVED:
            raise _fail(source, f"{key}.id", f"{hid!r} is reserved (an outcome or a place of "
                        "the cascade); choose another id")
        if hid in ids:
            raise _fail(source, f"{key}.id", f"duplicate id {hid!r} (also hypotheses"
                        f"[{ids.index(hid)}])")
        if not isinstance(name, str) or not name:
            raise _fail(source, f"{key}.name", f"expected the shape's name; got {_excerpt(name)}")
        if name in names:
            raise _fail(source, f"{key}.name", f"duplicate name {name!r}")
        ids.append(hid)
        names.append(name)
        grasps[hid] = _grasp(source, f"{key}.grasp", hid, name, row.get("grasp"))
    try:
        _dsmt_frame(tuple(ids))
    except ValueError as exc:
        raise _fail(source, "hypotheses", str(exc)) from None
    pairs = _pairs(source, data.get("pairs"), ids)
    tasks: dict[str, Mapping[str, Grasp]] = {}
    raw_tasks = data.get("tasks") or {}
    if not isinstance(raw_tasks, Mapping):
        raise _fail(source, "tasks", "expected a mapping TASK: {ID: {type, family}}")
    for task, table in raw_tasks.items():
        key = f"tasks.{task}"
        if not isinstance(task, str) or not _ID.match(task) or task == DEFAULT_TASK:
            raise _fail(source, key, f"a task name is an identifier other than {DEFAULT_TASK!r}")
        if not isinstance(table, Mapping) or not table:
            raise _fail(source, key, "expected a mapping ID: {type, family} (at least one)")
        out = {}
        for hid, value in table.items():
            if hid not in ids:
                raise _fail(source, f"{key}.{hid}", f"unknown id {hid!r}; the frame's ids: "
                            f"{', '.join(ids)}")
            out[hid] = _grasp(source, f"{key}.{hid}", hid, names[ids.index(hid)], value)
        tasks[task] = MappingProxyType(out)
    doc = data.get("doc", "")
    return FrameSpec(label, tuple(ids), tuple(names), MappingProxyType(grasps), pairs,
                     MappingProxyType(tasks), source if isinstance(source, Path) else None,
                     doc if isinstance(doc, str) else "")


def _pairs(source: Any, raw: Any, ids: list[str]) -> tuple[tuple[str, str], ...]:
    default = tuple(itertools.combinations(ids, 2))
    if raw is None:
        return default
    if not isinstance(raw, list):
        raise _fail(source, "pairs", "expected a list of [ID, ID]")
    seen: dict[frozenset[str], int] = {}
    out = []
    for i, pair in enumerate(raw):
        key = f"pairs[{i}]"
        if not isinstance(pair, list) or len(pair) != 2:
            raise _fail(source, key, f"expected [ID, ID]; got {_excerpt(pair)}")
        for hid in pair:
            if hid not in ids:
                raise _fail(source, key, f"unknown id {hid!r}; the frame's ids: {', '.join(ids)}")
        if pair[0] == pair[1]:
            raise _fail(source, key, f"a pair of two different ids; got {pair[0]!r} twice")
        both = frozenset(pair)
        if both in seen:
            raise _fail(source, key, f"the pair {pair[0]}, {pair[1]} again (pairs[{seen[both]}])")
        seen[both] = i
        out.append((pair[0], pair[1]))
    if len(out) != len(default):
        missing = [f"[{a}, {b}]" for a, b in default if frozenset((a, b)) not in seen]
        raise _fail(source, "pairs", f"every unordered pair once; missing {', '.join(missing)}")
    return tuple(out)


def load(path: str | Path | None = None) -> FrameSpec:
    """Read a frame file (default: the shipped ``nets/frame.yaml``).

    Raises :class:`FrameFileError` naming the file and the key when it cannot be used.
    """
    source = Path(path) if path is not None else DEFAULT_PATH
    return _load(source.resolve() if source.exists() else source)


@lru_cache(maxsize=16)
def _load_cached(source: Path, stamp: tuple[int, int]) -> FrameSpec:
    try:
        text = source.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise FrameFileError(f"{source}: cannot read the frame file: "
                             f"{getattr(exc, 'strerror', None) or exc}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{source}:{mark.line + 1}:{mark.column + 1}" if mark else str(source)
        raise FrameFileError(f"{where}: not valid YAML: "
                             f"{getattr(exc, 'problem', None) or 'syntax error'}") from None
    return parse(data, source)


def _load(source: Path) -> FrameSpec:
    try:
        st = source.stat()
    except OSError as exc:
        raise FrameFileError(f"{source}: cannot read the frame file: {exc.strerror}") from None
    return _load_cached(source, (st.st_mtime_ns, st.st_size))


def frame_next_to(net: str | Path) -> Path | None:
    """The ``frame.yaml`` beside a net file (what ``new-net`` writes), or None."""
    candidate = Path(net).parent / "frame.yaml"
    return candidate if candidate.is_file() else None
