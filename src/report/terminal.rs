//! The terminal exporter: a summary first (verdict, governing safeties, device margins,
//! failing checks, warnings), then the detail sections asked for, as box-drawn tables
//! (comfy-table); every line within the width (100 columns by default: wide tables are split
//! into column groups that repeat the first column, long cells and texts are wrapped), colour
//! for pass, FAIL and warnings when asked. Every cell goes through [`format::terminal`]. Also the
//! listing of `coupler-design teeth`.

use comfy_table::presets::UTF8_FULL_CONDENSED;
use comfy_table::{Attribute, Cell, CellAlignment, Color, ContentArrangement};
use unicode_width::UnicodeWidthStr;

use crate::Analysis;
use crate::report::document::{self, Align, Block, Document, Section, SectionId, Severity, Table};
use crate::report::format;
use crate::report::{Exporter, Rendered};

pub use crate::format::{num, table};

/// The width every line keeps to by default, in columns.
pub const DEFAULT_WIDTH: usize = 100;

/// Which detail sections follow the summary.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Detail {
    /// None: the summary alone.
    None,
    /// Every section.
    All,
    /// These sections, shown in the document's order.
    Sections(Vec<SectionId>),
}

/// What the terminal shows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum View {
    /// Every section in order, no summary (`loads`).
    Full,
    /// The summary, then the detail sections asked for (`check`).
    Summary(Detail),
    /// The verdict line alone (`check -q`).
    Quiet,
}

impl View {
    /// Whether this view draws section `id` (the summary aside): every section for
    /// [`View::Full`] and `--detail all`, those named for `--detail NAMES`, none for the summary
    /// alone and [`View::Quiet`].
    pub fn shows(&self, id: SectionId) -> bool {
        match self {
            View::Full | View::Summary(Detail::All) => true,
            View::Summary(Detail::Sections(ids)) => ids.contains(&id),
            View::Summary(Detail::None) | View::Quiet => false,
        }
    }
}

/// Renders a document for a terminal.
#[derive(Debug, Clone)]
pub struct Terminal {
    /// What to show.
    pub view: View,
    /// Whether to colour pass, FAIL and warnings (ANSI).
    pub color: bool,
    /// The widest line, in columns.
    pub width: usize,
}

impl Default for Terminal {
    fn default() -> Self {
        Terminal { view: View::Full, color: false, width: DEFAULT_WIDTH }
    }
}

/// A `--detail` section that the document does not have.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownSection {
    /// The section asked for.
    pub section: SectionId,
    /// The sections the document has.
    pub known: Vec<&'static str>,
}

