//! Quantization, the translational part of Theorem 3.5: scale the seamless layout by `s = 1/H`
//! and find a layout `u` close to `s·u⁰` whose seam translations are lattice vectors and whose
//! cones are lattice points (one cone pinned at the origin), by greedy rounding with re-solves
//! (Bommes, Zimmer, Kobbelt 2009, "Mixed-integer quadrangulation").
//!
//! Unknowns, in lattice coordinates (`x = E y`): two reals per cut-mesh vertex, two integers per
//! seam arc (its translation), and the cones' coordinates (integers). The transitions
//! `y_left = M_r y_right + τ` are hard constraints, eliminated exactly ([`Elimination`]); the
//! objective is the area-weighted Dirichlet energy of `u − s·u⁰` (per face, the cotangent form of
//! the face, positive semi-definite even at obtuse angles). The normal matrix is analysed and
//! factorized once with the K free integers pinned; K + 1 solves give the reals as an affine
//! function of the integers, so each rounding step (fix the integer nearest to an integer,
//! re-solve the others) is a dense solve of the K × K Schur complement, not a sparse one.
//!
//! If parameter triangles are flipped after rounding, stiffening (Bommes et al. 2009) raises the
//! weights of the flipped faces and their neighbours and re-solves the reals with the integers
//! kept (a refactorization of the same pattern), up to [`QuantizeOptions::stiffening`] rounds.
//! Then every parameter triangle is checked with the exact `orient2d`; flipped ones are reported
//! as [`RemeshError::FlippedTriangles`], not repaired.
//!
//! [`Quantization::Qgp`] chooses the integers differently ([`qgp`]): from the T-mesh of the
//! cones' separatrices in the unquantized map, with integer T-arc lengths that cannot collapse
//! two cones; those lengths become integer rows eliminated with the seamless constraints, and
//! the reals are re-solved as above (greedy rounding only for integers the T-mesh leaves free).

pub mod qgp;

use crate::RemeshError;
use crate::constraints::{Elimination, Form};
use crate::layout::{SeamlessLayout, flipped_faces, orient};
use metrosy_mesh::nalgebra::{DMatrix, DVector, Point2, Vector2};
use metrosy_mesh::{FaceData, FaceId, HalfedgeMesh, VertexId};
use metrosy_sparse::SpdSolver;
use std::collections::BTreeMap;

/// How the integer unknowns are chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Quantization {
    /// [`Quantization::Qgp`] on the square lattice with at least one cone, and
    /// [`Quantization::Greedy`] if QGP is refused there (the refusal kept in
    /// [`Quantized::qgp_refusal`]) or on other layouts.
    #[default]
    Auto,
    /// Greedy rounding with re-solves (mixed-integer quadrangulation); any lattice.
    Greedy,
    /// Integer lengths of the separatrices' T-mesh (QGP, [`qgp`]); square lattice, ≥ 1 cone
    /// (anything else is refused with [`qgp::QgpError`]).
    Qgp,
}

impl Quantization {
    /// The strategy used for `lattice` with `cones` cones.
    pub fn resolve(self, lattice: crate::Lattice, cones: usize) -> Self {
        match self {
            Quantization::Auto if lattice == crate::Lattice::Square && cones > 0 => Quantization::Qgp,
            Quantization::Auto => Quantization::Greedy,
            other => other,
        }
    }
}

/// Options of [`quantize`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct QuantizeOptions {
    /// How the integers are chosen.
    pub quantization: Quantization,
    /// Target edge length `H` of the output, in the flat metric's units.
    pub size: f64,
    /// Variables within this distance of an integer are fixed together in one round.
    pub batch_distance: f64,
    /// Stiffening rounds after rounding while some parameter triangle is flipped (0: none).
    pub stiffening: usize,
}

impl QuantizeOptions {
    /// [`Quantization::Auto`], size 1, batch distance 1e-6, 30 stiffening rounds.
    pub const DEFAULT: Self =
        Self { quantization: Quantization::Auto, size: 1.0, batch_distance: 1e-6, stiffening: 30 };
    /// Sets [`QuantizeOptions::quantization`].
    pub fn with_quantization(mut self, quantization: Quantization) -> Self {
        self.quantization = quantization;
        self
    }
    /// Sets [`QuantizeOptions::size`].
    pub fn with_size(mut self, size: f64) -> Self {
        self.size = size;
        self
    }
    /// Sets [`QuantizeOptions::stiffening`].
    pub fn with_stiffening(mut self, rounds: usize) -> Self {
        self.stiffening = rounds;
        self
    }
    /// Sets [`QuantizeOptions::batch_distance`].
    pub fn with_batch_distance(mut self, d: f64) -> Self {
        self.batch_distance = d;
        self
    }
}

