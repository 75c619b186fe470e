//! After the first call, `mshgnn_predict` allocates nothing on a graph network: counted by a
//! global allocator, on this test's thread only (the other tests run beside it).

use super::common::{load, run_folder, windows};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded to `System` unchanged; the counter is a const-initialised
// thread-local `Cell`, which allocates nothing.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract, passed on.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: the caller's contract, passed on.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn a_steady_predict_loop_allocates_nothing_after_the_first_call() {
    let h = load(run_folder()).unwrap();
    // SAFETY: `h` is live.
    let (len, n_out) = unsafe {
        (
            mshgnn_capi::mshgnn_window_len(h),
            mshgnn_capi::mshgnn_n_out(h),
        )
    };
    let input = windows(1, len);
    let mut out = vec![0.0f32; n_out];
    let mut tick = || {
        let before = ALLOCATIONS.with(Cell::get);
        // SAFETY: `h` is live; the buffers are what their lengths say.
        let rc = unsafe {
            mshgnn_capi::mshgnn_predict(
                h,
                input.as_ptr(),
                1,
                out.as_mut_ptr(),
                out.len(),
                std::ptr::null_mut(),
                0,
            )
        };
        assert_eq!(rc, 0);
        ALLOCATIONS.with(Cell::get) - before
    };
    tick();
    let steady: Vec<usize> = (0..10).map(|_| tick()).collect();
    assert_eq!(steady, vec![0; 10], "allocations per call after the first");
    // SAFETY: `h` is live and freed once.
    unsafe { mshgnn_capi::mshgnn_free(h) };
}
