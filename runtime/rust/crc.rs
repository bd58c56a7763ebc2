//! CRC-16/ARC (polynomial 0x8005 reflected as 0xA001, initial value 0, no final
//! xor), the checksum of an IMC packet's header and payload.
//!
//! Two methods, the same result on every input:
//!
//! - slicing-by-16: sixteen bytes folded per step through sixteen tables built
//!   at compile time. Everywhere, and for inputs under 64 bytes.
//! - folding by carry-less multiplication (x86-64, module `fold`): 16-byte
//!   blocks folded into four accumulators by PCLMULQDQ (64 bytes a step), or
//!   by VPCLMULQDQ into four 64-byte ones (256 a step), then into one, whose
//!   CRC a last fold and Barrett's reduction take. Chosen at run time by the CPU's features with `std`
//!   (`is_x86_feature_detected!`), and by the build's target features without
//!   it. The constants and why they are what they are:
//!   `scripts/crc16_fold_constants.py` in imcgen.
//!
//! The crate denies unsafe code; `fold` alone allows it, for the intrinsics'
//! loads and the calls into code built for features the CPU was seen to have.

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

/// Below this many bytes the table method: as fast there, with no fold to finish.
const MIN_FOLD: usize = 64;

/// Continue a CRC-16/ARC over `data`, starting from `crc` (0 for a new one).
pub fn crc16_update(crc: u16, data: &[u8]) -> u16 {
    #[cfg(target_arch = "x86_64")]
    if data.len() >= MIN_FOLD {
        if let Some(crc) = fold::crc16(crc, data) {
            return crc;
        }
    }
    crc16_table(crc, data)
}

