//! The format-neutral report document: built once from a design kind's result, rendered by each
//! [`super::Exporter`] (terminal, Markdown, HTML, CSV). The document holds text and tables with
//! unit headers, not formatted output: no exporter parses another's text.
//!
//! A [`Document`] has a title block (design name, file), the checks behind the verdict, the
//! notes ranked by severity, the result [`Section`]s in pipeline order (each a list of
//! [`Block`]s: tables, paragraphs, list items, figures), the design file as written with its
//! defaulted keys, and the machine-readable [`DataTable`]s of the CSV folder.

/// How a column's cells line up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// Text columns.
    Left,
    /// Number columns.
    Right,
}

/// A table: a header whose units stand in brackets (`σ_H [MPa]`), rows of cells as text, the
/// alignment of each column, and an optional caption that says what the table is and which
/// standard or equation it follows.
#[derive(Debug, Clone, Default)]
pub struct Table {
    /// What the table shows, with its source.
    pub caption: Option<String>,
    /// One header cell per column.
    pub header: Vec<String>,
    /// The rows; each as long as the header.
    pub rows: Vec<Vec<String>>,
    /// One alignment per column.
    pub align: Vec<Align>,
    /// The cells that hold a verdict, as (row, column, pass): an exporter styles a cell as
    /// passing or failing from this alone, never from its text (a load case named `FAIL` is a
    /// name, not a verdict).
    pub verdicts: Vec<(usize, usize, bool)>,
}

impl Table {
    /// A table with these column headers, every column left-aligned.
    pub fn new<S: AsRef<str>>(header: &[S]) -> Self {
        Table {
            caption: None,
            header: header.iter().map(|h| h.as_ref().to_string()).collect(),
            rows: Vec::new(),
            align: vec![Align::Left; header.len()],
            verdicts: Vec::new(),
        }
    }

    /// Marks the cell in column `col` of the last row added as a verdict (`pass` or not).
    pub(crate) fn verdict_cell(&mut self, col: usize, pass: bool) -> &mut Self {
        if let Some(row) = self.rows.len().checked_sub(1) {
            self.verdicts.push((row, col, pass));
        }
        self
    }

    /// Adds a row whose last cell is the verdict `pass`/`FAIL` of `pass`.
    pub(crate) fn add_row_with_verdict(&mut self, mut row: Vec<String>, pass: bool) -> &mut Self {
        row.push(super::format::pass_fail(pass).into());
        let col = row.len() - 1;
        self.add_row(row).verdict_cell(col, pass)
    }

    /// The verdict a cell holds: `Some(pass)` for a verdict cell, `None` for any other.
    pub fn verdict(&self, row: usize, col: usize) -> Option<bool> {
        self.verdicts.iter().find(|(r, c, _)| *r == row && *c == col).map(|v| v.2)
    }

    /// Adds a row (cells beyond the header are kept; missing ones render empty).
    pub(crate) fn add_row(&mut self, row: Vec<String>) -> &mut Self {
        self.rows.push(row);
        self
    }

    /// Right-aligns every column from `from` on.
    pub(crate) fn right_from(&mut self, from: usize) -> &mut Self {
        for a in self.align.iter_mut().skip(from) {
            *a = Align::Right;
        }
        self
    }

    /// Sets one column's alignment.
    pub(crate) fn align(&mut self, col: usize, a: Align) -> &mut Self {
        if let Some(x) = self.align.get_mut(col) {
            *x = a;
        }
        self
    }

    /// The table with a caption.
    pub(crate) fn captioned(mut self, caption: impl Into<String>) -> Self {
        self.caption = Some(caption.into());
        self
    }

    /// The number of columns.
    pub(crate) fn column_count(&self) -> usize {
        self.header.len()
    }
}

