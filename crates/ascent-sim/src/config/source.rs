//! One configuration file in memory: its path, text and [`FieldMap`]; RON deserialisation with
//! the crate's options, the schema check, reference resolution and the range checks that turn a
//! bad value into a [`ConfigError`] naming file, line, column, field, value and allowed range.
//!
//! Files are read only when they are regular files (not a directory, device, FIFO or socket)
//! of at most [`MAX_FILE_BYTES`], through [`Read::take`] so that a file growing while it is
//! read cannot exceed the limit either; a leading UTF-8 byte-order mark is dropped.

use std::fmt::Display;
use std::io::Read;
use std::path::{Path, PathBuf};

use ascent_models::ModelError;
use ron::extensions::Extensions;
use serde::de::DeserializeOwned;

use super::error::{ConfigError, Location, Refusal, Site};
use super::limits::MAX_FILE_BYTES;
use super::locate::FieldMap;

/// The only `schema` version this build reads, for every file kind.
pub const SCHEMA_VERSION: u32 = 1;

/// A configuration file read into memory.
#[derive(Debug, Clone)]
pub struct Source {
    /// Path as given (or as resolved from a reference).
    pub path: PathBuf,
    /// The file's text.
    pub text: String,
    /// Field-path ↔ position map of the text.
    pub map: FieldMap,
}

impl Source {
    /// Reads `path` (module doc: regular files of at most [`MAX_FILE_BYTES`], UTF-8).
    ///
    /// # Errors
    /// [`ConfigError::Io`] when the operating system cannot read it, [`ConfigError::Refused`]
    /// when it is not a regular file, too large or not UTF-8.
    pub fn read(path: &Path) -> Result<Self, ConfigError> {
        let text = read_text(path).map_err(|e| match e {
            ReadFailure::Io(source) => ConfigError::Io { file: path.to_path_buf(), source },
            ReadFailure::Refused(reason) => {
                ConfigError::Refused { file: path.to_path_buf(), reason }
            }
        })?;
        Ok(Self::from_text(path, text))
    }

    /// Wraps text already in memory (tests, `-` for standard input); a leading byte-order
    /// mark is dropped.
    pub fn from_text(path: &Path, mut text: String) -> Self {
        if text.starts_with(BOM) {
            text.drain(..BOM.len_utf8());
        }
        let map = FieldMap::scan(&text);
        Self { path: path.to_path_buf(), text, map }
    }

    /// File and position of `field` (or of its nearest written ancestor).
    pub fn site(&self, field: &str) -> Box<Site> {
        Box::new(Site { file: self.path.clone(), location: self.map.location_or_parent(field) })
    }

    /// Checks the `schema` field before the full parse, so that a file written for a newer
    /// schema is reported as such rather than as a list of unknown fields.
    pub fn check_schema(&self) -> Result<(), ConfigError> {
        let Some((text, loc)) = self.map.top_scalar("schema") else {
            return Err(ConfigError::MissingSchema { file: self.path.clone() });
        };
        let site = Box::new(Site { file: self.path.clone(), location: Some(loc) });
        match text.parse::<i64>() {
            Ok(v) if v == i64::from(SCHEMA_VERSION) => Ok(()),
            Ok(found) => Err(ConfigError::UnknownSchema { site, found, supported: "1" }),
            Err(_) => Err(ConfigError::Invalid {
                site,
                field: "schema".into(),
                value: text,
                allowed: "the integer 1".into(),
            }),
        }
    }

    /// Deserialises the whole text as `T` (after [`Self::check_schema`]).
    ///
    /// RON extension `implicit_some` is on: an optional field may be written `q_max_pa: 18194.4`
    /// instead of `q_max_pa: Some(18194.4)`.
    pub fn parse<T: DeserializeOwned>(&self) -> Result<T, ConfigError> {
        self.check_schema()?;
        let options = ron::Options::default().with_default_extension(Extensions::IMPLICIT_SOME);
        options.from_str::<T>(&self.text).map_err(|e| {
            // ron's span starts where the parser cursor was before the error.
            let at = Location { line: e.span.start.line, col: e.span.start.col };
            let end = Location { line: e.span.end.line, col: e.span.end.col };
            let mut field = self.map.path_at(end);
            if field.is_empty() {
                field = self.map.path_at(at);
            }
            ConfigError::Parse {
                site: Box::new(Site { file: self.path.clone(), location: Some(at) }),
                field,
                message: super::ron_message::describe(&e.code),
            }
        })
    }