impl Default for QuantizeOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// An integer-grid map: the quantized layout.
#[derive(Clone, Debug)]
pub struct Quantized {
    /// Position of every cut-mesh vertex, Cartesian, in units of `H` (lattice points are
    /// `a e₁ + b e₂` for integers a, b).
    pub copy_uv: Vec<Vector2<f64>>,
    /// The same in lattice coordinates.
    pub copy_lattice: Vec<Vector2<f64>>,
    /// Per seam arc: its rotation (steps) and integer translation in lattice coordinates.
    pub transitions: Vec<(i64, [i64; 2])>,
    /// Largest distance of a rounded value (translation or cone coordinate) from its integer.
    pub max_integer_error: f64,
    /// Largest violation of a transition by the quantized layout (lattice coordinates).
    pub max_transition_residual: f64,
    /// Integer unknowns left after eliminating the constraints.
    pub integer_unknowns: usize,
    /// Greedy rounding steps (each a solve of the integers' Schur complement).
    pub rounds: usize,
    /// Stiffening rounds made after rounding.
    pub stiffening: usize,
    /// Dirichlet energy of `u − s·u⁰` after rounding, relative to that of `s·u⁰`.
    pub relative_energy: f64,
    /// The T-mesh and its lengths, with [`Quantization::Qgp`].
    pub qgp: Option<qgp::QgpReport>,
    /// Why QGP was refused, when [`Quantization::Auto`] fell back to greedy rounding.
    pub qgp_refusal: Option<Box<RemeshError>>,
}

impl Quantized {
    /// Corner positions per face (Cartesian, units of `H`).
    pub fn corners(&self, mesh: &HalfedgeMesh, layout: &SeamlessLayout) -> FaceData<[Point2<f64>; 3]> {
        mesh.faces()
            .map(|f| {
                let [a, b, c] = mesh
                    .face_halfedges(f)
                    .map(|h| Point2::from(self.copy_uv[layout.copy_of_corner[h.index()] as usize]));
                [a, b, c]
            })
            .collect()
    }
}

/// Quantizes `layout` of `mesh` (the flat triangulation's connectivity) with `cones` (the first is
/// pinned at the origin), by [`QuantizeOptions::quantization`].
pub fn quantize(
    mesh: &HalfedgeMesh,
    layout: &SeamlessLayout,
    cones: &[VertexId],
    options: &QuantizeOptions,
) -> Result<Quantized, RemeshError> {
    if !(options.size.is_finite() && options.size > 0.0) {
        return Err(RemeshError::Option { name: "size", value: options.size, range: "positive and finite" });
    }
    let with_qgp = || -> Result<Quantized, RemeshError> {
        let (report, rows) = qgp::prepare(mesh, layout, cones, 1.0 / options.size)?;
        let (q, skipped_rows) = solve(mesh, layout, cones, options, Some(&rows))?;
        Ok(Quantized { qgp: Some(qgp::QgpReport { skipped_rows, ..report }), ..q })
    };
    let greedy = || Ok(solve(mesh, layout, cones, options, None)?.0);
    match (options.quantization, options.quantization.resolve(layout.lattice, cones.len())) {
        (Quantization::Qgp, _) => with_qgp(),
        (Quantization::Auto, Quantization::Qgp) => match with_qgp() {
            Ok(q) => Ok(q),
            // Both refused: a fold is reported as QGP's (fewer flips, in every case measured),
            // anything else as greedy's, whose refusals callers know (a fold makes the command
            // try other cones).
            Err(e) => match greedy() {
                Ok(q) => Ok(Quantized { qgp_refusal: Some(Box::new(e)), ..q }),
                Err(_) if matches!(e, RemeshError::FlippedTriangles { .. }) => Err(e),
                Err(g) => Err(g),
            },
        },
        _ => greedy(),
    }
}

