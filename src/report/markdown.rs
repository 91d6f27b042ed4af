//! The Markdown exporter: the design report as a calculation report in one Markdown file: the
//! title block (design, file, kind, the date when given, the tool's version), the verdict, the
//! summary, the input tables with symbols, values and units, the methods, every result section
//! in pipeline order, and the design file as written with its defaulted keys as appendices;
//! every text and cell through [`format::markdown`].

use comfy_table::presets::ASCII_MARKDOWN;

use crate::Analysis;
use crate::report::document::{self, Block, Document, Span, Table};
use crate::report::format;
use crate::report::terminal::comfy;
use crate::report::{Exporter, Rendered};

/// Renders a document as a Markdown report.
#[derive(Debug, Clone, Default)]
pub struct Markdown;

impl Exporter for Markdown {
    fn render(&self, doc: &Document) -> Rendered {
        Rendered::File(page(doc))
    }
}

fn page(doc: &Document) -> String {
    let md = format::markdown;
    let mut out = format!("# {}\n\n", md(&doc.title));
    // The title block.
    let mut t = Table::new(&["", ""]);
    t.add_row(vec!["design".into(), doc.title.clone()]);
    t.add_row(vec!["design file".into(), doc.file.clone()]);
    t.add_row(vec!["kind".into(), doc.kind_name().into()]);
    if let Some(d) = &doc.date {
        t.add_row(vec!["date".into(), d.clone()]);
    }
    t.add_row(vec!["tool".into(), format!("coupler-design {}", env!("CARGO_PKG_VERSION"))]);
    out.push_str(&format!("{}\n\n", comfy(&t, ASCII_MARKDOWN, format::markdown)));
    out.push_str("## Verdict\n\n");
    let failed = doc.failed();
    if failed == 0 {
        out.push_str(&format!("**PASS**: all {} checks pass.\n\n", doc.checks.len()));
    } else {
        out.push_str(&format!("**FAIL**: {failed} of {} checks fail.\n\n", doc.checks.len()));
    }
    if let Some(s) = &doc.summary {
        out.push_str("## Summary\n\n");
        // The verdict stands above.
        for b in s.blocks.iter().skip(1) {
            block(b, &mut out);
        }
    }
    if !doc.inputs.is_empty() {
        out.push_str("## Inputs\n\nThe design file's values by section, with their symbols and units; the source is the file's own comment on the line (a table, an equation, a section of the paper, or `assumed:` with the reason). The file as written is Appendix A, the keys that took their defaults Appendix B.\n\n");
        for t in &doc.inputs {
            block(&Block::Table(t.clone()), &mut out);
        }
    }
    out.push_str(&format!("## Methods\n\n{}\n\n", md(&doc.methods)));
    for s in &doc.sections {
        if s.blocks.iter().all(|b| matches!(b, Block::Figure(_))) {
            continue;
        }
        out.push_str(&format!("## {}\n\n", md(&heading(&s.title))));
        for b in &s.blocks {
            block(b, &mut out);
        }
    }
    if let Some(text) = &doc.design_text {
        out.push_str("## Appendix A: the design file as written\n\n");
        out.push_str(&code_block(text));
        out.push_str("## Appendix B: keys that took their documented defaults\n\n");
        if doc.defaulted.is_empty() {
            out.push_str("None.\n");
        } else {
            for k in &doc.defaulted {
                out.push_str(&format!("- `{}`\n", format::markdown_code(k)));
            }
        }
    }
    out
}

/// A section's title as a heading: its first letter upper-case.
pub fn heading(title: &str) -> String {
    let mut c = title.chars();
    c.next().map_or(String::new(), |f| f.to_uppercase().collect::<String>() + c.as_str())
}

/// The design file in a fence that no line of it can close.
fn code_block(text: &str) -> String {
    let fence = if text.contains("```") { "~~~~" } else { "```" };
    format!("{fence}toml\n{}\n{fence}\n\n", text.trim_end())
}

fn block(b: &Block, out: &mut String) {
    let md = format::markdown;
    match b {
        Block::Table(t) => {
            if let Some(c) = &t.caption {
                out.push_str(&format!("### {}\n\n", md(c)));
            }
            out.push_str(&format!("{}\n\n", comfy(t, ASCII_MARKDOWN, format::markdown)));
        }
        Block::Para(p) | Block::Line(p) | Block::Verdict(_, p) => {
            if !p.is_empty() {
                out.push_str(&format!("{}\n\n", md(p)));
            }
        }
        Block::Item(p) | Block::Note(_, p) => out.push_str(&format!("- {}\n", md(p))),
        Block::SubItem(p) => out.push_str(&format!("  {}\n", md(p))),
        Block::CodeItem(p) => out.push_str(&format!("- `{}`\n", format::markdown_code(p))),
        Block::Rich(spans) => {
            for s in spans {
                match s {
                    Span::Text(x) => out.push_str(&md(x)),
                    Span::Code(x) => out.push_str(&format!("`{}`", format::markdown_code(x))),
                }
            }
            out.push_str("\n\n");
        }
        Block::Code(text) => out.push_str(&code_block(text)),
        Block::Figure(_) => {}
    }
}

fn text(doc: &Document) -> String {
    crate::report::render_text(&Markdown, doc)
}

/// The report; `design_text` is the design file as written.
pub fn report(a: &Analysis, file: &str, design_text: &str) -> String {
    text(&document::drivetrain(a, file).with_design_text(design_text))
}

/// The report of a gear-pair design; `design_text` is the design file as written.
pub fn pair_report(a: &crate::PairAnalysis, file: &str, design_text: &str) -> String {
    text(&document::gear_pair(a, file).with_design_text(design_text))
}
