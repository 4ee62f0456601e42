//! File input and output at the boundary: CSV readers that name file and line in
//! every error, and atomic writes (a file is written whole or not at all).

mod band_campaign;
mod campaign;
mod csv_finite;
mod csv_text;
mod data_root;
pub mod dated;
pub mod fixed;
pub mod outputs;
mod profile;
mod read;
mod receptance;
pub mod simpack;
mod speed_log;
mod transverse;

pub use band_campaign::{is_band_campaign, BandCampaign, BandMeasurement};
pub use campaign::{Campaign, Measurement};
pub use csv_finite::{first_non_finite, NonFiniteCell};
pub use csv_text::csv_text;
pub use data_root::DataRoot;
pub use dated::CivilDate;
pub use outputs::{is_figure_of, with_suffix, write_file, CheckpointClock, OwnedOutputs, OwnsName};
pub use read::{read_regular_file, read_text, MAX_TEXT_BYTES};

pub use profile::{read_profile, read_profile_from, Profile, SPACING_TOLERANCE};
pub use receptance::{
    read_receptance, read_receptance_from, receptance_csv, require_rows, MeasuredReceptance,
    MIN_RECEPTANCE_ROWS,
};
pub use simpack::{read_simpack_profile, ProfileKind, SimpackProfile};
pub use speed_log::{read_speed_log, read_speed_log_from};
pub use transverse::{
    read_measured_profile, read_transverse_profile, read_transverse_profile_from, MeasuredProfile,
    ProfileFormat, TransverseProfile,
};

use crate::error::{excerpt, short, Error, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` through a temporary file in the same directory and a
/// rename, so that readers never see a half-written file. Missing parent folders are
/// created (`--spectrum-csv out/g.csv` works on a fresh clone).
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<()> {
    write_through_temporary(path, bytes, true)
}

/// [`atomic_write`] without the flush to disk before the rename. A killed process
/// still leaves the old file or the whole new one; only a power cut can leave a
/// short file. For files whose reader validates them and recomputes what fails
/// (the screening store), where one `fsync` per site was more than half of the time
/// of an analytic network screen.
pub fn atomic_write_unsynced(path: &Path, bytes: &[u8]) -> Result<()> {
    write_through_temporary(path, bytes, false)
}

fn write_through_temporary(path: &Path, bytes: &[u8], sync: bool) -> Result<()> {
    refuse_non_finite_csv(path, bytes)?;
    refuse_non_regular_target(path)?;
    create_parent(path)?;
    let tmp = temporary_sibling(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        if sync {
            f.sync_all()?;
        }
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// A `.csv` output with NaN or an infinity in a number column is not written (the
/// file keeps its previous content): the error names the file, line and column.
fn refuse_non_finite_csv(path: &Path, bytes: &[u8]) -> Result<()> {
    let is_csv = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    match is_csv.then(|| first_non_finite(bytes)).flatten() {
        Some(bad) => Err(Error::Numerical(format!(
            "{}: {bad}; the file was not written",
            path.display()
        ))),
        None => Ok(()),
    }
}

/// An output path that exists must be a regular file: the rename would replace a
/// device, a FIFO or a socket with a regular file (`--spectrum-csv /dev/full` run
/// as root replaced the device), and cannot replace a folder.
fn refuse_non_regular_target(path: &Path) -> Result<()> {
    match std::fs::metadata(path) {
        Ok(m) if !m.is_file() => Err(Error::Parse {
            file: path.display().to_string(),
            message: "not a regular file: an output must be a file path (nothing written)".into(),
        }),
        _ => Ok(()),
    }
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

/// The text of a regular file. A device or a pipe (`/dev/zero`) is refused before
/// it is read: it could stream forever.
pub fn read_text_file(path: &Path) -> Result<String> {
    read_text(path)
}

/// A CSV reader for the project's data files: header row, `#` comments, trimmed.
pub fn csv_reader(path: &Path) -> Result<csv::Reader<std::io::BufReader<std::fs::File>>> {
    // A device or a pipe (`/dev/zero`) could stream forever, and opening a FIFO
    // blocks until a writer comes: the name is checked before the open, the opened
    // file after it.
    let not_regular = |m: std::io::Result<std::fs::Metadata>| !m.is_ok_and(|m| m.is_file());
    if not_regular(std::fs::metadata(path)) && path.exists() {
        return Err(Error::Parse {
            file: path.display().to_string(),
            message: "not a regular file".into(),
        });
    }
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    if not_regular(file.metadata()) {
        return Err(Error::Parse {
            file: path.display().to_string(),
            message: "not a regular file".into(),
        });
    }
    Ok(csv_reader_from(std::io::BufReader::with_capacity(
        1 << 20,
        file,
    )))
}

/// The same CSV conventions over any reader (embedded data, tests). Not flexible:
/// a row with more or fewer fields than the header is an error (`60,7` in a
/// one-column file is a broken row, not the value 60).
pub fn csv_reader_from<R: std::io::Read>(reader: R) -> csv::Reader<R> {
    csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(false)
        .from_reader(reader)
}

/// CSV text being read and the name it has in messages. Errors name the line as
/// the file counts it: the csv crate's own line count leaves out the comment and
/// blank lines before a record (and miscounts `\r\n` files), so the line is found
/// from the record's byte offset. Text in memory is scanned forward from where the
/// previous look-up stopped (a reader asks in file order, so reading a file and
/// naming every row's line is linear, not quadratic); a file is read again, on the
/// error path only.
#[derive(Debug, Clone)]
pub struct Source<'a> {
    pub path: &'a Path,
    bytes: Option<&'a [u8]>,
    /// Start byte and 0-based index of the last line found in `bytes`.
    cursor: std::cell::Cell<(u64, u64)>,
}

