//! Where the files named inside site and campaign files may live.
//!
//! By default a name is resolved against the folder of the file that names it (or
//! taken as written when absolute). With a data root (CLI `--data-root DIR`, for
//! batch runs on files from others) every named file must resolve, after
//! canonicalisation (symbolic links and `..` followed), to a path inside the root;
//! absolute names are refused. Errors name the referring file and key, and never
//! quote the content of the file they refuse.

use crate::error::{excerpt, Error, Result};
use std::path::{Path, PathBuf};

/// The confinement policy of referenced files.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct DataRoot {
    /// Canonical root directory; `None`: no confinement.
    root: Option<PathBuf>,
}

impl DataRoot {
    /// No confinement: relative names resolve against the referring file's folder,
    /// absolute names are taken as written.
    pub fn unconfined() -> Self {
        DataRoot { root: None }
    }

    /// Confines every referenced file to the directory `dir` (which must exist).
    pub fn confined(dir: &Path) -> Result<Self> {
        let root = dir.canonicalize().map_err(|e| Error::io(dir, e))?;
        if !root.is_dir() {
            return Err(Error::param(
                "--data-root",
                format!("{} is not a directory", dir.display()),
            ));
        }
        Ok(DataRoot { root: Some(root) })
    }

    /// The canonical root, when confined.
    pub fn root(&self) -> Option<&Path> {
        self.root.as_deref()
    }

    /// Resolves `written` (as written at `key` of the file `referrer`, whose folder is
    /// `base`). Unconfined, the file need not exist yet; confined, it must exist and
    /// lie inside the root.
    pub fn resolve(
        &self,
        written: &str,
        base: &Path,
        referrer: &str,
        key: &str,
    ) -> Result<PathBuf> {
        let refuse = |why: String| Error::Parse {
            file: referrer.to_string(),
            message: format!("`{key}` = \"{}\": {why}", excerpt(written)),
        };
        if written.trim().is_empty() {
            return Err(refuse("empty file name".into()));
        }
        let as_written = Path::new(written);
        let Some(root) = &self.root else {
            return Ok(if as_written.is_absolute() {
                as_written.to_path_buf()
            } else {
                base.join(as_written)
            });
        };
        if as_written.is_absolute() || as_written.has_root() {
            return Err(refuse(format!(
                "absolute paths are not allowed with a data root ({})",
                root.display()
            )));
        }
        let joined = base.join(as_written);
        let canonical = joined
            .canonicalize()
            .map_err(|e| refuse(format!("cannot open {}: {e}", joined.display())))?;
        if !canonical.starts_with(root) {
            return Err(refuse(format!(
                "resolves outside the data root {}",
                root.display()
            )));
        }
        Ok(canonical)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn confinement_rejects_absolute_and_escaping_names() {
        let dir = std::env::temp_dir().join(format!("corr-root-{}", std::process::id()));
        let inner = dir.join("root/site");
        std::fs::create_dir_all(&inner).unwrap();
        std::fs::write(inner.join("a.csv"), "x").unwrap();
        std::fs::write(dir.join("secret.csv"), "x").unwrap();
        let open = DataRoot::unconfined();
        assert_eq!(
            open.resolve("a.csv", &inner, "s.toml", "k").unwrap(),
            inner.join("a.csv")
        );
        assert_eq!(
            open.resolve("/x/y.csv", &inner, "s.toml", "k").unwrap(),
            PathBuf::from("/x/y.csv")
        );
        let root = DataRoot::confined(&dir.join("root")).unwrap();
        assert!(root.resolve("a.csv", &inner, "s.toml", "k").is_ok());
        assert!(root.resolve("../site/a.csv", &inner, "s.toml", "k").is_ok());
        for (name, needle) in [
            ("/etc/passwd", "absolute paths are not allowed"),
            ("../../secret.csv", "outside the data root"),
            ("missing.csv", "cannot open"),
            ("", "empty file name"),
        ] {
            let e = root
                .resolve(name, &inner, "s.toml", "speed.file")
                .unwrap_err()
                .to_string();
            assert!(
                e.contains(needle) && e.contains("s.toml") && e.contains("speed.file"),
                "{name}: {e}"
            );
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
