//! The coupler-design binary: parses arguments, calls the library, prints, picks the exit code
//! (0 every check passed, 1 computed but a check failed, 2 bad input, usage or I/O).
//!
//! One function per subcommand; each reads its design, runs the library and hands its text to
//! [`deliver`], which writes standard output or a file (`-o -` is standard output everywhere).

mod cli;

use std::error::Error as _;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{CommandFactory, Parser};

use cli::{
    CheckArgs, Cli, ColorChoice, Command, CompletionsArgs, DetailSection, FileFormat, Format, LoadsArgs, ManArgs,
    ReportArgs, ReportFormat, SimulateArgs, SimulateFormat, SweepFormat, SweepObjective, TeethArgs, WhatifArgs,
    WhatifMergeArgs,
};
use coupler_design::error::{Error, UsageError};
use coupler_design::whatif::{self, Objective};
use coupler_design::{design, report};

/// mimalloc rather than the system allocator: a sweep allocates and frees each variant's
/// results on two threads, and glibc's malloc took a third of its instructions (callgrind).
#[global_allocator]
static GLOBAL: coupler_design::alloc::Allocator = coupler_design::alloc::Allocator;

fn run(cli: Cli) -> Result<ExitCode, Error> {
    match cli.command {
        Command::Loads(args) => loads(args),
        Command::Teeth(args) => teeth(args),
        Command::Report(args) => report_cmd(args),
        Command::Whatif(args) => whatif_cmd(args),
        Command::WhatifMerge(args) => whatif_merge(args),
        Command::Simulate(args) => simulate(args),
        Command::Check(args) => check(args),
        Command::Completions(args) => completions(args),
        Command::Man(args) => man(args),
    }
}

/// Exit code 0 when every check passed, 1 when one failed.
fn verdict(pass: bool) -> ExitCode {
    if pass { ExitCode::SUCCESS } else { ExitCode::from(1) }
}

/// A design file read once: its name as shown in messages, its text, its parsed table and the
/// folder the files it names are looked up in.
struct Input {
    path: PathBuf,
    shown: String,
    text: String,
    table: toml::Table,
    /// The report's date (`report --date`).
    date: Option<String>,
}

impl Input {
    fn read(path: &Path) -> Result<Input, Error> {
        let shown = path.display().to_string();
        let text = design::read_text_file(path).map_err(|source| design::DesignErrorIo::io(&shown, source))?;
        let table = design::parse_toml(&shown, &text)?;
        Ok(Input { path: path.to_path_buf(), shown, text, table, date: None })
    }

    fn dir(&self) -> &Path {
        self.path.parent().unwrap_or(Path::new("."))
    }

    /// The design of any kind: the one dispatch `report` shares with `check`.
    fn design(&self) -> Result<design::AnyDesign, Error> {
        Ok(design::any_from_table(&self.shown, &self.table, self.dir())?)
    }
}

/// `-o -` (or no `-o`) is standard output.
fn is_stdout(output: Option<&Path>) -> bool {
    output.is_none_or(|o| o.as_os_str() == "-")
}

/// The format: `--format` if given, else the one `-o`'s extension names, else `default` (no
/// `-o`, `-o -`, or no extension). An extension that names no format is refused (exit 2)
/// rather than guessed.
fn format_of<F: FileFormat>(given: Option<F>, output: Option<&Path>, default: F) -> Result<F, UsageError> {
    if let Some(f) = given {
        return Ok(f);
    }
    let Some(out) = output.filter(|o| !is_stdout(Some(o))) else { return Ok(default) };
    match out.extension().map(|e| e.to_string_lossy()) {
        None => Ok(default),
        Some(ext) => F::from_extension(&ext).ok_or_else(|| UsageError::BadFlag {
            flag: "-o".into(),
            value: out.display().to_string(),
            message: format!("unknown extension .{ext}; give --format {}", F::names()),
        }),
    }
}

/// Writes `text` to standard output (no `-o`, or `-o -`) or, atomically, to the file; the design
/// files in `protect` are never overwritten, and another existing file only when it is this
/// program's output or `force` is given (see [`may_replace`]).
fn deliver(output: Option<&Path>, text: &str, protect: &[&Path], force: bool) -> Result<(), Error> {
    let first_line = text.lines().next().unwrap_or("");
    deliver_with(output, first_line, protect, force, |w| w.write_all(text.as_bytes()))
}

