import math


def specular(n, l, v, shininess):
    if n[0] * l[0] + n[1] * l[1] + n[2] * l[2] <= 0.0:
        return 0.0  # the light is behind the surface: no highlight
    h = [l[k] + v[k] for k in range(3)]
    length = math.sqrt(h[0] ** 2 + h[1] ** 2 + h[2] ** 2)
    n_dot_h = (n[0] * h[0] + n[1] * h[1] + n[2] * h[2]) / length
    return max(n_dot_h, 0.0) ** shininess
