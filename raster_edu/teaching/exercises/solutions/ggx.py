import math


def ggx(n_dot_h, alpha):
    if n_dot_h <= 0.0:
        return 0.0  # facets facing away from the normal's side are not counted
    a2 = alpha * alpha
    t = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0
    return a2 / (math.pi * t * t)
