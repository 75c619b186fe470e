//! A C ABI over [`mshgnn_model::Predictor`]: a trained run folder loaded once behind an opaque
//! handle, physical windows in, physical predictions out (docs/bindings.md).
//!
//! No logic lives here, only conversion and error mapping. Every entry point checks its
//! pointers for NULL and its lengths before a slice is made, and runs inside `catch_unwind`, so
//! no panic crosses the boundary (an unwind out of an `extern "C"` function aborts the process:
//! the Rust Reference, "Functions", on the `extern` function qualifier).
//! After the first call, `mshgnn_predict` allocates nothing on a graph network: the
//! [`Predictor`] keeps its buffers.
//!
//! The header `include/mshgnn.h` is generated from this file by cbindgen and committed; a test
//! checks it is current.

use mshgnn_model::{ModelError, Predictor};
use std::ffi::{c_char, c_int, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

mod message;

use message::report;
pub use message::{error_chain, write_message_into};

/// What `mshgnn_predict` returns: 0 on success, a negative code otherwise (the message, when an
/// error buffer was given, says which argument or window).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MshgnnStatus {
    /// Success.
    Ok = 0,
    /// A NULL handle or pointer, or a batch of zero windows.
    BadArgument = -1,
    /// `out_len` is not `batch * mshgnn_n_out(h)`, or `batch * mshgnn_window_len(h)` overflows.
    WrongLength = -2,
    /// An input or a prediction is NaN or infinite; the message names the window.
    NonFinite = -3,
    /// Anything else, a panic caught at the boundary included.
    Internal = -4,
}

/// A loaded predictor and the C strings of its column names, owned by the handle.
pub struct MshgnnPredictor {
    predictor: Predictor,
    inputs: Vec<CString>,
    outputs: Vec<CString>,
    units: Vec<CString>,
    frames: Vec<Option<CString>>,
}

impl MshgnnPredictor {
    /// Wraps `predictor`, turning its names into C strings.
    ///
    /// # Errors
    ///
    /// The name that holds a NUL byte (a robot file may name a joint so), which C cannot hold.
    pub fn new(predictor: Predictor) -> Result<Self, String> {
        let c =
            |s: &str| CString::new(s).map_err(|_| format!("column name {s:?} holds a NUL byte"));
        let inputs = predictor
            .input_columns()
            .iter()
            .map(|s| c(s))
            .collect::<Result<_, _>>()?;
        let cols = predictor.columns();
        let outputs = cols.iter().map(|o| c(&o.name)).collect::<Result<_, _>>()?;
        let units = cols
            .iter()
            .map(|o| c(o.unit.symbol()))
            .collect::<Result<_, _>>()?;
        let frames = cols
            .iter()
            .map(|o| o.frame.map(c).transpose())
            .collect::<Result<_, _>>()?;
        Ok(Self {
            predictor,
            inputs,
            outputs,
            units,
            frames,
        })
    }

    /// The predictor inside.
    pub fn predictor(&self) -> &Predictor {
        &self.predictor
    }
}

/// Runs `f`, turning a panic into `fallback` (and its message into `err`).
fn guard<T>(err: *mut c_char, err_len: usize, fallback: T, f: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => v,
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            // SAFETY: `err` and `err_len` are the caller's, under the contract of the entry
            // point that called `guard` (NULL or writable for `err_len` bytes).
            unsafe { report(err, err_len, &format!("internal error: panic: {what}")) };
            fallback
        }
    }
}

/// Loads the trained run folder (or a `.bpk` weights file inside one) at `path`, refusing files
/// changed since training.
///
/// Returns the handle, or NULL with the reason written to `err` (NUL-terminated, cut to
/// `err_len` bytes; `err` may be NULL). Free the handle with `mshgnn_free`.
///
/// # Safety
///
/// `path` is NULL or a NUL-terminated string; `err` is NULL or writable for `err_len` bytes.
#[no_mangle]
pub unsafe extern "C" fn mshgnn_load(
    path: *const c_char,
    err: *mut c_char,
    err_len: usize,
) -> *mut MshgnnPredictor {
    guard(err, err_len, std::ptr::null_mut(), || {
        let fail = |msg: &str| {
            // SAFETY: `err`/`err_len` as this function's contract says.
            unsafe { report(err, err_len, msg) };
            std::ptr::null_mut()
        };
        if path.is_null() {
            return fail("mshgnn_load: path is NULL");
        }
        // SAFETY: `path` is not NULL, and the caller promises a NUL-terminated string.
        let path = unsafe { CStr::from_ptr(path) };
        let Ok(path) = path.to_str() else {
            return fail(&format!(
                "{}: the path is not UTF-8",
                path.to_string_lossy()
            ));
        };
        match Predictor::load(Path::new(path)).map_err(|e| error_chain(&e)) {
            Ok(p) => match MshgnnPredictor::new(p) {
                Ok(h) => Box::into_raw(Box::new(h)),
                Err(msg) => fail(&format!("{path}: {msg}")),
            },
            Err(msg) => fail(&msg),
        }
    })
}

