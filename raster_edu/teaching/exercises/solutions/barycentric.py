def barycentric(ax, ay, bx, by, cx, cy, px, py):
    # Each weight is the area of the sub-triangle opposite its corner over the whole area.
    def edge(x0, y0, x1, y1, x, y):
        return (x1 - x0) * (y - y0) - (y1 - y0) * (x - x0)

    area = edge(ax, ay, bx, by, cx, cy)
    return (
        edge(bx, by, cx, cy, px, py) / area,
        edge(cx, cy, ax, ay, px, py) / area,
        edge(ax, ay, bx, by, px, py) / area,
    )
