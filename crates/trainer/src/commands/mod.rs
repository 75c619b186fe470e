//! One module per `mshgnn` subcommand.

pub mod bench;
pub mod check;
pub mod detect_symmetry;
pub mod eval;
pub mod graph;
pub mod params;
pub mod preprocess;
pub mod report;
pub mod robot;
pub mod simulate;
pub mod sweep;
pub mod train;
