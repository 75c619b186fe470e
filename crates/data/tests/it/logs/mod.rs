//! ROS 1 bags and MCAP files: written with the crate's writers, read back message for message in
//! log-time order, filtered by topic; truncated, corrupted and index-less files each end in one
//! error naming the file. Message bytes are `std_msgs/Float64` (8 little-endian bytes, the
//! definition `float64 data`): decoding them is the `msg` module's job, not the containers'.

mod fuzz;

use mshgnn_data::logs::{
    open_log, open_log_with_limit, BagCompression, BagWriter, LogError, LogFormat, McapCompression,
    McapWriter,
};
use mshgnn_data::msg::{MessageEncoding, SchemaEncoding};
use std::path::Path;

pub const FLOAT64_DEF: &str = "float64 data\n";
pub const FLOAT64_MD5: &str = "fdb28210bfa9d7c91146260178d9a584";
pub const TOPICS: [&str; 3] = ["/joint_states", "/imu", "/foot_force"];

/// `(topic, log time in ns, bytes)`.
pub type Msg = (String, u64, Vec<u8>);

/// Three topics at 1 kHz, 400 Hz and 250 Hz over `ms` milliseconds from a ROS-like epoch, in
/// time order (ties in topic order), as a recorder would see them.
pub fn signals(ms: u64) -> Vec<Msg> {
    let t0 = 1_700_000_000_000_000_000u64;
    let mut out = Vec::new();
    for us in (0..ms * 1000).step_by(250) {
        for (i, period_us) in [1000u64, 2500, 4000].into_iter().enumerate() {
            if us % period_us == 0 {
                let value = (us as f64) * 1e-6 + i as f64;
                out.push((
                    TOPICS[i].to_string(),
                    t0 + us * 1000,
                    value.to_le_bytes().to_vec(),
                ));
            }
        }
    }
    out
}

/// Writes `msgs` to a bag in their order, closing a chunk every `chunk` bytes.
pub fn write_bag(path: &Path, compression: BagCompression, chunk: usize, msgs: &[Msg]) {
    let mut w = BagWriter::create(path, compression)
        .unwrap()
        .with_chunk_size(chunk);
    let conns: Vec<_> = TOPICS
        .iter()
        .map(|t| w.add_connection(t, "std_msgs/Float64", FLOAT64_MD5, FLOAT64_DEF))
        .collect();
    for (topic, t, bytes) in msgs {
        let i = TOPICS.iter().position(|x| x == topic).unwrap();
        w.write(conns[i], *t, bytes).unwrap();
    }
    assert_eq!(w.finish().unwrap(), path);
}

/// Writes `msgs` to an MCAP file in their order (ROS 1 channels), closing a chunk every `chunk`
/// bytes.
pub fn write_mcap(path: &Path, compression: McapCompression, chunk: u64, msgs: &[Msg]) {
    let mut w = McapWriter::create_with_chunk_size(path, compression, Some(chunk)).unwrap();
    let chans: Vec<_> = TOPICS
        .iter()
        .map(|t| {
            w.add_channel(
                t,
                "std_msgs/Float64",
                SchemaEncoding::Ros1Msg,
                FLOAT64_DEF,
                MessageEncoding::Ros1,
            )
            .unwrap()
        })
        .collect();
    for (topic, t, bytes) in msgs {
        let i = TOPICS.iter().position(|x| x == topic).unwrap();
        w.write(chans[i], *t, bytes).unwrap();
    }
    assert_eq!(w.finish().unwrap(), path);
}

/// Every message of the log at `path` (of `topics` only, if given), in the order read.
pub fn read_all(path: &Path, topics: Option<&[&str]>) -> Result<Vec<Msg>, LogError> {
    let log = open_log(path)?;
    log.messages(topics)?
        .map(|m| m.map(|m| (m.channel.topic.clone(), m.log_time_ns, m.data)))
        .collect()
}

/// The error opening or reading `path` ends in; panics if it reads cleanly.
fn error_of(path: &Path) -> LogError {
    match read_all(path, None) {
        Ok(m) => panic!("{} read cleanly ({} messages)", path.display(), m.len()),
        Err(e) => e,
    }
}

fn assert_names_file(e: &LogError, path: &Path) {
    let text = e.to_string();
    let name = path.file_name().unwrap().to_string_lossy();
    assert!(text.contains(&*name), "`{text}` does not name {name}");
    assert_eq!(e.path(), path, "{text}");
}

fn round_trip_bag(compression: BagCompression) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.bag");
    let msgs = signals(200);
    write_bag(&path, compression, 2048, &msgs);
    let log = open_log(&path).unwrap();
    assert_eq!(log.format(), LogFormat::Bag);
    assert_eq!(log.message_count(), Some(msgs.len() as u64));
    assert_eq!(read_all(&path, None).unwrap(), msgs);
}

