from dataclasses import dataclass


@dataclass
class ReconstructionConfig:
    """Exploration scan and reconstruction front end (paper Sec. III inputs)."""

    # Render from the ground-truth scene ("ground_truth") or from the mesh
    # reconstructed from the scan ("reconstructed_mesh").
    render_source: str = "ground_truth"
