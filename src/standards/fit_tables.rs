//! The readers of the two fit tables: `standards/din3967.toml` (DIN 3967:1978 Tables 1 and 2,
//! tooth thickness allowances and tolerances) and `standards/iso286.toml` (ISO 286-1:2010
//! Table 1, standard tolerance grades IT): their types, the strict parse and every check of a
//! row and of a `[[checked]]` entry.
//!
//! `build.rs` runs these same parse functions on the bundled files and writes the tables into
//! the binary as constants (`standards::fits` includes them): a broken bundled table stops the
//! build with its file and every problem, and the program never parses them at run time (the
//! toml parse of both files was 1.3 M of the 4.1 M instructions of a `check`). This file is
//! therefore compiled twice, as a module of the library and of the build script, and uses
//! nothing of the crate.
//!
//! The tables hold their text and numbers as `Cow`: borrowed from the constants in the binary,
//! owned when a test parses a text.

use std::borrow::Cow;
use std::fmt;

use serde::Deserialize;

/// The IT grades the centre distance fields need (js5 to js11): every row of
/// `standards/iso286.toml` must hold them.
pub const IT_GRADES: (u32, u32) = (5, 11);

/// Which DIN 3967 table a `[[checked]]` entry names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DinTable {
    /// Table 1: the upper tooth thickness allowance A_sne of each deviation series.
    UpperAllowance,
    /// Table 2: the tooth thickness tolerance T_sn of each tolerance class.
    Tolerance,
}

impl DinTable {
    /// The name a `[[checked]]` entry gives it.
    pub fn as_str(self) -> &'static str {
        match self {
            DinTable::UpperAllowance => "upper_allowance",
            DinTable::Tolerance => "tolerance",
        }
    }

    /// The key of a row that holds its values.
    pub fn row_key(self) -> &'static str {
        match self {
            DinTable::UpperAllowance => "upper_allowance_um",
            DinTable::Tolerance => "tolerance_um",
        }
    }
}

/// `standards/din3967.toml`: one row per diameter range, a value per series and per class.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Din3967 {
    /// Where the values come from.
    pub source: Cow<'static, str>,
    /// The deviation series DIN 3967 names (`a` .. `h`), in the order of `upper_allowance_um`.
    pub series: Cow<'static, [Cow<'static, str>]>,
    /// The tolerance classes DIN 3967 names (21 .. 30), in the order of `tolerance_um`.
    pub classes: Cow<'static, [u32]>,
    /// The source of every Table 1 cell no `[[checked]]` entry names.
    pub table_1_source: Cow<'static, str>,
    /// The source of every Table 2 cell no `[[checked]]` entry names.
    pub table_2_source: Cow<'static, str>,
    /// The diameter ranges, increasing, each starting where the one before it ends.
    pub rows: Cow<'static, [Din3967Row]>,
    /// Cells checked against a published source, each with the value that source prints.
    #[serde(default)]
    pub checked: Cow<'static, [Din3967Checked]>,
}

/// One diameter range of `standards/din3967.toml`: a value per series and per class.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Din3967Row {
    /// Lower limit of the reference diameter (exclusive), mm.
    pub over_mm: f64,
    /// Upper limit (inclusive), mm.
    pub up_to_mm: f64,
    /// A_sne in the order of `series`, µm (negative; series h: 0).
    pub upper_allowance_um: Cow<'static, [f64]>,
    /// T_sn in the order of `classes`, µm (positive).
    pub tolerance_um: Cow<'static, [f64]>,
}

impl Din3967Row {
    /// The row's values of `table`.
    pub fn values(&self, table: DinTable) -> &[f64] {
        match table {
            DinTable::UpperAllowance => &self.upper_allowance_um,
            DinTable::Tolerance => &self.tolerance_um,
        }
    }
}

