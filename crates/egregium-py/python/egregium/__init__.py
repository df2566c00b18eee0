"""egregium: representing, storing, analysing and visualising 3D shapes.

NumPy arrays in and out, the work done in Rust with the GIL released (other Python
threads run meanwhile; two threads may call egregium at once).

Conventions, the same as the Rust library and the ``egregium`` CLI:

- Vertices in file order, all of them (unreferenced ones kept); every per-vertex result
  has one row per vertex of the file, in that order (NaN where a value is undefined, e.g.
  for vertices in no face). STL is welded by exact coordinate equality, vertices numbered
  by first appearance.
- Polygons are kept as polygons; where triangles are needed they are fan-triangulated
  from the first corner, (c0, c1, c2), (c0, c2, c3), ...
- Positions are float64 (n, 3) in the file's units; lengths, areas and curvatures are in
  those units (area: units², mean curvature: 1/units, Gaussian: 1/units²).
- The cotangent Laplacian ``L`` is positive semi-definite,
  ``L_ij = -1/2 (cot a_ij + cot b_ij)``, ``L_ii = -sum_j L_ij`` (libigl's ``cotmatrix`` is
  ``-L``); the Laplace-Beltrami operator is ``-M^-1 L``.
- With outward normals a sphere of radius r has mean curvature H = +1/r, Gaussian
  curvature K = 1/r², principal curvatures k1 = k2 = 1/r (k1 >= k2).

Every function taking a mesh accepts an :class:`egregium.Mesh` or a ``(vertices, faces)``
pair of arrays. Errors are :class:`egregium.FileError` (an ``OSError``) and
:class:`egregium.InputError` (a ``ValueError``), both :class:`egregium.Error`, with the
CLI's one-line message.
"""

from __future__ import annotations

import numpy as _np

from . import _egregium
from ._egregium import HeatGeodesics, Mesh, __version__
from ._errors import Error, FileError, InputError

__all__ = [
    "Mesh",
    "HeatGeodesics",
    "Error",
    "FileError",
    "InputError",
    "read",
    "write",
    "info",
    "curvature",
    "vertex_normals",
    "cotan_laplacian",
    "mass_matrix",
    "spectrum",
    "graph_geodesic",
    "heat_geodesic",
    "harmonic",
    "normalize",
    "symmetry",
    "render",
    "curve",
    "curve_samples",
    "surface",
    "surface_mesh",
    "patches",
    "patch_samples",
    "morph_build",
    "morph_fit",
    "morph_sample",
    "morph_evaluate",
    "CLASS_NAMES",
    "__version__",
]

#: The point classes of :func:`curvature`'s ``class`` codes (index = code).
CLASS_NAMES = ("undefined", "elliptic", "hyperbolic", "parabolic", "planar", "umbilic")


def read(path, format=None, *, strict=False, keep_non_finite=False):
    """Read a mesh file (OBJ, PLY, STL, OFF) as the file holds it.

    Parameters
    ----------
    path : str or os.PathLike
        The file; its extension names the format unless ``format`` is given.
    format : {"obj", "ply", "stl", "off"}, optional
        Read as this format whatever the extension (the CLI's ``--format``).
    strict : bool
        Refuse, with an error naming the line, what other loaders accept and egregium
        otherwise reads with a warning (OBJ ``vt``/``vn`` indices past the last
        ``vt``/``vn``, PLY header lines that are no PLY keyword); the CLI's ``--strict``.
    keep_non_finite : bool
        Keep NaN and infinite coordinates (with a warning) instead of refusing the file.

    Returns
    -------
    Mesh
        Vertices in file order, all of them; polygons as stored. The reader's warnings
        are issued as ``UserWarning`` and kept in ``mesh.warnings``.

    Raises
    ------
    FileError
        The file cannot be opened or read.
    InputError
        Unknown extension or format, or malformed contents (the message names the file
        and the line or byte).
    """
    return _egregium.read(path, format, strict, keep_non_finite)


def write(mesh, path, format=None, *, encoding=None):
    """Write a mesh file; vertex and face order are kept, so read -> write -> read is exact
    on everything both formats hold.

    Parameters
    ----------
    mesh : Mesh or (vertices, faces)
    path : str or os.PathLike
        Replaced if it exists (written under a temporary name, then renamed: a failed
        write leaves no partial file).
    format : {"obj", "ply", "stl", "off"}, optional
        Write as this format whatever the extension.
    encoding : {"ascii", "binary", "binary-big-endian"}, optional
        PLY and STL: binary little-endian by default; OBJ and OFF are text only.

    Raises
    ------
    FileError
        The file cannot be written.
    InputError
        Unknown format, or a mesh the format cannot hold.
    """
    _egregium.write(mesh, path, format, encoding)


