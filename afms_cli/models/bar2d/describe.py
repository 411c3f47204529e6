"""What `afms bar2d` prints under its first line: the headline figures (a tethered run: its thrust)."""

from __future__ import annotations

from afms_cli.models.base import headline

#: Headline keys not printed for a tethered run (it reports thrust_N): its velocity is ~0 and its heading
#: noise (they stay in --json and summary.json).
MEANINGLESS_WHEN_HELD = ("V_ave_um_s", "V_x_um_s", "V_y_um_s", "heading_deg")


def describe(result: dict, entry) -> list[str]:
    """The printed lines of a bar2d run (entry: its registry entry, for the shown keys)."""
    lines = headline(result, entry.shown_keys, MEANINGLESS_WHEN_HELD if "thrust_N" in result else ())
    source = (result.get("drag") or {}).get("K_source")
    if source:  # K calibrated against a reference model (K: {from: stokes2d})
        lines.append(f"  K = {result['drag']['K']:.6g} from {source['from']} [{source['run']}]: V_CRFT "
                     f"{source['V_model_um_s']:.6g} um/s against {source['V_reference_um_s']:.6g} over periods "
                     f"{source['window_periods'][0]:g}-{source['window_periods'][1]:g}")
    return lines
