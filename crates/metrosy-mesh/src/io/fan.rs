//! Fan triangulation of a polygon whose corners are read one at a time, shared by the readers so
//! that a polygon becomes the same triangles, in the same place, in every format.

/// The triangles `(c₀, c_{i−1}, c_i)`, `i ≥ 2`, of a polygon `c₀ c₁ … c_{k−1}`, pushed as its
/// corners arrive: in place in the file's triangle order, with no buffer per polygon.
pub(super) struct Fan {
    first: u32,
    prev: u32,
    corners: u64,
}

impl Fan {
    pub(super) fn new() -> Self {
        Self { first: 0, prev: 0, corners: 0 }
    }

    /// Adds the next corner `v`, and from the third corner on the triangle it closes.
    pub(super) fn push(&mut self, v: u32, triangles: &mut Vec<[u32; 3]>) {
        match self.corners {
            0 => self.first = v,
            1 => {}
            _ => triangles.push([self.first, self.prev, v]),
        }
        self.prev = v;
        self.corners += 1;
    }

    /// Corners added so far.
    pub(super) fn corners(&self) -> u64 {
        self.corners
    }
}

#[cfg(test)]
mod tests {
    use super::Fan;

    #[test]
    fn a_pentagon_is_three_triangles_around_its_first_corner() {
        let mut t = vec![[9, 9, 9]];
        let mut fan = Fan::new();
        for v in [4, 5, 6, 7, 8] {
            fan.push(v, &mut t);
        }
        assert_eq!(fan.corners(), 5);
        assert_eq!(t, [[9, 9, 9], [4, 5, 6], [4, 6, 7], [4, 7, 8]]);
    }
}
