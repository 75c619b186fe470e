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

/// An error and its causes on one line, each cause once.
///
/// The library errors write their source into their own message ("x.mat: cannot read: No such
/// file or directory (os error 2)") and also return it as their `source`, so anyhow's `{:#}`
/// would print it twice; a context added on top may repeat a message the same way. A cause
/// already contained in the text so far is left out.
pub fn error_message(error: &anyhow::Error) -> String {
    let mut text = error.to_string();
    for cause in error.chain().skip(1) {
        let cause = cause.to_string();
        if !text.contains(&cause) {
            text.push_str(": ");
            text.push_str(&cause);
        }
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cause_already_in_the_message_is_not_repeated() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file (os error 2)");
        let inner = anyhow::Error::new(io)
            .context("runs/x/config.toml: cannot read: No such file (os error 2)");
        assert_eq!(
            error_message(&inner),
            "runs/x/config.toml: cannot read: No such file (os error 2)"
        );
        let outer = inner.context("cannot resume runs/x");
        assert_eq!(
            error_message(&outer),
            "cannot resume runs/x: runs/x/config.toml: cannot read: No such file (os error 2)"
        );
    }
}
