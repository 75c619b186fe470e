//! Bad arguments come back as status codes and messages, never a crash.

use super::common::{load, message, run_folder, windows};
use mshgnn_capi::{
    mshgnn_free, mshgnn_history, mshgnn_input_column, mshgnn_n_out, mshgnn_output_column,
    mshgnn_output_frame, mshgnn_output_unit, mshgnn_predict, mshgnn_width, mshgnn_window_len,
    MshgnnStatus,
};
use std::ffi::{c_char, CStr};

/// `mshgnn_predict` on a live handle: the status and the message.
fn predict(
    h: *mut mshgnn_capi::MshgnnPredictor,
    input: &[f32],
    batch: usize,
    out: &mut [f32],
) -> (i32, String) {
    let mut err = [0 as c_char; 256];
    // SAFETY: `h` is live; the slices are what their lengths say.
    let rc = unsafe {
        mshgnn_predict(
            h,
            input.as_ptr(),
            batch,
            out.as_mut_ptr(),
            out.len(),
            err.as_mut_ptr(),
            err.len(),
        )
    };
    (rc, message(&err))
}

#[test]
fn a_null_handle_gives_zeros_nulls_and_a_bad_argument() {
    let null = std::ptr::null_mut();
    // SAFETY: NULL is a valid argument to every entry point.
    unsafe {
        assert_eq!(mshgnn_history(null), 0);
        assert_eq!(mshgnn_width(null), 0);
        assert_eq!(mshgnn_window_len(null), 0);
        assert_eq!(mshgnn_n_out(null), 0);
        assert!(mshgnn_input_column(null, 0).is_null());
        assert!(mshgnn_output_column(null, 0).is_null());
        assert!(mshgnn_output_unit(null, 0).is_null());
        mshgnn_free(null);
    }
    let (rc, msg) = predict(null, &[0.0; 4], 1, &mut [0.0; 4]);
    assert_eq!(rc, MshgnnStatus::BadArgument as i32);
    assert_eq!(msg, "mshgnn_predict: handle is NULL");
}

#[test]
fn null_buffers_and_an_empty_batch_are_bad_arguments() {
    let h = load(run_folder()).unwrap();
    let mut err = [0 as c_char; 256];
    // SAFETY: `h` is live; NULL windows and out are allowed and refused.
    let rc = unsafe {
        mshgnn_predict(
            h,
            std::ptr::null(),
            1,
            std::ptr::null_mut(),
            0,
            err.as_mut_ptr(),
            err.len(),
        )
    };
    assert_eq!(rc, MshgnnStatus::BadArgument as i32);
    assert_eq!(message(&err), "mshgnn_predict: windows is NULL");
    // SAFETY: NULL error buffers are allowed.
    let rc = unsafe {
        mshgnn_predict(
            h,
            [0.0f32].as_ptr(),
            1,
            std::ptr::null_mut(),
            0,
            std::ptr::null_mut(),
            0,
        )
    };
    assert_eq!(rc, MshgnnStatus::BadArgument as i32);
    let (rc, msg) = predict(h, &[0.0], 0, &mut [0.0]);
    assert_eq!(rc, MshgnnStatus::BadArgument as i32);
    assert_eq!(msg, "mshgnn_predict: batch is 0");
    // SAFETY: `h` is live and freed once.
    unsafe { mshgnn_free(h) };
}

#[test]
fn a_wrong_out_length_or_an_overflowing_batch_is_refused_before_reading() {
    let h = load(run_folder()).unwrap();
    // SAFETY: `h` is live.
    let (len, n_out) = unsafe { (mshgnn_window_len(h), mshgnn_n_out(h)) };
    let input = windows(2, len);
    let mut out = vec![7.0; 2 * n_out + 1];
    let (rc, msg) = predict(h, &input, 2, &mut out);
    assert_eq!(rc, MshgnnStatus::WrongLength as i32);
    assert_eq!(
        msg,
        format!(
            "mshgnn_predict: out_len is {}, expected batch x n_out = 2 x {n_out} = {}",
            2 * n_out + 1,
            2 * n_out
        )
    );
    assert!(out.iter().all(|&v| v == 7.0), "out untouched on an error");
    // A batch whose size overflows is refused before a slice is made over `windows`.
    let (rc, msg) = predict(h, &input, usize::MAX, &mut out);
    assert_eq!(rc, MshgnnStatus::WrongLength as i32);
    assert!(msg.contains("too large"), "{msg}");
    // SAFETY: `h` is live and freed once.
    unsafe { mshgnn_free(h) };
}

#[test]
fn a_nan_input_gives_non_finite_naming_the_window() {
    let h = load(run_folder()).unwrap();
    // SAFETY: `h` is live.
    let (len, n_out) = unsafe { (mshgnn_window_len(h), mshgnn_n_out(h)) };
    let mut input = windows(3, len);
    input[len + 1] = f32::NAN;
    let mut out = vec![0.0; 3 * n_out];
    let (rc, msg) = predict(h, &input, 3, &mut out);
    assert_eq!(rc, MshgnnStatus::NonFinite as i32, "{msg}");
    assert!(msg.contains("window 1"), "{msg}");
    // The handle still works after an error.
    input[len + 1] = 0.0;
    assert_eq!(predict(h, &input, 3, &mut out).0, MshgnnStatus::Ok as i32);
    // SAFETY: `h` is live and freed once.
    unsafe { mshgnn_free(h) };
}

