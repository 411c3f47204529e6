"""Reference: 3D Stokes resistance of straight rigid ribbons (rectangular bars) by regularized Stokeslets on
their surface (afms_cli.physics.surface3d), the numbers a slender-body / resistive-force model is tested
against, and the "equivalent diameter" that makes classical resistive-force theory (RFT) agree with them.

Bodies: bars L x W_y x W_z (length along x, W_y in the swimming plane x-y, W_z across it), centred at the
origin, mu = 1 and lengths in um, so drags are in mu um (F / U) and mu um^3 (T / Omega). Motions:
translation along the axis (x), across in the plane (y), across out of the plane (z), and rotation about
z through the centre (the in-plane rotation).

Discretisation: cell-centred face grids (surface3d.box_points) at four or five spacings h chosen so that
every side is a whole number of cells (12 x 40: h = 6, 4, 3, 2; 20 x 20: h = 20/3, 4, 10/3, 2, 5/3), blob
eps = 0.5 h (surface3d.BLOB_RATIO). Extrapolation to h -> 0 (surface3d.extrapolate):

- R2: first-order Richardson of the pairs (h_i, h_i+2), spacing ratio 2 (error c1 h removed);
- R3: the successive triples (h_i, h_i+1, h_i+2), fitting c1 h + c2 h^2.

The quoted value is the finest R3. Its estimated error is the larger of the change from the previous R3
(the change between the last two extrapolations) and its difference from the finest R2 (the spread of the
two extrapolations at the finest spacings). The same settings (spacings 6, 4, 3, 2 um, blob, extrapolations,
estimate) are first run on prolate spheroids a = 100 um, b = 10 and 5 um (aspect ratios 10 and 20) against
their closed forms (tests/physics/exact3d.py), printing the actual and the estimated errors.

RFT per length: c_par = 2 pi mu / (ln(2L/d) - 1/2), c_perp = 4 pi mu / (ln(2L/d) + 1/2); along
F = c_par L U, across F = c_perp L U, rotation T = c_perp L^3 / 12 Omega; d_eq solves each for d
(scipy.optimize.brentq), with the range of d that the drag's estimated error allows; also printed are d_eq
over the equal-area diameter d_A = 2 sqrt(W_y W_z / pi) and RFT's drag with d = d_A over the surface drag.

Cost: the largest solve (12 x 40 at h = 2 um, 5440 points, 16320 unknowns) holds a 2.1 GB matrix; the
Cholesky factorisation under a minute on one core; the largest of all (20 x 20 at h = 5/3 um, 6048 points)
2.6 GB and about a minute. One BLAS thread throughout.
Run: python benchmarks/ribbons3d.py  (2-3 minutes; --quick for a coarse check in seconds)
"""

from __future__ import annotations

import argparse
import math
import resource
import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _machine import machine

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from threadpoolctl import threadpool_limits

from afms_cli.physics import surface3d as S
from tests.physics.exact3d import (
    spheroid_axial_drag,
    spheroid_rotational_drag,
    spheroid_transverse_drag,
)

#: Ribbon length (um).
LENGTH = 200.0
#: Sections W_y x W_z (um) and their spacings (um): every side a whole number of cells, pairs h_i, h_i+2 in
#: ratio 2.
RIBBONS = {(12.0, 40.0): [6.0, 4.0, 3.0, 2.0], (20.0, 20.0): [20.0 / 3.0, 4.0, 10.0 / 3.0, 2.0, 5.0 / 3.0]}
#: Prolate spheroids (a, b) in um that validate the settings, run at the spacings below.
SPHEROIDS = [(100.0, 10.0), (100.0, 5.0)]
SPHEROID_SPACINGS = [6.0, 4.0, 3.0, 2.0]
#: --quick: spacings twice as coarse (a smoke test of the script, not a result).
QUICK = 2.0

MOTIONS = ["along x", "across y", "across z", "rotation z"]


def solve(points, weights, h):
    """The resistance matrix and the solve's wall time (s)."""
    started = time.perf_counter()
    R = S.resistance_matrix(points, weights, h)
    return R, time.perf_counter() - started