def info(mesh):
    """The topology and defect diagnosis of a mesh as given (before any repair).

    Returns
    -------
    dict
        The keys of ``egregium info --json``, in its order: ``n_vertices``,
        ``n_referenced_vertices``, ``n_unreferenced_vertices``, ``n_faces`` (polygons as
        stored), ``n_triangles`` (after fan triangulation), ``polygon_sides_histogram``,
        ``n_edges``, ``n_boundary_edges``, ``n_nonmanifold_edges``,
        ``n_nonmanifold_vertices``, ``n_components``, ``n_boundary_loops``,
        ``boundary_loop_lengths``, ``euler_characteristic``, ``genus`` (None unless
        manifold and consistently wound), ``is_edge_manifold``, ``is_vertex_manifold``,
        ``is_watertight``, ``is_winding_consistent``, ``n_faces_zero_area``,
        ``n_faces_repeated_index``, ``n_duplicate_faces``,
        ``n_duplicate_vertex_positions``, ``surface_area`` (units²), ``volume`` (signed,
        units³), ``centroid_area_weighted``, ``bbox_min``, ``bbox_max``.
    """
    return _egregium.info(mesh)


def curvature(mesh, *, boundary_operator="face-average"):
    """Per-vertex curvatures, the columns of ``egregium curvature``.

    Parameters
    ----------
    mesh : Mesh or (vertices, faces)
    boundary_operator : {"face-average", "jet"}
        The principal curvatures' operator at boundary vertices: the average of their
        faces' tensors (robust on scans, the default) or the second fundamental form of
        their cubic jet (second order on smooth surfaces, noisier on scans).

    Returns
    -------
    dict of numpy.ndarray
        One row per vertex of the file, NaN for vertices in no face or with zero area:

        - ``gaussian`` (n,): angle defect / mixed Voronoi area, 1/units²;
        - ``mean`` (n,): ``H = 1/2 <(M^-1 L x)_v, n_v>``, 1/units, +1/r on a sphere;
        - ``k1``, ``k2`` (n,): principal curvatures, k1 >= k2 (Rusinkiewicz's tensor
          fit), 1/units;
        - ``angle_defect`` (n,): 2π - Σθ (interior), π - Σθ (boundary), radians;
        - ``area`` (n,): mixed Voronoi area, units²;
        - ``d1``, ``d2`` (n, 3): unit principal directions, (d1, d2, n) right-handed;
        - ``class`` (n,) uint8: 0 undefined, 1 elliptic, 2 hyperbolic, 3 parabolic,
          4 planar, 5 umbilic (:data:`CLASS_NAMES`).
    """
    return _egregium.curvature(mesh, boundary_operator)


def vertex_normals(mesh, *, weighting="area"):
    """Unit vertex normals, float64 (n, 3), the average of the incident faces' normals.

    Parameters
    ----------
    weighting : {"area", "angle", "uniform"}
        By face area (libigl's AREA, the default), by the face's angle at the vertex
        (libigl's ANGLE, trimesh), or every face the same.

    Rows are NaN for vertices without a normal (in no face, only zero-area faces, or
    face normals that cancel). Faces are wound as stored: outward for an outward-wound
    closed mesh.
    """
    return _egregium.vertex_normals(mesh, weighting)


def _sparse(parts):
    data, indices, indptr, shape = parts
    try:
        import scipy.sparse
    except ImportError:
        return data, indices, indptr
    return scipy.sparse.csr_matrix((data, indices, indptr), shape=shape, copy=False)


def cotan_laplacian(mesh):
    """The cotangent Laplacian ``L`` (n × n), positive semi-definite.

    ``L_ij = -1/2 (cot a_ij + cot b_ij)`` over the triangles' element matrices (a
    non-manifold vertex is one vertex, as in libigl), ``L_ii = -sum_j L_ij``, so
    ``L @ ones = 0`` and ``x @ L @ x >= 0``. It is ``-igl.cotmatrix(V, F)``. Unitless
    (cotangents); ``-M^-1 L`` is the Laplace-Beltrami operator (1/units²).

    Returns
    -------
    scipy.sparse.csr_matrix
        When SciPy is installed; else the CSR triple ``(data, indices, indptr)``
        (float64, int32, int32; int64 indices past 2^31 entries), columns ascending in
        each row, every diagonal entry stored.
    """
    return _sparse(_egregium.cotan_laplacian(mesh))


