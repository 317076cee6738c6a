"""Outputs never clobber what stands at the path (issue 14, item 1).

A regular file is replaced atomically, keeping its mode and owner; a symlink is followed to its
target and stays a link; a hard-linked file is written into, so the links hold; FIFOs and
devices are written straight into, never replaced; an output that is the input is refused.
Everything here runs in a temporary folder; devices only in a private mount namespace
(``unshare -m`` with a tmpfs over a scratch folder), never against the machine's /dev.
"""
from __future__ import annotations

import io
import os
import shutil
import stat
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from cli import atomic
from cli.atomic import atomic_folder, atomic_open, atomic_path, atomic_write_text, sweep_stale
from cli.main import main

LINE = b'{"t": 0, "observers": [[0.9, 0.1, 0.2], [0.8, 0.2, 0.1]]}\n'
ROOT = os.geteuid() == 0


def run(argv, monkeypatch, capsys=None, stdin: bytes = b"") -> int:
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(stdin), encoding="utf-8"))
    return main([str(a) for a in argv])


def temporaries(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.rglob(f"*{atomic.TEMP_TAG}*"))


# --- symlinks ------------------------------------------------------------------------------

def test_a_symlink_output_stays_a_link_and_its_target_gets_the_data(tmp_path):
    real = tmp_path / "data" / "out.txt"
    real.parent.mkdir()
    real.write_text("old\n")
    link = tmp_path / "link.txt"
    link.symlink_to(real)
    atomic_write_text(link, "new\n")
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert real.read_text() == "new\n" and temporaries(tmp_path) == []


def test_a_chain_of_relative_symlinks_is_followed_to_the_end(tmp_path):
    (tmp_path / "real.txt").write_text("old")
    (tmp_path / "b").symlink_to("real.txt")
    (tmp_path / "a").symlink_to("b")
    atomic_write_text(tmp_path / "a", "new")
    assert (tmp_path / "a").is_symlink() and (tmp_path / "b").is_symlink()
    assert (tmp_path / "real.txt").read_text() == "new"


def test_a_dangling_symlink_creates_its_target(tmp_path):
    (tmp_path / "link").symlink_to("made.txt")
    atomic_write_text(tmp_path / "link", "x")
    assert (tmp_path / "link").is_symlink() and (tmp_path / "made.txt").read_text() == "x"


def test_export_through_a_symlink_keeps_the_link(tmp_path, monkeypatch):
    real = tmp_path / "real.pnml"
    real.write_text("old")
    (tmp_path / "net.pnml").symlink_to(real)
    assert run(["export", "decision", "--pnml", tmp_path / "net.pnml"], monkeypatch) == 0
    assert (tmp_path / "net.pnml").is_symlink() and real.read_text().startswith("<?xml")


# --- modes, owners, hard links ---------------------------------------------------------------

@pytest.mark.parametrize("mode", [0o600, 0o640, 0o755])
def test_a_replaced_file_keeps_its_mode(tmp_path, mode):
    target = tmp_path / "secret.txt"
    target.write_text("old")
    target.chmod(mode)
    atomic_write_text(target, "new")
    assert stat.S_IMODE(target.stat().st_mode) == mode and target.read_text() == "new"


def test_a_new_file_gets_the_usual_permissions(tmp_path):
    atomic_write_text(tmp_path / "new.txt", "x")
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE((tmp_path / "new.txt").stat().st_mode) == 0o666 & ~mask


@pytest.mark.skipif(not ROOT, reason="changing a file's owner needs root")
def test_a_replaced_file_keeps_its_owner(tmp_path):
    target = tmp_path / "theirs.txt"
    target.write_text("old")
    os.chown(target, 65534, 65534)
    atomic_write_text(target, "new")
    st = target.stat()
    assert (st.st_uid, st.st_gid) == (65534, 65534) and target.read_text() == "new"


def test_hard_links_are_kept_by_writing_into_the_file(tmp_path):
    first = tmp_path / "a.txt"
    first.write_text("old")
    second = tmp_path / "b.txt"
    os.link(first, second)
    inode = first.stat().st_ino
    atomic_write_text(second, "new")
    assert first.stat().st_ino == second.stat().st_ino == inode
    assert first.stat().st_nlink == 2 and first.read_text() == "new"
    assert temporaries(tmp_path) == []


