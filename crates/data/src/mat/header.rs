//! The 128-byte header of a Level 5 MAT file (MathWorks, "MAT-File Format", Level 5, "MAT-File
//! Header Format"): 116 bytes of text, 8 bytes of subsystem data offset, a 2-byte version
//! (0x0100) and the 2-byte endian indicator, the characters "MI" written as a 16-bit value, which
//! read back as "IM" from a little-endian writer and "MI" from a big-endian one.

use super::element::Endian;

/// The header's length; the first data element follows it.
pub(crate) const HEADER_LEN: usize = 128;

/// The byte order the header declares, or why these bytes are not a Level 5 MAT file.
pub(crate) fn parse_header(bytes: &[u8]) -> Result<Endian, String> {
    if bytes.is_empty() {
        return Err("empty file (0 bytes)".into());
    }
    if bytes.starts_with(b"MATLAB 7.3") {
        return Err("a v7.3 (HDF5) file; save it with `save -v7` (or scipy.io.savemat)".into());
    }
    if bytes.len() < HEADER_LEN {
        return Err(format!(
            "{} bytes, shorter than the 128-byte header",
            bytes.len()
        ));
    }
    let endian = match &bytes[126..128] {
        b"IM" => Endian::Little,
        b"MI" => Endian::Big,
        other => {
            return Err(format!(
                "no endian indicator (\"IM\" or \"MI\") at bytes 126-127 but {other:?}; not a Level 5 MAT file (Level 4 files are not read)"
            ))
        }
    };
    let version = endian.u16([bytes[124], bytes[125]]);
    if version != 0x0100 {
        return Err(format!(
            "header version 0x{version:04x}, a Level 5 file has 0x0100"
        ));
    }
    Ok(endian)
}