/// A cell checked against a published source: its table, series or class, range, the value
/// the source prints and the source. The table's cell must hold that value.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Din3967Checked {
    /// The table of the cell.
    pub table: DinTable,
    /// The series (`cd`) or the class (`25`).
    pub key: Cow<'static, str>,
    /// The row's lower limit, mm.
    pub over_mm: f64,
    /// The row's upper limit, mm.
    pub up_to_mm: f64,
    /// The value the source prints, µm.
    pub value_um: f64,
    /// The source, with the value as it prints it.
    pub source: Cow<'static, str>,
}

/// One cell of a DIN 3967 table as a lookup finds it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DinCell<'a> {
    /// The table.
    pub table: DinTable,
    /// The index of its series or class in `series` or `classes`.
    pub column: usize,
    /// Lower limit of the diameter range (exclusive), mm.
    pub over_mm: f64,
    /// Upper limit (inclusive), mm.
    pub up_to_mm: f64,
    /// The value, µm (an upper allowance is negative, a tolerance positive).
    pub value_um: f64,
    /// Where it was read: a `[[checked]]` entry's source, or its table's.
    pub source: &'a str,
}

impl Din3967 {
    /// The column of deviation series `s`.
    pub fn series_index(&self, s: &str) -> Option<usize> {
        self.series.iter().position(|x| x == s)
    }

    /// The column of tolerance class `c`.
    pub fn class_index(&self, c: u32) -> Option<usize> {
        self.classes.iter().position(|&x| x == c)
    }

