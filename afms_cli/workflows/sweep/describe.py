"""What `afms sweep` prints under its first line: the points, the best point, the optimum."""

from __future__ import annotations


def describe(result: dict, entry=None) -> list[str]:
    """The printed lines of a run (entry: its registry entry, unused)."""
    lines: list[str] = []
    lines.append(f"  {result['points']} points ({result['points_computed']} computed now, {result['points_cached']} stored), "
                 f"{result['points_failed']} failed; table: {result['table']}")
    best = result.get("best")
    if best:
        lines.append(f"  best point by {best['ranked_by']}: " + ", ".join(
                     f"{key} = {value:.6g}" for key, value in best.items() if isinstance(value, float)))
    optimum = result.get("optimum")
    if optimum:
        lines.append(f"  optimum: {optimum['objective']} = {optimum['value']:.6g} after {optimum['evaluations']} evaluations, "
                     f"{optimum['generations']} generations ({optimum['message']})")
        lines.append("  at " + ", ".join(f"{path} = {value:.6g}" for path, value in optimum["parameters"].items()))
    return lines