#[test]
fn a_bad_path_gives_null_and_a_message_naming_the_file() {
    let missing = run_folder().with_file_name("no-such-run");
    let msg = load(&missing).unwrap_err();
    assert!(msg.contains(missing.to_str().unwrap()), "{msg}");
    // A message longer than the buffer is cut, NUL-terminated, inside it.
    let c = std::ffi::CString::new(missing.to_str().unwrap()).unwrap();
    let mut err = [0x55 as c_char; 12];
    // SAFETY: `c` is a C string; `err` is a local buffer of its length.
    let h = unsafe { mshgnn_capi::mshgnn_load(c.as_ptr(), err.as_mut_ptr(), err.len()) };
    assert!(h.is_null());
    assert_eq!(message(&err).len(), 11);
    // SAFETY: a NULL path is allowed and refused.
    let h = unsafe { mshgnn_capi::mshgnn_load(std::ptr::null(), err.as_mut_ptr(), err.len()) };
    assert!(h.is_null());
}

#[test]
fn a_changed_file_in_the_run_folder_is_refused_with_its_name() {
    let copy = tempfile::tempdir().unwrap();
    let src = run_folder();
    copy_dir(src, copy.path());
    let config = copy.path().join("config.toml");
    let mut text = std::fs::read_to_string(&config).unwrap();
    text.push_str("\n# edited\n");
    std::fs::write(&config, text).unwrap();
    let msg = load(copy.path()).unwrap_err();
    assert!(msg.contains("config.toml"), "{msg}");
}

fn copy_dir(from: &std::path::Path, to: &std::path::Path) {
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            std::fs::create_dir_all(&target).unwrap();
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

#[test]
fn columns_are_the_predictors_and_out_of_range_is_null() {
    let h = load(run_folder()).unwrap();
    let s = |p: *const c_char| {
        // SAFETY: a non-NULL string from the handle, live until `mshgnn_free`.
        unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string()
    };
    // SAFETY: `h` is live for the block.
    unsafe {
        assert_eq!(s(mshgnn_output_column(h, 0)), "momentum.lin_x");
        assert_eq!(s(mshgnn_output_unit(h, 0)), "kg m/s");
        assert_eq!(s(mshgnn_output_unit(h, 3)), "kg m^2/s");
        assert_eq!(s(mshgnn_output_frame(h, 3)), "base");
        assert!(mshgnn_output_column(h, mshgnn_n_out(h)).is_null());
        assert!(mshgnn_input_column(h, mshgnn_width(h)).is_null());
        assert!(s(mshgnn_input_column(h, 0)).starts_with("q."));
        mshgnn_free(h);
    }
}

/// `mshgnn_last_error()` as a C string.
fn last_error() -> String {
    // SAFETY: the library returns a NUL-terminated string valid until this thread's next failure.
    unsafe { CStr::from_ptr(mshgnn_capi::mshgnn_last_error()) }
        .to_string_lossy()
        .into_owned()
}

#[test]
fn the_last_error_names_the_failure_without_an_err_buffer() {
    // On a thread of its own, whose last error starts empty.
    std::thread::spawn(last_error_on_a_fresh_thread)
        .join()
        .unwrap();
}

fn last_error_on_a_fresh_thread() {
    assert_eq!(last_error(), "");
    let missing = run_folder().with_file_name("no-such-run-either");
    let c = std::ffi::CString::new(missing.to_str().unwrap()).unwrap();
    // SAFETY: `c` is a C string; a NULL err buffer is allowed.
    let h = unsafe { mshgnn_capi::mshgnn_load(c.as_ptr(), std::ptr::null_mut(), 0) };
    assert!(h.is_null());
    assert!(
        last_error().contains("no-such-run-either"),
        "{}",
        last_error()
    );

    let h = load(run_folder()).unwrap();
    // SAFETY: `h` is live; sizes with a live handle.
    let (len, n_out) = unsafe { (mshgnn_window_len(h), mshgnn_n_out(h)) };
    let input = windows(1, len);
    let mut out = vec![0.0; n_out + 1];
    // SAFETY: `h` is live; the slices are what their lengths say; a NULL err buffer is allowed.
    let rc = unsafe {
        mshgnn_predict(
            h,
            input.as_ptr(),
            1,
            out.as_mut_ptr(),
            out.len(),
            std::ptr::null_mut(),
            0,
        )
    };
    assert_eq!(rc, MshgnnStatus::WrongLength as i32);
    assert!(last_error().contains("out_len"), "{}", last_error());
    // A success leaves the last failure's message as it was.
    let (rc, _) = predict(h, &input, 1, &mut out[..n_out]);
    assert_eq!(rc, MshgnnStatus::Ok as i32);
    assert!(last_error().contains("out_len"));
    // SAFETY: `h` is live and freed once.
    unsafe { mshgnn_free(h) };
}
