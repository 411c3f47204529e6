"""What `afms steer` prints under its first line: the final heading, the path, the waypoints."""

from __future__ import annotations


def describe(result: dict, entry=None) -> list[str]:
    """The printed lines of a run (entry: its registry entry, unused)."""
    lines: list[str] = []
    lines.append(f"  final heading {result['final_heading_deg']:.2f} deg, body angle {result['final_body_angle_deg']:.2f} deg, "
                 f"path {result['path_length_um']:.1f} um over {result['periods']} periods")
    if "waypoints" in result:
        lines.append(f"  waypoints reached: {result['waypoints_reached']} of {result['waypoints']} (periods "
                     f"{result['periods_to_waypoints']}), largest cross-track error {result['max_cross_track_um']:.1f} um")
    return lines
