//! The preprocessed store: round trip, checks on load, crash-safe rewrites.

use mshgnn_data::formats::{Format, TargetKind};
use mshgnn_data::store::{
    channels, load_store, npz_bytes, read_manifest, read_npz, write_store, Sequence, StoreHeader,
    Targets,
};
use mshgnn_data::DataError;
use std::path::Path;

fn header() -> StoreHeader {
    StoreHeader {
        format: Format::UmichContact,
        robot: "mini_cheetah".into(),
        rate_hz: Some(1000.0),
        channels: channels(&[("imu_acc", 3), ("q", 2)]),
        targets: Targets {
            kind: TargetKind::Contact,
            columns: 2,
            names: vec!["a".into(), "b".into()],
            vertical: Vec::new(),
        },
        generator: None,
        sources: vec!["raw/one.mat".into(), "raw/two.mat".into()],
    }
}

fn seq(name: &str, samples: usize, split: Option<&str>) -> Sequence {
    Sequence {
        name: name.into(),
        inputs: (0..samples * 5).map(|i| i as f32 * 0.5).collect(),
        targets: (0..samples * 2).map(|i| (i % 2) as f32).collect(),
        samples,
        split: split.map(String::from),
        vertical: Vec::new(),
    }
}

#[test]
fn round_trip_and_manifest_contract() {
    let dir = tempfile::tempdir().unwrap();
    let seqs = vec![seq("one", 4, None), seq("two", 3, Some("test"))];
    let written = write_store(dir.path(), &header(), &seqs).unwrap();
    let (m, loaded) = load_store(dir.path()).unwrap();
    assert_eq!(m, written);
    assert_eq!(loaded, seqs);
    assert_eq!(m.inputs_width, 5);
    assert_eq!(m.sequences[1].file, "two.npz");
    assert_eq!(m.sequences[1].source, "raw/two.mat");
    assert_eq!(m.checksum.len(), 64);

    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("manifest.json")).unwrap()).unwrap();
    assert_eq!(json["format"], "umich-contact");
    assert_eq!(json["rate_hz"], 1000.0);
    assert_eq!(json["channels"][1]["name"], "q");
    assert_eq!(json["channels"][1]["offset"], 3);
    assert_eq!(json["channels"][1]["columns"], 2);
    assert_eq!(json["targets"]["kind"], "contact");
    assert_eq!(json["sequences"][0]["split"], serde_json::Value::Null);
    assert_eq!(json["sequences"][1]["split"], "test");
    assert!(json.get("generator").is_none());
    // No temporary files left behind.
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, vec!["manifest.json", "one.npz", "two.npz"]);
}

#[test]
fn rewrite_replaces_and_tidies() {
    let dir = tempfile::tempdir().unwrap();
    write_store(
        dir.path(),
        &header(),
        &[seq("one", 4, None), seq("two", 3, None)],
    )
    .unwrap();
    std::fs::write(dir.path().join("notes.txt"), "mine").unwrap();
    let mut h = header();
    h.sources = vec![];
    write_store(dir.path(), &h, &[seq("three", 2, Some("train"))]).unwrap();
    let (m, s) = load_store(dir.path()).unwrap();
    assert_eq!(m.sequences.len(), 1);
    assert_eq!(s[0].name, "three");
    assert_eq!(m.sequences[0].source, "generated");
    assert!(!dir.path().join("one.npz").exists());
    assert!(dir.path().join("notes.txt").exists()); // not ours: left alone
}

#[test]
fn incomplete_store_has_no_manifest() {
    // A crash between removing the old manifest and writing the new one leaves sequence files
    // but no manifest: such a folder is never taken for a store.
    let dir = tempfile::tempdir().unwrap();
    write_store(
        dir.path(),
        &header(),
        &[seq("one", 4, None), seq("two", 3, None)],
    )
    .unwrap();
    std::fs::remove_file(dir.path().join("manifest.json")).unwrap();
    let e = load_store(dir.path()).unwrap_err();
    assert!(e.to_string().contains("not a preprocessed store"), "{e}");
}

