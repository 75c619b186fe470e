//! The trainer's side of the generated Solo momentum set: find the robot by name, generate the
//! store on first use with a progress bar on stderr, warn when the robot is not exactly symmetric,
//! and check an existing store against the experiment ([`mshgnn_data::solo`] does the work).

use crate::robots::load_robot;
use anyhow::Result;
use mshgnn_data::solo::{
    check_solo_store, store_exists, write_solo_store_with, Progress, SoloStore,
    ORBIT_DEFECT_TOLERANCE,
};
use std::path::{Path, PathBuf};

/// Samples shown with a progress bar from this many on.
const PROGRESS_FROM: usize = 20_000;

/// A progress bar on stderr for long generations (hidden below [`PROGRESS_FROM`] items, and
/// when stderr is not a terminal).
#[derive(Debug, Default)]
pub struct StderrProgress {
    bar: Option<indicatif::ProgressBar>,
}

impl Progress for StderrProgress {
    fn update(&mut self, what: &'static str, done: usize, total: usize) {
        let bar = self.bar.get_or_insert_with(|| {
            if total < PROGRESS_FROM {
                return indicatif::ProgressBar::hidden();
            }
            let bar = indicatif::ProgressBar::with_draw_target(
                Some(total as u64),
                indicatif::ProgressDrawTarget::stderr(),
            );
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{msg} [{bar:40}] {pos}/{len} ({per_sec}, {eta})",
            ) {
                bar.set_style(style.progress_chars("=> "));
            }
            bar.set_message(what);
            bar
        });
        bar.set_position(done as u64);
    }

    fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}

/// The most samples the Solo generator makes: ten times the paper's set (which
/// `preprocess` makes by default), a few hundred megabytes of store; more is refused before any
/// is allocated.
pub const MAX_SOLO_SAMPLES: usize = 1_000_000;

/// Refuses a sample count the generator cannot or should not make.
pub fn check_samples(samples: usize) -> Result<()> {
    anyhow::ensure!(
        (1..=MAX_SOLO_SAMPLES).contains(&samples),
        "{samples} samples: the Solo generator makes from 1 to {MAX_SOLO_SAMPLES}"
    );
    Ok(())
}

/// Makes sure `dir` holds the Solo store for `robot` (name or symmetry-file path, compared as
/// given), `samples` and `seed`: generates it when `dir/manifest.json` is missing, otherwise loads
/// and checks it (format, robot, generator settings, shapes, values, checksum). Returns `dir`.
pub fn ensure_solo_store(dir: &Path, robot: &str, samples: usize, seed: u64) -> Result<PathBuf> {
    check_samples(samples)?;
    if !store_exists(dir) {
        let loaded = load_robot(robot, None)?;
        eprintln!(
            "generating the generated-com store in {} ({samples} samples, seed {seed})",
            dir.display()
        );
        let (_, store) = write_solo_store_with(
            dir,
            &loaded,
            robot,
            samples,
            seed,
            &mut StderrProgress::default(),
        )?;
        warn_defect(&store);
        return Ok(dir.to_path_buf());
    }
    check_solo_store(dir, robot, samples, seed)?;
    Ok(dir.to_path_buf())
}

/// Prints a warning on stderr when the robot is not exactly symmetric under the group used for
/// the test orbit.
pub fn warn_defect(store: &SoloStore) {
    if store.orbit_defect > ORBIT_DEFECT_TOLERANCE {
        eprintln!(
            "warning: the robot is not exactly symmetric under {}: orbit labels differ from the \
             recomputed momentum by up to {:.2e} (relative)",
            store.group.key, store.orbit_defect
        );
    }
}
