#!/usr/bin/env python3
"""scikit-learn references for egregium-morph, and the morphable-model timing against it.

    ~/.cache/peers-venv/bin/python bench/morph_peers.py reference
        writes crates/egregium-morph/tests/data/simpop_sklearn.npz (np.savez, stored) and
        crates/egregium-morph/tests/data/small_compressed.npz (np.savez_compressed)
    ~/.cache/peers-venv/bin/python bench/morph_peers.py time [--samples 1000] [--vertices 50000]
        [--components 50] [--rounds 1]
        times `egregium-morph`'s build (the `morph_timing` example) against
        sklearn.decomposition.PCA(n_components, svd_solver='randomized') on the same
        synthetic data matrix, in one run

Reference: the SIMPOP faces (../shared/data/morph/simpop_faces, 45 files, 7160 vertices),
vertices in file order, each face one row [x1 y1 z1 x2 ...] of the 45 x 21480 data matrix,
unaligned; PCA(svd_solver='full') (LAPACK's SVD of the centred matrix). Stored: sigma =
sqrt(explained_variance_), explained_variance_ratio_, the first 44 components' values at
1000 fixed coordinates (numpy default_rng(18) choice without replacement, sorted) and the
first 2 components whole, the mean, and the fit check's inputs.
"""
import argparse, glob, os, subprocess, sys, time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "..", "shared", "data", "morph", "simpop_faces")
OUT = os.path.join(ROOT, "crates", "egregium-morph", "tests", "data")


def read_obj_vertices(path):
    vs = []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                vs.append([float(t) for t in line.split()[1:4]])
    return np.array(vs)


def reference():
    from sklearn.decomposition import PCA
    import sklearn

    files = sorted(glob.glob(os.path.join(DATA, "*.obj")))
    X = np.stack([read_obj_vertices(f).ravel() for f in files])
    n, d = X.shape
    assert (n, d) == (45, 21480), X.shape
    pca = PCA(svd_solver="full").fit(X)
    k = n - 1
    rows = np.sort(np.random.default_rng(18).choice(d, 1000, replace=False))
    np.savez(
        os.path.join(OUT, "simpop_sklearn.npz"),
        sklearn_version=np.array(sklearn.__version__),
        sigma=np.sqrt(pca.explained_variance_[:k]),
        explained_variance_ratio=pca.explained_variance_ratio_[:k],
        rows=rows.astype(np.int64),
        basis_rows=pca.components_[:k, rows].T.copy(),  # (1000, 44): rows of the 3N x k basis
        components_first=pca.components_[:2].copy(),
        mean=pca.mean_,
    )
    # a small np.savez_compressed archive: float, integer and string arrays
    np.savez_compressed(
        os.path.join(OUT, "small_compressed.npz"),
        a=np.arange(12, dtype=np.float64).reshape(3, 4) / 7,
        i=np.array([[0, 1, 2], [2, 1, 3]], dtype=np.int32),
        s=np.array("similarity"),
    )
    print("sigma[:5]", np.sqrt(pca.explained_variance_[:5]))
    print("ratio[:5]", pca.explained_variance_ratio_[:5])


def synthetic(n, nv, seed=0):
    """n shapes of nv vertices: a fixed random mean + 60 random modes with decaying scale +
    small isotropic noise, float64, rows = shapes (the data matrix)."""
    rng = np.random.default_rng(seed)
    modes = 60
    mean = rng.standard_normal(3 * nv)
    X = np.empty((n, 3 * nv))
    basis = rng.standard_normal((modes, 3 * nv)) / np.sqrt(3 * nv)
    scale = 10.0 / (1.0 + np.arange(modes))
    coef = rng.standard_normal((n, modes)) * scale
    np.matmul(coef, basis, out=X)
    X += mean
    X += 1e-3 * rng.standard_normal(X.shape)
    return X


def time_it(args):
    from sklearn.decomposition import PCA
    from threadpoolctl import threadpool_info

    X = synthetic(args.samples, args.vertices)
    path = "/tmp/morph_timing_data.f64"
    X.tofile(path)
    exe = os.path.join(ROOT, "target", "release", "examples", "morph_timing")
    print(f"data matrix {X.shape[0]} x {X.shape[1]} float64, {X.nbytes / 2**20:.0f} MiB; "
          f"BLAS {[(i['internal_api'], i['num_threads']) for i in threadpool_info()]}")
    for r in range(args.rounds):
        out = subprocess.run(
            ["/usr/bin/time", "-f", "maxrss_kib=%M", exe, path, str(args.samples),
             str(args.vertices), str(args.components)],
            capture_output=True, text=True, check=True)
        vals = dict(kv.split("=") for kv in (out.stdout + out.stderr).split() if "=" in kv)
        t = time.perf_counter()
        pca = PCA(n_components=args.components, svd_solver="randomized", random_state=0).fit(X)
        ts = time.perf_counter() - t
        sig = np.sqrt(pca.explained_variance_)
        eg = np.array([float(v) for v in vals["sigma_first3"].split(",")])
        print(f"round {r}: egregium {float(vals['seconds']):.2f} s (max RSS "
              f"{int(vals['maxrss_kib']) / 1024:.0f} MiB), sklearn randomized {ts:.2f} s, "
              f"ratio {ts / float(vals['seconds']):.2f}x; sigma[:3] egregium {eg} sklearn {sig[:3]} "
              f"rel diff {np.max(np.abs(eg - sig[:3]) / sig[:3]):.2e}")
    os.remove(path)


if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("what", choices=["reference", "time"])
    p.add_argument("--samples", type=int, default=1000)
    p.add_argument("--vertices", type=int, default=50000)
    p.add_argument("--components", type=int, default=50)
    p.add_argument("--rounds", type=int, default=1)
    a = p.parse_args()
    reference() if a.what == "reference" else time_it(a)
