//! The HTML exporter: the design report as one self-contained file (no network) that reads like
//! a calculation report: the title block, the verdict in colour, the summary, the input tables,
//! the methods, every result section with its figures (inline SVG, numbered, where the document
//! places them), the design file as written in a collapsed appendix. A print stylesheet gives
//! A4 pages (table headers repeated, rows and figures not broken) for the browser's "print to
//! PDF". Every text goes through [`format::html`].

use crate::Analysis;
use crate::check::Severity;
use crate::report::document::{self, Align, Block, Document, Span, Table};
use crate::report::format;
use crate::report::{Exporter, Rendered};

pub use crate::report::format::html as escape;

/// Renders a document as an HTML report.
#[derive(Debug, Clone, Default)]
pub struct Html;

impl Exporter for Html {
    fn render(&self, doc: &Document) -> Rendered {
        Rendered::File(page(doc))
    }
}

const STYLE: &str = "body{font-family:sans-serif;margin:2em;max-width:1400px;line-height:1.35}
table{border-collapse:collapse;margin:0.5em 0 1.5em;font-size:0.85em}
th,td{border:1px solid #bbb;padding:2px 6px;text-align:right;vertical-align:top}
th{background:#eee}
td.text,th.text{text-align:left}
table.title td{text-align:left;border:none;padding:1px 12px 1px 0}
table.title td:first-child{color:#555}
pre{background:#f6f6f6;padding:1em;overflow:auto;font-size:0.8em}
figure{margin:1em 0;break-inside:avoid}
figcaption{font-size:0.9em;color:#333}
.sub{margin:0.2em 0 0 1.5em;color:#444}
.verdict{font-size:1.3em;font-weight:bold;padding:0.3em 0.6em;display:inline-block;border-radius:3px}
.verdict.pass{background:#e3f4e3;color:#1b6e1b}
.verdict.fail{background:#fbe3e3;color:#a01818}
td.pass{color:#1b6e1b}
td.fail{color:#a01818;font-weight:bold}
li.warning{color:#8a5a00}
li.error{color:#a01818}
details summary{cursor:pointer;font-weight:bold}
@media print{
@page{size:A4;margin:15mm 12mm}
body{margin:0;max-width:none;font-size:9.5pt}
h1{font-size:16pt}
h2{font-size:13pt;break-after:avoid;page-break-after:avoid}
h3{font-size:10.5pt;break-after:avoid;page-break-after:avoid}
table{font-size:7.5pt;break-inside:auto}
thead{display:table-header-group}
tr,figure,pre{break-inside:avoid;page-break-inside:avoid}
svg{max-width:100%;height:auto}
details{display:none}
.verdict{border:1px solid currentColor}
}
";

fn page(doc: &Document) -> String {
    let e = format::html;
    let mut body = format!("<h1>{}</h1>\n<table class=\"title\">\n", e(&doc.title));
    let mut row = |k: &str, v: String| body.push_str(&format!("<tr><td>{k}</td><td>{v}</td></tr>\n"));
    row("design", e(&doc.title));
    row("design file", format!("<code>{}</code>", e(&doc.file)));
    row("kind", e(doc.kind_name()));
    if let Some(d) = &doc.date {
        row("date", e(d));
    }
    row("tool", format!("coupler-design {}", env!("CARGO_PKG_VERSION")));
    body.push_str("</table>\n<h2>Verdict</h2>\n");
    let failed = doc.failed();
    if failed == 0 {
        body.push_str(&format!("<p class=\"verdict pass\">PASS: all {} checks pass</p>\n", doc.checks.len()));
    } else {
        body.push_str(&format!("<p class=\"verdict fail\">FAIL: {failed} of {} checks fail</p>\n", doc.checks.len()));
    }
    let mut figures = 0;
    if let Some(s) = &doc.summary {
        body.push_str("<h2>Summary</h2>\n");
        blocks(&s.blocks[1.min(s.blocks.len())..], &mut body, &mut figures);
    }
    if !doc.inputs.is_empty() {
        body.push_str("<h2>Inputs</h2>\n<p>The design file's values by section, with their symbols and units; the source is the file's own comment on the line (a table, an equation, a section of the paper, or <code>assumed:</code> with the reason). The file as written is Appendix A, the keys that took their defaults Appendix B.</p>\n");
        for t in &doc.inputs {
            table(t, &mut body);
        }
    }
    body.push_str(&format!("<h2>Methods</h2>\n<p>{}</p>\n", e(&doc.methods)));
    for s in &doc.sections {
        body.push_str(&format!(
            "<h2 id=\"section-{}\">{}</h2>\n",
            e(s.id.as_str()),
            e(&super::markdown::heading(&s.title))
        ));
        blocks(&s.blocks, &mut body, &mut figures);
    }
    if let Some(text) = &doc.design_text {
        body.push_str("<h2>Appendix A: the design file as written</h2>\n<details>\n<summary>the design file, ");
        body.push_str(&format!(
            "{} lines</summary>\n<pre>{}\n</pre>\n</details>\n",
            text.lines().count(),
            e(text.trim_end())
        ));
        body.push_str("<h2>Appendix B: keys that took their documented defaults</h2>\n");
        if doc.defaulted.is_empty() {
            body.push_str("<p>None.</p>\n");
        } else {
            body.push_str("<ul>\n");
            for k in &doc.defaulted {
                body.push_str(&format!("<li><code>{}</code></li>\n", e(k)));
            }
            body.push_str("</ul>\n");
        }
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n{body}</body>\n</html>\n",
        e(&doc.title)
    )
}

fn blocks(list: &[Block], out: &mut String, figures: &mut usize) {
    let e = format::html;
    let mut in_list = false;
    for b in list {
        let item = matches!(b, Block::Item(_) | Block::CodeItem(_) | Block::SubItem(_) | Block::Note(..));
        if in_list && !item {
            out.push_str("</ul>\n");
            in_list = false;
        }
        match b {
            Block::Table(t) => table(t, out),
            Block::Para(p) | Block::Line(p) | Block::Verdict(_, p) => {
                if !p.is_empty() {
                    out.push_str(&format!("<p>{}</p>\n", e(p)));
                }
            }
            Block::Item(p) | Block::CodeItem(p) | Block::Note(_, p) => {
                if !in_list {
                    out.push_str("<ul>\n");
                    in_list = true;
                }
                // A note's style from its severity.
                let class = match b {
                    Block::Note(Severity::Error, _) => " class=\"error\"",
                    Block::Note(Severity::Warning, _) => " class=\"warning\"",
                    _ => "",
                };
                let p = if matches!(b, Block::CodeItem(_)) { format!("<code>{}</code>", e(p)) } else { e(p) };
                out.push_str(&format!("<li{class}>{p}</li>\n"));
            }
            Block::SubItem(p) => {
                // Under the item before it; a stray sub-line stands as an indented paragraph.
                if in_list && out.ends_with("</li>\n") {
                    out.truncate(out.len() - "</li>\n".len());
                    out.push_str(&format!("<p class=\"sub\">{}</p></li>\n", e(p)));
                } else {
                    out.push_str(&format!("<p class=\"sub\">{}</p>\n", e(p)));
                }
            }
            Block::Rich(spans) => {
                out.push_str("<p>");
                for s in spans {
                    match s {
                        Span::Text(x) => out.push_str(&e(x)),
                        Span::Code(x) => out.push_str(&format!("<code>{}</code>", e(x))),
                    }
                }
                out.push_str("</p>\n");
            }
            Block::Code(text) => out.push_str(&format!("<pre>{}\n</pre>\n", e(text.trim_end()))),
            Block::Figure(f) if f.id.is_empty() => out.push_str(&f.markup),
            Block::Figure(f) => {
                *figures += 1;
                out.push_str(&format!(
                    "<figure id=\"{}\">{}<figcaption>Figure {}. {}</figcaption></figure>\n",
                    e(&f.id),
                    f.markup,
                    figures,
                    e(&f.caption)
                ));
            }
        }
    }
    if in_list {
        out.push_str("</ul>\n");
    }
}

fn table(t: &Table, out: &mut String) {
    let e = format::html;
    if let Some(c) = &t.caption {
        out.push_str(&format!("<h3>{}</h3>\n", e(c)));
    }
    let class = |i: usize| if t.align.get(i) == Some(&Align::Left) { " class=\"text\"" } else { "" };
    out.push_str("<table>\n<thead><tr>");
    for (i, h) in t.header.iter().enumerate() {
        out.push_str(&format!("<th{}>{}</th>", class(i), e(h)));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for (r, row) in t.rows.iter().enumerate() {
        out.push_str("<tr>");
        for (i, c) in row.iter().enumerate() {
            // A verdict cell is styled from the table's verdicts, never from its text.
            let cls = match t.verdict(r, i) {
                Some(true) => " class=\"text pass\"",
                Some(false) => " class=\"text fail\"",
                None => class(i),
            };
            out.push_str(&format!("<td{cls}>{}</td>", e(c)));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table>\n");
}

fn text(doc: &Document) -> String {
    crate::report::render_text(&Html, doc)
}

/// The report; `design_text` is the design file as written.
pub fn report(a: &Analysis, file: &str, design_text: &str) -> String {
    report_with_simulation(a, file, design_text, &[])
}

/// The report with the figures of simulated manoeuvres (`runs`, from `simulate::run_all`).
pub fn report_with_simulation(a: &Analysis, file: &str, design_text: &str, runs: &[crate::simulate::Run]) -> String {
    text(&document::drivetrain_with_simulation(a, file, runs).with_design_text(design_text))
}

/// The report of a gear-pair design, with the life figures when it gives a load spectrum.
pub fn pair_report(a: &crate::PairAnalysis, file: &str, design_text: &str) -> String {
    text(&document::gear_pair(a, file).with_design_text(design_text))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_note_is_styled_from_its_severity_not_its_words() {
        // A warning whose text does not begin "warning:" still gets the class; an item that
        // merely begins with the word does not.
        let list = [
            Block::Note(Severity::Warning, "mind the rim".into()),
            Block::Note(Severity::Error, "broken".into()),
            Block::Note(Severity::Info, "fine".into()),
            Block::Item("warning: only words".into()),
        ];
        let mut out = String::new();
        blocks(&list, &mut out, &mut 0);
        assert_eq!(
            out,
            "<ul>\n<li class=\"warning\">mind the rim</li>\n<li class=\"error\">broken</li>\n<li>fine</li>\n<li>warning: only words</li>\n</ul>\n"
        );
    }

    #[test]
    fn only_verdict_cells_get_the_pass_and_fail_classes() {
        // A load case named "FAIL" is a name: the text class only; the result cells are
        // verdicts whatever they say.
        let mut t = Table::new(&["case", "result"]);
        t.add_row(vec!["FAIL".into(), "pass".into()]).verdict_cell(1, true);
        t.add_row(vec!["pass".into(), "FAIL".into()]).verdict_cell(1, false);
        let mut out = String::new();
        table(&t, &mut out);
        assert_eq!(
            out,
            "<table>\n<thead><tr><th class=\"text\">case</th><th class=\"text\">result</th></tr></thead>\n<tbody>\n<tr><td class=\"text\">FAIL</td><td class=\"text pass\">pass</td></tr>\n<tr><td class=\"text\">pass</td><td class=\"text fail\">FAIL</td></tr>\n</tbody>\n</table>\n"
        );
    }
}
