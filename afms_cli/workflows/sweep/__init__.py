"""afms sweep: parameter sweeps, maps and design optimisation over any point model."""
