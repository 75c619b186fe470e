//! The protocol-buffer wire format, write side only: the few encodings an ONNX file needs
//! (<https://protobuf.dev/programming-guides/encoding/>).
//!
//! A message is a sequence of fields, each a key `field_number << 3 | wire_type` (a varint)
//! followed by its value: wire type 0 a varint (`int32`, `int64`, enums), 2 a length-delimited
//! run of bytes (strings, bytes, nested messages, packed repeated numbers); floats go in tensors'
//! little-endian `raw_data`, so wire type 5 is not needed. Written by hand because that is all ONNX needs, and a generated `prost`
//! module would bring a build script or a vendored `.proto` for a few dozen lines.

/// One message being written, field by field, in the order the caller gives.
#[derive(Debug, Default, Clone)]
pub(crate) struct Message {
    buf: Vec<u8>,
}

const VARINT: u32 = 0;
const LEN: u32 = 2;

fn put_varint(buf: &mut Vec<u8>, mut v: u64) {
    while v >= 0x80 {
        buf.push((v as u8 & 0x7f) | 0x80);
        v >>= 7;
    }
    buf.push(v as u8);
}

impl Message {
    /// An empty message.
    pub(crate) fn new() -> Self {
        Self::default()
    }

    fn key(&mut self, field: u32, wire: u32) {
        put_varint(&mut self.buf, u64::from(field << 3 | wire));
    }

    /// An `int64`/`int32`/enum field. Negative values take ten bytes (two's complement as a
    /// 64-bit varint), as protobuf's `int64` does.
    pub(crate) fn int(&mut self, field: u32, v: i64) -> &mut Self {
        self.key(field, VARINT);
        put_varint(&mut self.buf, v as u64);
        self
    }

    /// A `bytes` field.
    pub(crate) fn bytes(&mut self, field: u32, v: &[u8]) -> &mut Self {
        self.key(field, LEN);
        put_varint(&mut self.buf, v.len() as u64);
        self.buf.extend_from_slice(v);
        self
    }

    /// A `string` field (UTF-8, as `bytes`).
    pub(crate) fn string(&mut self, field: u32, v: &str) -> &mut Self {
        self.bytes(field, v.as_bytes())
    }

    /// A nested message field.
    pub(crate) fn message(&mut self, field: u32, m: &Message) -> &mut Self {
        self.bytes(field, &m.buf)
    }

    /// A packed `repeated int64` field (one length-delimited run of varints).
    pub(crate) fn packed_ints(&mut self, field: u32, vs: &[i64]) -> &mut Self {
        let mut run = Vec::new();
        for &v in vs {
            put_varint(&mut run, v as u64);
        }
        self.bytes(field, &run)
    }

    /// The encoded message.
    pub(crate) fn into_bytes(self) -> Vec<u8> {
        self.buf
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_encode_as_the_protobuf_guide_shows() {
        // The guide's examples: field 1 = 150 is 08 96 01; field 2 = "testing" is 12 07 ...
        let mut m = Message::new();
        m.int(1, 150).string(2, "testing");
        let mut want = vec![0x08, 0x96, 0x01, 0x12, 0x07];
        want.extend_from_slice(b"testing");
        assert_eq!(m.into_bytes(), want);
    }

    #[test]
    fn a_negative_int_takes_ten_bytes() {
        let mut m = Message::new();
        m.int(3, -1);
        let mut want = vec![0x18];
        want.extend_from_slice(&[0xff; 9]);
        want.push(0x01);
        assert_eq!(m.into_bytes(), want);
    }

    #[test]
    fn nested_and_packed_fields_carry_their_length() {
        let mut inner = Message::new();
        inner.int(1, 3);
        let mut m = Message::new();
        m.message(7, &inner).packed_ints(8, &[1, 300]);
        // 7 << 3 | 2 = 0x3a, length 2; 8 << 3 | 2 = 0x42, length 3 (01, ac 02).
        assert_eq!(
            m.into_bytes(),
            [0x3a, 0x02, 0x08, 0x03, 0x42, 0x03, 0x01, 0xac, 0x02]
        );
    }

    #[test]
    fn a_field_number_above_fifteen_takes_a_two_byte_key() {
        // AttributeProto.type is field 20: key (20 << 3 | 0) = 160 = a0 01.
        let mut m = Message::new();
        m.int(20, 7);
        assert_eq!(m.into_bytes(), [0xa0, 0x01, 0x07]);
    }
}
