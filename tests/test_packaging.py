"""The distribution: a plain, non-editable ``pip install .`` ships the nets, the grasp table,
the net tests and the JSON Schemas, and they are found from any directory (issue 2, item 1)."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _source_tree(folder: Path) -> Path:
    """The files git knows (tracked, or new and not ignored) copied to ``folder``, so a stale
    ``build/`` of the working tree cannot leak old files into the install; the tree itself
    outside a git checkout."""
    listed = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                            cwd=ROOT, capture_output=True)
    if listed.returncode != 0:
        return ROOT
    for name in filter(None, listed.stdout.decode().split("\0")):
        source = ROOT / name
        if source.is_file():
            (folder / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, folder / name)
    return folder


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The project installed non-editable into a folder of its own (no dependencies)."""
    target = tmp_path_factory.mktemp("site")
    build = tmp_path_factory.mktemp("build")
    source = _source_tree(tmp_path_factory.mktemp("source"))
    env = {**os.environ, "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation",
         "--target", str(target), str(source)],
        check=True, cwd=build, env=env, capture_output=True,
    )
    return target


def _run(site: Path, code: str, cwd: Path) -> str:
    env = {**os.environ, "PYTHONPATH": str(site)}
    done = subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env,
                          capture_output=True, text=True, check=True)
    return done.stdout.strip()


def test_the_shipped_nets_are_found_after_a_plain_install(installed: Path, tmp_path: Path) -> None:
    out = _run(installed, "import nets; print(nets.DIRECTORY); print(sorted(nets.names()));"
                          "print(all(p.is_file() for p in nets.test_files()));"
                          "print(nets.table('frame').is_file())", tmp_path)
    directory, names, tests_there, table_there = out.splitlines()
    assert Path(directory).is_relative_to(installed)
    assert names == "['decision', 'sub_p1', 'sub_p2', 'sub_p3']"
    assert tests_there == "True" and table_there == "True"


def test_the_installed_package_loads_the_decision_net_and_its_schema(installed: Path, tmp_path: Path) -> None:
    out = _run(installed, "import nets, petri, cli.pipeline.binder;"
                          "net = petri.load(nets.path('decision'), binder=cli.pipeline.binder.MassBinder());"
                          "print(net.name, len(net.substitutions), petri.schema_path('net').is_file())",
               tmp_path)
    assert out == "decision 3 True"
