//! `metrosy remesh`: files written, the OBJ's counts (made here from its lines), exit code 2 on
//! a spec whose cones are not lattice angles, and the no-spec path (automatic cones).

use std::collections::{HashMap, HashSet};

mod common;

use common::metrosy;

fn scratch(name: &str) -> common::Scratch {
    common::scratch_dir("remesh-cli", name)
}

#[test]
fn cube_spec_on_the_sphere_gives_eight_valence_three_vertices() {
    let dir = scratch("cube");
    let sings = metrosy(&["sample", "builtin:sphere", "--n", "4"]);
    assert!(sings.status.success());
    let spec = dir.0.join("cube.sings");
    std::fs::write(&spec, &sings.stdout).unwrap();
    let out = dir.0.join("out");
    let o = metrosy(&[
        "remesh",
        "builtin:sphere",
        "--spec",
        spec.to_str().unwrap(),
        "--lattice",
        "quad",
        "--faces",
        "300",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["remesh.obj", "param.obj", "report.json", "remesh.png"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let obj = std::fs::read_to_string(out.join("remesh.obj")).unwrap();
    let nv = obj.lines().filter(|l| l.starts_with("v ")).count();
    // All quads, every edge in two faces, every vertex used (asserted by the counter).
    let (chi, valences) = common::quad_counts(&obj);
    assert_eq!(chi, 2);
    let (three, four) = (valences.get(&3).copied().unwrap_or(0), valences.get(&4).copied().unwrap_or(0));
    assert_eq!((three, four), (8, nv - 8));
    // param.obj: one vt per cut-mesh vertex, each face with three v/vt corners.
    let param = std::fs::read_to_string(out.join("param.obj")).unwrap();
    assert!(
        param.lines().filter(|l| l.starts_with("f ")).all(|l| l.split_whitespace().skip(1).all(|c| c.contains('/')))
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["output"]["irregular_vertices"], 8);
}

#[test]
fn off_lattice_cones_exit_with_code_two_naming_the_vertex() {
    let dir = scratch("bad");
    let spec = dir.0.join("six.sings");
    // 12 cones of index 1/6 (curvature π/3): fine for triangles, not for quads.
    let body: String = (0..12).map(|i| format!("{i} 1\n")).collect();
    std::fs::write(&spec, format!("6 12\n{body}")).unwrap();
    let out = dir.0.join("out");
    let o = metrosy(&[
        "remesh",
        "builtin:sphere",
        "--spec",
        spec.to_str().unwrap(),
        "--lattice",
        "quad",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("vertex 0") && err.contains("π/2"), "{err}");
    assert!(!out.exists());
}

/// Valence of every vertex of a polygon OBJ's faces (distinct neighbours), counted from its lines.
fn obj_valences(obj: &str) -> (usize, Vec<Vec<usize>>, HashMap<usize, usize>) {
    let nv = obj.lines().filter(|l| l.starts_with("v ")).count();
    let faces: Vec<Vec<usize>> = obj
        .lines()
        .filter(|l| l.starts_with("f "))
        .map(|l| l.split_whitespace().skip(1).map(|t| t.split('/').next().unwrap().parse().unwrap()).collect())
        .collect();
    let mut nbrs: HashMap<usize, HashSet<usize>> = HashMap::new();
    for f in &faces {
        for i in 0..f.len() {
            let (a, b) = (f[i], f[(i + 1) % f.len()]);
            nbrs.entry(a).or_default().insert(b);
            nbrs.entry(b).or_default().insert(a);
        }
    }
    (nv, faces, nbrs.into_iter().map(|(v, n)| (v, n.len())).collect())
}

#[test]
fn without_a_spec_low_distortion_quad_cones_are_the_only_irregular_vertices() {
    let Some((report, _)) = automatic_cones_are_the_only_irregular_vertices("quad", 4, &[]) else { return };
    // The default bounds are tried in order; the one used is one of them, after the refused ones.
    let bound = report["auto_cones"]["max_log_scale_bound"].as_f64().unwrap();
    let refused = report["auto_cones"]["refused_tries"].as_array().unwrap();
    assert_eq!(bound, [0.4, 0.5, 0.8, 1.0][refused.len()]);
}

/// `--cones minimal` on spot_low (genus 0): the eight cones of a cube, each of valence 3.
#[test]
fn minimal_cones_are_eight_valence_three_vertices() {
    let Some((_, count)) = automatic_cones_are_the_only_irregular_vertices("quad", 4, &["--cones", "minimal"]) else {
        return;
    };
    assert_eq!(count, 8);
}

#[test]
fn without_a_spec_low_distortion_triangle_cones_are_the_only_irregular_vertices() {
    automatic_cones_are_the_only_irregular_vertices("triangle", 6, &[]);
}

/// `--max-log-scale`: a tighter bound places more cones (counted from spec.sings), and they are
/// still exactly the irregular vertices of the output; the report names the bound.
#[test]
fn a_tighter_max_log_scale_places_more_cones_still_the_only_irregular_vertices() {
    let Some((loose, few)) = automatic_cones_are_the_only_irregular_vertices("quad", 4, &["--max-log-scale", "1.5"])
    else {
        return;
    };
    let Some((tight, many)) = automatic_cones_are_the_only_irregular_vertices("quad", 4, &["--max-log-scale", "0.6"])
    else {
        return;
    };
    assert_eq!(loose["auto_cones"]["max_log_scale_bound"], 1.5);
    assert_eq!(tight["auto_cones"]["max_log_scale_bound"], 0.6);
    assert!(many > few, "{many} cones at 0.6, {few} at 1.5");
}

#[test]
fn a_bound_that_is_not_positive_exits_with_code_two_naming_it() {
    let dir = scratch("bad-bound");
    let out = dir.0.join("out");
    let o = metrosy(&["remesh", "builtin:sphere", "--max-log-scale", "0", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("max_log_scale = 0"), "{err}");
    assert!(!out.exists());
}

/// spot_low remeshed without a spec on `lattice` (order `n`: 4 or 6) with `extra` options: the
/// cones of spec.sings are of order n, Σ k = n χ, and they are exactly the irregular vertices of
/// remesh.obj, each of valence (regular valence) − k. The report and the number of cones in
/// spec.sings, or `None` without the shared meshes.
fn automatic_cones_are_the_only_irregular_vertices(
    lattice: &str,
    n: usize,
    extra: &[&str],
) -> Option<(serde_json::Value, usize)> {
    automatic_cones_on("spot_low", 2, "1500", lattice, n, extra)
}

/// [`automatic_cones_are_the_only_irregular_vertices`] on the shared mesh `name` of Euler
/// characteristic `chi`, at `faces` output faces.
fn automatic_cones_on(
    name: &str,
    chi: i64,
    faces: &str,
    lattice: &str,
    n: usize,
    extra: &[&str],
) -> Option<(serde_json::Value, usize)> {
    let mesh = metrosy_tests::mesh_file(&format!("{name}.obj"))?;
    let dir = scratch(&format!("auto-{name}-{lattice}{}", extra.join("")));
    let out = dir.0.join("out");
    let mut args = vec!["remesh", mesh.to_str().unwrap(), "--lattice", lattice, "--faces", faces];
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--out", out.to_str().unwrap()]);
    let o = metrosy(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The regular valence and face size of the lattice: 4 and 4 (quads), 6 and 3 (triangles).
    let (regular, sides) = if n == 4 { (4, 4) } else { (6, 3) };
    let text = std::fs::read_to_string(out.join("spec.sings")).expect("spec.sings written");
    let mut lines = text.lines();
    let head: Vec<usize> = lines.next().unwrap().split_whitespace().map(|t| t.parse().unwrap()).collect();
    assert_eq!(head[0], n);
    let cones: Vec<(usize, i32)> = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            (t[0].parse().unwrap(), t[1].parse().unwrap())
        })
        .collect();
    assert_eq!(cones.len(), head[1]);
    assert!(!cones.is_empty());
    assert_eq!(cones.iter().map(|c| c.1).sum::<i32>(), chi as i32 * n as i32);
    // The remesh: the input's χ, irregular vertices exactly as many as the cones, each cone's output
    // vertex (found by position: input vertex i at its coordinates) of valence regular − k.
    let obj = std::fs::read_to_string(out.join("remesh.obj")).unwrap();
    let (nv, faces, valence) = obj_valences(&obj);
    assert!(faces.iter().all(|f| f.len() == sides));
    let edges: HashSet<(usize, usize)> = faces
        .iter()
        .flat_map(|f| (0..f.len()).map(move |i| (f[i].min(f[(i + 1) % f.len()]), f[i].max(f[(i + 1) % f.len()]))))
        .collect();
    assert_eq!(nv as i64 - edges.len() as i64 + faces.len() as i64, chi);
    let irregular: Vec<usize> = valence.iter().filter(|&(_, &d)| d != regular).map(|(&v, _)| v).collect();
    assert_eq!(irregular.len(), cones.len(), "irregular vertices {irregular:?} vs cones {cones:?}");
    let input = std::fs::read_to_string(&mesh).unwrap();
    let in_pos: Vec<[f64; 3]> = input.lines().filter(|l| l.starts_with("v ")).map(parse_v).collect();
    let out_pos: Vec<[f64; 3]> = obj.lines().filter(|l| l.starts_with("v ")).map(parse_v).collect();
    for &(v, k) in &cones {
        let p = in_pos[v];
        let (nearest, d) = out_pos
            .iter()
            .enumerate()
            .map(|(i, q)| (i + 1, (0..3).map(|c| (p[c] - q[c]).powi(2)).sum::<f64>().sqrt()))
            .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        assert!(d < 1e-6, "cone at input vertex {v} has no output vertex (nearest {d})");
        assert_eq!(valence[&nearest] as i32, regular as i32 - k, "cone at input vertex {v}, k = {k}");
    }
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let strategy = if extra.contains(&"minimal") { "minimal" } else { "low_distortion" };
    assert_eq!(report["auto_cones"]["strategy"], strategy);
    assert!(report["auto_cones"]["why"].as_str().is_some_and(|w| !w.is_empty()));
    Some((report, cones.len()))
}

/// amphora (genus 2) without a spec: the automatic cones are shifted so that the handle loops
/// turn by lattice rotations (report.json `auto_cones.shift`: moves made, every loop closer to
/// the lattice than before), and the cones written to spec.sings — the shifted ones — are
/// exactly the irregular vertices of remesh.obj; `--no-cone-shift` keeps them as placed.
#[test]
fn automatic_cones_on_genus_two_are_shifted_and_still_the_only_irregular_vertices() {
    let Some((shifted, count)) = automatic_cones_on("amphora", -2, "2000", "quad", 4, &[]) else { return };
    let shift = &shifted["auto_cones"]["shift"];
    assert!(shift["moves"].as_u64().unwrap() > 0, "{shift}");
    let worst =
        |key: &str| shift[key].as_array().unwrap().iter().map(|x| x.as_f64().unwrap().abs()).fold(0.0, f64::max);
    assert!(worst("loops_off_lattice_after") < worst("loops_off_lattice_before"), "{shift}");
    let Some((placed, placed_count)) = automatic_cones_on("amphora", -2, "2000", "quad", 4, &["--no-cone-shift"])
    else {
        return;
    };
    assert!(placed["auto_cones"]["shift"].is_null());
    assert_eq!(count, placed_count, "the shift moves cones, it does not add or remove them");
}

fn parse_v(l: &str) -> [f64; 3] {
    let t: Vec<f64> = l.split_whitespace().skip(1).take(3).map(|t| t.parse().unwrap()).collect();
    [t[0], t[1], t[2]]
}

/// `--quantization`: the default (`auto`) and `qgp` quantize quads with cones by the T-mesh,
/// `greedy` by rounding — read back from report.json, with the T-mesh's separatrices (3 per
/// cone of curvature π/2) and the irregular vertices counted; `qgp` on triangles is refused.
#[test]
fn quantization_flag_selects_the_strategy() {
    let dir = scratch("quantization");
    let spec = dir.0.join("cube.sings");
    std::fs::write(&spec, metrosy(&["sample", "builtin:sphere", "--n", "4"]).stdout).unwrap();
    let run = |flag: Option<&str>, name: &str| -> serde_json::Value {
        let out = dir.0.join(name);
        let mut args = vec!["remesh", "builtin:sphere", "--spec", spec.to_str().unwrap(), "--faces", "300"];
        if let Some(q) = flag {
            args.extend(["--quantization", q]);
        }
        args.extend(["--out", out.to_str().unwrap()]);
        let o = metrosy(&args);
        assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
    };
    for (flag, strategy) in [(None, "qgp"), (Some("qgp"), "qgp"), (Some("greedy"), "greedy"), (Some("auto"), "qgp")] {
        let r = run(flag, &format!("{flag:?}").replace(['"', '(', ')'], ""));
        assert_eq!(r["quantization"]["strategy"], strategy, "{flag:?}");
        assert_eq!(r["output"]["irregular_vertices"], 8, "{flag:?}");
        if strategy == "qgp" {
            assert_eq!(r["quantization"]["tmesh"]["separatrices"], 24, "{flag:?}");
            assert_eq!(r["quantization"]["integer_unknowns"], 0, "{flag:?}");
        } else {
            assert!(r["quantization"]["tmesh"].is_null());
        }
    }
    let tri = dir.0.join("tri.sings");
    std::fs::write(&tri, metrosy(&["sample", "builtin:sphere", "--n", "6"]).stdout).unwrap();
    let out = dir.0.join("tri");
    let o = metrosy(&[
        "remesh",
        "builtin:sphere",
        "--spec",
        tri.to_str().unwrap(),
        "--lattice",
        "triangle",
        "--faces",
        "300",
        "--quantization",
        "qgp",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("T-mesh quantization"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}