#[test]
fn a_bag_with_uncompressed_chunks_reads_back_every_message_in_time_order() {
    round_trip_bag(BagCompression::None);
}

#[test]
fn a_bag_with_bz2_chunks_reads_back_every_message_in_time_order() {
    round_trip_bag(BagCompression::Bz2);
}

#[test]
fn a_bag_with_lz4_chunks_reads_back_every_message_in_time_order() {
    round_trip_bag(BagCompression::Lz4);
}

#[test]
fn a_bag_lists_its_connections_with_their_definitions_and_counts_up_front() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.bag");
    write_bag(&path, BagCompression::Lz4, 1024, &signals(100));
    let log = open_log(&path).unwrap();
    let chans = log.channels();
    assert_eq!(chans.len(), 3);
    for (c, topic) in chans.iter().zip(TOPICS) {
        assert_eq!(c.topic, topic);
        assert_eq!(c.type_name, "std_msgs/Float64");
        assert_eq!(c.schema, FLOAT64_DEF);
        assert_eq!(c.schema_encoding, SchemaEncoding::Ros1Msg);
        assert_eq!(c.message_encoding, MessageEncoding::Ros1);
    }
    let counts: Vec<_> = chans.iter().map(|c| c.message_count).collect();
    assert_eq!(counts, [Some(100), Some(40), Some(25)]);
    assert_eq!(
        log.message_count_of(Some(&["/imu", "/foot_force"])),
        Some(65)
    );
}

#[test]
fn a_bag_read_for_some_topics_gives_only_their_messages_in_time_order() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.bag");
    let msgs = signals(100);
    write_bag(&path, BagCompression::Bz2, 700, &msgs);
    let want = ["/imu", "/foot_force"];
    let expected: Vec<_> = msgs
        .iter()
        .filter(|m| want.contains(&m.0.as_str()))
        .cloned()
        .collect();
    assert_eq!(read_all(&path, Some(&want)).unwrap(), expected);
    assert!(read_all(&path, Some(&["/absent"])).unwrap().is_empty());
}

/// Times in a scrambled order, so that chunks overlap in time and messages within a chunk are
/// out of order.
fn scrambled(n: u64) -> Vec<Msg> {
    (0..n)
        .map(|i| {
            let t = 1_000_000_000 + (i * 7919) % n * 1_000_000;
            (
                TOPICS[(i % 3) as usize].to_string(),
                t,
                i.to_le_bytes().to_vec(),
            )
        })
        .collect()
}

fn sorted(mut msgs: Vec<Msg>) -> Vec<Msg> {
    msgs.sort_by_key(|m| m.1);
    msgs
}

#[test]
fn a_bag_written_out_of_time_order_reads_back_in_time_order() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scrambled.bag");
    let msgs = scrambled(500);
    write_bag(&path, BagCompression::None, 600, &msgs);
    assert_eq!(read_all(&path, None).unwrap(), sorted(msgs));
}

#[test]
fn an_mcap_written_out_of_time_order_reads_back_in_time_order() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scrambled.mcap");
    let msgs = scrambled(500);
    write_mcap(&path, McapCompression::Zstd, 600, &msgs);
    assert_eq!(read_all(&path, None).unwrap(), sorted(msgs));
}

fn round_trip_mcap(compression: McapCompression) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.mcap");
    let msgs = signals(200);
    write_mcap(&path, compression, 2048, &msgs);
    let log = open_log(&path).unwrap();
    assert_eq!(log.format(), LogFormat::Mcap);
    assert_eq!(log.message_count(), Some(msgs.len() as u64));
    assert_eq!(read_all(&path, None).unwrap(), msgs);
}

#[test]
fn an_mcap_with_zstd_chunks_reads_back_every_message_in_time_order() {
    round_trip_mcap(McapCompression::Zstd);
}

#[test]
fn an_mcap_with_lz4_chunks_reads_back_every_message_in_time_order() {
    round_trip_mcap(McapCompression::Lz4);
}

#[test]
fn an_mcap_with_uncompressed_chunks_reads_back_every_message_in_time_order() {
    round_trip_mcap(McapCompression::None);
}

