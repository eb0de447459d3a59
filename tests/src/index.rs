//! The table of `INDEX.md` beside the shared meshes, parsed at test time so that no count is
//! copied into a test.

use std::path::Path;

/// One row of the table: the figures computed independently of the project.
#[derive(Clone, Debug)]
pub struct IndexRow {
    /// File name relative to the meshes folder (`bad/…` for the bad ones).
    pub file: String,
    /// Vertex records in the file.
    pub vertices: usize,
    /// Triangles (polygons fan-triangulated).
    pub triangles: usize,
    /// Number of polygons the triangles come from, when the file has polygons ("448 (from 224×4-gon)").
    pub polygons: Option<usize>,
    /// Boundary loops.
    pub boundary_loops: usize,
    /// Euler characteristic.
    pub euler_characteristic: i64,
    /// Genus, `None` when "n/a".
    pub genus: Option<i64>,
    /// "yes", or "NO (8 edges)".
    pub edge_manifold: String,
    /// "yes", or "NO (38 verts)".
    pub vertex_manifold: String,
    /// "yes", or a description starting with "NO" / "n/a".
    pub consistently_oriented: String,
    /// Connected components.
    pub components: usize,
    /// Duplicate faces.
    pub duplicate_faces: usize,
    /// Degenerate faces: (repeated index, zero area).
    pub degenerate: (usize, usize),
    /// Free-form notes.
    pub notes: String,
}

impl IndexRow {
    /// Whether the table says the mesh is an oriented manifold (so that it must load).
    pub fn is_oriented_manifold(&self) -> bool {
        self.edge_manifold == "yes" && self.vertex_manifold == "yes" && self.consistently_oriented == "yes"
    }
}

/// The first unsigned integer in `s`.
pub fn first_number(s: &str) -> Option<usize> {
    let start = s.find(|c: char| c.is_ascii_digit())?;
    let digits: String = s[start..].chars().take_while(char::is_ascii_digit).collect();
    digits.parse().ok()
}

/// The number just before `word` in `s` ("1113 unreferenced vertices" → 1113 for "unreferenced").
pub fn number_before(s: &str, word: &str) -> Option<usize> {
    let at = s.find(word)?;
    let head = s[..at].trim_end();
    let digits: String = head.chars().rev().take_while(char::is_ascii_digit).collect();
    digits.chars().rev().collect::<String>().parse().ok()
}

fn integer(cell: &str, what: &str) -> i64 {
    let t = cell.trim();
    let (neg, rest) = t.strip_prefix('-').map_or((false, t), |r| (true, r));
    let n = first_number(rest).unwrap_or_else(|| panic!("INDEX.md: {what} {cell:?} is not a number")) as i64;
    if neg { -n } else { n }
}

/// Parses the table of `INDEX.md` in `dir`.
pub fn read_index(dir: &Path) -> Vec<IndexRow> {
    let text = std::fs::read_to_string(dir.join("INDEX.md")).expect("INDEX.md is readable");
    let mut rows = Vec::new();
    let mut columns: Vec<String> = Vec::new();
    for line in text.lines().filter(|l| l.starts_with('|')) {
        let cells: Vec<String> = line.trim().trim_matches('|').split('|').map(|c| c.trim().to_string()).collect();
        if columns.is_empty() {
            columns = cells;
            continue;
        }
        if cells.iter().all(|c| c.chars().all(|ch| ch == '-' || ch == ':')) {
            continue;
        }
        let col = |name: &str| -> &str {
            let i = columns
                .iter()
                .position(|c| c.starts_with(name))
                .unwrap_or_else(|| panic!("INDEX.md has no column {name}"));
            cells.get(i).map_or("", String::as_str)
        };
        let f = col("F");
        rows.push(IndexRow {
            file: col("file").to_string(),
            vertices: integer(col("V"), "V") as usize,
            triangles: integer(f, "F") as usize,
            polygons: f.split_once("from").and_then(|(_, r)| first_number(r)),
            boundary_loops: integer(col("boundary loops"), "boundary loops") as usize,
            euler_characteristic: integer(col("χ"), "χ"),
            genus: (col("genus") != "n/a").then(|| integer(col("genus"), "genus")),
            edge_manifold: col("edge-manifold").to_string(),
            vertex_manifold: col("vertex-manifold").to_string(),
            consistently_oriented: col("consistently oriented").to_string(),
            components: integer(col("components"), "components") as usize,
            duplicate_faces: integer(col("duplicate faces"), "duplicate faces") as usize,
            degenerate: match col("degenerate").split_once('/') {
                Some((a, b)) => (integer(a, "degenerate") as usize, integer(b, "degenerate") as usize),
                None => panic!("INDEX.md: degenerate {:?} is not \"a / b\"", col("degenerate")),
            },
            notes: col("notes").to_string(),
        });
    }
    assert!(!rows.is_empty(), "INDEX.md has no table rows");
    rows
}
