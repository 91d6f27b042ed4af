//! Reads the fit tables `standards/din3967.toml` and `standards/iso286.toml` with the library's
//! own strict reader (`src/standards/fit_tables.rs`, every row and `[[checked]]` check) and
//! writes them as Rust constants into `$OUT_DIR/fit_tables.rs`, which `standards::fits`
//! includes. A broken bundled table stops the build with its file and every problem; the
//! program never parses these tables (their toml parse was 1.3 M of the 4.1 M instructions of
//! `check designs/kisssoft-helical-pair-24-95.toml`). `standards::fits`' tests parse the same
//! files again and compare them with the constants.

#[allow(dead_code)]
#[path = "src/standards/fit_tables.rs"]
mod fit_tables;
// The other bundled tables' readers, run here on the same embedded text the program parses at
// run time: a broken table stops the build instead of reading as empty.
#[allow(dead_code)]
#[path = "src/standards/catalogues.rs"]
mod catalogues;
#[allow(dead_code)]
#[path = "src/standards/friction_materials.rs"]
mod friction_materials;
#[allow(dead_code)]
#[path = "src/standards/gear_materials.rs"]
mod gear_materials;
#[allow(dead_code)]
#[path = "src/standards/tables.rs"]
mod tables;

use std::fmt::Write as _;

use fit_tables::{Din3967, DinTable, Iso286};

const DIN3967: &str = "standards/din3967.toml";
const ISO286: &str = "standards/iso286.toml";

fn main() {
    for path in [DIN3967, ISO286, "standards", "src/standards"] {
        println!("cargo::rerun-if-changed={path}");
    }
    let others = other_tables();
    let read = |path: &str| {
        std::fs::read_to_string(path).unwrap_or_else(|e| {
            eprintln!("{path}: cannot read the bundled table: {e}");
            std::process::exit(1)
        })
    };
    let din = fit_tables::parse_din3967(DIN3967, &read(DIN3967));
    let iso = fit_tables::parse_iso286(ISO286, &read(ISO286));
    let (din, iso) = match (din, iso) {
        (Ok(din), Ok(iso)) => (din, iso),
        (din, iso) => {
            for e in [din.err().map(|e| e.to_string()), iso.err().map(|e| e.to_string())].into_iter().flatten() {
                eprintln!("{e}");
            }
            for e in others {
                eprintln!("{e}");
            }
            std::process::exit(1)
        }
    };
    if !others.is_empty() {
        for e in others {
            eprintln!("{e}");
        }
        std::process::exit(1)
    }
    let mut out = String::from("// Written by build.rs from standards/din3967.toml and standards/iso286.toml.\n");
    din3967(&mut out, &din);
    iso286(&mut out, &iso);
    let Some(dir) = std::env::var_os("OUT_DIR") else {
        eprintln!("build.rs: cargo sets no OUT_DIR");
        std::process::exit(1)
    };
    let target = std::path::Path::new(&dir).join("fit_tables.rs");
    if let Err(e) = std::fs::write(&target, out) {
        eprintln!("{}: cannot write the fit tables: {e}", target.display());
        std::process::exit(1)
    }
}

