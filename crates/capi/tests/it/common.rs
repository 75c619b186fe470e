//! The tiny trained run folder the tests load, and calls into the C API from Rust.

use mshgnn_capi::MshgnnPredictor;
use std::ffi::{c_char, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The committed tiny run folder: a momentum MS-HGNN on Solo under C2, history 1 (input and
/// target standardisation on both sides), trained one epoch by `mshgnn train --config
/// tests/fixtures/tiny-com-solo-c2.toml`, without its last-epoch and optimiser files (as
/// scripts/make-models.sh ships models).
pub fn run_folder() -> &'static Path {
    static RUN: OnceLock<PathBuf> = OnceLock::new();
    RUN.get_or_init(|| {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/tiny-com-solo-c2")
    })
}

/// `batch` windows of `len` values, deterministic, in [-1, 1].
pub fn windows(batch: usize, len: usize) -> Vec<f32> {
    let mut state = 0x2545_f491_u32;
    (0..batch * len)
        .map(|_| {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (state >> 8) as f32 / (1u32 << 23) as f32 - 1.0
        })
        .collect()
}

/// `mshgnn_load` on `path`: the handle or the message.
pub fn load(path: &Path) -> Result<*mut MshgnnPredictor, String> {
    let c = CString::new(path.to_str().expect("UTF-8 path")).expect("no NUL");
    let mut err = [0 as c_char; 512];
    // SAFETY: `c` is a C string; `err` is a local buffer of its length.
    let h = unsafe { mshgnn_capi::mshgnn_load(c.as_ptr(), err.as_mut_ptr(), err.len()) };
    if h.is_null() {
        Err(message(&err))
    } else {
        Ok(h)
    }
}

/// The C string in `err`.
pub fn message(err: &[c_char]) -> String {
    // SAFETY: the C API NUL-terminates what it writes into a buffer of non-zero length.
    unsafe { CStr::from_ptr(err.as_ptr()) }
        .to_string_lossy()
        .into_owned()
}
