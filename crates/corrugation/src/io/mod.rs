//! File input and output at the boundary: CSV readers that name file and line in
//! every error, and atomic writes (a file is written whole or not at all).

mod campaign;
mod profile;
mod receptance;
mod speed_log;
mod transverse;

pub use campaign::{Campaign, Measurement};

pub use profile::{read_profile, read_profile_from, Profile, SPACING_TOLERANCE};
pub use receptance::{read_receptance, read_receptance_from, receptance_csv};
pub use speed_log::{read_speed_log, read_speed_log_from};
pub use transverse::{read_transverse_profile, TransverseProfile};

use crate::error::{Error, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` through a temporary file in the same directory and a
/// rename, so that readers never see a half-written file. Missing parent folders are
/// created (`--spectrum-csv out/g.csv` works on a fresh clone).
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<()> {
    create_parent(path)?;
    let tmp = temporary_sibling(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// `dir/.name.tmp.ext`: same directory (rename stays atomic) and same extension
/// (writers that infer the format from it still work).
pub fn temporary_sibling(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let (stem, ext) = match name.rsplit_once('.') {
        Some((s, e)) => (s.to_string(), format!(".{e}")),
        None => (name.clone(), String::new()),
    };
    path.with_file_name(format!(".{stem}.tmp{ext}"))
}

/// Renames a finished temporary file into place.
pub fn commit_temporary(tmp: &Path, path: &Path) -> Result<()> {
    std::fs::rename(tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(tmp);
        Error::io(path, e)
    })
}

/// Creates `dir` and its parents.
pub fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))
}

/// Creates the folder that will hold `path` (nothing for a bare file name).
pub fn create_parent(path: &Path) -> Result<()> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => create_dir(dir),
        _ => Ok(()),
    }
}

/// A CSV reader for the project's data files: header row, `#` comments, trimmed.
pub fn csv_reader(path: &Path) -> Result<csv::Reader<std::io::BufReader<std::fs::File>>> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    Ok(csv_reader_from(std::io::BufReader::with_capacity(
        1 << 20,
        file,
    )))
}

/// The same CSV conventions over any reader (embedded data, tests).
pub fn csv_reader_from<R: std::io::Read>(reader: R) -> csv::Reader<R> {
    csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(reader)
}

/// Index of `column` in the header of `path`, or an error naming the file.
pub fn column_index<R: std::io::Read>(
    rdr: &mut csv::Reader<R>,
    path: &Path,
    column: &str,
) -> Result<usize> {
    let headers = rdr
        .headers()
        .map_err(|e| Error::data(path, 1, format!("cannot read header: {e}")))?;
    if headers.is_empty() {
        return Err(Error::data(
            path,
            1,
            format!("empty file: no header row, missing column `{column}`"),
        ));
    }
    headers.iter().position(|h| h == column).ok_or_else(|| {
        Error::data(
            path,
            1,
            format!(
                "missing column `{column}` (header is `{}`)",
                headers.iter().collect::<Vec<_>>().join(",")
            ),
        )
    })
}

/// Reads the next record into `record`; `false` at the end of the file; a malformed
/// row is an error naming file and line.
pub fn next_record<R: std::io::Read>(
    rdr: &mut csv::Reader<R>,
    record: &mut csv::StringRecord,
    path: &Path,
) -> Result<bool> {
    rdr.read_record(record).map_err(|e| {
        let line = e.position().map(|p| p.line()).unwrap_or(0);
        Error::data(path, line, e.to_string())
    })
}

/// Parses a finite number in column `col` of a record, naming file and line on error.
pub fn parse_field(record: &csv::StringRecord, col: usize, name: &str, path: &Path) -> Result<f64> {
    let line = record.position().map(|p| p.line()).unwrap_or(0);
    let text = record
        .get(col)
        .ok_or_else(|| Error::data(path, line, format!("missing value of `{name}`")))?;
    let v: f64 = text
        .parse()
        .map_err(|_| Error::data(path, line, format!("`{name}` is not a number: \"{text}\"")))?;
    if !v.is_finite() {
        return Err(Error::data(
            path,
            line,
            format!("`{name}` is not finite: \"{text}\""),
        ));
    }
    Ok(v)
}

/// Writes `text` to a per-process temporary directory for reader tests.
#[cfg(test)]
pub(crate) fn test_file(tag: &str, name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("corr-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary directory");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("temporary file");
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_whole_file() {
        let dir = std::env::temp_dir().join(format!("corr-io-{}", std::process::id()));
        create_dir(&dir).unwrap();
        let p = dir.join("a.csv");
        atomic_write(&p, b"one").unwrap();
        atomic_write(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert!(!temporary_sibling(&p).exists());
        // A missing parent folder is created.
        atomic_write(&dir.join("missing/deeper/x.csv"), b"x").unwrap();
        assert_eq!(
            std::fs::read(dir.join("missing/deeper/x.csv")).unwrap(),
            b"x"
        );
        // A parent that is a file cannot be created: an error naming the path.
        let e = atomic_write(&p.join("x.csv"), b"x")
            .unwrap_err()
            .to_string();
        assert!(e.contains("a.csv"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
