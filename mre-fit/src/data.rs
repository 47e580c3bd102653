//! Reading measured loops: CSV with columns `time` [s], `displacement` [mm]
//! and `force` [N], optionally `current` [A]. Every error names the file and,
//! where there is one, the line.
//!
//! A record is a run of rows at one current. With a `current` column a new
//! record starts wherever the current changes; without one the whole file is
//! one record at the current given on the command line (`--current`).

use std::fmt;
use std::path::Path;

/// The fewest points a record may have: below this the smoothing derivative
/// and a five-parameter fit are not meaningful.
pub const MIN_POINTS: usize = 50;

/// One measured loop at one current.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    pub file: String,
    /// 1-based line of the record's first data row.
    pub first_line: usize,
    pub last_line: usize,
    /// Coil current [A].
    pub current: f64,
    /// [s]
    pub time: Vec<f64>,
    /// [mm]
    pub displacement: Vec<f64>,
    /// [N]
    pub force: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct DataError {
    pub file: String,
    /// 1-based line number, when the problem sits on one line.
    pub line: Option<usize>,
    pub message: String,
}

impl fmt::Display for DataError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{} line {line}: {}", self.file, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for DataError {}

struct Columns {
    time: usize,
    displacement: usize,
    force: usize,
    current: Option<usize>,
    count: usize,
}

fn columns(header: &str, file: &str, line: usize) -> Result<Columns, DataError> {
    let names: Vec<String> = header.split(',').map(|n| n.trim().to_ascii_lowercase()).collect();
    let find = |name: &str| names.iter().position(|n| n == name);
    let need = |name: &str| {
        find(name).ok_or_else(|| DataError {
            file: file.to_string(),
            line: Some(line),
            message: format!("missing column `{name}` (the header has: {})", names.join(", ")),
        })
    };
    Ok(Columns {
        time: need("time")?,
        displacement: need("displacement")?,
        force: need("force")?,
        current: find("current"),
        count: names.len(),
    })
}

fn number(field: &str, column: &str, file: &str, line: usize) -> Result<f64, DataError> {
    let error = |what: &str| DataError {
        file: file.to_string(),
        line: Some(line),
        message: format!("column `{column}`: {what}"),
    };
    let value: f64 = field
        .trim()
        .parse()
        .map_err(|_| error(&format!("`{}` is not a number", field.trim())))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(error(&format!("`{}` is not a finite number", field.trim())))
    }
}

fn check_length(record: &Record) -> Result<(), DataError> {
    if record.time.len() < MIN_POINTS {
        return Err(DataError {
            file: record.file.clone(),
            line: Some(record.first_line),
            message: format!(
                "the record at {} A (lines {}-{}) has {} points; at least {MIN_POINTS} are needed",
                record.current,
                record.first_line,
                record.last_line,
                record.time.len()
            ),
        });
    }
    Ok(())
}

/// Parses CSV text. `name` is used in messages; `current` is the current of
/// the records when the text has no `current` column.
pub fn parse(text: &str, name: &str, current: Option<f64>) -> Result<Vec<Record>, DataError> {
    let error = |line: Option<usize>, message: String| DataError {
        file: name.to_string(),
        line,
        message,
    };
    // Blank lines and `#` comments are skipped everywhere.
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines
        .next()
        .ok_or_else(|| error(None, "the file is empty".to_string()))?;
    let cols = columns(header, name, header_line)?;
    if cols.current.is_some() && current.is_some() {
        return Err(error(
            Some(header_line),
            "the file has a `current` column, so no --current may be given for it".to_string(),
        ));
    }
    if cols.current.is_none() && current.is_none() {
        return Err(error(
            Some(header_line),
            "no `current` column: put --current A before the file name".to_string(),
        ));
    }
    let mut records: Vec<Record> = vec![];
    for (line, text) in lines {
        let fields: Vec<&str> = text.split(',').collect();
        if fields.len() != cols.count {
            return Err(error(
                Some(line),
                format!("{} fields, but the header has {}", fields.len(), cols.count),
            ));
        }
        let t = number(fields[cols.time], "time", name, line)?;
        let x = number(fields[cols.displacement], "displacement", name, line)?;
        let f = number(fields[cols.force], "force", name, line)?;
        let i = match cols.current {
            Some(c) => number(fields[c], "current", name, line)?,
            None => current.unwrap_or_default(),
        };
        if i < 0.0 {
            return Err(error(Some(line), format!("column `current`: {i} A is negative")));
        }
        match records.last_mut() {
            Some(r) if r.current == i => {
                let previous = r.time.last().copied().unwrap_or(f64::NEG_INFINITY);
                if t <= previous {
                    return Err(error(
                        Some(line),
                        format!(
                            "time {t} s is not after {previous} s on line {}; time must increase within a record",
                            r.last_line
                        ),
                    ));
                }
                r.time.push(t);
                r.displacement.push(x);
                r.force.push(f);
                r.last_line = line;
            }
            _ => {
                if let Some(done) = records.last() {
                    check_length(done)?;
                }
                records.push(Record {
                    file: name.to_string(),
                    first_line: line,
                    last_line: line,
                    current: i,
                    time: vec![t],
                    displacement: vec![x],
                    force: vec![f],
                });
            }
        }
    }
    let last = records
        .last()
        .ok_or_else(|| error(Some(header_line), "no data rows after the header".to_string()))?;
    check_length(last)?;
    Ok(records)
}

