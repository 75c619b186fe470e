//! The numeric storage types of a Level 5 MAT file (MathWorks, "MAT-File Format", Level 5, table
//! "MAT-File Data Types") and their conversion to `f64`.
//!
//! The stored type may be narrower than the array's class: MATLAB and scipy store a double array
//! whose values all fit, say, `int16` as `miINT16` to save space, so every integer and float
//! storage type is read whatever the class.

use super::element::Endian;

/// The `miINT8` .. `miUINT64` numeric storage types with their sizes in bytes.
const TYPES: [(u32, usize, &str); 10] = [
    (1, 1, "miINT8"),
    (2, 1, "miUINT8"),
    (3, 2, "miINT16"),
    (4, 2, "miUINT16"),
    (5, 4, "miINT32"),
    (6, 4, "miUINT32"),
    (7, 4, "miSINGLE"),
    (9, 8, "miDOUBLE"),
    (12, 8, "miINT64"),
    (13, 8, "miUINT64"),
];

/// The size in bytes of one value of numeric storage type `ty`, `None` for a non-numeric type.
pub(crate) fn type_size(ty: u32) -> Option<usize> {
    TYPES.iter().find(|t| t.0 == ty).map(|t| t.1)
}

/// The name of a data type, for messages (`miINT32`, or `type 42`).
pub(crate) fn type_name(ty: u32) -> String {
    match TYPES.iter().find(|t| t.0 == ty) {
        Some(t) => t.2.to_string(),
        None => match ty {
            14 => "miMATRIX".into(),
            15 => "miCOMPRESSED".into(),
            16 => "miUTF8".into(),
            17 => "miUTF16".into(),
            18 => "miUTF32".into(),
            other => format!("type {other}"),
        },
    }
}

fn chunks<const N: usize>(bytes: &[u8]) -> impl Iterator<Item = [u8; N]> + '_ {
    bytes.chunks_exact(N).map(|c| {
        let mut a = [0u8; N];
        a.copy_from_slice(c);
        a
    })
}

/// The values of `bytes` stored as numeric type `ty` (checked with [`type_size`] beforehand; any
/// other type gives no values), in stored order. 64-bit integers beyond 2^53 round to the
/// nearest `f64`.
pub(crate) fn to_f64(ty: u32, endian: Endian, bytes: &[u8]) -> Vec<f64> {
    let big = endian == Endian::Big;
    macro_rules! read {
        ($t:ty, $n:literal) => {
            chunks::<$n>(bytes)
                .map(|b| {
                    let v = if big {
                        <$t>::from_be_bytes(b)
                    } else {
                        <$t>::from_le_bytes(b)
                    };
                    v as f64
                })
                .collect()
        };
    }
    match ty {
        1 => bytes.iter().map(|&b| f64::from(b as i8)).collect(),
        2 => bytes.iter().map(|&b| f64::from(b)).collect(),
        3 => read!(i16, 2),
        4 => read!(u16, 2),
        5 => read!(i32, 4),
        6 => read!(u32, 4),
        7 => read!(f32, 4),
        9 => read!(f64, 8),
        12 => read!(i64, 8),
        13 => read!(u64, 8),
        _ => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_storage_type_reads_in_both_byte_orders() {
        assert_eq!(to_f64(1, Endian::Little, &[0xff, 7]), vec![-1.0, 7.0]);
        assert_eq!(to_f64(2, Endian::Big, &[0xff]), vec![255.0]);
        assert_eq!(to_f64(3, Endian::Big, &[0xff, 0xfe]), vec![-2.0]);
        assert_eq!(to_f64(4, Endian::Little, &[0x34, 0x12]), vec![4660.0]);
        assert_eq!(
            to_f64(5, Endian::Little, &(-70000i32).to_le_bytes()),
            vec![-70000.0]
        );
        assert_eq!(
            to_f64(6, Endian::Big, &4_000_000_000u32.to_be_bytes()),
            vec![4e9]
        );
        assert_eq!(to_f64(7, Endian::Little, &1.5f32.to_le_bytes()), vec![1.5]);
        assert_eq!(
            to_f64(9, Endian::Big, &(-2.25f64).to_be_bytes()),
            vec![-2.25]
        );
        assert_eq!(
            to_f64(12, Endian::Little, &(-5i64).to_le_bytes()),
            vec![-5.0]
        );
        assert_eq!(to_f64(13, Endian::Little, &9u64.to_le_bytes()), vec![9.0]);
        assert_eq!(type_size(8), None, "type 8 is reserved");
        assert_eq!(type_name(5), "miINT32");
    }
}