def extrapolations(values, spacings):
    """R2 of the pairs (h_i, h_i+2) and R3 of the triples (h_i .. h_i+2), each a list of (label, value)."""
    values = np.asarray(values)
    r2 = [(f"R2 ({spacings[i]:.3g}, {spacings[i + 2]:.3g})",
           S.extrapolate(values[[i, i + 2]], [spacings[i], spacings[i + 2]])) for i in range(len(spacings) - 2)]
    r3 = [(f"R3 ({spacings[i]:.3g}, {spacings[i + 1]:.3g}, {spacings[i + 2]:.3g})",
           S.extrapolate(values[i:i + 3], spacings[i:i + 3])) for i in range(len(spacings) - 2)]
    return r2, r3


def quoted(r2, r3):
    """The finest R3 and its estimated error: max(|change from the previous R3|, |finest R3 - finest R2|)."""
    value = r3[-1][1]
    return value, np.maximum(np.abs(value - r3[-2][1]), np.abs(value - r2[-1][1]))


def header(columns, unit_note):
    print(f"{'h um':>7} {'points':>6} {'unknowns':>8} {'matrix GB':>9} {'solve s':>8} "
          + " ".join(f"{c:>14}" for c in columns) + f"   {unit_note}")


def row(h, n, seconds, values):
    print(f"{h:7.3f} {n:6d} {3 * n:8d} {72.0 * n * n / 1e9:9.2f} {seconds:8.1f} "
          + " ".join(f"{v:14.6g}" for v in values), flush=True)


def labelled(label, values, width=51):
    print(f"{label:>{width}} " + " ".join(f"{v:14.6g}" for v in values))


def validate_spheroids(spacings):
    print("\n== validation: prolate spheroids (axis x), the same blob, spacings and extrapolations ==")
    columns = ["axial F/U", "transverse F/U", "rotation T/Om"]
    for a, b in SPHEROIDS:
        exact = np.array([spheroid_axial_drag(a, b), spheroid_transverse_drag(a, b), spheroid_rotational_drag(a, b)])
        print(f"\na = {a:g} um, b = {b:g} um (aspect ratio {a / b:g}); relative errors in %")
        header(columns, "(raw error %)")
        values = []
        for h in spacings:
            points, weights = S.spheroid_points(a, b, h)
            R, seconds = solve(points, weights, h)
            M = R.matrix
            value = np.array([M[0, 0], 0.5 * (M[1, 1] + M[2, 2]), 0.5 * (M[4, 4] + M[5, 5])])
            values.append(value)
            row(h, len(points), seconds, 100.0 * (value / exact - 1.0))
        r2, r3 = extrapolations(values, spacings)
        for label, value in r2 + r3:
            labelled(f"{label} error %", 100.0 * (value / exact - 1.0))
        value, error = quoted(r2, r3)
        labelled("quoted (finest R3) error %", 100.0 * (value / exact - 1.0))
        labelled("estimated error %", 100.0 * error / exact)
        labelled("exact (mu um, mu um^3)", exact)


def rft_drag(length, d, motion):
    """Classical RFT's drag of a rod of length L and diameter d (module docstring), mu = 1."""
    if motion == "along x":
        return 2.0 * np.pi / (math.log(2.0 * length / d) - 0.5) * length
    scale = length if motion != "rotation z" else length**3 / 12.0
    return 4.0 * np.pi / (math.log(2.0 * length / d) + 0.5) * scale


def equivalent_diameter(length, drag, motion):
    """d such that RFT's drag equals `drag`; nan if no d in (0, 2L e^(-+1/2)) does.

    RFT's drag grows monotonically from ~0 at d -> 0 to infinity where its log term vanishes,
    d = 2L e^(-1/2) (along) or 2L e^(1/2) (across, rotation); the root is bracketed in log d.
    """
    upper = 2.0 * length * math.exp(-0.5 if motion == "along x" else 0.5)
    lower = 1e-12 * length
    if not rft_drag(length, lower, motion) < drag:
        return float("nan")
    log_d = brentq(lambda x: rft_drag(length, math.exp(x), motion) - drag, math.log(lower),
                   math.log(upper * (1.0 - 1e-12)), xtol=1e-13, rtol=1e-14)
    return math.exp(log_d)


