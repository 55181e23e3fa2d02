from dataclasses import dataclass


@dataclass
class PlannerConfig:
    """A*, corridor and time-optimal gate traversal (Sec. III-C)."""

    safety_margin_m: float = 0.25