/// The quantization with the seamless constraints and, if given, `extra` integer rows (on
/// auxiliary integer unknowns numbered after the layout's); also the number of extra rows left
/// out because, expanded in the free unknowns, they had no unit pivot (their integers are then
/// rounded greedily).
fn solve(
    mesh: &HalfedgeMesh,
    layout: &SeamlessLayout,
    cones: &[VertexId],
    options: &QuantizeOptions,
    extra: Option<&qgp::integrate::IntegerRows>,
) -> Result<(Quantized, usize), RemeshError> {
    let lattice = layout.lattice;
    let s = 1.0 / options.size;
    let nc = layout.num_copies();
    let na = layout.cut.arcs.len();
    let y = |c: usize, k: usize| 2 * c + k;
    let tau = |a: usize, k: usize| 2 * nc + 2 * a + k;
    let mut integer = vec![false; 2 * nc + 2 * na + extra.map_or(0, |e| e.extra)];
    integer[2 * nc..].iter_mut().for_each(|x| *x = true);
    let mut is_cone = vec![false; mesh.num_vertices()];
    for &c in cones {
        is_cone[c.index()] = true;
    }
    for (c, v) in layout.copy_vertex.iter().enumerate() {
        if is_cone[v.index()] {
            integer[y(c, 0)] = true;
            integer[y(c, 1)] = true;
        }
    }
    let mut elim = Elimination::new(integer);
    // The seamless constraints y_L − M y_R − τ = 0.
    for (a, arc) in layout.cut.arcs.iter().enumerate() {
        let m = lattice.rotation(layout.transitions[a].rotation);
        for &h in &arc.halfedges {
            let t = mesh.twin(h);
            let copy = |x: metrosy_mesh::HalfedgeId| layout.copy_of_corner[x.index()] as usize;
            for (l, r) in [(copy(h), copy(mesh.next(t))), (copy(mesh.next(h)), copy(t))] {
                for (k, mk) in m.iter().enumerate() {
                    let row =
                        [(y(l, k), 1.0), (y(r, 0), -(mk[0] as f64)), (y(r, 1), -(mk[1] as f64)), (tau(a, k), -1.0)];
                    elim.add(&row, 0.0)?;
                }
            }
        }
    }
    // The gauge: the first cone (or, without cones, the first copy) at the origin.
    let pin = cones.first().and_then(|&c| layout.copy_vertex.iter().position(|&v| v == c)).unwrap_or(0);
    for k in 0..2 {
        elim.add(&[(y(pin, k), 1.0)], 0.0)?;
    }
    // The T-mesh's rows eliminate its auxiliary unknowns (numbered last) first.
    let mut skipped_rows = 0;
    if let Some(extra) = extra {
        elim.set_pivot_last(true);
        for (row, b) in &extra.rows {
            match elim.add(row, *b) {
                Err(RemeshError::NonUnimodular { .. }) => skipped_rows += 1,
                other => {
                    other?;
                }
            }
        }
    }

    // Targets in lattice coordinates: g_c = s E⁻¹ (u⁰_c − u⁰_pin).
    let einv = lattice.inverse_basis_matrix();
    let e = lattice.basis_matrix();
    let gram = e.transpose() * e;
    let target: Vec<Vector2<f64>> = layout.copy_uv.iter().map(|u| einv * ((u - layout.copy_uv[pin]) * s)).collect();

    // Free variables and their index in the reduced system.
    let free = elim.free();
    let mut index = vec![usize::MAX; elim.len()];
    for (i, &v) in free.iter().enumerate() {
        index[v] = i;
    }
    let n = free.len();
    let forms: Vec<[Form; 2]> = (0..nc).map(|c| [elim.form(y(c, 0)), elim.form(y(c, 1))]).collect();

    // Per face and edge: its cotangent weight, the target difference and the difference's form.
    let mut edges: Vec<(FaceId, f64, Vector2<f64>, [Diff; 2])> = Vec::with_capacity(3 * mesh.num_faces());
    let mut base_energy = 0.0;
    for f in mesh.faces() {
        let hs = mesh.face_halfedges(f);
        let pts = layout.corners[f];
        for (i, &h) in hs.iter().enumerate() {
            let w = edge_weight(&pts, i);
            let ci = layout.copy_of_corner[h.index()] as usize;
            let cj = layout.copy_of_corner[mesh.next(h).index()] as usize;
            let d0 = target[cj] - target[ci];
            base_energy += w * d0.dot(&(gram * d0));
            let d = [0, 1].map(|k| difference(&forms[cj][k], &forms[ci][k], &index));
            edges.push((f, w, d0, d));
        }
    }
    let mut face_weight = vec![1.0; mesh.num_faces()];
    let (pattern, mut values, mut rhs) = assemble(n, &edges, &face_weight, &gram);
    let (col_ptr, row_idx) = pattern;
    // The reals are eliminated for the integers: one factorization of the real block (the free
    // integers pinned), K + 1 solves, then greedy rounding on the K × K Schur complement
    // S v = c, which is the same minimization restricted to the integers.
    let integer_free: Vec<usize> = (0..n).filter(|&i| elim.is_integer_variable(free[i])).collect();
    let k = integer_free.len();
    let mut solver = SpdSolver::from_columns(n, col_ptr.clone(), row_idx.clone(), &integer_free)?;
    solver.factorize_values(&values)?;
    let zeros = vec![0.0; n];
    let x0 = solver.solve_with_pinned(&rhs, &zeros)?;
    let units: Vec<Vec<f64>> = integer_free
        .iter()
        .map(|&i| {
            let mut u = vec![0.0; n];
            u[i] = 1.0;
            u
        })
        .collect();
    let unit_refs: Vec<&[f64]> = units.iter().map(Vec::as_slice).collect();
    let zero_refs: Vec<&[f64]> = vec![zeros.as_slice(); k];
    let columns = solver.solve_many_with_pinned(&zero_refs, &unit_refs)?;
    let matvec = |values: &[f64], x: &[f64]| -> Vec<f64> {
        let mut y = vec![0.0; n];
        for col in 0..n {
            for pos in col_ptr[col]..col_ptr[col + 1] {
                y[row_idx[pos]] += values[pos] * x[col];
            }
        }
        y
    };
    let hx0 = matvec(&values, &x0);
    let mut schur = DMatrix::<f64>::zeros(k, k);
    for (c, col) in columns.iter().enumerate() {
        let hz = matvec(&values, col);
        for (r, &i) in integer_free.iter().enumerate() {
            schur[(r, c)] = hz[i];
        }
    }
    let c: Vec<f64> = integer_free.iter().map(|&i| rhs[i] - hx0[i]).collect();
    let mut fixed: Vec<Option<f64>> = vec![None; k];
    let mut rounds = 0;
    let v: Vec<f64> = loop {
        let open: Vec<usize> = (0..k).filter(|&j| fixed[j].is_none()).collect();
        let mut cur: Vec<f64> = fixed.iter().map(|x| x.unwrap_or(0.0)).collect();
        if !open.is_empty() {
            let m = open.len();
            let mut a = DMatrix::<f64>::zeros(m, m);
            let mut r = DVector::<f64>::zeros(m);
            for (p, &j) in open.iter().enumerate() {
                r[p] = c[j] - (0..k).filter_map(|l| fixed[l].map(|x| schur[(j, l)] * x)).sum::<f64>();
                for (q, &l) in open.iter().enumerate() {
                    a[(p, q)] = schur[(j, l)];
                }
            }
            let sol = a
                .cholesky()
                .ok_or(RemeshError::Quantization {
                    reason: "the integer unknowns' Schur complement is not positive definite",
                })?
                .solve(&r);
            for (p, &j) in open.iter().enumerate() {
                cur[j] = sol[p];
            }
        }
        rounds += 1;
        let Some(best) = open.iter().map(|&j| (cur[j] - cur[j].round()).abs()).min_by(f64::total_cmp) else {
            break cur;
        };
        for &j in &open {
            if (cur[j] - cur[j].round()).abs() <= best.max(options.batch_distance) {
                fixed[j] = Some(cur[j].round());
            }
        }
    };
    // z = x0 + Σ v_k z⁽ᵏ⁾, with the integers exactly v.
    let mut pinned_values = vec![0.0; n];
    let mut solution = x0;
    for (j, col) in columns.iter().enumerate() {
        if v[j] != 0.0 {
            solution.iter_mut().zip(col).for_each(|(s, &x)| *s += v[j] * x);
        }
        solution[integer_free[j]] = v[j];
        pinned_values[integer_free[j]] = v[j];
    }
    // Stiffening (Bommes et al. 2009, §5): with the integers kept, raise the weight of flipped
    // faces and their neighbours and re-solve the reals, until no face is flipped or the rounds
    // run out (then the flips are reported).
    let mut stiffening = 0;
    loop {
        let lattice_of = |z: &[f64]| -> Vec<Vector2<f64>> {
            let mut x = vec![0.0; elim.len()];
            for (i, &v) in free.iter().enumerate() {
                x[v] = z[i];
            }
            forms.iter().map(|[a, b]| Vector2::new(a.eval(&x), b.eval(&x))).collect()
        };
        let uv: Vec<Vector2<f64>> = lattice_of(&solution).iter().map(|l| e * l).collect();
        let flipped: Vec<FaceId> = mesh
            .faces()
            .filter(|&f| {
                let c = mesh.face_halfedges(f).map(|h| Point2::from(uv[layout.copy_of_corner[h.index()] as usize]));
                orient(&c) <= 0.0
            })
            .collect();
        if flipped.is_empty() || stiffening >= options.stiffening {
            break;
        }
        stiffening += 1;
        for &f in &flipped {
            face_weight[f.index()] *= 4.0;
            for h in mesh.face_halfedges(f) {
                if let Some(g) = mesh.opposite_face(h) {
                    face_weight[g.index()] *= 2.0;
                }
            }
        }
        (_, values, rhs) = assemble(n, &edges, &face_weight, &gram);
        solver.factorize_values(&values)?;
        solution = solver.solve_with_pinned(&rhs, &pinned_values)?;
    }

    // Every variable's value.
    let mut x = vec![0.0; elim.len()];
    for (i, &v) in free.iter().enumerate() {
        x[v] = solution[i];
    }
    let value = |i: usize| elim.form(i).eval(&x);
    let copy_lattice: Vec<Vector2<f64>> = (0..nc).map(|c| Vector2::new(value(y(c, 0)), value(y(c, 1)))).collect();
    let copy_uv: Vec<Vector2<f64>> = copy_lattice.iter().map(|l| e * l).collect();
    let mut max_integer_error = 0.0f64;
    let mut transitions = Vec::with_capacity(na);
    for a in 0..na {
        let t = [value(tau(a, 0)), value(tau(a, 1))];
        max_integer_error = max_integer_error.max((t[0] - t[0].round()).abs()).max((t[1] - t[1].round()).abs());
        transitions.push((layout.transitions[a].rotation, [t[0].round() as i64, t[1].round() as i64]));
    }
    for (c, v) in layout.copy_vertex.iter().enumerate() {
        if is_cone[v.index()] {
            let l = copy_lattice[c];
            max_integer_error = max_integer_error.max((l.x - l.x.round()).abs()).max((l.y - l.y.round()).abs());
        }
    }
    let mut max_transition_residual = 0.0f64;
    for (a, arc) in layout.cut.arcs.iter().enumerate() {
        let m = lattice.rotation(transitions[a].0);
        let t = Vector2::new(transitions[a].1[0] as f64, transitions[a].1[1] as f64);
        for &h in &arc.halfedges {
            let tw = mesh.twin(h);
            let copy = |x: metrosy_mesh::HalfedgeId| layout.copy_of_corner[x.index()] as usize;
            for (l, r) in [(copy(h), copy(mesh.next(tw))), (copy(mesh.next(h)), copy(tw))] {
                let res = copy_lattice[l] - (crate::lattice::apply(m, copy_lattice[r]) + t);
                max_transition_residual = max_transition_residual.max(res.abs().max());
            }
        }
    }
    let q = Quantized {
        copy_uv,
        copy_lattice,
        transitions,
        max_integer_error,
        max_transition_residual,
        integer_unknowns: integer_free.len(),
        rounds,
        stiffening,
        relative_energy: 0.0,
        qgp: None,
        qgp_refusal: None,
    };
    let corners = q.corners(mesh, layout);
    let energy = dirichlet(mesh, layout, &q, &target, &gram);
    let flipped = flipped_faces(mesh, &corners);
    if !flipped.is_empty() {
        return Err(RemeshError::FlippedTriangles { stage: "quantization", faces: flipped });
    }
    debug_assert!(mesh.faces().all(|f: FaceId| orient(&corners[f]) > 0.0));
    Ok((Quantized { relative_energy: if base_energy > 0.0 { energy / base_energy } else { 0.0 }, ..q }, skipped_rows))
}

