"""``dsmt-grasp``: argument parsing, and turning every error into one line and an exit status."""
from __future__ import annotations

import argparse
import gc
import os
import re
import signal
import sys
import threading
import traceback
from collections.abc import Sequence

from cli import commands
from cli.errors import EXIT_FAILED, CliError

__all__ = ["main", "build_parser"]

PROG = "dsmt-grasp"


class _Version(argparse.Action):
    """``--version``, its number looked up only when asked (importlib.metadata is slow to load)."""

    def __call__(self, parser, namespace, values, option_string=None):
        from petri._common import tool_version  # the one lookup of the version (also in PNML)

        print(f"{parser.prog} {tool_version()}")
        parser.exit()


class _Parser(argparse.ArgumentParser):
    """argparse with exit status 2 and a one-line message for bad flags.

    A value that starts with ``-`` and a digit (``--obs -0.1,0,0``) is a value, not an
    option, so it reaches the flag's own check ("outside [0, 1]") instead of "expected one
    argument".
    """

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-\.?[0-9]")

    def error(self, message: str):  # type: ignore[override]
        # main() adds "dsmt-grasp: error:"; a sub-command names itself once ("decide: ...")
        command = self.prog[len(PROG):].strip() if self.prog.startswith(PROG) else self.prog
        raise CliError(f"{command}: {message}" if command else message)


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser of ``dsmt-grasp`` with one sub-parser per command module, or only
    ``command``'s (its module alone is imported, so a command starts without the others')."""
    parser = _Parser(
        prog=PROG,
        description="DSmT fusion of shape sensors and a Petri-net grasp decision cascade.",
        epilog="example:\n  dsmt-grasp simulate --out simulation\n  dsmt-grasp decide --obs 0.9,0.1,0.2 --obs 0.8,0.2,0.1 --json\n",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action=_Version, nargs=0, help="show the version and exit")
    parser.add_argument("--debug", action="store_true", help="show tracebacks instead of one-line errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in (command,) if command in commands.COMMANDS else commands.COMMANDS:
        try:
            module = commands.load(name)
        except ModuleNotFoundError as exc:  # a command not built yet
            if exc.name == f"cli.commands.{name.replace('-', '_')}":
                continue
            raise
        p = sub.add_parser(
            name,
            help=module.HELP,
            description=module.HELP,
            epilog=f"example:\n{module.EXAMPLE.rstrip()}\n",
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                       help="show tracebacks instead of one-line errors")
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``dsmt-grasp`` with ``argv``; returns the exit status (also used as the script's)."""
    script = argv is None
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    _guard_closed_streams()
    _SIGNALLED["count"] = 0
    previous = _on_sigterm(_terminate)
    try:
        parser = build_parser(_command(argv))
        args = parser.parse_args(argv)
        if not getattr(args, "_run", None):
            parser.print_help()
            return EXIT_FAILED
        return int(args._run(args))
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except _Terminated:  # files being written are removed on the way out (cli.atomic)
        print(f"{PROG}: terminated", file=sys.stderr)
        return 143
    except BrokenPipeError:  # the reader went away (e.g. `| head`): stop quietly
        _silence_stdout()
        return 0
    except Exception as exc:  # every error becomes one line; --debug adds the traceback
        if debug:
            traceback.print_exc()
        print(f"{PROG}: error: {_one_line(exc)}", file=sys.stderr)
        return exc.exit_status if isinstance(exc, CliError) else EXIT_FAILED
    finally:
        _on_sigterm(previous)
        if script:  # the process ends next: its last garbage collection need not walk every
            gc.freeze()  # object (numba leaves many; a third of a second)


def _command(argv: Sequence[str]) -> str | None:
    """The command ``argv`` names (its first word that is not an option), if any."""
    return next((a for a in argv if not a.startswith("-")), None)


class _Terminated(BaseException):
    """SIGTERM, raised where the program is so that ``finally`` blocks and atomic writes clean up."""


_SIGNALLED = {"count": 0}


def _terminate(signum: int, frame: object) -> None:
    """The first SIGTERM unwinds the program (temporary files are removed on the way); a
    second one while it cleans up is ignored, so no traceback interrupts the clean-up; a
    third ends the process at once (stale temporaries are swept by the next run)."""
    _SIGNALLED["count"] += 1
    if _SIGNALLED["count"] == 1:
        raise _Terminated()
    if _SIGNALLED["count"] >= 3:
        os._exit(143)


class _ClosedStream:
    """Stands for a standard stream that was closed when the program started (``>&-``):
    writing to it is a one-line error naming the stream, not an AttributeError."""

    def __init__(self, name: str) -> None:
        self.name = name

    def write(self, text: str) -> int:
        raise CliError(f"cannot write the result: standard {self.name} is closed (was the "
                       f"command run with '>&-'?); give it a file or a pipe, or use --output "
                       "FILE where the command has one")

    def flush(self) -> None:
        pass

    def fileno(self) -> int:
        raise OSError(9, f"standard {self.name} is closed")

    def isatty(self) -> bool:
        return False


def _guard_closed_streams() -> None:
    """A closed stdout gets :class:`_ClosedStream`; a closed stderr goes to /dev/null (the
    messages have nowhere to go, and must not land on stdout, where ``print(file=None)``
    would put them)."""
    if sys.stdout is None:
        sys.stdout = _ClosedStream("output")  # type: ignore[assignment]
    if sys.stderr is None:
        sys.stderr = open(os.devnull, "w", encoding="utf-8")  # noqa: SIM115 - for the process


def _on_sigterm(handler: object) -> object:
    """Install ``handler`` for SIGTERM (main thread only); returns the previous one."""
    if handler is None or threading.current_thread() is not threading.main_thread():
        return None
    try:
        return signal.signal(signal.SIGTERM, handler)  # type: ignore[arg-type]
    except (ValueError, OSError):  # pragma: no cover - not allowed here
        return None


def _silence_stdout() -> None:
    """Point stdout at /dev/null so the interpreter's final flush does not complain."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # pragma: no cover
        pass


#: A message quotes at most this many characters of one word (a value, a line).
_WORD_CHARS = 80
#: A word with a ``/`` up to this long is a path (``file:line:col:`` too): it is the "where"
#: of the message, so it is kept whole, however deep the folder.
_PATH_CHARS = 4096
_LONG_WORD = re.compile(r"\S{%d,}" % (_WORD_CHARS + 1))


def _cut(word: str) -> str:
    if "/" in word and len(word) <= _PATH_CHARS:
        return word
    return f"{word[:40]}... ({len(word)} characters)"


def _one_line(exc: BaseException) -> str:
    """The message of ``exc`` on one line; a word longer than :data:`_WORD_CHARS` (an input
    echoed whole) is cut to its start and length, so no message repeats a file or a value;
    a path is kept whole.

    >>> _one_line(ValueError("x" * 100 + " in /" + "d" * 90 + "/net.yaml")).endswith("d/net.yaml")
    True
    >>> _one_line(ValueError("x" * 100))
    'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx... (100 characters)'
    """
    text = " ".join((str(exc) or type(exc).__name__).split())
    return _LONG_WORD.sub(lambda m: _cut(m.group()), text)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
