//! The flags several commands share: the backend, and how a training computes.

/// `--backend NAME`: a backend of [`mshgnn_model::Backend`], or the model crate's message naming
/// the ones there are.
pub fn parse_backend(name: &str) -> Result<mshgnn_model::Backend, String> {
    name.parse()
        .map_err(|e: mshgnn_model::ModelError| e.to_string())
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
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
}