impl<'a> Source<'a> {
    /// The file at `path` (streamed by the reader; re-read only for a message).
    pub fn file(path: &'a Path) -> Self {
        Source {
            path,
            bytes: None,
            cursor: Default::default(),
        }
    }

    /// Text in memory, named `path` in messages.
    pub fn bytes(path: &'a Path, bytes: &'a [u8]) -> Self {
        Source {
            path,
            bytes: Some(bytes),
            cursor: Default::default(),
        }
    }

    /// Line (1-based) of the record that the csv crate placed at `position`.
    pub fn line_at(&self, position: Option<&csv::Position>) -> u64 {
        let byte = position.map_or(0, |p| p.byte());
        let exact = match self.bytes {
            Some(bytes) => {
                // Resume from the last line found when it lies at or before `byte`.
                let from = Some(self.cursor.get()).filter(|c| c.0 <= byte);
                let (start, index) = from.unwrap_or((0, 0));
                let text = bytes.get(start as usize..).unwrap_or_default();
                record_line(text, byte - start).map(|(s, i)| {
                    self.cursor.set((start + s, index + i));
                    index + i + 1
                })
            }
            None => std::fs::File::open(self.path)
                .ok()
                .and_then(|f| record_line(std::io::BufReader::new(f), byte))
                .map(|(_, i)| i + 1),
        };
        exact.unwrap_or_else(|| position.map_or(1, |p| p.line()))
    }

    /// Line (1-based) of `record`.
    pub fn line_of(&self, record: &csv::StringRecord) -> u64 {
        self.line_at(record.position())
    }

    /// A data error at `record`'s line.
    pub fn error_at(&self, record: &csv::StringRecord, message: impl Into<String>) -> Error {
        Error::data(self.path, self.line_of(record), message)
    }

    /// A data error at the header's line (the first line that is not a comment).
    pub fn header_error(&self, message: impl Into<String>) -> Error {
        Error::data(self.path, self.line_at(None), message)
    }
}

/// The first record line at or after byte `byte` of `text`: its start byte and
/// 0-based index. The csv crate's position of a record is where the previous one
/// ended, so the lines the reader skips in between (empty, `\r` only, starting with
/// `#`) are passed over.
fn record_line<B: std::io::BufRead>(text: B, byte: u64) -> Option<(u64, u64)> {
    let mut start = 0u64;
    for (i, line) in text.split(b'\n').enumerate() {
        let line = line.ok()?;
        let content = line.strip_suffix(b"\r").unwrap_or(&line);
        let skipped = content.is_empty() || content.starts_with(b"#");
        if start >= byte && !skipped {
            return Some((start, i as u64));
        }
        start += line.len() as u64 + 1;
    }
    None
}