/// As [`deliver`], for a document written as it is made (a sweep's JSON, whose ranges' values
/// would take tens of MB held whole): `first_line` is the document's first line, for
/// [`may_replace`].
fn deliver_with(
    output: Option<&Path>,
    first_line: &str,
    protect: &[&Path],
    force: bool,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), Error> {
    fn buffered(w: &mut dyn Write, write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> std::io::Result<()> {
        let mut b = std::io::BufWriter::new(w);
        write(&mut b)?;
        b.flush()
    }
    match output {
        Some(out) if !is_stdout(Some(out)) => {
            // A device or pipe is written into, never renamed over (see `deliver`).
            if std::fs::metadata(out).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
                return std::fs::OpenOptions::new()
                    .write(true)
                    .open(out)
                    .and_then(|mut f| buffered(&mut f, write))
                    .map_err(|source| Error::Write { path: out.display().to_string(), source });
            }
            if !force && !protect.iter().any(|p| design::same_file(p, out)) {
                may_replace(out, first_line)?;
            }
            report::write_atomic_with(out, protect, write)
        }
        _ => match buffered(&mut std::io::stdout().lock(), write) {
            Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                Err(Error::Write { path: "standard output".into(), source: e })
            }
            _ => Ok(()),
        },
    }
}

/// An existing file is replaced only when it shows it is coupler-design's output: it is empty,
/// names coupler-design in its first 64 KiB (every report does), or begins with the line the new
/// output begins with (a table's header, a run's title). Anything else is the user's: refused
/// (exit 2) with the way out, so that `-o notes.md` never destroys notes.
fn may_replace(path: &Path, new: &str) -> Result<(), Error> {
    use std::io::Read;
    let Ok(meta) = std::fs::metadata(path) else { return Ok(()) };
    let refuse =
        |why: &str| Error::Write { path: path.display().to_string(), source: std::io::Error::other(why.to_string()) };
    if meta.is_dir() {
        return Err(refuse("is a folder; give a file name"));
    }
    if meta.len() == 0 {
        return Ok(());
    }
    let mut head = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(64 * 1024).read_to_end(&mut head))
        .map_err(|source| Error::Write { path: path.display().to_string(), source })?;
    let head = String::from_utf8_lossy(&head);
    let first = |s: &str| s.lines().next().unwrap_or("").to_string();
    if head.contains("coupler-design") || first(&head) == first(new) {
        return Ok(());
    }
    Err(refuse(
        "refusing to overwrite a file coupler-design did not write; remove it, choose another name or pass --force",
    ))
}

fn loads(args: LoadsArgs) -> Result<ExitCode, Error> {
    let shown = args.design.display().to_string();
    let a = coupler_design::analyse_checked(&shown, design::load(&args.design)?)?;
    match args.format {
        Format::Text => emit(&report::terminal::loads(&a, &shown))?,
        Format::Json => emit(&json_text(&report::json::document(&a, &shown)))?,
    }
    Ok(ExitCode::SUCCESS)
}

fn teeth(args: TeethArgs) -> Result<ExitCode, Error> {
    let mut d = design::load(&args.design)?;
    let (planets, planets_max) = planets_range(args.planets.as_deref(), args.planets_max)?;
    apply_search_flags(&mut d, &args);
    apply_teeth_flags(&mut d, args.ratio, planets, planets_max, args.tolerance_pct)?;
    let stage = coupler_design::teeth_search(&d);
    coupler_design::audit_finite(&args.design.display().to_string(), &stage)?;
    match args.format {
        Format::Text => emit(&report::terminal::teeth(&stage, args.top))?,
        Format::Json => emit(&json_text(&report::json::teeth_document(&stage, args.top)))?,
    }
    Ok(verdict(stage.chosen.is_some()))
}

