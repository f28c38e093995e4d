"""Light meshcat geometry for an arm's visual shapes: binary triangle meshes, thinned.

Why: pinocchio's ``MeshcatVisualizer`` sends a Collada (``.dae``) visual as its XML text, which
the browser parses on arrival. The Panda's eleven visuals are 10 MB of XML (134,913 triangles);
a viewer needs seconds to take them in and a static HTML of the scene grows to tens of MB. Here a
mesh is sent as binary vertex and face arrays, first thinned by vertex clustering (vertices in
one cubic cell of ``cell_m`` merge into their mean; triangles that collapse are dropped), which
keeps the silhouette to within about one cell. Primitive shapes (cylinders, boxes, ...) go as
meshcat primitives.
"""

from __future__ import annotations

import coal
import meshcat.geometry as mg
import numpy as np
import pinocchio as pin
from pinocchio.visualize.meshcat_visualizer import loadPrimitive

MESH_CELL_M = 0.004  # clustering cell [m]: the Panda drops from 134,913 to about 20,000 triangles


def cluster_mesh(
    vertices: np.ndarray, faces: np.ndarray, cell_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Thin a triangle mesh by vertex clustering.

    Args:
        vertices: (n, 3) vertex positions [m].
        faces: (m, 3) vertex indices of the triangles (counter-clockwise seen from outside).
        cell_m: Edge of the clustering cell [m]; 0 keeps the mesh as it is.

    Returns:
        The vertices (one per occupied cell: the mean of its vertices) and the triangles that
        keep three distinct vertices, each once, in their original orientation.
    """
    vertices = np.asarray(vertices, dtype=float)
    faces = np.asarray(faces, dtype=np.int64)
    if cell_m <= 0:
        return vertices, faces
    keys = np.floor(vertices / cell_m).astype(np.int64)
    _, inverse, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    merged = np.zeros((counts.size, 3))
    np.add.at(merged, inverse, vertices)
    merged /= counts[:, None]
    tri = inverse[faces]
    keep = (tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])
    tri = tri[keep]
    _, first = np.unique(np.sort(tri, axis=1), axis=0, return_index=True)
    return merged, tri[np.sort(first)]


def mesh_geometry(geometry_object: pin.GeometryObject, cell_m: float = MESH_CELL_M):
    """The meshcat geometry of one visual shape, scale included, or None if unsupported.

    Args:
        geometry_object: A visual shape of a ``pin.GeometryModel``.
        cell_m: Clustering cell for triangle meshes [m].
    """
    geom = geometry_object.geometry
    if isinstance(geom, coal.BVHModelBase):
        key = (geometry_object.meshPath, tuple(geometry_object.meshScale), cell_m)
        if key not in _MESHES:
            vertices = geom.vertices() * np.asarray(geometry_object.meshScale)
            faces = np.array(
                [_corners(geom.tri_indices(k)) for k in range(geom.num_tris)], dtype=np.int64
            ).reshape(-1, 3)
            _MESHES[key] = mg.TriangularMeshGeometry(*cluster_mesh(vertices, faces, cell_m))
        return _MESHES[key]
    if isinstance(geom, coal.ShapeBase):
        return loadPrimitive(geometry_object)
    return None


def _corners(triangle) -> tuple[int, int, int]:
    return triangle[0], triangle[1], triangle[2]


_MESHES: dict[tuple, mg.Geometry] = {}  # thinned meshes by (file, scale, cell): loaded once
