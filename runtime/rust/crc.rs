//! CRC-16/ARC (polynomial 0x8005 reflected as 0xA001, initial value 0, no final
//! xor), the checksum of an IMC packet's header and payload.
//!
//! Sixteen bytes are folded per step through sixteen tables built at compile
//! time (slicing-by-16), so the checksum runs at memory speed rather than a
//! byte at a time.

const POLY: u16 = 0xA001;
const SLICES: usize = 16;

const fn build_tables() -> [[u16; 256]; SLICES] {
    let mut t = [[0u16; 256]; SLICES];
    let mut i = 0;
    while i < 256 {
        let mut crc = i as u16;
        let mut bit = 0;
        while bit < 8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ POLY
            } else {
                crc >> 1
            };
            bit += 1;
        }
        t[0][i] = crc;
        i += 1;
    }
    let mut k = 1;
    while k < SLICES {
        let mut i = 0;
        while i < 256 {
            let prev = t[k - 1][i];
            t[k][i] = (prev >> 8) ^ t[0][(prev & 0xFF) as usize];
            i += 1;
        }
        k += 1;
    }
    t
}

static TABLES: [[u16; 256]; SLICES] = build_tables();

/// The table entry of byte `k` (0 = lowest) of `word`.
#[inline(always)]
fn at(t: &[u16; 256], word: u64, k: u32) -> u16 {
    t[((word >> (8 * k)) & 0xFF) as usize]
}

/// Continue a CRC-16/ARC over `data`, starting from `crc` (0 for a new one).
pub fn crc16_update(mut crc: u16, data: &[u8]) -> u16 {
    let t = &TABLES;
    let mut chunks = data.chunks_exact(SLICES);
    for c in &mut chunks {
        // Two 8-byte loads instead of sixteen 1-byte ones; the running CRC
        // folds into the first two bytes.
        let mut lo = [0u8; 8];
        let mut hi = [0u8; 8];
        lo.copy_from_slice(&c[..8]);
        hi.copy_from_slice(&c[8..]);
        let a = u64::from_le_bytes(lo) ^ u64::from(crc);
        let b = u64::from_le_bytes(hi);
        // The second word does not depend on the CRC: its half of the sum
        // overlaps with the previous step.
        let rest = (at(&t[7], b, 0) ^ at(&t[6], b, 1) ^ at(&t[5], b, 2) ^ at(&t[4], b, 3))
            ^ (at(&t[3], b, 4) ^ at(&t[2], b, 5) ^ at(&t[1], b, 6) ^ at(&t[0], b, 7));
        let mid = (at(&t[13], a, 2) ^ at(&t[12], a, 3) ^ at(&t[11], a, 4))
            ^ (at(&t[10], a, 5) ^ at(&t[9], a, 6) ^ at(&t[8], a, 7));
        crc = (at(&t[15], a, 0) ^ at(&t[14], a, 1)) ^ (mid ^ rest);
    }
    let mut tail = chunks.remainder();
    if tail.len() >= 8 {
        let mut w = [0u8; 8];
        w.copy_from_slice(&tail[..8]);
        let a = u64::from_le_bytes(w) ^ u64::from(crc);
        crc = (at(&t[7], a, 0) ^ at(&t[6], a, 1) ^ at(&t[5], a, 2) ^ at(&t[4], a, 3))
            ^ (at(&t[3], a, 4) ^ at(&t[2], a, 5) ^ at(&t[1], a, 6) ^ at(&t[0], a, 7));
        tail = &tail[8..];
    }
    for &b in tail {
        crc = (crc >> 8) ^ t[0][((crc ^ u16::from(b)) & 0xFF) as usize];
    }
    crc
}

/// The CRC-16/ARC of `data`.
pub fn crc16(data: &[u8]) -> u16 {
    crc16_update(0, data)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_value() {
        assert_eq!(crc16(b"123456789"), 0xBB3D);
    }

    #[test]
    fn sliced_matches_bytewise() {
        let data: alloc::vec::Vec<u8> = (0..1000u32).map(|i| (i * 7 + 3) as u8).collect();
        for len in [0, 1, 15, 16, 17, 31, 32, 33, 999, 1000] {
            let mut slow = 0u16;
            for &b in &data[..len] {
                slow ^= u16::from(b);
                for _ in 0..8 {
                    slow = if slow & 1 != 0 {
                        (slow >> 1) ^ POLY
                    } else {
                        slow >> 1
                    };
                }
            }
            assert_eq!(crc16(&data[..len]), slow, "length {len}");
        }
    }
}
