"""Progress reporting: the silent callback, and the one tqdm bar every command uses on stderr."""

from __future__ import annotations

import sys
from typing import Callable, Iterable

#: A progress callback: receives one message (a line for stderr).
Progress = Callable[[str], None]


def quiet(message: str) -> None:
    """A progress callback that says nothing."""
    return None


def progress_bar(items: Iterable | None = None, *, what: str, unit: str, total: int | None = None,
                 initial: int = 0, enabled: bool = True):
    """A tqdm bar on stderr (done, rate, time left), drawn only when stderr is a terminal.

    Parameters
    ----------
    items : iterable, optional
        Iterated through the bar; without it, call `update(n)` and `close()` on the returned bar.
    what : str
        The bar's label ('afms beam1d', 'afms sweep').
    unit : str
        What is counted ('point').
    total, initial : int, optional
        For a bar without items: how many in all, and how many were done before.
    enabled : bool
        False returns `items` themselves (or a bar that draws nothing).
    """
    from tqdm import tqdm

    if items is not None and not enabled:
        return items
    return tqdm(items, desc=what, unit=unit, total=total, initial=initial, file=sys.stderr,
                disable=None if enabled else True, leave=False, dynamic_ncols=True)
