//! Output files collected in memory and written at the end, each atomically (a temporary file
//! in the target folder, then a rename), so that a failed run leaves no partial files.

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
}
