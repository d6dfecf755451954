"""Reference solutions of the exercises, one file each, written as a student would: plain Python
with the exact signature the exercise asks for. ``raster-edu exercise check NAME`` grades a
student's file against the library; these files pass it (tests/test_exercises.py)."""
