//! The `.mat` reader's regression corpus: small hand-built files, one per case the reader must
//! get right or refuse with a message naming the cause (MathWorks, "MAT-File Format", Level 5).

use crate::matbytes::*;
use mshgnn_data::mat::{parse_mat, parse_mat_with, read_mat, MatLimits, MAX_DECOMPRESSED_BYTES};
use mshgnn_data::mat_writer::{mat_bytes, MatArray};
use mshgnn_data::DataError;
use std::path::Path;

const P: &str = "case.mat";

fn err(bytes: &[u8]) -> String {
    parse_mat(Path::new(P), bytes).unwrap_err().to_string()
}

/// `[2, 3]` row-major 1..6, column-major as a file holds it.
const COLUMN_MAJOR: [f64; 6] = [1.0, 4.0, 2.0, 5.0, 3.0, 6.0];
const ROW_MAJOR: [f64; 6] = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];

#[test]
fn int32_array_is_read_as_numbers() {
    // scipy.io.savemat writes a numpy int32 array as mxINT32_CLASS with miINT32 data.
    let bytes = LE.file(&[LE.numeric(MX_INT32, MI_INT32, &[2, 3], "q", &COLUMN_MAJOR)]);
    let m = parse_mat(Path::new(P), &bytes).unwrap();
    assert_eq!(m.names(), vec!["q"]);
    let q = m.matrix("q", 3, "t", "").unwrap();
    assert_eq!((q.rows, q.cols), (2, 3));
    assert_eq!(q.data, ROW_MAJOR);
}

#[test]
fn doubles_stored_in_every_narrower_type_are_read() {
    // MATLAB stores a double array whose values fit a smaller type in that type.
    for storage in [
        MI_INT8, MI_UINT8, MI_INT16, MI_UINT16, MI_INT32, MI_UINT32, MI_SINGLE, MI_DOUBLE,
        MI_INT64, MI_UINT64,
    ] {
        let bytes = LE.file(&[LE.numeric(MX_DOUBLE, storage, &[2, 3], "x", &COLUMN_MAJOR)]);
        let m = parse_mat(Path::new(P), &bytes).unwrap();
        assert_eq!(
            m.matrix("x", 3, "t", "").unwrap().data,
            ROW_MAJOR,
            "storage {storage}"
        );
    }
}

#[test]
fn logical_arrays_are_numbers() {
    let bytes = LE.file(&[LE.numeric(9 | LOGICAL, MI_UINT8, &[1, 4], "c", &[1.0, 0.0, 0.0, 1.0])]);
    let m = parse_mat(Path::new(P), &bytes).unwrap();
    assert_eq!(
        m.matrix("c", 4, "t", "").unwrap().data,
        vec![1.0, 0.0, 0.0, 1.0]
    );
}

#[test]
fn big_endian_files_read_like_little_endian_ones() {
    let bytes = BE.file(&[
        BE.numeric(MX_DOUBLE, MI_DOUBLE, &[2, 3], "q", &COLUMN_MAJOR),
        BE.numeric(MX_INT32, MI_INT16, &[2, 3], "long_name", &COLUMN_MAJOR),
    ]);
    let m = parse_mat(Path::new(P), &bytes).unwrap();
    assert_eq!(m.names(), vec!["q", "long_name"]);
    assert_eq!(m.matrix("q", 3, "t", "").unwrap().data, ROW_MAJOR);
    assert_eq!(m.matrix("long_name", 3, "t", "").unwrap().data, ROW_MAJOR);
}

#[test]
fn compressed_variables_read_like_plain_ones() {
    let plain = mat_bytes(&[MatArray::double("q", 2, 3, &ROW_MAJOR)]).unwrap();
    let mut bytes = plain[..128].to_vec();
    bytes.extend(compressed(LE, &plain[128..]));
    bytes.extend(LE.numeric(MX_DOUBLE, MI_DOUBLE, &[1, 1], "after", &[7.0]));
    let m = parse_mat(Path::new(P), &bytes).unwrap();
    assert_eq!(m.names(), vec!["q", "after"]);
    assert_eq!(m.matrix("q", 3, "t", "").unwrap().data, ROW_MAJOR);
    assert_eq!(m.matrix("after", 1, "t", "").unwrap().data, vec![7.0]);
}

