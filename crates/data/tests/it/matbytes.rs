//! Hand-built Level 5 MAT bytes (MathWorks, "MAT-File Format", Level 5) for the reader's tests: a
//! header in either byte order, data elements, `miMATRIX` arrays of any class and storage type,
//! and `miCOMPRESSED` wrappers, so that each case shows exactly the bytes it is about.

#![allow(dead_code)]

use flate2::write::ZlibEncoder;
use flate2::Compression;
use std::io::Write;

pub const MI_INT8: u32 = 1;
pub const MI_UINT8: u32 = 2;
pub const MI_INT16: u32 = 3;
pub const MI_UINT16: u32 = 4;
pub const MI_INT32: u32 = 5;
pub const MI_UINT32: u32 = 6;
pub const MI_SINGLE: u32 = 7;
pub const MI_DOUBLE: u32 = 9;
pub const MI_INT64: u32 = 12;
pub const MI_UINT64: u32 = 13;
pub const MI_MATRIX: u32 = 14;
pub const MI_COMPRESSED: u32 = 15;
pub const MI_UTF8: u32 = 16;
pub const MI_UTF16: u32 = 17;

pub const MX_CELL: u32 = 1;
pub const MX_STRUCT: u32 = 2;
pub const MX_CHAR: u32 = 4;
pub const MX_SPARSE: u32 = 5;
pub const MX_DOUBLE: u32 = 6;
pub const MX_INT32: u32 = 12;
pub const MX_FUNCTION: u32 = 16;
pub const COMPLEX: u32 = 0x0800;
pub const LOGICAL: u32 = 0x0200;

/// A writer of one byte order.
#[derive(Clone, Copy)]
pub struct Mat {
    pub big: bool,
}

pub const LE: Mat = Mat { big: false };
pub const BE: Mat = Mat { big: true };

impl Mat {
    pub fn u32(self, v: u32) -> [u8; 4] {
        if self.big {
            v.to_be_bytes()
        } else {
            v.to_le_bytes()
        }
    }

    /// The 128-byte header.
    pub fn header(self) -> Vec<u8> {
        let mut h = b"MATLAB 5.0 MAT-file, test".to_vec();
        h.resize(116, b' ');
        h.extend_from_slice(&[0; 8]);
        if self.big {
            h.extend_from_slice(&[0x01, 0x00]);
            h.extend_from_slice(b"MI");
        } else {
            h.extend_from_slice(&[0x00, 0x01]);
            h.extend_from_slice(b"IM");
        }
        h
    }

    /// A data element: tag, data, padding to 8 bytes.
    pub fn element(self, ty: u32, data: &[u8]) -> Vec<u8> {
        let mut out = self.u32(ty).to_vec();
        out.extend_from_slice(&self.u32(data.len() as u32));
        out.extend_from_slice(data);
        while !out.len().is_multiple_of(8) {
            out.push(0);
        }
        out
    }

    /// A small data element (at most 4 bytes of data).
    pub fn small(self, ty: u32, data: &[u8]) -> Vec<u8> {
        assert!(data.len() <= 4);
        let mut out = self.u32(ty | ((data.len() as u32) << 16)).to_vec();
        out.extend_from_slice(data);
        out.resize(8, 0);
        out
    }

    /// Values of a storage type, in this byte order.
    pub fn values(self, ty: u32, values: &[f64]) -> Vec<u8> {
        let mut out = Vec::new();
        for &v in values {
            let b: Vec<u8> = match (ty, self.big) {
                (MI_INT8, _) => vec![v as i8 as u8],
                (MI_UINT8, _) => vec![v as u8],
                (MI_INT16, false) => (v as i16).to_le_bytes().to_vec(),
                (MI_INT16, true) => (v as i16).to_be_bytes().to_vec(),
                (MI_UINT16, false) => (v as u16).to_le_bytes().to_vec(),
                (MI_UINT16, true) => (v as u16).to_be_bytes().to_vec(),
                (MI_INT32, false) => (v as i32).to_le_bytes().to_vec(),
                (MI_INT32, true) => (v as i32).to_be_bytes().to_vec(),
                (MI_UINT32, false) => (v as u32).to_le_bytes().to_vec(),
                (MI_UINT32, true) => (v as u32).to_be_bytes().to_vec(),
                (MI_SINGLE, false) => (v as f32).to_le_bytes().to_vec(),
                (MI_SINGLE, true) => (v as f32).to_be_bytes().to_vec(),
                (MI_DOUBLE, false) => v.to_le_bytes().to_vec(),
                (MI_DOUBLE, true) => v.to_be_bytes().to_vec(),
                (MI_INT64, false) => (v as i64).to_le_bytes().to_vec(),
                (MI_INT64, true) => (v as i64).to_be_bytes().to_vec(),
                (MI_UINT64, false) => (v as u64).to_le_bytes().to_vec(),
                (MI_UINT64, true) => (v as u64).to_be_bytes().to_vec(),
                _ => panic!("storage type {ty}"),
            };
            out.extend_from_slice(&b);
        }
        out
    }

    /// The sub-elements of an array up to its name: flags, dimensions, name.
    pub fn array_head(self, flags: u32, dims: &[i32], name: &str) -> Vec<u8> {
        let mut flag_bytes = self.u32(flags).to_vec();
        flag_bytes.extend_from_slice(&[0; 4]);
        let mut out = self.element(MI_UINT32, &flag_bytes);
        let dim_bytes: Vec<u8> = dims.iter().flat_map(|&d| self.u32(d as u32)).collect();
        out.extend(self.element(MI_INT32, &dim_bytes));
        if name.len() <= 4 {
            out.extend(self.small(MI_INT8, name.as_bytes()));
        } else {
            out.extend(self.element(MI_INT8, name.as_bytes()));
        }
        out
    }

    /// A `miMATRIX` element: head, then `parts` (already encoded elements).
    pub fn matrix(self, flags: u32, dims: &[i32], name: &str, parts: &[Vec<u8>]) -> Vec<u8> {
        let mut body = self.array_head(flags, dims, name);
        for p in parts {
            body.extend_from_slice(p);
        }
        self.element(MI_MATRIX, &body)
    }

    /// A real numeric array of `class`, `values` column-major, stored as `storage`.
    pub fn numeric(
        self,
        class: u32,
        storage: u32,
        dims: &[i32],
        name: &str,
        values: &[f64],
    ) -> Vec<u8> {
        let data = self.values(storage, values);
        self.matrix(class, dims, name, &[self.element(storage, &data)])
    }

    /// A whole file: header and elements.
    pub fn file(self, elements: &[Vec<u8>]) -> Vec<u8> {
        let mut out = self.header();
        for e in elements {
            out.extend_from_slice(e);
        }
        out
    }
}

/// zlib-compresses `bytes`.
pub fn zlib(bytes: &[u8]) -> Vec<u8> {
    let mut enc = ZlibEncoder::new(Vec::new(), Compression::default());
    enc.write_all(bytes).unwrap();
    enc.finish().unwrap()
}

/// A `miCOMPRESSED` element holding `inner` (not padded, as MATLAB and scipy write it).
pub fn compressed(m: Mat, inner: &[u8]) -> Vec<u8> {
    let z = zlib(inner);
    let mut out = m.u32(MI_COMPRESSED).to_vec();
    out.extend_from_slice(&m.u32(z.len() as u32));
    out.extend_from_slice(&z);
    out
}
