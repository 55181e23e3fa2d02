"""Embedded procedural indoor scenes, rendering and traversability."""

from acdc_drake.scene.kinds import DEFAULT_SEEDS, HELD_OUT_SEED_START, SCENE_KINDS  # noqa: F401
from acdc_drake.scene.model import Light, Material, Room, SceneModel, SceneObject  # noqa: F401


def load_scene(name: str, seed: int | None = None) -> SceneModel:
    """The scene `name` ("cottage", "restaurant", "luxury"), generated
    deterministically from `seed` (default: the scene's fixed seed)."""
    from acdc_drake.core.errors import AcdcInputError
    from acdc_drake.scene.generator import generate_scene

    if name not in SCENE_KINDS:
        raise AcdcInputError(f"unknown scene {name!r}: choose one of {', '.join(SCENE_KINDS)}")
    return generate_scene(name, DEFAULT_SEEDS[name] if seed is None else int(seed))