impl Terminal {
    /// The sections this document offers to `--detail`, in order.
    pub(crate) fn section_ids(doc: &Document) -> Vec<&'static str> {
        doc.sections.iter().filter(|s| !is_figures(s)).map(|s| s.id.as_str()).collect()
    }

    /// Checks that every `--detail` name is a section of `doc` (or `all`).
    pub fn check_detail(&self, doc: &Document) -> Result<(), UnknownSection> {
        if let View::Summary(Detail::Sections(names)) = &self.view {
            let known = Self::section_ids(doc);
            if let Some(bad) = names.iter().find(|n| !known.contains(&n.as_str())) {
                return Err(UnknownSection { section: *bad, known });
            }
        }
        Ok(())
    }

    fn text(&self, doc: &Document) -> String {
        let head = format!("{}\n{}\n", format::terminal(&doc.title), format::terminal(&doc.file));
        let mut out = String::new();
        match &self.view {
            View::Quiet => return format!("{}\n", self.paint_verdict(doc.pass(), &doc.verdict())),
            View::Full => {
                out.push_str(&self.wrap(&head, ""));
                for s in doc.sections.iter().filter(|s| !is_figures(s)) {
                    out.push_str(&self.section(s));
                }
            }
            View::Summary(detail) => {
                out.push_str(&self.wrap(&head, ""));
                if let Some(s) = &doc.summary {
                    out.push_str(&self.section(s));
                }
                let shown: Vec<&Section> =
                    doc.sections.iter().filter(|s| !is_figures(s)).filter(|s| self.view.shows(s.id)).collect();
                for s in &shown {
                    out.push_str(&self.section(s));
                }
                if *detail == Detail::None {
                    let ids = Self::section_ids(doc);
                    out.push_str(&self.wrap(&format!("\ndetail: --detail {} or all\n", ids.join(",")), "  "));
                }
            }
        }
        out
    }

    /// One section's blocks as terminal text.
    pub fn section(&self, s: &Section) -> String {
        let mut out = String::new();
        for b in &s.blocks {
            self.block(b, &mut out);
        }
        out
    }

    fn block(&self, b: &Block, out: &mut String) {
        let t = format::terminal;
        match b {
            Block::Table(table) => {
                if let Some(c) = &table.caption {
                    out.push('\n');
                    out.push_str(&self.wrap(&format!("{}\n", t(c)), "  "));
                } else {
                    out.push('\n');
                }
                out.push_str(&self.fit(table));
            }
            Block::Para(p) => out.push_str(&self.wrap(&format!("\n{}\n", t(p)), "  ")),
            Block::Verdict(pass, p) => {
                let text = self.wrap(&format!("{}\n", t(p)), "  ");
                out.push('\n');
                out.push_str(&self.paint_verdict(*pass, &text));
            }
            Block::Note(severity, p) => {
                let text = self.wrap(&format!("- {}\n", t(p)), "  ");
                out.push_str(&self.paint_note(*severity, &text));
            }
            Block::Line(p) => out.push_str(&self.wrap(&format!("{}\n", t(p)), "  ")),
            Block::Item(p) | Block::CodeItem(p) => out.push_str(&self.wrap(&format!("- {}\n", t(p)), "  ")),
            Block::SubItem(p) => out.push_str(&self.wrap(&format!("  {}\n", t(p)), "    ")),
            Block::Rich(spans) => {
                let text: String = spans
                    .iter()
                    .map(|s| match s {
                        document::Span::Text(x) | document::Span::Code(x) => x.as_str(),
                    })
                    .collect();
                out.push_str(&self.wrap(&format!("\n{}\n", t(&text)), "  "));
            }
            Block::Code(_) | Block::Figure(_) => {}
        }
    }

    /// Word-wraps every line of `text` longer than the width; continuation lines start with
    /// `indent`.
    fn wrap(&self, text: &str, indent: &str) -> String {
        let mut out = String::new();
        for line in text.split_inclusive('\n') {
            let (body, nl) = line.strip_suffix('\n').map_or((line, ""), |b| (b, "\n"));
            out.push_str(&wrap_line(body, self.width, indent));
            out.push_str(nl);
        }
        out
    }

    /// The table within the width: as it is when it fits; else split into groups of columns
    /// that each repeat the first column; a group still too wide (a long text column) has its
    /// cells wrapped.
    fn fit(&self, t: &Table) -> String {
        let widths: Vec<usize> = (0..t.column_count())
            .map(|c| {
                let cells = std::iter::once(&t.header[c]).chain(t.rows.iter().filter_map(|r| r.get(c)));
                cells.map(|s| format::terminal(s).width()).max().unwrap_or(0) + 3
            })
            .collect();
        // The whole table is drawn only when it fits: its width is known from the cells
        // (`drawn_width`), and a table too wide is drawn in its parts alone. (A table of no
        // columns is drawn to be measured: comfy-table gives it a frame of its own.)
        let fits = if widths.is_empty() { widest(&frame(t)) <= self.width } else { drawn_width(&widths) <= self.width };
        if fits {
            return format!("{}\n", self.frame(t));
        }
        // One wide text column beside narrow ones (checks and their figures): wrap its cells.
        let total: usize = widths.iter().sum::<usize>() + 1;
        let wide = widths.iter().copied().max().unwrap_or(0);
        if total - wide <= self.width * 6 / 10 {
            return format!("{}\n", self.wrapped(t));
        }
        // The key columns (the leading text columns, at most two: mesh and gear) repeat in
        // every group.
        let keys = t.align.iter().take(2).take_while(|a| **a == Align::Left).count().max(1);
        let key_width = widths.iter().take(keys).sum::<usize>() + 1;
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for c in keys..t.column_count() {
            let fits = groups
                .last()
                .is_some_and(|g| key_width + g.iter().map(|&i| widths[i]).sum::<usize>() + widths[c] <= self.width);
            match groups.last_mut() {
                Some(g) if fits => g.push(c),
                _ => groups.push(vec![c]),
            }
        }
        let mut out = String::new();
        let n = groups.len();
        for (k, g) in groups.iter().enumerate() {
            let mut cols: Vec<usize> = (0..keys).collect();
            cols.extend(g);
            let part = project(t, &cols);
            let text = self.frame(&part);
            let text = if widest(&text) <= self.width { text } else { self.wrapped(&part) };
            if n > 1 {
                let names: Vec<String> = g.iter().map(|&i| format::terminal(&t.header[i])).collect();
                let label = format!("({} of {n}: {})", k + 1, names.join(", "));
                out.push_str(&wrap_line(&label, self.width, "  "));
                out.push('\n');
            }
            out.push_str(&text);
            out.push('\n');
        }
        out
    }

    /// The table drawn with box characters, its verdict cells coloured when colour is on.
    fn frame(&self, t: &Table) -> String {
        painted(t, self.color).to_string()
    }

    /// A table drawn with box characters within the width, long cells wrapped, its verdict
    /// cells coloured when colour is on.
    fn wrapped(&self, t: &Table) -> String {
        let mut c = painted(t, self.color);
        c.set_content_arrangement(ContentArrangement::Dynamic).set_width(self.width as u16);
        c.to_string()
    }

    /// The verdict line, its `verdict: PASS`/`verdict: FAIL` green or bold red from `pass`
    /// when colour is on.
    fn paint_verdict(&self, pass: bool, text: &str) -> String {
        let (word, colour) = if pass { ("verdict: PASS", GREEN) } else { ("verdict: FAIL", RED) };
        match text.strip_prefix(word) {
            Some(rest) if self.color => format!("{colour}{word}{RESET}{rest}"),
            _ if self.color => format!("{colour}{text}{RESET}"),
            _ => text.to_string(),
        }
    }

    /// A note's list item (`- error: ...`), its severity coloured from `severity` when colour
    /// is on: the severity's word when the text starts with it, else the whole first line.
    fn paint_note(&self, severity: Severity, text: &str) -> String {
        let (word, colour) = match severity {
            Severity::Error => ("error:", RED),
            Severity::Warning => ("warning:", YELLOW),
            Severity::Info => return text.to_string(),
        };
        if !self.color {
            return text.to_string();
        }
        let body = text.strip_prefix("- ").unwrap_or(text);
        match body.strip_prefix(word) {
            Some(rest) => format!("- {colour}{word}{RESET}{rest}"),
            None => {
                let (first, rest) = body.split_once('\n').map_or((body, ""), |(f, r)| (f, r));
                let nl = if body.contains('\n') { "\n" } else { "" };
                format!("- {colour}{first}{RESET}{nl}{rest}")
            }
        }
    }
}

