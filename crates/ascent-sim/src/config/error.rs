//! [`ConfigError`], the one error type of the configuration layer: every failure names the file,
//! the line and column when they are known, the field path inside the file (e.g.
//! `stages[1].engines[0].isp_vac_s`), the offending value and the allowed range.
//!
//! Display format (one line, compiler style, documented in `docs/mission-format.md`):
//!
//! ```text
//! <file>:<line>:<col>: <field path>: <what is wrong>
//! ```
//!
//! `:<line>:<col>` is left out when the position is unknown; `<field path>: ` is left out for
//! errors that concern the file as a whole (unreadable, unknown kind).

use std::fmt;
use std::path::PathBuf;

use ascent_frames::error::FrameError;
use ascent_models::ModelError;

/// A 1-based line and column inside a configuration file (columns count characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Location {
    /// Line, starting at 1.
    pub line: usize,
    /// Column, starting at 1.
    pub col: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.col)
    }
}

/// Where in which file an error sits: `file[:line:col]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Site {
    /// The file, as the user named it (or as resolved from a reference).
    pub file: PathBuf,
    /// Position inside the file, when the RON parser or the field locator can tell.
    pub location: Option<Location>,
}

impl fmt::Display for Site {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(loc) = self.location {
            write!(f, ":{loc}")?;
        }
        Ok(())
    }
}

/// Why a file was refused before its text was parsed.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum Refusal {
    /// The path names a directory, device, FIFO or socket (reading a device such as
    /// `/dev/zero` would never end; opening a FIFO would wait for a writer).
    NotRegular {
        /// What it is instead, e.g. `"a character device"`.
        what: &'static str,
    },
    /// The file is larger than [`super::limits::MAX_FILE_BYTES`].
    TooLarge,
    /// The file is not UTF-8 text.
    NotUtf8 {
        /// Byte offset of the first invalid byte.
        offset: usize,
    },
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Refusal::NotRegular { what } => write!(
                f,
                "is not a regular file (it is {what}); configuration files must be regular files"
            ),
            Refusal::TooLarge => write!(
                f,
                "is larger than the {} limit for configuration files",
                super::limits::MAX_FILE_WORDS
            ),
            Refusal::NotUtf8 { offset } => {
                write!(f, "is not UTF-8 text (invalid byte at offset {offset})")
            }
        }
    }
}

