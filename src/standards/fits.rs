//! The fit tables that turn tooth thickness and centre distance into drawing allowances: the
//! DIN 3967 deviation series and tolerance classes (`standards/din3967.toml`) and the ISO 286
//! tolerance fields of the centre distance (`standards/iso286.toml`), with the names a design
//! gives them (`cd25`, `js6`). The design reads these names; `gears::measurement` applies them.
//!
//! References: DIN 3967:1978 (tooth thickness allowances, Tables 1 and 2); ISO 286-1:2010
//! Table 1 (standard tolerance grades IT).

use std::borrow::Cow;

use serde::Serialize;

pub use super::fit_tables::{
    Din3967, Din3967Checked, Din3967Row, DinCell, DinTable, IT_GRADES, Iso286, ItRow, TableError, TableProblem,
    parse_din3967, parse_iso286,
};
use crate::error::FitError;
use crate::units::UM_PER_MM;

// The two tables as build.rs read and checked them: `static DIN3967` and `static ISO286`.
include!(concat!(env!("OUT_DIR"), "/fit_tables.rs"));

/// The bundled DIN 3967 table's text (build.rs reads the same file into the binary's table;
/// the tests parse it again and compare).
pub const DIN3967_TOML: &str = include_str!("../../standards/din3967.toml");
/// The bundled ISO 286 table's text.
pub const ISO286_TOML: &str = include_str!("../../standards/iso286.toml");

/// The DIN 3967 table, as build.rs read it from `standards/din3967.toml` (a broken file stops
/// the build, so there is nothing to parse or fail here).
pub fn din3967() -> &'static Din3967 {
    &DIN3967
}

/// The ISO 286 table, as build.rs read it from `standards/iso286.toml`.
pub fn iso286() -> &'static Iso286 {
    &ISO286
}

/// A DIN 3967 tolerance name such as `cd25`: deviation series and tolerance class.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ThicknessFit {
    /// The deviation series (`a` .. `h`).
    pub series: String,
    /// The tolerance class (21 .. 30).
    pub class: u32,
}

impl ThicknessFit {
    /// Parses `cd25`; the error lists what DIN 3967 allows.
    pub fn parse(name: &str) -> Result<ThicknessFit, FitError> {
        let t = din3967();
        let split = name.find(|c: char| c.is_ascii_digit()).unwrap_or(name.len());
        let (s, c) = name.split_at(split);
        let series_ok = t.series_index(s).is_some();
        let class = c.parse::<u32>().ok().filter(|c| t.classes.contains(c));
        match (series_ok, class) {
            (true, Some(class)) => Ok(ThicknessFit { series: s.to_string(), class }),
            _ => Err(FitError::UnknownThicknessTolerance {
                series: t.series.join(", "),
                classes: t.classes.iter().map(u32::to_string).collect::<Vec<_>>().join(", "),
            }),
        }
    }

    /// The upper and lower normal tooth thickness allowances A_sne, A_sni (mm) at reference
    /// diameter `d_mm` (DIN 3967:1978: A_sni = A_sne − T_sn); Err names the missing cell.
    pub(crate) fn allowances_mm(&self, d_mm: f64) -> Result<(f64, f64), FitError> {
        let t = din3967();
        let d = d_mm.abs();
        let find = |table, column: Option<usize>| column.and_then(|c| t.cell(table, c, d)).map(|c| c.value_um);
        let upper = find(DinTable::UpperAllowance, t.series_index(&self.series));
        let tol = find(DinTable::Tolerance, t.class_index(self.class));
        match (upper, tol) {
            (Some(u), Some(tol)) => Ok((u / UM_PER_MM, (u - tol) / UM_PER_MM)),
            _ => Err(FitError::NoDin3967Cell {
                tolerance: format!("{}{}", self.series, self.class),
                d_mm: d,
                missing: if upper.is_none() {
                    format!("upper allowance of series {}", self.series)
                } else {
                    format!("tolerance of class {}", self.class)
                },
            }),
        }
    }
}

/// An ISO 286 tolerance field of the centre distance, symmetric `js` (±IT/2) of grades 5 to 11.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct CenterDistanceField {
    /// The IT grade.
    pub grade: u32,
}