/// Reads one CSV file; see [`parse`].
pub fn read(path: &Path, current: Option<f64>) -> Result<Vec<Record>, DataError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| DataError {
        file: name.clone(),
        line: None,
        message: format!("cannot read: {e}"),
    })?;
    parse(&text, &name, current)
}

/// Writes records as CSV with a `current` column (used for synthetic data).
pub fn to_csv(records: &[Record]) -> String {
    let mut out = String::from("time,displacement,force,current\n");
    for r in records {
        for k in 0..r.time.len() {
            out.push_str(&format!(
                "{:?},{:?},{:?},{:?}\n",
                r.time[k], r.displacement[k], r.force[k], r.current
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(n: usize, current: Option<f64>) -> String {
        let mut text = String::new();
        for k in 0..n {
            let t = k as f64 * 1e-3;
            match current {
                Some(i) => text.push_str(&format!("{t},{},{},{i}\n", t.sin(), t.cos())),
                None => text.push_str(&format!("{t},{},{}\n", t.sin(), t.cos())),
            }
        }
        text
    }

    #[test]
    fn one_record_per_run_of_currents() {
        let text = format!(
            "time,displacement,force,current\n{}{}",
            rows(60, Some(1.0)),
            rows(70, Some(2.0))
        );
        let records = parse(&text, "a.csv", None).unwrap();
        assert_eq!(records.len(), 2);
        assert_eq!(
            (
                records[0].current,
                records[0].time.len(),
                records[0].first_line,
                records[0].last_line
            ),
            (1.0, 60, 2, 61)
        );
        assert_eq!(
            (records[1].current, records[1].time.len(), records[1].first_line),
            (2.0, 70, 62)
        );
        assert_eq!(records[1].time[0], 0.0);
    }

    #[test]
    fn columns_in_any_order_with_comments_and_the_flag_current() {
        let mut text = String::from("# rig 3\nForce, time ,displacement\n");
        for k in 0..55 {
            text.push_str(&format!("{}, {}, 0.5\n", k * 2, k));
        }
        let records = parse(&text, "b.csv", Some(1.5)).unwrap();
        assert_eq!(records.len(), 1);
        assert_eq!(
            (
                records[0].current,
                records[0].force[3],
                records[0].time[3],
                records[0].first_line
            ),
            (1.5, 6.0, 3.0, 3)
        );
    }

    #[test]
    fn errors_name_the_line() {
        let missing = parse(&format!("time,force\n{}", rows(60, None)), "m.csv", Some(1.0)).unwrap_err();
        assert_eq!(missing.line, Some(1));
        assert!(
            missing.to_string().contains("missing column `displacement`"),
            "{missing}"
        );

        let mut bad = format!("time,displacement,force\n{}", rows(60, None));
        bad = bad.replacen("0.01,", "0.01x,", 1); // line 12 holds t = 0.01
        let e = parse(&bad, "n.csv", Some(1.0)).unwrap_err();
        assert_eq!(e.to_string(), "n.csv line 12: column `time`: `0.01x` is not a number");

        let short = parse(
            &format!("time,displacement,force\n{}", rows(49, None)),
            "s.csv",
            Some(1.0),
        )
        .unwrap_err();
        assert!(short.to_string().contains("has 49 points; at least 50"), "{short}");
        assert_eq!(short.line, Some(2));

        let mut back = format!("time,displacement,force\n{}", rows(60, None));
        back.push_str("0.02,0,0\n");
        let e = parse(&back, "t.csv", Some(1.0)).unwrap_err();
        assert_eq!(e.line, Some(62));
        assert!(
            e.to_string().contains("time 0.02 s is not after") && e.to_string().contains("s on line 61"),
            "{e}"
        );

        let nan = parse(
            &format!("time,displacement,force\n{}0.5,NaN,1\n", rows(60, None)),
            "f.csv",
            Some(1.0),
        )
        .unwrap_err();
        assert_eq!(nan.line, Some(62));
        assert!(parse("time,displacement,force\n", "e.csv", Some(1.0)).is_err());
        assert!(parse(&format!("time,displacement,force\n{}", rows(60, None)), "c.csv", None).is_err());
    }

    #[test]
    fn csv_round_trip() {
        let text = format!("time,displacement,force,current\n{}", rows(60, Some(2.0)));
        let records = parse(&text, "r.csv", None).unwrap();
        assert_eq!(
            parse(&to_csv(&records), "r.csv", None).unwrap()[0].force,
            records[0].force
        );
    }
}