/// Why a configuration file (site, vehicle, aero table or mission) was rejected.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// The file could not be read.
    #[error("{}: cannot read file: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// The file was refused before parsing: not a regular file, too large, not UTF-8.
    #[error("{}: the file {reason}", file.display())]
    Refused {
        /// The file.
        file: PathBuf,
        /// Why.
        reason: Refusal,
    },
    /// A command that needs a mission was given another kind of file.
    #[error(
        "{}: this file is {}, not a mission; `ascent plan` and `ascent fly` need a mission file \
         (`Mission(...)`)",
        file.display(),
        found.with_article()
    )]
    NotAMission {
        /// The file.
        file: PathBuf,
        /// What it is.
        found: super::FileKind,
    },
    /// The RON text does not parse into the expected structure (syntax error, wrong type,
    /// unknown or missing field).
    #[error("{site}: {field}{sep}{message}", sep = if field.is_empty() { "" } else { ": " })]
    Parse {
        /// File and position reported by `ron`.
        site: Box<Site>,
        /// Field path enclosing the error position (empty at the top level).
        field: String,
        /// The parser's message (e.g. ``Unexpected field named `foo` in `Stage` ``).
        message: String,
    },
    /// The `schema` version is not one this build understands.
    #[error("{site}: schema: version {found} is not supported (allowed: {supported})")]
    UnknownSchema {
        /// File and position of the `schema` field.
        site: Box<Site>,
        /// The version in the file.
        found: i64,
        /// The supported versions, in words.
        supported: &'static str,
    },
    /// The file has no `schema` field.
    #[error("{}: schema: missing (every configuration file starts with `schema: 1`)", file.display())]
    MissingSchema {
        /// The file.
        file: PathBuf,
    },
    /// A value parsed but lies outside its allowed range (or is inconsistent with others).
    #[error("{site}: {field} = {value} is out of range (allowed: {allowed})")]
    Invalid {
        /// File and position of the value.
        site: Box<Site>,
        /// Field path, e.g. `stages[1].engines[0].isp_vac_s`.
        field: String,
        /// The offending value as written (after unit conversion where noted).
        value: String,
        /// The allowed range, in words.
        allowed: String,
    },
    /// A domain model rejected its inputs on construction.
    #[error("{site}: {field}: {source}")]
    Model {
        /// File and position of the block that built the model.
        site: Box<Site>,
        /// Field path of that block.
        field: String,
        /// The model's error (names the quantity, value and allowed range).
        source: ModelError,
    },
    /// A frame, geodesy or orbital-element conversion failed.
    #[error("{site}: {field}: {source}")]
    Frame {
        /// File and position of the block.
        site: Box<Site>,
        /// Field path of that block.
        field: String,
        /// The conversion error.
        source: FrameError,
    },
    /// A file referenced by relative path does not exist or cannot be read.
    #[error("{site}: {field}: referenced file {} cannot be read: {source}", referenced.display())]
    MissingReference {
        /// File and position of the reference.
        site: Box<Site>,
        /// Field holding the reference.
        field: String,
        /// The resolved path of the referenced file.
        referenced: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// A referenced file was refused before parsing (not a regular file, too large, not UTF-8).
    #[error("{site}: {field}: referenced file {} {reason}", referenced.display())]
    RefusedReference {
        /// File and position of the reference.
        site: Box<Site>,
        /// Field holding the reference.
        field: String,
        /// The resolved path of the referenced file.
        referenced: PathBuf,
        /// Why it was refused.
        reason: Refusal,
    },
    /// A referenced file exists but is itself invalid.
    #[error("{site}: {field}: in referenced file:\n  {source}")]
    InReferenced {
        /// File and position of the reference.
        site: Box<Site>,
        /// Field holding the reference.
        field: String,
        /// The error inside the referenced file (names that file).
        source: Box<ConfigError>,
    },
    /// A referenced file is of the wrong kind (e.g. a mission's `vehicle` names a site file).
    #[error("{site}: {field}: {} is a {found} file, expected a {expected} file", referenced.display())]
    WrongKind {
        /// File and position of the reference.
        site: Box<Site>,
        /// Field holding the reference.
        field: String,
        /// The referenced file.
        referenced: PathBuf,
        /// The kind it turned out to be.
        found: &'static str,
        /// The kind that was needed.
        expected: &'static str,
    },
    /// The kind of file could not be recognised.
    #[error(
        "{}: cannot tell the kind of file: name the top-level struct (`Mission(`, `Vehicle(`, \
         `LaunchSite(`, `AeroTable(`, `WindLibrary(`) or use a distinguishing field ({hint})",
        file.display()
    )]
    UnknownKind {
        /// The file.
        file: PathBuf,
        /// What was found instead.
        hint: String,
    },
}

impl ConfigError {
    /// The file the error is reported against (the top-level file for errors in referenced files).
    pub fn file(&self) -> &std::path::Path {
        match self {
            ConfigError::Io { file, .. }
            | ConfigError::Refused { file, .. }
            | ConfigError::NotAMission { file, .. }
            | ConfigError::MissingSchema { file }
            | ConfigError::UnknownKind { file, .. } => file,
            ConfigError::Parse { site, .. }
            | ConfigError::UnknownSchema { site, .. }
            | ConfigError::Invalid { site, .. }
            | ConfigError::Model { site, .. }
            | ConfigError::Frame { site, .. }
            | ConfigError::MissingReference { site, .. }
            | ConfigError::RefusedReference { site, .. }
            | ConfigError::InReferenced { site, .. }
            | ConfigError::WrongKind { site, .. } => &site.file,
        }
    }
}