    /// The cell of `table` in `column` for reference diameter `d_mm` (over `over_mm`, up to
    /// and including `up_to_mm`); None beyond the rows.
    pub fn cell(&self, table: DinTable, column: usize, d_mm: f64) -> Option<DinCell<'_>> {
        let row = self.rows.iter().position(|r| d_mm > r.over_mm && d_mm <= r.up_to_mm)?;
        self.cell_at(table, row, column)
    }

    /// Every cell of `table`, row by row.
    pub fn cells(&self, table: DinTable) -> impl Iterator<Item = DinCell<'_>> {
        (0..self.rows.len()).flat_map(move |row| {
            (0..self.rows[row].values(table).len()).filter_map(move |column| self.cell_at(table, row, column))
        })
    }

    /// The name of `column` of `table`: the series, or the class written as a number.
    pub fn column_name(&self, table: DinTable, column: usize) -> Option<String> {
        match table {
            DinTable::UpperAllowance => self.series.get(column).map(|s| s.to_string()),
            DinTable::Tolerance => self.classes.get(column).map(u32::to_string),
        }
    }

    fn cell_at(&self, table: DinTable, row: usize, column: usize) -> Option<DinCell<'_>> {
        let r = self.rows.get(row)?;
        let value_um = *r.values(table).get(column)?;
        let name = self.column_name(table, column)?;
        let checked = self
            .checked
            .iter()
            .find(|c| c.table == table && c.key == name && c.over_mm == r.over_mm && c.up_to_mm == r.up_to_mm);
        let source = match (checked, table) {
            (Some(c), _) => &c.source,
            (None, DinTable::UpperAllowance) => &self.table_1_source,
            (None, DinTable::Tolerance) => &self.table_2_source,
        };
        Some(DinCell { table, column, over_mm: r.over_mm, up_to_mm: r.up_to_mm, value_um, source })
    }

    /// Every problem of the table, in one pass.
    fn problems(&self) -> Vec<TableProblem> {
        let mut p = Vec::new();
        for (key, text) in [
            ("source", &self.source),
            ("table_1_source", &self.table_1_source),
            ("table_2_source", &self.table_2_source),
        ] {
            not_blank(key, text, &mut p);
        }
        let series: Vec<String> = self.series.iter().map(|s| s.to_string()).collect();
        let classes: Vec<String> = self.classes.iter().map(u32::to_string).collect();
        names("series", &series, &mut p);
        names("classes", &classes, &mut p);
        ranges(self.rows.iter().map(|r| (r.over_mm, r.up_to_mm)), &mut p);
        let series_labels: Vec<String> = series.iter().map(|s| format!("series {s}")).collect();
        let class_labels: Vec<String> = classes.iter().map(|c| format!("class {c}")).collect();
        for (i, r) in self.rows.iter().enumerate() {
            let row = RowAt { index: i, over_mm: r.over_mm, up_to_mm: r.up_to_mm };
            // DIN 3967:1978 Table 1: every series but h thins the tooth (A_sne < 0); h is the
            // zero line. Table 2: a tolerance is a width (T_sn > 0).
            let upper = |j: usize, v: f64| match series[j] == "h" {
                true if v != 0.0 => Some("A_sne = 0 µm: series h is the zero line"),
                false if v >= 0.0 => Some("A_sne < 0 µm: every series but h thins the tooth"),
                _ => None,
            };
            let (u, t) = (&r.upper_allowance_um, &r.tolerance_um);
            values(&row, "upper_allowance_um", u, &series_labels, "one per series", &mut p, upper);
            values(&row, "tolerance_um", t, &class_labels, "one per class", &mut p, |_, v| {
                (v <= 0.0).then_some("T_sn > 0 µm")
            });
        }
        self.checked_problems(&series, &classes, &mut p);
        p
    }

    /// The problems of the `[[checked]]` entries: a cell that is not in the table, one named
    /// twice, a value that differs from the table's.
    fn checked_problems(&self, series: &[String], classes: &[String], p: &mut Vec<TableProblem>) {
        for (k, c) in self.checked.iter().enumerate() {
            let at = format!("checked[{k}]");
            let cell = format!("{} {} over {} up to {} mm", c.table.as_str(), c.key, c.over_mm, c.up_to_mm);
            not_blank(&format!("{at}.source"), &c.source, p);
            if let Some(j) = self.checked[..k].iter().position(|e| {
                e.table == c.table && e.key == c.key && e.over_mm == c.over_mm && e.up_to_mm == c.up_to_mm
            }) {
                p.push(TableProblem::new(
                    at.clone(),
                    None,
                    format!("names {cell}, as checked[{j}] does; one entry per cell"),
                ));
            }
            let (names, what) = match c.table {
                DinTable::UpperAllowance => (series, "series"),
                DinTable::Tolerance => (classes, "classes"),
            };
            let column = names.iter().position(|n| *n == c.key);
            if column.is_none() {
                p.push(TableProblem::new(
                    format!("{at}.key"),
                    Some(format!("{:?}", c.key)),
                    format!("{} is not among the {what} of the table ({})", c.key, names.join(", ")),
                ));
            }
            let row = self.rows.iter().position(|r| r.over_mm == c.over_mm && r.up_to_mm == c.up_to_mm);
            if row.is_none() {
                p.push(TableProblem::new(
                    format!("{at}.over_mm"),
                    None,
                    format!("no row runs over {} up to {} mm; name a row's range exactly", c.over_mm, c.up_to_mm),
                ));
            }
            if !c.value_um.is_finite() {
                p.push(TableProblem::new(
                    format!("{at}.value_um"),
                    Some(c.value_um.to_string()),
                    "not a finite number",
                ));
                continue;
            }
            let Some((r, col)) = row.zip(column) else { continue };
            let Some(value) = self.rows[r].values(c.table).get(col) else { continue };
            if *value != c.value_um {
                p.push(TableProblem::new(
                    format!("{at}.value_um"),
                    Some(c.value_um.to_string()),
                    format!(
                        "the table's cell {cell} (rows[{}].{}) holds {value} µm, not the value its source prints; correct whichever differs from the source",
                        r,
                        c.table.row_key()
                    ),
                ));
            }
        }
    }
}

/// One row of `standards/iso286.toml` (ISO 286-1:2010 Table 1).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ItRow {
    /// Nominal size over, mm.
    pub over_mm: f64,
    /// Up to and including, mm.
    pub up_to_mm: f64,
    /// IT grades from `first_grade` on, µm.
    pub it_um: Cow<'static, [f64]>,
}

/// `standards/iso286.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Iso286 {
    /// Where the values come from.
    pub source: Cow<'static, str>,
    /// The first grade of `it_um` (5).
    pub first_grade: u32,
    /// The rows, increasing, each starting where the one before it ends.
    pub rows: Cow<'static, [ItRow]>,
}