impl Exporter for Terminal {
    fn render(&self, doc: &Document) -> Rendered {
        Rendered::File(self.text(doc))
    }
}

fn is_figures(s: &Section) -> bool {
    !s.blocks.is_empty() && s.blocks.iter().all(|b| matches!(b, Block::Figure(_)))
}

const GREEN: &str = "\u{1b}[32m";
const RED: &str = "\u{1b}[1;31m";
const YELLOW: &str = "\u{1b}[33m";
const RESET: &str = "\u{1b}[0m";

/// The widest line of a text, in columns.
pub fn widest(text: &str) -> usize {
    text.lines().map(UnicodeWidthStr::width).max().unwrap_or(0)
}

/// Word-wraps one line at `width` columns; continuation lines start with `indent`. A word
/// longer than the width is cut.
///
/// The width of the line being filled is kept as a sum, each word measured once (measuring
/// the whole line again at every word was 0.4 M instructions of a `check`): words are joined
/// at a space, and no width rule of `unicode-width` reaches across one. A test holds this to
/// the measure-again version.
fn wrap_line(line: &str, width: usize, indent: &str) -> String {
    if line.width() <= width {
        return line.to_string();
    }
    let mut out = String::new();
    let mut cur = String::new();
    // cur.width(), kept as cur grows; `indent` is spaces, one column each.
    let mut cur_w = 0;
    for word in line.split(' ') {
        let word_w = word.width();
        let sep = if cur.is_empty() || cur == indent { "" } else { " " };
        if !cur.is_empty() && cur_w + sep.len() + word_w > width && cur != indent {
            out.push_str(cur.trim_end());
            out.push('\n');
            cur.clear();
            cur.push_str(indent);
            cur.push_str(word);
            cur_w = indent.width() + word_w;
        } else {
            cur.push_str(sep);
            cur.push_str(word);
            cur_w += sep.len() + word_w;
        }
        while cur_w > width {
            let cut: String = cur
                .chars()
                .scan(0, |w, c| {
                    *w += unicode_width::UnicodeWidthChar::width(c).unwrap_or(0);
                    (*w <= width).then_some(c)
                })
                .collect();
            let rest = cur[cut.len()..].to_string();
            out.push_str(&cut);
            out.push('\n');
            cur = format!("{indent}{rest}");
            cur_w = cur.width();
        }
    }
    out.push_str(cur.trim_end());
    out
}

