"""Vehicle parameter files (`models/vehicle/*.yaml`) and the rotor mixer."""



import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from acdc_drake.core.errors import AcdcInputError

VEHICLE_DIR = Path(__file__).resolve().parents[2] / "models" / "vehicle"


@dataclass
class VehicleParams:
    """A four-rotor vehicle.  Body frame: x forward, y left, z up; rotor i
    sits at `rotor_positions_m[i]` (x, y) and pushes along body +z with
    thrust T_i; its reaction torque about body z is
    `rotor_spin[i] * torque_coefficient_m * T_i`."""

    name: str = "unnamed"
    mass_kg: float = 0.65
    gravity_m_s2: float = 9.81
    inertia_kgm2: list[float] = field(default_factory=lambda: [0.0021, 0.0021, 0.0037])
    rotor_positions_m: list[list[float]] = field(
        default_factory=lambda: [[0.0884, 0.0884], [0.0884, -0.0884], [-0.0884, -0.0884], [-0.0884, 0.0884]]
    )
    rotor_spin: list[float] = field(default_factory=lambda: [1.0, -1.0, 1.0, -1.0])
    arm_length_m: float = 0.125
    rotor_radius_m: float = 0.0635
    rotor_thrust_min_n: float = 0.15
    rotor_thrust_max_n: float = 4.0
    torque_coefficient_m: float = 0.016
    motor_time_constant_s: float = 0.025
    linear_drag_n_s_m: list[float] = field(default_factory=lambda: [0.1, 0.1, 0.18])
    body_rate_max_rad_s: list[float] = field(default_factory=lambda: [6.0, 6.0, 3.0])
    collision_radius_m: float = 0.2

    def __post_init__(self):
        self.validate()

    def validate(self) -> None:
        where = f"vehicle {self.name!r}"
        if not self.mass_kg > 0:
            raise AcdcInputError(f"{where}: mass_kg must be positive, got {self.mass_kg}")
        if len(self.inertia_kgm2) != 3 or min(self.inertia_kgm2) <= 0:
            raise AcdcInputError(f"{where}: inertia_kgm2 must be three positive numbers, got {self.inertia_kgm2}")
        if len(self.rotor_positions_m) != 4 or any(len(r) != 2 for r in self.rotor_positions_m):
            raise AcdcInputError(f"{where}: rotor_positions_m must list four [x, y] pairs")
        if len(self.rotor_spin) != 4:
            raise AcdcInputError(f"{where}: rotor_spin must have four entries (+1 or -1)")
        if not 0 <= self.rotor_thrust_min_n < self.rotor_thrust_max_n:
            raise AcdcInputError(
                f"{where}: need 0 <= rotor_thrust_min_n < rotor_thrust_max_n, got "
                f"{self.rotor_thrust_min_n}, {self.rotor_thrust_max_n}"
            )
        if 4 * self.rotor_thrust_max_n <= self.mass_kg * self.gravity_m_s2:
            raise AcdcInputError(
                f"{where}: four rotors at {self.rotor_thrust_max_n} N cannot lift {self.mass_kg} kg; "
                "raise rotor_thrust_max_n or lower mass_kg"
            )
        if not self.motor_time_constant_s > 0:
            raise AcdcInputError(f"{where}: motor_time_constant_s must be positive")
        if len(self.linear_drag_n_s_m) != 3 or len(self.body_rate_max_rad_s) != 3:
            raise AcdcInputError(f"{where}: linear_drag_n_s_m and body_rate_max_rad_s need three entries")
        if np.linalg.matrix_rank(self.mixer()) < 4:
            raise AcdcInputError(f"{where}: the rotor layout cannot produce independent thrust and torques")

    # -- derived quantities -------------------------------------------------
    def inertia(self) -> np.ndarray:
        return np.diag(self.inertia_kgm2)

    def mixer(self) -> np.ndarray:
        """4x4 matrix taking rotor thrusts to [total thrust, tau_x, tau_y, tau_z]."""
        r = np.asarray(self.rotor_positions_m, dtype=float)
        return np.vstack(
            [np.ones(4), r[:, 1], -r[:, 0], self.torque_coefficient_m * np.asarray(self.rotor_spin, dtype=float)]
        )

    def hover_thrust_n(self) -> float:
        return self.mass_kg * self.gravity_m_s2 / 4.0

    def scaled(self, **changes) -> "VehicleParams":
        return dataclasses.replace(self, **changes)


def vehicle_path(vehicle: str) -> Path:
    """The YAML file of `vehicle`: a name under models/vehicle/ or a path."""
    candidate = Path(vehicle)
    if candidate.suffix in (".yaml", ".yml"):
        return candidate
    return VEHICLE_DIR / f"{vehicle}.yaml"


def load_vehicle(vehicle: str = "indoor_quad") -> VehicleParams:
    """Load a vehicle file; a missing or malformed file is an AcdcInputError."""
    from pydrake.common.yaml import yaml_load_typed

    path = vehicle_path(vehicle)
    if not path.is_file():
        known = sorted(p.stem for p in VEHICLE_DIR.glob("*.yaml"))
        raise AcdcInputError(f"vehicle {vehicle!r}: no file {path}; use one of {known} or a path to a YAML file")
    try:
        params = yaml_load_typed(schema=VehicleParams, filename=str(path))
    except AcdcInputError:
        raise
    except Exception as exc:  # yaml_load_typed raises RuntimeError with the field name
        raise AcdcInputError(f"vehicle file {path}: {exc}") from None
    params.validate()
    return params