fn check(args: CheckArgs) -> Result<ExitCode, Error> {
    let shown = args.design.display().to_string();
    let json = args.format == Format::Json;
    let (text, pass) = match design::load_any(&args.design)? {
        design::AnyDesign::Drivetrain(d) => {
            let a = coupler_design::analyse_checked(&shown, *d)?;
            let text = if json {
                json_text(&report::json::document(&a, &shown))
            } else {
                // Only the sections the view shows are built (the summary alone by default).
                let t = terminal(&args);
                let doc = report::document::drivetrain_text_for(&a, &shown, &|id| t.view.shows(id));
                terminal_text(&t, &doc)?
            };
            (text, a.pass())
        }
        design::AnyDesign::GearPair(p) => {
            let a = coupler_design::analyse_pair_checked(&shown, *p)?;
            let text = if json {
                json_text(&report::json::pair_document(&a, &shown))
            } else {
                terminal_view(&args, &report::document::gear_pair(&a, &shown))?
            };
            (text, a.pass())
        }
        design::AnyDesign::PlanetaryStage(s) => {
            let a = coupler_design::analyse_stage(*s);
            coupler_design::audit_finite(&shown, &a)?;
            let text = if json {
                json_text(&report::stage::document(&a, &shown))
            } else {
                terminal_view(&args, &report::document::planetary_stage(&a, &shown))?
            };
            (text, a.pass())
        }
        design::AnyDesign::Device(d) => {
            let a = coupler_design::analyse_device(*d);
            coupler_design::audit_finite(&shown, &a)?;
            let text = if json {
                json_text(&report::device::document(&a, &shown))
            } else {
                terminal_view(&args, &report::document::device(&a, &shown))?
            };
            (text, a.pass())
        }
    };
    emit(&text)?;
    Ok(verdict(pass))
}

/// `check`'s terminal text: the summary, the `--detail` sections, or the verdict alone.
fn terminal_view(args: &CheckArgs, doc: &report::document::Document) -> Result<String, Error> {
    terminal_text(&terminal(args), doc)
}

/// The terminal `check`'s flags ask for: its view (`--quiet`, `--detail`) and colour.
fn terminal(args: &CheckArgs) -> report::terminal::Terminal {
    use report::terminal::{Detail, Terminal, View};
    let view = if args.quiet {
        View::Quiet
    } else if args.detail.is_empty() {
        View::Summary(Detail::None)
    } else if args.detail.contains(&DetailSection::All) {
        View::Summary(Detail::All)
    } else {
        let ids = args.detail.iter().filter_map(|d| if let DetailSection::Section(s) = d { Some(*s) } else { None });
        View::Summary(Detail::Sections(ids.collect()))
    };
    let color = match args.color {
        ColorChoice::Always => true,
        ColorChoice::Never => false,
        ColorChoice::Auto => {
            let set = |k: &str| std::env::var_os(k).is_some_and(|v| !v.is_empty());
            !set("NO_COLOR") && (std::io::stdout().is_terminal() || set("CLICOLOR_FORCE"))
        }
    };
    Terminal { view, color, width: report::terminal::DEFAULT_WIDTH }
}

/// `doc` as `t` shows it; a `--detail` section the document does not have is a usage error.
fn terminal_text(t: &report::terminal::Terminal, doc: &report::document::Document) -> Result<String, Error> {
    t.check_detail(doc).map_err(|u| UsageError::BadFlag {
        flag: "--detail".into(),
        value: u.section.to_string(),
        message: format!("no such section in this design; allowed: {}, all", u.known.join(", ")),
    })?;
    Ok(report::render_text(t, doc))
}

/// A report's content: one document, or CSV tables (a folder, or one stream of tables).
enum Rendered {
    Page(String),
    Tables(Vec<(String, String)>),
}

/// A report in `fmt` of every design kind, from the one dispatch `check` also uses.
fn report_cmd(args: ReportArgs) -> Result<ExitCode, Error> {
    let fmt = format_of(args.format, Some(&args.output), ReportFormat::Csv)?;
    let mut input = Input::read(&args.design)?;
    input.date = args.date.map(|d| report_date(&d)).transpose()?;
    let (rendered, pass) = match input.design()? {
        design::AnyDesign::Drivetrain(d) => report_drivetrain(&input, *d, fmt)?,
        design::AnyDesign::GearPair(p) => report_pair(&input, *p, fmt)?,
        design::AnyDesign::PlanetaryStage(s) => report_stage(&input, *s, fmt)?,
        design::AnyDesign::Device(d) => report_device(&input, *d, fmt)?,
    };
    write_report(&args.output, rendered, &[input.path.as_path()], fmt, args.force)?;
    Ok(verdict(pass))
}

/// A report page: the document with the design file as written and the date, in `exporter`'s
/// format.
fn page(exporter: &dyn report::Exporter, doc: report::document::Document, input: &Input) -> String {
    report::render_text(exporter, &doc.with_design_text(&input.text).with_date(input.date.as_deref()))
}

