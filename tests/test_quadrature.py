"""The Gauss-Legendre rule behind the Gaussian facets' normalisation (raster_edu.shade.microfacet)."""

import numpy as np
import pytest

from raster_edu.shade.microfacet import FACET_ANGLES, FACET_WEIGHTS, gauss_legendre


@pytest.mark.parametrize("count", [1, 2, 3, 4, 7, 64, 511, 512])
def test_the_rule_is_numpys(count):
    nodes, weights = gauss_legendre(count)
    expected_nodes, expected_weights = np.polynomial.legendre.leggauss(count)
    assert np.abs(nodes - expected_nodes).max() <= 4e-16
    # The ends' weights are tiny and both computations lose a few digits there.
    assert np.allclose(weights, expected_weights, rtol=1e-9, atol=0)
    assert np.all(np.diff(nodes) > 0) and np.array_equal(nodes, -nodes[::-1])


@pytest.mark.parametrize("count", [3, 8, 40])
def test_the_rule_integrates_polynomials_up_to_degree_2n_minus_1_exactly(count):
    nodes, weights = gauss_legendre(count)
    for degree in range(2 * count):
        exact = 0.0 if degree % 2 else 2.0 / (degree + 1)
        assert weights @ nodes**degree == pytest.approx(exact, abs=1e-13)


def test_the_facet_rule_integrates_the_hemisphere_cosine():
    # 2π ∫ cos α sin α dα over [0, π/2] is π: the facet weights carry 2π · cos α sin α.
    assert FACET_WEIGHTS.sum() == pytest.approx(np.pi, rel=1e-13)
    assert FACET_ANGLES.min() > 0.0 and FACET_ANGLES.max() < np.pi / 2
