//! Which node types' features the output depends on, layer by layer.
//!
//! The decoder reads only the `out_node` type after the last layer (the feet, for contact and
//! GRF), so the last layer's messages into the other types, and everything that feeds only them,
//! change nothing the network returns. On the K4 contact net that is 12 of the 80 `[H, H]`
//! products of a forward pass. The frozen path leaves them out; the result is the same function.

/// `live[l][t]`: layer `l`'s output features of node type `t` reach the decoder.
///
/// `rel_src`/`rel_dst` are the relations (the same in every layer); a type with no relation into
/// it keeps its features through a layer, so its input is live when its output is.
pub(crate) fn live_outputs(
    rel_src: &[usize],
    rel_dst: &[usize],
    layers: usize,
    out_node: usize,
) -> Vec<[bool; 3]> {
    let mut live = vec![[false; 3]; layers];
    let mut needed = [false; 3];
    needed[out_node] = true;
    for l in (0..layers).rev() {
        live[l] = needed;
        needed = live_inputs(rel_src, rel_dst, live[l]);
    }
    live
}

/// The types whose input features a layer reads to produce the `out` types (the root product and
/// the residual read the type itself, each relation into it reads its source).
pub(crate) fn live_inputs(rel_src: &[usize], rel_dst: &[usize], out: [bool; 3]) -> [bool; 3] {
    let mut needed = [false; 3];
    for t in 0..3 {
        if out[t] {
            needed[t] = true;
            for (&s, _) in rel_src.iter().zip(rel_dst).filter(|(_, &d)| d == t) {
                needed[s] = true;
            }
        }
    }
    needed
}

#[cfg(test)]
mod tests {
    use super::*;

    // Relations of the mini-cheetah graph: base 0, joint 1, foot 2.
    const SRC: [usize; 7] = [0, 0, 0, 1, 1, 2, 1];
    const DST: [usize; 7] = [0, 0, 1, 0, 1, 1, 2];

    #[test]
    fn only_the_feet_and_what_feeds_them_are_live_at_the_end() {
        let live = live_outputs(&SRC, &DST, 4, 2);
        assert_eq!(live[3], [false, false, true]);
        assert_eq!(live[2], [false, true, true]);
        assert_eq!(live[1], [true, true, true]);
        assert_eq!(live[0], [true, true, true]);
        assert_eq!(live_inputs(&SRC, &DST, live[0]), [true, true, true]);
    }

    #[test]
    fn a_base_output_keeps_everything_that_reaches_the_base() {
        let live = live_outputs(&SRC, &DST, 2, 0);
        assert_eq!(live[1], [true, false, false]);
        assert_eq!(live[0], [true, true, false]);
    }
}
