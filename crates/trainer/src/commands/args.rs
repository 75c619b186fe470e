//! The flags several commands share: the backend, and how a training computes.

/// `--backend NAME`: a backend of [`mshgnn_model::Backend`], or the model crate's message naming
/// the ones there are.
pub fn parse_backend(name: &str) -> Result<mshgnn_model::Backend, String> {
    name.parse()
        .map_err(|e: mshgnn_model::ModelError| e.to_string())
}

/// The most threads `--threads` takes: far above the cores of one machine, and low enough that a
/// mistyped count is refused instead of spawning that many workers with their buffers.
pub const MAX_THREADS: usize = 256;

/// `--threads N`: from 0 (one per core) to [`MAX_THREADS`].
pub fn parse_threads(s: &str) -> Result<usize, String> {
    let n: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("\"{s}\" is not a whole number"))?;
    if n > MAX_THREADS {
        return Err(format!("{n}: at most {MAX_THREADS} (0 means one per core)"));
    }
    Ok(n)
}

/// A seed on the command line: at most `i64::MAX`, the largest integer the run's `config.toml`
/// holds ([`crate::experiment::MAX_SEED`]).
pub fn parse_seed(s: &str) -> Result<u64, String> {
    let n: u64 = s
        .trim()
        .parse()
        .map_err(|_| format!("\"{s}\" is not a whole number from 0"))?;
    if n > crate::experiment::MAX_SEED {
        return Err(format!(
            "{n}: at most {} (the largest integer a TOML config holds)",
            crate::experiment::MAX_SEED
        ));
    }
    Ok(n)
}

/// How a training computes: the flags `train` and `sweep` share.
#[derive(Debug, Clone, clap::Args)]
pub struct ComputeArgs {
    /// Backend: ndarray or flex.
    #[arg(long, default_value = "ndarray", value_parser = parse_backend)]
    pub backend: mshgnn_model::Backend,
    /// Gradients: fused (the hand-written pass) or autodiff (Burn's graph on the backend).
    #[arg(long, value_enum, default_value_t = crate::engine::Engine::default())]
    pub engine: crate::engine::Engine,
    /// Threads of the fused pass, each on a share of every batch (0: one per core).
    #[arg(long, default_value_t = 0, value_parser = parse_threads)]
    pub threads: usize,
}

/// The command line's defaults (`--backend ndarray`, the default engine, one thread per core),
/// read from the flags' own declarations, so a caller without a command line (the Python
/// module's `train`) computes as `mshgnn train` does with no flags.
impl Default for ComputeArgs {
    fn default() -> Self {
        #[derive(clap::Parser)]
        struct Defaults {
            #[command(flatten)]
            compute: ComputeArgs,
        }
        // No arguments: every field takes its declared default, which parses by construction.
        <Defaults as clap::Parser>::try_parse_from(["mshgnn"])
            .map(|d| d.compute)
            .expect("the compute flags' declared defaults parse")
    }
}