/// `--date`: a calendar date YYYY-MM-DD.
fn report_date(d: &str) -> Result<String, Error> {
    let parts: Vec<&str> = d.split('-').collect();
    let ok = parts.len() == 3
        && [4, 2, 2].iter().zip(&parts).all(|(n, p)| p.len() == *n && p.chars().all(|c| c.is_ascii_digit()))
        && matches!(parts[1].parse::<u32>(), Ok(1..=12))
        && matches!(parts[2].parse::<u32>(), Ok(1..=31));
    if ok {
        Ok(d.to_string())
    } else {
        Err(UsageError::BadFlag { flag: "--date".into(), value: d.into(), message: "give a date as YYYY-MM-DD".into() }
            .into())
    }
}

fn report_drivetrain(input: &Input, d: design::Design, fmt: ReportFormat) -> Result<(Rendered, bool), Error> {
    let shown = input.shown.as_str();
    let a = coupler_design::analyse_checked(shown, d)?;
    let rendered = match fmt {
        ReportFormat::Html => {
            // The manoeuvres' figures (Figs. 12–15) when the design has a time-domain part.
            let runs = match &a.design.simulation {
                Some(_) => {
                    let caps = coupler_design::simulate::Capacities::from_devices(&a.device_results);
                    coupler_design::simulate::run_all(&a.design, shown, &caps, None, 0.05)?
                }
                None => Vec::new(),
            };
            Rendered::Page(page(
                &report::html::Html,
                report::document::drivetrain_with_simulation(&a, shown, &runs),
                input,
            ))
        }
        ReportFormat::Md => {
            Rendered::Page(page(&report::markdown::Markdown, report::document::drivetrain(&a, shown), input))
        }
        ReportFormat::Json => Rendered::Page(json_text(&report::json::document(&a, shown))),
        ReportFormat::Csv => Rendered::Tables(report::csv::files(&a)),
    };
    Ok((rendered, a.pass()))
}

fn report_pair(input: &Input, p: design::pair::PairDesign, fmt: ReportFormat) -> Result<(Rendered, bool), Error> {
    let shown = input.shown.as_str();
    // The report page of the drivetrain's kind, with the life over the spectrum.
    let a = coupler_design::analyse_pair_checked(shown, p)?;
    let rendered = match fmt {
        ReportFormat::Html => Rendered::Page(page(&report::html::Html, report::document::gear_pair(&a, shown), input)),
        ReportFormat::Md => {
            Rendered::Page(page(&report::markdown::Markdown, report::document::gear_pair(&a, shown), input))
        }
        ReportFormat::Json => Rendered::Page(json_text(&report::json::pair_document(&a, shown))),
        ReportFormat::Csv => Rendered::Tables(report::csv::pair_files(&a)),
    };
    Ok((rendered, a.pass()))
}

fn report_stage(input: &Input, s: design::stage::StageDesign, fmt: ReportFormat) -> Result<(Rendered, bool), Error> {
    let shown = input.shown.as_str();
    let a = coupler_design::analyse_stage(s);
    coupler_design::audit_finite(shown, &a)?;
    let rendered = match fmt {
        ReportFormat::Html => {
            Rendered::Page(page(&report::html::Html, report::document::planetary_stage(&a, shown), input))
        }
        ReportFormat::Md => {
            Rendered::Page(page(&report::markdown::Markdown, report::document::planetary_stage(&a, shown), input))
        }
        ReportFormat::Json => Rendered::Page(json_text(&report::stage::document(&a, shown))),
        ReportFormat::Csv => Rendered::Tables(report::csv::stage_files(&a)),
    };
    Ok((rendered, a.pass()))
}

fn report_device(input: &Input, d: design::device::DeviceDesign, fmt: ReportFormat) -> Result<(Rendered, bool), Error> {
    let shown = input.shown.as_str();
    let a = coupler_design::analyse_device(d);
    coupler_design::audit_finite(shown, &a)?;
    let rendered = match fmt {
        ReportFormat::Html => Rendered::Page(page(&report::html::Html, report::document::device(&a, shown), input)),
        ReportFormat::Md => {
            Rendered::Page(page(&report::markdown::Markdown, report::document::device(&a, shown), input))
        }
        ReportFormat::Json => Rendered::Page(json_text(&report::device::document(&a, shown))),
        ReportFormat::Csv => Rendered::Tables(report::device::csv_files(&a)),
    };
    Ok((rendered, a.pass()))
}

