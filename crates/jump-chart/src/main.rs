//! `jump-chart validation SUMMARY.csv -o DIR`: error-against-run-time figures.

use std::path::PathBuf;

use anyhow::Result;
use clap::{Parser, Subcommand};

/// SVG figures for the SPH hydraulic-jump study.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// One log-log figure of error against wall time per validation case.
    Validation {
        /// reports/validation/summary.csv
        summary: PathBuf,
        /// Output folder.
        #[arg(short, long)]
        out: PathBuf,
    },
}

fn main() -> Result<()> {
    match Args::parse().command {
        Command::Validation { summary, out } => {
            let rows = jump_chart::read_summary(&summary)?;
            for path in jump_chart::write_validation_figures(&rows, &out)? {
                eprintln!("wrote {}", path.display());
            }
        }
    }
    Ok(())
}