def test_an_interrupted_write_to_a_hard_linked_file_leaves_it_whole(tmp_path):
    first = tmp_path / "a.txt"
    first.write_text("old")
    os.link(first, tmp_path / "b.txt")
    with pytest.raises(KeyboardInterrupt):
        with atomic_open(first) as f:
            f.write("half")
            raise KeyboardInterrupt
    assert first.read_text() == "old" and (tmp_path / "b.txt").read_text() == "old"
    assert temporaries(tmp_path) == []


def test_a_read_only_file_is_refused_or_written_as_the_kernel_allows(tmp_path, monkeypatch, capsys):
    """Who may write decides, as for ``echo > FILE``: others are refused (the rename would
    have replaced the file anyway), root writes into it; the mode stays 0444 either way."""
    (tmp_path / "in.jsonl").write_bytes(LINE)
    target = tmp_path / "out.jsonl"
    target.write_text("keep")
    target.chmod(0o444)
    status = run(["decide", "--input", tmp_path / "in.jsonl", "--output", target], monkeypatch)
    if ROOT:
        assert status == 0 and target.read_text().startswith('{"line": 1')
    else:
        assert status == 2 and "read-only" in capsys.readouterr().err
        assert target.read_text() == "keep"
    assert stat.S_IMODE(target.stat().st_mode) == 0o444


# --- FIFOs and per-process names ----------------------------------------------------------

def _read_fifo(path: Path, got: list[bytes]) -> threading.Thread:
    def reader():
        with open(path, "rb") as f:
            got.append(f.read())
    thread = threading.Thread(target=reader, daemon=True)
    thread.start()
    return thread


@pytest.mark.parametrize("writer", ["open", "path"])
def test_a_fifo_is_written_into_and_stays_a_fifo(tmp_path, writer):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got: list[bytes] = []
    thread = _read_fifo(fifo, got)
    if writer == "open":
        with atomic_open(fifo, "wb") as f:
            f.write(b"through the pipe\n")
    else:
        with atomic_path(fifo) as tmp:
            tmp.write_bytes(b"through the pipe\n")
    thread.join(10)
    assert got == [b"through the pipe\n"]
    assert stat.S_ISFIFO(os.stat(fifo).st_mode) and temporaries(tmp_path) == []


def test_decide_output_into_a_fifo_reaches_the_reader(tmp_path, monkeypatch):
    (tmp_path / "in.jsonl").write_bytes(LINE * 3)
    fifo = tmp_path / "out.jsonl"
    os.mkfifo(fifo)
    got: list[bytes] = []
    thread = _read_fifo(fifo, got)
    assert run(["decide", "--input", tmp_path / "in.jsonl", "--output", fifo], monkeypatch) == 0
    thread.join(10)
    assert len(got[0].splitlines()) == 3 and stat.S_ISFIFO(os.stat(fifo).st_mode)


SCRIPT = ("import sys; from cli.atomic import atomic_write_text; "
          "atomic_write_text(sys.argv[1], 'written\\n')")


def test_a_link_to_the_process_stdout_pipe_writes_into_the_pipe(tmp_path):
    link = tmp_path / "stdout"
    link.symlink_to("/proc/self/fd/1")
    done = subprocess.run([sys.executable, "-c", SCRIPT, str(link)], capture_output=True,
                          timeout=60, cwd=Path(__file__).parents[2])
    assert done.returncode == 0, done.stderr
    assert done.stdout == b"written\n" and link.is_symlink()


def test_a_link_to_the_process_stdout_file_writes_into_that_file(tmp_path):
    link = tmp_path / "stdout"
    link.symlink_to("/proc/self/fd/1")
    log = tmp_path / "log.txt"
    with open(log, "wb") as out:
        done = subprocess.run([sys.executable, "-c", SCRIPT, str(link)], stdout=out,
                              stderr=subprocess.PIPE, timeout=60, cwd=Path(__file__).parents[2])
    assert done.returncode == 0, done.stderr
    assert log.read_bytes() == b"written\n" and temporaries(tmp_path) == []


# --- devices, in a private mount namespace --------------------------------------------------