/// A figure: inline SVG (or a few figures' HTML) and its caption. Only the HTML report shows
/// figures; the other exporters skip them.
#[derive(Debug, Clone)]
pub struct Figure {
    /// The element id (`figure-stage`), empty when `markup` carries its own figures.
    pub id: String,
    /// The SVG (or, with an empty id, complete `<figure>` elements).
    pub markup: String,
    /// The caption (plain text).
    pub caption: String,
}

/// A piece of inline text: plain, or code (a file name, a key).
#[derive(Debug, Clone)]
pub enum Span {
    /// Plain text.
    Text(String),
    /// A file name, a TOML key: shown as code.
    Code(String),
}

/// One block of a section.
#[derive(Debug, Clone)]
pub enum Block {
    /// A table.
    Table(Table),
    /// A paragraph that stands apart (a blank line before it on a terminal).
    Para(String),
    /// A line that follows the previous block directly.
    Line(String),
    /// The verdict line (`verdict: PASS (2 checks)`), a paragraph, and whether every check
    /// passes, which an exporter styles from (never from the text).
    Verdict(bool, String),
    /// A list item.
    Item(String),
    /// A note as a list item: its text as shown (a warning or an error prefixed with its
    /// severity), and the severity, which an exporter styles from (never from the text).
    Note(Severity, String),
    /// A line indented under the previous list item.
    SubItem(String),
    /// A paragraph of mixed plain text and code.
    Rich(Vec<Span>),
    /// A list item that is code (a defaulted key).
    CodeItem(String),
    /// A block of preformatted text (the design file).
    Code(String),
    /// A figure.
    Figure(Figure),
}

/// The id of a report section: the name `check --detail` takes and the HTML anchor
/// `section-<id>` (`summary`, `loads`, `ratings`, `notes`, ...).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SectionId {
    /// `summary`.
    Summary,
    /// `loads`.
    Loads,
    /// `coupling`.
    Coupling,
    /// `motor`.
    Motor,
    /// `torques`.
    Torques,
    /// `gears`.
    Gears,
    /// `ratings`.
    Ratings,
    /// `drawings`.
    Drawings,
    /// `scuffing`.
    Scuffing,
    /// `efficiency`.
    Efficiency,
    /// `clutches`.
    Clutches,
    /// `life`.
    Life,
    /// `simulation`.
    Simulation,
    /// `checks`.
    Checks,
    /// `notes`.
    Notes,
}

impl SectionId {
    /// The sections `check --detail` may name, in the order a drivetrain's report lists them:
    /// every one but the summary, which `check` always shows first.
    pub const DETAIL: [SectionId; 14] = [
        SectionId::Loads,
        SectionId::Coupling,
        SectionId::Motor,
        SectionId::Torques,
        SectionId::Gears,
        SectionId::Ratings,
        SectionId::Drawings,
        SectionId::Scuffing,
        SectionId::Efficiency,
        SectionId::Clutches,
        SectionId::Life,
        SectionId::Simulation,
        SectionId::Notes,
        SectionId::Checks,
    ];

    /// The name: `summary`, `loads`, `coupling`, ...
    pub fn as_str(self) -> &'static str {
        match self {
            SectionId::Summary => "summary",
            SectionId::Loads => "loads",
            SectionId::Coupling => "coupling",
            SectionId::Motor => "motor",
            SectionId::Torques => "torques",
            SectionId::Gears => "gears",
            SectionId::Ratings => "ratings",
            SectionId::Drawings => "drawings",
            SectionId::Scuffing => "scuffing",
            SectionId::Efficiency => "efficiency",
            SectionId::Clutches => "clutches",
            SectionId::Life => "life",
            SectionId::Simulation => "simulation",
            SectionId::Checks => "checks",
            SectionId::Notes => "notes",
        }
    }
}

impl fmt::Display for SectionId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A part of the report: one stage of the pipeline (loads, gears, ratings, devices, life, ...).
#[derive(Debug, Clone)]
pub struct Section {
    /// A short name, used by `check --detail` (`loads`, `ratings`, `clutches`).
    pub id: SectionId,
    /// The heading; empty when the section runs on from the one before.
    pub title: String,
    /// Its content in order.
    pub blocks: Vec<Block>,
}

