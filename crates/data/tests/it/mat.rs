//! The project's MAT v5 writer, read back with the project's reader.

use mshgnn_data::mat::{parse_mat, read_mat};
use mshgnn_data::mat_writer::{mat_bytes, write_mat, MatArray, HEADER_TEXT};
use mshgnn_data::DataError;
use std::path::Path;

#[test]
fn header_is_fixed_level5_little_endian() {
    let bytes = mat_bytes(&[MatArray::double("a", 1, 1, &[1.0])]).unwrap();
    assert!(bytes.starts_with(HEADER_TEXT.as_bytes()));
    assert!(bytes[HEADER_TEXT.len()..116].iter().all(|&b| b == b' '));
    assert_eq!(&bytes[124..126], &[0x00, 0x01]);
    assert_eq!(&bytes[126..128], b"IM");
    assert_eq!(bytes.len() % 8, 0);
    // Same arrays, same bytes (no date in the header).
    assert_eq!(
        bytes,
        mat_bytes(&[MatArray::double("a", 1, 1, &[1.0])]).unwrap()
    );
}

#[test]
fn writer_output_reads_back_row_major() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("x.mat");
    let a: Vec<f64> = (0..12).map(|i| i as f64 * 1.5 - 3.0).collect(); // [4, 3]
    let long: Vec<f64> = (0..10).map(|i| (i * i) as f64).collect(); // [2, 5]
    write_mat(
        &path,
        &[
            MatArray::double("q", 4, 3, &a),
            MatArray::double("imu_omega", 2, 5, &long),
            MatArray::double("empty", 0, 3, &[]),
        ],
    )
    .unwrap();
    // Column-major in the file: the first values after q's data tag are column 0 (a[0], a[3], ...).
    let bytes = std::fs::read(&path).unwrap();
    let at = 128 + 8 + 16 + 16 + 8 + 8;
    let first =
        |k: usize| f64::from_le_bytes(bytes[at + 8 * k..at + 8 * k + 8].try_into().unwrap());
    assert_eq!((first(0), first(1), first(4)), (a[0], a[3], a[1]));
    let m = read_mat(&path).unwrap();
    assert_eq!(m.names(), vec!["q", "imu_omega", "empty"]);
    let q = m.matrix("q", 3, "test", "").unwrap();
    assert_eq!((q.rows, q.cols), (4, 3));
    assert_eq!(q.data, a);
    let w = m.matrix("imu_omega", 5, "test", "").unwrap();
    assert_eq!(w.data, long);
    let e = m.matrix("empty", 3, "test", "").unwrap();
    assert_eq!(e.rows, 0);
}

#[test]
fn singles_and_one_row_arrays() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.mat");
    let v: Vec<f32> = vec![0.5, -2.0, 3.25, 1e-3, 7.0, 8.0];
    let row = [1.0, 2.0, 3.0];
    write_mat(
        &path,
        &[
            MatArray::single("sgl", 2, 3, &v),
            MatArray::double("row", 1, 3, &row),
            MatArray::double("col", 3, 1, &row),
        ],
    )
    .unwrap();
    let m = read_mat(&path).unwrap();
    let s = m.matrix("sgl", 3, "t", "").unwrap();
    assert_eq!(s.data, v.iter().map(|&x| f64::from(x)).collect::<Vec<_>>());
    assert_eq!(m.matrix("row", 3, "t", "").unwrap().data, row.to_vec());
    // A [3, 1] vector where [N, 3] is expected is one row.
    let c = m.matrix("col", 3, "t", "").unwrap();
    assert_eq!((c.rows, c.cols, c.data.clone()), (1, 3, row.to_vec()));
}

#[test]
fn writer_rejects_bad_arrays() {
    let bad_name = mat_bytes(&[MatArray::double("1x", 1, 1, &[0.0])]);
    assert!(matches!(bad_name, Err(DataError::Invalid { .. })));
    let bad_len = mat_bytes(&[MatArray::double("a", 2, 2, &[0.0; 3])]);
    assert!(bad_len
        .unwrap_err()
        .to_string()
        .contains("3 values for shape [2, 2]"));
    let twice = mat_bytes(&[
        MatArray::double("a", 1, 1, &[0.0]),
        MatArray::double("a", 1, 1, &[0.0]),
    ]);
    assert!(twice.unwrap_err().to_string().contains("given twice"));
}

#[test]
fn garbage_is_an_error_not_a_panic() {
    let good = mat_bytes(&[
        MatArray::double("q", 5, 12, &[1.0; 60]),
        MatArray::double("imu_acc", 5, 3, &[2.0; 15]),
    ])
    .unwrap();
    let p = Path::new("garbage.mat");
    // Truncations of a valid file.
    for cut in (0..good.len()).step_by(13) {
        let r = parse_mat(p, &good[..cut]);
        if let Ok(m) = r {
            // A truncation may still parse (e.g. cut right after the header); then arrays are
            // missing or complete, never wrong.
            if let Ok(q) = m.matrix("q", 12, "t", "") {
                assert_eq!(q.data, vec![1.0; 60]);
            }
        }
    }
    // Deterministic pseudo-random bytes, with and without a valid header in front.
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut random = vec![0u8; 4096];
    for b in random.iter_mut() {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        *b = (x >> 24) as u8;
    }
    let e = parse_mat(p, &random).unwrap_err();
    assert!(
        e.to_string()
            .contains("garbage.mat: not a readable MATLAB Level 5 file"),
        "{e}"
    );
    let mut headed = good[..128].to_vec();
    headed.extend_from_slice(&random);
    let _ = parse_mat(p, &headed); // must not panic
                                   // Corrupt one byte at a time in the element tags.
    for i in (128..good.len().min(400)).step_by(3) {
        let mut b = good.clone();
        b[i] ^= 0xA5;
        let _ = parse_mat(p, &b);
    }
}
