//! The data elements of a Level 5 MAT file (MathWorks, "MAT-File Format", Level 5, "Data Element
//! Format"): an 8-byte tag (type, byte count) followed by the data padded to 8 bytes, or the
//! small-element form (type and count in 4 bytes, up to 4 data bytes in the other 4).
//!
//! Every claimed size is checked against the bytes that are really there before anything is
//! taken, so a lying tag is an error naming its offset, never a large allocation or a panic.

/// `miCOMPRESSED`: a zlib stream holding one more element (Level 5, version 7 files).
pub(crate) const MI_COMPRESSED: u32 = 15;

/// The byte order the file's header declares ("IM" little-endian, "MI" big-endian).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Endian {
    /// Written on a little-endian machine (header bytes 126-127 read "IM").
    Little,
    /// Written on a big-endian machine (header bytes 126-127 read "MI").
    Big,
}

impl Endian {
    /// A `u16` from two bytes.
    pub(crate) fn u16(self, b: [u8; 2]) -> u16 {
        match self {
            Endian::Little => u16::from_le_bytes(b),
            Endian::Big => u16::from_be_bytes(b),
        }
    }

    /// A `u32` from four bytes.
    pub(crate) fn u32(self, b: [u8; 4]) -> u32 {
        match self {
            Endian::Little => u32::from_le_bytes(b),
            Endian::Big => u32::from_be_bytes(b),
        }
    }
}

/// The four bytes at `at`, if there are four.
pub(crate) fn four(bytes: &[u8], at: usize) -> Option<[u8; 4]> {
    let end = at.checked_add(4)?;
    let b = bytes.get(at..end)?;
    Some([b[0], b[1], b[2], b[3]])
}

/// Where a run of elements sits, for messages: offsets are given in the file, or in the data
/// decompressed from the `miCOMPRESSED` element at a file offset.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Place {
    /// The file offset of the compressed element whose decompressed data this is, if any.
    pub compressed_at: Option<usize>,
}

impl Place {
    /// "byte N" or "byte N of the data decompressed from the element at byte P".
    pub(crate) fn at(&self, offset: usize) -> String {
        match self.compressed_at {
            None => format!("byte {offset}"),
            Some(p) => {
                format!("byte {offset} of the data decompressed from the element at byte {p}")
            }
        }
    }
}

/// One data element: its type, where its tag starts, its data (without padding).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Element<'a> {
    /// The `mi*` data type.
    pub ty: u32,
    /// Offset of the tag in its stream (the file or the decompressed data).
    pub offset: usize,
    /// The data bytes the tag claims.
    pub data: &'a [u8],
}

/// Reads the elements of `bytes` in order. `base` is the stream offset of `bytes[0]` (for
/// messages); `holder` says what holds them when a claim runs past the end.
#[derive(Debug, Clone)]
pub(crate) struct Elements<'a> {
    bytes: &'a [u8],
    pos: usize,
    base: usize,
    endian: Endian,
    place: Place,
    holder: &'a str,
}

impl<'a> Elements<'a> {
    /// Elements of `bytes`, whose first byte is at stream offset `base`.
    pub(crate) fn new(
        bytes: &'a [u8],
        base: usize,
        endian: Endian,
        place: Place,
        holder: &'a str,
    ) -> Self {
        Self {
            bytes,
            pos: 0,
            base,
            endian,
            place,
            holder,
        }
    }

    /// The byte order.
    pub(crate) fn endian(&self) -> Endian {
        self.endian
    }

    /// Where these elements are.
    pub(crate) fn place(&self) -> Place {
        self.place
    }

    /// The next element, `None` at the end. Bytes after the last element that are fewer than a
    /// tag and all zero are padding; anything else there is an error.
    pub(crate) fn next_element(&mut self) -> Result<Option<Element<'a>>, String> {
        let rest = self.bytes.get(self.pos..).unwrap_or(&[]);
        if rest.is_empty() {
            return Ok(None);
        }
        let offset = self.base + self.pos;
        let (Some(w0), Some(w1)) = (four(rest, 0), four(rest, 4)) else {
            if rest.iter().all(|&b| b == 0) {
                self.pos = self.bytes.len();
                return Ok(None);
            }
            return Err(format!(
                "truncated: element at {} has {} bytes of its 8-byte tag",
                self.place.at(offset),
                rest.len()
            ));
        };
        let first = self.endian.u32(w0);
        if first >> 16 != 0 {
            // Small element: the count in the upper half of the first word, data in the second.
            let ty = first & 0xffff;
            let n = (first >> 16) as usize;
            if n > 4 {
                return Err(format!(
                    "element at {} is a small element claiming {n} bytes (at most 4 fit)",
                    self.place.at(offset)
                ));
            }
            self.pos += 8;
            return Ok(Some(Element {
                ty,
                offset,
                data: &rest[4..4 + n],
            }));
        }
        let ty = first;
        let claimed = self.endian.u32(w1) as usize;
        let available = rest.len() - 8;
        if claimed > available {
            return Err(format!(
                "truncated: element at {} claims {claimed} bytes, {} has {available}",
                self.place.at(offset),
                self.holder
            ));
        }
        let data = &rest[8..8 + claimed];
        // Data are padded to 8 bytes, except a compressed element's (the zlib stream's length).
        let step = if ty == MI_COMPRESSED {
            claimed
        } else {
            claimed.div_ceil(8) * 8
        };
        self.pos = (self.pos + 8 + step).min(self.bytes.len());
        Ok(Some(Element { ty, offset, data }))
    }
}
