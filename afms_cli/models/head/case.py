"""The head case file: the fluid, the head and the acoustic actuation (Sec 3.2).

Owns `HeadCase`, the schema `afms head` validates a case file against (the registry's case_model); its
sections come from afms_cli.schema.common. No file I/O and no solving.
"""

from __future__ import annotations

from pydantic import model_validator

from afms_cli.schema.common import Actuation, Fluid, Head, HeadCoefficients
from afms_cli.schema.section import Section, Title


class HeadCase(Section):
    """Case of `afms head`: the fluid and the acoustic drive of the head (Sec 3.2).

    Attributes
    ----------
    title : Title or None
    fluid : Fluid
        Density and sound speed of the plane wave's medium (Eq 3.1, 3.3).
    head : Head or None
        Its radius, if given, is checked against the acoustic wavelength.
    actuation : Actuation
        Frequency or band, pressure or intensity, and head_motion as a Table 3-1 preset or
        {K_u, K_theta, phi_h} (Eq 3.2); prescribed amplitudes are refused.
    """

    title: Title | None = None
    fluid: Fluid
    head: Head | None = None
    actuation: Actuation

    @model_validator(mode="after")
    def _driven(self):
        if not isinstance(self.actuation.head_motion, HeadCoefficients):
            raise ValueError("afms head needs actuation.head_motion as a preset or {K_u, K_theta, phi_h}")
        return self