/// Compressed columns of a symmetric pattern: column pointers and row indices.
type Pattern = (Vec<usize>, Vec<usize>);

/// A difference `y_j − y_i` (one coordinate) as reduced-index terms and a constant.
type Diff = (Vec<(usize, f64)>, f64);

/// The compressed columns (pattern) and values of the normal matrix of
/// `Σ_f weight_f Σ_edges w (d − d⁰)ᵀ G (d − d⁰)` over `n` unknowns, and its right-hand side. The
/// pattern depends on the edges only, so every call with other weights gives the same one.
fn assemble(
    n: usize,
    edges: &[(FaceId, f64, Vector2<f64>, [Diff; 2])],
    face_weight: &[f64],
    gram: &metrosy_mesh::nalgebra::Matrix2<f64>,
) -> (Pattern, Vec<f64>, Vec<f64>) {
    let mut entries: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    let mut rhs = vec![0.0; n];
    for i in 0..n {
        entries.insert((i, i), 0.0);
    }
    for (f, w, d0, d) in edges {
        let w = w * face_weight[f.index()];
        for a in 0..2 {
            for b in 0..2 {
                let g = w * gram[(a, b)];
                if gram[(a, b)] == 0.0 {
                    continue;
                }
                for &(p, cp) in &d[a].0 {
                    for &(q, cq) in &d[b].0 {
                        *entries.entry((p, q)).or_insert(0.0) += g * cp * cq;
                    }
                    // −∂/∂z_p of the cross term: g c_p (d⁰_b − const_b).
                    rhs[p] += g * cp * (d0[b] - d[b].1);
                }
            }
        }
    }
    // Compressed columns (BTreeMap order is row-major over (row, col); transpose to columns).
    let mut by_col: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    for (&(r, c), &v) in &entries {
        by_col[c].push((r, v));
    }
    let mut col_ptr = vec![0usize];
    let mut row_idx = Vec::new();
    let mut values = Vec::new();
    for col in &by_col {
        for &(r, v) in col {
            row_idx.push(r);
            values.push(v);
        }
        col_ptr.push(row_idx.len());
    }
    ((col_ptr, row_idx), values, rhs)
}