def mass_matrix(mesh, *, kind="mixed-voronoi"):
    """The mass matrix ``M`` (n × n), units².

    Parameters
    ----------
    kind : {"mixed-voronoi", "barycentric", "full"}
        Lumped mixed Voronoi areas (Meyer et al. 2003, libigl's VORONOI, the default),
        lumped barycentric areas (a third of each incident face's area), or the full
        finite-element mass ``∫ φ_i φ_j`` (libigl's FULL, not diagonal).

    Returns
    -------
    scipy.sparse.csr_matrix or (data, indices, indptr)
        As :func:`cotan_laplacian`. The lumped masses sum to the surface area.
    """
    return _sparse(_egregium.mass_matrix(mesh, kind))


def spectrum(mesh, k=10, *, laplacian="cotan", mass="mixed-voronoi"):
    """The ``k`` smallest eigenpairs of ``L φ = λ M φ`` (as ``egregium spectrum``).

    Parameters
    ----------
    k : int
        The number of eigenpairs (at most 1000 and the number of vertices in faces).
    laplacian : {"cotan", "robust"}
        The mesh's cotangent Laplacian, or Sharp and Crane's robust Laplacian
        (intrinsic Delaunay on the tufted cover) for non-manifold and badly shaped meshes.
    mass : {"mixed-voronoi", "barycentric", "full"}
        The mass matrix (cotan only; the robust Laplacian has its own lumped mass).

    Returns
    -------
    (values, vectors)
        ``values`` float64 (k,) ascending, 1/units² (0 once per connected component);
        ``vectors`` float64 (n, k), M-orthonormal columns, NaN rows for vertices in no
        face.
    """
    return _egregium.spectrum(mesh, k, laplacian, mass)


def heat_geodesic(mesh, sources, **options):
    """Heat-method geodesic distances from ``sources``: one-shot
    ``HeatGeodesics(mesh, **options).distance(sources)`` (see :class:`HeatGeodesics`)."""
    return HeatGeodesics(mesh, **options).distance(sources)


def graph_geodesic(mesh, sources):
    """Shortest-path distances along the mesh edges (Dijkstra) from the nearest of
    ``sources`` (a vertex id or a sequence of them), float64 (n,), in units.

    0 at the sources, ``inf`` where no source reaches (other components), NaN for
    vertices in no face.
    """
    return _egregium.graph_geodesic(mesh, sources)


def harmonic(mesh, fixed, values, k=1):
    """k-harmonic interpolation (libigl's ``harmonic``): the function with ``values`` at
    the ``fixed`` vertices that minimizes the Dirichlet (k = 1), Laplacian (k = 2) or
    k = 3 energy elsewhere.

    Parameters
    ----------
    fixed : sequence of int
        The vertex ids with prescribed values.
    values : array_like, (len(fixed),) or (len(fixed), c)
        Their values; each column is solved with the same factorization.
    k : {1, 2, 3}

    Returns
    -------
    numpy.ndarray, (n,) or (n, c)
        NaN on vertices in no face.
    """
    return _egregium.harmonic(mesh, fixed, values, k)


def normalize(mesh):
    """The normalization of ``egregium normalize --json`` with default options (area-
    weighted centroid to the origin, unit surface area, principal axes with their sign
    rules): a dict with the 4×4 ``transform`` (apply to homogeneous column vectors),
    ``eigenvalues``, ``ambiguities``, ... Apply it with
    ``(vertices @ T[:3, :3].T) + T[:3, 3]``."""
    return _egregium.normalize(mesh)


def symmetry(mesh):
    """Reflection symmetry planes with default options, as ``egregium symmetry --json``:
    a dict with the three principal ``planes`` (normal, offset, score), the ``center``
    and ``sigma``."""
    return _egregium.symmetry(mesh)


