"""Head-response coefficients of Table 3-1, available by name in case files.

Droplet-like head of Kaynak et al. (r1 = 25 um, r2 = 12.5 um, D = 25 um), 3D FEM of Sec 3.2, fitted
over p = 60-300 kPa and f = 0.75-3.75 MHz. K_u is printed in um/(Pa s), K_theta in rad/(Pa s)
(NOTES.md); y0a = K_u p / f, theta0a = K_theta p / f (Eq 3.2).
"""

from __future__ import annotations

from types import MappingProxyType

#: name -> (K_u in m/(Pa s), K_theta in rad/(Pa s), phi_h in deg, incidence angle phi_i in deg)
HEAD_RESPONSE_PRESETS = MappingProxyType(
    {
        "droplet-phi90": (0.419e-6, 0.00363, 180.0, 90.0),
        "droplet-phi89.983": (0.416e-6, 0.00360, 179.973, 89.983),
        "droplet-phi90.017": (0.407e-6, 0.00361, 180.011, 90.017),
    }
)

#: Range of pressure (Pa) and frequency (Hz) over which Table 3-1 was fitted (Sec 3.2).
PRESET_PRESSURE_RANGE = (60e3, 300e3)
PRESET_FREQUENCY_RANGE = (0.75e6, 3.75e6)
