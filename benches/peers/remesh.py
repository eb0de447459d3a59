"""metrosy remesh beside Instant Meshes and QuadriFlow on the same meshes at the same target face
count, every output measured by the one measuring code below (numpy + scipy), the table written
into docs/REMESH.md between <!-- peers:begin --> and <!-- peers:end -->.

Usage: remesh.py TABLE METROSY_BIN MESHES_DIR OUT_DIR REMESH.md TARGET COMMAND MESH...
       remesh.py instant|quadriflow IN.obj OUT.obj TARGET   (one peer run, in its own process:
       a crash of a peer is a row that says so, not a lost table; prints its time as JSON)
"""

import json
import os
import subprocess
import sys
import time

import numpy as np
from scipy.spatial import cKDTree

HAUSDORFF_SAMPLES = 100_000  # area-spread points per side, plus every vertex
CANDIDATES = 16  # triangles tried per query point: those of its nearest samples


# ---------------------------------------------------------------- one peer run (subprocess)

def run_instant(src, dst, target):
    import pyinstantmeshes

    # Pure-quad mode extracts a quad-dominant mesh of the target size and then splits every face
    # into quads (about 4× as many): ask for a quarter so that the output is near the target.
    t = time.perf_counter()
    pyinstantmeshes.remesh_file(src, dst, target_face_count=max(target // 4, 1), extrinsic=True, pure_quad=True,
                                deterministic=True)
    return time.perf_counter() - t


def run_quadriflow(src, dst, target):
    from pyQuadriFlow import pyQuadriFlow

    v, polys = read_obj(src)
    faces = [p for p in polys]
    t = time.perf_counter()
    out = pyQuadriFlow.pyquadriflow(target, 0, v.tolist(), faces, False, False, False, False, False)
    elapsed = time.perf_counter() - t
    with open(dst, "w") as f:
        for p in out["vertices"]:
            f.write(f"v {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}\n")
        for q in out["faces"]:
            f.write("f " + " ".join(str(i + 1) for i in q) + "\n")
    return elapsed


# ---------------------------------------------------------------- the measuring code (all tools)

def read_obj(path):
    verts, faces = [], []
    with open(path) as f:
        for line in f:
            t = line.split()
            if not t:
                continue
            if t[0] == "v":
                verts.append([float(x) for x in t[1:4]])
            elif t[0] == "f":
                idx = [int(c.split("/")[0]) for c in t[1:]]
                n = len(verts)
                faces.append([i - 1 if i > 0 else n + i for i in idx])
    return np.asarray(verts, dtype=float), faces


def fan(faces):
    return np.asarray([[p[0], p[i], p[i + 1]] for p in faces for i in range(1, len(p) - 1)], dtype=np.int64)


def manifold(faces, nv):
    """Every edge in exactly two faces, once in each direction (consistent orientation), and the
    faces around every used vertex one fan (no pinched vertex)."""
    directed = {}
    for fi, p in enumerate(faces):
        for i in range(len(p)):
            e = (p[i], p[(i + 1) % len(p)])
            if e[0] == e[1] or e in directed:
                return False
            directed[e] = fi
    for (a, b) in directed:
        if (b, a) not in directed:
            return False
    # around vertex v: the corner (a → v → b) links edge (a, v) to edge (v, b); one cycle per vertex
    nxt = {}
    for p in faces:
        for i in range(len(p)):
            a, v, b = p[i - 1], p[i], p[(i + 1) % len(p)]
            nxt[(v, a)] = b  # the corner entered from a leaves to b: the next face around v
    nbrs = {}
    for (a, b) in directed:
        nbrs.setdefault(a, []).append(b)
    for v, ns in nbrs.items():
        start = ns[0]
        cur, steps = start, 0
        while True:
            # the face with corner (cur → v → x): edge (cur, v) then leaves to x; walk around v
            x = nxt.get((v, cur))
            if x is None:
                return False
            cur = x
            steps += 1
            if cur == start or steps > len(ns):
                break
        if cur != start or steps != len(ns):
            return False
    return True


def valences(faces, nv):
    nb = [set() for _ in range(nv)]
    for p in faces:
        for i in range(len(p)):
            a, b = p[i], p[(i + 1) % len(p)]
            nb[a].add(b)
            nb[b].add(a)
    return np.asarray([len(s) for s in nb])


def corner_errors(v, faces, ideal):
    errs = []
    for p in faces:
        k = len(p)
        for i in range(k):
            a, o, b = v[p[i - 1]], v[p[i]], v[p[(i + 1) % k]]
            e1, e2 = a - o, b - o
            c = np.dot(e1, e2) / max(np.linalg.norm(e1) * np.linalg.norm(e2), 1e-300)
            errs.append(abs(np.degrees(np.arccos(np.clip(c, -1, 1))) - ideal))
    return np.asarray(errs)


def sample(v, tris, n, rng):
    a, b, c = v[tris[:, 0]], v[tris[:, 1]], v[tris[:, 2]]
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    which = rng.choice(len(tris), size=n, p=area / area.sum())
    r1, r2 = rng.random(n), rng.random(n)
    s = np.sqrt(r1)
    pts = (1 - s)[:, None] * a[which] + (s * (1 - r2))[:, None] * b[which] + (s * r2)[:, None] * c[which]
    return np.vstack([pts, v[np.unique(tris)]]), np.concatenate([which, -np.ones(len(np.unique(tris)), int)])


def point_triangle_distance(p, a, b, c):
    """Distance of points p (M×3) to triangles (a, b, c) (M×3 each), vectorised (Ericson's regions)."""
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = np.einsum("ij,ij->i", ab, ap), np.einsum("ij,ij->i", ac, ap)
    bp = p - b
    d3, d4 = np.einsum("ij,ij->i", ab, bp), np.einsum("ij,ij->i", ac, bp)
    cp = p - c
    d5, d6 = np.einsum("ij,ij->i", ab, cp), np.einsum("ij,ij->i", ac, cp)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    denom = va + vb + vc
    denom = np.where(np.abs(denom) < 1e-300, 1e-300, denom)
    v_ = vb / denom
    w_ = vc / denom
    q = a + ab * v_[:, None] + ac * w_[:, None]  # interior
    with np.errstate(divide="ignore", invalid="ignore"):
        # edge regions
        m = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
        t = np.where(m, d1 / (d1 - d3), 0)
        q = np.where(m[:, None], a + ab * t[:, None], q)
        m = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
        t = np.where(m, d2 / (d2 - d6), 0)
        q = np.where(m[:, None], a + ac * t[:, None], q)
        m = (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0)
        t = np.where(m, (d4 - d3) / ((d4 - d3) + (d5 - d6)), 0)
        q = np.where(m[:, None], b + (c - b) * t[:, None], q)
    # vertex regions last (they win)
    q = np.where(((d1 <= 0) & (d2 <= 0))[:, None], a, q)
    q = np.where(((d3 >= 0) & (d4 <= d3))[:, None], b, q)
    q = np.where(((d6 >= 0) & (d5 <= d6))[:, None], c, q)
    return np.linalg.norm(p - q, axis=1)


def one_sided(points, v, tris, rng):
    """Largest distance of `points` to the surface (v, tris): the nearest of the triangles of the
    CANDIDATES nearest dense samples of that surface, each measured exactly."""
    dense, owner = sample(v, tris, 4 * HAUSDORFF_SAMPLES, rng)
    keep = owner >= 0
    tree = cKDTree(dense[keep])
    owner = owner[keep]
    _, idx = tree.query(points, k=CANDIDATES)
    best = np.full(len(points), np.inf)
    for j in range(CANDIDATES):
        t = tris[owner[idx[:, j]]]
        d = point_triangle_distance(points, v[t[:, 0]], v[t[:, 1]], v[t[:, 2]])
        best = np.minimum(best, d)
    return best.max()


def measure(out_path, in_v, in_tris, diag):
    v, faces = read_obj(out_path)
    tris = fan(faces)
    nv = len(v)
    used = np.unique(tris) if len(tris) else np.array([], int)
    val = valences(faces, nv)[used]
    sides = [len(p) for p in faces]
    quads = all(s == 4 for s in sides)
    rng = np.random.default_rng(1)
    a, _ = sample(v, tris, HAUSDORFF_SAMPLES, rng)
    b, _ = sample(in_v, in_tris, HAUSDORFF_SAMPLES, rng)
    h = max(one_sided(a, in_v, in_tris, rng), one_sided(b, v, tris, rng))
    errs = corner_errors(v, faces, 90.0)
    edges = {(min(p[i], p[(i + 1) % len(p)]), max(p[i], p[(i + 1) % len(p)])) for p in faces for i in range(len(p))}
    return {
        "faces": len(faces),
        "vertices": int(len(used)),
        "non_quads": int(sum(1 for s in sides if s != 4)),
        "irregular": int((val != 4).sum()),
        "valences": {int(k): int(c) for k, c in zip(*np.unique(val, return_counts=True))},
        "angle_mean": float(errs.mean()),
        "angle_p95": float(np.percentile(errs, 95)),
        "hausdorff": float(h / diag),
        "manifold": manifold(faces, nv),
        "euler": int(len(used) - len(edges) + len(faces)),
        "pure_quad": quads,
    }


# ---------------------------------------------------------------- the table

def run_peer(kind, src, dst, target):
    p = subprocess.run([sys.executable, __file__, kind, src, dst, str(target)], capture_output=True, text=True)
    if p.returncode != 0:
        msg = (p.stderr.strip().splitlines() or [f"exit {p.returncode}"])[-1]
        return None, f"failed: {msg}"
    return json.loads(p.stdout.strip().splitlines()[-1])["time"], None  # Instant Meshes logs to stdout


def run_metrosy(binary, src, out_dir, target, extra):
    args = [binary, "--quiet", "remesh", src, "--lattice", "quad", "--faces", str(target), "--out", out_dir] + extra
    t = time.perf_counter()
    p = subprocess.run(args, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if p.returncode != 0:
        msg = p.stderr.strip().replace("\n", " ").replace("|", "\\|")
        for prefix in ("error: ", "remesh: "):
            msg = msg[len(prefix):] if msg.startswith(prefix) else msg
        return None, wall, f"{msg} (exit {p.returncode})"
    return json.load(open(os.path.join(out_dir, "report.json"))), wall, None


def fmt_valences(vals):
    irregular = {k: c for k, c in vals.items() if k != 4}
    return ", ".join(f"{k}:{c}" for k, c in sorted(irregular.items())) or "—"


def table(argv):
    binary, meshes, out, md_path, target, command = argv[:6]
    target = int(target)
    names = argv[6:]
    have = {}
    for mod, peer in (("pyinstantmeshes", "instant"), ("pyQuadriFlow", "quadriflow")):
        try:
            __import__(mod)
            have[peer] = None
        except ImportError as e:
            have[peer] = f"skipped: `{mod}` not installed ({e})"
            print(f"peer {peer} {have[peer]}", file=sys.stderr)
    rows = []
    for name in names:
        src = os.path.join(meshes, name + ".obj")
        in_v, in_polys = read_obj(src)
        in_tris = fan(in_polys)
        diag = float(np.linalg.norm(in_v.max(0) - in_v.min(0)))
        label = f"{name} ({len(in_tris)} F)"
        spec = os.path.join(meshes, "..", "peers", name + ".sings")
        runs = [("metrosy, automatic cones (low distortion)", "auto", ["--cones", "low-distortion"]),
                ("metrosy, automatic cones (smoothest field)", "smoothest", ["--cones", "smoothest"]),
                ("metrosy, automatic cones (minimal)", "minimal", ["--cones", "minimal"])]
        if os.path.isfile(spec):
            runs.append(("metrosy, `shared/peers/" + name + ".sings`", "spec", ["--spec", spec]))
        for tool, tag, extra in runs:
            d = os.path.join(out, name, "metrosy_" + tag)
            rep, wall, err = run_metrosy(binary, src, d, target, extra)
            if err:
                rows.append((label, tool, None, None, f"refused: {err}"))
                continue
            m = measure(os.path.join(d, "remesh.obj"), in_v, in_tris, diag)
            tm = rep["timings_s"]
            core = sum(tm[k] for k in ("metric", "layout", "quantize", "extract")) + (tm.get("auto_cones") or 0)
            core += tm.get("refused_tries") or 0  # tighter bounds whose quantization folded
            core += tm.get("unfold") or 0  # rounds refused before the input was split where it folds
            cones = len(rep["cones"])
            note = f"{cones} cones"
            auto = rep.get("auto_cones") or {}
            if auto.get("max_log_scale_bound") is not None:
                note += f", \\|log scale\\| ≤ {auto['max_log_scale_bound']:g}"
                folded = [f"{t['max_log_scale']:g} ({t['cones']} cones)" for t in auto.get("refused_tries", [])]
                if folded:
                    note += "; folded first: " + ", ".join(folded)
            rounds = ((rep.get("route") or {}).get("unfold") or {}).get("rounds") or []
            if rounds:
                split = sum(r["split_edges"] for r in rounds)
                note += f"; input split where the metric folded it ({len(rounds)} round, {split} edges)"
            rows.append((label, tool, m, f"{core:.2f} ({wall:.2f})", note))
        for peer, tool in (("instant", "Instant Meshes (pure quad, extrinsic)"), ("quadriflow", "QuadriFlow")):
            if have[peer]:
                rows.append((label, tool, None, None, have[peer]))
                continue
            os.makedirs(os.path.join(out, name), exist_ok=True)
            dst = os.path.join(out, name, peer + ".obj")
            t, err = run_peer(peer, src, dst, target)
            if err:
                rows.append((label, tool, None, None, err))
                continue
            rows.append((label, tool, measure(dst, in_v, in_tris, diag), f"{t:.2f}", ""))
        print(f"{name} done", file=sys.stderr)
    lines = [
        "<!-- peers:begin -->",
        f"Generated by `{command}` (`benches/peers/remesh.py`); target {target} faces; every output measured by "
        "the same code (remesh.py's `measure`, numpy + scipy: valences from the face list, corner angles "
        "|θ − 90°| of every polygon corner, symmetric Hausdorff distance from "
        f"{HAUSDORFF_SAMPLES} area-spread samples plus all vertices per side to the exact nearest of "
        f"{CANDIDATES} candidate triangles, as a fraction of the input's bounding-box diagonal; manifold = every "
        "edge in two faces, once each way, one fan of faces around each vertex). Time: metrosy's is the sum of "
        "its stages from report.json (automatic cones, metric, layout, quantization, extraction, the tries "
        "of tighter `--max-log-scale` bounds refused because the quantization folded, and the rounds refused "
        "before an unfold) and, in "
        "brackets, the wall time of the whole command (load, its own measures, the picture); the peers' is "
        "their Python call (Instant Meshes reads and writes the files itself; QuadriFlow's includes the ctypes "
        "conversions). One run on a shared 2-core machine.",
        "",
        "| mesh | tool | F out | irregular | valences ≠ 4 | non-quads | angle err mean / p95 | Hausdorff | manifold (χ) | time (s) | note |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for label, tool, m, t, note in rows:
        if m is None:
            lines.append(f"| {label} | {tool} | | | | | | | | | {note} |")
        else:
            lines.append(
                f"| {label} | {tool} | {m['faces']} | {m['irregular']} | {fmt_valences(m['valences'])} | "
                f"{m['non_quads']} | {m['angle_mean']:.2f}° / {m['angle_p95']:.2f}° | {m['hausdorff']:.4f} | "
                f"{'yes' if m['manifold'] else 'no'} ({m['euler']}) | {t} | {note} |"
            )
    lines.append("<!-- peers:end -->")
    block = "\n".join(lines)
    doc = open(md_path).read()
    b, e = "<!-- peers:begin -->", "<!-- peers:end -->"
    if b in doc and e in doc:
        doc = doc[: doc.index(b)] + block + doc[doc.index(e) + len(e):]
    else:
        doc = doc.rstrip("\n") + "\n\n## Side by side: Instant Meshes and QuadriFlow\n\n" + block + "\n"
    open(md_path, "w").write(doc)
    print(block)


def main():
    kind = sys.argv[1]
    if kind in ("instant", "quadriflow"):
        src, dst, target = sys.argv[2], sys.argv[3], int(sys.argv[4])
        t = (run_instant if kind == "instant" else run_quadriflow)(src, dst, target)
        print(json.dumps({"time": t}))
    elif kind == "table":
        table(sys.argv[2:])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
