//! Any bytes, as a packet; as that packet with its CRC made right (so that a
//! mutated packet, the corpus's vectors being good seeds, gets past the CRC);
//! and framed as a payload in both byte orders (the first two bytes the
//! message id). Decoding never panics; what decodes re-encodes to bytes that
//! decode to the same bytes, decodes the same way into the packet before it
//! in the same input (storage reused), and its canonical JSON reads back to
//! itself.

#![no_main]

use imc::{crc16, decode_into_with, decode_with, encode, ByteOrder, DecodeOptions, Packet};
use libfuzzer_sys::fuzz_target;

/// The checks above; `previous` is the last packet of this input that
/// decoded, reused and then replaced by this one's.
fn check(bytes: &[u8], previous: &mut Option<Packet>) {
    let mut next = None;
    for strict in [false, true] {
        let opts = DecodeOptions {
            strict,
            ..DecodeOptions::default()
        };
        let Ok(packet) = decode_with(bytes, &opts) else {
            continue;
        };
        let little = encode(&packet, ByteOrder::Little).expect("a decoded packet encodes");
        for order in [ByteOrder::Little, ByteOrder::Big] {
            let out = encode(&packet, order).expect("a decoded packet encodes");
            let again = decode_with(&out, &opts).expect("what was encoded decodes");
            assert_eq!(encode(&again, ByteOrder::Little).unwrap(), little);
        }
        if let Some(reused) = previous.as_mut() {
            decode_into_with(bytes, &opts, reused).expect("decodes into a reused packet");
            assert_eq!(encode(reused, ByteOrder::Little).unwrap(), little);
        }
        // (JSON writes every NaN as the quiet NaN, so compare JSON, not bytes)
        let json = packet.to_json();
        let back = Packet::from_json(&json).expect("canonical JSON reads back");
        assert_eq!(back.to_json(), json);
        next.get_or_insert(packet);
    }
    if next.is_some() {
        *previous = next;
    }
}

/// `v` in the byte order `big` says.
fn u16_bytes(v: u16, big: bool) -> [u8; 2] {
    if big {
        v.to_be_bytes()
    } else {
        v.to_le_bytes()
    }
}

/// `data` with the CRC that the size in its header calls for, if it has such
/// a header and is long enough for that size.
fn with_good_crc(data: &[u8]) -> Option<Vec<u8>> {
    let head = data.get(..2)?;
    let big = if head == imc::SYNC.to_le_bytes() {
        false
    } else if head == imc::SYNC.to_be_bytes() {
        true
    } else {
        return None;
    };
    let size: [u8; 2] = data.get(4..6)?.try_into().ok()?;
    let end = 20
        + usize::from(if big {
            u16::from_be_bytes(size)
        } else {
            u16::from_le_bytes(size)
        });
    data.get(end..end + 2)?;
    let mut out = data.to_vec();
    out[end..end + 2].copy_from_slice(&u16_bytes(crc16(&data[..end]), big));
    Some(out)
}

/// `payload` behind a header of message `id` in the given byte order, and its CRC.
fn frame(id: u16, payload: &[u8], big: bool) -> Vec<u8> {
    let mut framed = Vec::with_capacity(payload.len() + 22);
    framed.extend_from_slice(&u16_bytes(imc::SYNC, big));
    framed.extend_from_slice(&u16_bytes(id, big));
    framed.extend_from_slice(&u16_bytes(payload.len() as u16, big));
    framed.extend_from_slice(&[0; 14]);
    framed.extend_from_slice(payload);
    let crc = crc16(&framed);
    framed.extend_from_slice(&u16_bytes(crc, big));
    framed
}

fuzz_target!(|data: &[u8]| {
    let mut previous = None;
    check(data, &mut previous);
    if let Some(packet) = with_good_crc(data) {
        check(&packet, &mut previous);
    }
    if data.len() >= 2 && data.len() <= 65535 - 22 + 2 {
        let id = u16::from_le_bytes([data[0], data[1]]);
        // big-endian first: the little-endian packet is then decoded into it,
        // whose values (the same bytes swapped) and sizes differ
        check(&frame(id, &data[2..], true), &mut previous);
        check(&frame(id, &data[2..], false), &mut previous);
    }
});
