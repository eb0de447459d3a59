//! The planar lattices of Theorem 3.5 (DESIGN §6): the square lattice Z² (quads) and the
//! triangular lattice spanned by `e₁ = (1, 0)`, `e₂ = (1/2, √3/2)` (triangles), with their
//! rotation groups acting on integer lattice coordinates.

use metrosy_mesh::{HalfedgeMesh, VertexId};
use metrosy_metric::ConeSpec;
use nalgebra::{Matrix2, Vector2};
use std::f64::consts::TAU;

/// A planar lattice tessellation whose symmetry group `G_T` the layout's transitions must lie in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Lattice {
    /// Z² with rotations by multiples of π/2: quad meshes, cones of curvature kπ/2.
    Square,
    /// The triangular lattice with rotations by multiples of π/3: triangle meshes, cones of
    /// curvature kπ/3.
    Triangular,
}

/// A 2×2 integer matrix acting on lattice coordinates `(a, b)` of `a e₁ + b e₂`.
pub type IntMatrix = [[i64; 2]; 2];

/// A cone of the spec whose curvature is not a multiple of the lattice's rotation angle.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "{vertex} has curvature {value} = {ratio}·({name}), not an integer multiple: the {lattice:?} lattice needs cones of curvature a multiple of {name}"
)]
pub struct ConeNotInLattice {
    /// The vertex.
    pub vertex: VertexId,
    /// Its target curvature.
    pub value: f64,
    /// `value` divided by the lattice's angle.
    pub ratio: f64,
    /// The lattice.
    pub lattice: Lattice,
    /// The lattice's angle, written out (`π/2` or `π/3`).
    pub name: &'static str,
}

impl Lattice {
    /// The order of the rotation group: 4 (square) or 6 (triangular).
    pub fn order(self) -> u32 {
        match self {
            Lattice::Square => 4,
            Lattice::Triangular => 6,
        }
    }

    /// The rotation angle `2π / order`.
    pub fn angle(self) -> f64 {
        TAU / f64::from(self.order())
    }

    /// The regular valence of an output vertex: 4 (quads) or 6 (triangles).
    pub fn regular_valence(self) -> u32 {
        self.order()
    }

    /// The number of sides of an output face: 4 or 3.
    pub fn face_sides(self) -> usize {
        match self {
            Lattice::Square => 4,
            Lattice::Triangular => 3,
        }
    }

    /// The lattice vectors `e₁`, `e₂`.
    pub fn basis(self) -> [Vector2<f64>; 2] {
        match self {
            Lattice::Square => [Vector2::new(1.0, 0.0), Vector2::new(0.0, 1.0)],
            Lattice::Triangular => [Vector2::new(1.0, 0.0), Vector2::new(0.5, 3f64.sqrt() / 2.0)],
        }
    }

    /// `E = [e₁ e₂]`: Cartesian coordinates of lattice coordinates, `x = E y`.
    pub fn basis_matrix(self) -> Matrix2<f64> {
        let [e1, e2] = self.basis();
        Matrix2::from_columns(&[e1, e2])
    }

    /// `E⁻¹`: lattice coordinates of a Cartesian point.
    pub fn inverse_basis_matrix(self) -> Matrix2<f64> {
        match self {
            Lattice::Square => Matrix2::identity(),
            // [[1, 1/2], [0, √3/2]]⁻¹ = [[1, −1/√3], [0, 2/√3]].
            Lattice::Triangular => Matrix2::new(1.0, -1.0 / 3f64.sqrt(), 0.0, 2.0 / 3f64.sqrt()),
        }
    }

    /// The generator of the rotation group on lattice coordinates: rotation by π/2,
    /// `[[0, −1], [1, 0]]`, or by π/3, `[[0, −1], [1, 1]]` (e₁ ↦ e₂, e₂ ↦ e₂ − e₁).
    pub fn generator(self) -> IntMatrix {
        match self {
            Lattice::Square => [[0, -1], [1, 0]],
            Lattice::Triangular => [[0, -1], [1, 1]],
        }
    }

    /// The integer matrix of the rotation by `r · 2π/order` (any integer `r`, taken mod order).
    pub fn rotation(self, r: i64) -> IntMatrix {
        let n = i64::from(self.order());
        let g = self.generator();
        let mut m = [[1, 0], [0, 1]];
        for _ in 0..r.rem_euclid(n) {
            m = mul(g, m);
        }
        m
    }

