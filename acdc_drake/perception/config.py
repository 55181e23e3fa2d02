from dataclasses import dataclass, field


@dataclass
class PerceptionConfig:
    """Image-text encoder and prompt-to-frame retrieval (paper Sec. III-A)."""

    # Encoder backend: "lit" (offline default: frozen EfficientNet-Lite0 and
    # MiniLM towers with trained projection heads), "open_clip" or "hf"
    # (Hugging Face transformers CLIP/SigLIP; both need internet once to
    # download weights).
    encoder: str = "lit"
    # Frames retrieved per waypoint description (the candidate set C_k).
    top_k: int = 3
    # Directory with the trained LiT heads (`lit_heads.pt`); relative paths
    # are taken from the repository root.
    lit_heads_dir: str = "models/encoder"
    # Precision of the frozen image tower: "bfloat16" (the committed heads
    # were trained on its features; fast only on CPUs with AMX/AVX512-BF16,
    # elsewhere torch emulates it several times slower), "float32", or
    # "auto": bfloat16 where the CPU has it natively, else float32 (features
    # within a cosine of 0.99 of bfloat16's).
    lit_tower_dtype: str = "auto"
    # Images per forward pass of the image tower.
    batch_size: int = 32
    # Torch CPU threads for the encoders; 0 leaves torch's default.
    num_threads: int = 2
    # OpenCLIP model name and pretrained tag (open_clip.list_pretrained()).
    open_clip_model: str = "ViT-B-32"
    open_clip_pretrained: str = "laion2b_s34b_b79k"
    # Hugging Face model id or local directory of a CLIP or SigLIP checkpoint.
    hf_model: str = "google/siglip-base-patch16-224"
    # Cache image embeddings of a scan on disk (keyed by frames + encoder).
    cache_embeddings: bool = True


@dataclass
class EncoderTrainingConfig:
    """How `acdc train-encoder` builds its (render, caption) pairs and trains
    the LiT projection heads.  Seeds >= HELD_OUT_SEED_START are refused."""

    scene_kinds: list[str] = field(default_factory=lambda: ["cottage", "restaurant", "luxury"])
    # Generator seeds of the training scenes (procedural variations).
    scene_seeds: list[int] = field(default_factory=lambda: [1, 2, 3, 4, 5, 6])
    # Camera poses rendered per scene.
    views_per_scene: int = 150
    # Render size of the training images (the tower sees 224x288 anyway).
    render_width: int = 320
    render_height: int = 240
    # Camera height range above the floor and minimum clearance (m).
    height_min_m: float = 1.0
    height_max_m: float = 1.8
    min_clearance_m: float = 0.4
    # Standard deviation of the camera pitch (deg), clipped at 2 sigma.
    pitch_std_deg: float = 8.0
    # Also train on left-right mirrored images with mirrored captions.
    mirror_augment: bool = True
    # Projection heads.
    embed_dim: int = 256
    hidden_dim: int = 256
    # Optimiser.
    epochs: int = 60
    batch_size: int = 256
    learning_rate: float = 1e-3
    weight_decay: float = 1e-4
    initial_temperature: float = 0.07
    # Fraction of training images kept aside for validation metrics.
    validation_fraction: float = 0.1
    seed: int = 0