/// The columns `cols` of a table (the caption dropped).
fn project(t: &Table, cols: &[usize]) -> Table {
    let header: Vec<&str> = cols.iter().map(|&c| t.header[c].as_str()).collect();
    let mut p = Table::new(&header);
    for row in &t.rows {
        p.add_row(cols.iter().map(|&c| row.get(c).cloned().unwrap_or_default()).collect());
    }
    for (i, &c) in cols.iter().enumerate() {
        p.align(i, t.align[c]);
    }
    for &(r, c, pass) in &t.verdicts {
        if let Some(i) = cols.iter().position(|&x| x == c) {
            p.verdicts.push((r, i, pass));
        }
    }
    p
}

/// The width of [`frame`]'s table, from each column's widest cell plus 3 (`widths`): comfy-table
/// draws a column (with no arrangement) as wide as its widest cell, at least 1, with a space
/// either side, and a border before each column and after the last (at least one column).
fn drawn_width(widths: &[usize]) -> usize {
    widths.iter().map(|w| (*w).max(4)).sum::<usize>() + 1
}

/// The table drawn with box characters, cells escaped for the terminal; with `color`, its
/// verdict cells (from `t.verdicts`, never from their text) green for pass and bold red for
/// FAIL. comfy-table styles a cell's text after layout, so no width changes.
fn painted(t: &Table, color: bool) -> comfy_table::Table {
    let c = comfy(t, UTF8_FULL_CONDENSED, format::terminal);
    if !color || t.verdicts.is_empty() {
        return c;
    }
    let header = c.header().cloned();
    let mut p = comfy_table::Table::new();
    p.load_style(UTF8_FULL_CONDENSED).set_content_arrangement(ContentArrangement::Disabled);
    p.enforce_styling().style_text_only();
    if let Some(h) = header {
        p.set_header(h);
    }
    for (r, row) in t.rows.iter().enumerate() {
        let cells: Vec<Cell> = row
            .iter()
            .enumerate()
            .map(|(i, x)| {
                let cell = Cell::new(format::terminal(x));
                match t.verdict(r, i) {
                    Some(true) => cell.fg(Color::Green),
                    Some(false) => cell.fg(Color::Red).add_attribute(Attribute::Bold),
                    None => cell,
                }
            })
            .collect();
        p.add_row(cells);
    }
    for (i, a) in t.align.iter().enumerate() {
        if *a == Align::Right
            && let Some(col) = p.column_mut(i)
        {
            col.set_cell_alignment(CellAlignment::Right);
        }
    }
    p
}

/// A table drawn with box characters, cells escaped for the terminal.
pub fn frame(t: &Table) -> String {
    comfy(t, UTF8_FULL_CONDENSED, format::terminal).to_string()
}

/// A document table as a comfy-table in `style`, each cell through `escape`.
pub(crate) fn comfy(t: &Table, style: comfy_table::TableStyle, escape: fn(&str) -> String) -> comfy_table::Table {
    let mut c = comfy_table::Table::new();
    c.load_style(style)
        .set_content_arrangement(ContentArrangement::Disabled)
        .set_header(t.header.iter().map(|h| escape(h)).collect::<Vec<_>>());
    for row in &t.rows {
        c.add_row(row.iter().map(|x| escape(x)).collect::<Vec<_>>());
    }
    for (i, a) in t.align.iter().enumerate() {
        if *a == Align::Right
            && let Some(col) = c.column_mut(i)
        {
            col.set_cell_alignment(CellAlignment::Right);
        }
    }
    c
}

fn text(doc: &Document) -> String {
    crate::report::render_text(&Terminal::default(), doc)
}

/// `coupler-design loads`: load cases, coupling, steering motor and devices.
pub fn loads(a: &Analysis, file: &str) -> String {
    text(&document::drivetrain_loads(a, file))
}

/// `coupler-design check`: everything, then the verdict.
pub fn check(a: &Analysis, file: &str) -> String {
    text(&document::drivetrain_text(a, file))
}

