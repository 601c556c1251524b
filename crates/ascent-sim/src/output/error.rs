//! The error type of the output layer ([`OutputError`]): every variant carries the path or the
//! column name that caused it.

use std::path::PathBuf;

/// Everything that can go wrong while building tables or writing CSV, SVG and JSON output.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// A column's length differs from the table's row count.
    #[error("column `{column}` has {found} values but the table has {expected} rows")]
    ColumnLength {
        /// Name of the offending column.
        column: String,
        /// Row count of the table (length of its first column).
        expected: usize,
        /// Length of the offending column.
        found: usize,
    },
    /// A row handed to a [`super::TableBuilder`] has the wrong number of values.
    #[error("row {row} has {found} values but the table has {expected} columns")]
    RowLength {
        /// Index of the offending row (0-based).
        row: usize,
        /// Number of columns of the table.
        expected: usize,
        /// Number of values in the row.
        found: usize,
    },
    /// Two columns share a name.
    #[error("duplicate column name `{name}`")]
    DuplicateColumn {
        /// The repeated name.
        name: String,
    },
    /// A column name is not machine friendly (must match `[a-z][a-z0-9_]*`).
    #[error(
        "invalid column name `{name}`: use lower-case ASCII letters, digits and `_`, starting with a letter"
    )]
    InvalidColumnName {
        /// The rejected name.
        name: String,
    },
    /// A requested column does not exist.
    #[error("no column `{name}` (available: {available:?})")]
    MissingColumn {
        /// The requested name.
        name: String,
        /// The names the table does have.
        available: Vec<String>,
    },
    /// A figure builder was given inconsistent arguments (e.g. no tables, label count mismatch).
    #[error("invalid figure input for `{figure}`: {reason}")]
    InvalidFigureInput {
        /// Name of the figure builder.
        figure: &'static str,
        /// What was wrong.
        reason: String,
    },
    /// Reading or writing a file failed.
    #[error("I/O error on `{path}`: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The CSV writer or reader failed.
    #[error("CSV error on `{path}`: {source}")]
    Csv {
        /// The file (`<memory>` for in-memory buffers).
        path: PathBuf,
        /// The underlying error.
        source: csv::Error,
    },
    /// A CSV cell could not be parsed as a number when reading a table back.
    #[error("`{path}` line {line}, column `{column}`: cannot parse `{text}` as a number")]
    CsvValue {
        /// The file.
        path: PathBuf,
        /// 1-based line number (the header is line 1).
        line: usize,
        /// Column name.
        column: String,
        /// The offending cell text.
        text: String,
    },
    /// JSON serialisation failed.
    #[error("JSON serialisation failed: {source}")]
    Json {
        /// The underlying error.
        source: serde_json::Error,
    },
}
