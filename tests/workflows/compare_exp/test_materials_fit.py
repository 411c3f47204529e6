"""TTS master curves and the WLF fit (Sec 5.2, 5.4): kernels against closed forms, then the fit on
synthetic DMA sweeps generated from the thesis's WLF constants, a convergence study in the polynomial
degree, a cost guard, the IET anchor and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from afms_cli.errors import SolverError
from afms_cli.physics.drag import reynolds_number
from afms_cli.physics.viscoelastic import (
    kelvin_voigt_viscosity,
    master_curve_at,
    reduced_log_frequency,
    wlf_log_shift,
)
from afms_cli.workflows.compare_exp.wlf import MasterCurveFit, fit_master_curves, iet_factor
from tests.helpers import SEED

#: Reference temperature of both resins, degC (Sec 5.2).
T0 = 25.0
#: The thesis's WLF constants and test temperatures (Sec 5.4).
PHROZEN = {"C1": 40.0, "C2": 290.0, "temperatures": np.arange(-10.0, 35.0 + 1, 5.0)}
PEG = {"C1": 10.0, "C2": 60.0, "temperatures": np.arange(5.0, 25.0 + 1, 5.0)}
#: DMA sweep: 0.1-100 Hz, log-spaced frequencies per temperature.
SWEEP_LOG10_HZ, SWEEP_POINTS = (-1.0, 2.0), 13
#: Relative noise of the synthetic storage modulus and loss factor.
NOISE_E, NOISE_LOSS = 0.01, 0.02
#: Recovered constants must lie within this many standard errors of the truth.
N_STD = 3.0
#: A meaningful relative standard error lies between these.
REL_STD_RANGE = (1e-4, 0.5)
#: The residual rms must match the noise level (in decades) within this factor: the rms of n = 65-130
#: residuals scatters by ~1 / sqrt(2 n) <= 9 % and the fitted parameters take it down by sqrt(1 - p / n)
#: >= 0.85, so 1.5 is several standard deviations away (measured 0.90-0.99 of the level).
RMS_FACTOR = 1.5
#: Convergence study: degrees tried and the accuracy required at the highest.
STUDY_DEGREES = (3, 5, 7)
STUDY_RTOL = 0.05
#: Cost guard of the joint fit: nfev measured <= 16 (200 seeds, both materials, and from C_start = 2 x truth).
NFEV_BOUND = 60
#: Exactness of the closed-form kernels: round-off only (measured <= 2e-16); 1e-10 where log10 and 10** of
#: arguments up to ~7 decades enter (their rounding, ~eps x 7 x ln 10, measured <= 4e-15).
EXACT_RTOL = 1e-12


def polynomial_storage(x):
    """log10 E (Pa) of a cubic master curve in log10 reduced frequency, increasing with frequency."""
    t = (x - 2.5) / 5.0
    return 8.6 + 0.5 * t + 0.1 * t ** 2 - 0.05 * t ** 3


def polynomial_loss(x):
    """log10 tan delta of a quadratic master curve (a peak)."""
    t = (x - 2.5) / 5.0
    return -1.0 + 0.2 * t - 0.3 * t ** 2


def tanh_storage(x):
    """log10 E: a step of 2 decades over about 8 decades of reduced frequency (glass transition)."""
    return 8.0 + 1.0 * np.tanh((x - 2.5) / 2.0)


def lognormal_loss(x):
    """log10 tan delta: a log-normal peak on a constant background (not a polynomial in log f)."""
    return np.log10(0.02 + 0.3 * np.exp(-0.5 * ((x - 2.5) / 1.5) ** 2))


def dma_sweeps(material, log_storage, log_loss, rng=None):
    """Synthetic DMA data (T, f, E, tan delta) on the master curves shifted by the material's WLF (Eq 5.2, 5.3).

    With ``rng``, E and tan delta get NOISE_E and NOISE_LOSS relative Gaussian noise.
    """
    f = np.logspace(*SWEEP_LOG10_HZ, SWEEP_POINTS)
    T, F = (a.ravel() for a in np.meshgrid(material["temperatures"], f, indexing="ij"))
    x = reduced_log_frequency(F, T, T0, material["C1"], material["C2"])
    E, loss = 10.0 ** log_storage(x), 10.0 ** log_loss(x)
    if rng is not None:
        E = E * (1.0 + NOISE_E * rng.standard_normal(x.size))
        loss = loss * (1.0 + NOISE_LOSS * rng.standard_normal(x.size))
    return T, F, E, loss


# --- kernels --------------------------------------------------------------------------------------

def test_wlf_shift_closed_forms_and_singularity():
    assert wlf_log_shift(T0, T0, 40.0, 290.0) == 0.0
    assert wlf_log_shift(-10.0, T0, 40.0, 290.0) == pytest.approx(40.0 * 35.0 / 255.0, rel=EXACT_RTOL)
    shifts = wlf_log_shift(np.array([5.0, 25.0, 35.0]), T0, 10.0, 60.0)
    np.testing.assert_allclose(shifts, [10.0 * 20.0 / 40.0, 0.0, -10.0 * 10.0 / 70.0], rtol=EXACT_RTOL)
    assert reduced_log_frequency(10.0, -10.0, T0, 40.0, 290.0) == pytest.approx(1.0 + 40.0 * 35.0 / 255.0)
    for T in (-35.0, -40.0):  # C2 + (T - T0) = 0 and < 0
        with pytest.raises(ValueError, match="WLF singularity"):
            wlf_log_shift(T, T0, 40.0, 60.0)


def test_kelvin_voigt_viscosity_and_reynolds_number():
    # Eq 5.1: eta = gamma E / (2 pi f)
    assert kelvin_voigt_viscosity(100e6, 0.1, 100.0) == pytest.approx(0.1 * 100e6 / (2 * math.pi * 100.0))
    np.testing.assert_allclose(kelvin_voigt_viscosity(20e6, np.array([0.1, 0.2]), 1e3),
                               np.array([0.1, 0.2]) * 20e6 / (2 * math.pi * 1e3), rtol=EXACT_RTOL)
    # Re = rho U L / mu: 1000 kg/m^3 x 4.5 mm/s x 2 mm / 0.1 Pa s (the top of Sec 5.1's 0.009-0.09)
    assert reynolds_number(1000.0, 4.5e-3, 2e-3, 0.1) == pytest.approx(0.09, rel=EXACT_RTOL)


def test_master_curve_reproduces_table_nodes():
    rng = np.random.default_rng(SEED)
    x = np.cumsum(rng.uniform(0.2, 1.0, 9)) - 2.0
    E, loss = 10.0 ** rng.uniform(6.0, 9.0, 9), 10.0 ** rng.uniform(-2.0, 0.0, 9)
    E_at, loss_at, extrapolated = master_curve_at(x, E, loss, 10.0 ** x)
    np.testing.assert_allclose(E_at, E, rtol=1e-10)  # log10(10**x) differs from x in the last bits
    np.testing.assert_allclose(loss_at, loss, rtol=1e-10)
    assert not np.any(extrapolated[1:-1])


def test_master_curve_is_exact_for_a_power_law_inside_and_outside():
    x_table = np.linspace(-1.0, 4.0, 6)
    E_of, loss_of = (lambda x: 10.0 ** (7.0 + 0.3 * x)), (lambda x: 10.0 ** (-1.0 - 0.2 * x))
    x = np.array([-3.0, -0.5, 0.37, 2.5, 3.9, 6.2])
    E, loss, extrapolated = master_curve_at(x_table, E_of(x_table), loss_of(x_table), 10.0 ** x)
    # log-log interpolation is exact for a power law: round-off of log10 and 10** at |x| <= 7 (measured 4e-15)
    np.testing.assert_allclose(E, E_of(x), rtol=1e-10)
    np.testing.assert_allclose(loss, loss_of(x), rtol=1e-10)
    np.testing.assert_array_equal(extrapolated, [True, False, False, False, False, True])
    E0, loss0, flag0 = master_curve_at(x_table, E_of(x_table), loss_of(x_table), 1e5)
    assert type(E0) is float and type(loss0) is float and type(flag0) is bool
    assert flag0 and E0 == pytest.approx(E_of(5.0), rel=1e-10)


@pytest.mark.parametrize("table, message", [
    (([0.0], [1e7], [0.1]), "at least 2"),
    (([0.0, 0.0], [1e7, 1e7], [0.1, 0.1]), "strictly increasing"),
    (([0.0, 1.0], [1e7, -1.0], [0.1, 0.1]), "> 0"),
    (([0.0, 1.0], [1e7, 1e7], [0.1]), "one length"),
])
def test_master_curve_rejects_bad_tables(table, message):
    with pytest.raises(ValueError, match=message):
        master_curve_at(*table, 1.0)


# --- the fit ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("material", [PHROZEN, PEG], ids=["phrozen", "peg"])
def test_fit_recovers_the_thesis_constants_from_noisy_sweeps(material):
    T, f, E, loss = dma_sweeps(material, polynomial_storage, polynomial_loss, np.random.default_rng(SEED))
    fit = fit_master_curves(T, f, E, loss, reference_C=T0, degree=4)
    for name in ("C1", "C2"):
        value, std, truth = getattr(fit, name), getattr(fit, f"{name}_std"), material[name]
        assert abs(value - truth) < N_STD * std, (name, value, std)
        assert REL_STD_RANGE[0] < std / value < REL_STD_RANGE[1]
    assert 0.9 < fit.correlation < 1.0  # only the ratio C1 / C2 is sharp
    for quantity, noise in (("storage", NOISE_E), ("loss", NOISE_LOSS)):
        level = noise / math.log(10.0)  # relative noise in decades
        assert level / RMS_FACTOR < fit.residual_rms[quantity] < level * RMS_FACTOR
    assert fit.nfev <= NFEV_BOUND
    assert fit.temperatures_C == tuple(material["temperatures"])
    # each free shift rests on one 13-point sweep: ~0.01 decades of standard error (1-2 % noise on slopes of
    # ~0.1 decade per decade), so 0.05 is ~4.5 of them over 5-10 temperatures (measured 0.024)
    np.testing.assert_allclose(fit.free_shifts, fit.wlf_shifts, atol=0.05)  # decades
    np.testing.assert_allclose(fit.log10_shift(np.array(fit.temperatures_C)), fit.wlf_shifts, rtol=EXACT_RTOL)


def test_fit_on_one_quantity_reports_both_and_C_start_reaches_the_same_optimum():
    T, f, E, loss = dma_sweeps(PEG, polynomial_storage, polynomial_loss, np.random.default_rng(SEED))
    both = fit_master_curves(T, f, E, loss)
    moved = fit_master_curves(T, f, E, loss, C_start=(2 * PEG["C1"], 2 * PEG["C2"]))
    assert moved.C1 == pytest.approx(both.C1, rel=1e-4) and moved.C2 == pytest.approx(both.C2, rel=1e-4)
    assert moved.nfev <= NFEV_BOUND
    storage_only = fit_master_curves(T, f, E, loss, fit_on=("storage",))
    assert storage_only.fit_on == ("storage",)
    assert abs(storage_only.C1 - PEG["C1"]) < N_STD * storage_only.C1_std
    level = NOISE_LOSS / math.log(10.0)
    assert level / RMS_FACTOR < storage_only.residual_rms["loss"] < level * RMS_FACTOR
    curve = storage_only.curve(points=11)
    assert set(curve) == {"log10_f_Hz", "E_Pa", "loss_factor"} and curve["E_Pa"].shape == (11,)
    assert (curve["log10_f_Hz"][0], curve["log10_f_Hz"][-1]) == storage_only.log10_f_range
    assert np.all(curve["loss_factor"] > 0)


@pytest.mark.parametrize("material", [PHROZEN, PEG], ids=["phrozen", "peg"])
def test_fit_converges_with_degree_on_a_physically_shaped_master_curve(material):
    # Noise-free: what remains is the polynomial's error on a tanh step and a log-normal peak.
    T, f, E, loss = dma_sweeps(material, tanh_storage, lognormal_loss)
    fits = [fit_master_curves(T, f, E, loss, degree=degree) for degree in STUDY_DEGREES]
    for name in ("C1", "C2"):
        values = np.array([getattr(fit, name) for fit in fits])
        changes = np.abs(np.diff(values))
        assert np.all(changes[1:] < changes[:-1]), (name, values)
        assert values[-1] == pytest.approx(material[name], rel=STUDY_RTOL)
    assert all(fit.nfev <= NFEV_BOUND for fit in fits)


# --- the IET anchor --------------------------------------------------------------------------------

def test_iet_factor_rescales_the_lowest_frequency_to_the_iet_modulus():
    x = np.linspace(-2.0, 6.0, 9)
    curve = {"log10_f_Hz": x, "E_Pa": 50e6 * 10.0 ** (0.1 * (x + 2.0)), "loss_factor": np.full(x.size, 0.1)}
    factor, anchor = iet_factor(curve, 100e6, 1e-2)
    assert factor == pytest.approx(2.0, rel=EXACT_RTOL) and anchor == pytest.approx(1e-2, rel=EXACT_RTOL)
    factor, anchor = iet_factor(curve, 100e6, frequency_Hz=1e2)
    assert anchor == 1e2 and factor == pytest.approx(100e6 / (50e6 * 10.0 ** 0.4), rel=1e-10)
    with pytest.raises(ValueError, match="outside the master curve"):
        iet_factor(curve, 100e6, frequency_Hz=1e7)
    with pytest.raises(ValueError, match="IET modulus"):
        iet_factor(curve, -1.0, 1.0)


def test_iet_factor_of_a_fit_anchors_its_curve():
    T, f, E, loss = dma_sweeps(PHROZEN, polynomial_storage, polynomial_loss, np.random.default_rng(SEED))
    fit = fit_master_curves(T, f, E, loss)
    assert isinstance(fit, MasterCurveFit)
    factor, anchor = iet_factor(fit, 100e6, 10.0 ** fit.log10_f_range[0])
    assert math.log10(anchor) == pytest.approx(fit.log10_f_range[0])
    assert factor * fit.curve()["E_Pa"][0] == pytest.approx(100e6, rel=1e-10)


# --- bad input -------------------------------------------------------------------------------------

def _good_data():
    return dma_sweeps(PEG, polynomial_storage, polynomial_loss, np.random.default_rng(SEED))


def _with(index, transform):
    data = list(_good_data())
    data[index] = transform(data[index].copy())
    return data


def _set_first(value):
    def transform(a):
        a[0] = value
        return a
    return transform


@pytest.mark.parametrize("data, options, message", [
    (_with(0, lambda a: a[:-1]), {}, "equal lengths"),
    (_with(1, _set_first(-1.0)), {}, "frequency_Hz must be > 0"),
    (_with(2, _set_first(0.0)), {}, "storage_modulus_Pa must be > 0"),
    (_with(3, _set_first(-0.1)), {}, "tan_delta must be > 0"),
    (_with(2, _set_first(np.nan)), {}, "storage_modulus_Pa must be finite"),
    (_with(0, lambda a: np.where(a > 5.0, 10.0, a)), {}, "at least 3 distinct temperatures"),
    (_good_data(), {"degree": 0}, "degree"),
    (_good_data(), {"degree": 9}, "degree"),
    (_good_data(), {"fit_on": ("phase",)}, "fit_on"),
    (_good_data(), {"C_start": (40.0, 10.0)}, "C_start"),
])
def test_bad_input_raises_naming_the_problem(data, options, message):
    with pytest.raises(ValueError, match=message):
        fit_master_curves(*data, **options)


def test_too_few_points_raise_but_three_temperatures_suffice():
    sweeps = [a.reshape(PEG["temperatures"].size, SWEEP_POINTS) for a in _good_data()]
    with pytest.raises(ValueError, match="too few"):  # 10 points x 2 quantities, 4 shifts + 2 x 9 coefficients
        fit_master_curves(*(a[:, :2].ravel() for a in sweeps), degree=8)
    three = fit_master_curves(*(a[::2].ravel() for a in sweeps))  # 5, 15, 25 degC
    assert abs(three.C1 - PEG["C1"]) < N_STD * three.C1_std


def test_shifts_that_grow_with_temperature_are_a_solver_error():
    # C1 < 0: the warm sweeps lie at higher reduced frequency, which no WLF with C1 > 0 describes.
    anti = dict(PEG, C1=-PEG["C1"])
    with pytest.raises(SolverError, match="WLF start failed"):
        fit_master_curves(*dma_sweeps(anti, polynomial_storage, polynomial_loss, np.random.default_rng(SEED)))
