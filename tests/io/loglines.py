"""Seeded frame logs with bad rows sprinkled at block boundaries, for the ``decide --input``
tests (SPEC sections 7 and 12). The golden outputs in ``golden/`` were captured from
``main`` (commit 822f6f8, the row-by-row writer) before the columnar path replaced it."""
from __future__ import annotations

import json
import random

#: Rows of the golden logs; bad rows sit at every multiple of 7 and 64 and around them.
ROWS = 600


def _bad(i: int) -> bool:
    return i % 64 in (0, 1, 63) or i % 7 == 0 and i % 3 == 0


def csv_log(rows: int = ROWS, seed: int = 1) -> str:
    """``t,obs1.*,obs2.*`` with blank lines, words, NaN, out-of-range and partly empty cells."""
    rng = random.Random(seed)
    bad_rows = [
        "", "   ", "0.1,0.5,abc,0.2,0.3,0.3,0.3", "0.1,nan,0.2,0.2,0.3,0.3,0.3",
        "0.1,1.5,0.2,0.2,0.3,0.3,0.3", "0.1,0.5,,0.2,0.3,0.3,0.3", "0.1,0.5,0.2",
        "0.1,inf,0.2,0.2,0.3,0.3,0.3", "x,0.5,0.2,0.2,0.3,0.3,0.3", "0.1,-0.0001,0,0,1,1,1",
        "0.1,0.5,0.2,0.2,0.3,0.3,0.3,9", "0.1,1" + "0" * 400 + ",0.2,0.2,0.3,0.3,0.3",
    ]
    out = ["t,obs1.Sp,obs1.Pa,obs1.Cy,obs2.Sp,obs2.Pa,obs2.Cy"]
    for i in range(rows):
        if _bad(i):
            out.append(bad_rows[rng.randrange(len(bad_rows))])
            continue
        t = round(i * 0.01, 2)
        kind = rng.random()
        obs = [[round(rng.random(), 4) for _ in range(3)] for _ in range(2)]
        if kind < 0.3:  # a near-tie: the gate holds
            obs = [[0.5, 0.5, 0.5], [0.5, 0.51, 0.5]]
        cells = [repr(t) if kind > 0.05 else ""]
        for k, row in enumerate(obs):
            if kind > 0.9 and k == 1:
                cells += ["", "", ""]  # a missing observer
            else:
                cells += [repr(v) for v in row]
        out.append(",".join(cells))
    return "\n".join(out) + "\n"


def jsonl_log(rows: int = ROWS, seed: int = 2) -> str:
    """Frames as lists, as mappings, missing observers, fused masses, resets and bad lines."""
    rng = random.Random(seed)
    bad_rows = [
        "", "{", '{"t": 1}', '{"t": 0, "observers": [[0.5, 0.2]]}', "[1, 2]",
        '{"t": 0, "observers": [[0.5, NaN, 0.2]]}', '{"t": 0, "observers": [[1.5, 0.2, 0.1]]}',
        '{"t": 0, "observers": []}', '{"t": 0, "t": 1, "observers": [[0.5, 0.2, 0.1]]}',
        '{"t": 0, "masses": {"Sp": 0.5}}', '{"t": 0, "masses": {"Sp&Pa": 1.0}}',
        '{"t": 0, "observers": [[0.5, 0.2, 0.1]], "x": 1}', '{"reset": false}',
        '{"t": 0, "observers": [{"Sp": 0.5, "Pa": 0.1}]}',
    ]
    out = []
    for i in range(rows):
        if _bad(i):
            out.append(bad_rows[rng.randrange(len(bad_rows))])
            continue
        t = round(i * 0.01, 2)
        kind = rng.random()
        obs = [[round(rng.random(), 4) for _ in range(3)] for _ in range(2)]
        if kind < 0.25:
            obs = [[0.5, 0.5, 0.5], [0.5, 0.51, 0.5]]
        if kind > 0.97:
            out.append(json.dumps({"reset": True}))
        elif kind > 0.94:
            out.append(json.dumps({"t": t, "masses": {"Sp": 0.6, "Sp|Pa": 0.3, "Sp|Pa|Cy": 0.1}}))
        elif kind > 0.9:
            out.append(json.dumps({"t": t, "observers": [dict(zip(("Sp", "Pa", "Cy"), obs[0])), None]}))
        elif kind > 0.87:
            out.append(json.dumps({"t": t, "observers": [obs[0]]}))
        else:
            out.append(json.dumps({"t": t, "observers": obs}))
    return "\n".join(out) + "\n"
