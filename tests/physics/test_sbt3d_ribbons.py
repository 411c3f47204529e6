"""The slender-body line with a rectangular section's equivalent radii against a 3D surface computation of
the same rigid ribbon (physics.surface3d, regularized Stokeslets on the surface, extrapolated in the
spacing): the Sec 4.2 sections, 12 x 40 and 20 x 20 um, L = 200 um, mu = 1.

The surface values here come from spacings 6 (20/3) and 4 um (first-order Richardson), within 0.3 % of
benchmarks/ribbons3d.py's finer extrapolation (698.7, 1004.4, 6.685e6 and 633.0, 868.7, 5.436e6,
estimated errors 0.2-0.45 %). The line's deviations from them are a property of the model (REPRODUCTION.md,
issue #17): against the finer values -8.0 / +1.8 / +5.8 % (12 x 40: along, across in the plane, rotation
about the normal to the plane) and -4.9 / +0.3 / -0.5 % (20 x 20); against these coarse ones -7.9 / +2.1 /
+6.4 % and -5.2 / +0.4 / -0.6 %. The bounds add about 1 % to those.
"""

from __future__ import annotations

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from afms_cli.physics import sbt3d, sections, surface3d

LENGTH = 200.0
#: (W_y, W_z) -> bounds on |line / surface - 1| along x, across y, rotation about z.
BOUNDS = {(12.0, 40.0): (0.09, 0.03, 0.075), (20.0, 20.0): (0.06, 0.015, 0.015)}
#: Surface spacings, um: whole numbers of cells on the sides where they can be (scatter otherwise, 1-2 %).
SPACINGS = {(12.0, 40.0): (6.0, 4.0), (20.0, 20.0): (20.0 / 3.0, 4.0)}


def line_resistance(width: float, depth: float, bars: int = 80):
    a_t, a_n, a_z = sections.equivalent_radii(width, depth)
    nodes = np.zeros((bars + 1, 3))
    nodes[:, 0] = np.linspace(-LENGTH / 2, LENGTH / 2, bars + 1)
    ones = np.ones(bars)
    M, centres, _ = sbt3d.line_mobility(nodes, a_t * ones, a_n * ones, a_z * ones, 4)
    R = sbt3d.resistance_from_mobility(M, 3 * bars)
    U = np.zeros((3 * bars, 3))
    U[0::3, 0] = 1.0
    U[1::3, 1] = 1.0
    U[1::3, 2] = centres[:, 0]
    U[2::3, 2] = 1.0
    F = U.T @ R @ U
    return np.array([F[0, 0], F[1, 1], F[2, 2]])


def surface_resistance(width: float, depth: float, spacings=(6.0, 4.0)):
    values = []
    with threadpool_limits(limits=1, user_api="blas"):
        for h in spacings:
            points, weights = surface3d.box_points(LENGTH, width, depth, h)
            R = surface3d.resistance_matrix(points, weights, h).matrix
            values.append([R[0, 0], R[1, 1], R[5, 5]])
    return surface3d.extrapolate(np.array(values), np.array(spacings), order=1.0)


@pytest.mark.parametrize("section", sorted(BOUNDS))
def test_line_with_equivalent_radii_against_the_surface_computation(section):
    ours = line_resistance(*section)
    reference = surface_resistance(*section, SPACINGS[section])
    deviation = ours / reference - 1.0
    assert np.all(np.abs(deviation) < BOUNDS[section]), deviation
