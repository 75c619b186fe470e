//! A batch cut into shares, one per worker, and the workers run on them: the first on the
//! calling thread, the others on Rayon's pool (a pooled thread joins in about 30 us on the 2-vCPU
//! VM, a spawned one in about 130 us; docs/performance.md#the-baselines-on-the-host-engine).

/// `[start, end)` of `shares` near-equal shares of `batch` rows: share `i` is
/// `i * batch / shares .. (i + 1) * batch / shares`.
pub(crate) fn bounds(batch: usize, shares: usize) -> Vec<(usize, usize)> {
    (0..shares)
        .map(|i| (i * batch / shares, (i + 1) * batch / shares))
        .collect()
}

/// `f(i, &mut items[i])` for every item, item 0 on this thread and the others on Rayon's pool;
/// the results in the items' order. A panic in `f` (a bug of this crate) passes on to this thread.
pub(crate) fn run_each<T: Send, R: Send>(
    items: &mut [T],
    f: impl Fn(usize, &mut T) -> R + Sync,
) -> Vec<R> {
    let mut out: Vec<Option<R>> = items.iter().map(|_| None).collect();
    let (Some((first, rest)), Some((o0, o_rest))) =
        (items.split_first_mut(), out.split_first_mut())
    else {
        return Vec::new();
    };
    let f = &f;
    rayon::in_place_scope(|s| {
        for (i, (item, o)) in rest.iter_mut().zip(o_rest).enumerate() {
            s.spawn(move |_| *o = Some(f(i + 1, item)));
        }
        *o0 = Some(f(0, first));
    });
    out.into_iter().flatten().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_cover_the_batch_in_order_and_results_keep_it() {
        assert_eq!(bounds(7, 2), vec![(0, 3), (3, 7)]);
        assert_eq!(bounds(1, 1), vec![(0, 1)]);
        let mut items = vec![10, 20, 30];
        let out = run_each(&mut items, |i, x| {
            *x += 1;
            i * 100 + *x
        });
        assert_eq!(out, vec![11, 121, 231]);
        assert_eq!(items, vec![11, 21, 31]);
        assert!(run_each(&mut Vec::<u8>::new(), |_, _| 0).is_empty());
    }
}