fn replace_sequence_file(dir: &Path, file: &str, inputs: &[f32], rows: usize, cols: usize) {
    let path = dir.join(file);
    let targets = vec![0f32; rows * 2];
    let bytes = npz_bytes(
        &path,
        &[
            ("inputs", rows, cols, inputs),
            ("targets", rows, 2, &targets),
        ],
    )
    .unwrap();
    std::fs::write(&path, bytes).unwrap();
    // Re-sign the manifest so that only the content check can fail.
    let mut m = read_manifest(dir).unwrap();
    mshgnn_data::store::sign_manifest(dir, &mut m).unwrap();
    std::fs::write(dir.join("manifest.json"), serde_json::to_vec(&m).unwrap()).unwrap();
}

#[test]
fn load_checks_shapes_and_values() {
    let dir = tempfile::tempdir().unwrap();
    write_store(
        dir.path(),
        &header(),
        &[seq("one", 4, None), seq("two", 3, None)],
    )
    .unwrap();
    // Wrong width.
    replace_sequence_file(dir.path(), "two.npz", &[0.0; 12], 3, 4);
    let e = load_store(dir.path()).unwrap_err();
    assert!(matches!(e, DataError::StoreShape { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("two.npz: array inputs has shape [3, 4], the manifest says [3, 5]"),
        "{e}"
    );
    // NaN.
    let mut v = vec![0f32; 15];
    v[7] = f32::NAN;
    replace_sequence_file(dir.path(), "two.npz", &v, 3, 5);
    let e = load_store(dir.path()).unwrap_err();
    assert!(
        e.to_string()
            .contains("two.npz: array inputs: 1 non-finite values, first at row 1 column 2"),
        "{e}"
    );
    // Missing file.
    std::fs::remove_file(dir.path().join("one.npz")).unwrap();
    let e = load_store(dir.path()).unwrap_err();
    assert!(e.to_string().contains("one.npz: cannot read"), "{e}");
}

#[test]
fn malformed_manifests() {
    let dir = tempfile::tempdir().unwrap();
    write_store(
        dir.path(),
        &header(),
        &[seq("one", 4, None), seq("two", 3, None)],
    )
    .unwrap();
    let path = dir.path().join("manifest.json");
    let good = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, "{ not json").unwrap();
    assert!(load_store(dir.path())
        .unwrap_err()
        .to_string()
        .contains("manifest.json: json:"));
    std::fs::write(&path, good.replace("\"one.npz\"", "\"../one.npz\"")).unwrap();
    let e = load_store(dir.path()).unwrap_err().to_string();
    assert!(
        e.contains("sequences[0].file") && e.contains("not a plain file name"),
        "{e}"
    );
    std::fs::write(
        &path,
        good.replace("\"inputs_width\": 5", "\"inputs_width\": 6"),
    )
    .unwrap();
    assert!(load_store(dir.path())
        .unwrap_err()
        .to_string()
        .contains("inputs_width"));
}

#[test]
fn write_refuses_inconsistent_sequences() {
    let dir = tempfile::tempdir().unwrap();
    let mut bad = seq("one", 4, None);
    bad.inputs.pop();
    assert!(write_store(dir.path(), &header(), &[bad, seq("two", 1, None)]).is_err());
    let e = write_store(
        dir.path(),
        &header(),
        &[seq("one", 1, None), seq("one", 1, None)],
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("two sequences have this name"),
        "{e}"
    );
    let mut h = header();
    h.sources = vec![];
    assert!(write_store(dir.path(), &h, &[seq("../x", 1, None)]).is_err());
    assert!(write_store(dir.path(), &h, &[seq("manifest", 1, None)]).is_ok());
}

#[test]
fn existing_folder_with_foreign_files_is_not_written_into() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("passwd"), b"root:x:0:0\n").unwrap();
    let e = write_store(
        dir.path(),
        &header(),
        &[seq("one", 4, None), seq("two", 3, None)],
    )
    .unwrap_err();
    assert!(matches!(e, DataError::NotAStore { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("holds \"passwd\" but no store manifest.json"),
        "{e}"
    );
    // Nothing was written beside the foreign file.
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1);

    // A manifest.json that is not ours is not replaced either.
    let other = tempfile::tempdir().unwrap();
    std::fs::write(
        other.path().join("manifest.json"),
        b"{\"name\": \"web app\"}",
    )
    .unwrap();
    let e = write_store(
        other.path(),
        &header(),
        &[seq("one", 4, None), seq("two", 3, None)],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("holds a manifest.json that is not a store manifest"),
        "{e}"
    );
    assert_eq!(
        std::fs::read(other.path().join("manifest.json")).unwrap(),
        b"{\"name\": \"web app\"}"
    );
    // A file where the folder should be.
    let file = other.path().join("plain");
    std::fs::write(&file, b"x").unwrap();
    let e = write_store(
        &file,
        &header(),
        &[seq("one", 4, None), seq("two", 3, None)],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("exists and is not a folder"), "{e}");
}

