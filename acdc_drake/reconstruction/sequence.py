"""An exploration scan on disk: frames, optional depth, poses, odometry.

`ScanSequence` is what the reconstruction consumes, whether the frames were
rendered from a simulated scene or come from a real camera (the ICL-NUIM
living room).  Loaders validate everything where it enters: an empty or
unreadable folder, a pose count that does not match the frames, or too few
frames raise `AcdcInputError` naming the input.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from acdc_drake.core.errors import AcdcInputError

IMAGE_SUFFIXES = (".jpg", ".jpeg", ".png")


@dataclass
class LidarSweeps:
    """LIDAR-like depth views rigidly mounted on the scanning rig."""

    frames: np.ndarray  # (S,) camera frame index of each sweep
    T_C_view: np.ndarray  # (S, V, 4, 4) pose of each view in the camera frame
    K: np.ndarray  # 3x3 intrinsics of the views
    depth_dir: Path  # depth PNGs "<sweep>_<view>.png" (mm)
    depth_scale: float = 1000.0

    def depth_path(self, sweep: int, view: int) -> Path:
        return self.depth_dir / f"{sweep:05d}_{view}.png"

    def read_depth(self, sweep: int, view: int) -> np.ndarray:
        import cv2

        d = cv2.imread(str(self.depth_path(sweep, view)), cv2.IMREAD_UNCHANGED)
        if d is None:
            raise AcdcInputError(f"LIDAR depth image {self.depth_path(sweep, view)} cannot be read: re-run the scan")
        return d.astype(np.float32) / self.depth_scale


@dataclass
class ScanSequence:
    name: str
    image_dir: Path
    image_names: list[str]  # file names inside image_dir, in time order
    K: np.ndarray  # 3x3 pinhole intrinsics (px)
    width: int
    height: int
    rate_hz: float
    # Relative odometry poses T_{i,i+1} (N-1, 4, 4): the localisation prior.
    odometry: np.ndarray
    # Pose of frame 0 in the world (fixes the gauge of the fused trajectory).
    T_W0: np.ndarray = field(default_factory=lambda: np.eye(4))
    # Ground-truth / reference trajectory T_WC (N, 4, 4), for evaluation only.
    reference_T_WC: np.ndarray | None = None
    # Depth images (16-bit PNG, `depth_scale` units per metre), one per frame.
    depth_paths: list[Path] | None = None
    depth_scale: float = 1000.0
    lidar: LidarSweeps | None = None

    @property
    def num_frames(self) -> int:
        return len(self.image_names)

    def image_path(self, i: int) -> Path:
        return self.image_dir / self.image_names[i]

    def read_color(self, i: int) -> np.ndarray:
        import cv2

        img = cv2.imread(str(self.image_path(i)), cv2.IMREAD_COLOR)
        if img is None:
            raise AcdcInputError(f"image {self.image_path(i)} cannot be read: replace or remove it")
        return img[:, :, ::-1].copy()

    def read_depth(self, i: int) -> np.ndarray:
        """Depth (m) of frame i as float32, 0 where invalid."""
        import cv2

        if self.depth_paths is None:
            raise AcdcInputError(f"scan {self.name!r} has no depth images: pass a depth folder")
        d = cv2.imread(str(self.depth_paths[i]), cv2.IMREAD_UNCHANGED)
        if d is None:
            raise AcdcInputError(f"depth image {self.depth_paths[i]} cannot be read: replace it")
        return d.astype(np.float32) / self.depth_scale

    def content_hash(self) -> str:
        """Hash of the frames' bytes, intrinsics and odometry (cache key)."""
        h = hashlib.sha256()
        for i in range(self.num_frames):
            h.update(self.image_names[i].encode())
            h.update(self.image_path(i).read_bytes())
            if self.depth_paths is not None:
                h.update(self.depth_paths[i].read_bytes())
        if self.lidar is not None:
            h.update(np.round(self.lidar.T_C_view, 9).tobytes())
            for s in range(len(self.lidar.frames)):
                for v in range(self.lidar.T_C_view.shape[1]):
                    h.update(self.lidar.depth_path(s, v).read_bytes())
        h.update(np.round(self.K, 6).tobytes())
        h.update(np.round(self.odometry, 9).tobytes())
        h.update(np.round(self.T_W0, 9).tobytes())
        return h.hexdigest()[:16]


def list_images(folder: Path) -> list[str]:
    """Sorted image file names in `folder`; AcdcInputError if none."""
    folder = Path(folder)
    if not folder.is_dir():
        raise AcdcInputError(f"image folder {folder} does not exist: pass a folder of .jpg/.png frames")
    names = sorted(p.name for p in folder.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES)
    if not names:
        raise AcdcInputError(f"image folder {folder} holds no .jpg/.png frames: pass a folder with the scan's frames")
    return names


