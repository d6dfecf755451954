def fresnel(cos_theta, f0):
    c = min(max(cos_theta, 0.0), 1.0)  # a grazing or back-facing direction reflects like 90°
    return f0 + (1.0 - f0) * (1.0 - c) ** 5
