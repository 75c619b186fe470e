//! What makes a result traceable: the resolved config, seed, data checksum, version, git commit,
//! start and end times. Saved as `run.json` in the run folder; `eval` prints it with the metrics.

use serde::{Deserialize, Serialize};
use std::time::{SystemTime, UNIX_EPOCH};

/// The run record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunInfo {
    /// Experiment name.
    pub experiment: String,
    /// The experiment file it came from.
    pub config_file: String,
    /// Seed of weights and batch order.
    pub seed: u64,
    /// The data store folder.
    pub data: String,
    /// SHA-256 checksum of the data store (from its manifest).
    pub data_checksum: String,
    /// `mshgnn` version.
    pub version: String,
    /// Git commit the binary was built from, when built from a checkout.
    pub git_commit: Option<String>,
    /// Backend used.
    pub backend: mshgnn_model::Backend,
    /// Where the gradients came from (`fused` or `autodiff`; absent in older runs).
    #[serde(default)]
    pub engine: Option<String>,
    /// Threads of the fused engine's pass (its weights' bytes depend on the count; absent in
    /// older runs and for Burn's engine).
    #[serde(default)]
    pub threads: Option<usize>,
    /// Parameters of the model.
    pub params: usize,
    /// Start time (UTC, ISO 8601).
    pub started: String,
    /// End time, once finished.
    pub finished: Option<String>,
    /// Epochs run.
    pub epochs_run: usize,
    /// Epoch (1-based) of the best validation loss.
    pub best_epoch: Option<usize>,
    /// Best validation loss.
    pub best_val_loss: Option<f64>,
    /// Why training stopped (`epochs`, `early-stopping`).
    pub stopped: Option<String>,
    /// Training windows used, validation windows, test windows.
    pub windows: [usize; 3],
    /// The training store's sample rate (absent in older runs and for generated stores):
    /// `predict` refuses a log at another rate, whose windows would span another time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_hz: Option<f64>,
}

/// The git commit baked in at build time, if any.
pub fn git_commit() -> Option<String> {
    option_env!("MSHGNN_GIT_COMMIT")
        .filter(|s| !s.is_empty())
        .map(str::to_string)
}

/// The current time as `YYYY-MM-DDThh:mm:ssZ`.
pub fn now_utc() -> String {
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}