/// `check` of a gear-pair design: both gears' stresses and safeties, the mesh, every factor.
pub fn pair(a: &crate::PairAnalysis, file: &str) -> String {
    text(&document::gear_pair(a, file))
}

/// The ranked list of `coupler-design teeth`.
pub fn teeth(stage: &crate::gears::teeth::GearStage, top: usize) -> String {
    let mut t = Table::new(&[
        "#",
        "z_sun/z_planet/z_ring",
        "planets",
        "spacing",
        "phasing",
        "i",
        "error [%]",
        "m_n [mm]",
        "β [deg]",
        "d_ring [mm]",
        "score",
        "score terms",
        "feasible",
        "first failing condition",
    ]);
    for (i, c) in stage.candidates.iter().take(top).enumerate() {
        let g = c.gear_set.as_ref();
        t.add_row(vec![
            (i + 1).to_string(),
            format!("{}/{}/{}", c.teeth.sun, c.teeth.planet, c.teeth.ring),
            c.planets.to_string(),
            g.map_or("-".into(), |g| {
                let kind = g.positions.spacing.as_str();
                if g.spacing_accepted { kind.to_string() } else { format!("{kind} (not accepted)") }
            }),
            g.map_or("-".into(), |g| g.phasing.class.as_str().to_string()),
            num(c.ratio, 4),
            format!("{:+.3}", c.ratio_error_pct),
            // The module the set was built with: Eq. (8)'s, the design's or the ring target's.
            g.map_or("-".into(), |g| num(g.normal_module_mm, 4)),
            g.map_or("-".into(), |g| num(g.helix_angle_deg, 4)),
            g.map_or("-".into(), |g| num(g.ring.reference_diameter_mm, 3)),
            c.score.as_ref().map_or("-".into(), |s| num(s.value, 4)),
            c.score.as_ref().map_or("-".into(), |s| {
                s.terms
                    .iter()
                    .skip(1)
                    .map(|t| {
                        let v = if t.value.fract() == 0.0 && t.value.abs() < 1e9 {
                            format!("{}", t.value as i64)
                        } else {
                            num(t.value, 4)
                        };
                        format!("{} = {v}", t.name)
                    })
                    .collect::<Vec<_>>()
                    .join("; ")
            }),
            if c.feasible { "yes".into() } else { "no".into() },
            if c.feasible { "-".into() } else { c.reason.clone() },
        ]);
    }
    t.right_from(2);
    for col in [3, 4, 11, 12, 13] {
        t.align(col, Align::Left);
    }
    let mut out = format!(
        "sun torque for Eq. (8): {:.1} N·m from \"{}\" ({})\n{} candidates, {} feasible; ranked by {} (objective {}, lower score first); top {}:\n{}",
        stage.sun_load.torque_nm,
        stage.sun_load.load_case,
        stage.sun_load.reason,
        stage.candidates_total,
        stage.feasible_total,
        crate::gears::ranking::describe(stage.objective),
        stage.objective.as_str(),
        top.min(stage.candidates.len()),
        Terminal::default().fit(&t)
    );
    if !stage.first_failures.is_empty() {
        out.push_str(&format!(
            "first failing condition of the {} that fail: {}\n",
            stage.candidates_total - stage.feasible_total,
            stage.first_failures.iter().map(|(n, k)| format!("{n} {k}")).collect::<Vec<_>>().join(", ")
        ));
    }
    out.push_str(&format!("{}\n", stage.choice));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_lines_wrap_at_words_within_the_width() {
        let line = "gear set (tooth counts fixed by the design): z = 17/37/91 (sun/planet/ring), 3 planets";
        let w = wrap_line(line, 40, "  ");
        assert!(w.lines().all(|l| l.width() <= 40), "{w}");
        assert_eq!(w.lines().count(), 3, "{w}");
        assert!(w.lines().skip(1).all(|l| l.starts_with("  ")));
        // Nothing is lost: the words in order.
        let words: Vec<&str> = w.split_whitespace().collect();
        assert_eq!(words, line.split_whitespace().collect::<Vec<_>>());
        // A word longer than the width is cut, not left to overflow.
        let w = wrap_line(&"x".repeat(25), 10, "");
        assert!(w.lines().all(|l| l.width() <= 10), "{w}");
        assert_eq!(w.replace('\n', ""), "x".repeat(25));
    }

    /// The wrap as it was, measuring the line again at every word: the reference for
    /// `wrap_line`'s running sum.
    fn wrap_line_measured_again(line: &str, width: usize, indent: &str) -> String {
        if line.width() <= width {
            return line.to_string();
        }
        let mut out = String::new();
        let mut cur = String::new();
        for word in line.split(' ') {
            let sep = if cur.is_empty() || cur == indent { "" } else { " " };
            if !cur.is_empty() && cur.width() + sep.len() + word.width() > width && cur != indent {
                out.push_str(cur.trim_end());
                out.push('\n');
                cur = indent.to_string();
                cur.push_str(word);
            } else {
                cur.push_str(sep);
                cur.push_str(word);
            }
            while cur.width() > width {
                let cut: String = cur
                    .chars()
                    .scan(0, |w, c| {
                        *w += unicode_width::UnicodeWidthChar::width(c).unwrap_or(0);
                        (*w <= width).then_some(c)
                    })
                    .collect();
                let rest = cur[cut.len()..].to_string();
                out.push_str(&cut);
                out.push('\n');
                cur = format!("{indent}{rest}");
            }
        }
        out.push_str(cur.trim_end());
        out
    }

    #[test]
    fn the_running_width_wraps_as_measuring_again_does() {
        // Words of ASCII, wide CJK, combining marks and the sequences whose width is not the
        // sum of their characters' (emoji ZWJ and presentation sequences, Arabic lam-alef,
        // Lisu tones), runs of spaces, words longer than the width.
        let pieces = [
            "x",
            "word",
            "μ_m",
            "θ_Bmax",
            "°C",
            "界",
            "界界界",
            "e\u{301}",
            "👩\u{200D}💻",
            "☺\u{FE0F}",
            "\u{FE0F}",
            "\u{200D}",
            "لا",
            "ل",
            "ا",
            "ꓹꓼ",
            "",
            " ",
            "verdict:",
            "0.060",
            "(w_Bt/(v_ΣC",
            &"y".repeat(30),
        ];
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = |n: usize| {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 33) as usize % n
        };
        for _ in 0..2000 {
            let words: Vec<&str> = (0..1 + next(40)).map(|_| pieces[next(pieces.len())]).collect();
            let line = words.join(" ");
            // Wide enough for the indent and a wide character (narrower, no wrap can progress).
            let width = 6 + next(60);
            let indent = ["", "  ", "    "][next(3)];
            assert_eq!(
                wrap_line(&line, width, indent),
                wrap_line_measured_again(&line, width, indent),
                "{line:?} {width}"
            );
        }
        // The notes of the bundled design, as `check` wraps them.
        let note = "- warning: scuffing: the mean coefficient of friction of ISO/TS 6336-20:2017's flash method is not verified here; μ_m is ISO/TR 13989-1:2000's (Eq. (25): 0.060 (w_Bt/(v_ΣC ρ_redC))^0.2 X_L X_R, X_R = 3.8 (R_a/d_1)^0.25)";
        for width in [20, 40, 60, 100] {
            assert_eq!(wrap_line(note, width, "  "), wrap_line_measured_again(note, width, "  "));
        }
    }

    #[test]
    fn only_verdict_cells_are_coloured_not_cells_that_read_pass_or_fail() {
        // A load case named "FAIL" and one named "pass" are names: plain. The result column's
        // cells are verdicts: green pass, bold red FAIL, whatever else they say.
        let mut t = Table::new(&["case", "result"]);
        t.add_row(vec!["FAIL".into(), "pass".into()]).verdict_cell(1, true);
        t.add_row(vec!["pass".into(), "FAIL".into()]).verdict_cell(1, false);
        let color = Terminal { color: true, ..Terminal::default() };
        // crossterm's codes: green 38;5;10, reset by 39; red 38;5;9 and bold 1, reset by 0.
        let (g, gz, r, z) = ("\u{1b}[38;5;10m", "\u{1b}[39m", "\u{1b}[38;5;9m\u{1b}[1m", "\u{1b}[0m");
        let expected = format!(
            "┌──────┬────────┐\n│ case ┆ result │\n╞══════╪════════╡\n│ FAIL ┆ {g}pass{gz}   │\n│ pass ┆ {r}FAIL{z}   │\n└──────┴────────┘\n"
        );
        assert_eq!(color.fit(&t), expected);
        // Without colour the same table is the plain frame; the verdicts change no byte.
        let plain = "┌──────┬────────┐\n│ case ┆ result │\n╞══════╪════════╡\n│ FAIL ┆ pass   │\n│ pass ┆ FAIL   │\n└──────┴────────┘\n";
        assert_eq!(Terminal::default().fit(&t), plain);
        // A column group keeps its verdicts: the projection moves them with their column.
        let p = project(&t, &[1]);
        assert_eq!(p.verdicts, vec![(0, 0, true), (1, 0, false)]);
    }

    #[test]
    fn the_verdict_and_the_notes_are_coloured_from_their_data() {
        let color = Terminal { color: true, ..Terminal::default() };
        let mut out = String::new();
        color.block(&Block::Verdict(false, "verdict: FAIL (1 of 2 checks fail)".into()), &mut out);
        color.block(&Block::Note(Severity::Warning, "warning: mind the rim".into()), &mut out);
        color.block(&Block::Note(Severity::Error, "broken".into()), &mut out);
        color.block(&Block::Note(Severity::Info, "fine".into()), &mut out);
        // An item or a paragraph worded like a verdict or a warning stays plain.
        color.block(&Block::Item("warning: only words".into()), &mut out);
        color.block(&Block::Para("verdict: PASS (said a paragraph)".into()), &mut out);
        assert_eq!(
            out,
            "\n\u{1b}[1;31mverdict: FAIL\u{1b}[0m (1 of 2 checks fail)\n- \u{1b}[33mwarning:\u{1b}[0m mind the rim\n- \u{1b}[1;31mbroken\u{1b}[0m\n- fine\n- warning: only words\n\nverdict: PASS (said a paragraph)\n"
        );
        let mut plain = String::new();
        Terminal::default().block(&Block::Verdict(true, "verdict: PASS (2 checks)".into()), &mut plain);
        assert_eq!(plain, "\nverdict: PASS (2 checks)\n");
    }

    #[test]
    fn the_drawn_width_is_the_width_of_the_drawn_table() {
        // fit decides from drawn_width whether to draw the whole table: it must be the width
        // comfy-table draws, for every kind of cell (wide and zero-width characters, combining
        // marks, empty cells and headers, escaped control characters, short rows).
        let cells = [
            "",
            "a",
            "σ_H [N/mm²]",
            "×3",
            "中文字",
            "e\u{301}",
            "a\u{200d}b",
            "tab\there",
            "line\nbreak",
            "🦀 ok",
            "  padded  ",
            "1234567.123",
        ];
        for n in 1..6 {
            for shift in 0..cells.len() {
                let pick = |k: usize| cells[(shift + 3 * k) % cells.len()];
                let mut t = Table::new(&(0..n).map(pick).collect::<Vec<_>>());
                t.add_row((0..n).map(|k| pick(k + 1).to_string()).collect());
                t.add_row((0..n.saturating_sub(1)).map(|k| pick(k + 5).to_string()).collect());
                let widths: Vec<usize> = (0..t.column_count())
                    .map(|c| {
                        let cells = std::iter::once(&t.header[c]).chain(t.rows.iter().filter_map(|r| r.get(c)));
                        cells.map(|s| format::terminal(s).width()).max().unwrap_or(0) + 3
                    })
                    .collect();
                let drawn = frame(&t);
                assert_eq!(drawn_width(&widths), widest(&drawn), "{drawn}");
            }
        }
    }

    #[test]
    fn a_wide_table_splits_into_column_groups_that_repeat_the_key() {
        let mut t = Table::new(&["case", "a [mm]", "b [mm]", "c [mm]", "d [mm]"]);
        t.right_from(1);
        for i in 0..3 {
            t.add_row(vec![format!("load case {i}"), "1234567.123".into(), "2.5".into(), "3.25".into(), "4".into()]);
        }
        let term = Terminal { width: 40, ..Terminal::default() };
        let text = term.fit(&t);
        assert!(widest(&text) <= 40, "{text}");
        let groups = text.lines().filter(|l| l.starts_with('(')).count();
        assert!(groups >= 2, "{text}");
        assert_eq!(text.matches("load case 2").count(), groups, "the key column in every group");
        for h in ["a [mm]", "b [mm]", "c [mm]", "d [mm]"] {
            assert_eq!(text.matches(h).count(), 2, "{h} once in a table header and once in its label: {text}");
        }
    }
}
