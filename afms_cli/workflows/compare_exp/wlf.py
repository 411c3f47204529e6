"""Master curves of a viscoelastic resin from DMA frequency sweeps: the WLF fit of Sec 5.2 and 5.4.

Owns fit_master_curves (-> MasterCurveFit) and iet_factor, with the fit's tolerances and limits.
Why one module of ~590 lines (over the ~500 of issue #15): it is one fit. Its three stages share the
private _Data (the DMA points in fitting variables), _Model (the weighted residuals and Jacobian of the
polynomial master curves under a shift model, in its fixed standardisation) and _solve (least squares with
the per-quantity weights iterated), and each stage starts from the one before; split apart, these would
become public without a meaning of their own, and the stages could no longer be read in the order they
run. Reading the DMA table belongs to workflows.compare_exp.experiments; turning the fit into a run's
result, tables and master.yaml to workflows.compare_exp.materials.

What is fitted. Each DMA point i is a storage modulus E_i and loss factor tan delta_i measured at
temperature T_i and frequency f_i. Time-temperature superposition (Eq 5.2) puts it on the master curves
at the reduced frequency x_i = log10 f_i + lg a_T(T_i; C1, C2), lg a_T from the WLF equation (Eq 5.3) at
the reference temperature T0. The master curves are polynomials of a chosen degree in the standardised
reduced frequency z = (x - centre) / half_width:

    log10 E_i = P_E(z_i),    log10 tan delta_i = P_g(z_i).

Scaling. Residuals are log10 quantities (decades), so a relative error of E weighs the same at 1 MPa as at
1 GPa. The affine map x -> z is FIXED, chosen once so that the starting shifts map the data onto [-1, 1]:
the polynomial space does not move with C1, C2, and the coefficients stay O(1). When both quantities are
fitted, each one's residuals are divided by its own residual rms; the rms is estimated by the previous
pass and the fit repeated until the weights change by less than WEIGHT_RTOL (at most MAX_WEIGHT_PASSES
passes; typically two). The standard errors of C1 and C2 come from the full Jacobian of the weighted
residuals at the solution (C1, C2 and every polynomial coefficient): cov = s^2 (J^T J)^-1 with
s^2 = sum r^2 / (m - p).

How. C1 and C2 are strongly correlated (for C2 >> |T - T0| only their ratio is well determined), so the
joint fit needs a good start, built in three stages, all scipy.optimize least squares ("trf"):

1. Free shifts. One horizontal shift per temperature (the temperature nearest T0 fixed at 0) together with
   the polynomials. Their start comes from shifting each temperature's sweep onto its neighbour's (a scan
   of the shift with a cubic fitted jointly to the pair, refined by scipy's bounded minimize_scalar).
2. WLF start. scipy's curve_fit of lg a_T(T; C1, C2) + b to the free shifts; the offset b accounts for the
   fixed temperature not being T0. Its start is a scan of C2 with C1 and b solved linearly.
3. Joint fit of C1, C2 and the polynomials, started from stage 2 (or from ``C_start``), with bounds
   C1 > 0 and C2 > max(T0 - T) + C2_MARGIN_K so that no measured temperature reaches the WLF singularity.

A fit that stops on a bound, does not converge, or has a singular Jacobian raises SolverError; inputs that
cannot be fitted raise ValueError. The IET modulus anchors the absolute level of E (``iet_factor``): the
DMA's phase, hence tan delta, is accurate, its modulus is not (Sec 5.4).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as npoly
from scipy.optimize import OptimizeWarning, curve_fit, least_squares, minimize_scalar

from afms_cli.errors import SolverError
from afms_cli.physics.viscoelastic import master_curve_at, wlf_log_shift

#: The quantities a master curve can be fitted on, in their canonical order.
QUANTITIES = ("storage", "loss")
#: Allowed polynomial degrees of the master curves.
MIN_DEGREE, MAX_DEGREE = 1, 8
#: Fewest distinct temperatures: two only fix one shift difference, not both C1 and C2.
MIN_TEMPERATURES = 3
#: Fewest distinct frequencies in one temperature's sweep: the shift between two neighbouring sweeps is
#: fitted with a cubic (PAIR_DEGREE) through both, and two points per sweep fit a cubic at any shift.
MIN_SWEEP_FREQUENCIES = 3
#: Lower bound of C2 above max(T0 - T) of the data, K (keeps C2 + T - T0 >= this at every temperature).
C2_MARGIN_K = 1.0
#: Relative and absolute tolerances (ftol, xtol, gtol) of every least_squares pass.
LSQ_TOL = 1e-10
#: Most function evaluations of one least_squares pass.
MAX_NFEV = 2000
#: Reweighting stops when no quantity's residual rms changes by more than this (relative).
WEIGHT_RTOL = 1e-2
#: Most reweighting passes of one stage.
MAX_WEIGHT_PASSES = 6
#: Floor of a residual rms used as a weight, decades (noise-free data).
RMS_FLOOR = 1e-9
#: Degree of the polynomial fitted jointly to two neighbouring sweeps when scanning their shift.
PAIR_DEGREE = 3
#: Step of the pairwise shift scan, decades.
PAIR_STEP = 0.02
#: Stage 2 start: C2 - C2_lower scanned geometrically between these values, K.
STAGE2_C2_OFFSETS_K = (0.1, 1e5)
#: Points of the stage-2 scan of C2.
STAGE2_GRID_POINTS = 301
#: Largest condition number of the column-scaled Jacobian before it counts as singular.
MAX_CONDITION = 1e12
#: Default number of samples of MasterCurveFit.curve.
CURVE_POINTS = 64
#: An anchor frequency this close (decades) to the end of the curve is on the curve.
EDGE_TOL_DECADES = 1e-9


@dataclass(frozen=True)
class MasterCurveFit:
    """Result of ``fit_master_curves``: WLF constants, their uncertainty and the fitted master curves.

    Attributes
    ----------
    reference_C : float, degC
        Reference temperature T0.
    C1 : float
        WLF constant C1 (Eq 5.3), decades.
    C2 : float, K
        WLF constant C2 (Eq 5.3).
    C1_std, C2_std : float
        Standard errors, from cov = s^2 (J^T J)^-1 of the weighted residuals over all parameters.
    correlation : float
        Correlation coefficient of C1 and C2 from the same covariance.
    residual_rms : dict
        {"storage": rms of the log10 E residual, "loss": rms of the log10 tan delta residual}, decades;
        a quantity not fitted on is reported for a polynomial fitted to it at the final shifts.
    fit_on : tuple of str
        The quantities the shifts were fitted on, a non-empty subset of ("storage", "loss").
    degree : int
        Degree of the master-curve polynomials.
    nfev : int
        Residual evaluations of the joint fit (stage 3), summed over its reweighting passes.
    log10_f_range : tuple of float, log10 Hz
        (min, max) of the shifted data's reduced frequency log10(a_T f).
    temperatures_C : tuple of float, degC
        Distinct temperatures of the data, ascending.
    free_shifts : tuple of float
        Per temperature, lg a_T with one free shift per temperature (stage 1), re-referenced to T0 by
        subtracting the offset b of the stage-2 WLF fit.
    wlf_shifts : tuple of float
        Per temperature, lg a_T of the final C1, C2.
    storage_coefficients, loss_coefficients : tuple of float, shape (degree + 1,)
        Coefficients of P_E and P_g in increasing powers of the standardised frequency z.
    standardisation : tuple of float, log10 Hz
        (centre, half_width) of the fixed map z = (log10(a_T f) - centre) / half_width.
    """

    reference_C: float
    C1: float
    C2: float
    C1_std: float
    C2_std: float
    correlation: float
    residual_rms: dict
    fit_on: tuple
    degree: int
    nfev: int
    log10_f_range: tuple
    temperatures_C: tuple
    free_shifts: tuple
    wlf_shifts: tuple
    storage_coefficients: tuple
    loss_coefficients: tuple
    standardisation: tuple

    def log10_shift(self, temperature_C) -> np.ndarray:
        """lg a_T of the fitted WLF constants at the given temperatures (Eq 5.3).

        Parameters
        ----------
        temperature_C : float or ndarray, degC

        Returns
        -------
        ndarray, same shape as temperature_C
        """
        return np.asarray(wlf_log_shift(temperature_C, self.reference_C, self.C1, self.C2))

    def curve(self, points: int = CURVE_POINTS) -> dict:
        """The fitted master curves at T0, sampled evenly in log10 frequency over ``log10_f_range``.

        Parameters
        ----------
        points : int
            Number of samples, >= 2.

        Returns
        -------
        dict
            {"log10_f_Hz": ndarray, shape (points,), log10 Hz; "E_Pa": ndarray, Pa;
            "loss_factor": ndarray, dimensionless}.
        """
        if points < 2:
            raise ValueError(f"curve: points must be >= 2 (got {points})")
        x = np.linspace(self.log10_f_range[0], self.log10_f_range[1], int(points))
        centre, half_width = self.standardisation
        z = (x - centre) / half_width
        return {"log10_f_Hz": x,
                "E_Pa": 10.0 ** npoly.polyval(z, np.asarray(self.storage_coefficients)),
                "loss_factor": 10.0 ** npoly.polyval(z, np.asarray(self.loss_coefficients))}


@dataclass(frozen=True)
class _Data:
    """Validated DMA data in fitting variables (log10 of f, E, tan delta) and the temperature index."""

    log_f: np.ndarray           # shape (n,), log10 Hz
    temperature: np.ndarray     # shape (n,), degC
    y: dict                     # quantity -> log10 values, shape (n,)
    temperatures: np.ndarray    # shape (K,), distinct, ascending
    index: np.ndarray           # shape (n,), index into temperatures


def _check_inputs(temperature_C, frequency_Hz, storage_modulus_Pa, tan_delta, reference_C, degree, fit_on,
                  C_start) -> tuple[_Data, tuple, float]:
    """Validated data, the canonical fit_on and the lower bound of C2 (ValueError naming the problem)."""
    arrays = {name: np.asarray(value, float).reshape(-1) for name, value in
              (("temperature_C", temperature_C), ("frequency_Hz", frequency_Hz),
               ("storage_modulus_Pa", storage_modulus_Pa), ("tan_delta", tan_delta))}
    lengths = {name: a.size for name, a in arrays.items()}
    if len(set(lengths.values())) != 1:
        raise ValueError(f"DMA data: arrays must have equal lengths (got {lengths})")
    for name, a in arrays.items():
        if not np.all(np.isfinite(a)):
            raise ValueError(f"DMA data: {name} must be finite")
    for name in ("frequency_Hz", "storage_modulus_Pa", "tan_delta"):
        if np.any(arrays[name] <= 0.0):
            raise ValueError(f"DMA data: {name} must be > 0")
    if not np.isfinite(reference_C):
        raise ValueError("reference_C must be finite")
    if isinstance(degree, bool) or int(degree) != degree or not MIN_DEGREE <= degree <= MAX_DEGREE:
        raise ValueError(f"degree must be an integer in {MIN_DEGREE}..{MAX_DEGREE} (got {degree})")
    if isinstance(fit_on, str):
        fit_on = (fit_on,)
    unknown = [q for q in fit_on if q not in QUANTITIES]
    if unknown or not fit_on or len(set(fit_on)) != len(tuple(fit_on)):
        raise ValueError(f"fit_on must be a non-empty subset of {QUANTITIES} without repeats (got {fit_on!r})")
    fit_on = tuple(q for q in QUANTITIES if q in fit_on)
    temperatures, index = np.unique(arrays["temperature_C"], return_inverse=True)
    if temperatures.size < MIN_TEMPERATURES:
        raise ValueError(f"DMA data: needs at least {MIN_TEMPERATURES} distinct temperatures to determine C1 and "
                         f"C2 (got {temperatures.size})")
    n = arrays["temperature_C"].size
    parameters = temperatures.size - 1 + len(fit_on) * (degree + 1)  # stage 1 has the most
    if n * len(fit_on) <= parameters or n <= degree + 1:
        raise ValueError(f"DMA data: {n} points are too few for degree {degree} with {temperatures.size} "
                         f"temperatures ({parameters} parameters)")
    for T in temperatures:
        if np.unique(arrays["frequency_Hz"][arrays["temperature_C"] == T]).size < MIN_SWEEP_FREQUENCIES:
            raise ValueError(f"DMA data: the sweep at {T:g} degC needs at least {MIN_SWEEP_FREQUENCIES} distinct "
                             "frequencies (with two, a curve fits its points at any shift)")
    C2_lower = float(np.max(reference_C - temperatures)) + C2_MARGIN_K
    C2_lower = max(C2_lower, C2_MARGIN_K)  # C2 > 0 even when every temperature is above T0
    if C_start is not None:
        C1_0, C2_0 = (float(c) for c in C_start)
        if not (np.isfinite(C1_0) and C1_0 > 0.0 and np.isfinite(C2_0) and C2_0 > C2_lower):
            raise ValueError(f"C_start must be (C1 > 0, C2 > {C2_lower:g} K) (got {tuple(C_start)})")
    data = _Data(log_f=np.log10(arrays["frequency_Hz"]), temperature=arrays["temperature_C"],
                 y={"storage": np.log10(arrays["storage_modulus_Pa"]), "loss": np.log10(arrays["tan_delta"])},
                 temperatures=temperatures, index=index)
    return data, fit_on, C2_lower


def _standardisation(x: np.ndarray) -> tuple[float, float]:
    """(centre, half_width) mapping the range of x onto [-1, 1]."""
    low, high = float(np.min(x)), float(np.max(x))
    return 0.5 * (low + high), max(0.5 * (high - low), np.finfo(float).eps)


def _linear_coefficients(z: np.ndarray, y: np.ndarray, degree: int) -> np.ndarray:
    """Least-squares polynomial coefficients (increasing powers) of y on z."""
    coefficients, *_ = np.linalg.lstsq(npoly.polyvander(z, degree), y, rcond=None)
    return coefficients


def _pair_shift(u_a, y_a, u_b, y_b) -> float:
    """Shift d that puts sweep b (log f u_b + d) onto sweep a, each quantity weighted by its own scatter.

    Parameters
    ----------
    u_a, u_b : ndarray, log10 Hz
    y_a, y_b : list of ndarray
        One array of log10 values per quantity.

    Returns
    -------
    float, decades
    """
    span = max(np.ptp(u_a), np.ptp(u_b), np.ptp(np.concatenate([u_a, u_b])))  # shifts scanned in [-span, span]
    centre, scale = 0.5 * (np.mean(u_a) + np.mean(u_b)), 2.0 * span  # keeps every scanned x within ~[-1, 1]
    variances = []
    for q_a, q_b in zip(y_a, y_b):  # scatter of each quantity about its own sweep's polynomials
        ssr = 0.0
        for u, q in ((u_a, q_a), (u_b, q_b)):
            degree = min(PAIR_DEGREE, np.unique(u).size - 1)
            V = npoly.polyvander((u - centre) / scale, degree)
            ssr += float(np.sum((q - V @ np.linalg.lstsq(V, q, rcond=None)[0]) ** 2))
        variances.append(ssr / (u_a.size + u_b.size) + RMS_FLOOR ** 2)

    def cost(shifts: np.ndarray) -> np.ndarray:
        shifts = np.atleast_1d(shifts)
        x = np.concatenate([np.broadcast_to(u_a, (shifts.size, u_a.size)), u_b[None, :] + shifts[:, None]], axis=1)
        V = npoly.polyvander((x - centre) / scale, PAIR_DEGREE)  # shape (n_shifts, N, degree + 1)
        gram = np.einsum("sni,snj->sij", V, V)
        total = np.zeros(shifts.size)
        for q_a, q_b, variance in zip(y_a, y_b, variances):
            y = np.concatenate([q_a, q_b])
            coefficients = np.linalg.solve(gram, np.einsum("sni,n->si", V, y)[..., None])[..., 0]
            total += np.sum((y[None, :] - np.einsum("sni,si->sn", V, coefficients)) ** 2, axis=1) / variance
        return total

    grid = np.arange(-span, span + 0.5 * PAIR_STEP, PAIR_STEP)
    best = grid[int(np.argmin(cost(grid)))]
    refined = minimize_scalar(lambda d: float(cost(np.array([d]))[0]), bounds=(best - PAIR_STEP, best + PAIR_STEP),
                              method="bounded", options={"xatol": 1e-6})
    return float(refined.x)


def _pairwise_start(data: _Data, fit_on: tuple, fixed: int) -> np.ndarray:
    """Starting shift per temperature (0 at index ``fixed``) from shifting neighbouring sweeps onto each other."""
    steps = []
    for k in range(data.temperatures.size - 1):
        a, b = data.index == k, data.index == k + 1
        steps.append(_pair_shift(data.log_f[a], [data.y[q][a] for q in fit_on],
                                 data.log_f[b], [data.y[q][b] for q in fit_on]))
    shifts = np.concatenate([[0.0], np.cumsum(steps)])
    return shifts - shifts[fixed]


class _Model:
    """Weighted residuals and their Jacobian for shifts x = log10 f + shift(theta) and polynomial master curves.

    The parameter vector is [theta, a_q for q in fit_on], a_q the degree + 1 coefficients of quantity q.
    ``shift(theta)`` returns the shift of every point, shape (n,), and its derivative, shape (n, n_theta).
    """

    def __init__(self, data: _Data, fit_on: tuple, degree: int, shift, n_theta: int, standardisation):
        self.data, self.fit_on, self.degree, self.shift, self.n_theta = data, fit_on, degree, shift, n_theta
        self.centre, self.half_width = standardisation
        self.sigma = {q: 1.0 for q in fit_on}

    def z(self, theta):
        s, ds = self.shift(theta)
        return (self.data.log_f + s - self.centre) / self.half_width, ds / self.half_width

    def coefficients(self, p):
        m = self.degree + 1
        return {q: p[self.n_theta + i * m: self.n_theta + (i + 1) * m] for i, q in enumerate(self.fit_on)}

    def raw_residuals(self, p) -> dict:
        """Unweighted residuals P_q(z) - y_q per fitted quantity, decades."""
        z, _ = self.z(p[:self.n_theta])
        return {q: npoly.polyval(z, a) - self.data.y[q] for q, a in self.coefficients(p).items()}

    def residuals(self, p):
        raw = self.raw_residuals(p)
        return np.concatenate([raw[q] / self.sigma[q] for q in self.fit_on])

    def jacobian(self, p):
        z, dz = self.z(p[:self.n_theta])
        V = npoly.polyvander(z, self.degree)
        m, n = self.degree + 1, z.size
        J = np.zeros((n * len(self.fit_on), p.size))
        for i, (q, a) in enumerate(self.coefficients(p).items()):
            rows = slice(i * n, (i + 1) * n)
            slope = npoly.polyval(z, npoly.polyder(a))  # dP/dz
            J[rows, :self.n_theta] = slope[:, None] * dz / self.sigma[q]
            J[rows, self.n_theta + i * m: self.n_theta + (i + 1) * m] = V / self.sigma[q]
        return J

    def start(self, theta):
        """Parameter vector with the linear least-squares polynomials at the shifts of theta."""
        z, _ = self.z(theta)
        return np.concatenate([theta] + [_linear_coefficients(z, self.data.y[q], self.degree) for q in self.fit_on])


def _solve(model: _Model, p0: np.ndarray, lower: np.ndarray, upper: np.ndarray, stage: str):
    """least_squares ("trf", bounds) with per-quantity weights iterated to convergence.

    Returns
    -------
    result : scipy OptimizeResult of the last pass
    nfev : int, summed over the passes
    """
    nfev, p = 0, p0
    for _ in range(MAX_WEIGHT_PASSES):
        result = least_squares(model.residuals, p, jac=model.jacobian, bounds=(lower, upper), method="trf",
                               x_scale="jac", ftol=LSQ_TOL, xtol=LSQ_TOL, gtol=LSQ_TOL, max_nfev=MAX_NFEV)
        nfev += result.nfev
        if result.status <= 0 or not np.all(np.isfinite(result.x)):
            raise SolverError(f"{stage} did not converge: {result.message} (nfev {nfev})")
        p = result.x
        rms = {q: max(float(np.sqrt(np.mean(r ** 2))), RMS_FLOOR) for q, r in model.raw_residuals(p).items()}
        change = max(abs(rms[q] / model.sigma[q] - 1.0) for q in model.fit_on)
        model.sigma = rms
        if len(model.fit_on) == 1 or change < WEIGHT_RTOL:
            break
    else:
        raise SolverError(f"{stage}: the weights of storage and loss did not settle in {MAX_WEIGHT_PASSES} passes")
    return result, nfev  # result.fun and result.jac are weighted with the weights its own pass used


def _wlf_start(temperatures, shifts, reference_C, C2_lower) -> tuple[float, float, float]:
    """Stage 2: (C1, C2, b) of shifts ~ lg a_T(T; C1, C2) + b (scipy's curve_fit, started from a C2 scan)."""
    dT = temperatures - reference_C

    def model(dT, C1, C2, b):
        return -C1 * dT / (C2 + dT) + b  # Eq 5.3 plus the offset of the fixed temperature

    best = None
    for C2 in C2_lower + np.geomspace(*STAGE2_C2_OFFSETS_K, STAGE2_GRID_POINTS):
        A = np.column_stack([-dT / (C2 + dT), np.ones_like(dT)])
        (C1, b), *_ = np.linalg.lstsq(A, shifts, rcond=None)
        ssr = float(np.sum((A @ np.array([C1, b]) - shifts) ** 2))
        if C1 > 0.0 and (best is None or ssr < best[0]):
            best = (ssr, C1, C2, b)
    if best is None:
        raise SolverError("WLF start failed: the free shifts do not decrease with temperature (no C1 > 0)")
    _, C1, C2, b = best
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", OptimizeWarning)  # covariance of an exactly determined fit
            (C1, C2, b), _ = curve_fit(model, dT, shifts, p0=(C1, C2, b), method="trf",
                                       bounds=([0.0, C2_lower, -np.inf], [np.inf, np.inf, np.inf]))
    except (RuntimeError, ValueError) as error:
        raise SolverError(f"WLF start (curve_fit of the free shifts) failed: {error}") from error
    if not np.all(np.isfinite([C1, C2, b])):
        raise SolverError("WLF start (curve_fit of the free shifts) gave non-finite constants")
    return float(C1), float(C2), float(b)


def _covariance(result, n_parameters: int) -> np.ndarray:
    """s^2 (J^T J)^-1 of the weighted residuals, via the SVD of the column-scaled Jacobian."""
    J = result.jac
    scale = np.linalg.norm(J, axis=0)
    if np.any(scale == 0.0):
        raise SolverError("WLF fit: singular Jacobian (a parameter does not change the residuals)")
    _, singular, Vt = np.linalg.svd(J / scale, full_matrices=False)
    if singular[-1] <= singular[0] / MAX_CONDITION:
        raise SolverError(f"WLF fit: singular Jacobian (condition number {singular[0] / singular[-1]:.3g}); "
                          "C1 and C2 are not determined by the data")
    dof = result.fun.size - n_parameters
    s2 = float(np.sum(result.fun ** 2)) / dof
    inverse = (Vt.T / singular ** 2) @ Vt
    return s2 * inverse / np.outer(scale, scale)


def fit_master_curves(temperature_C, frequency_Hz, storage_modulus_Pa, tan_delta, *, reference_C=25.0,
                      degree=4, fit_on=("storage", "loss"), C_start=None) -> MasterCurveFit:
    """WLF constants and master curves at T0 from DMA frequency sweeps at several temperatures (Eq 5.2, 5.3).

    Parameters
    ----------
    temperature_C : ndarray, shape (n,), degC
        Temperature of each point; at least MIN_TEMPERATURES distinct values.
    frequency_Hz : ndarray, shape (n,), Hz
        Loading frequency of each point, > 0.
    storage_modulus_Pa : ndarray, shape (n,), Pa
        Storage modulus E, > 0 (its absolute level is rescaled later by ``iet_factor``).
    tan_delta : ndarray, shape (n,)
        Loss factor gamma = tan delta, > 0.
    reference_C : float, degC
        Reference temperature T0 (25 degC in the thesis).
    degree : int
        Degree of the master-curve polynomials, 1..8.
    fit_on : tuple of str
        Quantities whose residuals determine the shifts: ("storage", "loss") or one of them.
    C_start : tuple of float, optional
        (C1, C2) to start the joint fit from instead of the stage-2 values.

    Returns
    -------
    MasterCurveFit

    Raises
    ------
    ValueError
        For inputs that cannot be fitted (lengths, non-positive or non-finite values, too few temperatures
        or points, degree or fit_on out of range); the message names the problem.
    SolverError
        If a stage does not converge, the joint fit stops on a bound of C1 or C2, or its Jacobian is
        singular.
    """
    data, fit_on, C2_lower = _check_inputs(temperature_C, frequency_Hz, storage_modulus_Pa, tan_delta,
                                           reference_C, degree, fit_on, C_start)
    K = data.temperatures.size
    fixed = int(np.argmin(np.abs(data.temperatures - reference_C)))
    free = np.array([k for k in range(K) if k != fixed])

    # Stage 1: one free shift per temperature (the one nearest T0 fixed at 0) with the polynomials.
    def free_shift(theta):
        per_temperature = np.zeros(K)
        per_temperature[free] = theta
        return per_temperature[data.index], (data.index[:, None] == free[None, :]).astype(float)

    start_shifts = _pairwise_start(data, fit_on, fixed)
    stage1 = _Model(data, fit_on, degree, free_shift, K - 1, _standardisation(data.log_f + start_shifts[data.index]))
    p0 = stage1.start(start_shifts[free])
    unbounded = np.full(p0.size, np.inf)
    result1, _ = _solve(stage1, p0, -unbounded, unbounded, "free-shift fit (stage 1)")
    shifts = np.zeros(K)
    shifts[free] = result1.x[:K - 1]

    # Stage 2: WLF constants and offset from the free shifts.
    C1_0, C2_0, offset = _wlf_start(data.temperatures, shifts, reference_C, C2_lower)
    if C_start is not None:
        C1_0, C2_0 = (float(c) for c in C_start)
    C1_0 = max(C1_0, np.sqrt(np.finfo(float).eps))  # strictly inside the bounds
    C2_0 = max(C2_0, C2_lower * (1.0 + np.sqrt(np.finfo(float).eps)))

    # Stage 3: joint fit of C1, C2 and the polynomials in a map fixed from the starting shifts.
    dT = data.temperature - reference_C

    def wlf_shift(theta):
        C1, C2 = theta
        denominator = C2 + dT
        ds = np.column_stack([-dT / denominator, C1 * dT / denominator ** 2])  # d lg a_T / d(C1, C2), Eq 5.3
        return -C1 * dT / denominator, ds

    theta0 = np.array([C1_0, C2_0])
    stage3 = _Model(data, fit_on, degree, wlf_shift, 2, _standardisation(data.log_f + wlf_shift(theta0)[0]))
    stage3.sigma = dict(stage1.sigma)
    p0 = stage3.start(theta0)
    lower = np.concatenate([[0.0, C2_lower], np.full(p0.size - 2, -np.inf)])
    upper = np.full(p0.size, np.inf)
    result3, nfev = _solve(stage3, p0, lower, upper, "WLF fit")
    C1, C2 = (float(c) for c in result3.x[:2])
    if np.any(result3.active_mask[:2] != 0):
        raise SolverError(f"WLF fit stopped on a bound (C1 = {C1:.4g}, C2 = {C2:.4g} K, bounds C1 > 0, "
                          f"C2 > {C2_lower:.4g} K)")
    cov = _covariance(result3, result3.x.size)
    C1_std, C2_std = (float(np.sqrt(cov[i, i])) for i in (0, 1))
    correlation = float(cov[0, 1] / (C1_std * C2_std))

    # Both quantities' curves and rms at the final shifts (a quantity not fitted on: linear fit there).
    z, _ = stage3.z(result3.x[:2])
    coefficients = {q: np.asarray(a) for q, a in stage3.coefficients(result3.x).items()}
    for q in QUANTITIES:
        if q not in coefficients:
            coefficients[q] = _linear_coefficients(z, data.y[q], degree)
    rms = {q: float(np.sqrt(np.mean((npoly.polyval(z, coefficients[q]) - data.y[q]) ** 2))) for q in QUANTITIES}
    x = data.log_f + wlf_shift(result3.x[:2])[0]
    wlf_shifts = wlf_log_shift(data.temperatures, reference_C, C1, C2)
    numbers = [C1, C2, C1_std, C2_std, correlation, *rms.values(), *x, *wlf_shifts,
               *coefficients["storage"], *coefficients["loss"]]
    if not np.all(np.isfinite(numbers)):
        raise SolverError("WLF fit produced non-finite results")
    return MasterCurveFit(
        reference_C=float(reference_C), C1=C1, C2=C2, C1_std=C1_std, C2_std=C2_std, correlation=correlation,
        residual_rms=rms, fit_on=fit_on, degree=int(degree), nfev=int(nfev),
        log10_f_range=(float(np.min(x)), float(np.max(x))),
        temperatures_C=tuple(float(T) for T in data.temperatures),
        free_shifts=tuple(float(s - offset) for s in shifts),
        wlf_shifts=tuple(float(s) for s in wlf_shifts),
        storage_coefficients=tuple(float(a) for a in coefficients["storage"]),
        loss_coefficients=tuple(float(a) for a in coefficients["loss"]),
        standardisation=(float(stage3.centre), float(stage3.half_width)))


def iet_factor(fit_or_curve, modulus_Pa: float, frequency_Hz: float) -> tuple[float, float]:
    """Factor that rescales the E master curve so that it equals the IET modulus at the anchor frequency (Sec 5.4).

    The DMA's absolute modulus is inaccurate but its phase is accurate, so the whole E master curve is
    multiplied by one factor and the loss factor is left unchanged.

    Parameters
    ----------
    fit_or_curve : MasterCurveFit or dict
        A fit, or a curve dict {"log10_f_Hz", "E_Pa", "loss_factor"} as from ``MasterCurveFit.curve``;
        it is evaluated with ``physics.viscoelastic.master_curve_at``.
    modulus_Pa : float, Pa
        The IET modulus, > 0.
    frequency_Hz : float, Hz
        Anchor frequency, inside the curve's reduced-frequency range. afms's default (chosen by
        afms_cli.workflows.compare_exp.materials) reads the thesis's "equivalent to the lowest frequency" as
        the DMA sweep's lowest frequency at T0: the room-temperature measurement that IET is compared with.

    Returns
    -------
    factor : float
        E_master(anchor) * factor == modulus_Pa.
    anchor_Hz : float, Hz
    """
    curve = fit_or_curve.curve() if isinstance(fit_or_curve, MasterCurveFit) else fit_or_curve
    missing = [key for key in ("log10_f_Hz", "E_Pa", "loss_factor") if key not in curve]
    if missing:
        raise ValueError(f"iet_factor: the curve lacks {missing}")
    if not (np.isfinite(modulus_Pa) and modulus_Pa > 0.0):
        raise ValueError(f"iet_factor: the IET modulus must be finite and > 0 Pa (got {modulus_Pa})")
    log_f = np.asarray(curve["log10_f_Hz"], float)
    anchor = float(frequency_Hz)
    if not (np.isfinite(anchor) and anchor > 0.0):
        raise ValueError(f"iet_factor: the anchor frequency must be finite and > 0 Hz (got {frequency_Hz})")
    x = np.log10(anchor)
    if not log_f[0] - EDGE_TOL_DECADES <= x <= log_f[-1] + EDGE_TOL_DECADES:
        raise ValueError(f"iet_factor: the anchor {anchor:.4g} Hz is outside the master curve "
                         f"({10.0 ** log_f[0]:.4g} - {10.0 ** log_f[-1]:.4g} Hz)")
    E_anchor, _, _ = master_curve_at(log_f, curve["E_Pa"], curve["loss_factor"], anchor)
    return float(modulus_Pa) / E_anchor, anchor
