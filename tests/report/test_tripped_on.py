"""What a new user tripped on (issue 13, item 3), each fixed and kept fixed."""
from __future__ import annotations

import argparse
import re
import tomllib
from pathlib import Path

import pytest

from cli.main import main
from cli.pipeline import Pipeline
from cli.report.simulate import simulate
from cli.report.summary import render_report, stages_in_net_order

ROOT = Path(__file__).resolve().parents[2]

# A net whose second stage can hold too, and whose file lists that stage before the gate.
TWO_HOLDS = """\
net: two_holds
doc: The gate holds on ignorance; the stage "pick" also holds when m(Sp) is small.
params: {eps: 1.0e-12}
reads: {theta: m(Sp|Pa|Cy), s: m(Sp)}
places: {start: {tokens: 1}, mid: {}, hold: {outcome: hold}, Sp: {outcome: Sp}}
transitions:
  - {id: pick_Sp, stage: pick, in: [mid], out: [Sp], guard: s >= 0.3}
  - {id: pick_wait, stage: pick, in: [mid], out: [hold], guard: s < 0.3}
  - {id: gate_hold, stage: gate, in: [start], out: [hold], guard: theta >= 0.9}
  - {id: gate_pass, in: [start], out: [mid], guard: theta < 0.9}
"""


@pytest.fixture
def two_holds(tmp_path) -> Path:
    path = tmp_path / "two_holds.yaml"
    path.write_text(TWO_HOLDS, encoding="utf-8")
    return path


def _decide(capsys, *argv: str) -> str:
    assert main(["decide", *argv]) == 0
    return capsys.readouterr().out


def test_decide_names_the_stage_that_held(capsys, two_holds):
    out = _decide(capsys, "--net", str(two_holds), "--masses", '{"Pa": 1}', "--previous", "Sp")
    outcome = out.splitlines()[0]
    assert "pick holds" in outcome and "gate" not in outcome
    out = _decide(capsys, "--masses", '{"Sp|Pa|Cy": 1}')       # the shipped net's gate
    assert "(gate holds: the previous decision stays)" in out.splitlines()[0]


def test_stages_are_listed_in_the_order_the_token_meets_them(two_holds):
    import petri

    assert stages_in_net_order(petri.load(two_holds)) == ("gate", "pick")


def test_the_report_counts_holds_per_stage_and_lists_stages_in_net_order(two_holds):
    result = simulate(Pipeline(net=two_holds), t_end=1.0)
    holds = {st: sum(1 for o, s in zip(result.outcome, result.step) if o == "hold" and s == st)
             for st in ("gate", "pick")}
    assert holds["gate"] > 0 and holds["pick"] > 0          # the scenario reaches both
    text = render_report(result)
    total = sum(holds.values())
    assert (f"The net held on {total} of {result.frames} frames" in text
            and f"by stage: gate {holds['gate']}, pick {holds['pick']}" in text)
    stage_rows = re.findall(r"^\| (\w+) \| \d+ \| [\d.]+% \|$", text.split("## Stages")[1]
                            .split("## Decisions")[0], re.M)
    assert stage_rows == ["gate", "pick"]


def _configured_packages(config: dict) -> set[str]:
    """The packages ``[tool.setuptools]`` gives setuptools: a list, or ``packages.find``
    (namespace packages included, the pyproject default)."""
    packages = config.get("packages")
    if isinstance(packages, list):
        return set(packages)
    from setuptools import find_namespace_packages

    find = packages["find"]
    return set(find_namespace_packages(where=str(ROOT), include=find.get("include", ["*"]),
                                       exclude=find.get("exclude", [])))


def test_every_folder_of_the_packages_is_in_the_packages_configuration():
    """setuptools warns once per file (about 80 lines in ``make demo``) for a folder of a
    package that is not configured itself (``petri/schema``, ``nets/tests``)."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["setuptools"]
    listed = _configured_packages(config)
    folders = {".".join(p.relative_to(ROOT).parts) for top in ("dsmt", "petri", "nets", "cli")
               for p in [ROOT / top, *(ROOT / top).rglob("*")]
               if p.is_dir() and p.name != "__pycache__" and any(f.is_file() for f in p.iterdir())}
    assert folders <= listed, f"not in [tool.setuptools] packages: {sorted(folders - listed)}"
    data = config["package-data"]
    assert data["petri.schema"] == ["*.json"] and data["nets.tests"] == ["*.yaml"]


def test_bench_says_why_a_small_batch_misses_the_target():
    from cli.commands.bench import TARGET_FRAMES, format_table

    figures = {"single_us_median": 9.0, "single_us_p99": 20.0, "baseline_us_median": 9.0,
               "single_over_baseline": 1.0, "batch_frames_per_s": 1e6,
               "baseline_frames_per_s": 1e5, "batch_over_baseline": 9.79,
               "batch_peak_mib": 100.0, "batch_frames": 10_000}
    small = format_table(figures)
    assert "9.79" in small and f"the targets are for {TARGET_FRAMES:,} frames" in small
    assert "note:" not in format_table({**figures, "batch_frames": TARGET_FRAMES})


def _section(page: str, heading: str) -> str:
    text = (ROOT / "docs" / page).read_text(encoding="utf-8")
    start = text.index(heading)
    end = text.find("\n## ", start + 1)
    return text[start:end if end > 0 else None]


@pytest.mark.parametrize("command, heading", [
    ("bench", "## `bench`"), ("render", "## `render NET`"), ("simulate", "## `simulate`")])
def test_docs_cli_names_every_flag_of_the_command(command, heading):
    import importlib

    module = importlib.import_module(f"cli.commands.{command}")
    parser = argparse.ArgumentParser()
    module.add_arguments(parser)
    flags = {o for a in parser._actions for o in a.option_strings if o.startswith("--")} - {"--help"}
    section = _section("cli.md", heading)
    missing = sorted(f for f in flags if f not in section)
    assert missing == [], f"docs/cli.md {heading} misses {missing}"


def test_docs_cli_shows_the_masses_lines_of_stream_and_decide_s_viewer_flags():
    assert '"masses": {' in _section("cli.md", "## `stream`")
    decide = _section("cli.md", "## `decide`")
    assert all(flag in decide for flag in ("--viewer", "--read-arcs", "--all-subnets"))


def test_engine_tools_says_what_skeleton_returns():
    from petri.analysis import skeleton
    from petri.flatten import flatten
    from petri.loader import load
    import nets

    kind = type(skeleton(flatten(load(nets.path("sub_p1"))))).__name__
    assert f"returns a `{kind}`" in (ROOT / "docs" / "engine-tools.md").read_text(encoding="utf-8")


def test_api_md_has_a_petri_section_naming_the_engine_s_entry_points():
    section = (ROOT / "docs" / "api.md").read_text(encoding="utf-8").split("(`petri`)", 1)[1]
    for name in ("petri.load", "petri.compile", "petri.check", "petri.render_net",
                 "render_trace", "run_paths", "to_pnml", "BatchMachine", "Trace"):
        assert name in section, name