def check_images_readable(folder: Path, names: list[str]) -> tuple[int, int]:
    """Decode every frame; returns (width, height).  AcdcInputError names
    the first unreadable frame or one whose size differs."""
    import cv2

    size = None
    for name in names:
        img = cv2.imread(str(Path(folder) / name), cv2.IMREAD_UNCHANGED)
        if img is None:
            raise AcdcInputError(f"frame {Path(folder) / name} cannot be read as an image: replace or remove it")
        hw = img.shape[:2]
        if size is None:
            size = hw
        elif hw != size:
            raise AcdcInputError(
                f"frame {Path(folder) / name} is {hw[1]}x{hw[0]} but earlier frames are {size[1]}x{size[0]}: "
                "all frames of a scan must have one size"
            )
    return size[1], size[0]


def read_open3d_log(path: Path) -> np.ndarray:
    """Camera-to-world poses (N, 4, 4) from an Open3D .log trajectory
    (per frame a header line "i i i+1" then four matrix rows)."""
    path = Path(path)
    if not path.is_file():
        raise AcdcInputError(f"trajectory file {path} does not exist: pass an Open3D .log trajectory")
    rows = [line.split() for line in path.read_text().splitlines() if line.strip()]
    if not rows:
        raise AcdcInputError(f"trajectory file {path} is empty: pass an Open3D .log with one pose per frame")
    if len(rows) % 5 != 0:
        raise AcdcInputError(f"trajectory file {path} is not in Open3D .log format (5 lines per pose)")
    poses = []
    try:
        for k in range(0, len(rows), 5):
            poses.append(np.array([[float(v) for v in rows[k + r]] for r in range(1, 5)]))
    except ValueError as e:
        raise AcdcInputError(f"trajectory file {path} has a non-numeric pose entry near line {k + 1}: {e}") from None
    T = np.stack(poses)
    if T.shape[1:] != (4, 4):
        raise AcdcInputError(f"trajectory file {path}: every pose must be a 4x4 matrix")
    return T


def pinhole_K(focal_px: float, width: int, height: int) -> np.ndarray:
    return np.array([[focal_px, 0, (width - 1) / 2], [0, focal_px, (height - 1) / 2], [0, 0, 1.0]])


def load_image_sequence(
    image_dir: Path,
    reference_T_WC: np.ndarray,
    focal_px: float,
    rate_hz: float,
    odometry_config,
    depth_dir: Path | None = None,
    depth_scale: float = 1000.0,
    min_frames: int = 10,
    name: str | None = None,
) -> ScanSequence:
    """A real image sequence with a reference trajectory.

    The odometry prior is *simulated* from the reference trajectory with
    the seeded noise and drift of `odometry_config` (real data sets rarely
    ship raw LIDAR/IMU odometry); the reference stays for evaluation.
    """
    from acdc_drake.reconstruction.odometry import simulate_odometry

    image_dir = Path(image_dir)
    names = list_images(image_dir)
    reference_T_WC = np.asarray(reference_T_WC, dtype=float)
    if len(reference_T_WC) != len(names):
        raise AcdcInputError(
            f"{len(names)} frames in {image_dir} but {len(reference_T_WC)} poses in the trajectory: "
            "pass one pose per frame"
        )
    if len(names) < min_frames:
        raise AcdcInputError(
            f"only {len(names)} frames in {image_dir}; at least {min_frames} are needed to reconstruct a scan"
        )
    width, height = check_images_readable(image_dir, names)
    depth_paths = None
    if depth_dir is not None:
        depth_names = list_images(Path(depth_dir))
        if len(depth_names) != len(names):
            raise AcdcInputError(
                f"{len(names)} frames but {len(depth_names)} depth images in {depth_dir}: pass one depth image per frame"
            )
        depth_paths = [Path(depth_dir) / n for n in depth_names]
    return ScanSequence(
        name=name or image_dir.parent.name,
        image_dir=image_dir,
        image_names=names,
        K=pinhole_K(focal_px, width, height),
        width=width,
        height=height,
        rate_hz=rate_hz,
        odometry=simulate_odometry(reference_T_WC, rate_hz, odometry_config),
        T_W0=reference_T_WC[0].copy(),
        reference_T_WC=reference_T_WC,
        depth_paths=depth_paths,
        depth_scale=depth_scale,
    )


def load_icl_livingroom(root: Path, odometry_config, min_frames: int = 10) -> ScanSequence:
    """The ICL-NUIM living room as shipped in ../shared (DESIGN.md sec. 4):
    image/*.jpg, depth/*.png (mm), test_scene/trajectory.log; f = 525 px
    (pycolmap's self-calibration gives 528.8, so the 525 convention holds),
    30 Hz."""
    root = Path(root)
    return load_image_sequence(
        root / "image",
        read_open3d_log(root / "test_scene" / "trajectory.log"),
        focal_px=525.0,
        rate_hz=30.0,
        odometry_config=odometry_config,
        depth_dir=root / "depth",
        depth_scale=1000.0,
        min_frames=min_frames,
        name="icl_livingroom",
    )