/// Every other bundled table read with the reader the program uses: the problems, each with its
/// file.
fn other_tables() -> Vec<String> {
    let mut out = Vec::new();
    let mut keep = |r: Result<(), String>| out.extend(r.err());
    keep(
        tables::parse_module_series("standards/module_series.toml", tables::MODULE_SERIES_TOML)
            .map(drop)
            .map_err(|e| e.to_string()),
    );
    keep(
        tables::parse_tooth_form("standards/tooth_form_factor.toml", tables::TOOTH_FORM_TOML)
            .map(drop)
            .map_err(|e| e.to_string()),
    );
    keep(
        tables::parse_fuzzy_pid("standards/fuzzy_pid.toml", tables::FUZZY_PID_TOML)
            .map(drop)
            .map_err(|e| e.to_string()),
    );
    keep(
        tables::parse_preferred_numbers("standards/preferred_numbers.toml", tables::PREFERRED_NUMBERS_TOML)
            .map(drop)
            .map_err(|e| e.to_string()),
    );
    keep(
        friction_materials::parse("standards/friction_materials.toml", friction_materials::FRICTION_TOML)
            .map(drop)
            .map_err(|e| e.to_string()),
    );
    keep(
        gear_materials::parse(gear_materials::MATERIALS_TOML)
            .map(drop)
            .map_err(|e| format!("standards/materials.toml: {e}")),
    );
    for (path, text) in [
        ("standards/catalogues/em_clutches_generic.toml", catalogues::CLUTCH_CATALOGUE_TOML),
        ("standards/catalogues/em_brakes_generic.toml", catalogues::BRAKE_CATALOGUE_TOML),
    ] {
        keep(catalogues::parse_catalogue(text).map(drop).map_err(|e| format!("{path}: {e}")));
    }
    out
}

/// `Cow::Borrowed("…")`: `{:?}` writes a valid Rust string literal.
fn text(s: &str) -> String {
    format!("Cow::Borrowed({s:?})")
}

/// `Cow::Borrowed(&[…])` of numbers: `{:?}` of an f64 is the shortest text that reads back to
/// the same value, with a decimal point, so a valid f64 literal.
fn numbers<T: std::fmt::Debug>(v: &[T]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("Cow::Borrowed(&[{}])", items.join(", "))
}

fn din3967(out: &mut String, t: &Din3967) {
    let series: Vec<String> = t.series.iter().map(|s| text(s)).collect();
    let _ = writeln!(out, "static DIN3967: Din3967 = Din3967 {{");
    let _ = writeln!(out, "    source: {},", text(&t.source));
    let _ = writeln!(out, "    series: Cow::Borrowed(&[{}]),", series.join(", "));
    let _ = writeln!(out, "    classes: {},", numbers(&t.classes));
    let _ = writeln!(out, "    table_1_source: {},", text(&t.table_1_source));
    let _ = writeln!(out, "    table_2_source: {},", text(&t.table_2_source));
    let _ = writeln!(out, "    rows: Cow::Borrowed(&[");
    for r in t.rows.iter() {
        let _ = writeln!(
            out,
            "        Din3967Row {{ over_mm: {:?}, up_to_mm: {:?}, upper_allowance_um: {}, tolerance_um: {} }},",
            r.over_mm,
            r.up_to_mm,
            numbers(&r.upper_allowance_um),
            numbers(&r.tolerance_um)
        );
    }
    let _ = writeln!(out, "    ]),");
    let _ = writeln!(out, "    checked: Cow::Borrowed(&[");
    for c in t.checked.iter() {
        let table = match c.table {
            DinTable::UpperAllowance => "DinTable::UpperAllowance",
            DinTable::Tolerance => "DinTable::Tolerance",
        };
        let _ = writeln!(
            out,
            "        Din3967Checked {{ table: {table}, key: {}, over_mm: {:?}, up_to_mm: {:?}, value_um: {:?}, source: {} }},",
            text(&c.key),
            c.over_mm,
            c.up_to_mm,
            c.value_um,
            text(&c.source)
        );
    }
    let _ = writeln!(out, "    ]),");
    let _ = writeln!(out, "}};");
}

fn iso286(out: &mut String, t: &Iso286) {
    let _ = writeln!(out, "static ISO286: Iso286 = Iso286 {{");
    let _ = writeln!(out, "    source: {},", text(&t.source));
    let _ = writeln!(out, "    first_grade: {},", t.first_grade);
    let _ = writeln!(out, "    rows: Cow::Borrowed(&[");
    for r in t.rows.iter() {
        let _ = writeln!(
            out,
            "        ItRow {{ over_mm: {:?}, up_to_mm: {:?}, it_um: {} }},",
            r.over_mm,
            r.up_to_mm,
            numbers(&r.it_um)
        );
    }
    let _ = writeln!(out, "    ]),");
    let _ = writeln!(out, "}};");
}
