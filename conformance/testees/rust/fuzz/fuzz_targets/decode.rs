//! Any bytes, as a packet and framed as a payload (the first two bytes the
//! message id, so the decoder gets past the CRC): decoding never panics; what
//! decodes re-encodes to bytes that decode to the same bytes, and its
//! canonical JSON reads back to itself.

#![no_main]

use imc::{crc16, decode_with, encode, ByteOrder, DecodeOptions, Packet};
use libfuzzer_sys::fuzz_target;

fn check(bytes: &[u8]) {
    for strict in [false, true] {
        let opts = DecodeOptions { strict, ..DecodeOptions::default() };
        let Ok(packet) = decode_with(bytes, &opts) else { continue };
        let out = encode(&packet, ByteOrder::Big).expect("a decoded packet encodes");
        let again = decode_with(&out, &opts).expect("what was encoded decodes");
        assert_eq!(encode(&again, ByteOrder::Big).unwrap(), out);
        // (JSON writes every NaN as the quiet NaN, so compare JSON, not bytes)
        let json = packet.to_json();
        let back = Packet::from_json(&json).expect("canonical JSON reads back");
        assert_eq!(back.to_json(), json);
    }
}

fuzz_target!(|data: &[u8]| {
    check(data);
    if data.len() >= 2 && data.len() <= 65535 - 22 + 2 {
        let payload = &data[2..];
        let mut framed = Vec::with_capacity(payload.len() + 22);
        framed.extend_from_slice(&[0x54, 0xFE, data[0], data[1]]);
        framed.extend_from_slice(&(payload.len() as u16).to_le_bytes());
        framed.extend_from_slice(&[0; 14]);
        framed.extend_from_slice(payload);
        let crc = crc16(&framed);
        framed.extend_from_slice(&crc.to_le_bytes());
        check(&framed);
    }
});
