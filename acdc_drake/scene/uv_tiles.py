"""Keep tiled texture coordinates inside [0, 1] for Drake's VTK engine.

Our meshes carry texture coordinates in tile units (world metres divided by
a material's tile size), so a 12 m floor spans u in [0, 6].  Drake's
RenderEngineVtk turns texture repeat on only when the ("phong",
"diffuse_scale") property exceeds 1, and pydrake cannot set that
Eigen::Vector2d property; with repeat off, VTK clamps every coordinate
outside [0, 1] to the texture's edge, so large surfaces show smeared edge
texels instead of tiles.

`wrap_uvs_into_tiles` rewrites a mesh so that every triangle lies within one
tile: triangles that cross integer u or v lines are clipped into per-tile
pieces, and each piece's coordinates are shifted by its tile index.  The
picture is unchanged (the texture is periodic), only the triangle count
grows where surfaces are large.
"""

from __future__ import annotations

import numpy as np

from acdc_drake.scene.meshing import TriMesh

_EPS = 1e-9


def _clip(poly: np.ndarray, axis: int, bound: float, keep_above: bool) -> np.ndarray:
    """Sutherland-Hodgman clip of a polygon (k, d) whose first two columns
    are (u, v), against u or v >= / <= bound; other columns interpolate."""
    if len(poly) == 0:
        return poly
    out = []
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        da = a[axis] - bound if keep_above else bound - a[axis]
        db = b[axis] - bound if keep_above else bound - b[axis]
        if da >= 0:
            out.append(a)
        if (da >= 0) != (db >= 0):
            t = da / (da - db)
            out.append(a + t * (b - a))
    return np.array(out) if out else np.zeros((0, poly.shape[1]))


def wrap_uvs_into_tiles(mesh: TriMesh) -> TriMesh:
    """The same surface with every triangle's UVs inside one [0, 1] tile."""
    V, N, UV, F = mesh.vertices, mesh.normals, mesh.uvs.copy(), np.asarray(mesh.faces, dtype=int)
    if len(F) == 0:
        return mesh
    # Surfaces (vertex-connected pieces, e.g. one box face or a cylinder
    # side) narrower than a tile just move into one tile: keep their tile
    # phase when they fit, else start them at 0 (invisible on small parts).
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    rows = np.concatenate([F[:, 0], F[:, 1], F[:, 2]])
    cols = np.concatenate([F[:, 1], F[:, 2], F[:, 0]])
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(V), len(V)))
    _, label = connected_components(graph, directed=False)
    n_lab = label.max() + 1
    umin = np.full((n_lab, 2), np.inf)
    umax = np.full((n_lab, 2), -np.inf)
    np.minimum.at(umin, label, UV)
    np.maximum.at(umax, label, UV)
    small = np.all(umax - umin <= 1.0, axis=1)
    base = np.floor(umin + _EPS)
    fits = np.all(umax - base <= 1.0, axis=1)
    shift = np.where(fits[:, None], base, umin)
    move = small[label]
    UV[move] -= shift[label[move]]
    tri_uv = UV[F]  # (T, 3, 2)
    lo = np.floor(tri_uv.min(axis=1) + _EPS)
    hi = np.ceil(tri_uv.max(axis=1) - _EPS)
    inside_one = np.all(hi - lo <= 1, axis=1)

    # Triangles already inside one tile: shift by the tile index, sharing
    # vertices between triangles of the same tile.
    idx = np.nonzero(inside_one)[0]
    corner_vertex = F[idx].reshape(-1)
    corner_tile = np.repeat(lo[idx], 3, axis=0).astype(np.int64)
    keys = np.column_stack([corner_vertex, corner_tile])
    uniq, inverse = np.unique(keys, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    out_V = [V[uniq[:, 0]]]
    out_N = [N[uniq[:, 0]]]
    out_UV = [UV[uniq[:, 0]] - uniq[:, 1:].astype(float)]
    out_F = [inverse.reshape(-1, 3)]
    count = len(uniq)

    # Small triangles of curved surfaces (sphere and cylinder facets) that
    # straddle a tile line: shift each on its own.  The texture phase jumps
    # at their edges, which foliage, fabric and grain textures hide.
    span = tri_uv.max(axis=1) - tri_uv.min(axis=1)
    facet = ~inside_one & np.all(span <= 1.0, axis=1)
    fi = np.nonzero(facet)[0]
    if len(fi):
        corners = F[fi]
        out_V.append(V[corners].reshape(-1, 3))
        out_N.append(N[corners].reshape(-1, 3))
        out_UV.append((tri_uv[fi] - tri_uv[fi].min(axis=1, keepdims=True)).reshape(-1, 2))
        out_F.append(np.arange(count, count + 3 * len(fi)).reshape(-1, 3))
        count += 3 * len(fi)

    # Large triangles across tile lines: clip into tiles.
    for t in np.nonzero(~inside_one & ~facet)[0]:
        f = F[t]
        poly0 = np.column_stack([UV[f], V[f], N[f]])  # (3, 8)
        uvs = UV[f]
        e1, e2 = uvs[1] - uvs[0], uvs[2] - uvs[0]
        area_uv = abs(e1[0] * e2[1] - e1[1] * e2[0])
        if area_uv < 1e-12:
            # Degenerate in texture space: keep it whole, clamped.
            shift = np.floor(uvs.mean(axis=0))
            out_V.append(V[f])
            out_N.append(N[f])
            out_UV.append(np.clip(uvs - shift, 0.0, 1.0))
            out_F.append(np.arange(count, count + 3)[None, :])
            count += 3
            continue
        for i in range(int(lo[t, 0]), int(hi[t, 0])):
            strip = _clip(_clip(poly0, 0, i, True), 0, i + 1, False)
            if len(strip) < 3:
                continue
            for j in range(int(lo[t, 1]), int(hi[t, 1])):
                cell = _clip(_clip(strip, 1, j, True), 1, j + 1, False)
                if len(cell) < 3:
                    continue
                k = len(cell)
                normals = cell[:, 5:8]
                normals = normals / (np.linalg.norm(normals, axis=1, keepdims=True) + 1e-12)
                out_V.append(cell[:, 2:5])
                out_N.append(normals)
                out_UV.append(np.clip(cell[:, 0:2] - np.array([i, j], float), 0.0, 1.0))
                fan = np.column_stack([np.zeros(k - 2, int), np.arange(1, k - 1), np.arange(2, k)]) + count
                out_F.append(fan)
                count += k
    return TriMesh(
        vertices=np.vstack(out_V),
        normals=np.vstack(out_N),
        uvs=np.vstack(out_UV),
        faces=np.vstack(out_F).astype(int),
    )
