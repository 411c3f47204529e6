"""Shared helpers, seeds and swimmers of the test suite (import them: `from tests.helpers import ...`).

Fixtures are in conftest.py; everything a test imports by name is here (pytest advises against importing
conftest).
"""

from __future__ import annotations

from pathlib import Path

import yaml

#: Seed of every random test (a test needing several streams offsets it: SEED + n).
SEED = 20261214

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "configs"

#: A small, fast dimensional case (the Table 3-3 initial swimmer at one frequency).
INITIAL_SWIMMER = {
    "fluid": {"viscosity": "0.02 Pa*s"},
    "head": {"radius": "25 um"},
    "flagellum": {"length": "250 um", "diameter_ratio": 0.1},
    "material": {"youngs_modulus": "200 MPa", "density": "1200 kg/m^3", "loss_factor": 0},
    "actuation": {"frequency": "1.94 MHz", "pressure": "60 kPa", "head_motion": "droplet-phi90"},
    "numerics": {"modes": 16},
}

#: The Sec 3.9 swimmer (tapered, non-resonant).
SEC39_SWIMMER = {
    "fluid": {"viscosity": "1 Pa*s"},
    "head": {"radius": "25 um"},
    "flagellum": {"length": "180 um", "diameter": "25 um", "taper": 0.9, "taper_power": 1},
    "material": {"youngs_modulus": "10 MPa", "density": "1200 kg/m^3", "loss_factor": 5},
    "actuation": {"frequency": "4600 Hz", "head_motion": {"y0a": "12 um", "theta0a": "0 rad", "phi_h": "180 deg"}},
}


def invoke(app, *args):
    """Run the CLI in-process (typer's CliRunner) with the arguments as strings."""
    from typer.testing import CliRunner

    return CliRunner().invoke(app, [str(a) for a in args])


def assert_refused(result, expected: str, runs=None) -> None:
    """A CLI result refused as bad input: exit 2, one 'error:' line naming `expected`, no traceback, and
    (when `runs` is given) nothing written there."""
    assert result.exit_code == 2, result.output
    lines = [line for line in result.stderr.splitlines() if line.startswith("error:")]
    assert len(lines) == 1 and expected in lines[0], result.stderr
    assert "Traceback" not in result.output
    if runs is not None:
        assert not runs.exists()


def validated(raw: dict):
    """The single validated Beam1DCase of a raw mapping."""
    from afms_cli.inputs.expand import load_case
    from afms_cli.models.beam1d.case import Beam1DCase

    return load_case(raw, Beam1DCase).points[0].case


def write_yaml(folder: Path, data, name: str = "case.yaml") -> Path:
    """`data` written as a YAML file in `folder` (a mapping, keys in their order; a str as it is); its path."""
    path = Path(folder) / name
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False))
    return path


def magnet_turn(swimmer: dict, runs_root: Path, force: str, moment: str, extra: dict | None = None) -> list[float]:
    """afms steer of `swimmer` for 2 periods, the head force along 90 deg and a magnet's field along 60 deg,
    without the field and at 5 mT: the final body angles (deg). Each run is checked finite and moving."""
    import math

    from afms_cli import api

    angles = []
    for strength in ("0 mT", "5 mT"):
        spec = {"swimmer": swimmer, "periods": 2, "magnet": {"moment": moment}, **(extra or {}),
                "schedule": [{"actuator": "acoustic_force", "periods": [0, 2], "value": force},
                             {"actuator": "acoustic_angle", "periods": [0, 2], "value": "90 deg"},
                             {"actuator": "field_angle", "periods": [0, 2], "value": "60 deg"},
                             {"actuator": "field_strength", "periods": [0, 2], "value": strength}]}
        result = api.steer(spec, runs_root=Path(runs_root) / strength.replace(" ", "")).result
        assert result["displacement_um"] > 0 and math.isfinite(result["final_body_angle_deg"])
        angles.append(result["final_body_angle_deg"])
    return angles
