//! `miCOMPRESSED` elements (MathWorks, "MAT-File Format", Level 5, version 7: a zlib stream holding
//! one data element), decompressed with `flate2` under a budget of decompressed bytes per file.
//!
//! A few megabytes of zlib data can expand a thousandfold, so nothing is trusted: the inner
//! element's tag is decompressed first and its claimed size checked against what is left of the
//! budget, then at most that many bytes are decompressed (a reader with `take`), never the whole
//! stream.

use super::element::{Endian, Place};
use crate::fsutil::human_bytes;
use std::io::Read;

/// The data decompressed from the compressed element at file offset `at`: the inner element's
/// tag and data (at most what the tag claims). `budget` is what is left of the file's
/// decompressed-byte limit `limit` and is reduced by what this element takes.
pub(crate) fn inflate(
    data: &[u8],
    at: usize,
    endian: Endian,
    budget: &mut u64,
    limit: u64,
) -> Result<Vec<u8>, String> {
    let here = Place {
        compressed_at: None,
    }
    .at(at);
    let corrupt =
        |e: std::io::Error| format!("compressed element at {here}: corrupt zlib data ({e})");
    let mut decoder = flate2::read::ZlibDecoder::new(data);
    let mut tag = [0u8; 8];
    decoder.read_exact(&mut tag).map_err(|e| {
        if e.kind() == std::io::ErrorKind::UnexpectedEof {
            format!("compressed element at {here} decompresses to fewer than the 8 bytes of a tag")
        } else {
            corrupt(e)
        }
    })?;
    let first = endian.u32([tag[0], tag[1], tag[2], tag[3]]);
    let claimed = if first >> 16 != 0 {
        8 // a small element: all of it is in the tag
    } else {
        8 + u64::from(endian.u32([tag[4], tag[5], tag[6], tag[7]]))
    };
    if claimed > *budget {
        return Err(format!(
            "compressed element at {here} claims {claimed} bytes decompressed, more than the {} left of the limit of {limit} bytes ({}) of decompressed data per file",
            *budget,
            human_bytes(limit)
        ));
    }
    let mut out = tag.to_vec();
    // Inner data padded to 8 bytes may follow; read one byte past the claim to see more is there.
    let wanted = claimed.div_ceil(8) * 8;
    let take = (wanted - 8).min(*budget - 8) + 1;
    (&mut decoder)
        .take(take)
        .read_to_end(&mut out)
        .map_err(corrupt)?;
    if out.len() as u64 > *budget {
        return Err(format!(
            "compressed element at {here} decompresses to more than the {} left of the limit of {limit} bytes ({}) of decompressed data per file",
            *budget,
            human_bytes(limit)
        ));
    }
    // Bytes beyond the element's padded size are not part of it.
    out.truncate(usize::try_from(wanted).unwrap_or(usize::MAX));
    *budget -= out.len() as u64;
    Ok(out)
}
