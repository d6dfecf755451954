def interpolate(b0, b1, b2, w0, w1, w2, f0, f1, f2):
    # f/w and 1/w are affine in screen space; f itself is not. Interpolate both, then divide.
    over_w = b0 * f0 / w0 + b1 * f1 / w1 + b2 * f2 / w2
    one_over_w = b0 / w0 + b1 / w1 + b2 / w2
    return over_w / one_over_w
