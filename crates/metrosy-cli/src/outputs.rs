//! Output files collected in memory and written at the end, each atomically (a temporary file
//! in the target folder, then a rename), so that a failed run leaves no partial files; and the
//! folders a command owns, which a new run replaces without leaving an earlier run's files.

use crate::CliError;
use std::path::{Path, PathBuf};

/// Files to write into one folder.
#[derive(Default)]
pub(crate) struct Outputs {
    files: Vec<(String, Vec<u8>)>,
}

impl Outputs {
    /// Adds a file.
    pub(crate) fn add(&mut self, name: &str, bytes: impl Into<Vec<u8>>) {
        self.files.push((name.to_string(), bytes.into()));
    }

    /// Writes every file into `dir` (created); on an error, the temporary files are removed.
    pub(crate) fn commit(&self, dir: &Path) -> Result<Vec<PathBuf>, CliError> {
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError::input(format!("cannot create output folder {}: {e}", dir.display())))?;
        let pid = std::process::id();
        let mut temps = Vec::with_capacity(self.files.len());
        for (name, bytes) in &self.files {
            let tmp = dir.join(format!(".{name}.{pid}.tmp"));
            if let Err(e) = std::fs::write(&tmp, bytes) {
                let _ = std::fs::remove_file(&tmp);
                for (t, _) in &temps {
                    let _ = std::fs::remove_file(t);
                }
                return Err(CliError::input(format!("cannot write {}: {e}", tmp.display())));
            }
            temps.push((tmp, dir.join(name)));
        }
        let mut written = Vec::with_capacity(temps.len());
        for (tmp, target) in temps {
            std::fs::rename(&tmp, &target)
                .map_err(|e| CliError::input(format!("cannot move {} to {}: {e}", tmp.display(), target.display())))?;
            written.push(target);
        }
        Ok(written)
    }
}

/// What a command owns in its output folder: the files it writes, and the subfolders (with
/// their files) that other commands write into it by default. A new run into the folder
/// removes whatever of these it does not write again; anything else makes it refuse.
pub(crate) struct OwnedFolder {
    /// Files the command writes.
    pub files: &'static [&'static str],
    /// Subfolders other commands write into it, with their files.
    pub subfolders: &'static [(&'static str, &'static [&'static str])],
}

/// The folder of `metrosy design` (and of each design of `metrosy demo`): its files (`mesh.obj` and
/// `refinement.json` only when the design refined), and
/// `edited/` that `metrosy edit DIR` writes.
pub(crate) const DESIGN_FOLDER: OwnedFolder = OwnedFolder {
    files: &[
        "field.rawfield",
        "singularities.sings",
        "report.json",
        "field.png",
        "field.svg",
        "streamlines.obj",
        "mesh.obj",
        "refinement.json",
        "spec.sings",
        "hatch.svg",
        "hatch.png",
        "hatch.json",
        "hatch_field.rawfield",
    ],
    subfolders: &[("edited", &["field.rawfield", "field.png", "report.json"])],
};

