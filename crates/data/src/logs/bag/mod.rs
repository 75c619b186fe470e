//! ROS 1 bags, version 2.0 (ROS wiki Bags/Format/2.0): the records both the reader and the
//! writer speak.
//!
//! A bag is the line `#ROSBAG V2.0\n` and then records, each `header_len: u32, header,
//! data_len: u32, data` (little-endian), the header a run of fields `field_len: u32,
//! name=value`. The `op` field gives the record's kind; times are `sec: u32, nsec: u32`.
//! Messages (and the connection records of their topics) are stored in chunk records, each
//! followed by one index data record per connection in it; the index section at the bag header's
//! `index_pos` holds every connection record and one chunk info record per chunk (its position,
//! its time range and its message count per connection).

mod read;
mod write;

pub(crate) use read::BagIndex;
pub use write::{BagCompression, BagConnection, BagWriter, DEFAULT_BAG_CHUNK_BYTES};

/// Record op codes (ROS wiki Bags/Format/2.0, "Records").
pub(crate) mod op {
    pub const MESSAGE_DATA: u8 = 0x02;
    pub const BAG_HEADER: u8 = 0x03;
    pub const INDEX_DATA: u8 = 0x04;
    pub const CHUNK: u8 = 0x05;
    pub const CHUNK_INFO: u8 = 0x06;
    pub const CONNECTION: u8 = 0x07;
}

/// The bag header record is padded with spaces to this many bytes in all, so that the writer can
/// fill in the index position when it closes the bag (ROS wiki Bags/Format/2.0, "Bag header").
pub(crate) const BAG_HEADER_RECORD_LEN: usize = 4096;

/// A record header's fields, in file order.
#[derive(Debug)]
pub(crate) struct Header<'a> {
    fields: Vec<(&'a [u8], &'a [u8])>,
}

impl<'a> Header<'a> {
    /// Parses `bytes` as a run of `len: u32, name=value` fields.
    pub fn parse(mut bytes: &'a [u8]) -> Result<Self, String> {
        let mut fields = Vec::new();
        while !bytes.is_empty() {
            let (len, rest) = split_u32(bytes).ok_or("a header field length is cut short")?;
            let len = len as usize;
            if len > rest.len() {
                return Err(format!(
                    "a header field of {len} bytes runs past its header ({} bytes left)",
                    rest.len()
                ));
            }
            let (field, rest) = rest.split_at(len);
            let eq = field
                .iter()
                .position(|&b| b == b'=')
                .ok_or("a header field has no `=`")?;
            fields.push((&field[..eq], &field[eq + 1..]));
            bytes = rest;
        }
        Ok(Self { fields })
    }

    /// The value of field `name` (the first, if repeated).
    pub fn get(&self, name: &str) -> Option<&'a [u8]> {
        self.fields
            .iter()
            .find(|(n, _)| *n == name.as_bytes())
            .map(|(_, v)| *v)
    }

    fn fixed<const N: usize>(&self, name: &str) -> Result<[u8; N], String> {
        let v = self
            .get(name)
            .ok_or_else(|| format!("the record has no `{name}` field"))?;
        v.try_into()
            .map_err(|_| format!("field `{name}` has {} bytes, not {N}", v.len()))
    }

    pub fn op(&self) -> Result<u8, String> {
        Ok(self.fixed::<1>("op")?[0])
    }

    pub fn u32(&self, name: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.fixed(name)?))
    }

    pub fn u64(&self, name: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.fixed(name)?))
    }

    /// A time field (`sec: u32, nsec: u32`) in nanoseconds.
    pub fn time_ns(&self, name: &str) -> Result<u64, String> {
        Ok(time_ns(self.fixed(name)?))
    }

    pub fn string(&self, name: &str) -> Result<String, String> {
        let v = self
            .get(name)
            .ok_or_else(|| format!("the record has no `{name}` field"))?;
        String::from_utf8(v.to_vec()).map_err(|_| format!("field `{name}` is not UTF-8"))
    }
}

/// A ROS time (`sec: u32, nsec: u32`) in nanoseconds.
pub(crate) fn time_ns(b: [u8; 8]) -> u64 {
    let sec = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    let nsec = u32::from_le_bytes([b[4], b[5], b[6], b[7]]);
    u64::from(sec) * 1_000_000_000 + u64::from(nsec)
}

/// A little-endian `u32` and the bytes after it.
pub(crate) fn split_u32(b: &[u8]) -> Option<(u32, &[u8])> {
    let (head, rest) = b.split_first_chunk::<4>()?;
    Some((u32::from_le_bytes(*head), rest))
}

/// One record inside a chunk's decompressed bytes: its header, its data and where the next one
/// starts.
pub(crate) fn record_in(buf: &[u8], pos: usize) -> Result<(&[u8], &[u8], usize), String> {
    let rest = &buf[pos.min(buf.len())..];
    let (hlen, rest) = split_u32(rest).ok_or("a record's header length is cut short")?;
    let hlen = hlen as usize;
    if hlen > rest.len() {
        return Err(format!(
            "a record header of {hlen} bytes runs past the chunk ({} bytes left)",
            rest.len()
        ));
    }
    let (header, rest) = rest.split_at(hlen);
    let (dlen, rest) = split_u32(rest).ok_or("a record's data length is cut short")?;
    let dlen = dlen as usize;
    if dlen > rest.len() {
        return Err(format!(
            "a record's data of {dlen} bytes runs past the chunk ({} bytes left)",
            rest.len()
        ));
    }
    Ok((header, &rest[..dlen], pos + 8 + hlen + dlen))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field(name: &str, value: &[u8]) -> Vec<u8> {
        let mut out = ((name.len() + 1 + value.len()) as u32)
            .to_le_bytes()
            .to_vec();
        out.extend_from_slice(name.as_bytes());
        out.push(b'=');
        out.extend_from_slice(value);
        out
    }

    #[test]
    fn header_fields_read_by_name_with_their_sizes_checked() {
        let bytes = [
            field("op", &[op::MESSAGE_DATA]),
            field("conn", &7u32.to_le_bytes()),
            field("time", &[1, 0, 0, 0, 5, 0, 0, 0]),
            field("topic", b"/a=b"),
        ]
        .concat();
        let h = Header::parse(&bytes).unwrap();
        assert_eq!(h.op().unwrap(), op::MESSAGE_DATA);
        assert_eq!(h.u32("conn").unwrap(), 7);
        assert_eq!(h.time_ns("time").unwrap(), 1_000_000_005);
        assert_eq!(h.string("topic").unwrap(), "/a=b");
        assert!(h.u64("conn").unwrap_err().contains("4 bytes, not 8"));
        assert!(h.u32("absent").unwrap_err().contains("no `absent` field"));
    }

    #[test]
    fn a_header_field_longer_than_its_header_is_an_error_not_a_panic() {
        let mut bytes = field("op", &[2]);
        bytes[0] = 200;
        assert!(Header::parse(&bytes).unwrap_err().contains("runs past"));
        assert!(Header::parse(&[1, 0]).is_err());
        assert!(Header::parse(&field("noequals", b"")[..4]).is_err());
    }

    #[test]
    fn a_record_whose_data_runs_past_the_chunk_is_an_error() {
        let mut buf = 0u32.to_le_bytes().to_vec();
        buf.extend_from_slice(&100u32.to_le_bytes());
        buf.extend_from_slice(&[0; 10]);
        assert!(record_in(&buf, 0)
            .unwrap_err()
            .contains("runs past the chunk"));
        assert!(record_in(&buf, 1000).is_err());
    }
}