/// The fields accepted for a centre distance: js of the grades `IT_GRADES`, 5 to 11.
pub const CENTER_DISTANCE_FIELDS: [&str; 7] = ["js5", "js6", "js7", "js8", "js9", "js10", "js11"];

impl CenterDistanceField {
    /// Parses `js6`.
    pub fn parse(name: &str) -> Result<CenterDistanceField, FitError> {
        let (lo, hi) = IT_GRADES;
        match name.strip_prefix("js").and_then(|g| g.parse::<u32>().ok()).filter(|g| (lo..=hi).contains(g)) {
            Some(grade) => Ok(CenterDistanceField { grade }),
            None => Err(FitError::UnknownCenterDistanceField { allowed: CENTER_DISTANCE_FIELDS.join(", ") }),
        }
    }

    /// The allowances (upper, lower) in mm of nominal size `a_mm`: ±IT/2 (ISO 286-1:2010 Table 1);
    /// None beyond the table (3150 mm).
    pub(crate) fn allowances_mm(&self, a_mm: f64) -> Option<(f64, f64)> {
        let t = iso286();
        let a = a_mm.abs();
        let row = t.rows.iter().find(|r| a > r.over_mm && a <= r.up_to_mm)?;
        let it = *row.it_um.get(self.grade.checked_sub(t.first_grade)? as usize)?;
        Some((0.5 * it / UM_PER_MM, -0.5 * it / UM_PER_MM))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const PATH: &str = "standards/din3967.toml";

    #[test]
    fn din_3967_cells_of_the_report_and_bad_names() {
        // kisssoft-helical-pair-24-95.toml [measurements], cd25: A_sne/A_sni = −0.130/−0.190 at
        // d = 341.183 and −0.240/−0.340 at d = 1350.517.
        let f = ThicknessFit::parse("cd25").unwrap();
        assert_eq!(f, ThicknessFit { series: "cd".into(), class: 25 });
        let (u, l) = f.allowances_mm(341.183).unwrap();
        assert_relative_eq!(u, -0.130, epsilon = 1e-12);
        assert_relative_eq!(l, -0.190, epsilon = 1e-12);
        let (u, l) = f.allowances_mm(1350.517).unwrap();
        assert_relative_eq!(u, -0.240, epsilon = 1e-12);
        assert_relative_eq!(l, -0.340, epsilon = 1e-12);
        for bad in ["cd", "cd31", "x25", "25", "", "CD25"] {
            let e = ThicknessFit::parse(bad).unwrap_err().to_string();
            assert!(e.contains("a, ab, b, bc, c, cd, d, e, f, g, h") && e.contains("21, 22"), "{bad}: {e}");
        }
        // DIN 3967's own designation example (clause 3.4, as the table's source quotes it): 27cd at
        // d = 100 mm gives A_sne = −70 µm (Table 1, 50 < d <= 125) and A_sni = −70 − 100 = −170 µm
        // (Table 2: T_sn = 100 µm).
        let (u, l) = ThicknessFit::parse("cd27").unwrap().allowances_mm(100.0).unwrap();
        assert_relative_eq!(u, -0.070, epsilon = 1e-12);
        assert_relative_eq!(l, -0.170, epsilon = 1e-12);
        // A range's upper end belongs to it: d = 50 mm is in "over 10 up to 50" (cd: −54 µm,
        // 25: 30 µm), 50.001 in the next (−70, 40).
        let (u, l) = f.allowances_mm(50.0).unwrap();
        assert_relative_eq!(u, -0.054, epsilon = 1e-12);
        assert_relative_eq!(l, -0.084, epsilon = 1e-12);
        let (u, l) = f.allowances_mm(50.001).unwrap();
        assert_relative_eq!(u, -0.070, epsilon = 1e-12);
        assert_relative_eq!(l, -0.110, epsilon = 1e-12);
        // Beyond the tables (10 000 mm): a note naming the keys to give.
        assert!(f.allowances_mm(12_000.0).unwrap_err().to_string().contains("thickness_allowance_upper_mm"));
    }

    #[test]
    fn iso_286_js6_of_the_report_centre_distance() {
        // a = 861 mm lies in 800..1000, IT6 = 56 µm (ISO 286-1:2010 Table 1): js6 = ±0.028 mm.
        let f = CenterDistanceField::parse("js6").unwrap();
        assert_eq!(f.allowances_mm(861.0), Some((0.028, -0.028)));
        // 70 mm (50..80): IT7 = 30 µm.
        assert_eq!(CenterDistanceField::parse("js7").unwrap().allowances_mm(70.0), Some((0.015, -0.015)));
        assert!(CenterDistanceField::parse("h6").unwrap_err().to_string().contains("js5, js6"));
        assert_eq!(f.allowances_mm(4000.0), None);
    }

    #[test]
    fn the_four_cells_checked_against_the_kisssoft_report_keep_their_source() {
        // standards/din3967.toml names four cells a published KISSsoft 03/2017 report prints
        // (stage_03, section 6: cd25 at d = 341.183 and 1350.517 mm); every other cell has its
        // table's source.
        let d = din3967();
        let all = || d.cells(DinTable::UpperAllowance).chain(d.cells(DinTable::Tolerance));
        let named: Vec<(String, f64, f64)> = all()
            .filter(|c| c.source.starts_with("KISSsoft"))
            .map(|c| (d.column_name(c.table, c.column).unwrap(), c.over_mm, c.value_um))
            .collect();
        // The report's A_sne = -0.130 and -0.240 mm, T_sn = 0.060 and 0.100 mm.
        let want = [("cd", 280.0, -130.0), ("cd", 1000.0, -240.0), ("25", 280.0, 60.0), ("25", 1000.0, 100.0)];
        assert_eq!(named, want.map(|(k, o, v)| (k.to_string(), o, v)));
        for c in all().filter(|c| !c.source.starts_with("KISSsoft")) {
            let table = if c.table == DinTable::UpperAllowance { "Table 1" } else { "Table 2" };
            assert!(c.source.contains(table), "{c:?}");
        }
    }

    #[test]
    fn the_binary_holds_the_bundled_files_and_they_are_monotonic() {
        // build.rs wrote the tables from these files with the same reader: the constants are
        // the files, cell for cell and source for source.
        let d = parse_din3967(PATH, DIN3967_TOML).unwrap();
        assert_eq!(&d, din3967());
        // Every cell of both tables, once: 11 series and 10 classes over the same 11 diameter
        // ranges, which join from 0 to 10 000 mm. A transcription slip shows as a break in the
        // order DIN 3967 builds its tables on: allowances shrink in magnitude from series a to h
        // and grow with the diameter, tolerances grow with the class and the diameter.
        assert_eq!((d.series.len(), d.classes.len(), d.rows.len()), (11, 10, 11));
        assert_eq!((d.rows[0].over_mm, d.rows[10].up_to_mm), (0.0, 10_000.0));
        for (i, r) in d.rows.iter().enumerate() {
            let u = &r.upper_allowance_um;
            assert!(u.windows(2).all(|w| w[0] < w[1]), "Table 1 over {} mm: {u:?}", r.over_mm);
            let t = &r.tolerance_um;
            assert!(t.windows(2).all(|w| w[0] < w[1]), "Table 2 over {} mm: {t:?}", r.over_mm);
            if i > 0 {
                let p = &d.rows[i - 1];
                assert!((0..10).all(|s| u[s] < p.upper_allowance_um[s]), "Table 1 over {} mm", r.over_mm);
                assert!((0..10).all(|k| t[k] > p.tolerance_um[k]), "Table 2 over {} mm", r.over_mm);
            }
        }
        assert_eq!((d.cells(DinTable::UpperAllowance).count(), d.cells(DinTable::Tolerance).count()), (121, 110));
        let t = parse_iso286("standards/iso286.toml", ISO286_TOML).unwrap();
        assert_eq!(&t, iso286());
        assert_eq!((t.first_grade, t.rows.len(), t.rows[20].up_to_mm), (5, 21, 3150.0));
        for r in t.rows.iter() {
            assert_eq!(r.it_um.len(), 7);
            assert!(r.it_um.windows(2).all(|w| w[0] < w[1]));
        }
        for c in 0..7 {
            assert!(t.rows.windows(2).all(|w| w[0].it_um[c] <= w[1].it_um[c]));
        }
    }

    /// Three rows of DIN 3967:1978 (up to 10, 10 to 50, 50 to 125 mm), series cd and h, classes
    /// 25 and 27, with the cells of the standard's designation example (clause 3.4: 27cd at
    /// d = 100 mm gives A_sne = −70 µm, A_sni = −170 µm, so T_sn = 100 µm) as checked entries.
    /// Table 1: cd −40, −54, −70 µm, h 0; Table 2: class 25 20, 30, 40 µm, class 27 50, 80, 100 µm.
    const SMALL: &str = r#"source = "DIN 3967:1978 Tables 1 and 2, three ranges"
series = ["cd", "h"]
classes = [25, 27]
table_1_source = "DIN 3967:1978 Table 1"
table_2_source = "DIN 3967:1978 Table 2"

[[rows]]
over_mm = 0.0
up_to_mm = 10.0
upper_allowance_um = [-40.0, 0.0]
tolerance_um = [20.0, 50.0]

[[rows]]
over_mm = 10.0
up_to_mm = 50.0
upper_allowance_um = [-54.0, 0.0]
tolerance_um = [30.0, 80.0]

[[rows]]
over_mm = 50.0
up_to_mm = 125.0
upper_allowance_um = [-70.0, 0.0]
tolerance_um = [40.0, 100.0]

[[checked]]
table = "upper_allowance"
key = "cd"
over_mm = 50.0
up_to_mm = 125.0
value_um = -70.0
source = "DIN 3967:1978 clause 3.4: 27cd at d = 100 mm, A_sne = -70 µm"

[[checked]]
table = "tolerance"
key = "27"
over_mm = 50.0
up_to_mm = 125.0
value_um = 100.0
source = "DIN 3967:1978 clause 3.4: 27cd at d = 100 mm, A_sni = -170 µm"
"#;

    /// SMALL with `from` replaced by `to` (once; the text must hold it).
    fn small(from: &str, to: &str) -> String {
        assert!(SMALL.contains(from), "{from}");
        SMALL.replacen(from, to, 1)
    }

    fn refused(text: &str) -> String {
        parse_din3967(PATH, text).unwrap_err().to_string()
    }

    #[test]
    fn a_small_table_with_the_standards_example_is_accepted() {
        let t = parse_din3967(PATH, SMALL).unwrap();
        let (cd, h, c27) = (t.series_index("cd").unwrap(), t.series_index("h").unwrap(), t.class_index(27).unwrap());
        let upper = t.cell(DinTable::UpperAllowance, cd, 100.0).unwrap();
        let tol = t.cell(DinTable::Tolerance, c27, 100.0).unwrap();
        // 27cd at d = 100 mm: A_sne = −70 µm, A_sni = A_sne − T_sn = −70 − 100 = −170 µm.
        assert_eq!((upper.value_um, upper.value_um - tol.value_um), (-70.0, -170.0));
        assert!(upper.source.contains("clause 3.4") && tol.source.contains("clause 3.4"));
        // 50 mm belongs to "over 10 up to 50" (cd: −54 µm), from the table's own source.
        let at_50 = t.cell(DinTable::UpperAllowance, cd, 50.0).unwrap();
        assert_eq!((at_50.value_um, at_50.source), (-54.0, "DIN 3967:1978 Table 1"));
        assert_eq!(t.cell(DinTable::UpperAllowance, h, 5.0).unwrap().value_um, 0.0);
        assert_eq!(t.cell(DinTable::UpperAllowance, cd, 125.001), None);
        assert_eq!(t.class_index(26), None);
    }

    #[test]
    fn a_row_with_too_few_or_too_many_values_is_refused() {
        let short = small("tolerance_um = [40.0, 100.0]", "tolerance_um = [40.0]");
        assert_eq!(
            refused(&short),
            "standards/din3967.toml: rows[2].tolerance_um: the row over 50 up to 125 mm holds 1 values; 2 needed, one per class"
        );
        let long = small("upper_allowance_um = [-54.0, 0.0]", "upper_allowance_um = [-54.0, 0.0, 0.0]");
        assert_eq!(
            refused(&long),
            "standards/din3967.toml: rows[1].upper_allowance_um: the row over 10 up to 50 mm holds 3 values; 2 needed, one per series"
        );
    }

    #[test]
    fn an_unknown_table_is_refused_with_the_allowed_ones() {
        let e = refused(&small("table = \"tolerance\"", "table = \"tolerances\""));
        assert!(e.starts_with("standards/din3967.toml: TOML parse error at line 34, column 9"), "{e}");
        assert!(e.ends_with("unknown variant `tolerances`, expected `upper_allowance` or `tolerance`"), "{e}");
    }

    #[test]
    fn a_cell_named_by_two_checked_entries_is_refused() {
        let again = "\n[[checked]]\ntable = \"upper_allowance\"\nkey = \"cd\"\nover_mm = 50.0\nup_to_mm = 125.0\n\
                     value_um = -70.0\nsource = \"a second reading\"\n";
        assert_eq!(
            refused(&format!("{SMALL}{again}")),
            "standards/din3967.toml: checked[2]: names upper_allowance cd over 50 up to 125 mm, as checked[0] does; one entry per cell"
        );
    }

    #[test]
    fn a_checked_value_the_table_does_not_hold_is_refused() {
        // The source prints −70 µm; a table cell of −75 µm is a transcription slip.
        let slip = small("upper_allowance_um = [-70.0, 0.0]", "upper_allowance_um = [-75.0, 0.0]");
        assert_eq!(
            refused(&slip),
            "standards/din3967.toml: checked[0].value_um = -70: the table's cell upper_allowance cd over 50 up to 125 mm (rows[2].upper_allowance_um) holds -75 µm, not the value its source prints; correct whichever differs from the source"
        );
        let stray = small("key = \"27\"", "key = \"26\"");
        assert_eq!(
            refused(&stray),
            "standards/din3967.toml: checked[1].key = \"26\": 26 is not among the classes of the table (25, 27)"
        );
        let no_row = small(
            "over_mm = 50.0\nup_to_mm = 125.0\nvalue_um = 100.0",
            "over_mm = 50.0\nup_to_mm = 100.0\nvalue_um = 100.0",
        );
        assert_eq!(
            refused(&no_row),
            "standards/din3967.toml: checked[1].over_mm: no row runs over 50 up to 100 mm; name a row's range exactly"
        );
    }

    #[test]
    fn an_unknown_field_is_refused_at_every_level() {
        for (from, to, field) in [
            ("classes = [25, 27]", "classes = [25, 27]\ntable_3_source = \"x\"", "table_3_source"),
            ("up_to_mm = 10.0", "up_to_mm = 10.0\nup_to_in = 0.39", "up_to_in"),
            ("value_um = 100.0", "value_um = 100.0\nvalue_mm = 0.1", "value_mm"),
        ] {
            let e = refused(&small(from, to));
            assert!(e.starts_with("standards/din3967.toml: TOML parse error at line"), "{e}");
            assert!(e.contains(&format!("unknown field `{field}`, expected")), "{e}");
        }
    }

    #[test]
    fn rows_out_of_order_overlapping_or_with_a_gap_are_refused() {
        let gap = small("over_mm = 10.0\nup_to_mm = 50.0", "over_mm = 12.0\nup_to_mm = 50.0");
        assert_eq!(
            refused(&gap),
            "standards/din3967.toml: rows[1].over_mm = 12: the row over 12 up to 50 mm leaves a gap after rows[0], which ends at 10 mm; rows go by increasing diameter, each from where the one before it ends"
        );
        let overlap = small("over_mm = 50.0\nup_to_mm = 125.0\nupper", "over_mm = 40.0\nup_to_mm = 125.0\nupper");
        let e = refused(&overlap);
        assert!(e.starts_with("standards/din3967.toml: rows[2].over_mm = 40: the row over 40 up to 125 mm overlaps rows[1] (over 10 up to 50 mm); rows go by"), "{e}");
        // The checked entries name 50 to 125 mm, which is no longer a row: both problems at once.
        assert_eq!(e.lines().count(), 3, "{e}");
        let order = small("over_mm = 50.0\nup_to_mm = 125.0\nupper", "over_mm = 5.0\nup_to_mm = 125.0\nupper");
        assert!(
            refused(&order)
                .contains("rows[2].over_mm = 5: the row over 5 up to 125 mm is out of order: rows[1] starts at 10 mm")
        );
        let start = small("over_mm = 0.0", "over_mm = 1.0");
        assert_eq!(
            refused(&start),
            "standards/din3967.toml: rows[0].over_mm = 1: the row over 1 up to 10 mm: the first row starts at 0 mm"
        );
        let reversed = small("up_to_mm = 10.0", "up_to_mm = -10.0");
        assert!(refused(&reversed).starts_with(
            "standards/din3967.toml: rows[0].up_to_mm = -10: the row over 0 up to -10 mm: a range is finite, from 0 mm or more, and ends above its start"
        ));
        // A start that is not a finite diameter is named by its own key and value.
        let bad_start = small("over_mm = 0.0", "over_mm = nan");
        assert!(
            refused(&bad_start).starts_with(
                "standards/din3967.toml: rows[0].over_mm = NaN: the row over NaN up to 10 mm: a range is finite, from 0 mm or more, and ends above its start"
            ),
            "{}",
            refused(&bad_start)
        );
    }

    #[test]
    fn a_value_not_finite_or_of_the_wrong_sign_is_refused() {
        let cases = [
            (
                "[-40.0, 0.0]",
                "[nan, 0.0]",
                "rows[0].upper_allowance_um[0] = NaN: the row over 0 up to 10 mm, series cd: allowed a finite number",
            ),
            (
                "[-40.0, 0.0]",
                "[5.0, 0.0]",
                "rows[0].upper_allowance_um[0] = 5: the row over 0 up to 10 mm, series cd: allowed A_sne < 0 µm: every series but h thins the tooth",
            ),
            (
                "[-54.0, 0.0]",
                "[-54.0, -1.0]",
                "rows[1].upper_allowance_um[1] = -1: the row over 10 up to 50 mm, series h: allowed A_sne = 0 µm: series h is the zero line",
            ),
            (
                "[30.0, 80.0]",
                "[0.0, 80.0]",
                "rows[1].tolerance_um[0] = 0: the row over 10 up to 50 mm, class 25: allowed T_sn > 0 µm",
            ),
            (
                "[30.0, 80.0]",
                "[30.0, inf]",
                "rows[1].tolerance_um[1] = inf: the row over 10 up to 50 mm, class 27: allowed a finite number",
            ),
        ];
        for (from, to, want) in cases {
            assert_eq!(refused(&small(from, to)), format!("{PATH}: {want}"));
        }
    }

    #[test]
    fn the_iso_286_reader_is_as_strict() {
        let head = "source = \"ISO 286-1:2010 Table 1\"\nfirst_grade = 5\nrows = [\n";
        let row_3 = "{ over_mm = 0.0, up_to_mm = 3.0, it_um = [4.0, 6.0, 10.0, 14.0, 25.0, 40.0, 60.0] },\n";
        let row_6 = "{ over_mm = 3.0, up_to_mm = 6.0, it_um = [5.0, 8.0, 12.0, 18.0, 30.0, 48.0, 75.0] },\n";
        let ok = format!("{head}{row_3}{row_6}]\n");
        let t = parse_iso286("standards/iso286.toml", &ok).unwrap();
        // ISO 286-1:2010 Table 1, over 3 up to 6 mm: IT6 = 8 µm.
        assert_eq!(t.rows[1].it_um[1], 8.0);
        let e =
            parse_iso286("standards/iso286.toml", &ok.replace("first_grade = 5", "first_grade = 5\nlast_grade = 11"));
        assert!(e.unwrap_err().to_string().contains("unknown field `last_grade`"));
        let e = parse_iso286("standards/iso286.toml", &ok.replace("75.0] }", "75.0], it_mm = [] }"));
        assert!(e.unwrap_err().to_string().contains("unknown field `it_mm`"));
        let short = ok.replace(", 48.0, 75.0]", ", 48.0]");
        assert_eq!(
            parse_iso286("standards/iso286.toml", &short).unwrap_err().to_string(),
            "standards/iso286.toml: rows[1].it_um: the row over 3 up to 6 mm holds 6 values; 7 needed, one per grade IT5 to IT11"
        );
        let gap = ok.replace("over_mm = 3.0", "over_mm = 4.0");
        assert!(
            parse_iso286("standards/iso286.toml", &gap).unwrap_err().to_string().contains(
                "rows[1].over_mm = 4: the row over 4 up to 6 mm leaves a gap after rows[0], which ends at 3 mm"
            )
        );
        let grade = ok.replace("first_grade = 5", "first_grade = 6");
        assert!(
            parse_iso286("standards/iso286.toml", &grade)
                .unwrap_err()
                .to_string()
                .contains("first_grade = 6: the centre distance fields js5 to js11 need the grades from 5: at most 5")
        );
    }
}