/// Index of `column` in the header, or an error naming the file.
pub fn column_index<R: std::io::Read>(
    rdr: &mut csv::Reader<R>,
    src: &Source,
    column: &str,
) -> Result<usize> {
    let headers = rdr
        .headers()
        .map_err(|e| src.header_error(format!("cannot read header: {e}")))?;
    if headers.is_empty() {
        return Err(src.header_error(format!(
            "empty file: no header row, missing column `{column}`"
        )));
    }
    headers.iter().position(|h| h == column).ok_or_else(|| {
        src.header_error(format!(
            "missing column `{column}` (header starts `{}`)",
            excerpt(&headers.iter().collect::<Vec<_>>().join(","))
        ))
    })
}

/// Reads the next record into `record`; `false` at the end of the file; a malformed
/// row is an error naming file and line.
pub fn next_record<R: std::io::Read>(
    rdr: &mut csv::Reader<R>,
    record: &mut csv::StringRecord,
    src: &Source,
) -> Result<bool> {
    rdr.read_record(record).map_err(|e| {
        let message = match e.kind() {
            csv::ErrorKind::UnequalLengths {
                expected_len, len, ..
            } => format!("row has {len} fields, the header has {expected_len}"),
            csv::ErrorKind::Utf8 { .. } => "not valid UTF-8 text".to_string(),
            _ => excerpt(&e.to_string()),
        };
        Error::data(src.path, src.line_at(e.position()), message)
    })
}

/// Parses a finite number in column `col` of a record, naming file and line on error.
pub fn parse_field(
    record: &csv::StringRecord,
    col: usize,
    name: &str,
    src: &Source,
) -> Result<f64> {
    let text = record
        .get(col)
        .ok_or_else(|| src.error_at(record, format!("missing value of `{name}`")))?;
    let v: f64 = text.parse().map_err(|_| {
        src.error_at(
            record,
            format!("`{name}` is not a number: \"{}\"", excerpt(text)),
        )
    })?;
    if !v.is_finite() {
        return Err(src.error_at(
            record,
            format!("`{name}` is not finite: \"{}\"", excerpt(text)),
        ));
    }
    Ok(v)
}

/// [`parse_field`] and a plausibility range `[lo, hi]` (see the README, "Plausible
/// ranges"): values outside it are typos or wrong units, and some would overflow
/// the model's squares.
pub fn parse_field_in(
    record: &csv::StringRecord,
    col: usize,
    name: &str,
    src: &Source,
    (lo, hi): (f64, f64),
) -> Result<f64> {
    let v = parse_field(record, col, name, src)?;
    if !(lo..=hi).contains(&v) {
        return Err(src.error_at(
            record,
            format!(
                "`{name}` = {} is outside the plausible range [{}, {}]",
                short(v),
                short(lo),
                short(hi)
            ),
        ));
    }
    Ok(v)
}

/// A TOML syntax or schema error as `file:line: message`, without the toml crate's
/// echo of the offending source line (which may be long or hold control characters).
pub fn toml_error(file: &str, text: &str, e: &toml::de::Error) -> Error {
    let message = excerpt_message(e.message());
    match e.span() {
        Some(span) => Error::Data {
            file: file.to_string(),
            line: text.as_bytes()[..span.start.min(text.len())]
                .iter()
                .filter(|&&b| b == b'\n')
                .count() as u64
                + 1,
            message,
        },
        None => Error::Parse {
            file: file.to_string(),
            message,
        },
    }
}