#[test]
fn store_folders_of_ours_are_rewritten() {
    let dir = tempfile::tempdir().unwrap();
    let seqs = vec![seq("one", 4, None), seq("two", 3, None)];
    write_store(dir.path(), &header(), &seqs).unwrap();
    // A rewrite of a store is allowed.
    write_store(dir.path(), &header(), &seqs).unwrap();
    // So is a folder that an interrupted write left with sequence files but no manifest.
    std::fs::remove_file(dir.path().join("manifest.json")).unwrap();
    write_store(dir.path(), &header(), &seqs).unwrap();
    load_store(dir.path()).unwrap();
}

#[test]
fn manifest_that_is_a_folder_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("manifest.json")).unwrap();
    let e = read_manifest(dir.path()).unwrap_err().to_string();
    assert!(
        e.contains("manifest.json: not a regular file (a folder)"),
        "{e}"
    );
}

/// An `.npz` holding `inputs.npy` with this header dictionary and these data bytes.
fn npz_with_header(dict: &str, data: &[u8]) -> Vec<u8> {
    use std::io::Write;
    let mut header = dict.as_bytes().to_vec();
    while !(10 + header.len() + 1).is_multiple_of(64) {
        header.push(b' ');
    }
    header.push(b'\n');
    let mut npy = b"\x93NUMPY\x01\x00".to_vec();
    npy.extend_from_slice(&(header.len() as u16).to_le_bytes());
    npy.extend_from_slice(&header);
    npy.extend_from_slice(data);
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    zip.start_file("inputs.npy", options).unwrap();
    zip.write_all(&npy).unwrap();
    zip.finish().unwrap().into_inner()
}

#[test]
fn npz_header_claiming_a_huge_shape_is_refused_before_allocating() {
    let data = [0u8; 8];
    let ok = npz_with_header(
        "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2), }",
        &data,
    );
    let p = Path::new("seq.npz");
    assert_eq!(read_npz::<f32>(p, &ok, "inputs").unwrap().shape(), [1, 2]);
    // 10^12 x 2 f32 values would be 8 TB: ndarray-npy allocates that before reading.
    let huge = npz_with_header(
        "{'descr': '<f4', 'fortran_order': False, 'shape': (1000000000000, 2), }",
        &data,
    );
    let e = read_npz::<f32>(p, &huge, "inputs").unwrap_err().to_string();
    assert!(
        e.contains("seq.npz: array inputs: its header claims shape [1000000000000, 2], more values than the 8 data bytes stored"),
        "{e}"
    );
    let overflow = npz_with_header(
        "{'descr': '<f4', 'fortran_order': False, 'shape': (18446744073709551615, 2), }",
        &data,
    );
    assert!(read_npz::<f32>(p, &overflow, "inputs").is_err());
}

/// A store of three sequences (train, val, test splits), its folder and its manifest's text.
fn split_store() -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let mut h = header();
    h.sources = vec![];
    write_store(
        dir.path(),
        &h,
        &[
            seq("first", 4, Some("train")),
            seq("second", 3, Some("val")),
            seq("third", 2, Some("test")),
        ],
    )
    .unwrap();
    let text = std::fs::read_to_string(dir.path().join("manifest.json")).unwrap();
    (dir, text)
}

