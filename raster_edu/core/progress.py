"""Progress bars for the long computations (path tracing, radiosity's hemicubes and solvers).

They are tqdm's (``tqdm.auto``: a widget in Jupyter, text in a terminal), imported when the first
bar starts: ``tqdm.auto`` imports asyncio, ~25 ms that every ``import raster_edu`` paid for the
few commands that show a bar.
"""

from __future__ import annotations


def progress_bar(iterable=None, **options):
    """``tqdm.auto.tqdm(iterable, **options)``."""
    from tqdm.auto import tqdm

    return tqdm(iterable, **options)
