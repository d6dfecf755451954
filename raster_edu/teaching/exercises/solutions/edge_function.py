def edge(ax, ay, bx, by, px, py):
    # The 2D cross product (b − a) × (p − a): twice the signed area of the triangle a, b, p.
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax)
