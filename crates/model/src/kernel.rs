//! The small dense kernels of the frozen inference path ([`crate::frozen`]).
//!
//! Why our own: at batch 1 the K4 contact net is about 110 products of `[rows <= 12, 128] x
//! [128, 128]` (and three encoder products with 300 or 900 inputs). Through Burn every product,
//! reshape and add is a dispatched op with its own allocation, and the BLAS-style GEMM repacks
//! the weight on every call; profiled on NdArray (`perf record` of `mshgnn bench`), packing and
//! dispatch took longer than the FMAs. Here each weight is packed once, when the network is
//! frozen, into column panels that the kernel streams front to back, and the output block stays
//! in registers while the inner dimension runs. At batch 1 the 6.4 MB of weights come from L3
//! on every call, so a sequential stream is what matters.
//!
//! - [`PackedWeight`]: a `[k, n]` weight in panels of the widest vector unit the CPU has;
//! - [`gemm_acc`]: `y += x w`, AVX-512, AVX2+FMA or portable, as the weight was packed for;
//! - [`relu_inplace`], [`add_inplace`], [`axpy`]: the element-wise steps.

/// The instruction set a weight is packed for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// 64-column panels, four 16-lane registers per row of the block.
    Avx512,
    /// 16-column panels, two 8-lane registers per row of the block.
    Avx2,
    /// No panels: row-major, a loop the compiler vectorises.
    Portable,
}