    /// The Cartesian matrix of the rotation by `r · 2π/order`.
    pub fn cartesian_rotation(self, r: i64) -> Matrix2<f64> {
        let a = self.angle() * (r.rem_euclid(i64::from(self.order())) as f64);
        Matrix2::new(a.cos(), -a.sin(), a.sin(), a.cos())
    }

    /// The nearest lattice rotation `r` (mod order) to `angle` and the distance to it.
    pub fn nearest_rotation(self, angle: f64) -> (i64, f64) {
        let q = angle / self.angle();
        let r = q.round();
        let dist = ((q - r) * self.angle()).abs();
        ((r as i64).rem_euclid(i64::from(self.order())), if dist.is_finite() { dist } else { f64::INFINITY })
    }

    /// Checks that every cone of `spec` has curvature `k · (2π/order)`, within `1e-9`, and returns
    /// the cones with their `k`.
    pub fn check_spec(self, spec: &ConeSpec) -> Result<Vec<(VertexId, i32)>, ConeNotInLattice> {
        let name = match self {
            Lattice::Square => "π/2",
            Lattice::Triangular => "π/3",
        };
        let mut cones = Vec::new();
        for (vertex, value) in spec.cones() {
            let ratio = value / self.angle();
            let k = ratio.round();
            if !ratio.is_finite() || (ratio - k).abs() > 1e-9 {
                return Err(ConeNotInLattice { vertex, value, ratio, lattice: self, name });
            }
            cones.push((vertex, k as i32));
        }
        Ok(cones)
    }

    /// The cone spec of singularities `(v, k)` of index `k/n` (a `.sings` file: curvature
    /// `2πk/n`), checked against the lattice: `n = 4` on the square lattice gives curvature kπ/2,
    /// `n = 6` on the triangular lattice kπ/3; any `n` is accepted when every curvature is a
    /// multiple of the lattice's angle.
    pub fn spec_from_sings(
        self,
        mesh: &HalfedgeMesh,
        n: u32,
        singularities: &[(VertexId, i32)],
    ) -> Result<(ConeSpec, Vec<(VertexId, i32)>), crate::RemeshError> {
        let spec = ConeSpec::from_cones(mesh, singularities, n)?;
        let cones = self.check_spec(&spec)?;
        Ok((spec, cones))
    }

    /// The expected valence of a cone of curvature `k · (2π/order)`: `order − k`.
    pub fn cone_valence(self, k: i32) -> i64 {
        i64::from(self.order()) - i64::from(k)
    }
}

/// `a · b` for 2×2 integer matrices.
pub fn mul(a: IntMatrix, b: IntMatrix) -> IntMatrix {
    let mut m = [[0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            m[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    m
}

/// `m · y` for an integer matrix and a real vector.
pub fn apply(m: IntMatrix, y: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(m[0][0] as f64 * y.x + m[0][1] as f64 * y.y, m[1][0] as f64 * y.x + m[1][1] as f64 * y.y)
}

/// The angle `π` in lattice steps: half the order (2 or 3).
pub fn half_turn(lattice: Lattice) -> i64 {
    i64::from(lattice.order()) / 2
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn integer_rotations_are_the_cartesian_ones_in_lattice_coordinates() {
        for lattice in [Lattice::Square, Lattice::Triangular] {
            let e = lattice.basis_matrix();
            assert!((e * lattice.inverse_basis_matrix() - Matrix2::identity()).norm() < 1e-15);
            let n = i64::from(lattice.order());
            for r in 0..n {
                let m = lattice.rotation(r);
                let mf = Matrix2::new(m[0][0] as f64, m[0][1] as f64, m[1][0] as f64, m[1][1] as f64);
                // E M E⁻¹ is the Cartesian rotation by r·2π/n.
                let rot = e * mf * lattice.inverse_basis_matrix();
                assert!((rot - lattice.cartesian_rotation(r)).norm() < 1e-12, "{lattice:?} r = {r}");
            }
            assert_eq!(lattice.rotation(n), [[1, 0], [0, 1]]);
            assert_ne!(lattice.rotation(1), [[1, 0], [0, 1]]);
        }
    }

    #[test]
    fn nearest_rotation_rounds_and_measures() {
        let (r, d) = Lattice::Square.nearest_rotation(-PI / 2.0 + 1e-12);
        assert_eq!(r, 3);
        assert!(d < 1e-11);
        let (r, d) = Lattice::Triangular.nearest_rotation(PI / 6.0);
        assert!(r == 0 || r == 1);
        assert!((d - PI / 6.0).abs() < 1e-12);
    }
}
