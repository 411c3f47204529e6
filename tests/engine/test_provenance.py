"""The code digest in every run key: comments and docstrings do not enter it, code does."""

from __future__ import annotations

import pytest

from afms_cli.engine.provenance import code_text

MODULE = '''"""A module (its docstring)."""
# a comment
LIMIT = 1e-9  # a trailing comment


def bound(x):
    """Return x within LIMIT.

    Two lines, with a '#' and a non-ASCII character: µm.
    """
    label = "# kept: a string, not a comment"
    return max(x, LIMIT)


class Case:
    "A one-line docstring."
    unit = "µm"  # ü
'''


@pytest.mark.parametrize("edit", [
    lambda s: s.replace("# a comment", "# another comment, longer"),
    lambda s: s.replace("(its docstring)", "(reworded)"),
    lambda s: s.replace("Two lines", "Three lines\n    and one more"),
    lambda s: s.replace("A one-line docstring.", "Reworded."),
    lambda s: s.replace("  # ü", ""),
    lambda s: s.replace("\n\n\nclass", "\n\n\n\nclass"),
    lambda s: s.replace("return max(x, LIMIT)", "return max(x, LIMIT)   "),
], ids=["comment", "module docstring", "function docstring", "class docstring", "trailing comment", "blank line",
        "trailing spaces"])
def test_what_changes_no_result_changes_no_digest(edit):
    assert code_text(edit(MODULE)) == code_text(MODULE)


@pytest.mark.parametrize("edit", [
    lambda s: s.replace("1e-9", "1e-8"),
    lambda s: s.replace("max(x", "min(x"),
    lambda s: s.replace("# kept", "# changed"),
    lambda s: s.replace('unit = "µm"', 'unit = "um"'),
], ids=["constant", "call", "string with a hash", "non-ASCII string"])
def test_code_changes_the_digest(edit):
    assert code_text(edit(MODULE)) != code_text(MODULE)


def test_the_code_text_keeps_the_code():
    assert code_text(MODULE).splitlines() == [
        "LIMIT = 1e-9", "def bound(x):", '    label = "# kept: a string, not a comment"', "    return max(x, LIMIT)",
        "class Case:", '    unit = "µm"']