impl Section {
    /// An empty section.
    pub fn new(id: SectionId, title: impl Into<String>) -> Self {
        Section { id, title: title.into(), blocks: Vec::new() }
    }

    /// Adds a block.
    pub fn push(&mut self, b: Block) -> &mut Self {
        self.blocks.push(b);
        self
    }

    /// Adds a table.
    pub fn table(&mut self, t: Table) -> &mut Self {
        self.push(Block::Table(t))
    }

    /// Adds the blocks of another builder.
    pub fn extend(&mut self, blocks: Vec<Block>) -> &mut Self {
        self.blocks.extend(blocks);
        self
    }
}

/// A note of the result with its severity (and clause): the pipeline's own type.
pub use crate::check::{Note, Severity};

/// A machine-readable table: one CSV file, the header naming each column with its unit
/// (`motor_torque_nm`), cells as full-precision text.
#[derive(Debug, Clone)]
pub struct DataTable {
    /// The file name in the CSV folder (`load_cases.csv`).
    pub file: String,
    /// The column names.
    pub header: Vec<String>,
    /// The rows.
    pub rows: Vec<Vec<String>>,
}

impl DataTable {
    /// An empty data table with its file name and columns.
    pub fn new<S: AsRef<str>>(file: &str, header: &[S]) -> Self {
        DataTable { file: file.into(), header: header.iter().map(|h| h.as_ref().to_string()).collect(), rows: vec![] }
    }

    /// Adds a row.
    pub(crate) fn add_row(&mut self, row: Vec<String>) {
        self.rows.push(row);
    }
}

/// The design kinds a document is built from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// The steering drivetrain of the paper.
    Drivetrain,
    /// A gear pair.
    GearPair,
    /// A planetary stage.
    PlanetaryStage,
    /// A stand-alone clutch or brake.
    Device,
}

/// The report of one design, format-neutral.
#[derive(Debug, Clone)]
pub struct Document {
    /// The design kind.
    pub kind: Kind,
    /// The design's name.
    pub title: String,
    /// The design file as the user named it.
    pub file: String,
    /// One line naming the methods and standards of the results.
    pub methods: String,
    /// Every check of the verdict.
    pub checks: Vec<crate::Check>,
    /// The notes, ranked by severity (errors first), each kind's order kept within a rank.
    pub notes: Vec<Note>,
    /// The summary the report opens with (verdict, governing safeties, device margins,
    /// failing checks, warnings).
    pub summary: Option<Section>,
    /// The result sections in pipeline order.
    pub sections: Vec<Section>,
    /// The design file as written, when the document is a report of a file.
    pub design_text: Option<String>,
    /// The input tables read from the design file as written.
    pub inputs: Vec<Table>,
    /// The report's date, as the user gave it (none: the report carries no date, so that it
    /// is byte-identical on every run).
    pub date: Option<String>,
    /// The keys that took their documented defaults (`key = value`).
    pub defaulted: Vec<String>,
    /// The CSV folder's tables.
    pub data: Vec<DataTable>,
}

impl Document {
    /// Whether every check passes.
    pub fn pass(&self) -> bool {
        self.checks.iter().all(|c| c.pass)
    }

    /// The number of failing checks.
    pub fn failed(&self) -> usize {
        self.checks.iter().filter(|c| !c.pass).count()
    }

    /// The verdict line: `verdict: PASS (70 checks)` or `verdict: FAIL (8 of 70 checks fail)`.
    pub fn verdict(&self) -> String {
        let failed = self.failed();
        if failed == 0 {
            format!("verdict: PASS ({} checks)", self.checks.len())
        } else {
            format!("verdict: FAIL ({failed} of {} checks fail)", self.checks.len())
        }
    }

    /// The verdict line as a block: its text and whether every check passes.
    pub fn verdict_block(&self) -> Block {
        Block::Verdict(self.pass(), self.verdict())
    }

