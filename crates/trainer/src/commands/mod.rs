//! One module per `mshgnn` subcommand, and `args` for the flags several of them share.

pub mod args;
pub mod bench;
pub mod check;
pub mod detect_symmetry;
pub mod eval;
pub mod export;
pub mod graph;
pub mod import;
pub mod params;
pub mod predict;
pub mod preprocess;
pub mod report;
pub mod robot;
pub mod simulate;
pub mod sweep;
pub mod train;
