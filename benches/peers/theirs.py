"""Times the peers' counterparts (libigl, potpourri3d, scipy) of the operations peer_ops times,
on the same files, and prints JSON. Usage: theirs.py OURS.json REPS > THEIRS.json"""

import json
import statistics
import sys
import time

import igl
import numpy as np
import potpourri3d as pp3d
import scipy.sparse as sp
import scipy.sparse.linalg as spla


def median_time(reps, f):
    out = f()
    times = []
    for _ in range(max(reps, 1)):
        t = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def read_rawfield(path):
    with open(path) as fh:
        n, nf = map(int, fh.readline().split())
        data = np.loadtxt(fh).reshape(nf, n, 3)
    return n, data


def mesh_ops(entry, out_dir, meshes_dir, reps):
    name = entry["mesh"]
    stem = name[: -len(".obj")]
    t_load, (V, F) = median_time(min(reps, 3), lambda: igl.read_triangle_mesh(f"{meshes_dir}/{name}"))
    t_lap, L = median_time(reps, lambda: igl.cotmatrix(V, F))
    sp.save_npz(f"{out_dir}/{stem}.igl_cotmatrix.npz", L.tocsc())
    rhs = np.sin(np.arange(V.shape[0], dtype=float))
    A = (-L).tocsc()
    known = np.array([0], dtype=np.int64)

    def mqwf():
        # min ½xᵀAx − xᵀb with x₀ = 0, i.e. A_ff x_f = b_f (Eigen's sparse LLT inside).
        return igl.min_quad_with_fixed(
            A, -rhs[:, None], known, np.zeros((1, 1)), sp.csc_matrix((0, V.shape[0])), np.zeros((0, 1)), True
        )

    t_mqwf, res = median_time(reps, mqwf)
    x_igl = res
    free = np.arange(1, V.shape[0])

    def splu():
        x = np.zeros(V.shape[0])
        x[free] = spla.splu(A[free][:, free].tocsc()).solve(rhs[free])
        return x

    t_splu, x_lu = median_time(reps, splu)
    np.save(f"{out_dir}/{stem}.igl_solve.npy", np.asarray(x_igl).ravel())
    np.save(f"{out_dir}/{stem}.splu_solve.npy", x_lu)
    t_gauss, K = median_time(reps, lambda: igl.gaussian_curvature(V, F))
    np.save(f"{out_dir}/{stem}.igl_defects.npy", K)
    t_vhs, solver = median_time(reps, lambda: pp3d.MeshVectorHeatSolver(V, F))
    t_tr, _ = median_time(reps, lambda: solver.transport_tangent_vector(0, [1.0, 0.0]))
    fields = []
    for fe in entry["fields"]:
        n, vec = read_rawfield(fe["rawfield"])
        pd1, pd2 = np.ascontiguousarray(vec[:, 0, :]), np.ascontiguousarray(vec[:, 1, :])
        t_s, (is_sing, index) = median_time(
            reps, lambda: igl.find_cross_field_singularities(V, F, pd1, pd2, False)
        )
        sings = [[int(v), int(index[v])] for v in np.nonzero(is_sing)[0]]
        fields.append({"kind": fe["kind"], "time": t_s, "singularities": sings})
    return {
        "mesh": name,
        "load": t_load,
        "cotan_laplacian": t_lap,
        "cholesky_solve": t_mqwf,
        "splu_solve": t_splu,
        "angle_defects": t_gauss,
        "vector_heat_precompute": t_vhs,
        "vector_heat_transport": t_tr,
        "fields": fields,
    }


def main():
    ours = json.load(open(sys.argv[1]))
    reps = int(sys.argv[2])
    out_dir, meshes_dir = sys.argv[3], sys.argv[4]
    result = {"reps": reps, "meshes": [mesh_ops(m, out_dir, meshes_dir, reps) for m in ours["meshes"]]}
    json.dump(result, sys.stdout, indent=1)


if __name__ == "__main__":
    main()