    /// The document with the design file as written (for the Markdown and HTML reports).
    pub fn with_design_text(mut self, text: &str) -> Self {
        self.design_text = Some(text.to_string());
        self.inputs = super::inputs::tables(text);
        self
    }

    /// The document with the report's date (as the user gave it).
    pub fn with_date(mut self, date: Option<&str>) -> Self {
        self.date = date.map(str::to_string);
        self
    }

    /// The design kind's name as the design file gives it.
    pub(crate) fn kind_name(&self) -> &'static str {
        match self.kind {
            Kind::Drivetrain => "drivetrain",
            Kind::GearPair => "gear_pair",
            Kind::PlanetaryStage => "planetary_stage",
            Kind::Device => "clutch or brake",
        }
    }

    /// The section with this id.
    pub fn section(&self, id: &str) -> Option<&Section> {
        self.sections.iter().find(|s| s.id.as_str() == id)
    }

    /// Sorts the notes by severity, keeping each rank's order (a stable sort).
    pub fn rank_notes(&mut self) {
        self.notes.sort_by_key(|n| n.severity);
    }
}

/// The notes as list items, most severe first (a stable sort: each rank keeps its order), a
/// warning or an error prefixed with its severity and followed by its clause.
pub(crate) fn note_items(notes: &[Note]) -> Vec<Block> {
    let mut ranked: Vec<&Note> = notes.iter().collect();
    ranked.sort_by_key(|n| n.severity);
    ranked
        .into_iter()
        .map(|n| match n.severity {
            Severity::Info => Block::Note(Severity::Info, n.text.to_string()),
            s => Block::Note(
                s,
                match &n.clause {
                    Some(c) => format!("{}: {} ({c})", s.as_str(), n.text),
                    None => format!("{}: {}", s.as_str(), n.text),
                },
            ),
        })
        .collect()
}

/// Notes without a severity of their own: information.
pub(crate) fn info_notes<S: ToString>(notes: &[S]) -> Vec<Note> {
    notes.iter().map(|n| Note::info(n.to_string())).collect()
}

use std::fmt;

use super::summary;
use crate::ids::{RatedGear, RatedMesh};

/// The drivetrain's methods line.
pub const DRIVETRAIN_METHODS: &str = "Methods: the paper's Eqs. (1)–(7) for the load cases; Table 5 and Fig. 9 for the coupling; ISO 21771:2007 for the geometry; the paper's Eq. (8) for the module; ISO 6336-1/-2/-3:2006 method B for the rating (every factor below names its symbol); section 3.4 and textbook plate-clutch relations for the devices.";

fn base(kind: Kind, title: &str, file: &str, methods: &str, checks: &[crate::Check]) -> Document {
    Document {
        kind,
        title: title.to_string(),
        file: file.to_string(),
        methods: methods.to_string(),
        checks: checks.to_vec(),
        notes: Vec::new(),
        summary: None,
        sections: Vec::new(),
        design_text: None,
        inputs: Vec::new(),
        date: None,
        defaulted: Vec::new(),
        data: Vec::new(),
    }
}

/// The document of `loads`: the load cases, the coupling, the steering motor, the device
/// torques and the notes (no checks).
pub(crate) fn drivetrain_loads(a: &crate::Analysis, file: &str) -> Document {
    let mut d = base(Kind::Drivetrain, &a.design.name, file, DRIVETRAIN_METHODS, &[]);
    d.sections = super::drivetrain::load_sections(a);
    d.notes = a.notes.clone();
    d
}

/// The document of a drivetrain design (`check`, the reports).
pub fn drivetrain(a: &crate::Analysis, file: &str) -> Document {
    drivetrain_with_simulation(a, file, &[])
}

/// The document of a drivetrain design with the figures of simulated manoeuvres (`runs`).
pub fn drivetrain_with_simulation(a: &crate::Analysis, file: &str, runs: &[crate::simulate::Run]) -> Document {
    drivetrain_document(a, file, Some(runs), &|_| true)
}

