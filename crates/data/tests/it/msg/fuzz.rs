//! Random and mutated bytes given to both decoders give `Ok` or `Err`, never a panic, for the
//! standard and vendor schemas; random schema text gives `Ok` or `Err` too. Bounded cases, as
//! the crate's other fuzz tests; `FUZZ_SCALE=N` multiplies them.

use super::defs::*;
use super::sample;
use mshgnn_data::msg::{cdr, ros1, Schema, SchemaEncoding};
use proptest::prelude::*;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases: cases
            * std::env::var("FUZZ_SCALE")
                .ok()
                .and_then(|s| s.parse().ok())
                .unwrap_or(1),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn schemas() -> Vec<Schema> {
    vec![
        joint_state_ros1(),
        joint_state_ros2(),
        imu_ros1(),
        imu_ros2(),
        wrench_stamped_ros1(),
        low_state(SchemaEncoding::Ros1Msg),
        Schema::parse(
            "t/S",
            "uint8 a\nfloat64 b\nstring c\nint32[] d\nE[] e\n===\nMSG: t/E\n",
            SchemaEncoding::Ros2Msg,
        )
        .unwrap(),
    ]
}

fn decode_all(bytes: &[u8]) {
    for s in schemas() {
        let _ = ros1::decode(&s, bytes);
        let _ = cdr::decode(&s, bytes);
        let mut with_header = vec![0, 1, 0, 0];
        with_header.extend_from_slice(bytes);
        let _ = cdr::decode(&s, &with_header);
    }
}

proptest! {
    #![proptest_config(config(300))]

    #[test]
    fn random_bytes_never_panic_either_decoder(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        decode_all(&bytes);
    }

    #[test]
    fn mutated_messages_never_panic_either_decoder(
        seed in 0u64..1000,
        which in 0usize..7,
        at in any::<usize>(),
        word in prop_oneof![Just(0u32), Just(u32::MAX), Just(0x8000_0000), any::<u32>()],
        cut in any::<usize>(),
    ) {
        let s = &schemas()[which];
        let v = sample(s, seed);
        for (mut bytes, decode) in [
            (ros1::encode(s, &v).unwrap(), ros1::decode as fn(&Schema, &[u8]) -> _),
            (cdr::encode(s, &v).unwrap(), cdr::decode as fn(&Schema, &[u8]) -> _),
        ] {
            if bytes.len() >= 4 {
                let i = at % (bytes.len() - 3);
                bytes[i..i + 4].copy_from_slice(&word.to_le_bytes());
            }
            let _ = decode(s, &bytes);
            let keep = cut % (bytes.len() + 1);
            let _ = decode(s, &bytes[..keep]);
        }
    }

    #[test]
    fn random_schema_text_never_panics_the_parser(
        lines in proptest::collection::vec(
            prop_oneof![
                Just("uint8 a".to_string()),
                Just("float64[3] b".to_string()),
                Just("T c".to_string()),
                Just("p/T[] d".to_string()),
                Just("string<=5[<=2] e".to_string()),
                Just("int32 K=3 # c".to_string()),
                Just("==========".to_string()),
                Just("MSG: p/T".to_string()),
                Just("MSG: p/msg/U".to_string()),
                Just("U u".to_string()),
                "[ -~]{0,20}",
            ],
            0..12,
        ),
        ros2 in any::<bool>(),
    ) {
        let enc = if ros2 { SchemaEncoding::Ros2Msg } else { SchemaEncoding::Ros1Msg };
        if let Ok(s) = Schema::parse("p/Top", &lines.join("\n"), enc) {
            let v = sample(&s, 1);
            let b = ros1::encode(&s, &v);
            if let Ok(b) = b {
                let _ = ros1::decode(&s, &b);
            }
            let _ = cdr::decode(&s, &[0, 1, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8]);
        }
    }
}