impl Iso286 {
    /// Every problem of the table, in one pass.
    fn problems(&self) -> Vec<TableProblem> {
        let mut p = Vec::new();
        not_blank("source", &self.source, &mut p);
        let (lo, hi) = IT_GRADES;
        if self.first_grade > lo {
            p.push(TableProblem::new(
                "first_grade",
                Some(self.first_grade.to_string()),
                format!("the centre distance fields js{lo} to js{hi} need the grades from {lo}: at most {lo}"),
            ));
        }
        let grades: Vec<String> = (self.first_grade..=hi).map(|g| format!("IT{g}")).collect();
        ranges(self.rows.iter().map(|r| (r.over_mm, r.up_to_mm)), &mut p);
        for (i, r) in self.rows.iter().enumerate() {
            let row = RowAt { index: i, over_mm: r.over_mm, up_to_mm: r.up_to_mm };
            let what = format!("one per grade IT{} to IT{hi}", self.first_grade);
            values(&row, "it_um", &r.it_um, &grades, &what, &mut p, |_, v| (v <= 0.0).then_some("IT > 0 µm"));
        }
        p
    }
}

/// One problem of a fit table: the dotted key, the value as written, what is wrong and what is
/// allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct TableProblem {
    /// Dotted TOML key, such as `rows[4].tolerance_um` or `checked[1].value_um`.
    pub key: String,
    /// The value, when there is one.
    pub value: Option<String>,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl TableProblem {
    pub(crate) fn new(key: impl Into<String>, value: Option<String>, message: impl Into<String>) -> TableProblem {
        TableProblem { key: key.into(), value, message: message.into() }
    }
}

impl fmt::Display for TableProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.value {
            Some(v) => write!(f, "{} = {}: {}", self.key, v, self.message),
            None => write!(f, "{}: {}", self.key, self.message),
        }
    }
}

/// Why a bundled table (a fit table, the module series, ...) cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    /// Not TOML, or not the table's format (a missing or unknown key, an unknown `table`): the
    /// toml crate's message with its line and caret.
    #[error("{path}: {message}")]
    Format {
        /// The table's file.
        path: String,
        /// The toml crate's message.
        message: String,
    },
    /// The rows or `[[checked]]` entries break the table's rules: every problem, one a line.
    #[error("{}", .problems.iter().map(|p| format!("{path}: {p}")).collect::<Vec<_>>().join("\n"))]
    Invalid {
        /// The table's file.
        path: String,
        /// Every problem found.
        problems: Vec<TableProblem>,
    },
}

/// Parses and checks a DIN 3967 table (`path` names it in the messages).
pub fn parse_din3967(path: &str, text: &str) -> Result<Din3967, TableError> {
    let t: Din3967 = from_toml(path, text)?;
    checked(path, t.problems()).map(|()| t)
}

/// Parses and checks an ISO 286 table (`path` names it in the messages).
pub fn parse_iso286(path: &str, text: &str) -> Result<Iso286, TableError> {
    let t: Iso286 = from_toml(path, text)?;
    checked(path, t.problems()).map(|()| t)
}

pub(crate) fn from_toml<T: serde::de::DeserializeOwned>(path: &str, text: &str) -> Result<T, TableError> {
    toml::from_str(text)
        .map_err(|e| TableError::Format { path: path.to_string(), message: e.to_string().trim_end().to_string() })
}

pub(crate) fn checked(path: &str, problems: Vec<TableProblem>) -> Result<(), TableError> {
    match problems.is_empty() {
        true => Ok(()),
        false => Err(TableError::Invalid { path: path.to_string(), problems }),
    }
}

/// A row as the messages name it: its index and range.
struct RowAt {
    index: usize,
    over_mm: f64,
    up_to_mm: f64,
}

impl fmt::Display for RowAt {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the row over {} up to {} mm", self.over_mm, self.up_to_mm)
    }
}

