from dataclasses import dataclass


@dataclass
class RefinementConfig:
    """Preference-based Bayesian optimisation of each waypoint (Sec. III-B)."""

    iterations: int = 100
