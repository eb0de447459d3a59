//! Even spacing on the picture (Jobard and Lefer 1997): the projected samples of the strokes of
//! one family in a uniform grid, for the two tests of the method — a new stroke is seeded only
//! at least the separation distance from the others, and a stroke stops when it comes closer
//! than a fraction of it. The separation is measured in the image, so that the ink a family puts
//! on a region of the picture is its width over its spacing there, whatever the foreshortening.

/// Projected stroke samples of one family in a grid of square cells.
#[derive(Debug)]
pub(crate) struct ScreenGrid {
    cell: f64,
    columns: usize,
    rows: usize,
    cells: Vec<Vec<(f32, f32, u32)>>,
}

impl ScreenGrid {
    /// A grid over `width × height` pixels with cells of `cell` pixels.
    pub(crate) fn new(width: usize, height: usize, cell: f64) -> Self {
        let cell = cell.max(1.0);
        let columns = (width as f64 / cell).ceil() as usize + 1;
        let rows = (height as f64 / cell).ceil() as usize + 1;
        Self { cell, columns, rows, cells: vec![Vec::new(); columns * rows] }
    }

    fn cell_of(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let (cx, cy) = ((x / self.cell).floor(), (y / self.cell).floor());
        (cx >= 0.0 && cy >= 0.0 && (cx as usize) < self.columns && (cy as usize) < self.rows)
            .then_some((cx as usize, cy as usize))
    }

    /// Adds the point `(x, y)` of stroke `stroke`.
    pub(crate) fn insert(&mut self, x: f64, y: f64, stroke: u32) {
        if let Some((cx, cy)) = self.cell_of(x, y) {
            self.cells[cy * self.columns + cx].push((x as f32, y as f32, stroke));
        }
    }

    /// Whether a point of a stroke other than `own` lies within `r` of `(x, y)`.
    pub(crate) fn near(&self, x: f64, y: f64, r: f64, own: u32) -> bool {
        self.nearest_within(x, y, r, own).is_some()
    }

    /// The distance to the nearest point of a stroke other than `own` within `r`, if any.
    pub(crate) fn nearest_within(&self, x: f64, y: f64, r: f64, own: u32) -> Option<f64> {
        let reach = (r / self.cell).ceil() as isize;
        let (cx, cy) = ((x / self.cell).floor() as isize, (y / self.cell).floor() as isize);
        let r2 = r * r;
        let mut best: Option<f64> = None;
        for gy in (cy - reach).max(0)..=(cy + reach).min(self.rows as isize - 1) {
            for gx in (cx - reach).max(0)..=(cx + reach).min(self.columns as isize - 1) {
                for &(px, py, s) in &self.cells[gy as usize * self.columns + gx as usize] {
                    if s == own {
                        continue;
                    }
                    let d2 = (f64::from(px) - x).powi(2) + (f64::from(py) - y).powi(2);
                    if d2 < r2 && best.is_none_or(|b| d2 < b) {
                        best = Some(d2);
                    }
                }
            }
        }
        best.map(f64::sqrt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_ignores_the_own_stroke_and_far_points() {
        let mut g = ScreenGrid::new(100, 100, 4.0);
        g.insert(10.0, 10.0, 0);
        g.insert(20.0, 10.0, 1);
        assert!(!g.near(10.5, 10.0, 3.0, 0));
        assert!(g.near(10.5, 10.0, 3.0, 1));
        assert_eq!(g.nearest_within(17.0, 10.0, 5.0, 9).map(|d| d.round()), Some(3.0));
        assert!(!g.near(-50.0, 10.0, 3.0, 9));
    }
}