def render(
    mesh,
    scalar=None,
    *,
    view="iso",
    size=(1024, 768),
    colormap="auto",
    flat=False,
    wireframe=False,
    perspective=False,
    supersample=3,
):
    """A picture of the mesh by egregium's CPU rasterizer (as ``egregium render``).

    Parameters
    ----------
    scalar : array_like (n,) or {"mean", "gaussian", "k1", "k2"}, optional
        Colour the surface by a per-vertex field (a name: the curvature of
        :func:`curvature`); NaN is drawn grey. Signed fields get the diverging map
        centred at zero, over the 2nd-98th percentile, with a colour bar.
    view : {"iso", "front", "side", "top"}
    size : (width, height)
        In pixels, each 1 to 8192 (the CLI's default 1024x768).
    colormap : {"auto", "viridis", "diverging"}
    flat, wireframe, perspective : bool
        Flat shading; the polygons' edges overlaid; a perspective camera (30°).
    supersample : int
        Samples per pixel along each axis, 1 to 8.

    Returns
    -------
    numpy.ndarray
        uint8 (height, width, 4), RGBA with alpha 255, row 0 at the top.
    """
    if isinstance(scalar, str):
        scalar = curvature(mesh)[scalar] if scalar in ("mean", "gaussian", "k1", "k2") else _bad_scalar(scalar)
    return _egregium.render(
        mesh, scalar, view, tuple(size), colormap, flat, wireframe, perspective, supersample
    )


def _bad_scalar(name):
    raise InputError(f"scalar {name!r} is not one of mean, gaussian, k1, k2 (or an array)")


# ---------------------------------------------------------------------------------------
# Parametric curves, surfaces and patch networks


_CURVE_VECTORS = ("point", "tangent", "normal", "binormal")
_SURFACE_ARRAYS = (
    "point",
    "normal",
    "first_fundamental_form",
    "second_fundamental_form",
    "shape_operator",
    "d1",
    "d2",
)


def _arrays(d, keys):
    for k in keys:
        if d.get(k) is not None:
            d[k] = _np.array(d[k], dtype=_np.float64)
    return d


def curve(name, t, **params):
    """The Frenet frame, curvature, torsion and arc length of a built-in curve at ``t``
    (as ``egregium curve NAME --param K=V --t T --json``).

    ``name``: ``line``, ``circle``, ``ellipse`` or ``helix`` (``egregium curve --help``
    lists them with their parameters); ``params``: the parameters by name (e.g. ``a=1,
    b=0.5`` for the helix r(t) = (a cos t, a sin t, b t)), the others at their defaults.
    ``t`` must lie in the curve's domain.

    Returns
    -------
    dict
        The keys of the CLI's JSON, in its order: ``curve``, ``parameters`` (every
        parameter's value), ``t``, ``point``, ``tangent``, ``normal``, ``binormal``
        (float64 (3,) arrays), ``curvature`` (1/units), ``torsion`` (1/units),
        ``arc_length`` (units, from the start of the domain to ``t``). ``normal``,
        ``binormal`` and ``torsion`` are None where the curvature is 0; all but ``point``
        and ``arc_length`` are None at a stationary point.

    Raises
    ------
    InputError
        An unknown name or parameter (the message lists the valid ones), a value the
        curve rejects, ``t`` outside the domain.
    """
    return _arrays(_egregium.curve(name, float(t), params), _CURVE_VECTORS)


def curve_samples(name, n, **params):
    """``n`` samples of a built-in curve equally spaced in arc length over its domain (as
    ``egregium curve NAME --samples N``; an open curve's both ends included, a closed
    one's end left out).

    Returns
    -------
    dict
        float64 (n,) arrays ``t``, ``s`` (arc length, units), ``x``, ``y``, ``z``,
        ``curvature``, ``torsion`` (NaN where undefined), the CLI's CSV columns.
    """
    return _egregium.curve_samples(name, int(n), params)


def surface(name, u, v, **params):
    """The differential geometry of a built-in surface at (u, v) (as ``egregium surface
    NAME --param K=V --uv U,V --json``).

    ``name``: ``plane``, ``sphere``, ``ellipsoid``, ``torus``, ``cylinder``, ``cone``,
    ``helicoid``, ``catenoid``, ``enneper`` (``egregium surface --help``); ``params`` by
    name (``r``, ``R``, ``a``, ``b``, ``c``). Normals point outwards on the closed ones
    (a sphere has ``mean = +1/r``).

    Returns
    -------
    dict
        The CLI's keys in its order: ``surface``, ``parameters``, ``u``, ``v``,
        ``regularity``, ``point``, ``normal`` ((3,) arrays), ``first_fundamental_form``
        ([[E, F], [F, G]]), ``second_fundamental_form`` ([[L, M], [M, N]]),
        ``shape_operator`` ((2, 2) arrays), ``k1 >= k2`` (1/units), ``d1``, ``d2`` (3D unit
        principal directions), ``mean``, ``gaussian`` (1/units²), ``area_element``. None
        where the CLI writes null (singular points).
    """
    return _arrays(_egregium.surface(name, float(u), float(v), params), _SURFACE_ARRAYS)


