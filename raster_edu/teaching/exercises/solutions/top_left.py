def is_top_left(ax, ay, bx, by):
    # Window y points up and the corners run counter-clockwise, so the inside is on the left:
    # a left edge runs downwards, a top edge runs horizontally towards −x.
    dx, dy = bx - ax, by - ay
    return dy < 0 or (dy == 0 and dx < 0)
