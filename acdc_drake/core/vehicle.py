"""The vehicle: its parameter files (`models/vehicle/*.yaml`, `VehicleParams`,
what the controller flies) and `QuadrotorModel`, the rigid-body parameters
the planner's flatness map needs, with the rotor mixer both share.

No `from __future__ import annotations` here: Drake's typed YAML loader
reads the dataclass field types at run time."""

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.paths import REPO_ROOT

VEHICLE_DIR = REPO_ROOT / "models" / "vehicle"


def rotor_mixer(x, y, spin, torque_coefficient: float) -> np.ndarray:
    """4x4 matrix taking the thrusts of rotors at body (x, y) with spin
    signs `spin` to [total thrust, tau_x, tau_y, tau_z]."""
    return np.vstack([np.ones(4), y, -x, torque_coefficient * np.asarray(spin, dtype=float)])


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
        return rotor_mixer(r[:, 0], r[:, 1], self.rotor_spin, self.torque_coefficient_m)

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


@dataclass
class QuadrotorModel:
    """Rigid-body parameters of an X-configuration quadrotor."""

    mass_kg: float = 0.85
    gravity: float = 9.8066
    inertia: tuple[float, float, float] = (0.001, 0.001, 0.0017)  # principal (kg m^2)
    arm_length_m: float = 0.15
    arm_angle_deg: float = 45.0  # angle of the arms from the body x axis
    torque_coefficient: float = 0.05  # yaw torque per newton of rotor thrust (m)
    # Explicit rotor layout (body x, y per rotor) and spin signs; when empty
    # the rotors sit at arm_length_m along angles +b, 180-b, 180+b, -b.
    rotor_positions: tuple = ()
    rotor_spin: tuple = (1.0, -1.0, 1.0, -1.0)

    def allocation(self) -> np.ndarray:
        """4x4 matrix A with [collective thrust; tau_x; tau_y; tau_z] = A @ rotor_thrusts."""
        if len(self.rotor_positions):
            r = np.asarray(self.rotor_positions, dtype=float)
            x, y = r[:, 0], r[:, 1]
        else:
            b = np.deg2rad(self.arm_angle_deg)
            angles = np.array([b, np.pi - b, np.pi + b, -b])
            x = self.arm_length_m * np.cos(angles)
            y = self.arm_length_m * np.sin(angles)
        return rotor_mixer(x, y, self.rotor_spin, self.torque_coefficient)


def model_from_vehicle(vehicle: VehicleParams) -> QuadrotorModel:
    """The planner's model of a vehicle file that the controller flies."""
    return QuadrotorModel(
        mass_kg=vehicle.mass_kg,
        gravity=vehicle.gravity_m_s2,
        inertia=tuple(vehicle.inertia_kgm2),
        arm_length_m=vehicle.arm_length_m,
        torque_coefficient=vehicle.torque_coefficient_m,
        rotor_positions=tuple(tuple(r) for r in vehicle.rotor_positions_m),
        rotor_spin=tuple(vehicle.rotor_spin),
    )
