//! One radio frame: an 8-byte header, a payload of at most `MTU - 10` bytes and a CRC-16.
//!
//! The layout is fixed and written by hand (docs/wire-format.md §2): the receiver must find
//! the version, the length and the CRC before it can trust anything else. [`read_frame`]
//! checks, in this order, the version, the length, the CRC and the fragment fields, so a
//! truncated frame or one with any single bit flipped is always an error.

use crc::{CRC_16_IBM_3740, Crc};

use super::{DecodeError, EncodeError, MAX_FRAGMENTS, MAX_MTU, VERSION};

/// Bytes of the header.
pub const HEADER_LEN: usize = 8;
/// Bytes of the CRC that ends every frame.
pub const CRC_LEN: usize = 2;
/// Header and CRC: the bytes of a frame that are not payload.
pub const OVERHEAD: usize = HEADER_LEN + CRC_LEN;

/// CRC-16/IBM-3740 (also called CCITT-FALSE): polynomial 0x1021, initial value 0xFFFF, no
/// reflection, no final XOR. Its check value (the CRC of `b"123456789"`) is 0x29B1.
pub const CRC16: Crc<u16> = Crc::<u16>::new(&CRC_16_IBM_3740);

/// The fields of a frame's header (the version and length bytes are implied).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Header {
    /// The sending robot's index in the team.
    pub sender: u8,
    /// The sender's round when it sent the frame (wraps at 65,536).
    pub round: u16,
    /// The sender's frame counter: one more for every frame it sends (wraps).
    pub seq: u16,
    /// This fragment's index, `0..count`.
    pub index: u8,
    /// Number of fragments of the message, `1..=16`.
    pub count: u8,
}

/// A frame whose version, length and CRC have been checked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Frame<'a> {
    /// Its header.
    pub header: Header,
    /// Its payload: the whole message body (`count == 1`) or one fragment of it.
    pub payload: &'a [u8],
}

/// Writes one frame with `payload` into the front of `out` and returns its length.
///
/// Errors: a payload that is empty or longer than `MAX_MTU - OVERHEAD` bytes, fragment fields
/// out of range (`EncodeError::Invalid`), or an `out` shorter than the frame.
pub fn write_frame(header: &Header, payload: &[u8], out: &mut [u8]) -> Result<usize, EncodeError> {
    check(header, payload.len())?;
    let total = OVERHEAD + payload.len();
    let Some(frame) = out.get_mut(..total) else {
        return Err(EncodeError::BufferTooSmall { needed: total });
    };
    if let Some(p) = frame.get_mut(HEADER_LEN..HEADER_LEN + payload.len()) {
        p.copy_from_slice(payload);
    }
    seal_frame(header, payload.len(), frame)
}

fn check(header: &Header, len: usize) -> Result<(), EncodeError> {
    let count = usize::from(header.count);
    if len == 0
        || len > MAX_MTU - OVERHEAD
        || count == 0
        || count > MAX_FRAGMENTS
        || header.index >= header.count
    {
        return Err(EncodeError::Invalid);
    }
    Ok(())
}

/// Makes the front of `out`, whose payload of `len` bytes is already in place after the
/// header's room, a frame: writes the header before the payload and the CRC after it, and
/// returns the frame's length. Errors as [`write_frame`].
pub(crate) fn seal_frame(
    header: &Header,
    len: usize,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    check(header, len)?;
    let total = OVERHEAD + len;
    let Some(frame) = out.get_mut(..total) else {
        return Err(EncodeError::BufferTooSmall { needed: total });
    };
    let [r0, r1] = header.round.to_le_bytes();
    let [s0, s1] = header.seq.to_le_bytes();
    let frag = (header.index << 4) | (header.count - 1);
    let head = [VERSION, header.sender, r0, r1, s0, s1, frag, len as u8];
    let (h, rest) = frame.split_at_mut(HEADER_LEN);
    h.copy_from_slice(&head);
    let (p, c) = rest.split_at_mut(len);
    let mut digest = CRC16.digest();
    digest.update(&head);
    digest.update(p);
    c.copy_from_slice(&digest.finalize().to_le_bytes());
    Ok(total)
}

