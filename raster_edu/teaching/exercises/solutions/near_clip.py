def clip_near(a, b):
    # Signed distance to the near plane in clip space is z + w (>= 0 inside). It is linear along
    # the edge, so the crossing is where it is zero.
    da, db = a[2] + a[3], b[2] + b[3]
    t = da / (da - db)
    return [a[k] + t * (b[k] - a[k]) for k in range(4)]