/// The document of a drivetrain design for the terminal: the same sections, checks, notes and
/// summary, without the figures and the CSV data tables, which a terminal never shows (building
/// the stage drawing's SVG was most of a `check` run).
pub fn drivetrain_text(a: &crate::Analysis, file: &str) -> Document {
    drivetrain_document(a, file, None, &|_| true)
}

/// [`drivetrain_text`] for a terminal that shows only the sections `shows` accepts (`check`
/// without `--detail` shows none but the summary): every section is listed, with its id and
/// title, but only those shown hold their blocks. Only for such a terminal view: another
/// exporter would draw the others empty.
pub fn drivetrain_text_for(a: &crate::Analysis, file: &str, shows: &dyn Fn(SectionId) -> bool) -> Document {
    drivetrain_document(a, file, None, shows)
}

/// `runs`: `Some` (possibly empty) builds the figures and the data tables; `None` leaves them out.
/// `shows`: the sections whose blocks are built (the others are listed empty).
fn drivetrain_document(
    a: &crate::Analysis,
    file: &str,
    runs: Option<&[crate::simulate::Run]>,
    shows: &dyn Fn(SectionId) -> bool,
) -> Document {
    let mut d = base(Kind::Drivetrain, &a.design.name, file, DRIVETRAIN_METHODS, &a.checks);
    d.sections.extend(super::drivetrain::sections_for(a, shows));
    if let Some(runs) = runs {
        place(&mut d.sections, drivetrain_figures(a, runs));
    }
    d.sections.push(if shows(SectionId::Checks) {
        check_table_section(&a.checks)
    } else {
        Section::new(SectionId::Checks, "checks")
    });
    d.notes = a.notes.clone();
    d.defaulted = a.design.defaulted.clone();
    if runs.is_some() {
        d.data = super::drivetrain::data(a);
    }
    let gears: Vec<summary::GearSafety> =
        a.rating.as_ref().map_or(Vec::new(), |r| governing(&r.governing, r.min_safety));
    let r = &a.device_results;
    let devices = [("EM clutch 1", &r.clutch_1), ("EM clutch 2", &r.clutch_2), ("brake 1", &r.brake_1)]
        .map(|(n, x)| summary::DeviceMargin::of(n, x));
    let mut facts = vec![drivetrain_gear_set(&a.gear_stage)];
    facts.extend(a.life.as_ref().map(first_to_fail));
    d.summary = Some(summary::section(d.verdict_block(), &facts, &gears, &devices, &d.checks, &d.notes));
    d
}

fn governing(g: &[crate::rating::planetary::Governing], min: (f64, f64)) -> Vec<summary::GearSafety<'_>> {
    g.iter()
        .map(|g| summary::GearSafety {
            gear: g.gear.into(),
            mesh: g.mesh.into(),
            s_h: (g.s_h, min.0),
            s_h_case: &g.s_h_case,
            s_f: (g.s_f, min.1),
            s_f_case: &g.s_f_case,
        })
        .collect()
}

fn first_to_fail(l: &crate::duty::DutyResult) -> String {
    match &l.first_to_fail {
        Some(f) => {
            format!("first part to fail: {} after {} h over the duty", f.part, super::format::hours(Some(f.life_h)))
        }
        None => "first part to fail: none (no part is damaged by the duty)".to_string(),
    }
}