#[test]
fn zlib_bomb_is_refused_naming_the_limit() {
    // A tag claiming ~4 GiB, then 16 MiB of zeros: the compressed bytes are a few kilobytes.
    let mut inner = LE.u32(MI_MATRIX).to_vec();
    inner.extend_from_slice(&LE.u32(0xFFFF_FFF0));
    inner.resize(16 << 20, 0);
    let bomb = compressed(LE, &inner);
    assert!(bomb.len() < 64 << 10, "{} compressed bytes", bomb.len());
    let e = err(&LE.file(&[bomb]));
    assert!(
        e.contains("case.mat: not a readable MATLAB Level 5 file: compressed element at byte 128 claims 4294967288 bytes decompressed"),
        "{e}"
    );
    assert!(
        e.contains(&format!(
            "limit of {MAX_DECOMPRESSED_BYTES} bytes (2 GiB) of decompressed data per file"
        )),
        "{e}"
    );
}

#[test]
fn compressed_data_over_a_smaller_limit_is_refused() {
    // The claim fits the default limit, not this one: nothing past the limit is decompressed.
    let plain = mat_bytes(&[MatArray::double("big", 1000, 10, &[0.5; 10_000])]).unwrap();
    let bytes = LE.file(&[compressed(LE, &plain[128..])]);
    let limits = MatLimits {
        max_decompressed_bytes: 64 << 10,
    };
    let e = parse_mat_with(Path::new(P), &bytes, &limits)
        .unwrap_err()
        .to_string();
    assert!(e.contains("limit of 65536 bytes (64 KiB)"), "{e}");
    // Two elements share one budget per file.
    let small = mat_bytes(&[MatArray::double("s", 1, 1000, &[0.5; 1000])]).unwrap();
    let two = LE.file(&[compressed(LE, &small[128..]), compressed(LE, &small[128..])]);
    let limits = MatLimits {
        max_decompressed_bytes: 12_000,
    };
    let e = parse_mat_with(Path::new(P), &two, &limits)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("more than the") && e.contains("left of the limit of 12000"),
        "{e}"
    );
    assert!(parse_mat(Path::new(P), &two).is_ok());
}

#[test]
fn a_stream_longer_than_its_element_is_read_only_as_far_as_the_claim() {
    let plain = mat_bytes(&[MatArray::double("q", 2, 3, &ROW_MAJOR)]).unwrap();
    let mut inner = plain[128..].to_vec();
    inner.resize(inner.len() + (32 << 20), 0);
    let limits = MatLimits {
        max_decompressed_bytes: 1 << 20,
    };
    let m = parse_mat_with(Path::new(P), &LE.file(&[compressed(LE, &inner)]), &limits).unwrap();
    assert_eq!(m.matrix("q", 3, "t", "").unwrap().data, ROW_MAJOR);
}

#[test]
fn corrupt_zlib_data_is_named() {
    let mut c = compressed(
        LE,
        &mat_bytes(&[MatArray::double("q", 1, 1, &[1.0])]).unwrap()[128..],
    );
    for b in c.iter_mut().skip(10) {
        *b ^= 0x5a;
    }
    let e = err(&LE.file(&[c]));
    assert!(e.contains("compressed element at byte 128"), "{e}");
}

#[test]
fn char_array_is_named_as_text_not_missing() {
    let text = LE.element(MI_UTF16, &[b'h', 0, b'i', 0]);
    let bytes = LE.file(&[
        LE.matrix(MX_CHAR, &[1, 2], "q", &[text]),
        LE.numeric(MX_DOUBLE, MI_DOUBLE, &[1, 1], "x", &[1.0]),
    ]);
    let m = parse_mat(Path::new(P), &bytes).unwrap();
    assert_eq!(m.names(), vec!["x"]);
    assert!(!m.contains("q"));
    let e = m.matrix("q", 12, "t", "").unwrap_err();
    assert!(matches!(e, DataError::NotNumeric { .. }), "{e}");
    assert_eq!(
        e.to_string(),
        "case.mat: q is a char array (text), not a numeric array"
    );
}

#[test]
fn struct_cell_sparse_and_function_handle_are_named() {
    let field_len = LE.small(MI_INT32, &LE.u32(32));
    let mut names = b"a".to_vec();
    names.resize(32, 0);
    let fields = LE.element(MI_INT8, &names);
    let field = LE.numeric(MX_DOUBLE, MI_DOUBLE, &[1, 1], "", &[1.0]);
    let bytes = LE.file(&[
        LE.matrix(MX_STRUCT, &[1, 1], "s", &[field_len, fields, field.clone()]),
        LE.matrix(MX_CELL, &[1, 1], "c", &[field]),
        LE.matrix(MX_SPARSE, &[2, 2], "sp", &[]),
        LE.matrix(MX_FUNCTION, &[1, 1], "f", &[]),
    ]);
    let m = parse_mat(Path::new(P), &bytes).unwrap();
    assert!(m.names().is_empty());
    for (key, what) in [
        ("s", "a struct"),
        ("c", "a cell array"),
        ("sp", "a sparse array"),
        ("f", "a function handle"),
    ] {
        let e = m.matrix(key, 1, "t", "").unwrap_err().to_string();
        assert_eq!(e, format!("case.mat: {key} is {what}, not a numeric array"));
    }
    let e = m
        .matrix("absent", 1, "fmt", "a, b")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("array absent is missing (fmt files hold a, b)"),
        "{e}"
    );
}

