"""Printing a solution: as plain JSON data, or as readable step-by-step tables.

A solution is a dict whose keys are in the order of the working. Values are numbers, vectors,
strings, nested dicts (a sub-step) or lists of dicts with the same keys (one column each, e.g.
the three vertices of a triangle).
"""

from __future__ import annotations

import json
import textwrap

import numpy as np

DECIMALS = 6


def plain(value):
    """``value`` with numpy arrays and scalars turned into lists, floats and ints (JSON-ready)."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    return value


def to_json(solution: dict) -> str:
    return json.dumps(plain(solution), indent=2)


def fmt(value) -> str:
    """A number, vector or matrix to 6 decimals; other values as text."""
    value = plain(value)
    if isinstance(value, bool) or isinstance(value, str):
        return str(value)
    if isinstance(value, (int, float)):
        # + 0.0 turns −0.0 into 0.0, so a vanishing component does not print a stray sign.
        return f"{round(value, DECIMALS) + 0.0:.{DECIMALS}f}" if isinstance(value, float) else str(value)
    if isinstance(value, list) and value and all(isinstance(row, list) for row in value):
        return "[" + ", ".join(fmt(row) for row in value) + "]"
    if isinstance(value, list):
        return "(" + ", ".join(fmt(v) for v in value) + ")"
    return str(value)


def _is_table(value) -> bool:
    return (
        isinstance(value, list)
        and len(value) > 0
        and all(isinstance(item, dict) for item in value)
        and all(item.keys() == value[0].keys() for item in value)
    )


def _rows(pairs, indent: str) -> list[str]:
    width = max((len(key) for key, _ in pairs), default=0)
    return [f"{indent}{key.ljust(width)}  {text}" for key, text in pairs]


def _table(items: list[dict], indent: str) -> list[str]:
    """Items as columns, keys as rows; the first key heads the columns."""
    keys = list(items[0])
    header_key = "label" if "label" in keys else None
    headers = [str(item[header_key]) if header_key else f"#{i + 1}" for i, item in enumerate(items)]
    body = [[fmt(item[key]) for item in items] for key in keys if key != header_key]
    names = [key for key in keys if key != header_key]
    widths = [max(len(headers[c]), *(len(row[c]) for row in body)) for c in range(len(items))]
    name_width = max(len(name) for name in names)
    lines = [indent + " " * name_width + "  " + "  ".join(h.ljust(w) for h, w in zip(headers, widths))]
    for name, row in zip(names, body):
        lines.append(
            indent + name.ljust(name_width) + "  " + "  ".join(t.ljust(w) for t, w in zip(row, widths))
        )
    return lines


def _section(data: dict, indent: str) -> list[str]:
    lines: list[str] = []
    pairs: list[tuple[str, str]] = []

    def flush() -> None:
        lines.extend(_rows(pairs, indent))
        pairs.clear()

    for key, value in data.items():
        if isinstance(value, dict):
            flush()
            lines.append(f"{indent}{key}:")
            lines.extend(_section(value, indent + "  "))
        elif _is_table(value):
            flush()
            lines.append(f"{indent}{key}:")
            lines.extend(_table(value, indent + "  "))
        elif isinstance(value, list) and value and all(isinstance(v, str) for v in value):
            flush()
            lines.append(f"{indent}{key}:")
            for text in value:
                lines.extend(
                    textwrap.wrap(text, 96, initial_indent=indent + "  - ", subsequent_indent=indent + "    ")
                )
        else:
            pairs.append((key, fmt(value)))
    flush()
    return lines


def to_text(title: str, statement: str, solution: dict) -> str:
    """The statement, then the solution's steps as aligned key/value rows and tables."""
    lines = [title, "=" * len(title), ""]
    for paragraph in statement.strip().split("\n\n"):
        lines.extend([textwrap.fill(" ".join(paragraph.split()), 96), ""])
    lines.extend(_section(solution, ""))
    return "\n".join(lines)
