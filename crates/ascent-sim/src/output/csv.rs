//! CSV files of a [`Table`]: [`write_csv`], [`table_to_csv_string`], [`read_csv`] and the number
//! format [`format_value`].
//!
//! # Format
//! * One header row holding the column names exactly (`t_s,alt_m,pitch_deg,...`): the unit is
//!   the name's suffix (style.md L6), so the header is both machine friendly (no spaces,
//!   brackets or quoting) and self-describing. [`super::Column::unit`] is not written.
//! * One row per sample, comma separated, `\n` line ends, no quoting needed.
//! * Numbers in the shortest form that parses back to the identical `f64` (Rust's `Display`
//!   for `1e-4 ≤ |x| < 1e15` and zero, `LowerExp` otherwise, both shortest round-trip);
//!   non-finite values are written `NaN`, `inf`, `-inf` (accepted by Rust, numpy and pandas).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::error::OutputError;
use super::series::{Column, Table};

/// Pseudo-path used in errors for in-memory CSV buffers.
const MEMORY_PATH: &str = "<memory>";

/// Shortest round-trip text of `x` (see the module doc): `0.1` → `"0.1"`, `6.5e6` →
/// `"6500000"`, `1.5e-9` → `"1.5e-9"`, `NaN` → `"NaN"`.
pub fn format_value(x: f64) -> String {
    if !x.is_finite() {
        if x.is_nan() {
            "NaN".to_owned()
        } else if x > 0.0 {
            "inf".to_owned()
        } else {
            "-inf".to_owned()
        }
    } else if x == 0.0 || (1e-4..1e15).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Writes `table` to `writer`; `path` only labels errors.
fn write_table<W: Write>(writer: W, table: &Table, path: &Path) -> Result<W, OutputError> {
    let csv_err = |source| OutputError::Csv { path: path.to_path_buf(), source };
    let mut w =
        ::csv::WriterBuilder::new().terminator(::csv::Terminator::Any(b'\n')).from_writer(writer);
    w.write_record(table.names()).map_err(csv_err)?;
    let mut record = Vec::with_capacity(table.n_columns());
    for row in 0..table.n_rows() {
        record.clear();
        record.extend(table.columns().iter().map(|c| format_value(c.values[row])));
        w.write_record(&record).map_err(csv_err)?;
    }
    w.into_inner().map_err(|e| OutputError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e.to_string()),
    })
}

/// Writes `table` as a CSV file at `path` (created or truncated).
pub fn write_csv(path: &Path, table: &Table) -> Result<(), OutputError> {
    let io_err = |source| OutputError::Io { path: path.to_path_buf(), source };
    let file = File::create(path).map_err(io_err)?;
    let mut writer = write_table(BufWriter::new(file), table, path)?;
    writer.flush().map_err(io_err)
}

/// The CSV text of `table` (same format as [`write_csv`]).
pub fn table_to_csv_string(table: &Table) -> Result<String, OutputError> {
    let path = PathBuf::from(MEMORY_PATH);
    let bytes = write_table(Vec::new(), table, &path)?;
    // The writer only emits ASCII names and numbers, so this cannot fail; map it anyway.
    String::from_utf8(bytes).map_err(|e| OutputError::Io {
        path,
        source: std::io::Error::new(std::io::ErrorKind::InvalidData, e),
    })
}

