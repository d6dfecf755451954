"""Deliberate mistakes, for lesson 11: the renderer can be told to get one thing wrong.

``render(scene, mistakes=("no_divide_by_w",))`` draws the scene with that classic bug switched
on, so a student sees what it does instead of reading about it. The default (no mistakes) path
is untouched; each switch changes one step, in the module where that step lives:

=========================  ==========================================================  ============
name                       what goes wrong                                              where
=========================  ==========================================================  ============
``unnormalized_normals``   normals keep the length the normal matrix gives them          render.py
                           (a scaled mesh makes them longer or shorter than 1, so N·L
                           is too big or too small; Phong's renormalisation repairs it,
                           Gouraud's does not)
``no_clamp``               the terms are added without clamping the sum to [0, 1], so    render.py
                           the frame holds values above 1 (an 8-bit store without
                           saturation would wrap them round to dark)
``depth_cleared_to_near``  the depth buffer starts at 0 (the near plane) instead of 1:   rasterize.py
                           no fragment is nearer, the LESS test rejects everything
``no_divide_by_w``         window x and y skip the perspective divide: no               rasterize.py
                           foreshortening, and the object is drawn far too large
=========================  ==========================================================  ============
"""

from __future__ import annotations

from raster_edu.core.errors import SceneError

MISTAKES = ("unnormalized_normals", "no_clamp", "depth_cleared_to_near", "no_divide_by_w")


def check_mistakes(mistakes) -> frozenset:
    """The set of mistake names, each checked against :data:`MISTAKES`."""
    if isinstance(mistakes, str):
        mistakes = (mistakes,)
    if not isinstance(mistakes, (list, tuple, set, frozenset)) or not all(
        isinstance(m, str) for m in mistakes
    ):
        raise SceneError(f"render.mistakes: {mistakes!r} must be a list of names from {', '.join(MISTAKES)}")
    chosen = frozenset(mistakes)
    unknown = sorted(chosen - set(MISTAKES))
    if unknown:
        raise SceneError(f"render.mistakes: {', '.join(unknown)} not one of {', '.join(MISTAKES)}")
    return chosen