def surface_mesh(name, nu, nv, **params):
    """A built-in surface tessellated on an ``nu`` × ``nv`` parameter grid (as ``egregium
    surface NAME --grid NU,NV``), seams of closed surfaces welded.

    Returns
    -------
    Mesh
        Triangles; ``mesh.attributes`` holds the exact ``vertex_normals`` and the exact
        curvatures ``vertex.k1``, ``vertex.k2``, ``vertex.mean``, ``vertex.gaussian`` per
        vertex (the PLY properties the CLI writes).
    """
    return _egregium.surface_mesh(name, int(nu), int(nv), params)


def patches(path, basis="bezier", steps=16, flip=False):
    """A ``.bpt`` patch network tessellated into one welded, crack-free mesh, and its
    report (as ``egregium patches FILE --basis B --steps N [--flip] --json``).

    ``basis``: ``"bezier"`` (any degree) or ``"bspline"`` (uniform bicubic); ``steps``
    cells along every patch edge; ``flip`` reverses every patch (normals and the sign of
    the mean curvature turn over).

    Returns
    -------
    (Mesh, dict)
        The mesh, with the exact ``vertex_normals`` and ``vertex.k1``, ``vertex.k2``,
        ``vertex.mean``, ``vertex.gaussian`` attributes; the CLI's JSON report (``file``,
        ``basis``, ``steps``, ``n_patches``, ``n_vertices``, ``n_triangles``,
        ``is_watertight``, ``n_boundary_loops``, ``surface_area``, ``volume``,
        ``bbox_min``, ``bbox_max``, ``continuity`` with ``c0_max_gap``,
        ``g1_max_angle_deg``, ``c1_max_jump``, ``n_shared_edges``, ``n_open_edges``,
        ``n_collapsed_edges``, ``n_ambiguous_edges``).

    Raises
    ------
    FileError
        The file cannot be read.
    InputError
        A malformed file (the message names the line), a bad basis or step count.
    """
    return _egregium.patches(path, basis, int(steps), bool(flip))


def patch_samples(path, n, basis="bezier", flip=False):
    """An ``n`` × ``n`` grid of samples per patch of a ``.bpt`` network with the exact
    geometry (as ``egregium patches FILE --samples N -o OUT.csv``): the patches in file
    order, within each ``u`` and then ``v`` running over ``0, 1/(n-1), ..., 1``.

    Returns
    -------
    dict
        The CLI's CSV columns as (n² · patches,) arrays: ``patch`` (int64), ``u``, ``v``,
        ``x``, ``y``, ``z``, ``nx``, ``ny``, ``nz`` (the unit normal), ``mean``,
        ``gaussian`` (float64).

    Raises
    ------
    FileError
        The file cannot be read.
    InputError
        A malformed file (the message names the line), a bad basis, ``n < 2`` or more
        than 2²⁴ samples in all.
    """
    return _egregium.patch_samples(path, int(n), basis, bool(flip))


# ---------------------------------------------------------------------------------------
# Morphable models


def _paths(inputs):
    import os

    if isinstance(inputs, (str, bytes, os.PathLike)):
        return [inputs]
    return list(inputs)


