"""Exercises graded by the renderer: a student writes one function in a file of their own,
``raster-edu exercise check NAME FILE.py`` compares it with the library's function and draws it
plugged into the renderer. The catalogue is :mod:`.catalogue`, the grading :mod:`.checker`, the
pictures :mod:`.pictures`, and a reference solution of each lives in :mod:`.solutions`."""
