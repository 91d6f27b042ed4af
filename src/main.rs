//! The coupler-design binary: parses arguments, calls the library, prints, picks the exit code
//! (0 every check passed, 1 computed but a check failed, 2 bad input, usage or I/O).

mod cli;

use std::error::Error as _;
use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

use cli::{Cli, Command, Format};
use coupler_design::{analyse, design, error::Error, report};

fn run(cli: Cli) -> Result<ExitCode, Error> {
    match cli.command {
        Command::Loads { design: path, format } => {
            let a = analyse(design::load(&path)?);
            let shown = path.display().to_string();
            match format {
                Format::Text => emit(&report::terminal::loads(&a, &shown)),
                Format::Json => emit(&json_text(&report::json::document(&a, &shown))),
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Check { design: path, format } => {
            let a = analyse(design::load(&path)?);
            let shown = path.display().to_string();
            match format {
                Format::Text => emit(&report::terminal::check(&a, &shown)),
                Format::Json => emit(&json_text(&report::json::document(&a, &shown))),
            }
            Ok(if a.pass() { ExitCode::SUCCESS } else { ExitCode::from(1) })
        }
    }
}

fn json_text(v: &serde_json::Value) -> String {
    let mut s = serde_json::to_string_pretty(v).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}

fn emit(text: &str) {
    // A closed pipe (`| head`) is not an error worth a panic.
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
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
            eprintln!("{msg}");
            ExitCode::from(2)
        }
    }
}