DEVICE_SCRIPT = r"""
import os, stat, sys
from cli.main import main
scratch = sys.argv[1]
for name, major_minor in (("null", (1, 3)), ("full", (1, 7))):
    os.mknod(os.path.join(scratch, name), 0o666 | stat.S_IFCHR, os.makedev(*major_minor))
null, full = os.path.join(scratch, "null"), os.path.join(scratch, "full")
status = [main(["export", "decision", "--pnml", null]),
          main(["decide", "--input", sys.argv[2], "--output", null]),
          main(["export", "decision", "--pnml", full])]
kinds = [stat.S_ISCHR(os.stat(p).st_mode) for p in (null, full)]
print(status, kinds, sorted(os.listdir(scratch)))
"""


def _private_mounts() -> bool:
    if not ROOT or not shutil.which("unshare"):
        return False
    probe = subprocess.run(["unshare", "-m", "true"], capture_output=True)
    return probe.returncode == 0


@pytest.mark.skipif(not _private_mounts(), reason="needs root and unshare -m (a private mount namespace)")
def test_devices_are_written_into_never_replaced(tmp_path):
    scratch = tmp_path / "dev"
    scratch.mkdir()
    (tmp_path / "in.jsonl").write_bytes(LINE * 2)
    (tmp_path / "devices.py").write_text(DEVICE_SCRIPT)
    command = (f"mount -t tmpfs -o size=1m,mode=0755 scratch {scratch} && exec {sys.executable} "
               f"{tmp_path / 'devices.py'} {scratch} {tmp_path / 'in.jsonl'}")
    done = subprocess.run(["unshare", "-m", "--propagation", "private", "sh", "-c", command],
                          capture_output=True, text=True, timeout=120,
                          cwd=Path(__file__).parents[2])
    assert done.returncode == 0, done.stderr
    # /dev/null takes everything, /dev/full refuses with "no space" (exit 2); both stay devices
    assert done.stdout.strip() == "[0, 0, 2] [True, True] ['full', 'null']", done.stdout
    assert "No space left on device" in done.stderr


# --- names that are not files -------------------------------------------------------------

def test_an_empty_output_name_is_refused_with_a_reason(tmp_path, monkeypatch, capsys):
    (tmp_path / "in.jsonl").write_bytes(LINE)
    monkeypatch.chdir(tmp_path)
    assert run(["decide", "--input", "in.jsonl", "--output", ""], monkeypatch) == 2
    err = capsys.readouterr().err
    assert "empty file name" in err and "busy" not in err
    assert temporaries(tmp_path) == []


def test_a_folder_as_output_is_refused(tmp_path, monkeypatch, capsys):
    (tmp_path / "in.jsonl").write_bytes(LINE)
    (tmp_path / "dir").mkdir()
    assert run(["decide", "--input", tmp_path / "in.jsonl", "--output", tmp_path / "dir"], monkeypatch) == 2
    assert "is a folder" in capsys.readouterr().err and (tmp_path / "dir").is_dir()


# --- an output that is the input ------------------------------------------------------------

@pytest.mark.parametrize("how", ["same", "symlink", "hardlink", "dotted"])
def test_an_output_that_is_the_input_is_refused(tmp_path, monkeypatch, capsys, how):
    source = tmp_path / "frames.jsonl"
    source.write_bytes(LINE * 2)
    output = {"same": source, "dotted": tmp_path / "." / "frames.jsonl",
              "symlink": tmp_path / "link.jsonl", "hardlink": tmp_path / "hard.jsonl"}[how]
    if how == "symlink":
        output.symlink_to(source)
    elif how == "hardlink":
        os.link(source, output)
    assert run(["decide", "--input", source, "--output", output], monkeypatch) == 2
    assert "is the same file as --input" in capsys.readouterr().err
    assert source.read_bytes() == LINE * 2


def test_export_refuses_to_write_over_its_net(tmp_path, monkeypatch, capsys):
    net = tmp_path / "net.yaml"
    shutil.copy(Path(__file__).parents[2] / "nets" / "decision.yaml", net)
    before = net.read_bytes()
    assert run(["export", net, "--pnml", net], monkeypatch) == 2
    assert "same file as NET" in capsys.readouterr().err and net.read_bytes() == before