/// The drivetrain's figures, each with the id of the section it belongs in.
fn drivetrain_figures(a: &crate::Analysis, runs: &[crate::simulate::Run]) -> Vec<(SectionId, Block)> {
    use super::{phasing_svg, svg};
    let mut out = Vec::new();
    out.push((
        SectionId::Loads,
        figure(
            "figure-envelope",
            svg::envelope(a),
            "Propulsion motor envelope and every load case's operating point, both sides.",
        ),
    ));
    if let Some(g) = a.gear_stage.chosen.as_ref().and_then(|c| c.gear_set.as_ref()) {
        out.push((
            SectionId::Gears,
            match g.blocking_failure() {
                // Colliding planets or meshes without a common centre distance are not drawn as if valid.
                Some(c) => {
                    Block::Para(format!("Not drawn: the gear set fails its {} condition ({}).", c.name, c.detail))
                }
                None => figure(
                    "figure-stage",
                    svg::stage(g),
                    "The planetary stage to scale, involute teeth in mesh position.",
                ),
            },
        ));
        out.push((
            SectionId::Gears,
            figure(
                "figure-phasing",
                phasing_svg::phasing(g),
                "Planet angles and each planet's sun- and ring-mesh phase (docs/tooth-search.md).",
            ),
        ));
    }
    if a.rating.is_some() {
        out.push((
            SectionId::Ratings,
            figure(
                "figure-safety",
                svg::safety(a),
                "Safety of each gear and mesh as S/S_min on one scale; below 1.0 fails.",
            ),
        ));
    }
    let devices = svg::devices(a);
    if !devices.is_empty() {
        out.push((
            SectionId::Clutches,
            figure(
                "figure-devices",
                devices,
                "EM clutches and brake: each check's capacity or limit over its demand; below 1.0 fails.",
            ),
        ));
    }
    if let Some(l) = &a.life {
        out.extend(life_figures(l));
    }
    if !runs.is_empty() {
        out.push((
            SectionId::Simulation,
            Block::Figure(Figure {
                id: String::new(),
                markup: super::simulation_svg::figures(runs),
                caption: String::new(),
            }),
        ));
    }
    out
}

/// The life figures (damage per bin, the S–N curve with the spectrum), for the life section.
pub(crate) fn life_figures(l: &crate::duty::DutyResult) -> Vec<(SectionId, Block)> {
    vec![
        (
            SectionId::Life,
            figure(
                "figure-damage",
                super::life::damage_svg(l),
                "Damage per bin of the part with the lowest equivalent safety over the duty (ISO 6336-6:2019).",
            ),
        ),
        (
            SectionId::Life,
            figure(
                "figure-sn",
                super::life::sn_svg(l),
                "Its S–N curve with the spectrum on it, at S = 1 and at the equivalent safety (as ISO 6336-6:2019 Fig. C.1).",
            ),
        ),
    ]
}

/// Puts each figure at the end of the section it belongs in (before the notes when that
/// section does not exist yet: the simulation's figures get a section of their own).
pub fn place(sections: &mut Vec<Section>, figures: Vec<(SectionId, Block)>) {
    for (id, fig) in figures {
        match sections.iter_mut().find(|s| s.id == id) {
            Some(s) => {
                s.push(fig);
            }
            None => {
                let at = sections
                    .iter()
                    .position(|s| matches!(s.id, SectionId::Notes | SectionId::Checks))
                    .unwrap_or(sections.len());
                let mut s = Section::new(id, id.as_str());
                s.push(fig);
                sections.insert(at, s);
            }
        }
    }
}

/// The drivetrain's gear set in one line, or why there is none.
fn drivetrain_gear_set(st: &crate::gears::teeth::GearStage) -> String {
    let Some(c) = &st.chosen else { return format!("gear set: {}", st.choice) };
    let Some(g) = &c.gear_set else {
        return format!("gear set {}/{}/{}: cannot be built: {}", c.teeth.sun, c.teeth.planet, c.teeth.ring, c.reason);
    };
    format!(
        "gear set: z = {}/{}/{} (sun/planet/ring), {} planets, i = {:.4} ({:+.3} %), m_n = {} mm, β = {:.4}°, a_w = {:.3} mm",
        g.teeth.sun,
        g.teeth.planet,
        g.teeth.ring,
        g.planets,
        g.ratio,
        g.ratio_error_pct,
        g.normal_module_mm,
        g.helix_angle_deg,
        g.center_distance_mm
    )
}