/// Checks a received frame and splits it into header and payload.
///
/// Errors, in the order they are checked: [`DecodeError::Truncated`] (empty),
/// [`DecodeError::UnknownVersion`], [`DecodeError::Truncated`] (shorter than its length byte
/// says), [`DecodeError::Malformed`] (longer than that, or an empty payload),
/// [`DecodeError::BadCrc`], [`DecodeError::Malformed`] (fragment index not below the count).
pub fn read_frame(bytes: &[u8]) -> Result<Frame<'_>, DecodeError> {
    let Some(&version) = bytes.first() else {
        return Err(DecodeError::Truncated);
    };
    if version != VERSION {
        return Err(DecodeError::UnknownVersion(version));
    }
    let Some(head) = bytes.get(..HEADER_LEN) else {
        return Err(DecodeError::Truncated);
    };
    let field = |i: usize| head.get(i).copied().unwrap_or(0);
    let len = usize::from(field(7));
    let total = OVERHEAD + len;
    if bytes.len() < total {
        return Err(DecodeError::Truncated);
    }
    if bytes.len() > total || len == 0 {
        return Err(DecodeError::Malformed);
    }
    let (body, crc) = bytes.split_at(HEADER_LEN + len);
    let stated = match crc {
        [a, b] => u16::from_le_bytes([*a, *b]),
        _ => return Err(DecodeError::Truncated),
    };
    if CRC16.checksum(body) != stated {
        return Err(DecodeError::BadCrc);
    }
    let frag = field(6);
    let header = Header {
        sender: field(1),
        round: u16::from_le_bytes([field(2), field(3)]),
        seq: u16::from_le_bytes([field(4), field(5)]),
        index: frag >> 4,
        count: (frag & 0x0F) + 1,
    };
    if header.index >= header.count {
        return Err(DecodeError::Malformed);
    }
    let payload = body.get(HEADER_LEN..).unwrap_or(&[]);
    Ok(Frame { header, payload })
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: Header = Header {
        sender: 3,
        round: 0x0102,
        seq: 0x0A0B,
        index: 1,
        count: 2,
    };

    #[test]
    fn crc_check_value() {
        assert_eq!(CRC16.checksum(b"123456789"), 0x29B1);
    }

    #[test]
    fn roundtrip_and_layout() {
        let mut out = [0u8; 32];
        let n = write_frame(&H, &[0xAA, 0xBB], &mut out).unwrap();
        assert_eq!(n, 12);
        assert_eq!(&out[..8], &[1, 3, 0x02, 0x01, 0x0B, 0x0A, 0x11, 2]);
        let f = read_frame(&out[..n]).unwrap();
        assert_eq!(f.header, H);
        assert_eq!(f.payload, &[0xAA, 0xBB]);
    }

    #[test]
    fn every_truncation_and_bit_flip_is_an_error() {
        let mut out = [0u8; 32];
        let n = write_frame(&H, &[1, 2, 3, 4, 5], &mut out).unwrap();
        for k in 0..n {
            assert!(read_frame(&out[..k]).is_err(), "truncated to {k}");
        }
        for bit in 0..n * 8 {
            let mut f = out;
            f[bit / 8] ^= 1 << (bit % 8);
            assert!(read_frame(&f[..n]).is_err(), "bit {bit}");
        }
        let mut long = [0u8; 33];
        long[..n].copy_from_slice(&out[..n]);
        assert_eq!(read_frame(&long[..n + 1]), Err(DecodeError::Malformed));
    }

    #[test]
    fn bad_fields_are_refused() {
        let mut out = [0u8; 8];
        assert_eq!(
            write_frame(&H, &[1], &mut out),
            Err(EncodeError::BufferTooSmall { needed: 11 })
        );
        let bad = Header { index: 2, ..H };
        assert_eq!(
            write_frame(&bad, &[1], &mut [0; 16]),
            Err(EncodeError::Invalid)
        );
        assert_eq!(
            write_frame(&H, &[], &mut [0; 16]),
            Err(EncodeError::Invalid)
        );
        assert_eq!(read_frame(&[2, 0, 0]), Err(DecodeError::UnknownVersion(2)));
    }
}