#[test]
fn an_mcap_lists_ros1_and_cdr_channels_with_their_schemas_and_skips_other_encodings() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mixed.mcap");
    let mut w = McapWriter::create(&path, McapCompression::Zstd).unwrap();
    let a = w
        .add_channel(
            "/ros1",
            "std_msgs/Float64",
            SchemaEncoding::Ros1Msg,
            FLOAT64_DEF,
            MessageEncoding::Ros1,
        )
        .unwrap();
    let b = w
        .add_channel(
            "/ros2",
            "std_msgs/msg/Float64",
            SchemaEncoding::Ros2Msg,
            FLOAT64_DEF,
            MessageEncoding::Cdr,
        )
        .unwrap();
    let cdr = [[0u8, 1, 0, 0].as_slice(), &2.5f64.to_le_bytes()].concat();
    w.write(a, 10, &1.5f64.to_le_bytes()).unwrap();
    w.write(b, 20, &cdr).unwrap();
    w.finish().unwrap();
    let log = open_log(&path).unwrap();
    let c: Vec<_> = log
        .channels()
        .iter()
        .map(|c| {
            (
                c.topic.as_str(),
                c.type_name.as_str(),
                c.schema.as_str(),
                c.schema_encoding,
                c.message_encoding,
                c.message_count,
            )
        })
        .collect();
    assert_eq!(
        c,
        [
            (
                "/ros1",
                "std_msgs/Float64",
                FLOAT64_DEF,
                SchemaEncoding::Ros1Msg,
                MessageEncoding::Ros1,
                Some(1)
            ),
            (
                "/ros2",
                "std_msgs/msg/Float64",
                FLOAT64_DEF,
                SchemaEncoding::Ros2Msg,
                MessageEncoding::Cdr,
                Some(1)
            ),
        ]
    );
    assert!(log.unsupported_channels().is_empty());
    let got = read_all(&path, None).unwrap();
    assert_eq!(got[1], ("/ros2".into(), 20, cdr.clone()));
}

#[test]
fn an_mcap_read_for_some_topics_gives_only_their_messages_in_time_order() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.mcap");
    let msgs = signals(100);
    write_mcap(&path, McapCompression::Lz4, 700, &msgs);
    let want = ["/joint_states"];
    let expected: Vec<_> = msgs.iter().filter(|m| m.0 == want[0]).cloned().collect();
    assert_eq!(read_all(&path, Some(&want)).unwrap(), expected);
}

#[test]
fn the_format_is_chosen_by_the_magic_bytes_not_the_extension() {
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("really_a_bag.mcap");
    let mcap = dir.path().join("really_an_mcap.bag");
    write_bag(&bag, BagCompression::None, 4096, &signals(10));
    write_mcap(&mcap, McapCompression::None, 4096, &signals(10));
    assert_eq!(open_log(&bag).unwrap().format(), LogFormat::Bag);
    assert_eq!(open_log(&mcap).unwrap().format(), LogFormat::Mcap);
    let text = dir.path().join("notes.bag");
    std::fs::write(&text, "time,q0\n0,1\n").unwrap();
    let e = open_log(&text).err().unwrap();
    assert!(matches!(e, LogError::UnknownFormat { .. }), "{e}");
    assert_names_file(&e, &text);
}

#[test]
fn a_writer_that_is_dropped_unfinished_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.bag");
    let mut w = BagWriter::create(&path, BagCompression::Lz4).unwrap();
    let c = w.add_connection("/x", "std_msgs/Float64", FLOAT64_MD5, FLOAT64_DEF);
    w.write(c, 1, &[0; 8]).unwrap();
    drop(w);
    let path2 = dir.path().join("walk.mcap");
    drop(McapWriter::create(&path2, McapCompression::Zstd).unwrap());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn a_truncated_bag_is_an_error_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.bag");
    write_bag(&path, BagCompression::Lz4, 1024, &signals(50));
    let bytes = std::fs::read(&path).unwrap();
    for keep in [
        0,
        5,
        13,
        100,
        4109,
        5000,
        bytes.len() / 2,
        bytes.len() - 30,
        bytes.len() - 1,
    ] {
        let cut = dir.path().join(format!("cut_{keep}.bag"));
        std::fs::write(&cut, &bytes[..keep]).unwrap();
        let e = error_of(&cut);
        assert_names_file(&e, &cut);
    }
}

/// The offset and length of the data of the first chunk record of a bag (after the magic and the
/// 4096-byte bag header record).
fn first_bag_chunk_data(bytes: &[u8]) -> (usize, usize) {
    let at = 13 + 4096;
    let hlen = u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
    let d = at + 4 + hlen;
    let dlen = u32::from_le_bytes(bytes[d..d + 4].try_into().unwrap()) as usize;
    (d + 4, dlen)
}

