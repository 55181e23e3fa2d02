"""Colour, depth and label images of a scene from any camera pose.

Colour and depth come from one `SceneGraph` per room, each with one VTK
engine lit by that room's lamps and holding the whole scene as one mesh with
one atlas texture, its triangles ordered front to back for a camera in that
room (`render_layout.py`: llvmpipe shades what is drawn first, so the order
sets the cost, not the picture).  Labels come from another `SceneGraph` with
one mesh per object instance and the "label" engine.  (pydrake cannot bind
the per-geometry ("renderer", "accepting") set, so each engine gets its own
SceneGraph.)  Keeping one diagram context alive and rendering through the
`QueryObject` at a given camera pose avoids rebuilding anything per view
(DESIGN.md, section 5).

`color_layout="per_material"` builds the colour geometry as one merged mesh
per material, every room engine in one SceneGraph; it renders the same
pictures more slowly and is the reference `analysis/bench_render.py`
compares against.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
from pydrake.geometry import (
    ClippingRange,
    ColorRenderCamera,
    DepthRange,
    DepthRenderCamera,
    GeometryInstance,
    LightParameter,
    MakeRenderEngineVtk,
    Mesh,
    PerceptionProperties,
    RenderCameraCore,
    RenderEngineVtkParams,
    RenderLabel,
    Rgba,
    SceneGraph,
)
from pydrake.math import RigidTransform
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.sensors import CameraInfo

from acdc_drake.core.camera import CameraIntrinsics
from acdc_drake.core.outputs import write_atomically
from acdc_drake.scene.meshing import TriMesh, primitive_mesh, write_obj
from acdc_drake.scene.model import SceneModel
from acdc_drake.scene.render_layout import (
    FLAT_PATCH_PX,
    OrderedObjWriter,
    TextureAtlas,
    build_atlas,
    merge_pieces,
    object_meshes,
    room_face_order,
)
from acdc_drake.core.paths import cache_dir
from acdc_drake.scene.uv_tiles import wrap_uvs_into_tiles

# Bump whenever rendered colour images change: other stages cache renders on
# disk keyed by scene hash and this version (the scan, perception views).
# The room-atlas layout kept "2": it renders the per-material layout's
# pictures to within a mean absolute difference of 0.03 levels (PSNR 60 dB;
# 0.006 % of pixels differ by more than 10 levels, where two coplanar faces
# swap draw order), see analysis/bench_render.json.
RENDER_APPEARANCE_VERSION = "2"

COLOR_LAYOUTS = ("room_atlas", "per_material")

COLOR_RENDERER = "color"
LABEL_RENDERER = "label"
NEAR_M, FAR_M = 0.02, 40.0
# Lighting, tuned by eye on the montages in analysis/figures/scenes.
LIGHT_GAIN = 1.6
LIGHT_QUADRATIC_ATTENUATION = 0.5
HEADLIGHT_INTENSITY = 0.5
MAX_LIGHTS_PER_ROOM = 2
# Drake reserves the top of the 16-bit label range.
_MAX_INSTANCES = 30000


def camera_core(engine: str, intrinsics: CameraIntrinsics, near_m: float, far_m: float) -> RenderCameraCore:
    """A camera of `intrinsics` on render engine `engine`, clipped to [near_m, far_m]."""
    K = intrinsics.K()
    info = CameraInfo(intrinsics.width, intrinsics.height, K[0, 0], K[1, 1], K[0, 2], K[1, 2])
    return RenderCameraCore(engine, info, ClippingRange(near_m, far_m), RigidTransform())


def depth_camera(engine: str, intrinsics: CameraIntrinsics, near_m: float, far_m: float) -> DepthRenderCamera:
    return DepthRenderCamera(camera_core(engine, intrinsics, near_m, far_m), DepthRange(near_m + 1e-3, far_m - 1))


def depth_metres(image) -> np.ndarray:
    """(H, W) float32 metres along the optical axis of a Drake depth image; inf where nothing."""
    depth = np.array(image.data[:, :, 0], dtype=np.float32, copy=True)
    depth[~np.isfinite(depth) | (depth <= 0)] = np.inf
    return depth


def _tinted_texture(texture_name: str, rgba, out_dir: Path) -> Path:
    """The procedural texture multiplied by the material colour, cached."""
    import cv2

    from acdc_drake.scene.textures import texture_path

    src = texture_path(texture_name)
    key = hashlib.sha1(f"{src}{tuple(np.round(rgba, 4))}".encode()).hexdigest()[:12]
    out = out_dir / f"{texture_name}_{key}.png"
    if not out.exists():
        img = cv2.imread(str(src), cv2.IMREAD_COLOR)
        if img is None:
            raise FileNotFoundError(f"texture {texture_name!r} could not be read from {src}")
        tint = np.array(rgba[:3][::-1], dtype=np.float32)  # BGR
        tinted = np.clip(img.astype(np.float32) * tint, 0, 255).astype(np.uint8)
        write_atomically(out, lambda tmp: cv2.imwrite(str(tmp), tinted), suffix=".png")
    return out


def _layout_code_digest() -> str:
    """Names the cached room meshes and atlas after the code that makes them
    (the scene's content hash names their folder), so a change to meshing,
    tiling or ordering never reuses stale files."""
    from acdc_drake.scene import meshing, render_layout, uv_tiles

    digest = hashlib.sha1()
    for module in (meshing, uv_tiles, render_layout):
        digest.update(Path(module.__file__).read_bytes())
    return digest.hexdigest()[:12]


def _flat_patch(rgba) -> np.ndarray:
    """An atlas tile of one flat colour (RGB uint8)."""
    rgb = np.clip(np.round(np.asarray(rgba[:3], dtype=float) * 255.0), 0, 255).astype(np.uint8)
    return np.broadcast_to(rgb, (FLAT_PATCH_PX, FLAT_PATCH_PX, 3)).copy()


class SceneRenderer:
    """Renders `scene` with Drake's VTK engine, headless.

    `color_layout`: "room_atlas" (default) or "per_material" (a slower
    layout of the same pictures; see the module docstring)."""

    def __init__(
        self, scene: SceneModel, intrinsics: CameraIntrinsics | None = None, color_layout: str = "room_atlas"
    ):
        if color_layout not in COLOR_LAYOUTS:
            raise ValueError(f"color_layout {color_layout!r} is not one of {COLOR_LAYOUTS}")
        self.scene = scene
        self.color_layout = color_layout
        self.intrinsics = intrinsics or CameraIntrinsics()
        self._mesh_dir = cache_dir() / "render_meshes" / f"{scene.name}_{scene.content_hash()}"
        self._mesh_dir.mkdir(parents=True, exist_ok=True)

        builder = DiagramBuilder()
        # engine name -> the SceneGraph that holds it.
        self._engine_sg: dict[str, SceneGraph] = {}
        # room name -> its colour engine.
        self._room_engine: dict[str, str] = {}
        if color_layout == "room_atlas":
            self._add_room_atlas_graphs(builder)
        else:
            self._add_per_material_graph(builder)
        self._label_sg = builder.AddSystem(SceneGraph())
        self._label_sg.set_name("label_scene_graph")
        self._label_sg.AddRenderer(
            LABEL_RENDERER, MakeRenderEngineVtk(RenderEngineVtkParams(default_clear_color=[0, 0, 0]))
        )
        self.instances: list[str] = []
        self._instance_class: list[str] = []
        self._instance_room: list[str] = []
        self._register_label_meshes()
        self._diagram = builder.Build()
        self._context = self._diagram.CreateDefaultContext()
        self._engine_ctx = {
            e: sg.GetMyContextFromRoot(self._context) for e, sg in self._engine_sg.items()
        }
        self._label_ctx = self._label_sg.GetMyContextFromRoot(self._context)
        self._world = self._label_sg.world_frame_id()
        self.set_intrinsics(self.intrinsics)

    def _lights_for(self, room) -> list[tuple[tuple, float]]:
        if room is None:
            return [(l.position, l.intensity) for l in self.scene.lights[:MAX_LIGHTS_PER_ROOM]]
        return self._room_lights(room)

    def _add_room_atlas_graphs(self, builder: DiagramBuilder) -> None:
        """One SceneGraph per room: its lamps, the scene ordered for it."""
        atlas_png, atlas, textured = self._atlas()
        pieces = writer = None
        rooms = list(self.scene.rooms) or [None]
        code_digest = _layout_code_digest()
        for room in rooms:
            tag = room.name if room is not None else "scene"
            obj_path = self._mesh_dir / f"room_atlas_{code_digest}_{tag}.obj"
            if self.scene.objects and not obj_path.exists():
                if pieces is None:
                    pieces = object_meshes(self.scene, atlas, textured)
                    writer = OrderedObjWriter(merge_pieces(pieces))
                writer.write(obj_path, room_face_order(self.scene, pieces, room.name if room else None))
            engine = f"{COLOR_RENDERER}/{tag}" if room is not None else COLOR_RENDERER
            sg = builder.AddSystem(SceneGraph())
            sg.set_name(f"color_scene_graph/{tag}")
            sg.AddRenderer(engine, MakeRenderEngineVtk(self._color_params(self._lights_for(room))))
            self._engine_sg[engine] = sg
            if room is not None:
                self._room_engine[room.name] = engine
            if not self.scene.objects:
                continue  # an empty scene renders the clear colour
            props = PerceptionProperties()
            props.AddProperty("phong", "diffuse_map", str(atlas_png))
            props.AddProperty("phong", "diffuse", Rgba(1, 1, 1, 1))
            # Colour images never need labels, but Drake requires one.
            props.AddProperty("label", "id", RenderLabel.kDontCare)
            source = sg.RegisterSource("scene")
            gid = sg.RegisterAnchoredGeometry(source, GeometryInstance(RigidTransform(), Mesh(str(obj_path)), tag))
            sg.AssignRole(source, gid, props)

    def _atlas(self) -> tuple[Path, "TextureAtlas", set[str]]:
        """The atlas of every material's (tinted) tile, written once per scene."""
        import cv2

        tiles: dict[str, np.ndarray] = {"__default__": _flat_patch((0.8, 0.8, 0.8, 1.0))}
        textured = set()
        for name, material in sorted(self.scene.materials.items()):
            if material.texture:
                bgr = cv2.imread(str(_tinted_texture(material.texture, material.rgba, self._mesh_dir)))
                tiles[name] = bgr[:, :, ::-1]
                textured.add(name)
            else:
                tiles[name] = _flat_patch(material.rgba)
        atlas = build_atlas(tiles)
        path = self._mesh_dir / f"atlas_{_layout_code_digest()}.png"
        if not path.exists():
            write_atomically(path, lambda tmp: cv2.imwrite(str(tmp), atlas.image[:, :, ::-1]), suffix=".png")
        return path, atlas, textured

    def _add_per_material_graph(self, builder: DiagramBuilder) -> None:
        sg = builder.AddSystem(SceneGraph())
        sg.set_name("color_scene_graph")
        # One colour engine per lit room, each with only that room's lamps:
        # VTK's cost grows with the number of lights per pixel, and without
        # shadows a lamp would light every room through the walls anyway.
        for room in self.scene.rooms:
            name = f"{COLOR_RENDERER}/{room.name}"
            sg.AddRenderer(name, MakeRenderEngineVtk(self._color_params(self._room_lights(room))))
            self._room_engine[room.name] = name
            self._engine_sg[name] = sg
        if not self._room_engine:
            sg.AddRenderer(COLOR_RENDERER, MakeRenderEngineVtk(self._color_params(self._lights_for(None))))
            self._engine_sg[COLOR_RENDERER] = sg
        self._register_color_meshes(sg)

    # ---- construction -------------------------------------------------
    def _room_lights(self, room) -> list[tuple[tuple, float]]:
        """(position, intensity) of the lamps this room's engine uses: the
        MAX_LIGHTS_PER_ROOM lamps nearest its centre, scaled so that the room
        centre receives what all of the scene's lamps would give it (the
        exposure the generator chose)."""
        if not self.scene.lights:
            return []
        c = room.center
        positions = np.array([l.position for l in self.scene.lights], dtype=float)
        intensity = np.array([l.intensity for l in self.scene.lights], dtype=float)
        falloff = 1.0 / (1.0 + LIGHT_QUADRATIC_ATTENUATION * np.sum((positions - c) ** 2, axis=1))
        inside = [i for i, l in enumerate(self.scene.lights) if room.contains(l.position, margin=0.05)]
        pool = inside or list(range(len(self.scene.lights)))
        chosen = sorted(pool, key=lambda i: -falloff[i])[:MAX_LIGHTS_PER_ROOM]
        scale = np.sum(intensity * falloff) / max(1e-9, np.sum(intensity[chosen] * falloff[chosen]))
        return [(tuple(positions[i]), float(intensity[i] * scale)) for i in chosen]

    def _color_params(self, room_lights) -> RenderEngineVtkParams:
        lights = [
            LightParameter(
                type="point",
                color=Rgba(1.0, 0.96, 0.9, 1.0),
                position=list(position),
                frame="world",
                intensity=LIGHT_GAIN * intensity,
                attenuation_values=[1.0, 0.0, LIGHT_QUADRATIC_ATTENUATION],
            )
            for position, intensity in room_lights
        ]
        # A dim headlight keeps corners that no ceiling light reaches from
        # rendering black (real cameras auto-expose).
        lights.append(
            LightParameter(type="directional", frame="camera", intensity=HEADLIGHT_INTENSITY, direction=[0, 0, 1])
        )
        return RenderEngineVtkParams(default_clear_color=[0.1, 0.1, 0.1], lights=lights)

    def _register_color_meshes(self, sg: SceneGraph) -> None:
        source = sg.RegisterSource("scene_materials")
        by_material: dict[str, list[TriMesh]] = {}
        for obj in self.scene.objects:
            material = self.scene.materials.get(obj.material)
            scale = material.texture_scale_m if material else 1.0
            by_material.setdefault(obj.material, []).append(primitive_mesh(obj, scale))
        for name, meshes in sorted(by_material.items()):
            material = self.scene.materials.get(name)
            rgba = material.rgba if material else (0.8, 0.8, 0.8, 1.0)
            merged = TriMesh.merge(meshes)
            if material and material.texture:
                # Drake's VTK engine clamps texture coordinates to [0, 1]
                # (pydrake cannot set ("phong", "diffuse_scale")), so cut
                # faces at tile lines and give each piece in-tile UVs.
                merged = wrap_uvs_into_tiles(merged)
            obj_path = write_obj(merged, self._mesh_dir / f"mat_{name}.obj")
            props = PerceptionProperties()
            if material and material.texture:
                tex = _tinted_texture(material.texture, rgba, self._mesh_dir)
                props.AddProperty("phong", "diffuse_map", str(tex))
                props.AddProperty("phong", "diffuse", Rgba(1, 1, 1, rgba[3]))
            else:
                props.AddProperty("phong", "diffuse", Rgba(*rgba))
            # Colour images never need labels, but Drake requires one.
            props.AddProperty("label", "id", RenderLabel.kDontCare)
            gid = sg.RegisterAnchoredGeometry(
                source, GeometryInstance(RigidTransform(), Mesh(str(obj_path)), f"mat/{name}")
            )
            sg.AssignRole(source, gid, props)

    def _register_label_meshes(self) -> None:
        self._label_source = self._label_sg.RegisterSource("scene_instances")
        by_instance: dict[str, list] = {}
        for obj in self.scene.objects:
            by_instance.setdefault(obj.instance, []).append(obj)
        if len(by_instance) > _MAX_INSTANCES:
            raise ValueError(f"scene {self.scene.name!r} has too many instances to label")
        for index, (instance, objs) in enumerate(sorted(by_instance.items())):
            self.instances.append(instance)
            self._instance_class.append(objs[0].object_class)
            self._instance_room.append(objs[0].room)
            safe = instance.replace("/", "__")
            obj_path = write_obj(
                TriMesh.merge([primitive_mesh(o) for o in objs]), self._mesh_dir / f"inst_{safe}.obj"
            )
            props = PerceptionProperties()
            props.AddProperty("phong", "diffuse", Rgba(1, 1, 1, 1))
            props.AddProperty("label", "id", RenderLabel(index))
            sg = self._label_sg
            source = self._label_source
            gid = sg.RegisterAnchoredGeometry(
                source, GeometryInstance(RigidTransform(), Mesh(str(obj_path)), f"inst/{instance}")
            )
            sg.AssignRole(source, gid, props)

    # ---- cameras -------------------------------------------------------
    def set_intrinsics(self, intrinsics: CameraIntrinsics) -> None:
        self.intrinsics = intrinsics
        engines = list(self._engine_sg)
        self._color_cameras = {e: ColorRenderCamera(camera_core(e, intrinsics, NEAR_M, FAR_M)) for e in engines}
        # Depth does not depend on lights, but the room's engine draws in the
        # cheap order for this camera.
        self._depth_cameras = {e: depth_camera(e, intrinsics, NEAR_M, FAR_M) for e in engines}
        self._other_depth_cameras: dict = {}
        self._default_engine = engines[0]
        self._label_camera = ColorRenderCamera(camera_core(LABEL_RENDERER, intrinsics, NEAR_M, FAR_M))

    def _engine_for(self, X_WC: RigidTransform) -> str:
        """The colour engine of the room the camera is in (or nearest to)."""
        if not self._room_engine:
            return self._default_engine
        p = X_WC.translation()
        room = self.scene.room_at(p)
        if room is None:
            def gap(r):
                dx = max(r.xy_min[0] - p[0], 0.0, p[0] - r.xy_max[0])
                dy = max(r.xy_min[1] - p[1], 0.0, p[1] - r.xy_max[1])
                return dx * dx + dy * dy
            room = min(self.scene.rooms, key=gap)
        return self._room_engine[room.name]

    def _query(self, engine: str | None = None):
        if engine is None:
            return self._label_sg.get_query_output_port().Eval(self._label_ctx)
        return self._engine_sg[engine].get_query_output_port().Eval(self._engine_ctx[engine])

    # ---- images --------------------------------------------------------
    def render_color(self, X_WC: RigidTransform) -> np.ndarray:
        """(H, W, 3) uint8 RGB."""
        engine = self._engine_for(X_WC)
        image = self._query(engine).RenderColorImage(self._color_cameras[engine], self._world, X_WC)
        return np.array(image.data[:, :, :3], copy=True)

    def render_depth(self, X_WC: RigidTransform, intrinsics: CameraIntrinsics | None = None) -> np.ndarray:
        """(H, W) float32 metres along the optical axis; inf where nothing.
        `intrinsics`: another image size than the colour's (a supersampled
        view's depth needs no more pixels than the view)."""
        engine = self._engine_for(X_WC)
        camera = self._depth_cameras[engine]
        if intrinsics is not None and intrinsics != self.intrinsics:
            key = (engine, intrinsics.width, intrinsics.height, intrinsics.fov_x_deg)
            if key not in self._other_depth_cameras:
                self._other_depth_cameras[key] = depth_camera(engine, intrinsics, NEAR_M, FAR_M)
            camera = self._other_depth_cameras[key]
        return depth_metres(self._query(engine).RenderDepthImage(camera, self._world, X_WC))

    def render_label(self, X_WC: RigidTransform) -> np.ndarray:
        """(H, W) int32: index into `instances`, or -1 where no object."""
        image = self._query().RenderLabelImage(self._label_camera, self._world, X_WC)
        label = np.array(image.data[:, :, 0], dtype=np.int32, copy=True)
        label[(label < 0) | (label >= len(self.instances))] = -1
        return label

    # ---- labels --------------------------------------------------------
    def instance_class(self, index: int) -> str:
        return self._instance_class[index]

    def instance_room(self, index: int) -> str:
        return self._instance_room[index]

    def visible_classes(self, label: np.ndarray, min_fraction: float = 0.0) -> dict[str, float]:
        """Object classes in a label image with their pixel fractions."""
        ids, counts = np.unique(label[label >= 0], return_counts=True)
        out: dict[str, float] = {}
        for i, c in zip(ids, counts):
            frac = c / label.size
            cls = self._instance_class[i]
            out[cls] = out.get(cls, 0.0) + frac
        return {k: v for k, v in out.items() if v >= min_fraction}