/// The table method (slicing-by-16) alone, whatever the length (what
/// `crc16_update` uses under 64 bytes and where the CPU cannot fold), for
/// benchmarks.
#[doc(hidden)]
pub fn crc16_table(mut crc: u16, data: &[u8]) -> u16 {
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

/// Folding by carry-less multiplication on x86-64 (see the module's docs).
///
/// A 16-byte block loaded little-endian stands for the polynomial whose
/// x^(127-i) coefficient is bit i of the register (the CRC is reflected).
/// Folding an accumulator by D bits multiplies its low half by
/// x^(D+63) mod P and its high half by x^(D-1) mod P, each stored reflected in
/// 64 bits: the table `K` below, which `scripts/crc16_fold_constants.py`
/// derives and prints.
#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
pub(crate) mod fold {
    use core::arch::x86_64::{
        __m128i, __m512i, _mm512_clmulepi64_epi128, _mm512_extracti32x4_epi32, _mm512_loadu_si512,
        _mm512_set_epi64, _mm512_setzero_si512, _mm512_ternarylogic_epi64, _mm512_xor_si512,
        _mm_and_si128, _mm_blendv_epi8, _mm_clmulepi64_si128, _mm_cvtsi128_si64, _mm_cvtsi32_si128,
        _mm_loadu_si128, _mm_set_epi64x, _mm_setzero_si128, _mm_shuffle_epi8, _mm_srli_epi64,
        _mm_srli_si128, _mm_xor_si128,
    };

    /// (fold distance in bits, the low half's constant, the high half's).
    const K: [(u32, u64, u64); 7] = [
        (128, 0xCCD0_0000_0000_0000, 0xC100_0000_0000_0000),
        (256, 0xC991_0000_0000_0000, 0x5001_0000_0000_0000),
        (384, 0xAAA4_0000_0000_0000, 0xAC91_0000_0000_0000),
        (512, 0xC450_0000_0000_0000, 0x8101_0000_0000_0000),
        (1024, 0xCDD1_0000_0000_0000, 0xD000_0000_0000_0000),
        (1536, 0x5F79_0000_0000_0000, 0xF4D1_0000_0000_0000),
        (2048, 0xC540_0000_0000_0000, 0x5100_0000_0000_0000),
    ];

    /// The constants of the fold by `distance` bits (a distance of `K`).
    const fn k(distance: u32) -> (u64, u64) {
        let mut i = 0;
        while i < K.len() {
            if K[i].0 == distance {
                return (K[i].1, K[i].2);
            }
            i += 1;
        }
        panic!("no fold constants for this distance")
    }

    const K128: (u64, u64) = k(128);
    const K256: (u64, u64) = k(256);
    const K384: (u64, u64) = k(384);
    const K512: (u64, u64) = k(512);
    const K1024: (u64, u64) = k(1024);
    const K1536: (u64, u64) = k(1536);
    const K2048: (u64, u64) = k(2048);

    /// The ways the CRC can be folded here.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub(crate) enum Method {
        /// 128-bit PCLMULQDQ, in AVX's encoding (twice the speed of SSE's on a Zen 5).
        Pclmul,
        /// 512-bit VPCLMULQDQ (AVX-512F and BW).
        Vpclmul,
    }

    /// Whether this CPU (with `std`) or this build's target (without) runs `method`.
    pub(crate) fn supported(method: Method) -> bool {
        #[cfg(feature = "std")]
        {
            let pclmul =
                std::is_x86_feature_detected!("pclmulqdq") && std::is_x86_feature_detected!("avx");
            match method {
                Method::Pclmul => pclmul,
                Method::Vpclmul => {
                    pclmul
                        && std::is_x86_feature_detected!("avx2")
                        && std::is_x86_feature_detected!("avx512f")
                        && std::is_x86_feature_detected!("avx512bw")
                        && std::is_x86_feature_detected!("vpclmulqdq")
                }
            }
        }
        #[cfg(not(feature = "std"))]
        {
            let pclmul = cfg!(target_feature = "pclmulqdq") && cfg!(target_feature = "avx");
            match method {
                Method::Pclmul => pclmul,
                Method::Vpclmul => {
                    pclmul
                        && cfg!(target_feature = "avx2")
                        && cfg!(target_feature = "avx512f")
                        && cfg!(target_feature = "avx512bw")
                        && cfg!(target_feature = "vpclmulqdq")
                }
            }
        }
    }

    /// The best method supported, if any (found once with `std`).
    fn best() -> Option<Method> {
        #[cfg(feature = "std")]
        {
            use core::sync::atomic::{AtomicU8, Ordering};
            // 0: not looked at yet; 1: none; 2: Pclmul; 3: Vpclmul.
            static BEST: AtomicU8 = AtomicU8::new(0);
            let mut best = BEST.load(Ordering::Relaxed);
            if best == 0 {
                best = if supported(Method::Vpclmul) {
                    3
                } else if supported(Method::Pclmul) {
                    2
                } else {
                    1
                };
                BEST.store(best, Ordering::Relaxed);
            }
            match best {
                3 => Some(Method::Vpclmul),
                2 => Some(Method::Pclmul),
                _ => None,
            }
        }
        #[cfg(not(feature = "std"))]
        {
            [Method::Vpclmul, Method::Pclmul]
                .into_iter()
                .find(|&m| supported(m))
        }
    }

    /// The CRC by the best method, if there is one.
    #[inline]
    pub(crate) fn crc16(crc: u16, data: &[u8]) -> Option<u16> {
        best().map(|method| {
            // SAFETY: `best` returns only a method that `supported` found.
            unsafe { run(method, crc, data) }
        })
    }

    /// The CRC by `method`, if it is supported.
    #[cfg(test)]
    pub(crate) fn crc16_by(method: Method, crc: u16, data: &[u8]) -> Option<u16> {
        // SAFETY: checked by `supported` just before.
        supported(method).then(|| unsafe { run(method, crc, data) })
    }

    /// # Safety
    ///
    /// The CPU must have `method`'s features (`supported(method)`).
    unsafe fn run(method: Method, crc: u16, data: &[u8]) -> u16 {
        match method {
            Method::Pclmul => pclmul(crc, data),
            Method::Vpclmul => vpclmul(crc, data),
        }
    }

    /// The 16 bytes of `data` from `at` (the caller checked there are 16).
    #[inline(always)]
    fn block16(data: &[u8], at: usize) -> &[u8; 16] {
        data[at..at + 16].try_into().expect("16 bytes")
    }

    /// The 64 bytes of `data` from `at` (the caller checked there are 64).
    #[inline(always)]
    fn block64(data: &[u8], at: usize) -> &[u8; 64] {
        data[at..at + 64].try_into().expect("64 bytes")
    }

    #[target_feature(enable = "pclmulqdq,avx")]
    fn load128(b: &[u8; 16]) -> __m128i {
        // SAFETY: 16 readable bytes; the load needs no alignment.
        unsafe { _mm_loadu_si128(b.as_ptr().cast()) }
    }

    #[target_feature(enable = "pclmulqdq,avx")]
    fn pair((low, high): (u64, u64)) -> __m128i {
        _mm_set_epi64x(high as i64, low as i64)
    }

    /// x folded by the distance of k, xored with `next`.
    #[target_feature(enable = "pclmulqdq,avx")]
    fn fold128(x: __m128i, k: __m128i, next: __m128i) -> __m128i {
        _mm_xor_si128(
            _mm_xor_si128(
                _mm_clmulepi64_si128::<0x00>(x, k),
                _mm_clmulepi64_si128::<0x11>(x, k),
            ),
            next,
        )
    }

    /// Byte masks for `_mm_shuffle_epi8`: 16 bytes from offset n move a
    /// register's bytes 16 - n places up (zeros below), from 16 + n, n places down.
    static SHIFT_MASKS: [u8; 48] = {
        let mut m = [0x80u8; 48];
        let mut i = 0;
        while i < 16 {
            m[16 + i] = i as u8;
            i += 1;
        }
        m
    };

    /// The CRC of the message `all` whose blocks up to its last `n` (< 16)
    /// bytes x holds folded; `all` is 16 bytes or more. Leading zero bytes do
    /// not change a CRC that starts at 0, so x's 16 bytes and the tail, after
    /// 16 - n zero bytes, are two blocks: the first is x moved 16 - n bytes up,
    /// the second x's top n bytes moved down with the tail above them (the
    /// message's last 16 bytes, of which the tail is the top n). One more fold
    /// leaves 16 bytes, whose CRC `reduce` takes.
    #[target_feature(enable = "pclmulqdq,avx")]
    fn finish128(mut x: __m128i, all: &[u8], n: usize) -> u16 {
        if n != 0 {
            let up = load128(block16(&SHIFT_MASKS, n));
            let down = load128(block16(&SHIFT_MASKS, 16 + n));
            let first = _mm_shuffle_epi8(x, up);
            // up's bytes under 16 - n have their top bit set: there, x's moved down.
            let last = load128(block16(all, all.len() - 16));
            let second = _mm_blendv_epi8(last, _mm_shuffle_epi8(x, down), up);
            x = fold128(first, pair(K128), second);
        }
        reduce(x)
    }

    /// (x^96 mod P and x^64 mod P, each reflected in 33 bits; Barrett's
    /// floor(x^80 / P) - x^64 reflected in 64): `reduce`'s constants, which
    /// `scripts/crc16_fold_constants.py` derives and explains.
    const REDUCE: (u64, u64, u64) = (0x1_8552_0000, 0x1_9102_0000, 0xF87F_F5FF_E7FF_DFFF);

    /// The CRC-16 (from 0) of the 16 bytes x, by carry-less multiplication:
    /// the low half's two 32-bit quarters folded onto the high half (64 bits
    /// congruent to x mod P), then Barrett's reduction of those 64 bits times
    /// x^16. Three multiplications, two of them side by side, where the
    /// table took sixteen look-ups (a third of a 108-byte packet's CRC).
    #[target_feature(enable = "pclmulqdq,avx")]
    fn reduce(x: __m128i) -> u16 {
        let (q1, q0, mu) = REDUCE;
        let k = _mm_set_epi64x(q0 as i64, q1 as i64);
        let low_quarter = _mm_and_si128(x, _mm_set_epi64x(0, 0xFFFF_FFFF));
        let v = _mm_xor_si128(
            _mm_xor_si128(
                _mm_clmulepi64_si128::<0x00>(low_quarter, k),
                _mm_clmulepi64_si128::<0x10>(_mm_srli_epi64::<32>(x), k),
            ),
            _mm_srli_si128::<8>(x),
        );
        let p = _mm_clmulepi64_si128::<0x00>(v, _mm_set_epi64x(0, mu as i64));
        // The quotient's reflected low 64 bits; its low 16 terms are the top 16.
        let q = (_mm_cvtsi128_si64(v) ^ (_mm_cvtsi128_si64(p) << 1)) as u64 >> 48;
        // The low 16 terms of q * P: P's low terms reflected are 0xA001.
        (((q ^ (q << 13) ^ (q << 15)) >> 15) & 0xFFFF) as u16
    }

    /// The 16-byte blocks of `all` from `at` on folded into x, then `finish128`.
    #[target_feature(enable = "pclmulqdq,avx")]
    fn blocks128(mut x: __m128i, all: &[u8], mut at: usize) -> u16 {
        let k = pair(K128);
        while all.len() - at >= 16 {
            x = fold128(x, k, load128(block16(all, at)));
            at += 16;
        }
        finish128(x, all, all.len() - at)
    }

    /// PCLMULQDQ: four 16-byte accumulators, 64 bytes a step.
    #[target_feature(enable = "pclmulqdq,avx")]
    fn pclmul(crc: u16, data: &[u8]) -> u16 {
        if data.len() < 16 {
            return super::crc16_table(crc, data);
        }
        let first = _mm_xor_si128(load128(block16(data, 0)), _mm_cvtsi32_si128(i32::from(crc)));
        if data.len() < 64 {
            return blocks128(first, data, 16);
        }
        let mut x = [
            first,
            load128(block16(data, 16)),
            load128(block16(data, 32)),
            load128(block16(data, 48)),
        ];
        let k = pair(K512);
        let mut steps = data[64..].chunks_exact(64);
        for step in &mut steps {
            for (i, xi) in x.iter_mut().enumerate() {
                *xi = fold128(*xi, k, load128(block16(step, 16 * i)));
            }
        }
        // x[0] is 48 bytes ahead of x[3], x[1] 32, x[2] 16.
        let zero = _mm_setzero_si128();
        let one = _mm_xor_si128(
            _mm_xor_si128(
                fold128(x[0], pair(K384), zero),
                fold128(x[1], pair(K256), zero),
            ),
            fold128(x[2], pair(K128), x[3]),
        );
        blocks128(one, data, data.len() - steps.remainder().len())
    }

    #[target_feature(enable = "pclmulqdq,avx,avx2,avx512f,avx512bw,vpclmulqdq")]
    fn load512(b: &[u8; 64]) -> __m512i {
        // SAFETY: 64 readable bytes; the load needs no alignment.
        unsafe { _mm512_loadu_si512(b.as_ptr().cast()) }
    }

    #[target_feature(enable = "pclmulqdq,avx,avx2,avx512f,avx512bw,vpclmulqdq")]
    fn pair512((low, high): (u64, u64)) -> __m512i {
        let (l, h) = (low as i64, high as i64);
        _mm512_set_epi64(h, l, h, l, h, l, h, l)
    }

    /// Each 16-byte lane of x folded by the distance of its lane of k, xored with `next`.
    #[target_feature(enable = "pclmulqdq,avx,avx2,avx512f,avx512bw,vpclmulqdq")]
    fn fold512(x: __m512i, k: __m512i, next: __m512i) -> __m512i {
        // 0x96: the xor of the three operands.
        _mm512_ternarylogic_epi64::<0x96>(
            _mm512_clmulepi64_epi128::<0x00>(x, k),
            _mm512_clmulepi64_epi128::<0x11>(x, k),
            next,
        )
    }

    /// VPCLMULQDQ: four 64-byte accumulators, 256 bytes a step; under 256
    /// bytes, `pclmul`.
    #[target_feature(enable = "pclmulqdq,avx,avx2,avx512f,avx512bw,vpclmulqdq")]
    fn vpclmul(crc: u16, data: &[u8]) -> u16 {
        if data.len() < 256 {
            return pclmul(crc, data);
        }
        let first = _mm512_set_epi64(0, 0, 0, 0, 0, 0, 0, i64::from(crc));
        let mut z = [
            _mm512_xor_si512(load512(block64(data, 0)), first),
            load512(block64(data, 64)),
            load512(block64(data, 128)),
            load512(block64(data, 192)),
        ];
        let k = pair512(K2048);
        let mut steps = data[256..].chunks_exact(256);
        for step in &mut steps {
            for (i, zi) in z.iter_mut().enumerate() {
                *zi = fold512(*zi, k, load512(block64(step, 64 * i)));
            }
        }
        // Into one 64-byte accumulator (z[0] is 192 bytes ahead of z[3],
        // z[1] 128, z[2] 64) ...
        let zero = _mm512_setzero_si512();
        let mut one = _mm512_ternarylogic_epi64::<0x96>(
            fold512(z[0], pair512(K1536), zero),
            fold512(z[1], pair512(K1024), zero),
            fold512(z[2], pair512(K512), z[3]),
        );
        let k = pair512(K512);
        let mut rest = steps.remainder().chunks_exact(64);
        for b in &mut rest {
            one = fold512(one, k, load512(block64(b, 0)));
        }
        // ... then its four lanes into one (lane 0 is 48 bytes ahead of lane 3;
        // lane 3 is multiplied by 0 here and taken as it is).
        let lanes = _mm512_set_epi64(
            0,
            0,
            K128.1 as i64,
            K128.0 as i64,
            K256.1 as i64,
            K256.0 as i64,
            K384.1 as i64,
            K384.0 as i64,
        );
        let t = fold512(one, lanes, zero);
        let x = _mm_xor_si128(
            _mm_xor_si128(
                _mm512_extracti32x4_epi32::<0>(t),
                _mm512_extracti32x4_epi32::<1>(t),
            ),
            _mm_xor_si128(
                _mm512_extracti32x4_epi32::<2>(t),
                _mm512_extracti32x4_epi32::<3>(one),
            ),
        );
        blocks128(x, data, data.len() - rest.remainder().len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// CRC-16/ARC a bit at a time, from its definition.
    fn bitwise(mut crc: u16, data: &[u8]) -> u16 {
        for &b in data {
            crc ^= u16::from(b);
            for _ in 0..8 {
                crc = if crc & 1 != 0 {
                    (crc >> 1) ^ POLY
                } else {
                    crc >> 1
                };
            }
        }
        crc
    }

    /// xorshift64: a fixed sequence, so that a failure is seen again.
    fn next(state: &mut u64) -> u64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        *state
    }

    #[test]
    fn check_value() {
        assert_eq!(crc16(b"123456789"), 0xBB3D);
    }

    #[test]
    fn table_matches_bitwise() {
        let data: alloc::vec::Vec<u8> = (0..1000u32).map(|i| (i * 7 + 3) as u8).collect();
        for len in 0..=600 {
            let start = (len as u16).wrapping_mul(40503);
            assert_eq!(
                crc16_table(start, &data[..len]),
                bitwise(start, &data[..len]),
                "length {len}"
            );
        }
    }

    /// Every method this CPU runs against the table method: every length 0 to
    /// 600, then random ones up to 70,000, each at all 16 alignments, from a
    /// random starting CRC; and `crc16_update`, which picks the method.
    #[test]
    fn folding_matches_the_table_at_every_length_and_alignment() {
        let mut state = 32;
        let data: alloc::vec::Vec<u8> = (0..70_016).map(|_| next(&mut state) as u8).collect();
        for t in 0..800u64 {
            let len = if t <= 600 {
                t as usize
            } else {
                (next(&mut state) % 70_001) as usize
            };
            for align in 0..16 {
                let bytes = &data[align..align + len];
                let start = next(&mut state) as u16;
                let want = crc16_table(start, bytes);
                assert_eq!(
                    crc16_update(start, bytes),
                    want,
                    "length {len}, alignment {align}"
                );
                #[cfg(target_arch = "x86_64")]
                for method in [fold::Method::Pclmul, fold::Method::Vpclmul] {
                    if let Some(got) = fold::crc16_by(method, start, bytes) {
                        assert_eq!(got, want, "{method:?}, length {len}, alignment {align}");
                    }
                }
            }
        }
    }
}
