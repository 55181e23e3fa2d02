from dataclasses import dataclass


@dataclass
class PerceptionConfig:
    """Image-text encoder and prompt-to-frame retrieval (paper Sec. III-A)."""

    # Encoder backend: "lit" (offline default), "open_clip", "hf".
    encoder: str = "lit"
    # Frames retrieved per waypoint description.
    top_k: int = 3
