//! Writing results: exactly one JSON object on stdout (files are written atomically with
//! [`mshgnn_data::write_atomic`]). Standard output may be a closed pipe (`mshgnn graph | head -c1`)
//! or a full disk: writing to it is an error reported like any other, never a panic, which is
//! what `println!` does.

use anyhow::{Context, Result};
use std::io::Write;

/// `println!` that returns from the enclosing function with an error when standard output
/// cannot be written.
#[macro_export]
macro_rules! outln {
    () => {
        $crate::output::write_line(format_args!(""))?
    };
    ($($arg:tt)*) => {
        $crate::output::write_line(format_args!($($arg)*))?
    };
}

/// `print!` that returns from the enclosing function with an error when standard output cannot
/// be written.
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::output::write(format_args!($($arg)*))?
    };
}

/// Writes to stdout.
pub fn write(args: std::fmt::Arguments<'_>) -> Result<()> {
    std::io::stdout()
        .lock()
        .write_fmt(args)
        .context("cannot write to standard output")
}

/// Writes one line to stdout.
pub fn write_line(args: std::fmt::Arguments<'_>) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_fmt(args)
        .and_then(|()| writeln!(out))
        .context("cannot write to standard output")
}

/// Prints one JSON object on stdout.
pub fn print_json(value: &serde_json::Value) -> Result<()> {
    let mut out = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut out, value)
        .map_err(std::io::Error::from)
        .and_then(|()| writeln!(out))
        .and_then(|()| out.flush())
        .context("cannot write to standard output")
}

/// Flushes stdout at exit, reporting a write that failed there.
pub fn flush() -> Result<()> {
    std::io::stdout()
        .flush()
        .context("cannot write to standard output")
}
