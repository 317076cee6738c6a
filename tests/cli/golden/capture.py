"""Capture the shipped frame's outcomes from the commands, for ``test_golden_outcomes.py``.

Run from the repository root (``python tests/cli/golden/capture.py``) only to refresh the
frozen file ``outcomes.json.gz`` deliberately: it was written from ``main`` at commit 822f6f8,
before the shapes became data (issue 10), so the test holds every later change to the
behaviour of today's frame. The inputs are generated here from a fixed seed.
"""
from __future__ import annotations

import csv
import gzip
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
RULES = ("paper", "classic")


def random_log(path: Path, rows: int = 4000, seed: int = 10) -> None:
    """A CSV log of three observers: uniform truths, near-ties, missing and bad cells."""
    rng = np.random.default_rng(seed)
    levels = np.array([0.0, 0.25, 0.5, 0.5, 0.75, 1.0, 0.3, 0.7])
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["t"] + [f"obs{k}.{h}" for k in (1, 2, 3) for h in ("Sp", "Pa", "Cy")])
        for i in range(rows):
            cells = []
            for k in range(3):
                kind = rng.random()
                if kind < 0.5:
                    v = rng.random(3)
                elif kind < 0.8:
                    v = rng.choice(levels, 3) + rng.choice([0.0, 1e-13, -1e-13, 1e-3], 3)
                    v = np.clip(v, 0.0, 1.0)
                elif kind < 0.9 and k > 0:
                    cells += ["", "", ""]
                    continue
                else:
                    v = 0.5 + rng.normal(0, 0.05, 3).clip(-0.5, 0.5)
                cells += [repr(float(x)) for x in v]
            if rng.random() < 0.01:
                cells[int(rng.integers(0, 9))] = "nan"
            w.writerow([f"{i * 0.01:.2f}"] + cells)


def decisions_of(jsonl: Path) -> list:
    out = []
    for line in jsonl.read_text(encoding="utf-8").splitlines():
        row = json.loads(line)
        if "error" in row:
            out.append([row["line"], "error"])
        else:
            out.append([row["line"], row["outcome"], row["decision"], row["step"],
                        row["fired"][-1]])
    return out


def timeline_of(path: Path) -> list:
    with open(path, newline="", encoding="utf-8") as f:
        return [[r["t"], r["outcome"], r["decision"], r["step"]] for r in csv.DictReader(f)]


def capture(main) -> dict:
    result: dict = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        log = tmp / "log.csv"
        random_log(log)
        for rule in RULES:
            out = tmp / f"sim-{rule}"
            assert main(["simulate", "--out", str(out), "--rule", rule, "--no-plots"]) == 0
            result[f"simulate/{rule}"] = timeline_of(out / "timeline.csv")
            for dwell in (1, 3):
                dec = tmp / f"dec-{rule}-{dwell}.jsonl"
                main(["decide", "--input", str(log), "--output", str(dec), "--rule", rule,
                      "--dwell", str(dwell)])
                result[f"decide-input/{rule}/dwell{dwell}"] = decisions_of(dec)
            result[f"stream/{rule}"] = stream_of(log, rule)
    return result


def stream_of(log: Path, rule: str, rows: int = 1500) -> list:
    """The first ``rows`` frames of the log as JSON Lines through ``stream`` (the single path)."""
    lines = []
    with open(log, newline="", encoding="utf-8") as f:
        for i, r in enumerate(csv.DictReader(f)):
            if i == rows:
                break
            obs = []
            for k in (1, 2, 3):
                cells = [r[f"obs{k}.{h}"] for h in ("Sp", "Pa", "Cy")]
                obs.append(None if cells == ["", "", ""] else
                           [float(c) if c not in ("nan", "") else None for c in cells])
            lines.append(json.dumps({"t": float(r["t"]), "observers": obs}))
    done = subprocess.run([sys.executable, "-m", "cli.main", "stream", "--rule", rule],
                          input="\n".join(lines) + "\n", capture_output=True, text=True,
                          cwd=HERE.parents[2])
    with tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False) as f:
        f.write(done.stdout)
    return decisions_of(Path(f.name))


if __name__ == "__main__":
    sys.path.insert(0, str(HERE.parents[2]))
    from cli.main import main

    with gzip.open(HERE / "outcomes.json.gz", "wt", encoding="utf-8") as out:
        json.dump(capture(main), out)