/// The document of a gear-pair design.
pub fn gear_pair(a: &crate::PairAnalysis, file: &str) -> Document {
    let mut d = base(Kind::GearPair, &a.design.name, file, super::pair::METHODS, &a.checks);
    d.sections.extend(super::pair::sections(a));
    place(&mut d.sections, a.life.as_ref().map_or(Vec::new(), life_figures));
    d.notes = info_notes(&super::pair::notes(a));
    d.defaulted = a.design.defaulted.clone();
    d.data = super::pair::data(a);
    let min = a.design.min_safety;
    let gears: Vec<summary::GearSafety> = [RatedGear::Pinion, RatedGear::Wheel]
        .into_iter()
        .zip(&a.rating.gears)
        .map(|(gear, g)| summary::GearSafety {
            gear,
            mesh: RatedMesh::Pair,
            s_h: (g.s_h, min.0),
            s_h_case: "",
            s_f: (g.s_f, min.1),
            s_f_case: "",
        })
        .collect();
    let p = &a.design;
    let mut facts = vec![format!(
        "gear pair {}/{}{}, m_n = {} mm, β = {}°, b = {} mm, a_w = {:.3} mm; T1 = {} N·m at {} 1/min",
        p.pinion_teeth,
        p.wheel_teeth,
        if p.internal_wheel { " (internal wheel)" } else { "" },
        p.normal_module_mm,
        p.helix_angle_deg,
        p.face_width_mm,
        a.mesh.working_center_distance_mm,
        p.pinion_torque_nm,
        p.pinion_speed_rpm
    )];
    facts.extend(a.life.as_ref().map(first_to_fail));
    d.summary = Some(summary::section(d.verdict_block(), &facts, &gears, &[], &d.checks, &d.notes));
    d
}

/// The document of a planetary-stage design.
pub fn planetary_stage(a: &crate::StageAnalysis, file: &str) -> Document {
    let mut d = base(Kind::PlanetaryStage, &a.design.name, file, super::stage::METHODS, &a.checks);
    d.sections.extend(super::stage::sections(a));
    place(&mut d.sections, a.life.as_ref().map_or(Vec::new(), life_figures));
    d.notes = a.notes.clone();
    d.defaulted = a.design.defaulted.clone();
    d.data = super::stage::data(a);
    let min = (a.design.rating.min_safety_contact, a.design.rating.min_safety_bending);
    let gears = governing(&a.governing, min);
    let mut facts = vec![match &a.gear_set {
        Some(g) => format!(
            "gear set: z = {}/{}/{} (sun/planet/ring), {} planets, i = {:.4}, m_n = {} mm, a_w = {:.3} mm",
            g.teeth.sun, g.teeth.planet, g.teeth.ring, g.planets, g.ratio, g.normal_module_mm, g.center_distance_mm
        ),
        None => "gear set: cannot be built (--detail gears, notes)".to_string(),
    }];
    facts.extend(a.life.as_ref().map(first_to_fail));
    d.summary = Some(summary::section(d.verdict_block(), &facts, &gears, &[], &d.checks, &d.notes));
    d
}

/// The document of a stand-alone clutch or brake design.
pub fn device(a: &crate::DeviceAnalysis, file: &str) -> Document {
    let mut d = base(Kind::Device, &a.design.name, file, super::device::METHODS, &a.checks);
    d.sections.extend(super::device::sections(a));
    place(&mut d.sections, super::device::figures(a));
    d.notes = info_notes(&a.device.notes);
    d.defaulted = a.design.defaulted.clone();
    d.data = super::device::data(a);
    let devices = [summary::DeviceMargin::of(a.design.kind.as_str(), &a.device.result)];
    let facts = [format!("{} ({})", a.design.kind.as_str(), a.design.device.friction_material.name)];
    d.summary = Some(summary::section(d.verdict_block(), &facts, &[], &devices, &d.checks, &d.notes));
    d
}

/// A figure block.
pub fn figure(id: &str, markup: String, caption: &str) -> Block {
    Block::Figure(Figure { id: id.to_string(), markup, caption: caption.to_string() })
}

