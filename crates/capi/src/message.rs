//! Error messages into a caller's buffer: the pure-Rust half ([`fill`], checked by Miri where a
//! nightly with Miri is installed) and the pointer half.

use std::cell::RefCell;
use std::ffi::{c_char, CString};

pub use mshgnn_model::error::error_chain;

/// Writes `msg` into `dst` as a C string: at most `dst.len() - 1` bytes, cut at a UTF-8
/// character boundary, then a NUL (C11 7.24.1: a string is terminated by the first null
/// character). An interior NUL in `msg` ends the string there, as C would read it. Returns the
/// bytes written before the NUL; nothing is written into an empty `dst`.
pub fn fill(dst: &mut [u8], msg: &str) -> usize {
    let Some(room) = dst.len().checked_sub(1) else {
        return 0;
    };
    let mut n = msg.len().min(room);
    while !msg.is_char_boundary(n) {
        n -= 1;
    }
    dst[..n].copy_from_slice(&msg.as_bytes()[..n]);
    dst[n] = 0;
    n
}

/// Writes `msg` into the caller's buffer `err` of `err_len` bytes (see [`fill`]); nothing when
/// `err` is NULL or `err_len` is 0.
///
/// # Safety
///
/// `err` is NULL or writable for `err_len` bytes, and nothing else reads or writes them during
/// the call.
pub unsafe fn write_message_into(err: *mut c_char, err_len: usize, msg: &str) {
    if err.is_null() || err_len == 0 {
        return;
    }
    // SAFETY: `err` is not NULL and the caller promises `err_len` writable bytes that nothing
    // else touches now; `u8` and `c_char` have the same size and alignment.
    let dst = unsafe { std::slice::from_raw_parts_mut(err.cast::<u8>(), err_len) };
    fill(dst, msg);
}

thread_local! {
    /// The last failed call's message on this thread (`mshgnn_last_error`), NUL-terminated.
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

/// Reports a failure: `msg` into the caller's buffer (see [`write_message_into`]) and kept as
/// this thread's last error. The copy allocates, on the failing path only.
///
/// # Safety
///
/// As [`write_message_into`].
pub unsafe fn report(err: *mut c_char, err_len: usize, msg: &str) {
    // SAFETY: the caller's promise on `err`/`err_len`.
    unsafe { write_message_into(err, err_len, msg) };
    // An interior NUL ends the C string there, as the buffer's copy does.
    let text = msg.split('\0').next().unwrap_or_default();
    let c = CString::new(text).unwrap_or_default();
    LAST_ERROR.with(|last| *last.borrow_mut() = c);
}

/// This thread's last failure message, empty before any; the pointer stays valid until the next
/// failure on this thread.
pub fn last_error() -> *const c_char {
    LAST_ERROR.with(|last| last.borrow().as_ptr())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error;

    #[test]
    fn a_message_that_fits_is_written_whole_and_terminated() {
        let mut buf = [0xAAu8; 8];
        assert_eq!(fill(&mut buf, "abc"), 3);
        assert_eq!(&buf[..4], b"abc\0");
        assert_eq!(buf[4], 0xAA, "nothing written past the NUL");
    }

    #[test]
    fn a_long_message_is_cut_to_the_buffer_with_its_nul() {
        let mut buf = [0xAAu8; 4];
        assert_eq!(fill(&mut buf, "abcdef"), 3);
        assert_eq!(&buf, b"abc\0");
    }

    #[test]
    fn a_cut_never_splits_a_utf8_character() {
        // "m²" is 'm' then two bytes: a 3-byte buffer holds only 'm' and the NUL.
        let mut buf = [0xAAu8; 3];
        assert_eq!(fill(&mut buf, "m²/s"), 1);
        assert_eq!(&buf, b"m\0\xAA");
    }

    #[test]
    fn an_empty_buffer_is_left_alone_and_one_byte_gets_the_nul() {
        assert_eq!(fill(&mut [], "abc"), 0);
        let mut one = [0xAAu8; 1];
        assert_eq!(fill(&mut one, "abc"), 0);
        assert_eq!(one, [0]);
    }

    #[test]
    fn the_pointer_half_writes_through_and_ignores_null() {
        let mut buf = [0 as c_char; 6];
        // SAFETY: `buf` is a live local array of 6 bytes.
        unsafe { write_message_into(buf.as_mut_ptr(), buf.len(), "hello world") };
        assert_eq!(buf.map(|c| c as u8), *b"hello\0");
        // SAFETY: NULL is allowed and must be ignored.
        unsafe { write_message_into(std::ptr::null_mut(), 10, "x") };
    }

    #[derive(Debug)]
    struct Outer(Inner);
    #[derive(Debug)]
    struct Inner;
    impl std::fmt::Display for Outer {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("runs/x/config.toml: cannot read")
        }
    }
    impl std::fmt::Display for Inner {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("No such file")
        }
    }
    impl Error for Inner {}
    impl Error for Outer {
        fn source(&self) -> Option<&(dyn Error + 'static)> {
            Some(&self.0)
        }
    }

    #[test]
    fn the_chain_joins_sources_as_the_command_line_prints_them() {
        assert_eq!(
            error_chain(&Outer(Inner)),
            "runs/x/config.toml: cannot read: No such file"
        );
    }
}