#[test]
fn complex_arrays_are_refused_as_complex() {
    let re = LE.element(MI_DOUBLE, &LE.values(MI_DOUBLE, &[1.0, 2.0]));
    let im = LE.element(MI_DOUBLE, &LE.values(MI_DOUBLE, &[3.0, 4.0]));
    let bytes = LE.file(&[LE.matrix(MX_DOUBLE | COMPLEX, &[1, 2], "z", &[re, im])]);
    let e = parse_mat(Path::new(P), &bytes)
        .unwrap()
        .matrix("z", 2, "t", "")
        .unwrap_err()
        .to_string();
    assert!(e.contains("case.mat: array z: complex values"), "{e}");
}

#[test]
fn three_dimensional_arrays_are_refused_naming_the_shape() {
    let values = [0.0; 24];
    let bytes = LE.file(&[LE.numeric(MX_DOUBLE, MI_DOUBLE, &[2, 3, 4], "v", &values)]);
    let m = parse_mat(Path::new(P), &bytes).unwrap();
    let e = m.matrix("v", 3, "t", "").unwrap_err().to_string();
    assert!(e.contains("array v: a 3-D array of shape [2, 3, 4]"), "{e}");
    // A trailing singleton dimension is still 2-D.
    let bytes = LE.file(&[LE.numeric(MX_DOUBLE, MI_DOUBLE, &[2, 3, 1], "v", &COLUMN_MAJOR)]);
    let m = parse_mat(Path::new(P), &bytes).unwrap();
    assert_eq!(m.matrix("v", 3, "t", "").unwrap().data, ROW_MAJOR);
}

#[test]
fn truncated_file_names_the_element_and_sizes() {
    let good = mat_bytes(&[MatArray::double("q", 2, 3, &ROW_MAJOR)]).unwrap();
    let cut = &good[..good.len() - 8];
    let e = err(cut);
    let claimed = good.len() - 128 - 8;
    let has = cut.len() - 128 - 8;
    assert!(
        e.contains(&format!(
            "truncated: element at byte 128 claims {claimed} bytes, file has {has}"
        )),
        "{e}"
    );
}

#[test]
fn lying_length_is_refused_before_allocating() {
    let mut bytes = LE.header();
    bytes.extend_from_slice(&LE.u32(MI_MATRIX));
    bytes.extend_from_slice(&LE.u32(0xFFFF_FFF8));
    bytes.extend_from_slice(&[0; 64]);
    let e = err(&bytes);
    assert!(
        e.contains("element at byte 128 claims 4294967288 bytes, file has 64"),
        "{e}"
    );
}

#[test]
fn dimensions_whose_product_overflows_are_refused() {
    let big = i32::MAX;
    let bytes = LE.file(&[LE.matrix(
        MX_DOUBLE,
        &[big, big, big, big],
        "o",
        &[LE.element(MI_DOUBLE, &[])],
    )]);
    let e = err(&bytes);
    assert!(
        e.contains("array o at byte 128: dimensions") && e.contains("overflow"),
        "{e}"
    );
    // A product that fits but disagrees with the data is refused too.
    let bytes = LE.file(&[LE.numeric(MX_DOUBLE, MI_DOUBLE, &[5, 5], "d", &[1.0; 3])]);
    let e = err(&bytes);
    assert!(
        e.contains(
            "dimensions [5, 5] need 25 values (200 bytes of miDOUBLE), its data have 24 bytes"
        ),
        "{e}"
    );
}

#[test]
fn empty_file_is_named_empty() {
    assert!(err(&[]).contains("case.mat: not a readable MATLAB Level 5 file: empty file"));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("zero.mat");
    std::fs::write(&path, b"").unwrap();
    let e = read_mat(&path).unwrap_err().to_string();
    assert!(
        e.contains("zero.mat: not a readable MATLAB Level 5 file: empty file"),
        "{e}"
    );
}

#[test]
fn header_without_an_endian_indicator_is_not_level5() {
    let mut bytes = LE.header();
    bytes[126..128].copy_from_slice(b"XX");
    assert!(
        err(&bytes).contains("no endian indicator"),
        "{}",
        err(&bytes)
    );
    let mut bytes = LE.header();
    bytes[124] = 0x07;
    assert!(
        err(&bytes).contains("header version 0x0107"),
        "{}",
        err(&bytes)
    );
}