/// Writes a report: a page to its file or standard output; CSV tables to a folder, or, for
/// `-o NAME.csv` and `-o -`, as one stream (each table under a `# name.csv` line).
fn write_report(
    output: &Path,
    rendered: Rendered,
    protect: &[&Path],
    fmt: ReportFormat,
    force: bool,
) -> Result<(), Error> {
    let stdout = is_stdout(Some(output));
    match rendered {
        Rendered::Page(text) => deliver(Some(output), &text, protect, force)?,
        Rendered::Tables(files) if stdout || has_extension(output, "csv") => {
            deliver(Some(output), &csv_stream(&files), protect, force)?
        }
        Rendered::Tables(files) => report::write_folder_atomic(output, &files, protect)?,
    }
    if !stdout {
        // eprintln! would panic on a failed stderr (`2> /dev/full`); the report is written.
        let _ = writeln!(std::io::stderr(), "wrote {} ({})", output.display(), fmt.name());
    }
    Ok(())
}

fn has_extension(path: &Path, ext: &str) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case(ext))
}

/// CSV tables one after another: a `# name.csv` line, the table, a blank line.
fn csv_stream(files: &[(String, String)]) -> String {
    let mut out = String::new();
    for (i, (name, table)) in files.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        out.push_str(&format!("# {name}\n{table}"));
        if !table.ends_with('\n') {
            out.push('\n');
        }
    }
    out
}

fn whatif_cmd(args: WhatifArgs) -> Result<ExitCode, Error> {
    if let Some(index) = args.emit_design {
        // One design file, not a sweep: no format, no variant limit.
        let variations = args.vary.iter().map(|v| whatif::parse_variation(v)).collect::<Result<Vec<_>, _>>()?;
        let input = Input::read(&args.design)?;
        return emit_design(&input, &variations, index, args.output.as_deref());
    }
    let format = format_of(args.format, args.output.as_deref(), SweepFormat::Text)?;
    let objective = objective_of(args.objective);
    // Counted before any range is built, so that a refused sweep allocates nothing.
    refuse_too_many(&args.vary, args.max_variants)?;
    let variations = args.vary.iter().map(|v| whatif::parse_variation(v)).collect::<Result<Vec<_>, _>>()?;
    let shard = args.shard.as_deref().map(whatif::Shard::parse).transpose()?;
    let input = Input::read(&args.design)?;
    let protect = [input.path.as_path()];
    let output = args.output.as_deref();
    if let Some(kind) = other_kind(&input.table) {
        return other_kind_sweep(&args, &input, kind, &variations, format);
    }
    // A base design that does not validate is bad input, before any sweep.
    if design::device::kind_of(&input.table).is_none() {
        design::from_table(&input.shown, &input.table, input.dir())?;
    }
    let sweep = whatif::run(whatif::SweepSpec {
        path: &input.shown,
        base: &input.table,
        dir: input.dir(),
        variations,
        objective,
        keep: args.top.max(1),
        max_variants: args.max_variants,
        progress: std::io::stderr().is_terminal(),
        shard,
    })?;
    match format {
        // Written as it is made: a range's values are not held whole (whatif::write_json).
        SweepFormat::Json => deliver_with(output, "{", &protect, args.force, |w| whatif::write_json(&sweep, w))?,
        SweepFormat::Csv => deliver(output, &report::whatif::csv(&sweep), &protect, args.force)?,
        SweepFormat::Text => deliver(output, &report::whatif::text(&sweep), &protect, args.force)?,
    }
    // The time goes to stderr: the report itself is the same on every run.
    let _ = writeln!(std::io::stderr(), "{} variants in {:.2} s", sweep.total, sweep.seconds);
    Ok(verdict(sweep.passed > 0))
}

/// The sweep's ranking objective (`--objective`, by default the least mass).
fn objective_of(o: Option<SweepObjective>) -> Objective {
    match o.unwrap_or(SweepObjective::MinMass) {
        SweepObjective::MinRingDiameter => Objective::MinRingDiameter,
        SweepObjective::MinMass => Objective::MinMass,
        SweepObjective::MaxMinSafety => Objective::MaxMinSafety,
        SweepObjective::MaxMinLifeH => Objective::MaxMinLifeH,
    }
}