/// Writes `edited` as the store's manifest and returns the error loading it gives.
fn load_edited(dir: &Path, edited: &str) -> DataError {
    std::fs::write(dir.join("manifest.json"), edited).unwrap();
    load_store(dir).unwrap_err()
}

#[test]
fn a_swapped_split_in_a_store_manifest_is_refused() {
    let (dir, text) = split_store();
    let edited = text
        .replace("\"split\": \"train\"", "\"split\": \"SWAP\"")
        .replace("\"split\": \"test\"", "\"split\": \"train\"")
        .replace("\"split\": \"SWAP\"", "\"split\": \"test\"");
    assert_ne!(edited, text);
    let e = load_edited(dir.path(), &edited);
    assert!(matches!(e, DataError::Checksum { .. }), "{e}");
    let e = e.to_string();
    assert!(
        e.contains("manifest.json: checksum")
            && e.contains("sequences[0].split")
            && e.contains("sequences[2].split")
            && e.contains("preprocess again"),
        "{e}"
    );
}

#[test]
fn swapped_sequence_names_in_a_store_manifest_are_refused() {
    let (dir, text) = split_store();
    let edited = text
        .replace("\"name\": \"first\"", "\"name\": \"SWAP\"")
        .replace("\"name\": \"third\"", "\"name\": \"first\"")
        .replace("\"name\": \"SWAP\"", "\"name\": \"third\"");
    assert_ne!(edited, text);
    let e = load_edited(dir.path(), &edited).to_string();
    assert!(
        e.contains("sequences[0].name") && e.contains("sequences[2].name"),
        "{e}"
    );
}

#[test]
fn swapped_channel_names_in_a_store_manifest_are_refused() {
    let (dir, text) = split_store();
    let edited = text
        .replace("\"name\": \"imu_acc\"", "\"name\": \"SWAP\"")
        .replace("\"name\": \"q\"", "\"name\": \"imu_acc\"")
        .replace("\"name\": \"SWAP\"", "\"name\": \"q\"");
    assert_ne!(edited, text);
    let e = load_edited(dir.path(), &edited).to_string();
    assert!(
        e.contains("channels[0].name") && e.contains("channels[1].name"),
        "{e}"
    );
}

#[test]
fn an_edited_robot_or_rate_or_digest_in_a_store_manifest_is_refused() {
    let (dir, text) = split_store();
    let e = load_edited(dir.path(), &text.replace("mini_cheetah", "a1")).to_string();
    assert!(e.contains("robot"), "{e}");
    let e = load_edited(dir.path(), &text.replace("1000.0", "500.0")).to_string();
    assert!(e.contains("rate_hz"), "{e}");
    // Editing a field together with its digest still changes the checksum.
    let mut m: serde_json::Value = serde_json::from_str(&text).unwrap();
    m["sequences"][0]["split"] = "test".into();
    m["digests"]["sequences[0].split"] = "0000000000000000".into();
    let e = load_edited(dir.path(), &m.to_string()).to_string();
    assert!(e.contains("sequences[0].split"), "{e}");
    // The unedited manifest still loads.
    std::fs::write(dir.path().join("manifest.json"), &text).unwrap();
    load_store(dir.path()).unwrap();
}