def ribbons(scale):
    print("\n== ribbons: L = 200 um straight rigid bars, W_y x W_z section, mu = 1 ==")
    print("columns: F_x/U_x, F_y/U_y, F_z/U_z in mu um; T_z/Omega_z about the centre in mu um^3")
    results = {}
    largest = None
    for (wy, wz), spacings in RIBBONS.items():
        spacings = [h * scale for h in spacings]
        print(f"\nribbon {wy:g} x {wz:g} um (W_y x W_z), L = {LENGTH:g} um, blob eps = {S.BLOB_RATIO:g} h")
        header(["F_x/U", "F_y/U", "F_z/U", "T_z/Omega"], "")
        values = []
        for h in spacings:
            points, weights = S.box_points(LENGTH, wy, wz, h)
            R, seconds = solve(points, weights, h)
            M = R.matrix
            values.append(np.array([M[0, 0], M[1, 1], M[2, 2], M[5, 5]]))
            row(h, len(points), seconds, values[-1])
            coupling = np.max(np.abs(M - np.diag(np.diag(M))) / np.sqrt(np.outer(np.diag(M), np.diag(M))))
            if largest is None or len(points) > largest[0]:
                largest = (len(points), seconds, 72.0 * len(points) ** 2 / 1e9, R.factorisation, R.asymmetry, coupling)
        r2, r3 = extrapolations(values, spacings)
        for label, value in r2 + r3:
            labelled(label, value)
        value, error = quoted(r2, r3)
        labelled("quoted (finest R3)", value)
        labelled("estimated error", error)
        labelled("estimated error %", 100.0 * error / value)
        results[(wy, wz)] = (value, error)
    n, seconds, gigabytes, how, asymmetry, coupling = largest
    print(f"\nlargest solve: {n} points ({3 * n} unknowns), matrix {gigabytes:.2f} GB, {seconds:.1f} s "
          f"({how}), asymmetry {asymmetry:.1e}, largest normalised coupling R_ij/sqrt(R_ii R_jj) {coupling:.1e}")
    print(f"peak resident memory of this process: {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6:.2f} GB")
    return results


def diameters(results):
    print("\n== equivalent RFT diameters d_eq (um): RFT with d = d_eq gives the quoted surface drag ==")
    print("RFT: c_par = 2 pi/(ln(2L/d) - 1/2), c_perp = 4 pi/(ln(2L/d) + 1/2); F = c L U, T = c_perp L^3/12 Omega")
    print(f"{'ribbon':>9} {'motion':>11} {'surface drag':>13} {'est. err %':>10} {'d_eq um':>9} {'d range um':>15}"
          f" {'d_eq/d_A':>9} {'RFT(d_A)/surface':>17}")
    for (wy, wz), (value, error) in results.items():
        d_area = 2.0 * math.sqrt(wy * wz / math.pi)
        for motion, drag, err in zip(MOTIONS, value, error):
            d = equivalent_diameter(LENGTH, drag, motion)
            low = equivalent_diameter(LENGTH, drag - err, motion)
            high = equivalent_diameter(LENGTH, drag + err, motion)
            print(f"{f'{wy:g}x{wz:g}':>9} {motion:>11} {drag:13.6g} {100 * err / drag:10.3f} {d:9.3f} "
                  f"{f'{low:.2f}-{high:.2f}':>15} {d / d_area:9.3f} {rft_drag(LENGTH, d_area, motion) / drag:17.3f}")
    print("(d_A = 2 sqrt(W_y W_z / pi), the equal-area diameter: "
          + ", ".join(f"{2 * math.sqrt(wy * wz / math.pi):.2f} um ({wy:g}x{wz:g})" for wy, wz in results) + ")")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true",
                        help=f"spacings {QUICK:g} x coarser: checks that the script runs, not a result")
    parser.add_argument("--skip-validation", action="store_true", help="skip the spheroid validation")
    args = parser.parse_args(argv)
    scale = QUICK if args.quick else 1.0
    print(machine())
    print(f"surface3d: regularized Stokeslets (Cortez, Fauci & Medovikov 2005), blob eps = {S.BLOB_RATIO:g} h, "
          "one BLAS thread" + (" -- QUICK (coarse) run" if args.quick else ""))
    started = time.perf_counter()
    with threadpool_limits(limits=1, user_api="blas"):
        if not args.skip_validation:
            validate_spheroids([h * scale for h in SPHEROID_SPACINGS])
        results = ribbons(scale)
    diameters(results)
    print(f"\ntotal wall time {time.perf_counter() - started:.0f} s")


if __name__ == "__main__":
    main()