# --- killed processes' temporary files -------------------------------------------------------

def _dead_pid() -> int:
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def test_stale_temporaries_of_dead_processes_are_swept(tmp_path):
    dead, alive = _dead_pid(), os.getppid()
    old = time.time() - 2 * atomic.STALE_AFTER
    names = {"stale": f".out.csv.{atomic.TEMP_TAG}-{dead}-abc123.tmp.csv",
             "young": f".out.csv.{atomic.TEMP_TAG}-{dead}-def456.tmp.csv",
             "alive": f".out.csv.{atomic.TEMP_TAG}-{alive}-ghi789.tmp.csv",
             "other": ".out.csv.x1y2.tmp.csv"}
    for key, name in names.items():
        (tmp_path / name).write_bytes(b"x" * 1000)
        if key != "young":
            os.utime(tmp_path / name, (old, old))
    (tmp_path / f".sim.{atomic.TEMP_TAG}-{dead}-zz.tmp").mkdir()
    os.utime(tmp_path / f".sim.{atomic.TEMP_TAG}-{dead}-zz.tmp", (old, old))
    atomic_write_text(tmp_path / "out.csv", "t\n")
    left = sorted(p.name for p in tmp_path.iterdir())
    assert left == sorted([names["young"], names["alive"], names["other"], "out.csv"])


def test_a_kill_9_midway_leaves_a_temporary_that_a_later_write_sweeps(tmp_path):
    target = tmp_path / "big.txt"
    script = ("import sys, time; from cli.atomic import atomic_open\n"
              "with atomic_open(sys.argv[1]) as f:\n"
              "    f.write('x' * 100000); f.flush(); print('writing', flush=True); time.sleep(60)\n")
    child = subprocess.Popen([sys.executable, "-c", script, str(target)], stdout=subprocess.PIPE,
                             cwd=Path(__file__).parents[2])
    assert child.stdout.readline() == b"writing\n"
    child.kill()
    child.wait()
    child.stdout.close()
    left = temporaries(tmp_path)
    assert len(left) == 1 and f"-{child.pid}-" in left[0] and not target.exists()
    old = time.time() - 2 * atomic.STALE_AFTER
    os.utime(tmp_path / left[0], (old, old))
    assert sweep_stale(tmp_path) == [tmp_path / left[0]] and temporaries(tmp_path) == []


# --- a folder of outputs (simulate --out) -----------------------------------------------------

def test_an_interrupted_folder_run_leaves_the_old_files_unmixed(tmp_path):
    out = tmp_path / "sim"
    out.mkdir()
    (out / "timeline.csv").write_text("old timeline")
    (out / "report.md").write_text("old report")
    with pytest.raises(KeyboardInterrupt):
        with atomic_folder(out) as staging:
            (staging / "timeline.csv").write_text("new timeline")
            raise KeyboardInterrupt   # before report.md
    assert (out / "timeline.csv").read_text() == "old timeline"
    assert (out / "report.md").read_text() == "old report" and temporaries(tmp_path) == []


def test_a_finished_folder_run_replaces_its_files_and_keeps_the_others(tmp_path):
    out = tmp_path / "sim"
    out.mkdir()
    (out / "timeline.csv").write_text("old")
    (out / "notes.txt").write_text("mine")
    with atomic_folder(out) as staging:
        (staging / "timeline.csv").write_text("new")
        (staging / "report.md").write_text("new")
    assert {p.name: p.read_text() for p in out.iterdir()} == {
        "timeline.csv": "new", "report.md": "new", "notes.txt": "mine"}
    assert temporaries(tmp_path) == []


def test_simulate_interrupted_before_its_report_leaves_the_old_run(tmp_path, monkeypatch):
    import cli.report.summary

    out = tmp_path / "sim"
    out.mkdir()
    (out / "timeline.csv").write_text("old timeline")
    (out / "report.md").write_text("old report")

    def killed(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli.report.summary, "write_report", killed)
    status = run(["simulate", "--t-end", "0.05", "--no-plots", "--out", out], monkeypatch)
    assert status == 130
    assert (out / "timeline.csv").read_text() == "old timeline"
    assert (out / "report.md").read_text() == "old report" and temporaries(tmp_path) == []
