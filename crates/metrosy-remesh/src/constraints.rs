//! Exact elimination of linear equality constraints with integer-aware pivots (after Bommes,
//! Zimmer, Kobbelt 2012, "Practical mixed-integer optimization for geometry processing").
//!
//! Each constraint `Σ a_i x_i = b` is expanded in the variables still free and eliminates one of
//! them: a real variable when it has one (the largest coefficient), else an integer variable with
//! coefficient ±1 whose row has only integer coefficients, so that integer values of the free
//! integer variables give integer values of the eliminated ones. A constraint that expands to
//! nothing is redundant (or contradicts the others: an error).

use crate::RemeshError;

/// A linear form `Σ c_j x_j + constant` over free variables.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Form {
    /// `(variable, coefficient)`, sorted by variable, no zeros.
    pub terms: Vec<(u32, f64)>,
    /// The constant.
    pub constant: f64,
}

impl Form {
    /// The value at `x` (one value per variable; only free ones are read).
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.constant + self.terms.iter().map(|&(j, c)| c * x[j as usize]).sum::<f64>()
    }
}

/// Variables, some integer, and the constraints eliminated so far.
#[derive(Clone, Debug)]
pub struct Elimination {
    integer: Vec<bool>,
    /// The expression of every eliminated variable in free ones.
    eliminated: Vec<Option<Form>>,
    /// For every free variable, the eliminated variables whose expressions may mention it.
    users: Vec<Vec<u32>>,
    constraints: usize,
    /// Integer-only rows pivot on their last unit coefficient instead of their first.
    pivot_last: bool,
}

/// Coefficients below this (relative to 1) are taken as zero: every coefficient here is a small
/// integer or a combination of them.
const ZERO: f64 = 1e-12;

fn is_integer(c: f64) -> bool {
    (c - c.round()).abs() <= 1e-9
}

impl Elimination {
    /// `integer.len()` variables, `integer[i]` telling whether variable `i` must be an integer.
    pub fn new(integer: Vec<bool>) -> Self {
        let n = integer.len();
        Self { integer, eliminated: vec![None; n], users: vec![Vec::new(); n], constraints: 0, pivot_last: false }
    }

    /// From now on, a row with integer unknowns only eliminates its highest-numbered unknown of
    /// unit coefficient (not its lowest): rows about auxiliary integers numbered last then
    /// eliminate those first, so that the original unknowns stay free where they can.
    pub fn set_pivot_last(&mut self, last: bool) {
        self.pivot_last = last;
    }

    /// The number of variables.
    pub fn len(&self) -> usize {
        self.integer.len()
    }

    /// Whether there are no variables.
    pub fn is_empty(&self) -> bool {
        self.integer.is_empty()
    }

    /// Whether variable `i` must be an integer.
    pub fn is_integer_variable(&self, i: usize) -> bool {
        self.integer[i]
    }

    /// Whether variable `i` is still free.
    pub fn is_free(&self, i: usize) -> bool {
        self.eliminated[i].is_none()
    }

    /// The form of variable `i` in the free variables.
    pub fn form(&self, i: usize) -> Form {
        match &self.eliminated[i] {
            Some(f) => f.clone(),
            None => Form { terms: vec![(i as u32, 1.0)], constant: 0.0 },
        }
    }

    /// Expands `Σ a_i x_i + constant` in the free variables.
    pub fn expand(&self, row: &[(usize, f64)], constant: f64) -> Form {
        let mut terms: Vec<(u32, f64)> = Vec::with_capacity(row.len());
        let mut k = constant;
        for &(i, a) in row {
            match &self.eliminated[i] {
                Some(f) => {
                    k += a * f.constant;
                    terms.extend(f.terms.iter().map(|&(j, c)| (j, a * c)));
                }
                None => terms.push((i as u32, a)),
            }
        }
        terms.sort_unstable_by_key(|t| t.0);
        let mut merged: Vec<(u32, f64)> = Vec::with_capacity(terms.len());
        for (j, c) in terms {
            match merged.last_mut() {
                Some(last) if last.0 == j => last.1 += c,
                _ => merged.push((j, c)),
            }
        }
        merged.retain(|t| t.1.abs() > ZERO);
        Form { terms: merged, constant: k }
    }