/// `a − b` in reduced indices: linear terms and constant.
fn difference(a: &Form, b: &Form, index: &[usize]) -> (Vec<(usize, f64)>, f64) {
    let mut t: Vec<(usize, f64)> = a.terms.iter().map(|&(j, c)| (index[j as usize], c)).collect();
    t.extend(b.terms.iter().map(|&(j, c)| (index[j as usize], -c)));
    t.sort_unstable_by_key(|x| x.0);
    let mut merged: Vec<(usize, f64)> = Vec::with_capacity(t.len());
    for (j, c) in t {
        match merged.last_mut() {
            Some(last) if last.0 == j => last.1 += c,
            _ => merged.push((j, c)),
        }
    }
    merged.retain(|x| x.1 != 0.0);
    (merged, a.constant - b.constant)
}

/// The cotangent weight of a developed face's edge from corner `i` to corner `i + 1`:
/// cot(angle at corner `i + 2`) / 2.
fn edge_weight(pts: &[Point2<f64>; 3], i: usize) -> f64 {
    let (pa, pb, pc) = (pts[i], pts[(i + 1) % 3], pts[(i + 2) % 3]);
    let (u, v) = (pa - pc, pb - pc);
    0.5 * u.dot(&v) / (u.x * v.y - u.y * v.x)
}

/// The Dirichlet energy of `u − s·u⁰` (lattice coordinates, Gram matrix `gram`).
fn dirichlet(
    mesh: &HalfedgeMesh,
    layout: &SeamlessLayout,
    q: &Quantized,
    target: &[Vector2<f64>],
    gram: &metrosy_mesh::nalgebra::Matrix2<f64>,
) -> f64 {
    let mut energy = 0.0;
    for f in mesh.faces() {
        let hs = mesh.face_halfedges(f);
        let pts = layout.corners[f];
        for (i, &h) in hs.iter().enumerate() {
            let w = edge_weight(&pts, i);
            let ci = layout.copy_of_corner[h.index()] as usize;
            let cj = layout.copy_of_corner[mesh.next(h).index()] as usize;
            let d = (q.copy_lattice[cj] - q.copy_lattice[ci]) - (target[cj] - target[ci]);
            energy += w * d.dot(&(gram * d));
        }
    }
    energy
}
