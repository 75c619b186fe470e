//! Writing results: exactly one JSON object on stdout (files are written atomically with
//! [`mshgnn_data::write_atomic`]).

use anyhow::Result;
use std::io::Write;

/// Prints one JSON object on stdout.
pub fn print_json(value: &serde_json::Value) -> Result<()> {
    let mut out = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut out, value)?;
    writeln!(out)?;
    Ok(())
}
