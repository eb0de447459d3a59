//! Where the shared meshes and reference files are, and what a test does when they are absent.

use std::path::{Path, PathBuf};

/// Whether this run is CI's (`CI=true`): there every shared file a test asks for must exist.
pub fn on_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true")
}

/// `None` after saying on stderr that the test skips for want of `what`; a panic under
/// `CI=true`, where a skip would pass a test that did not run.
fn absent<T>(what: &str, path: &Path) -> Option<T> {
    if on_ci() {
        panic!("{what} not found at {} (set METROSY_MESHES); required under CI=true", path.display());
    }
    eprintln!("skipping: {what} not found at {} (set METROSY_MESHES)", path.display());
    None
}

/// The folder of the shared meshes: `METROSY_MESHES`, or `shared/meshes` beside the workspace.
/// `None` (with a note on stderr) when it is absent; under `CI=true` its absence is a failure.
pub fn meshes_dir() -> Option<PathBuf> {
    let dir = match std::env::var_os("METROSY_MESHES") {
        Some(d) => PathBuf::from(d),
        // This crate is `crates/metrosy-testkit` of the workspace.
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes"),
    };
    if dir.join("INDEX.md").is_file() { Some(dir) } else { absent("the shared meshes", &dir) }
}

/// The shared mesh file `name` (relative to [`meshes_dir`], e.g. `bimba_1k.obj` or
/// `bad/teapot.obj`). `None` with a note when it or the folder is absent; under `CI=true` a
/// failure.
pub fn mesh_file(name: &str) -> Option<PathBuf> {
    let path = meshes_dir()?.join(name);
    if path.is_file() { Some(path) } else { absent(&format!("shared mesh {name}"), &path) }
}

/// A file of the shared folder beside the meshes (`reference/…`, `specs/…`). `None` with a note
/// when it or the folder is absent; under `CI=true` a failure.
pub fn shared_file(relative: &str) -> Option<PathBuf> {
    let path = meshes_dir()?.join("..").join(relative);
    if path.is_file() { Some(path) } else { absent(&format!("shared file {relative}"), &path) }
}

/// A file of the shared folder that a test can do without (it has a fallback of its own and
/// says which it used): `None`, silently, when the file is absent. The folder itself is still
/// required as by [`meshes_dir`].
pub fn shared_file_if_present(relative: &str) -> Option<PathBuf> {
    let path = meshes_dir()?.join("..").join(relative);
    path.is_file().then_some(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::process::Command;

    /// Run by [`a_missing_file_skips_with_a_note_but_fails_under_ci`] in a child process with
    /// its own environment (a test cannot change its own without racing the others).
    #[test]
    #[ignore = "run by a_missing_file_skips_with_a_note_but_fails_under_ci in a child process"]
    fn probe_missing_files() {
        assert!(mesh_file("no-such-mesh.obj").is_none());
        assert!(shared_file("specs/no-such-spec.sings").is_none());
        assert!(shared_file_if_present("specs/no-such-spec.sings").is_none());
    }

    fn probe(meshes: &Path, ci: Option<&str>) -> std::process::Output {
        let mut c = Command::new(std::env::current_exe().unwrap());
        c.args(["--ignored", "--exact", "shared::tests::probe_missing_files", "--nocapture"]);
        c.env("METROSY_MESHES", meshes);
        match ci {
            Some(v) => c.env("CI", v),
            None => c.env_remove("CI"),
        };
        c.output().unwrap()
    }

    #[test]
    fn a_missing_file_skips_with_a_note_but_fails_under_ci() {
        // A meshes folder that exists (it has INDEX.md) but lacks the files asked for.
        let dir = std::env::temp_dir().join(format!("metrosy-testkit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("INDEX.md"), "").unwrap();
        let local = probe(&dir, None);
        let err = String::from_utf8_lossy(&local.stderr);
        assert!(local.status.success(), "{err}");
        assert!(err.contains("skipping: shared mesh no-such-mesh.obj not found"), "{err}");
        assert!(err.contains("skipping: shared file specs/no-such-spec.sings not found"), "{err}");
        let ci = probe(&dir, Some("true"));
        let err = String::from_utf8_lossy(&ci.stderr);
        assert!(!ci.status.success(), "a missing file passed under CI=true: {err}");
        assert!(err.contains("no-such-mesh.obj not found") && err.contains("required under CI=true"), "{err}");
        // No folder at all: the same, for the folder.
        let none = probe(&dir.join("absent"), Some("true"));
        assert!(!none.status.success());
        assert!(String::from_utf8_lossy(&none.stderr).contains("the shared meshes not found"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
