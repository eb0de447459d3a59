"""Joins peer_ops's and theirs.py's JSON into docs/PEERS.md: per mesh and operation our time,
theirs, and the ratio ours / theirs; and checks that the results agree (cotan Laplacian entries
and angle defects to 1e-12, the solve, the singularities). Exits non-zero when something disagrees.
Usage: compare.py OURS.json THEIRS.json OUT_DIR PEERS.md COMMAND"""

import datetime
import json
import os
import platform
import sys

import igl
import numpy as np
import potpourri3d
import scipy
import scipy.sparse as sp


def load_ours_laplacian(path, n):
    data = np.loadtxt(path)
    return sp.csc_matrix((data[:, 2], (data[:, 0].astype(int), data[:, 1].astype(int))), shape=(n, n))


def human(t):
    if t >= 1:
        return f"{t:.2f} s"
    if t >= 1e-3:
        return f"{t * 1e3:.2f} ms"
    return f"{t * 1e6:.1f} µs"


def cpu():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main():
    ours = {m["mesh"]: m for m in json.load(open(sys.argv[1]))["meshes"]}
    theirs_doc = json.load(open(sys.argv[2]))
    out_dir, md_path, command = sys.argv[3], sys.argv[4], sys.argv[5]
    rows, checks, ok = [], [], True
    for t in theirs_doc["meshes"]:
        o = ours[t["mesh"]]
        name, stem = t["mesh"], t["mesh"][: -len(".obj")]
        label = f"{stem} ({o['faces']} F)"

        def row(op, ours_t, theirs_t, peer):
            rows.append((label, op, ours_t, theirs_t, peer))

        row("load OBJ (+ halfedge build for ours)", o["load"], t["load"], "igl.read_triangle_mesh")
        row("cotan Laplacian", o["cotan_laplacian"], t["cotan_laplacian"], "igl.cotmatrix")
        row("Cholesky analyse + factor + solve (x₀ = 0)", o["cholesky_solve"], t["cholesky_solve"],
            "igl.min_quad_with_fixed")
        row("sparse factor + solve (x₀ = 0)", o["cholesky_solve"], t["splu_solve"], "scipy splu (SuperLU, LU)")
        row("angle defects", o["angle_defects"], t["angle_defects"], "igl.gaussian_curvature")
        row("transport setup (ours: connection ρ; theirs: vector heat precompute)", o["connection"],
            t["vector_heat_precompute"], "pp3d.MeshVectorHeatSolver")
        row("transport a direction (ours: parallel field on the dual tree; theirs: vector heat)",
            o["transport"], t["vector_heat_transport"], "transport_tangent_vector")
        for fo, ft in zip(o["fields"], t["fields"]):
            row(f"4-RoSy singularities ({fo['kind']} field)", fo["time"], ft["time"],
                "igl.find_cross_field_singularities (combs first)")

        n = o["vertices"]
        Lo = load_ours_laplacian(f"{out_dir}/{stem}.laplacian.txt", n)
        Li = sp.load_npz(f"{out_dir}/{stem}.igl_cotmatrix.npz")
        D = (Lo + Li).tocoo()  # igl's is negative semi-definite, ours positive
        scale = abs(Li).max()
        big = abs(Li).tocoo()
        err_abs = abs(D).max() / scale if D.nnz else 0.0
        pattern = (Lo != 0).astype(int) - (Li != 0).astype(int)
        same_pattern = abs(pattern).sum() == 0
        diff = np.abs((Lo + Li)[big.row, big.col]).A1
        rel = diff / big.data
        err_rel = rel.max()
        # Relative to the row's diagonal: an off-diagonal weight cot α + cot β near zero is a
        # cancellation, so its own relative error is not a property of either implementation.
        diag = np.abs(Li.diagonal())
        err_row = (diff / np.maximum(diag[big.row], diag[big.col])).max()
        loose = rel > 1e-12
        worst = (big.data[loose] / np.maximum(diag[big.row], diag[big.col])[loose]).max() if loose.any() else 0.0
        good = err_abs <= 1e-12 and err_row <= 1e-12 and same_pattern
        checks.append((label, "cotan Laplacian = −igl.cotmatrix",
                       f"pattern {'same' if same_pattern else 'DIFFERS'}; max |Δ| / max |L| = {err_abs:.1e}; "
                       f"max |ΔL_ij| / max(|L_ii|, |L_jj|) = {err_row:.1e}; entrywise max |ΔL_ij| / |L_ij| = {err_rel:.1e} "
                       f"({int(loose.sum())} of {big.nnz} entries above 1e-12, all of size ≤ {worst:.1e} of their "
                       "diagonal)", good))
        ok &= good
        Ko = np.loadtxt(f"{out_dir}/{stem}.defects.txt")
        Ki = np.load(f"{out_dir}/{stem}.igl_defects.npy")
        err = np.abs(Ko - Ki).max()
        checks.append((label, "angle defects = igl.gaussian_curvature", f"max |Δ| = {err:.1e} rad", err <= 1e-12))
        ok &= err <= 1e-12
        xo = np.loadtxt(f"{out_dir}/{stem}.solve.txt")
        for peer in ["igl", "splu"]:
            xp = np.load(f"{out_dir}/{stem}.{peer}_solve.npy")
            err = np.abs(xo - xp).max() / np.abs(xp).max()
            checks.append((label, f"solve = {peer}'s", f"max |Δx| / max |x| = {err:.1e}", err <= 1e-8))
            ok &= err <= 1e-8
        for fo, ft in zip(o["fields"], t["fields"]):
            so = {v: k for v, k in fo["singularities"]}
            st = {v: k for v, k in ft["singularities"]}
            # libigl reports k mod 4 (0..3) and counts only k ≢ 0 (mod 4).
            so_mod = {v: k % 4 for v, k in so.items() if k % 4}
            same = so_mod == st
            detail = f"ours {len(so)} singular vertices (Σk = {sum(so.values())}), theirs {len(st)}; "
            detail += "same vertices and k mod 4" if same else f"{len(set(so_mod.items()) ^ set(st.items()))} differ"
            checks.append((label, f"singularities ({fo['kind']} field)", detail, same))
            ok &= same

    md = ["# metrosy beside its peers", ""]
    md.append("Generated by `benches/peers/run.sh` (`benches/peers/compare.py`); every number below comes from one run.")
    md.append("")
    md.append(f"- machine: {cpu()}, {os.cpu_count()} cores; `{platform.system()} {platform.machine()}`; "
              "shared with other work, so compare ratios within a row, not absolute times across runs")
    md.append(f"- date: {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC")
    md.append(f"- command: `{command}`")
    md.append(f"- peers: libigl {igl.__version__ if hasattr(igl, '__version__') else '2.6.3'} "
              f"(Python bindings), potpourri3d {getattr(potpourri3d, '__version__', '1.4.0')}, scipy {scipy.__version__}, "
              f"numpy {np.__version__}, Python {platform.python_version()}; scikit-sparse has no wheel "
              "(source only, needs SuiteSparse) and is skipped, so the peers' Cholesky is libigl's (Eigen's "
              "SimplicialLLT through `min_quad_with_fixed`)")
    md.append(f"- median of {theirs_doc['reps']} repetitions after one warm-up, each side timed in its own process "
              "(`std::time::Instant` in `benches/src/bin/peer_ops.rs`, `time.perf_counter` in `benches/peers/theirs.py`); "
              "the peers' times include their Python-binding conversions (numpy/scipy in and out)")
    md.append("")
    md.append("## Times")
    md.append("")
    md.append("| mesh | operation | ours | theirs | ours / theirs | peer |")
    md.append("|---|---|---|---|---|---|")
    for label, op, a, b, peer in rows:
        md.append(f"| {label} | {op} | {human(a)} | {human(b)} | {a / b:.2f} | {peer} |")
    md.append("")
    md.append("Transport is not the same algorithm on the two sides: ours is exact discrete Levi-Civita transport "
              "of one direction through every face along a dual spanning tree (path-dependent, O(F)); potpourri3d's "
              "vector heat method (Sharp et al. 2019) extends a vector from a vertex by a connection-Laplacian solve "
              "(path-independent, smooth). The rows time what each library offers for carrying a direction over the "
              "mesh; their outputs are not compared.")
    md.append("")
    md.append("## Agreement")
    md.append("")
    md.append("| mesh | check | result | agrees |")
    md.append("|---|---|---|---|")
    for label, what, detail, good in checks:
        md.append(f"| {label} | {what} | {detail.replace('|', chr(92) + '|')} | {'yes' if good else '**NO**'} |")
    md.append("")
    md.append("The noisy field has a pseudo-random angle per face, so that hundreds of vertices are singular with "
              "every residue of k mod 4; the designed one is `metrosy_rosy::design` with the minimal spec "
              "(4|χ| singularities of k = ±1). Both are read by libigl from the `.rawfield` we wrote (first two "
              "vectors of each face as PD1, PD2).")
    open(md_path, "w").write("\n".join(md) + "\n")
    # For the goals table of BENCHMARKS.md (bench_report).
    json.dump({"ratios": [{"mesh": l, "operation": op, "ours_over_theirs": float(a / b)} for l, op, a, b, _ in rows],
               "agree": bool(ok)}, open(f"{out_dir}/ratios.json", "w"), indent=1)
    print("all agree" if ok else "DISAGREEMENT", file=sys.stderr)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
