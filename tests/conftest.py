"""Shared test set-up: a headless matplotlib backend and small scenes."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