impl Isa {
    /// The best the running CPU supports.
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Isa::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                return Isa::Avx2;
            }
        }
        Isa::Portable
    }

    /// Whether the running CPU can execute this path.
    pub fn available(self) -> bool {
        match self {
            Isa::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => {
                std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    fn panel(self) -> usize {
        match self {
            Isa::Avx512 => 64,
            Isa::Avx2 => 16,
            Isa::Portable => 0,
        }
    }
}

/// One 64-byte cache line of weights: panels are stored in these so that every vector load is
/// aligned to a line (an unaligned 64-byte load touches two).
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
struct Line([f32; 16]);

/// A `[k, n]` row-major weight repacked for [`gemm_acc`]: the first `n / p * p` columns as
/// panels `[k, p]` stored one after the other (`p` the ISA's panel width), the remaining columns
/// as a row-major `[k, n % p]` tail.
#[derive(Debug, Clone)]
pub struct PackedWeight {
    k: usize,
    n: usize,
    isa: Isa,
    /// Inner-dimension rows of a panel that one pass over a row block reads (`k`: the whole
    /// panel; see [`PackedWeight::with_k_block`]).
    k_block: usize,
    panels: Vec<Line>,
    tail: Vec<f32>,
}

impl PackedWeight {
    /// Packs `w` (`[k, n]` row-major) for the running CPU.
    ///
    /// # Panics
    ///
    /// If `w` does not hold `k n` values (a bug of the caller).
    pub fn new(w: &[f32], k: usize, n: usize) -> Self {
        Self::for_isa(w, k, n, Isa::detect())
    }

    /// Packs `w` for `isa`, falling back to [`Isa::Portable`] if the CPU lacks it.
    ///
    /// # Panics
    ///
    /// If `w` does not hold `k n` values.
    pub fn for_isa(w: &[f32], k: usize, n: usize, isa: Isa) -> Self {
        assert_eq!(
            w.len(),
            k * n,
            "weight of {} values is not [{k}, {n}]",
            w.len()
        );
        let isa = if isa.available() { isa } else { Isa::Portable };
        let p = isa.panel();
        let full = n.checked_div(p).map_or(0, |q| q * p);
        let mut flat = Vec::with_capacity(k * full);
        for j in (0..full).step_by(p.max(1)) {
            for kk in 0..k {
                flat.extend_from_slice(&w[kk * n + j..kk * n + j + p]);
            }
        }
        // Panel widths are multiples of 16, so the panels fill whole lines.
        let panels = flat
            .chunks_exact(16)
            .map(|c| {
                let mut line = [0.0; 16];
                line.copy_from_slice(c);
                Line(line)
            })
            .collect();
        let mut tail = Vec::with_capacity(k * (n - full));
        for kk in 0..k {
            tail.extend_from_slice(&w[kk * n + full..(kk + 1) * n]);
        }
        Self {
            k,
            n,
            isa,
            k_block: k.max(1),
            panels,
            tail,
        }
    }

    /// The same weight, its products run over the inner dimension in blocks of `rows` (at least
    /// 1): every row block of the output passes over one block of a panel before the next, so
    /// the block stays in cache while the rows go by. For products of many row blocks by a
    /// panel larger than L2 (the CNN's 4736 x 2048 layer: a 1.2 MB panel, read once per six
    /// rows); the partial sums are added to the output one block at a time, so the result
    /// differs from the unblocked one by rounding only.
    pub fn with_k_block(mut self, rows: usize) -> Self {
        self.k_block = rows.clamp(1, self.k.max(1));
        self
    }

    fn full(&self) -> usize {
        self.n - self.tail.len() / self.k.max(1)
    }

    /// The weight's shape `[k, n]`.
    pub fn shape(&self) -> (usize, usize) {
        (self.k, self.n)
    }

    /// The weight back as `[k, n]` row-major values, exactly as packed: for executors that run
    /// the folded weights elsewhere (the ONNX export), so they read the very numbers this path
    /// multiplies with.
    pub fn to_row_major(&self) -> Vec<f32> {
        let (k, n) = (self.k, self.n);
        let full = self.full();
        let p = self.isa.panel();
        let panels = self.panel_values();
        let mut w = vec![0.0; k * n];
        for (pi, j) in (0..full).step_by(p.max(1)).enumerate() {
            let panel = &panels[pi * k * p..(pi + 1) * k * p];
            for kk in 0..k {
                w[kk * n + j..kk * n + j + p].copy_from_slice(&panel[kk * p..(kk + 1) * p]);
            }
        }
        let tail_w = n - full;
        for kk in 0..k {
            w[kk * n + full..(kk + 1) * n]
                .copy_from_slice(&self.tail[kk * tail_w..(kk + 1) * tail_w]);
        }
        w
    }

    /// The panels as one slice of values.
    fn panel_values(&self) -> &[f32] {
        // SAFETY: `Line` is `repr(C)` over `[f32; 16]` with no padding (64 bytes, align 64), so
        // `len` lines are `16 len` contiguous, initialised `f32`s.
        unsafe {
            std::slice::from_raw_parts(self.panels.as_ptr().cast::<f32>(), self.panels.len() * 16)
        }
    }
}

/// `y[m, n] += x[m, k] w[k, n]`, `x` and `y` row-major and contiguous.
///
/// # Panics
///
/// If `x` or `y` is shorter than its shape says (a bug of the caller, not of user data).
pub fn gemm_acc(x: &[f32], m: usize, w: &PackedWeight, y: &mut [f32]) {
    assert!(x.len() >= m * w.k && y.len() >= m * w.n);
    // SAFETY: `y` is an exclusive borrow holding `m` rows of `n` values.
    unsafe { gemm_acc_cols(x, m, w, 0, w.n, y.as_mut_ptr(), w.n) }
}

/// Columns `c0..c1` of `y += x w` into `y`, `[m, c1 - c0]` of its own: one thread's half of a
/// product whose columns are split at [`split_point`].
///
/// # Panics
///
/// If `x` or `y` is shorter than its shape says, or `c0..c1` is not a range of `w`'s columns
/// that starts at 0, [`split_point`] or a panel end (bugs of the caller).
pub fn gemm_acc_range(x: &[f32], m: usize, w: &PackedWeight, c0: usize, c1: usize, y: &mut [f32]) {
    assert!(
        c0 <= c1 && c1 <= w.n && (c0 == 0 || c0 == split_point(w) || c0 == w.full()),
        "columns {c0}..{c1} of a [{}, {}] weight",
        w.k,
        w.n
    );
    assert!(x.len() >= m * w.k && y.len() >= m * (c1 - c0));
    // SAFETY: `y` is an exclusive borrow holding `m` rows of `c1 - c0` values; the range was
    // checked above.
    unsafe { gemm_acc_cols(x, m, w, c0, c1, y.as_mut_ptr(), c1 - c0) }
}

/// Where columns may be split between threads: the first panel boundary at or after `n / 2`
/// (0 when there is only one panel and no tail to split).
pub fn split_point(w: &PackedWeight) -> usize {
    let p = w.isa.panel();
    let half = w.n / 2;
    if p == 0 {
        return half;
    }
    let full = w.full();
    let at = half.div_ceil(p) * p;
    if at < full {
        at
    } else if full < w.n {
        full.max(half)
    } else {
        0
    }
}

/// Columns `c0..c1` of `y += x w`: row `i` of the output block starts at `y + i * y_stride` and
/// holds `c1 - c0` values (column `c0` first).
///
/// # Safety
///
/// `x` holds `m k` values; `c0 <= c1 <= n`, and `c0` is 0, [`split_point`] or the panel end;
/// for every row `i < m`, `y + i * y_stride .. + (c1 - c0)` is valid for reads and writes and no
/// other reference to it is alive (threads may write disjoint column ranges of one buffer).
pub unsafe fn gemm_acc_cols(
    x: &[f32],
    m: usize,
    w: &PackedWeight,
    c0: usize,
    c1: usize,
    y: *mut f32,
    y_stride: usize,
) {
    let k = w.k;
    assert!(x.len() >= m * k && c0 <= c1 && c1 <= w.n);
    if m == 0 || c0 == c1 || k == 0 {
        return;
    }
    let full = w.full();
    let panel_end = c1.min(full);
    if c0 < panel_end {
        match w.isa {
            // SAFETY: a weight is packed for an ISA only when the CPU has it
            // (`PackedWeight::for_isa`); the caller guarantees the output rows.
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => unsafe {
                avx512::panels(
                    x,
                    m,
                    k,
                    w.k_block,
                    w.panel_values(),
                    c0,
                    panel_end,
                    y,
                    y_stride,
                )
            },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => unsafe {
                avx2::panels(
                    x,
                    m,
                    k,
                    w.k_block,
                    w.panel_values(),
                    c0,
                    panel_end,
                    y,
                    y_stride,
                )
            },
            _ => {}
        }
    }
    let t0 = c0.max(full);
    if t0 < c1 {
        let nt = w.n - full;
        for i in 0..m {
            let xi = &x[i * k..(i + 1) * k];
            // SAFETY: row i's block is valid and exclusively ours (the caller's contract);
            // columns t0..c1 sit at offsets t0 - c0.. within it.
            let yi =
                unsafe { std::slice::from_raw_parts_mut(y.add(i * y_stride + t0 - c0), c1 - t0) };
            for (kk, &a) in xi.iter().enumerate() {
                if a == 0.0 {
                    continue;
                }
                let wk = &w.tail[kk * nt + t0 - full..kk * nt + c1 - full];
                for (o, &b) in yi.iter_mut().zip(wk) {
                    *o += a * b;
                }
            }
        }
    }
}

/// Rows per register block of the SIMD paths: 6 rows of 4 (AVX-512) or 2 (AVX2) accumulators,
/// leaving registers for the weight row and the broadcast.
#[cfg(target_arch = "x86_64")]
const MB: usize = 6;

/// Calls `block::<R>` for every row block of up to [`MB`] rows of every panel in `c0..c1`, one
/// block of `kb` inner rows of the panel at a time.
#[cfg(target_arch = "x86_64")]
macro_rules! for_each_block {
    ($block:ident, $x:expr, $m:expr, $k:expr, $kb:expr, $panels:expr, $c0:expr, $c1:expr, $y:expr, $ys:expr, $p:expr) => {{
        let mut j = $c0;
        while j < $c1 {
            let panel = &$panels[j * $k..(j + $p) * $k];
            let mut k0 = 0;
            while k0 < $k {
                let k1 = ($k).min(k0 + $kb);
                let mut i = 0;
                while i < $m {
                    let rows = ($m - i).min(MB);
                    let yb = $y.wrapping_add(i * $ys + j - $c0);
                    // SAFETY: rows i..i + rows and the panel's columns lie inside the output
                    // block the caller vouched for; the ISA is present (the caller's contract).
                    unsafe {
                        match rows {
                            6 => $block::<6>($x, i, $k, k0..k1, panel, yb, $ys),
                            5 => $block::<5>($x, i, $k, k0..k1, panel, yb, $ys),
                            4 => $block::<4>($x, i, $k, k0..k1, panel, yb, $ys),
                            3 => $block::<3>($x, i, $k, k0..k1, panel, yb, $ys),
                            2 => $block::<2>($x, i, $k, k0..k1, panel, yb, $ys),
                            _ => $block::<1>($x, i, $k, k0..k1, panel, yb, $ys),
                        }
                    }
                    i += rows;
                }
                k0 = k1;
            }
            j += $p;
        }
    }};
}

#[cfg(target_arch = "x86_64")]
mod avx512 {
    use super::MB;
    use std::arch::x86_64::{
        __m512, _mm512_add_ps, _mm512_fmadd_ps, _mm512_load_ps, _mm512_loadu_ps, _mm512_set1_ps,
        _mm512_setzero_ps, _mm512_storeu_ps, _mm_prefetch, _MM_HINT_T0,
    };

    const P: usize = 64;
    /// Panel rows to prefetch ahead: the weights stream from L3 at batch 1, and the hardware
    /// prefetcher stops at every 4 KiB page.
    const AHEAD: usize = 8;

    /// The panel columns `c0..c1` of [`super::gemm_acc_cols`].
    ///
    /// # Safety
    ///
    /// The CPU must support AVX-512F; `c0`, `c1` are panel boundaries; the output block is as
    /// [`super::gemm_acc_cols`] requires.
    #[target_feature(enable = "avx512f")]
    #[allow(clippy::too_many_arguments)]
    pub(super) unsafe fn panels(
        x: &[f32],
        m: usize,
        k: usize,
        kb: usize,
        panels: &[f32],
        c0: usize,
        c1: usize,
        y: *mut f32,
        ys: usize,
    ) {
        for_each_block!(block, x, m, k, kb, panels, c0, c1, y, ys, P);
    }

    /// `y[i..i+R, j..j+64] += x[i..i+R, ks] panel[ks]` with the block in registers.
    ///
    /// # Safety
    ///
    /// AVX-512F; the block must lie inside the shapes, `ks` inside `0..k`.
    #[target_feature(enable = "avx512f")]
    #[inline]
    unsafe fn block<const R: usize>(
        x: &[f32],
        i: usize,
        k: usize,
        ks: std::ops::Range<usize>,
        panel: &[f32],
        yp: *mut f32,
        ys: usize,
    ) {
        let mut acc: [[__m512; 4]; R] = [[_mm512_setzero_ps(); 4]; R];
        let xp = x.as_ptr();
        let wp = panel.as_ptr();
        for kk in ks {
            // SAFETY: kk < k, so the panel row kk * 64..+64 is inside and 64-byte aligned (panels
            // are whole `Line`s); rows i + r < m. A prefetch never faults, and its address is
            // formed with `wrapping_add`, so running past the panel is harmless.
            unsafe {
                let ahead = wp.wrapping_add((kk + AHEAD) * P).cast::<i8>();
                for line in 0..4 {
                    _mm_prefetch::<_MM_HINT_T0>(ahead.wrapping_add(64 * line));
                }
                let row = wp.add(kk * P);
                let wv = [
                    _mm512_load_ps(row),
                    _mm512_load_ps(row.add(16)),
                    _mm512_load_ps(row.add(32)),
                    _mm512_load_ps(row.add(48)),
                ];
                for (r, a) in acc.iter_mut().enumerate() {
                    let xb = _mm512_set1_ps(*xp.add((i + r) * k + kk));
                    for (q, v) in a.iter_mut().zip(&wv) {
                        *q = _mm512_fmadd_ps(xb, *v, *q);
                    }
                }
            }
        }
        for (r, a) in acc.iter().enumerate() {
            for (c, v) in a.iter().enumerate() {
                // SAFETY: row r of the block and its 64 columns lie in the output block.
                unsafe {
                    let p = yp.add(r * ys + 16 * c);
                    _mm512_storeu_ps(p, _mm512_add_ps(_mm512_loadu_ps(p), *v));
                }
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::MB;
    use std::arch::x86_64::{
        __m256, _mm256_add_ps, _mm256_fmadd_ps, _mm256_loadu_ps, _mm256_set1_ps, _mm256_setzero_ps,
        _mm256_storeu_ps,
    };

    const P: usize = 16;

    /// The panel columns `c0..c1` of [`super::gemm_acc_cols`].
    ///
    /// # Safety
    ///
    /// The CPU must support AVX2 and FMA; `c0`, `c1` are panel boundaries; the output block is
    /// as [`super::gemm_acc_cols`] requires.
    #[target_feature(enable = "avx2,fma")]
    #[allow(clippy::too_many_arguments)]
    pub(super) unsafe fn panels(
        x: &[f32],
        m: usize,
        k: usize,
        kb: usize,
        panels: &[f32],
        c0: usize,
        c1: usize,
        y: *mut f32,
        ys: usize,
    ) {
        for_each_block!(block, x, m, k, kb, panels, c0, c1, y, ys, P);
    }

    /// `y[i..i+R, j..j+16] += x[i..i+R, ks] panel[ks]` with the block in registers.
    ///
    /// # Safety
    ///
    /// AVX2 and FMA; the block must lie inside the shapes, `ks` inside `0..k`.
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    unsafe fn block<const R: usize>(
        x: &[f32],
        i: usize,
        k: usize,
        ks: std::ops::Range<usize>,
        panel: &[f32],
        yp: *mut f32,
        ys: usize,
    ) {
        let mut acc: [[__m256; 2]; R] = [[_mm256_setzero_ps(); 2]; R];
        let xp = x.as_ptr();
        let wp = panel.as_ptr();
        for kk in ks {
            // SAFETY: kk < k, so the panel row kk * 16..+16 is inside; rows i + r < m.
            unsafe {
                let w0 = _mm256_loadu_ps(wp.add(kk * P));
                let w1 = _mm256_loadu_ps(wp.add(kk * P + 8));
                for (r, a) in acc.iter_mut().enumerate() {
                    let xb = _mm256_set1_ps(*xp.add((i + r) * k + kk));
                    a[0] = _mm256_fmadd_ps(xb, w0, a[0]);
                    a[1] = _mm256_fmadd_ps(xb, w1, a[1]);
                }
            }
        }
        for (r, a) in acc.iter().enumerate() {
            // SAFETY: row r of the block and its 16 columns lie in the output block.
            unsafe {
                let p = yp.add(r * ys);
                _mm256_storeu_ps(p, _mm256_add_ps(_mm256_loadu_ps(p), a[0]));
                _mm256_storeu_ps(p.add(8), _mm256_add_ps(_mm256_loadu_ps(p.add(8)), a[1]));
            }
        }
    }
}

/// `y` becomes `rows` copies of `row` (a bias broadcast over rows, before a product adds in).
pub fn fill_rows(y: &mut Vec<f32>, row: &[f32], rows: usize) {
    y.clear();
    y.reserve(rows * row.len());
    for _ in 0..rows {
        y.extend_from_slice(row);
    }
}

/// `x = max(x, 0)` element-wise.
pub fn relu_inplace(x: &mut [f32]) {
    for v in x {
        *v = v.max(0.0);
    }
}

/// `y += x` element-wise.
pub fn add_inplace(y: &mut [f32], x: &[f32]) {
    for (a, b) in y.iter_mut().zip(x) {
        *a += b;
    }
}

/// `y += a x` element-wise.
pub fn axpy(a: f32, x: &[f32], y: &mut [f32]) {
    for (o, v) in y.iter_mut().zip(x) {
        *o += a * v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive(x: &[f32], m: usize, k: usize, w: &[f32], n: usize, y0: &[f32]) -> Vec<f64> {
        let mut y: Vec<f64> = y0.iter().map(|&v| f64::from(v)).collect();
        for i in 0..m {
            for kk in 0..k {
                for j in 0..n {
                    y[i * n + j] += f64::from(x[i * k + kk]) * f64::from(w[kk * n + j]);
                }
            }
        }
        y
    }

    /// Every value of `y` within 1e-4 (relative) of the naive product's.
    fn assert_near(y: &[f32], want: &[f64], what: &str) {
        for (a, b) in y.iter().zip(want) {
            assert!(
                (f64::from(*a) - b).abs() <= 1e-4 * (1.0 + b.abs()),
                "{what}: {a} vs {b}"
            );
        }
    }

    fn values(len: usize, seed: u32) -> Vec<f32> {
        (0..len)
            .map(|i| {
                let h = (i as u32)
                    .wrapping_mul(2_654_435_761)
                    .wrapping_add(seed * 97);
                (h % 2001) as f32 / 1000.0 - 1.0
            })
            .collect()
    }

    #[test]
    fn unpacking_gives_back_the_row_major_weight_for_every_packing() {
        for isa in [Isa::Avx512, Isa::Avx2, Isa::Portable] {
            for (k, n) in [(1, 1), (5, 16), (33, 37), (64, 150), (3, 128)] {
                let w = values(k * n, 4);
                let packed = PackedWeight::for_isa(&w, k, n, isa);
                assert_eq!(packed.shape(), (k, n));
                assert_eq!(packed.to_row_major(), w, "{isa:?} [{k}, {n}]");
            }
        }
    }

    #[test]
    fn every_packing_matches_a_naive_product_on_ragged_shapes() {
        let shapes = [
            (1, 1, 1),
            (1, 128, 128),
            (4, 900, 128),
            (7, 33, 37),
            (13, 5, 16),
            (20, 128, 8),
            // Two 64-column panels, then a 16-column panel (AVX2) or a 22-column tail.
            (9, 64, 150),
        ];
        for isa in [Isa::Avx512, Isa::Avx2, Isa::Portable] {
            for &(m, k, n) in &shapes {
                let x = values(m * k, 1);
                let w = values(k * n, 2);
                let y0 = values(m * n, 3);
                let packed = PackedWeight::for_isa(&w, k, n, isa);
                assert!(packed.isa == isa || !isa.available());
                let mut y = y0.clone();
                gemm_acc(&x, m, &packed, &mut y);
                let want = naive(&x, m, k, &w, n, &y0);
                assert_near(&y, &want, &format!("{isa:?} {m}x{k}x{n}"));
            }
        }
    }

    #[test]
    fn column_halves_at_the_split_point_add_up_to_the_whole_product() {
        for isa in [Isa::Avx512, Isa::Avx2, Isa::Portable] {
            for &(m, k, n) in &[(4, 128, 128), (12, 900, 128), (3, 16, 150), (2, 8, 20)] {
                let x = values(m * k, 8);
                let w = values(k * n, 9);
                let packed = PackedWeight::for_isa(&w, k, n, isa);
                let mut whole = vec![0.5; m * n];
                gemm_acc(&x, m, &packed, &mut whole);
                let mid = split_point(&packed);
                assert!(mid > 0 && mid < n, "{isa:?} {n}: split at {mid}");
                let mut halves = vec![0.5; m * n];
                // SAFETY: both calls write disjoint columns of `halves`, one after the other.
                unsafe {
                    gemm_acc_cols(&x, m, &packed, 0, mid, halves.as_mut_ptr(), n);
                    gemm_acc_cols(&x, m, &packed, mid, n, halves.as_mut_ptr().add(mid), n);
                }
                assert_eq!(whole, halves, "{isa:?} {m}x{k}x{n}");
            }
        }
    }

    #[test]
    fn a_k_blocked_product_matches_the_naive_one_and_its_halves_add_up_to_it() {
        // Many row blocks and inner lengths that the block does not divide, as the CNN's
        // 4736-input layer at 30 rows.
        for isa in [Isa::Avx512, Isa::Avx2, Isa::Portable] {
            for &(m, k, n, kb) in &[(30, 700, 128, 256), (13, 65, 64, 16), (7, 9, 150, 1)] {
                let x = values(m * k, 5);
                let w = values(k * n, 6);
                let y0 = values(m * n, 7);
                let packed = PackedWeight::for_isa(&w, k, n, isa).with_k_block(kb);
                let mut y = y0.clone();
                gemm_acc(&x, m, &packed, &mut y);
                let want = naive(&x, m, k, &w, n, &y0);
                assert_near(&y, &want, &format!("{isa:?} {m}x{k}x{n} / {kb}"));
                let mid = split_point(&packed);
                let mut left = vec![0.0; m * mid];
                let mut right = vec![0.0; m * (n - mid)];
                gemm_acc_range(&x, m, &packed, 0, mid, &mut left);
                gemm_acc_range(&x, m, &packed, mid, n, &mut right);
                let mut joined = vec![0.0; m * n];
                gemm_acc(&x, m, &packed, &mut joined);
                for i in 0..m {
                    assert_eq!(joined[i * n..i * n + mid], left[i * mid..(i + 1) * mid]);
                    assert_eq!(
                        joined[i * n + mid..(i + 1) * n],
                        right[i * (n - mid)..(i + 1) * (n - mid)]
                    );
                }
            }
        }
    }

    #[test]
    #[should_panic(expected = "columns 3..64")]
    fn a_column_range_off_the_panels_is_refused() {
        let w = PackedWeight::for_isa(&values(8 * 64, 1), 8, 64, Isa::Portable);
        let mut y = vec![0.0; 61];
        gemm_acc_range(&values(8, 2), 1, &w, 3, 64, &mut y);
    }

    #[test]
    fn the_detected_isa_is_available() {
        assert!(Isa::detect().available());
        assert_eq!(PackedWeight::new(&[1.0; 6], 2, 3).n, 3);
    }
}
