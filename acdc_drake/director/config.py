from dataclasses import dataclass


@dataclass
class DirectorConfig:
    """Language-model director: environment summary, waypoint descriptions,
    frame choice and ordering (paper Sec. III-A)."""

    # Number of waypoint descriptions to write; 0 lets the director choose.
    num_waypoints: int = 0