#[test]
fn unknown_elements_are_skipped_silently() {
    // matfile 0.5 printed "Unsupported variable type" on stdout for these.
    let bytes = LE.file(&[
        LE.element(99, &[1, 2, 3]),
        LE.element(MI_UTF8, b"note"),
        LE.numeric(MX_DOUBLE, MI_DOUBLE, &[1, 1], "x", &[2.0]),
    ]);
    let m = parse_mat(Path::new(P), &bytes).unwrap();
    assert_eq!(m.names(), vec!["x"]);
}

#[test]
fn devices_and_pipes_are_refused_without_reading() {
    // /dev/zero never ends and /dev/null is no data file: both are refused from their metadata.
    for dev in ["/dev/zero", "/dev/null"] {
        let e = read_mat(Path::new(dev)).unwrap_err();
        assert!(matches!(e, DataError::InputFile { .. }), "{e}");
        assert!(e.to_string().contains("not a regular file"), "{e}");
    }
    let dir = tempfile::tempdir().unwrap();
    let e = read_mat(dir.path()).unwrap_err().to_string();
    assert!(e.contains("not a regular file (a folder)"), "{e}");
    // A FIFO's open would block until a writer came; it is refused before the open.
    let fifo = dir.path().join("pipe.mat");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.map(|s| s.success()).unwrap_or(false) {
        let e = read_mat(&fifo).unwrap_err().to_string();
        assert!(
            e.contains("pipe.mat: not a regular file (a pipe, socket or device)"),
            "{e}"
        );
    }
}

#[test]
fn file_over_the_size_limit_is_refused_before_reading() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.mat");
    let f = std::fs::File::create(&path).unwrap();
    // A sparse file: its length is past the limit, its blocks are not on disk.
    f.set_len(mshgnn_data::fsutil::MAX_DATA_FILE_BYTES + 1)
        .unwrap();
    let e = read_mat(&path).unwrap_err().to_string();
    assert!(
        e.contains("huge.mat: 4294967297 bytes, larger than the limit of 4294967296 bytes (4 GiB)"),
        "{e}"
    );
}

#[test]
fn hand_built_bytes_match_the_writer() {
    // The corpus's builder writes what the project's writer (read by MATLAB and scipy) writes.
    let written = mat_bytes(&[MatArray::double("q", 2, 3, &ROW_MAJOR)]).unwrap();
    let built = LE.numeric(MX_DOUBLE, MI_DOUBLE, &[2, 3], "q", &COLUMN_MAJOR);
    assert_eq!(&written[128..], &built[..]);
    let written = mat_bytes(&[MatArray::double("imu_acc", 1, 1, &[2.0])]).unwrap();
    let built = LE.numeric(MX_DOUBLE, MI_DOUBLE, &[1, 1], "imu_acc", &[2.0]);
    assert_eq!(&written[128..], &built[..]);
}

/// A file with elements that carry no variables: a top-level element of an unknown type, text.
fn file_with_unknown_elements() -> Vec<u8> {
    LE.file(&[
        LE.element(99, &[1, 2, 3]),
        LE.element(MI_UTF8, b"note"),
        LE.matrix(
            MX_CHAR,
            &[1, 2],
            "txt",
            &[LE.element(MI_UTF16, &[b'h', 0, b'i', 0])],
        ),
        LE.numeric(MX_DOUBLE, MI_DOUBLE, &[1, 1], "x", &[2.0]),
    ])
}

#[test]
fn parsing_prints_nothing_on_stdout() {
    // `--json` promises one JSON object on stdout; matfile 0.5 printed "Unsupported variable
    // type" there. The parse runs in a child test process whose stdout is captured.
    const CHILD: &str = "MSHGNN_DATA_PARSE_CHILD";
    if std::env::var_os(CHILD).is_some() {
        println!("CHILD-BEGIN");
        let names = parse_mat(Path::new(P), &file_with_unknown_elements()).map(|m| {
            let _ = m.matrix("txt", 2, "t", "");
            m.names().iter().map(|n| n.to_string()).collect::<Vec<_>>()
        });
        println!("CHILD-DONE {names:?}");
        return;
    }
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "reader::parsing_prints_nothing_on_stdout",
            "--nocapture",
        ])
        .args(["--test-threads", "1"])
        .env(CHILD, "1")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let begin = stdout
        .find("CHILD-BEGIN\n")
        .map(|i| i + "CHILD-BEGIN\n".len());
    let end = stdout.find("CHILD-DONE");
    let printed = match (begin, end) {
        (Some(b), Some(e)) if b <= e => &stdout[b..e],
        _ => panic!("markers missing: {stdout}"),
    };
    assert_eq!(printed, "", "the parse printed on stdout");
    assert!(stdout.contains("CHILD-DONE Ok([\"x\"])"), "{stdout}");
    assert!(out.status.success(), "{stdout}");
}
