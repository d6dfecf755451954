def reflect(l, n):
    # Remove the part of L along N twice: R = 2 (N·L) N − L.
    d = n[0] * l[0] + n[1] * l[1] + n[2] * l[2]
    return [2.0 * d * n[k] - l[k] for k in range(3)]