/// A temporary file that a run interrupted mid-write left (`.NAME.PID.tmp`) for one of `names`.
fn is_stale_temporary(entry: &str, names: &[&str]) -> bool {
    entry
        .strip_prefix('.')
        .and_then(|e| e.strip_suffix(".tmp"))
        .and_then(|e| e.rsplit_once('.'))
        .is_some_and(|(name, pid)| names.contains(&name) && !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
}

/// The names in `dir` (absent: none).
fn entries(dir: &Path) -> Result<Vec<String>, CliError> {
    let read = match std::fs::read_dir(dir) {
        Ok(r) => r,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(CliError::input(format!("cannot read output folder {}: {e}", dir.display()))),
    };
    let mut names = Vec::new();
    for entry in read {
        let entry = entry.map_err(|e| CliError::input(format!("cannot read output folder {}: {e}", dir.display())))?;
        names.push(entry.file_name().to_string_lossy().into_owned());
    }
    names.sort();
    Ok(names)
}

impl OwnedFolder {
    /// Checks that `dir` is absent, empty, or holds only what this folder owns (an earlier run's
    /// outputs); the error names what else it holds. Returns the owned entries present, which a
    /// new run replaces.
    pub(crate) fn check(&self, dir: &Path) -> Result<Vec<PathBuf>, CliError> {
        if dir.exists() && !dir.is_dir() {
            return Err(CliError::input(format!("--out {} is a file, not a folder", dir.display())));
        }
        let mut owned = Vec::new();
        let mut foreign = Vec::new();
        for name in entries(dir)? {
            let path = dir.join(&name);
            if self.files.contains(&name.as_str()) || is_stale_temporary(&name, self.files) {
                owned.push(path);
            } else if let Some((_, files)) = self.subfolders.iter().find(|(sub, _)| *sub == name && path.is_dir()) {
                let inside = entries(&path)?;
                match inside.iter().find(|n| !files.contains(&n.as_str()) && !is_stale_temporary(n, files)) {
                    Some(other) => foreign.push(format!("{name}/{other}")),
                    None => owned.push(path),
                }
            } else {
                foreign.push(name);
            }
        }
        if !foreign.is_empty() {
            const SHOWN: usize = 5;
            let mut list = foreign.iter().take(SHOWN).cloned().collect::<Vec<_>>().join(", ");
            if foreign.len() > SHOWN {
                list.push_str(&format!(" and {} more", foreign.len() - SHOWN));
            }
            return Err(CliError::input(format!(
                "{} holds {list}, which an earlier design did not write; a design replaces only an earlier \
                 design's outputs, so choose a new or empty --out folder, or move those away",
                dir.display()
            )));
        }
        Ok(owned)
    }
}

impl Outputs {
    /// Writes every file into `dir` as [`commit`](Self::commit) does, after checking that `dir`
    /// holds nothing but what `folder` owns; then removes the owned entries of an earlier run
    /// that this one did not write (an `edited/` of an earlier design, say), so that the folder
    /// holds this run's outputs only.
    pub(crate) fn replace(&self, dir: &Path, folder: &OwnedFolder) -> Result<Vec<PathBuf>, CliError> {
        let earlier = folder.check(dir)?;
        let written = self.commit(dir)?;
        for path in earlier.iter().filter(|p| !written.contains(p)) {
            let removed = if path.is_dir() { std::fs::remove_dir_all(path) } else { std::fs::remove_file(path) };
            removed.map_err(|e| CliError::input(format!("cannot remove {} of an earlier run: {e}", path.display())))?;
        }
        Ok(written)
    }
}

/// A file size for people: bytes, KiB or MiB.
pub(crate) fn file_size(bytes: usize) -> String {
    const KIB: f64 = 1024.0;
    let b = bytes as f64;
    if b < KIB {
        format!("{bytes} bytes")
    } else if b < KIB * KIB {
        format!("{:.1} KiB", b / KIB)
    } else {
        format!("{:.1} MiB", b / (KIB * KIB))
    }
}

/// Writes one file atomically.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| CliError::input(format!("{} is not a file path", path.display())))?
        .to_string_lossy()
        .into_owned();
    let mut out = Outputs::default();
    out.add(&name, bytes);
    out.commit(&dir).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commit_writes_every_file_and_no_temporaries() {
        let dir = std::env::temp_dir().join(format!("metrosy-outputs-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut out = Outputs::default();
        out.add("a.txt", "one");
        out.add("b.bin", vec![0u8, 1, 2]);
        let written = out.commit(&dir.join("sub")).ok().unwrap();
        assert_eq!(written.len(), 2);
        assert_eq!(std::fs::read_to_string(dir.join("sub/a.txt")).unwrap(), "one");
        let names: Vec<_> = std::fs::read_dir(dir.join("sub")).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 2, "{names:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn replace_removes_an_earlier_runs_outputs_and_refuses_foreign_files() {
        let dir = std::env::temp_dir().join(format!("metrosy-outputs-replace-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        const FOLDER: OwnedFolder = OwnedFolder { files: &["a.txt", "b.txt"], subfolders: &[("sub", &["c.txt"])] };
        let mut first = Outputs::default();
        first.add("a.txt", "1");
        first.add("b.txt", "1");
        first.replace(&dir, &FOLDER).ok().unwrap();
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("sub/c.txt"), "edit").unwrap();
        std::fs::write(dir.join(".b.txt.123.tmp"), "interrupted").unwrap();
        // The second run writes a.txt only: b.txt, sub/ and the stale temporary go.
        let mut second = Outputs::default();
        second.add("a.txt", "2");
        second.replace(&dir, &FOLDER).ok().unwrap();
        let names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, vec![std::ffi::OsString::from("a.txt")]);
        assert_eq!(std::fs::read_to_string(dir.join("a.txt")).unwrap(), "2");
        // A file the folder does not own is refused, and nothing changes.
        std::fs::write(dir.join("notes.md"), "mine").unwrap();
        let e = second.replace(&dir, &FOLDER).err().unwrap();
        assert!(e.message().contains("notes.md"), "{}", e.message());
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("sub/mine.txt"), "mine").unwrap();
        std::fs::remove_file(dir.join("notes.md")).unwrap();
        let e = second.replace(&dir, &FOLDER).err().unwrap();
        assert!(e.message().contains("sub/mine.txt"), "{}", e.message());
        assert!(dir.join("sub/mine.txt").exists());
        assert!(is_stale_temporary(".field.png.42.tmp", &["field.png"]));
        assert!(
            !is_stale_temporary(".field.png.x.tmp", &["field.png"]) && !is_stale_temporary("field.png", &["field.png"])
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
