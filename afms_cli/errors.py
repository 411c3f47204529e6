"""Exceptions raised by afms's library code; only the CLI turns them into messages and exit codes."""

from __future__ import annotations

#: Exit codes of the command line (documented in the README).
EXIT_OK = 0
EXIT_SOLVER_FAILED = 1
EXIT_BAD_INPUT = 2
#: A sweep finished but some of its points failed (their errors are in its table).
EXIT_POINTS_FAILED = 3
#: Interrupted (Ctrl-C); a sweep keeps its finished chunks and resumes.
EXIT_INTERRUPTED = 130


#: Longest rendering of an input value in a message (a message never renders a huge input).
SHOWN_CHARACTERS = 60


def shorten(text: str, limit: int = 2 * SHOWN_CHARACTERS) -> str:
    """`text`, cut to `limit` characters with '...' when longer."""
    return text if len(text) <= limit else text[: limit - 3] + "..."


def shown(value) -> str:
    """repr(value) for a message, cut to SHOWN_CHARACTERS (reprlib: a huge nested input is never rendered whole)."""
    import reprlib

    limited = reprlib.Repr()
    limited.maxlevel, limited.maxlist, limited.maxtuple, limited.maxdict = 3, 6, 6, 6
    limited.maxstring = limited.maxother = limited.maxlong = SHOWN_CHARACTERS
    try:
        text = limited.repr(value)
    except Exception:  # noqa: BLE001 - a value whose repr fails is still named
        text = f"<{type(value).__name__}>"
    return shorten(text, SHOWN_CHARACTERS)


class AfmsError(Exception):
    """Base class of afms's errors."""


class CaseError(AfmsError):
    """A case file that cannot be run: unknown key, wrong unit, impossible value (exit code 2).

    Parameters
    ----------
    problems : list of str
        One line per problem, each naming the field, e.g. 'flagellum.length: must be > 0'.
    source : str, optional
        The file the case came from.
    """

    def __init__(self, problems: list[str] | str, source: str | None = None):
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        self.source = source
        super().__init__("; ".join(self.problems))

    def lines(self) -> list[str]:
        prefix = f"{self.source}: " if self.source else ""
        return [f"{prefix}{problem}" for problem in self.problems]


class SolverError(AfmsError):
    """A solver that failed or produced non-finite results (exit code 1); names the case's parameters."""