/// The message of this thread's last failed call (`mshgnn_load` returning NULL, `mshgnn_predict`
/// returning non-zero), also when it was given no `err` buffer; an empty string before any.
///
/// The string belongs to the library and stays valid until the next failure on this thread.
#[no_mangle]
pub extern "C" fn mshgnn_last_error() -> *const c_char {
    message::last_error()
}

/// Frees a handle from `mshgnn_load`; NULL is ignored. The strings it gave are freed with it.
///
/// # Safety
///
/// `h` is NULL or a handle from `mshgnn_load` not freed before.
#[no_mangle]
pub unsafe extern "C" fn mshgnn_free(h: *mut MshgnnPredictor) {
    guard(std::ptr::null_mut(), 0, (), || {
        if !h.is_null() {
            // SAFETY: `h` came from `Box::into_raw` in `mshgnn_load` and is freed once.
            drop(unsafe { Box::from_raw(h) });
        }
    })
}

/// The handle behind `h`, or None for NULL.
///
/// # Safety
///
/// `h` is NULL or a live handle from `mshgnn_load`.
unsafe fn handle<'a>(h: *const MshgnnPredictor) -> Option<&'a MshgnnPredictor> {
    // SAFETY: a live handle points to a `MshgnnPredictor` that `mshgnn_free` has not dropped.
    unsafe { h.as_ref() }
}

/// A number of the handle, 0 for NULL.
///
/// # Safety
///
/// As [`handle`].
unsafe fn size_of_handle(h: *const MshgnnPredictor, f: fn(&Predictor) -> usize) -> usize {
    guard(std::ptr::null_mut(), 0, 0, || {
        // SAFETY: the caller's contract.
        unsafe { handle(h) }.map_or(0, |h| f(&h.predictor))
    })
}

/// Time steps per window; 0 for a NULL handle.
///
/// # Safety
///
/// `h` is NULL or a live handle from `mshgnn_load`.
#[no_mangle]
pub unsafe extern "C" fn mshgnn_history(h: *const MshgnnPredictor) -> usize {
    // SAFETY: this function's contract.
    unsafe { size_of_handle(h, Predictor::history) }
}

/// Columns per time step (see `mshgnn_input_column`); 0 for a NULL handle.
///
/// # Safety
///
/// `h` is NULL or a live handle from `mshgnn_load`.
#[no_mangle]
pub unsafe extern "C" fn mshgnn_width(h: *const MshgnnPredictor) -> usize {
    // SAFETY: this function's contract.
    unsafe { size_of_handle(h, Predictor::width) }
}

/// Floats per window: `history * width`, time-major; 0 for a NULL handle.
///
/// # Safety
///
/// `h` is NULL or a live handle from `mshgnn_load`.
#[no_mangle]
pub unsafe extern "C" fn mshgnn_window_len(h: *const MshgnnPredictor) -> usize {
    // SAFETY: this function's contract.
    unsafe { size_of_handle(h, Predictor::window_len) }
}

/// Floats of prediction per window (see `mshgnn_output_column`); 0 for a NULL handle.
///
/// # Safety
///
/// `h` is NULL or a live handle from `mshgnn_load`.
#[no_mangle]
pub unsafe extern "C" fn mshgnn_n_out(h: *const MshgnnPredictor) -> usize {
    // SAFETY: this function's contract.
    unsafe { size_of_handle(h, Predictor::n_out) }
}

/// String `i` of one of the handle's lists, NULL out of range or for a NULL handle.
///
/// # Safety
///
/// As [`handle`].
unsafe fn name_of(
    h: *const MshgnnPredictor,
    i: usize,
    list: fn(&MshgnnPredictor) -> &[CString],
) -> *const c_char {
    guard(std::ptr::null_mut(), 0, std::ptr::null(), || {
        // SAFETY: the caller's contract.
        unsafe { handle(h) }
            .and_then(|h| list(h).get(i))
            .map_or(std::ptr::null(), |s| s.as_ptr())
    })
}

/// The name of column `i` of one time step (`q.FL_hip_joint`, `imu_acc.x`, ...), owned by the
/// handle until `mshgnn_free`; NULL when `i >= mshgnn_width(h)` or `h` is NULL.
///
/// # Safety
///
/// `h` is NULL or a live handle from `mshgnn_load`.
#[no_mangle]
pub unsafe extern "C" fn mshgnn_input_column(h: *const MshgnnPredictor, i: usize) -> *const c_char {
    // SAFETY: this function's contract.
    unsafe { name_of(h, i, |h| &h.inputs) }
}

/// The name of output `i` (`FL_foot.contact_prob`, `momentum.lin_x`, ...), owned by the handle;
/// NULL when `i >= mshgnn_n_out(h)` or `h` is NULL.
///
/// # Safety
///
/// `h` is NULL or a live handle from `mshgnn_load`.
#[no_mangle]
pub unsafe extern "C" fn mshgnn_output_column(
    h: *const MshgnnPredictor,
    i: usize,
) -> *const c_char {
    // SAFETY: this function's contract.
    unsafe { name_of(h, i, |h| &h.outputs) }
}

