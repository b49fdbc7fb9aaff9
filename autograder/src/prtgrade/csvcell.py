"""Text cells of the CSV files an instructor opens in a spreadsheet (summary.csv, the Canvas and
Moodle exports, similarity.csv), made inert.

A spreadsheet reads a cell that starts with `=`, `+`, `-` or `@` (or a tab or carriage return
before one) as a formula: a student whose Gradescope name or upload file name was
`=HYPERLINK("http://…", "grade")` or `=cmd|' /C calc'!A0` put a live formula in the
instructor's gradebook ("CSV injection", OWASP). Such a cell gets a leading apostrophe, which
spreadsheets show as text and do not evaluate. Only text goes through here: the numbers we
format ourselves (scores, a negative late penalty) stay numbers.
"""
from __future__ import annotations

_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def text_cell(value: object) -> str:
    """str(value), with an apostrophe before it when a spreadsheet would read a formula."""
    s = "" if value is None else str(value)
    return "'" + s if s.startswith(_FORMULA_START) else s