/// A sweep of more variants than `--max-variants` is refused, counted from the `--vary` texts.
fn refuse_too_many(vary: &[String], max_variants: usize) -> Result<(), Error> {
    let count: f64 = vary.iter().map(|v| whatif::value_count(v)).product();
    if count > max_variants as f64 {
        let shown = if count < 1e18 {
            format!("{count:.0}")
        } else if count.is_finite() {
            format!("{count:e}")
        } else {
            "more than 1e308".to_string()
        };
        return Err(UsageError::BadFlag {
            flag: "--vary".into(),
            value: format!("{shown} variants"),
            message: format!("more than the limit of {}; pass --max-variants {shown} to run them", max_variants),
        }
        .into());
    }
    Ok(())
}

/// A sweep of a gear pair or a planetary stage (`kind`): on one machine, ranked by the least
/// safety.
fn other_kind_sweep(
    args: &WhatifArgs,
    input: &Input,
    kind: &str,
    variations: &[whatif::Variation],
    format: SweepFormat,
) -> Result<ExitCode, Error> {
    if let Some(s) = &args.shard {
        return Err(UsageError::BadFlag {
            flag: "--shard".into(),
            value: s.clone(),
            message: format!("a {kind} sweep runs on one machine; --shard cuts drivetrain and device sweeps"),
        }
        .into());
    }
    if let Some(o) = args.objective.filter(|o| *o != SweepObjective::MaxMinSafety) {
        return Err(UsageError::BadFlag {
            flag: "--objective".into(),
            value: cli::value_name(&o),
            message: format!(
                "a {kind} design ranks by max_min_safety; mass and ring size belong to the drivetrain's stage"
            ),
        }
        .into());
    }
    let sweep =
        whatif::kinds::run(&input.shown, &input.table, input.dir(), variations, args.top.max(1), args.max_variants)?;
    let body = match format {
        SweepFormat::Json => json_text(&serde_json::to_value(&sweep).unwrap_or_default()),
        SweepFormat::Csv => whatif::kinds::csv(&sweep),
        SweepFormat::Text => whatif::kinds::text(&sweep),
    };
    deliver(args.output.as_deref(), &body, &[input.path.as_path()], args.force)?;
    Ok(verdict(sweep.passed > 0))
}

/// `whatif --emit-design INDEX`: the variant's design file, never over an existing file.
fn emit_design(
    input: &Input,
    variations: &[whatif::Variation],
    index: usize,
    output: Option<&Path>,
) -> Result<ExitCode, Error> {
    let text = whatif::emit_design(&input.shown, &input.table, input.dir(), variations, index)?;
    if let Some(out) = output.filter(|o| !is_stdout(Some(o))) {
        if out.exists() {
            return Err(Error::Write {
                path: out.display().to_string(),
                source: std::io::Error::other(
                    "the file exists; --emit-design never overwrites a file, give a new name",
                ),
            });
        }
        report::write_atomic(out, text.as_bytes(), &[input.path.as_path()])?;
        let _ = writeln!(std::io::stderr(), "wrote {} (variant {index})", out.display());
        return Ok(ExitCode::SUCCESS);
    }
    emit(&text)?;
    Ok(ExitCode::SUCCESS)
}

/// `whatif-merge`: the shards' JSON results as one sweep.
fn whatif_merge(args: WhatifMergeArgs) -> Result<ExitCode, Error> {
    let format = format_of(args.format, args.output.as_deref(), SweepFormat::Text)?;
    let mut parts = Vec::with_capacity(args.shards.len());
    for path in &args.shards {
        let shown = path.display().to_string();
        let text = design::read_text_file(path).map_err(|source| design::DesignErrorIo::io(&shown, source))?;
        let sweep: whatif::Sweep = serde_json::from_str(&text).map_err(|e| UsageError::BadFlag {
            flag: "whatif-merge".into(),
            value: shown.clone(),
            message: format!("not the JSON of whatif --shard K/N --format json: {e}"),
        })?;
        parts.push((shown, sweep));
    }
    let sweep = whatif::merge(parts)?;
    let body = match format {
        SweepFormat::Json => json_text(&serde_json::to_value(&sweep).unwrap_or_default()),
        SweepFormat::Csv => report::whatif::csv(&sweep),
        SweepFormat::Text => report::whatif::text(&sweep),
    };
    let protect: Vec<&Path> = args.shards.iter().map(PathBuf::as_path).collect();
    deliver(args.output.as_deref(), &body, &protect, args.force)?;
    Ok(verdict(sweep.passed > 0))
}