fn not_blank(key: &str, text: &str, p: &mut Vec<TableProblem>) {
    if text.trim().is_empty() {
        p.push(TableProblem::new(key, None, "empty; name the source (standard, edition, table)"));
    }
}

/// A list of names (series or classes): at least one, none twice.
fn names(key: &str, names: &[String], p: &mut Vec<TableProblem>) {
    if names.is_empty() {
        p.push(TableProblem::new(key, None, "names none; the rows need at least one column"));
    }
    for (i, n) in names.iter().enumerate() {
        if n.trim().is_empty() {
            p.push(TableProblem::new(format!("{key}[{i}]"), None, "empty"));
        }
        if let Some(j) = names[..i].iter().position(|m| m == n) {
            p.push(TableProblem::new(
                format!("{key}[{i}]"),
                Some(format!("{n:?}")),
                format!("named twice ({key}[{j}])"),
            ));
        }
    }
}

/// The rows' ranges: finite, each ending above its start, the first from 0 mm and each one
/// starting where the one before it ends (neither a gap, an overlap nor out of order).
fn ranges(rows: impl Iterator<Item = (f64, f64)>, p: &mut Vec<TableProblem>) {
    let mut prev: Option<(f64, f64)> = None;
    let mut any = false;
    for (i, (over, up)) in rows.enumerate() {
        any = true;
        let row = RowAt { index: i, over_mm: over, up_to_mm: up };
        if !(over.is_finite() && up.is_finite() && over >= 0.0 && up > over) {
            // Name the bound that is wrong: `over_mm` when it is not a finite start from 0 mm.
            let (key, value) = if over.is_finite() && over >= 0.0 { ("up_to_mm", up) } else { ("over_mm", over) };
            p.push(TableProblem::new(
                format!("rows[{i}].{key}"),
                Some(value.to_string()),
                format!("{row}: a range is finite, from 0 mm or more, and ends above its start"),
            ));
        }
        match prev {
            None if over != 0.0 => p.push(TableProblem::new(
                format!("rows[{i}].over_mm"),
                Some(over.to_string()),
                format!("{row}: the first row starts at 0 mm"),
            )),
            Some((po, pu)) => {
                let what = if over < po {
                    Some(format!("{row} is out of order: rows[{}] starts at {po} mm", i - 1))
                } else if over < pu {
                    Some(format!("{row} overlaps rows[{}] (over {po} up to {pu} mm)", i - 1))
                } else if over > pu {
                    Some(format!("{row} leaves a gap after rows[{}], which ends at {pu} mm", i - 1))
                } else {
                    None
                };
                if let Some(what) = what {
                    p.push(TableProblem::new(
                        format!("rows[{i}].over_mm"),
                        Some(over.to_string()),
                        format!("{what}; rows go by increasing diameter, each from where the one before it ends"),
                    ));
                }
            }
            None => {}
        }
        prev = Some((over, up));
    }
    if !any {
        p.push(TableProblem::new("rows", None, "the table holds no row"));
    }
}

/// One row's values under `key`: one per label (`what` says which), each finite and allowed by
/// `rule` (which gives what is allowed when the value in column j is not).
fn values(
    row: &RowAt,
    key: &str,
    values: &[f64],
    labels: &[String],
    what: &str,
    p: &mut Vec<TableProblem>,
    rule: impl Fn(usize, f64) -> Option<&'static str>,
) {
    let i = row.index;
    if values.len() != labels.len() {
        p.push(TableProblem::new(
            format!("rows[{i}].{key}"),
            None,
            format!("{row} holds {} values; {} needed, {what}", values.len(), labels.len()),
        ));
    }
    for (j, (&v, label)) in values.iter().zip(labels).enumerate() {
        let allowed = if v.is_finite() { rule(j, v) } else { Some("a finite number") };
        if let Some(allowed) = allowed {
            p.push(TableProblem::new(
                format!("rows[{i}].{key}[{j}]"),
                Some(v.to_string()),
                format!("{row}, {label}: allowed {allowed}"),
            ));
        }
    }
}
