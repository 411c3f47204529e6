"""The head case file: the fluid, the head and the acoustic actuation (Sec 3.2)."""

from __future__ import annotations


from pydantic import model_validator

from afms_cli.schema.section import Section, Title

from afms_cli.schema.common import Actuation, Fluid, Head, HeadCoefficients

class HeadCase(Section):
    """Case of `afms head`: the fluid and the acoustic drive of the head (Sec 3.2)."""

    title: Title | None = None
    fluid: Fluid
    head: Head | None = None
    actuation: Actuation

    @model_validator(mode="after")
    def _driven(self):
        if not isinstance(self.actuation.head_motion, HeadCoefficients):
            raise ValueError("afms head needs actuation.head_motion as a preset or {K_u, K_theta, phi_h}")
        return self