fn simulate(args: SimulateArgs) -> Result<ExitCode, Error> {
    let format = format_of(args.format, args.output.as_deref(), SimulateFormat::Table)?;
    let sample_ms = args.sample_ms;
    if !(sample_ms.is_finite() && sample_ms > 0.0 && sample_ms <= 60_000.0) {
        return Err(UsageError::BadFlag {
            flag: "--sample-ms".into(),
            value: sample_ms.to_string(),
            message: "allowed (0, 60000] ms".into(),
        }
        .into());
    }
    let shown = args.design.display().to_string();
    let d = design::load(&args.design)?;
    let a = coupler_design::analyse_checked(&shown, d.clone())?;
    let caps = coupler_design::simulate::Capacities::from_devices(&a.device_results);
    let sample_s = if format == SimulateFormat::Table { 0.0 } else { sample_ms / coupler_design::units::MS_PER_S };
    let runs = coupler_design::simulate::run_all(&d, &shown, &caps, Some(&args.manoeuvre), sample_s)?;
    let body = match format {
        SimulateFormat::Json => json_text(&report::simulation::json(&runs, &shown)),
        SimulateFormat::Csv => report::simulation::csv(&runs),
        SimulateFormat::Table => report::simulation::table(&runs, &shown),
    };
    deliver(args.output.as_deref(), &body, &[args.design.as_path()], args.force)?;
    Ok(ExitCode::SUCCESS)
}

/// A completion script for the shell, from the same clap definition as the parser.
fn completions(args: CompletionsArgs) -> Result<ExitCode, Error> {
    let mut cmd = Cli::command();
    let mut script = Vec::new();
    clap_complete::generate(args.shell, &mut cmd, "coupler-design", &mut script);
    emit(&String::from_utf8_lossy(&script))?;
    Ok(ExitCode::SUCCESS)
}

/// The man page of the program, or of one subcommand (`coupler-design-report(1)`).
fn man(args: ManArgs) -> Result<ExitCode, Error> {
    let mut cmd = Cli::command();
    cmd.build();
    let page = match args.command.as_deref() {
        None => cmd,
        Some(name) => {
            let names: Vec<String> = cmd.get_subcommands().map(|c| c.get_name().to_string()).collect();
            let Some(sub) = cmd.find_subcommand(name) else {
                return Err(UsageError::BadFlag {
                    flag: "man".into(),
                    value: name.into(),
                    message: format!("no such command; allowed {}", names.join(", ")),
                }
                .into());
            };
            // After build() its display name is `coupler-design-report`, the page's name.
            sub.clone().version(env!("CARGO_PKG_VERSION"))
        }
    };
    let mut roff = Vec::new();
    clap_mangen::Man::new(page)
        .render(&mut roff)
        .map_err(|source| Error::Write { path: "standard output".into(), source })?;
    emit(&String::from_utf8_lossy(&roff))?;
    Ok(ExitCode::SUCCESS)
}

/// `--planets N` or `--planets A..B` (also `A..=B`), with `--planets-max`.
fn planets_range(planets: Option<&str>, planets_max: Option<u32>) -> Result<(Option<u32>, Option<u32>), UsageError> {
    let Some(text) = planets else { return Ok((None, planets_max)) };
    let bad =
        |message: &str| UsageError::BadFlag { flag: "--planets".into(), value: text.into(), message: message.into() };
    let num =
        |s: &str| s.trim().parse::<u32>().map_err(|_| bad("give a whole number of planets or a range such as 3..5"));
    match text.split_once("..") {
        None => Ok((Some(num(text)?), planets_max)),
        Some((a, b)) => {
            if planets_max.is_some() {
                return Err(bad("a range already gives the largest number; drop --planets-max"));
            }
            let (a, b) = (num(a)?, num(b.trim_start_matches('='))?);
            if b < a {
                return Err(bad("the range must rise, such as 3..5"));
            }
            Ok((Some(a), Some(b)))
        }
    }
}

