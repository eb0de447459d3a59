//! The weave: over or under at every crossing, alternating along every strand. Assigned by
//! walking the strands (a two-colouring of the passes, breadth first), then checked on its own.

use crate::strands::Strands;
use std::collections::VecDeque;

/// Over (`true`) or under at each crossing of each strand, and how well it weaves.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Weave {
    /// Per strand, per crossing (in the strand's order): over?
    pub over: Vec<Vec<bool>>,
    /// Constraints the assignment could not meet: consecutive crossings of a strand alike, or
    /// a crossing with both strands over (or both under). 0 on the plain medial graph of an
    /// orientable surface.
    pub conflicts: usize,
}

/// What the independent check of a weave found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct WeaveCheck {
    /// Consecutive crossings along a strand (cyclically) that are both over or both under.
    pub not_alternating: usize,
    /// Crossings whose two passes are both over or both under.
    pub not_one_over_one_under: usize,
    /// Crossings that do not have exactly two passes.
    pub malformed_crossings: usize,
}

impl WeaveCheck {
    /// Whether nothing is wrong.
    pub fn is_woven(&self) -> bool {
        *self == Self::default()
    }
}

impl Weave {
    /// Assigns over and under: each component of the constraint graph (passes linked along
    /// strands and across crossings) starts over at its first pass and alternates from there.
    pub fn assign(strands: &Strands) -> Self {
        let offsets: Vec<usize> = strands
            .strands
            .iter()
            .scan(0, |acc, s| {
                let o = *acc;
                *acc += s.crossings.len();
                Some(o)
            })
            .collect();
        let total: usize = strands.strands.iter().map(|s| s.crossings.len()).sum();
        // Pass id → (strand, crossing index).
        let mut owner = Vec::with_capacity(total);
        for (s, strand) in strands.strands.iter().enumerate() {
            owner.extend((0..strand.crossings.len()).map(|c| (s, c)));
        }
        let mut partner = vec![usize::MAX; total];
        for pair in &strands.passes {
            if let [(s0, c0), (s1, c1)] = pair[..] {
                partner[offsets[s0] + c0] = offsets[s1] + c1;
                partner[offsets[s1] + c1] = offsets[s0] + c0;
            }
        }
        let neighbours = |id: usize| {
            let (s, c) = owner[id];
            let n = strands.strands[s].crossings.len();
            let o = offsets[s];
            [o + (c + 1) % n, o + (c + n - 1) % n, partner[id]]
        };
        let mut colour: Vec<Option<bool>> = vec![None; total];
        let mut queue = VecDeque::new();
        for start in 0..total {
            if colour[start].is_some() {
                continue;
            }
            colour[start] = Some(true);
            queue.push_back(start);
            while let Some(id) = queue.pop_front() {
                let want = !colour[id].unwrap_or(true);
                for n in neighbours(id) {
                    if n != usize::MAX && colour[n].is_none() {
                        colour[n] = Some(want);
                        queue.push_back(n);
                    }
                }
            }
        }
        let over: Vec<Vec<bool>> = strands
            .strands
            .iter()
            .enumerate()
            .map(|(s, strand)| (0..strand.crossings.len()).map(|c| colour[offsets[s] + c] == Some(true)).collect())
            .collect();
        let mut weave = Self { over, conflicts: 0 };
        let check = weave.check(strands);
        weave.conflicts = check.not_alternating + check.not_one_over_one_under;
        weave
    }

    /// Checks alternation along every strand and one-over-one-under at every crossing, reading
    /// only the assignment and the strands.
    pub fn check(&self, strands: &Strands) -> WeaveCheck {
        let mut out = WeaveCheck::default();
        for over in &self.over {
            let n = over.len();
            out.not_alternating += (0..n).filter(|&c| over[c] == over[(c + 1) % n]).count();
        }
        for pair in strands.passes.iter().filter(|p| !p.is_empty()) {
            match pair[..] {
                [(s0, c0), (s1, c1)] => {
                    out.not_one_over_one_under += usize::from(self.over[s0][c0] == self.over[s1][c1]);
                }
                _ => out.malformed_crossings += 1,
            }
        }
        out
    }
}
