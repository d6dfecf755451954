"""One line on stderr when Numba starts compiling, wherever the renderer runs.

The first render of a source version compiles the kernels for about half a minute (they are then
cached, :mod:`raster_edu.core.jit_cache`). Without a word, a notebook's first cell or a script
looks hung; the command line, a script and Jupyter all get this notice, once per process. Numba
reports no compile when it loads a kernel from its cache, so a warm start stays silent.
"""

from __future__ import annotations

import sys

from numba.core import event

MESSAGE = "raster_edu: compiling the kernels (about 30 s the first time; they are cached)"


class CompileNotice(event.Listener):
    """Prints :data:`MESSAGE` at the first compile it hears of, then stays quiet."""

    def __init__(self) -> None:
        super().__init__()
        self.said = False

    def on_start(self, _event) -> None:
        if not self.said:
            self.said = True
            print(MESSAGE, file=sys.stderr, flush=True)

    def on_end(self, _event) -> None:
        pass


def install() -> CompileNotice:
    """Listen for Numba's compile events for the rest of the process; returns the listener."""
    notice = CompileNotice()
    event.register("numba:compile", notice)
    return notice
