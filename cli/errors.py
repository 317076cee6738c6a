"""The application's exception base class and the exit statuses of SPEC section 7."""
from __future__ import annotations

from dsmt.errors import excerpt   # one way to quote an input in a message, for every package

__all__ = ["CliError", "UsageError", "EXIT_OK", "EXIT_PARTIAL", "EXIT_FAILED", "excerpt"]

EXIT_OK = 0        # done
EXIT_PARTIAL = 1   # done, but some rows were bad, a check found problems, or a net test failed
EXIT_FAILED = 2    # nothing done: bad flags, unreadable or invalid input, invalid net


class CliError(ValueError):
    """An error the command line reports as one line, with an exit status (default 2).

    A ``ValueError`` (issue 14 item 9): what the application refuses is a bad value given to
    it, so callers of the Python API catch it with the package errors of ``dsmt`` and ``petri``.
    """

    def __init__(self, message: str, exit_status: int = EXIT_FAILED) -> None:
        super().__init__(message)
        self.exit_status = exit_status


class UsageError(CliError):
    """Bad flags or flag values."""