#[test]
fn a_store_written_before_the_checksum_covered_its_manifest_is_refused() {
    let (dir, text) = split_store();
    let mut m: serde_json::Value = serde_json::from_str(&text).unwrap();
    m.as_object_mut().unwrap().remove("digests");
    let e = load_edited(dir.path(), &m.to_string());
    assert!(matches!(e, DataError::LegacyStore { .. }), "{e}");
    assert!(e.to_string().contains("mshgnn preprocess"), "{e}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 96, ..Default::default() })]

    /// A store manifest with bytes flipped anywhere: it loads only if it still says exactly what
    /// was written (the checksum covers every field); otherwise an error, never a panic.
    #[test]
    fn a_mutated_store_manifest_loads_unchanged_or_is_refused(
        flips in proptest::collection::vec((0.0f64..1.0, 1u8..=255), 1..4),
    ) {
        let (dir, text) = split_store();
        let (original, _) = load_store(dir.path()).unwrap();
        let mut bytes = text.into_bytes();
        for (at, mask) in flips {
            let i = ((at * bytes.len() as f64) as usize).min(bytes.len() - 1);
            bytes[i] ^= mask;
        }
        std::fs::write(dir.path().join("manifest.json"), &bytes).unwrap();
        if let Ok((manifest, _)) = load_store(dir.path()) {
            // Only an edit that changes no field (white space, say) may pass.
            proptest::prop_assert_eq!(manifest, original);
        }
    }
}

/// The streaming writer, fed in row blocks, writes the bytes `write_store` writes for the same
/// sequences, with the same checksum.
#[test]
fn the_streaming_store_writer_writes_the_bytes_write_store_writes() {
    let seqs = vec![seq("one", 7, None), seq("two", 3, None)];
    let whole = tempfile::tempdir().unwrap();
    let expected = write_store(whole.path(), &header(), &seqs).unwrap();
    let streamed = tempfile::tempdir().unwrap();
    let mut w = mshgnn_data::store::StoreWriter::create(streamed.path(), header()).unwrap();
    for (s, source) in seqs.iter().zip(["raw/one.mat", "raw/two.mat"]) {
        w.begin(&s.name, source).unwrap();
        for rows in [0..2, 2..3, 3..s.samples] {
            w.append(
                &s.inputs[rows.start * 5..rows.end * 5],
                &s.targets[rows.start * 2..rows.end * 2],
                &[],
            )
            .unwrap();
        }
        assert_eq!(w.samples(), s.samples);
    }
    let got = w.finish().unwrap();
    assert_eq!(got, expected);
    for f in ["one.npz", "two.npz"] {
        assert_eq!(
            std::fs::read(whole.path().join(f)).unwrap(),
            std::fs::read(streamed.path().join(f)).unwrap(),
            "{f}"
        );
    }
    let (_, loaded) = load_store(streamed.path()).unwrap();
    assert_eq!(loaded, seqs);
}

/// A streaming writer dropped before `finish` (an import that failed half-way) leaves the old
/// store as it was and no temporary file.
#[test]
fn a_streaming_store_writer_dropped_unfinished_leaves_the_old_store_and_no_temporary_files() {
    let dir = tempfile::tempdir().unwrap();
    let old = write_store(
        dir.path(),
        &header(),
        &[seq("one", 4, None), seq("two", 3, None)],
    )
    .unwrap();
    let listing = || {
        let mut names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    };
    let before = listing();
    {
        let mut w = mshgnn_data::store::StoreWriter::create(dir.path(), header()).unwrap();
        let s = seq("one", 5, None);
        w.begin("one", "raw/one.mat").unwrap();
        w.append(&s.inputs, &s.targets, &[]).unwrap();
        w.begin("three", "raw/three.mat").unwrap();
        w.append(&s.inputs[..5], &s.targets[..2], &[]).unwrap();
        assert!(w.append(&s.inputs[..4], &s.targets[..2], &[]).is_err());
    }
    assert_eq!(listing(), before);
    let (m, _) = load_store(dir.path()).unwrap();
    assert_eq!(m, old);
}

/// A streaming writer into a new folder that is dropped unfinished removes the folder it made.
#[test]
fn a_streaming_store_writer_dropped_unfinished_removes_the_folder_it_made() {
    let parent = tempfile::tempdir().unwrap();
    let dir = parent.path().join("new-store");
    {
        let mut w = mshgnn_data::store::StoreWriter::create(&dir, header()).unwrap();
        assert!(!dir.exists());
        w.begin("one", "raw/one.mat").unwrap();
        assert!(dir.is_dir());
    }
    assert!(!dir.exists());
}