    /// Adds the constraint `Σ a_i x_i = b`, eliminating one free variable (or none when it is
    /// redundant). Returns the variable eliminated.
    pub fn add(&mut self, row: &[(usize, f64)], b: f64) -> Result<Option<usize>, RemeshError> {
        let index = self.constraints;
        self.constraints += 1;
        let form = self.expand(row, -b);
        if form.terms.is_empty() {
            return if form.constant.abs() <= 1e-9 {
                Ok(None)
            } else {
                Err(RemeshError::InconsistentConstraints { constraint: index, residual: form.constant })
            };
        }
        // The first real variable of largest coefficient (ties: the lowest index).
        let real =
            form.terms.iter().filter(|t| !self.integer[t.0 as usize]).fold(None, |best: Option<(u32, f64)>, &t| {
                match best {
                    Some(b) if b.1.abs() >= t.1.abs() => Some(b),
                    _ => Some(t),
                }
            });
        let mut form = form;
        let pivot = match real {
            Some(t) => t,
            None => {
                if !(form.terms.iter().all(|t| is_integer(t.1)) && is_integer(form.constant)) {
                    return Err(RemeshError::NonUnimodular { constraint: index });
                }
                // An integer row with a common factor g: divide it out (Σ g a_i x_i = g b is
                // Σ a_i x_i = b over the integers); a constant not divisible by g has no integer
                // solution.
                let g = form.terms.iter().fold(0i64, |g, t| gcd(g, t.1.round().abs() as i64));
                if g > 1 {
                    let k = form.constant / g as f64;
                    if !is_integer(k) {
                        return Err(RemeshError::InconsistentConstraints {
                            constraint: index,
                            residual: form.constant,
                        });
                    }
                    form.terms.iter_mut().for_each(|t| t.1 = (t.1 / g as f64).round());
                    form.constant = k.round();
                }
                let unit = |t: &&(u32, f64)| (t.1.abs() - 1.0).abs() <= 1e-12;
                let found =
                    if self.pivot_last { form.terms.iter().rev().find(unit) } else { form.terms.iter().find(unit) };
                match found {
                    Some(&t) => t,
                    None => return Err(RemeshError::NonUnimodular { constraint: index }),
                }
            }
        };
        let (p, cp) = pivot;
        // x_p = −(constant + Σ_{j≠p} c_j x_j) / c_p.
        let expr = Form {
            terms: form.terms.iter().filter(|t| t.0 != p).map(|&(j, c)| (j, -c / cp)).collect(),
            constant: -form.constant / cp,
        };
        let users = std::mem::take(&mut self.users[p as usize]);
        for u in users {
            let Some(f) = self.eliminated[u as usize].take() else { continue };
            let Some(pos) = f.terms.iter().position(|t| t.0 == p) else {
                self.eliminated[u as usize] = Some(f);
                continue;
            };
            let c = f.terms[pos].1;
            let mut row: Vec<(usize, f64)> = f.terms.iter().map(|&(j, a)| (j as usize, a)).collect();
            row.remove(pos);
            let mut g = self.expand(&row, f.constant);
            // Add c · expr.
            let extra =
                Form { terms: expr.terms.iter().map(|&(j, a)| (j, a * c)).collect(), constant: expr.constant * c };
            g = add_forms(&g, &extra);
            for &(j, _) in &g.terms {
                self.users[j as usize].push(u);
            }
            self.eliminated[u as usize] = Some(g);
        }
        for &(j, _) in &expr.terms {
            self.users[j as usize].push(p);
        }
        self.eliminated[p as usize] = Some(expr);
        Ok(Some(p as usize))
    }

    /// The free variables.
    pub fn free(&self) -> Vec<usize> {
        (0..self.len()).filter(|&i| self.is_free(i)).collect()
    }
}

/// The greatest common divisor (`gcd(0, b) = b`).
fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// `a + b`.
fn add_forms(a: &Form, b: &Form) -> Form {
    let mut terms = Vec::with_capacity(a.terms.len() + b.terms.len());
    let (mut i, mut j) = (0, 0);
    while i < a.terms.len() || j < b.terms.len() {
        let take_a = j >= b.terms.len() || (i < a.terms.len() && a.terms[i].0 < b.terms[j].0);
        let take_b = i >= a.terms.len() || (j < b.terms.len() && b.terms[j].0 < a.terms[i].0);
        if take_a {
            terms.push(a.terms[i]);
            i += 1;
        } else if take_b {
            terms.push(b.terms[j]);
            j += 1;
        } else {
            terms.push((a.terms[i].0, a.terms[i].1 + b.terms[j].1));
            i += 1;
            j += 1;
        }
    }
    terms.retain(|t: &(u32, f64)| t.1.abs() > ZERO);
    Form { terms, constant: a.constant + b.constant }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eliminates_reals_first_and_keeps_integers_integral() {
        // x0, x1 real; t2, t3 integer. x0 = x1 + t2; x1 = −x0 + t3 ⇒ 2 x0 = t2 + t3 (x0 real pivot).
        let mut e = Elimination::new(vec![false, false, true, true]);
        assert_eq!(e.add(&[(0, 1.0), (1, -1.0), (2, -1.0)], 0.0).unwrap(), Some(0));
        assert_eq!(e.add(&[(1, 1.0), (0, 1.0), (3, -1.0)], 0.0).unwrap(), Some(1));
        // Only integers left: t2 − t3 = 2 eliminates one with a unit pivot.
        let p = e.add(&[(2, 1.0), (3, -1.0)], 2.0).unwrap().unwrap();
        assert!(p == 2 || p == 3);
        // Redundant now, and a contradiction.
        assert_eq!(e.add(&[(2, 1.0), (3, -1.0)], 2.0).unwrap(), None);
        assert!(matches!(e.add(&[(2, 1.0), (3, -1.0)], 3.0), Err(RemeshError::InconsistentConstraints { .. })));
        // 2 t = 1 has no integer solution; 2 t + 3 u = 1 has no unit pivot.
        let mut f = Elimination::new(vec![true, true]);
        assert!(matches!(f.add(&[(0, 2.0)], 1.0), Err(RemeshError::InconsistentConstraints { .. })));
        assert!(matches!(f.add(&[(0, 2.0), (1, 3.0)], 1.0), Err(RemeshError::NonUnimodular { .. })));
        // 2 t = 4 is t = 2.
        assert_eq!(f.add(&[(0, 2.0)], 4.0).unwrap(), Some(0));
        assert_eq!(f.form(0).eval(&[0.0, 0.0]), 2.0);
        // Values: the free integer = 5 gives the others.
        let free = e.free();
        assert_eq!(free.len(), 1);
        let mut x = vec![0.0; 4];
        x[free[0]] = 5.0;
        let t2 = e.form(2).eval(&x);
        let t3 = e.form(3).eval(&x);
        assert!((t2 - t3 - 2.0).abs() < 1e-12);
        let x0 = e.form(0).eval(&x);
        let x1 = e.form(1).eval(&x);
        assert!((x0 - x1 - t2).abs() < 1e-12 && (x1 + x0 - t3).abs() < 1e-12);
    }
}