    /// Resolves a path written in this file: relative paths are relative to this file's
    /// directory; absolute paths are used as they are.
    pub fn resolve(&self, written: &str) -> PathBuf {
        let p = Path::new(written);
        let joined = if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.path.parent().unwrap_or_else(|| Path::new(".")).join(p)
        };
        normalize(&joined)
    }

    /// An [`ConfigError::Invalid`] for `field`.
    pub fn invalid(&self, field: &str, value: impl Display, allowed: impl Display) -> ConfigError {
        ConfigError::Invalid {
            site: self.site(field),
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    /// Maps a domain-model error raised while building the block at `field`.
    pub fn model<T>(&self, field: &str, r: Result<T, ModelError>) -> Result<T, ConfigError> {
        r.map_err(|source| ConfigError::Model {
            site: self.site(field),
            field: field.to_string(),
            source,
        })
    }

    /// `v` finite and `> 0`.
    pub fn positive(&self, field: &str, v: f64) -> Result<f64, ConfigError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(field, value_text(v), "> 0"))
        }
    }

    /// `v` finite and `≥ 0`.
    pub fn non_negative(&self, field: &str, v: f64) -> Result<f64, ConfigError> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(field, value_text(v), ">= 0"))
        }
    }

    /// `v` finite, `> 0` and `<= max` (an upper bound of [`super::limits`]).
    pub fn positive_at_most(
        &self,
        field: &str,
        v: f64,
        max: f64,
        unit: &str,
    ) -> Result<f64, ConfigError> {
        if v.is_finite() && v > 0.0 && v <= max {
            Ok(v)
        } else {
            Err(self.invalid(field, value_text(v), format!("> 0 and <= {}{unit}", limit_text(max))))
        }
    }

    /// `v` finite, `≥ 0` and `<= max` (an upper bound of [`super::limits`]).
    pub fn non_negative_at_most(
        &self,
        field: &str,
        v: f64,
        max: f64,
        unit: &str,
    ) -> Result<f64, ConfigError> {
        if v.is_finite() && (0.0..=max).contains(&v) {
            Ok(v)
        } else {
            Err(self.invalid(
                field,
                value_text(v),
                format!(">= 0 and <= {}{unit}", limit_text(max)),
            ))
        }
    }

    /// A list of at most `max` entries (`what` names them: "stages", "points").
    pub fn at_most_entries(
        &self,
        field: &str,
        n: usize,
        max: usize,
        what: &str,
    ) -> Result<(), ConfigError> {
        if n <= max {
            Ok(())
        } else {
            Err(self.invalid(field, format!("{n} {what}"), format!("at most {max} {what}")))
        }
    }

    /// `v` finite.
    pub fn finite(&self, field: &str, v: f64) -> Result<f64, ConfigError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.invalid(field, value_text(v), "a finite number"))
        }
    }

    /// `lo ≤ v ≤ hi` (closed interval), with the unit for the message.
    pub fn within(
        &self,
        field: &str,
        v: f64,
        lo: f64,
        hi: f64,
        unit: &str,
    ) -> Result<f64, ConfigError> {
        if v.is_finite() && (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(self.invalid(field, value_text(v), format!("{lo} to {hi}{unit}")))
        }
    }

    /// `lo < v < hi` (open interval), with the unit for the message.
    pub fn strictly_within(
        &self,
        field: &str,
        v: f64,
        lo: f64,
        hi: f64,
        unit: &str,
    ) -> Result<f64, ConfigError> {
        if v.is_finite() && v > lo && v < hi {
            Ok(v)
        } else {
            Err(self.invalid(field, value_text(v), format!("strictly between {lo} and {hi}{unit}")))
        }
    }
}

/// The UTF-8 byte-order mark, dropped from the start of a file.
const BOM: char = '\u{feff}';

/// Why [`read_text`] failed.
#[derive(Debug)]
pub(crate) enum ReadFailure {
    /// The operating system refused (no such file, permission, …).
    Io(std::io::Error),
    /// The file is not one this layer reads.
    Refused(Refusal),
}

/// What a non-regular file is, in words.
fn file_type_words(t: &std::fs::FileType) -> &'static str {
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a named pipe";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// Reads a regular file of at most [`MAX_FILE_BYTES`] as UTF-8 text (module doc).
pub(crate) fn read_text(path: &Path) -> Result<String, ReadFailure> {
    // Looked at before opening: opening a FIFO would block until a writer appears.
    let meta = std::fs::metadata(path).map_err(ReadFailure::Io)?;
    if !meta.is_file() {
        return Err(ReadFailure::Refused(Refusal::NotRegular {
            what: file_type_words(&meta.file_type()),
        }));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(ReadFailure::Refused(Refusal::TooLarge));
    }
    let file = std::fs::File::open(path).map_err(ReadFailure::Io)?;
    // The path may name another file by now; the handle's own type is what is read.
    let opened = file.metadata().map_err(ReadFailure::Io)?;
    if !opened.is_file() {
        return Err(ReadFailure::Refused(Refusal::NotRegular {
            what: file_type_words(&opened.file_type()),
        }));
    }
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes).map_err(ReadFailure::Io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(ReadFailure::Refused(Refusal::TooLarge));
    }
    String::from_utf8(bytes).map_err(|e| {
        ReadFailure::Refused(Refusal::NotUtf8 { offset: e.utf8_error().valid_up_to() })
    })
}

/// A value for messages: as written for ordinary magnitudes, `1e300` rather than 301 digits
/// for very large or very small ones.
pub fn value_text(x: f64) -> String {
    if x.is_finite() && x != 0.0 && (x.abs() >= 1e9 || x.abs() < 1e-4) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A limit for messages: `1e7` rather than `10000000` for large values.
pub fn limit_text(x: f64) -> String {
    if x.abs() >= 1e5 { format!("{x:e}") } else { format!("{x}") }
}

/// Joins a field path prefix and a field name: `join("stages[1]", "dry_mass_kg")`.
pub fn join(prefix: &str, field: &str) -> String {
    if prefix.is_empty() { field.to_string() } else { format!("{prefix}.{field}") }
}

/// Removes `.` components and folds `dir/..` pairs lexically (no file-system access, so
/// symbolic links are not resolved); leading `..` components are kept.
pub fn normalize(p: &Path) -> PathBuf {
    use std::path::Component;
    let mut out: Vec<Component> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.last() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir) | Some(Component::Prefix(_)) => {}
                _ => out.push(c),
            },
            other => out.push(other),
        }
    }
    if out.is_empty() { PathBuf::from(".") } else { out.iter().collect() }
}
