"""Embedded procedural indoor scenes, rendering and traversability."""

from acdc_drake.scene.model import Light, Material, Room, SceneModel, SceneObject  # noqa: F401

# The scene types the generator knows, and the fixed seed of each default
# scene.  Seeds >= HELD_OUT_SEED_START are never used for training.
SCENE_KINDS = ("cottage", "restaurant", "luxury")
DEFAULT_SEEDS = {"cottage": 0, "restaurant": 0, "luxury": 0}
HELD_OUT_SEED_START = 1000


def load_scene(name: str, seed: int | None = None) -> SceneModel:
    """The scene `name` ("cottage", "restaurant", "luxury"), generated
    deterministically from `seed` (default: the scene's fixed seed)."""
    from acdc_drake.core.errors import AcdcInputError
    from acdc_drake.scene.generator import generate_scene

    if name not in SCENE_KINDS:
        raise AcdcInputError(f"unknown scene {name!r}: choose one of {', '.join(SCENE_KINDS)}")
    return generate_scene(name, DEFAULT_SEEDS[name] if seed is None else int(seed))