fn verdict_of(checks: &[crate::Check]) -> String {
    let failed = checks.iter().filter(|c| !c.pass).count();
    if failed == 0 {
        format!("verdict: PASS ({} checks)", checks.len())
    } else {
        format!("verdict: FAIL ({failed} of {} checks fail)", checks.len())
    }
}

/// The checks as a table (check, result, detail), then the verdict.
pub(crate) fn check_table_section(checks: &[crate::Check]) -> Section {
    let mut t = Table::new(&["check", "result", "detail"]);
    for c in checks {
        t.add_row(vec![c.name.clone(), super::format::pass_fail(c.pass).into(), c.detail.clone()])
            .verdict_cell(1, c.pass);
    }
    let mut s = Section::new(SectionId::Checks, "checks");
    s.table(t.captioned("checks"));
    s.push(Block::Verdict(checks.iter().all(|c| c.pass), verdict_of(checks)));
    s
}

/// The checks one a line (`name: pass (detail)`), then the verdict.
pub(crate) fn check_list_section(checks: &[crate::Check]) -> Section {
    let mut s = Section::new(SectionId::Checks, "checks");
    for c in checks {
        s.push(Block::Line(format!("{}: {} ({})", c.name, super::format::pass_fail(c.pass), c.detail)));
    }
    s.push(Block::Verdict(checks.iter().all(|c| c.pass), verdict_of(checks)));
    s
}

/// `checks.csv`: every check with its result and detail.
pub(crate) fn checks_data(checks: &[crate::Check]) -> DataTable {
    let mut t = DataTable::new("checks.csv", &["check", "pass", "detail"]);
    for c in checks {
        t.add_row(vec![c.name.clone(), c.pass.to_string(), c.detail.clone()]);
    }
    t
}

/// `notes.csv`: one note a row.
pub(crate) fn notes_data<S: ToString>(notes: &[S]) -> DataTable {
    let mut t = DataTable::new("notes.csv", &["note"]);
    for n in notes {
        t.add_row(vec![n.to_string()]);
    }
    t
}

/// `defaulted.csv`: the keys that took their defaults.
pub(crate) fn defaulted_data(keys: &[String]) -> DataTable {
    let mut t = DataTable::new("defaulted.csv", &["key_and_default"]);
    for k in keys {
        t.add_row(vec![k.clone()]);
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn notes_rank_errors_first_and_keep_their_order_within_a_rank() {
        let n = |s, t: &str| Note::new(s, t.to_string());
        let mut d = Document {
            kind: Kind::GearPair,
            title: String::new(),
            file: String::new(),
            methods: String::new(),
            checks: vec![],
            notes: vec![
                n(Severity::Info, "i1"),
                n(Severity::Warning, "w1"),
                n(Severity::Error, "e1"),
                n(Severity::Info, "i2"),
                n(Severity::Warning, "w2"),
            ],
            summary: None,
            sections: vec![],
            design_text: None,
            inputs: vec![],
            date: None,
            defaulted: vec![],
            data: vec![],
        };
        d.rank_notes();
        let order: Vec<&str> = d.notes.iter().map(|n| n.text.as_ref()).collect();
        assert_eq!(order, ["e1", "w1", "w2", "i1", "i2"]);
    }

    #[test]
    fn the_verdict_counts_failing_checks() {
        let c = |pass| crate::Check::new("x", pass, "");
        let mut d = Document {
            kind: Kind::GearPair,
            title: String::new(),
            file: String::new(),
            methods: String::new(),
            checks: vec![c(true), c(false), c(true)],
            notes: vec![],
            summary: None,
            sections: vec![],
            design_text: None,
            inputs: vec![],
            date: None,
            defaulted: vec![],
            data: vec![],
        };
        assert_eq!(d.verdict(), "verdict: FAIL (1 of 3 checks fail)");
        d.checks.remove(1);
        assert_eq!(d.verdict(), "verdict: PASS (2 checks)");
    }
}
