"""The scene types the generator knows, and the fixed seed of each default
scene.  Seeds >= HELD_OUT_SEED_START are never used for training."""

SCENE_KINDS = ("cottage", "restaurant", "luxury")
DEFAULT_SEEDS = {"cottage": 0, "restaurant": 0, "luxury": 0}
HELD_OUT_SEED_START = 1000
