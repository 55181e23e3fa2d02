from dataclasses import dataclass


@dataclass
class ControllerConfig:
    """Quadrotor plant and MPCC controller (Sec. IV)."""

    control_period_s: float = 0.01