/// A parser's message trimmed to one short line (it may quote the input).
fn excerpt_message(message: &str) -> String {
    let first = message.lines().next().unwrap_or("").trim();
    if first.chars().count() > 200 {
        format!("{}…", first.chars().take(200).collect::<String>())
    } else {
        first.to_string()
    }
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

    /// The line named in an error is the file's own line (counted by hand in each
    /// text below) when comment and blank lines come before the bad row, with `\n`
    /// and `\r\n` line ends, from a file and from text in memory.
    #[test]
    fn lines_after_comments_and_blank_lines_are_the_files_own() {
        let cases: [(&str, &str, u64); 6] = [
            (
                "profile",
                "# one\n# two\ndistance_m,height_um\n0.000,1\n\n0.001,2\n# mid\n0.002,abc\n",
                8,
            ),
            ("speeds", "speed_kmh\r\n50\r\n# c\r\n\r\n# c2\r\nabc\r\n", 6),
            ("speeds", "# header follows\n\nspeed\n50\n", 3),
            ("speeds", "speed_kmh\n# only a comment\n\n", 1),
            (
                "profile",
                "distance_m,height_um\n0,1\n# gap\n\n0.001,2,3\n",
                5,
            ),
            ("transverse", "y_mm,z_mm\n-2,0\n# note\n-3,0\n", 4),
        ];
        for (i, (reader, text, line)) in cases.into_iter().enumerate() {
            let path = test_file("io", &format!("lines{i}.csv"), text);
            let (from_file, from_bytes) = match reader {
                "profile" => (
                    read_profile(&path).map(|_| ()),
                    read_profile_from(text.as_bytes(), &path).map(|_| ()),
                ),
                "speeds" => (
                    read_speed_log(&path).map(|_| ()),
                    read_speed_log_from(text.as_bytes(), &path).map(|_| ()),
                ),
                _ => (
                    read_transverse_profile(&path).map(|_| ()),
                    read_transverse_profile_from(text.as_bytes(), &path).map(|_| ()),
                ),
            };
            let expected = format!("lines{i}.csv:{line}:");
            for e in [from_file.unwrap_err(), from_bytes.unwrap_err()] {
                assert!(e.to_string().contains(&expected), "case {i}: {e}");
            }
        }
    }

    #[test]
    fn ragged_rows_are_errors_naming_file_and_line() {
        let p = test_file("io", "ragged.csv", "speed_kmh\n50\n60,7\n");
        let e = read_speed_log(&p).unwrap_err().to_string();
        assert!(e.contains("ragged.csv:3") && e.contains("2 fields"), "{e}");
        let p = test_file("io", "short.csv", "distance_m,height_um\n0,1\n0.001\n");
        let e = read_profile(&p).unwrap_err().to_string();
        assert!(e.contains("short.csv:3") && e.contains("1 fields"), "{e}");
    }

    #[test]
    fn header_echo_is_a_short_excerpt() {
        let long = format!("root:x:0:0:{}\n1\n2\n", "y".repeat(200));
        let p = test_file("io", "passwd", &long);
        let e = read_speed_log(&p).unwrap_err().to_string();
        assert!(e.contains("missing column") && e.len() < 160, "{e}");
    }

    #[test]
    fn atomic_write_replaces_whole_file() {
        // Its own folder: the reader tests write into `corr-io-PID` meanwhile, and
        // removing that folder under them raced (a flaky failure).
        let dir = std::env::temp_dir().join(format!("corr-io-atomic-{}", std::process::id()));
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

    #[test]
    fn an_output_over_a_device_fifo_or_folder_is_refused_and_leaves_it() {
        let dir = std::env::temp_dir().join(format!("corr-io-dev-{}", std::process::id()));
        create_dir(&dir).unwrap();
        let fifo = dir.join("pipe.csv");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        let mut targets = vec![dir.clone()];
        if made.is_ok_and(|s| s.success()) {
            targets.push(fifo.clone());
        }
        for target in &targets {
            let e = atomic_write(target, b"a\n1\n").unwrap_err().to_string();
            assert!(e.contains("not a regular file"), "{e}");
        }
        use std::os::unix::fs::FileTypeExt;
        if targets.len() == 2 {
            assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_csv_with_a_nan_is_not_written_and_the_old_file_stays() {
        let dir = std::env::temp_dir().join(format!("corr-io-nan-{}", std::process::id()));
        create_dir(&dir).unwrap();
        let p = dir.join("curve.CSV");
        atomic_write(&p, b"eta,fy\n0,0\n").unwrap();
        let e = atomic_write(&p, b"eta,fy\n0,0\n1,NaN\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("curve.CSV") && e.contains("line 3") && e.contains("`fy`"),
            "{e}"
        );
        assert_eq!(std::fs::read(&p).unwrap(), b"eta,fy\n0,0\n");
        assert!(!temporary_sibling(&p).exists());
        // Only CSV outputs are checked: a text file may say NaN.
        atomic_write(&dir.join("note.txt"), b"a\nNaN\n").unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
