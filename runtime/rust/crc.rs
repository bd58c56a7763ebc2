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
            crc = if crc & 1 != 0 { (crc >> 1) ^ POLY } else { crc >> 1 };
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

/// Continue a CRC-16/ARC over `data`, starting from `crc` (0 for a new one).
pub fn crc16_update(mut crc: u16, data: &[u8]) -> u16 {
    let t = &TABLES;
    let mut chunks = data.chunks_exact(SLICES);
    for c in &mut chunks {
        let lo = (crc as u8) ^ c[0];
        let hi = ((crc >> 8) as u8) ^ c[1];
        crc = t[15][lo as usize]
            ^ t[14][hi as usize]
            ^ t[13][c[2] as usize]
            ^ t[12][c[3] as usize]
            ^ t[11][c[4] as usize]
            ^ t[10][c[5] as usize]
            ^ t[9][c[6] as usize]
            ^ t[8][c[7] as usize]
            ^ t[7][c[8] as usize]
            ^ t[6][c[9] as usize]
            ^ t[5][c[10] as usize]
            ^ t[4][c[11] as usize]
            ^ t[3][c[12] as usize]
            ^ t[2][c[13] as usize]
            ^ t[1][c[14] as usize]
            ^ t[0][c[15] as usize];
    }
    for &b in chunks.remainder() {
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
                    slow = if slow & 1 != 0 { (slow >> 1) ^ POLY } else { slow >> 1 };
                }
            }
            assert_eq!(crc16(&data[..len]), slow, "length {len}");
        }
    }
}