/// `--objective`, `--phasing-preference`, `--spacing` of `teeth` onto the design.
fn apply_search_flags(d: &mut design::Design, args: &TeethArgs) {
    use cli::{PhasingPreference as P, Spacing as S, TeethObjective as T};
    use design::{PhasingPreference, SearchObjective, SpacingChoice};
    if let Some(p) = args.phasing_preference {
        d.planetary.phasing_preference = match p {
            P::LeastExcitation => PhasingPreference::LeastExcitation,
            P::InPhase => PhasingPreference::InPhase,
            P::CounterPhase => PhasingPreference::CounterPhase,
            P::Sequential => PhasingPreference::Sequential,
        };
    }
    if let Some(o) = args.objective {
        d.planetary.search_objective = match o {
            T::RatioError => SearchObjective::RatioError,
            T::Size => SearchObjective::Size,
            T::Strength => SearchObjective::Strength,
            T::Phasing => SearchObjective::Phasing,
            T::HuntingTooth => SearchObjective::HuntingTooth,
        };
    }
    if let Some(s) = args.spacing {
        d.planetary.spacing = match s {
            S::Equal => SpacingChoice::Equal,
            S::OpposedPairs => SpacingChoice::OpposedPairs,
            S::Any => SpacingChoice::Any,
        };
    }
}

fn apply_teeth_flags(
    d: &mut design::Design,
    ratio: Option<f64>,
    planets: Option<u32>,
    planets_max: Option<u32>,
    tolerance_pct: Option<f64>,
) -> Result<(), UsageError> {
    let bad = |flag: &str, value: String, message: &str| UsageError::BadFlag {
        flag: flag.into(),
        value,
        message: message.into(),
    };
    if let Some(r) = ratio {
        if !(r.is_finite() && r > 2.0 && r <= 20.0) {
            return Err(bad("--ratio", r.to_string(), "allowed (2, 20]"));
        }
        d.planetary.target_ratio = r;
    }
    if let Some(n) = planets {
        if !(1..=12).contains(&n) {
            return Err(bad("--planets", n.to_string(), "allowed 1 to 12"));
        }
        d.planetary.planets = n;
        d.planetary.planets_max = d.planetary.planets_max.max(n);
        if planets_max.is_none() {
            d.planetary.planets_max = n;
        }
    }
    if let Some(n) = planets_max {
        if !(d.planetary.planets..=12).contains(&n) {
            return Err(bad("--planets-max", n.to_string(), &format!("allowed {} to 12", d.planetary.planets)));
        }
        d.planetary.planets_max = n;
    }
    if let Some(t) = tolerance_pct {
        if !(t.is_finite() && t > 0.0 && t <= 20.0) {
            return Err(bad("--tolerance-pct", t.to_string(), "allowed (0, 20]"));
        }
        d.planetary.ratio_tolerance_pct = t;
    }
    // The search lists candidates; fixed tooth counts would end it at once.
    d.planetary.teeth = None;
    let size = d.planetary.search_size();
    if size > design::MAX_SEARCH_CANDIDATES {
        let flags =
            [("--ratio", ratio.map(|r| r.to_string())), ("--tolerance-pct", tolerance_pct.map(|t| t.to_string()))]
                .into_iter()
                .chain([
                    ("--planets", planets.map(|n| n.to_string())),
                    ("--planets-max", planets_max.map(|n| n.to_string())),
                ])
                .filter_map(|(f, v)| v.map(|v| format!("{f} {v}")))
                .collect::<Vec<_>>();
        return Err(bad(
            "teeth",
            if flags.is_empty() { "(the design's bounds)".into() } else { flags.join(" ") },
            &design::search_too_large(&d.planetary, size),
        ));
    }
    Ok(())
}

fn json_text(v: &serde_json::Value) -> String {
    let mut s = serde_json::to_string_pretty(v).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}

/// Writes to standard output. A closed pipe (`| head`) is the reader's choice and is ignored;
/// any other failure (a full disk, `> /dev/full`) loses the output and is an I/O error (exit 2).
fn emit(text: &str) -> Result<(), Error> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(Error::Write { path: "standard output".into(), source: e })
        }
        _ => Ok(()),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            let mut msg = format!("error: {e}");
            let mut src = e.source();
            while let Some(s) = src {
                msg.push_str(&format!(": {s}"));
                src = s.source();
            }
            let _ = writeln!(std::io::stderr(), "{msg}");
            ExitCode::from(2)
        }
    }
}

/// The kind of a design table that is not a drivetrain (`gear_pair`, `planetary_stage`).
fn other_kind(table: &toml::Table) -> Option<&'static str> {
    match design::kind_of(table) {
        k @ (design::Kind::GearPair | design::Kind::PlanetaryStage) => Some(k.as_str()),
        _ => None,
    }
}