/// Reads a CSV file written by [`write_csv`] back into a [`Table`]. Units are not stored in the
/// file, so every [`Column::unit`] is empty. Errors carry the path and, for unparsable cells,
/// the line and column.
pub fn read_csv(path: &Path) -> Result<Table, OutputError> {
    let csv_err = |source| OutputError::Csv { path: path.to_path_buf(), source };
    let mut reader =
        ::csv::ReaderBuilder::new().has_headers(true).from_path(path).map_err(csv_err)?;
    let headers: Vec<String> =
        reader.headers().map_err(csv_err)?.iter().map(str::to_owned).collect();
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); headers.len()];
    for (k, record) in reader.records().enumerate() {
        let record = record.map_err(csv_err)?;
        for (j, cell) in record.iter().enumerate() {
            let x = cell.trim().parse::<f64>().map_err(|_| OutputError::CsvValue {
                path: path.to_path_buf(),
                line: k + 2,
                column: headers[j].clone(),
                text: cell.to_owned(),
            })?;
            values[j].push(x);
        }
    }
    Table::new(headers.into_iter().zip(values).map(|(name, v)| Column::new(name, "", v)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh directory under the system temp dir, unique per test name and process.
    fn temp_dir(test: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("ascent-output-{test}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn awkward_values() -> Vec<f64> {
        vec![
            0.0,
            -0.0,
            0.1,
            1.0 / 3.0,
            -2.0 / 7.0,
            6_378_137.0,
            7_797.740_012_345_678,
            1.5e-9,
            -3.2e-300,
            f64::MIN_POSITIVE,
            f64::MAX,
            1e15,
            9.999_999_999_999_9e14,
            1e-4,
            9.999e-5,
            std::f64::consts::PI,
        ]
    }

    #[test]
    fn csv_round_trip_is_bit_exact() {
        let a = awkward_values();
        let n = a.len();
        let table = Table::new(vec![
            Column::new("t_s", "s", (0..n).map(|k| k as f64 * 0.1).collect()),
            Column::new("alt_m", "m", a.clone()),
            Column::new("pitch_deg", "deg", a.iter().map(|x| -x * 1.000_1).collect()),
        ])
        .unwrap();
        let dir = temp_dir("roundtrip");
        let path = dir.join("traj.csv");
        write_csv(&path, &table).unwrap();
        let back = read_csv(&path).unwrap();
        assert_eq!(back.names(), table.names());
        assert_eq!(back.n_rows(), n);
        for (c0, c1) in table.columns().iter().zip(back.columns()) {
            for (row, (x0, x1)) in c0.values.iter().zip(&c1.values).enumerate() {
                assert_eq!(
                    x0.to_bits(),
                    x1.to_bits(),
                    "column {} row {row}: wrote {x0:e}, read {x1:e}",
                    c0.name
                );
            }
        }
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn csv_header_and_non_finite_cells() {
        let table = Table::new(vec![
            Column::new("t_s", "s", vec![0.0, 1.0, 2.0]),
            Column::new("q_pa", "Pa", vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
        ])
        .unwrap();
        let text = table_to_csv_string(&table).unwrap();
        assert_eq!(text, "t_s,q_pa\n0,NaN\n1,inf\n2,-inf\n");
        let dir = temp_dir("nonfinite");
        let path = dir.join("q.csv");
        std::fs::write(&path, &text).unwrap();
        let back = read_csv(&path).unwrap();
        let q = back.values("q_pa").unwrap();
        assert!(q[0].is_nan());
        assert_eq!(q[1], f64::INFINITY);
        assert_eq!(q[2], f64::NEG_INFINITY);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn format_value_is_short_and_exact() {
        assert_eq!(format_value(0.1), "0.1");
        assert_eq!(format_value(6.5e6), "6500000");
        assert_eq!(format_value(1.5e-9), "1.5e-9");
        assert_eq!(format_value(2e20), "2e20");
        for x in awkward_values() {
            assert_eq!(format_value(x).parse::<f64>().unwrap().to_bits(), x.to_bits());
        }
    }

    #[test]
    fn errors_carry_the_path() {
        let table = Table::new(vec![Column::new("t_s", "s", vec![0.0])]).unwrap();
        let bad = Path::new("/nonexistent-dir-ascent/traj.csv");
        match write_csv(bad, &table).unwrap_err() {
            OutputError::Io { path, .. } => assert_eq!(path, bad),
            other => panic!("expected Io error, got {other:?}"),
        }
        let dir = temp_dir("badcell");
        let path = dir.join("bad.csv");
        std::fs::write(&path, "t_s,alt_m\n0,1\n1,abc\n").unwrap();
        match read_csv(&path).unwrap_err() {
            OutputError::CsvValue { path: p, line, column, text } => {
                assert_eq!(p, path);
                assert_eq!((line, column.as_str(), text.as_str()), (3, "alt_m", "abc"));
            }
            other => panic!("expected CsvValue error, got {other:?}"),
        }
        std::fs::remove_dir_all(dir).unwrap();
    }
}
