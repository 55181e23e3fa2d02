"""Onboard camera footage rendered from a flown trajectory."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from acdc_drake.control.dynamics import quat_to_rotation, quat_yaw
from acdc_drake.core.camera import CameraIntrinsics, camera_pose, camera_rotation


# x264's "veryfast" preset: at the same quality setting the footage has the
# same size and sharpness (PSNR within 0.1 dB of the default preset on scan
# frames) for about a third of the encoder's CPU, which on two cores the
# flight's simulation and the footage's rendering share.
X264_PARAMS = ("-preset", "veryfast")


def onboard_camera_poses(flight, fps: float = 30.0, gimbal: bool = True, camera_pitch_rad: float = 0.0,
                         camera_offset_B=(0.08, 0.0, -0.01)) -> tuple[np.ndarray, list[RigidTransform]]:
    """Camera poses X_WC at `fps` along a flight.

    gimbal=True: a stabilising gimbal keeps roll and pitch level (the
    camera's pitch is `camera_pitch_rad`) and follows the body yaw, like a
    cinematography drone.  gimbal=False: the camera is fixed to the body,
    looking along body +x and pitched by `camera_pitch_rad`.
    `camera_pitch_rad` is a number or a function of time (the gimbal's
    pitch along the flight, e.g. `PitchProfile.evaluate`)."""
    times = np.arange(0.0, flight.times[-1] + 1e-9, 1.0 / fps)
    if callable(camera_pitch_rad):
        pitches = np.asarray(camera_pitch_rad(times), float).reshape(-1)
    else:
        pitches = np.full(len(times), float(camera_pitch_rad))
    states = np.column_stack([np.interp(times, flight.times, flight.states[:, j]) for j in range(7)])
    q = states[:, 3:7] / np.linalg.norm(states[:, 3:7], axis=1, keepdims=True)
    R_WB = quat_to_rotation(q)
    offset = np.asarray(camera_offset_B, float)
    poses = []
    for k in range(len(times)):
        p_WC = states[k, :3] + R_WB[k] @ offset
        if gimbal:
            poses.append(camera_pose(*p_WC, float(quat_yaw(q[k])), float(pitches[k])))
        else:
            R_BC = camera_rotation(0.0, float(pitches[k]))  # body x forward == level camera at yaw 0
            poses.append(RigidTransform(RotationMatrix(R_WB[k] @ R_BC), p_WC))
    return times, poses


def write_onboard_video(flight, scene, path: Path, fps: float = 30.0, intrinsics: CameraIntrinsics | None = None,
                        gimbal: bool = True, camera_pitch_rad: float = 0.0, renderer=None) -> dict:
    """Render the onboard view at `fps` with the scene renderer and write an
    H.264 MP4.  Returns {"path", "frames", "fps", "width", "height"}."""
    import imageio.v2 as imageio

    from acdc_drake.scene.renderer import SceneRenderer

    intrinsics = intrinsics or CameraIntrinsics()
    renderer = renderer or SceneRenderer(scene, intrinsics)
    _, poses = onboard_camera_poses(flight, fps, gimbal, camera_pitch_rad)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    writer = imageio.get_writer(str(path), fps=fps, codec="libx264", quality=7, macro_block_size=8,
                                ffmpeg_log_level="error", output_params=list(X264_PARAMS))
    sheet_every = max(1, len(poses) // 8)
    sheet = []
    try:
        for k, X_WC in enumerate(poses):
            frame = renderer.render_color(X_WC)
            writer.append_data(frame)
            if k % sheet_every == 0 and len(sheet) < 8:
                sheet.append((k / fps, frame))
    finally:
        writer.close()
    sheet_path = path.with_name(path.stem + "_frames.png")
    _contact_sheet(sheet, sheet_path)
    return {"path": str(path), "frames": len(poses), "fps": fps, "width": intrinsics.width, "height": intrinsics.height,
            "contact_sheet": str(sheet_path)}


def _contact_sheet(frames, path: Path) -> None:
    """Eight frames of the footage with their times, as one PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = 4
    rows = max(1, math.ceil(len(frames) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4 * cols, 3.1 * rows))
    for ax in np.atleast_1d(axes).ravel():
        ax.axis("off")
    for ax, (t, frame) in zip(np.atleast_1d(axes).ravel(), frames):
        ax.imshow(frame)
        ax.set_title(f"t = {t:.1f} s", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def cut_intervals(times, fps: float) -> list[list[float]]:
    """Frame times left out, merged into [start, end] runs (a frame lasts
    1/fps)."""
    out: list[list[float]] = []
    dt = 1.0 / fps
    for t in sorted(times):
        if out and t - out[-1][1] <= 0.5 * dt + 1e-9:
            out[-1][1] = round(t + dt, 3)
        else:
            out.append([round(t, 3), round(t + dt, 3)])
    return out


class FootageRenderProcess:
    """The footage file, rendered in a second process while the flight is
    simulated: the onboard camera hands over poses (`append_pose`), the
    worker renders each with its own renderer and encodes it, in order.
    On two or more cores the render no longer adds to the simulation's
    time.  `close()` waits for the last frame and raises if the worker
    failed; `abort()` stops it and keeps nothing."""

    # Poses waiting at most: the camera blocks beyond this (the worker is
    # slower than the simulation), which bounds the memory held.
    QUEUE_FRAMES = 256

    def __init__(self, path: Path, fps: float):
        self.path, self.fps, self.frames = Path(path), float(fps), 0
        self._process = self._poses = self._errors = None
        self._source = None
        self.cut_times: list[float] = []  # when a frame was left out (cut)

    def cut(self, t: float) -> None:
        """Leave the frame of time t out of the footage."""
        self.cut_times.append(float(t))

    def cut_intervals(self) -> list[list[float]]:
        """The cuts as [start, end] seconds of flight time."""
        return cut_intervals(self.cut_times, self.fps)

    def _start(self, scene_handle, intrinsics) -> None:
        import multiprocessing

        ctx = multiprocessing.get_context("spawn")
        self._poses, self._errors = ctx.Queue(self.QUEUE_FRAMES), ctx.Queue()
        self._process = ctx.Process(target=_render_footage, name="footage renderer", daemon=True,
                                    args=(scene_handle, intrinsics, str(self.path), self.fps, self._poses,
                                          self._errors))
        self._process.start()
        self._source = (scene_handle, intrinsics)

    def append_pose(self, scene_handle, intrinsics, X_WC) -> None:
        if self._process is None:
            self._start(scene_handle, intrinsics)
        elif not self._process.is_alive():
            self._raise_worker_error()
        self._poses.put(np.asarray(X_WC.GetAsMatrix4() if hasattr(X_WC, "GetAsMatrix4") else X_WC, float))
        self.frames += 1

    def close(self) -> None:
        if self._process is None:  # nothing filmed: an empty, valid video
            import imageio.v2 as imageio

            imageio.get_writer(str(self.path), fps=self.fps, codec="libx264", ffmpeg_log_level="error").close()
            return
        self._poses.put(None)
        self._process.join()
        self._raise_worker_error()

    def abort(self) -> None:
        if self._process is not None and self._process.is_alive():
            self._process.terminate()
            self._process.join(5.0)

    def _raise_worker_error(self) -> None:
        import queue

        try:
            message = self._errors.get_nowait()
        except queue.Empty:
            message = None
        if message is None and self._process.exitcode not in (0, None):
            message = f"the footage renderer exited with code {self._process.exitcode}"
        if message:
            raise RuntimeError(f"footage: {message}")


def _render_footage(scene_handle, intrinsics, path: str, fps: float, poses, errors) -> None:
    """The footage worker: render each pose until None, encode, close."""
    import os
    import queue
    import signal

    parent = os.getppid()
    # Ctrl-C goes to the whole process group: the main process decides
    # (it aborts this worker), so the worker itself ignores it.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        import imageio.v2 as imageio

        renderer = scene_handle.make_renderer(intrinsics)
        writer = imageio.get_writer(path, fps=fps, codec="libx264", quality=7, macro_block_size=8,
                                    ffmpeg_log_level="error", output_params=list(X264_PARAMS))
        try:
            while True:
                try:
                    X = poses.get(timeout=1.0)
                except queue.Empty:
                    if os.getppid() != parent:  # the run was killed: nothing to finish
                        raise SystemExit(1) from None
                    continue
                if X is None:
                    break
                writer.append_data(renderer.render_color(RigidTransform(X)))
        finally:
            writer.close()
    except BaseException as e:  # reported to the main process, which raises it
        errors.put(f"{type(e).__name__}: {e}")
        raise SystemExit(1) from None