def morph_build(inputs, output, *, align="none", components=None, variance=None, weights=None):
    """Build a morphable model from meshes in dense correspondence and write it as ``.npz``
    (as ``egregium morph build FILES_OR_DIR... -o OUTPUT [--align A] [--components K |
    --variance F] --json``).

    Every mesh must have the first one's vertex count and faces (same corners, same
    order). The shapes are aligned (``"none"``, ``"rigid"`` or ``"similarity"``:
    generalized Procrustes to 1e-14 of the mean's size; with similarity the mean has unit
    RMS radius), then PCA gives the mean, the orthonormal modes and the σ's (standard
    deviations along the modes, divisor n − 1, as scikit-learn's ``explained_variance_``).
    Each mode's entry of largest magnitude is positive.

    The file opens with ``numpy.load`` alone: ``mean`` (3N,), ``basis`` (3N, k) with rows
    interleaved ``x1 y1 z1 x2 ...``, ``sigma`` (k,), ``explained_variance_ratio``,
    ``faces`` (m, 3) (or ``polygon_offsets`` and ``polygon_indices``), ``weights``,
    ``alignment``, ``alignment_target``, ...; a shape is
    ``mean + basis @ (b * sigma)``.

    Parameters
    ----------
    inputs : str, os.PathLike or a list of them
        Mesh files, or folders whose mesh files are taken in name order.
    output : str or os.PathLike
        The model file to write (replaced if it exists).
    align : {"none", "rigid", "similarity"}
    components : int, optional
        Keep the first K components (default: all with non-zero variance).
    variance : float, optional
        Keep the fewest components whose cumulative explained-variance ratio exceeds it.
    weights : array-like (N,), optional
        Per-vertex weights >= 0 (0 ignores a vertex in the alignment and the PCA, e.g. a
        boundary band); the CLI's ``--weights``.

    Returns
    -------
    dict
        ``n_samples``, ``n_vertices``, ``n_components``, ``sigma``,
        ``explained_variance_ratio``, ``compactness`` (float64 arrays), ``alignment``
        (``method``, ``iterations``, ``residual``).

    Raises
    ------
    FileError
        A file cannot be read or the model cannot be written.
    InputError
        Different connectivity (the message names the file and the first difference),
        fewer than 2 meshes, a bad component count or fraction.
    """
    return _egregium.morph_build(
        _paths(inputs),
        output,
        align,
        None if components is None else int(components),
        None if variance is None else float(variance),
        None if weights is None else [float(w) for w in _np.ravel(weights)],
    )


def morph_fit(model, mesh, *, components=None, prior=0.0):
    """Fit a model (an ``.npz`` of :func:`morph_build`) to a mesh (as ``egregium morph fit
    MODEL MESH --json``): align it as the training shapes were aligned, then solve for
    ``b`` minimising ``||x - mean - P diag(sigma) b||² + prior ||b||²``.

    Parameters
    ----------
    model : str or os.PathLike
    mesh : Mesh, (vertices, faces) or array-like (N, 3)
        The shape, with the model's vertex count and vertex order.
    components : int, optional
        Use the first K components (default: all).
    prior : float
        The Gaussian prior's weight (a noise variance in the model's squared units).

    Returns
    -------
    dict
        ``b`` (float64 (K,), in units of σ), ``rms_error`` (root mean square of the
        per-vertex distances between the mesh and the fit, in the mesh's units),
        ``mahalanobis`` (``||b||``), ``fitted`` (float64 (N, 3), in the mesh's
        coordinates).
    """
    if isinstance(mesh, Mesh):
        vertices = mesh.vertices
    elif isinstance(mesh, tuple) and len(mesh) == 2:
        vertices = mesh[0]
    else:
        vertices = mesh
    return _egregium.morph_fit(
        model, vertices, None if components is None else int(components), float(prior)
    )


def morph_sample(model, b=None, *, count=None, seed=0):
    """Shapes from a model: ``mean + basis @ (b * sigma)`` for coefficients ``b`` (in
    units of σ; fewer than k: the rest are 0), or ``count`` random shapes with
    ``b ~ N(0, I)`` drawn from ``seed`` (as ``egregium morph sample``).

    Returns
    -------
    ndarray or (ndarray, ndarray)
        With ``b``: the vertices, float64 (N, 3). With ``count``: the vertices
        (count, N, 3) and the coefficients (count, k).
    """
    if (b is None) == (count is None):
        raise InputError("give b or count (one of them)")
    if b is not None:
        return _egregium.morph_sample(model, [float(v) for v in _np.ravel(b)], None, 0)
    return _egregium.morph_sample(model, None, int(count), int(seed))


def morph_evaluate(inputs, *, align="none", max_components=None, samples=100, seed=0):
    """Model quality as ShapeWorks defines it (as ``egregium morph evaluate --json``),
    over k = 1 ... K components (K at most n − 2):

    - ``compactness``: the cumulative explained-variance ratio;
    - ``generalization``: leave-one-out, each shape fitted by the model of the others
      with k components, the mean vertex distance, averaged;
    - ``specificity``: ``samples`` random shapes (``seed``) with k components, each one's
      mean vertex distance to the nearest training shape, averaged.

    Distances are in the model's (aligned) coordinates.

    Returns
    -------
    dict
        The three curves as float64 (K,) arrays.
    """
    return _egregium.morph_evaluate(
        _paths(inputs),
        align,
        None if max_components is None else int(max_components),
        int(samples),
        int(seed),
    )
