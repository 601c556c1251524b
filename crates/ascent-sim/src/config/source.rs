//! One configuration file in memory: its path, text and [`FieldMap`]; RON deserialisation with
//! the crate's options, the schema check, reference resolution and the range checks that turn a
//! bad value into a [`ConfigError`] naming file, line, column, field, value and allowed range.

use std::fmt::Display;
use std::path::{Path, PathBuf};

use ascent_models::ModelError;
use ron::extensions::Extensions;
use serde::de::DeserializeOwned;

use super::error::{ConfigError, Location, Site};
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
    /// Reads `path`.
    pub fn read(path: &Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path)
            .map_err(|source| ConfigError::Io { file: path.to_path_buf(), source })?;
        Ok(Self::from_text(path, text))
    }

    /// Wraps text already in memory (tests, `-` for standard input).
    pub fn from_text(path: &Path, text: String) -> Self {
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
                message: e.code.to_string(),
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
        if v.is_finite() && v > 0.0 { Ok(v) } else { Err(self.invalid(field, v, "> 0")) }
    }

    /// `v` finite and `≥ 0`.
    pub fn non_negative(&self, field: &str, v: f64) -> Result<f64, ConfigError> {
        if v.is_finite() && v >= 0.0 { Ok(v) } else { Err(self.invalid(field, v, ">= 0")) }
    }

    /// `v` finite.
    pub fn finite(&self, field: &str, v: f64) -> Result<f64, ConfigError> {
        if v.is_finite() { Ok(v) } else { Err(self.invalid(field, v, "a finite number")) }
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
            Err(self.invalid(field, v, format!("{lo} to {hi}{unit}")))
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
            Err(self.invalid(field, v, format!("strictly between {lo} and {hi}{unit}")))
        }
    }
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
