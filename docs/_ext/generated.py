"""Helpers the page generators share: the repository's folders and a write that keeps mtimes.

Sphinx rebuilds a page whose source file changed; writing a generated file only when its bytes
differ keeps an incremental build incremental.
"""

from __future__ import annotations

from pathlib import Path

DOCS = Path(__file__).resolve().parent.parent
REPOSITORY = DOCS.parent


def write_if_changed(path: Path, content: str | bytes) -> None:
    """Write ``content`` to ``path`` (making its folder) unless the file already holds it."""
    data = content.encode("utf-8") if isinstance(content, str) else content
    if path.exists() and path.read_bytes() == data:
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)


def heading(text: str, underline: str = "=") -> str:
    """An reStructuredText section title."""
    return f"{text}\n{underline * len(text)}\n"
