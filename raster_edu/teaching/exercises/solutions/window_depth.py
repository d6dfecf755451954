def window_depth(distance, near, far):
    # The perspective matrix gives z_clip = (f+n)/(n−f)·z + 2fn/(n−f) and w_clip = −z, with
    # z = −distance; divide, then map NDC [−1, 1] to window [0, 1].
    z_view = -distance
    z_clip = (far + near) / (near - far) * z_view + 2.0 * far * near / (near - far)
    z_ndc = z_clip / -z_view
    return 0.5 * z_ndc + 0.5