fn corrupted_chunk(compression: BagCompression, name: &str) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    write_bag(&path, compression, 4096, &signals(100));
    let mut bytes = std::fs::read(&path).unwrap();
    let (data, len) = first_bag_chunk_data(&bytes);
    for b in &mut bytes[data + len / 2..data + len / 2 + 8] {
        *b ^= 0x5a;
    }
    std::fs::write(&path, &bytes).unwrap();
    let e = error_of(&path);
    assert!(matches!(e, LogError::Chunk { offset: 4109, .. }), "{e}");
    assert_names_file(&e, &path);
}

#[test]
fn a_bag_with_a_corrupted_bz2_chunk_is_an_error_naming_the_file_and_the_chunk() {
    corrupted_chunk(BagCompression::Bz2, "bad_bz2.bag");
}

#[test]
fn a_bag_with_a_corrupted_lz4_chunk_is_an_error_naming_the_file_and_the_chunk() {
    corrupted_chunk(BagCompression::Lz4, "bad_lz4.bag");
}

#[test]
fn a_bag_without_its_index_is_refused_naming_the_file_and_rosbag_reindex() {
    // A recording not closed cleanly has `index_pos` 0 in its bag header and no index section;
    // the reader refuses it (rather than scanning the chunks) and says how to rebuild the index.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("unclosed.bag");
    write_bag(&path, BagCompression::Bz2, 1024, &signals(50));
    let mut bytes = std::fs::read(&path).unwrap();
    let key = b"index_pos=";
    let at = bytes.windows(key.len()).position(|w| w == key).unwrap() + key.len();
    let index_pos = u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap()) as usize;
    bytes[at..at + 8].fill(0);
    bytes.truncate(index_pos);
    std::fs::write(&path, &bytes).unwrap();
    let e = open_log(&path).err().unwrap();
    assert!(matches!(e, LogError::MissingIndex { .. }), "{e}");
    assert!(e.to_string().contains("rosbag reindex"), "{e}");
    assert_names_file(&e, &path);
}

#[test]
fn a_chunk_over_the_record_limit_is_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.bag");
    let mut w = BagWriter::create(&path, BagCompression::None).unwrap();
    let c = w.add_connection("/blob", "std_msgs/String", "x", "string data\n");
    w.write(c, 5, &[7u8; 10_000]).unwrap();
    w.finish().unwrap();
    let log = open_log_with_limit(&path, 8192).unwrap();
    let e = log.messages(None).unwrap().find_map(Result::err).unwrap();
    assert!(matches!(e, LogError::TooLarge { .. }), "{e}");
    assert_names_file(&e, &path);
}

/// The offset and length of the first chunk record of an MCAP file.
fn first_mcap_chunk(bytes: &[u8]) -> (usize, usize) {
    let mut at = 8;
    loop {
        let op = bytes[at];
        let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().unwrap()) as usize;
        if op == 0x06 {
            return (at, 9 + len);
        }
        at += 9 + len;
    }
}

#[test]
fn an_mcap_with_a_flipped_byte_in_a_chunk_fails_its_crc_naming_the_file_and_the_chunk() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("flipped.mcap");
    write_mcap(&path, McapCompression::None, 4096, &signals(100));
    let mut bytes = std::fs::read(&path).unwrap();
    let (at, len) = first_mcap_chunk(&bytes);
    bytes[at + len - 3] ^= 0x01;
    std::fs::write(&path, &bytes).unwrap();
    let e = error_of(&path);
    assert!(
        matches!(e, LogError::Chunk { offset, .. } if offset == at as u64),
        "{e}"
    );
    assert!(e.to_string().contains("CRC"), "{e}");
    assert_names_file(&e, &path);
}

#[test]
fn an_mcap_with_a_corrupted_zstd_chunk_is_an_error_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad_zstd.mcap");
    write_mcap(&path, McapCompression::Zstd, 4096, &signals(100));
    let mut bytes = std::fs::read(&path).unwrap();
    let (at, len) = first_mcap_chunk(&bytes);
    for b in &mut bytes[at + len / 2..at + len / 2 + 8] {
        *b ^= 0x5a;
    }
    std::fs::write(&path, &bytes).unwrap();
    let e = error_of(&path);
    assert_names_file(&e, &path);
}

#[test]
fn a_truncated_mcap_is_an_error_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("walk.mcap");
    write_mcap(&path, McapCompression::Zstd, 1024, &signals(50));
    let bytes = std::fs::read(&path).unwrap();
    for keep in [
        0,
        4,
        8,
        40,
        bytes.len() / 3,
        bytes.len() / 2,
        bytes.len() - 20,
        bytes.len() - 1,
    ] {
        let cut = dir.path().join(format!("cut_{keep}.mcap"));
        std::fs::write(&cut, &bytes[..keep]).unwrap();
        let e = error_of(&cut);
        assert_names_file(&e, &cut);
    }
}