/// The unit of output `i` (`probability`, `state`, `N`, `kg m/s`, `kg m^2/s`), owned by the
/// handle; NULL when `i >= mshgnn_n_out(h)` or `h` is NULL.
///
/// # Safety
///
/// `h` is NULL or a live handle from `mshgnn_load`.
#[no_mangle]
pub unsafe extern "C" fn mshgnn_output_unit(h: *const MshgnnPredictor, i: usize) -> *const c_char {
    // SAFETY: this function's contract.
    unsafe { name_of(h, i, |h| &h.units) }
}

/// The frame of output `i` (`base`, `world`), owned by the handle; NULL for a quantity without
/// a frame (a contact probability), when `i >= mshgnn_n_out(h)` or `h` is NULL.
///
/// # Safety
///
/// `h` is NULL or a live handle from `mshgnn_load`.
#[no_mangle]
pub unsafe extern "C" fn mshgnn_output_frame(h: *const MshgnnPredictor, i: usize) -> *const c_char {
    guard(std::ptr::null_mut(), 0, std::ptr::null(), || {
        // SAFETY: this function's contract.
        unsafe { handle(h) }
            .and_then(|h| h.frames.get(i))
            .and_then(Option::as_ref)
            .map_or(std::ptr::null(), |s| s.as_ptr())
    })
}

/// Predicts `batch` windows, `[batch, history, width]` row-major in physical units, into
/// `out`, `[batch, n_out]` row-major in physical units.
///
/// Returns `MSHGNN_STATUS_OK` (0) or a negative `MshgnnStatus` with the reason written to `err`
/// (NUL-terminated, cut to `err_len` bytes; `err` may be NULL). On an error `out` is left as it
/// was. After the first call it allocates nothing on a graph network.
///
/// # Safety
///
/// `h` is NULL or a live handle from `mshgnn_load`, not used by another thread during the call;
/// `windows` is NULL or readable for `batch * mshgnn_window_len(h)` floats; `out` is NULL or
/// writable for `out_len` floats; `err` is NULL or writable for `err_len` bytes.
#[no_mangle]
pub unsafe extern "C" fn mshgnn_predict(
    h: *mut MshgnnPredictor,
    windows: *const f32,
    batch: usize,
    out: *mut f32,
    out_len: usize,
    err: *mut c_char,
    err_len: usize,
) -> c_int {
    guard(err, err_len, MshgnnStatus::Internal as c_int, || {
        let fail = |status: MshgnnStatus, msg: &str| {
            // SAFETY: `err`/`err_len` as this function's contract says.
            unsafe { report(err, err_len, msg) };
            status as c_int
        };
        // SAFETY: `h` is NULL or a live handle no other thread uses now (the contract).
        let Some(h) = (unsafe { h.as_mut() }) else {
            return fail(MshgnnStatus::BadArgument, "mshgnn_predict: handle is NULL");
        };
        if windows.is_null() || out.is_null() {
            let which = if windows.is_null() { "windows" } else { "out" };
            return fail(
                MshgnnStatus::BadArgument,
                &format!("mshgnn_predict: {which} is NULL"),
            );
        }
        if batch == 0 {
            return fail(MshgnnStatus::BadArgument, "mshgnn_predict: batch is 0");
        }
        let p = &mut h.predictor;
        let (window_len, n_out) = (p.window_len(), p.n_out());
        let (Some(in_len), Some(want_out)) =
            (batch.checked_mul(window_len), batch.checked_mul(n_out))
        else {
            return fail(
                MshgnnStatus::WrongLength,
                &format!("mshgnn_predict: batch {batch} is too large"),
            );
        };
        if out_len != want_out {
            return fail(
                MshgnnStatus::WrongLength,
                &format!(
                    "mshgnn_predict: out_len is {out_len}, expected batch x n_out = {batch} x {n_out} = {want_out}"
                ),
            );
        }
        // SAFETY: `windows` is not NULL and the caller promises `batch * window_len` readable
        // floats (the product did not overflow); nothing writes to them during the call.
        let input = unsafe { std::slice::from_raw_parts(windows, in_len) };
        match p.predict_flat(input) {
            Ok(pred) => {
                // SAFETY: `out` is not NULL and the caller promises `out_len` writable floats,
                // which is `pred.len()`; it cannot overlap the Predictor's own buffer.
                let dst = unsafe { std::slice::from_raw_parts_mut(out, out_len) };
                dst.copy_from_slice(pred);
                MshgnnStatus::Ok as c_int
            }
            Err(e) => {
                let status = match &e {
                    ModelError::NonFinite { .. } | ModelError::NonFiniteInput { .. } => {
                        MshgnnStatus::NonFinite
                    }
                    ModelError::EmptyBatch | ModelError::WindowLength { .. } => {
                        MshgnnStatus::WrongLength
                    }
                    _ => MshgnnStatus::Internal,
                };
                fail(status, &error_chain(&e))
            }
        }
    })
}
