//! imc-bench: decode and encode throughput of the generated crate beside a
//! floor measured in the same run (copy the packet's bytes and CRC-16 them
//! with the runtime's CRC), and the CRC's own speed.
//!
//!     imc-bench [--seconds S]
//!
//! Times are CPU time of the benchmarking thread (Linux's schedstat), so
//! other work on the machine does not count against the codec.
//!
//! Decode is measured twice: `decode` (a new `Packet` each time) and
//! `decode_into` (one `Packet` reused, as a receive loop would).
//!
//! Cases: EstimatedState (fixed size) and a ~1 KB TrexPlan (10 tokens of 5
//! attributes); a case whose message the spec lacks is skipped. Messages are
//! built through canonical JSON, so the bench compiles against any spec.

use std::hint::black_box;
use std::time::Instant;

use imc::{crc16, decode, decode_into, encode, encode_into, ByteOrder, Packet};
use serde_json::json;

/// The CPU time of this thread in nanoseconds (Linux), so the figures hold
/// on a machine shared with other work; wall-clock time elsewhere.
fn clock() -> impl Fn() -> u64 {
    let start = Instant::now();
    let cpu = || -> Option<u64> {
        std::fs::read_to_string("/proc/thread-self/schedstat")
            .ok()?
            .split_whitespace()
            .next()?
            .parse()
            .ok()
    };
    let use_cpu = cpu().is_some();
    move || if use_cpu { cpu().unwrap_or(0) } else { start.elapsed().as_nanos() as u64 }
}

/// Run `f` repeatedly for about `secs` of CPU time; nanoseconds per call.
fn time(secs: f64, mut f: impl FnMut()) -> f64 {
    for _ in 0..1000 {
        f();
    }
    let now = clock();
    let budget = (secs * 1e9) as u64;
    let mut iters: u64 = 0;
    let mut batch: u64 = 1000;
    let start = now();
    loop {
        for _ in 0..batch {
            f();
        }
        iters += batch;
        let spent = now() - start;
        if spent >= budget {
            return spent as f64 / iters as f64;
        }
        batch = batch.saturating_mul(2).min(1 << 20);
    }
}

fn estimated_state() -> serde_json::Value {
    json!({"abbrev": "EstimatedState", "timestamp": 1700000000.25, "src": 30, "src_ent": 12,
        "dst": 65535, "dst_ent": 255, "fields": {
        "lat": 0.7188, "lon": -0.1525, "height": 12.5, "x": 10.0, "y": -3.5, "z": 1.25,
        "phi": 0.01, "theta": -0.02, "psi": 1.57, "u": 1.2, "v": 0.1, "w": -0.05,
        "vx": 1.1, "vy": 0.2, "vz": 0.0, "p": 0.001, "q": 0.002, "r": 0.003,
        "depth": 1.25, "alt": 20.5}})
}

fn trex_plan() -> serde_json::Value {
    let tokens: Vec<_> = (0..10)
        .map(|t| {
            let attrs: Vec<_> = (0..5)
                .map(|a| json!({"abbrev": "TrexAttribute", "fields": {
                    "name": format!("attr{a}"), "attr_type": 1,
                    "min": format!("{}", t * 10 + a), "max": format!("{}", t * 10 + a + 5)}}))
                .collect();
            json!({"abbrev": "TrexToken", "fields": {
                "timeline": format!("timeline{t}"), "predicate": "At", "attributes": attrs}})
        })
        .collect();
    json!({"abbrev": "TrexPlan", "timestamp": 1700000000.5, "src": 30, "src_ent": 12,
        "dst": 40, "dst_ent": 1, "fields": {"reactor": "navigator", "tokens": tokens}})
}

fn case(name: &str, message: serde_json::Value, secs: f64) {
    let packet = match Packet::from_json(&message) {
        Ok(p) => p,
        Err(e) => {
            println!("{name}: skipped ({e})");
            return;
        }
    };
    let bytes = encode(&packet, ByteOrder::Little).expect("encodes");
    let n = bytes.len();
    let mut copy = vec![0u8; n];
    let floor = time(secs, || {
        copy.copy_from_slice(black_box(&bytes));
        black_box(crc16(&copy));
    });
    let dec = time(secs, || {
        black_box(decode(black_box(&bytes)).expect("decodes"));
    });
    // A stream decoded into one packet: its storage (lists, boxes) is reused.
    let mut reused = Packet::default();
    let dec_into = time(secs, || {
        decode_into(black_box(&bytes), &mut reused).expect("decodes");
        black_box(&reused);
    });
    let mut buf = vec![0u8; n];
    let enc = time(secs, || {
        black_box(encode_into(black_box(&packet), ByteOrder::Little, &mut buf).expect("encodes"));
    });
    let enc_vec = time(secs, || {
        black_box(encode(black_box(&packet), ByteOrder::Little).expect("encodes"));
    });
    let report = |what: &str, ns: f64| {
        println!(
            "{name:<15} {what:<22} {ns:>9.1} ns  {:>12.0} /s  {:>8.1} MB/s  {:>5.2}x floor",
            1e9 / ns,
            n as f64 * 1e3 / ns,
            ns / floor
        );
    };
    println!("{name}: {n} bytes");
    report("floor (copy+CRC)", floor);
    report("decode", dec);
    report("decode_into (reused)", dec_into);
    report("encode_into", enc);
    report("encode (Vec)", enc_vec);
}

fn main() {
    let mut secs = 1.0;
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--seconds") {
        secs = args.get(i + 1).and_then(|s| s.parse().ok()).unwrap_or(secs);
    }
    println!(
        "imc {} ({} messages, spec MD5 {}); size_of Message {} bytes, Packet {} bytes",
        imc::SPEC_VERSION,
        imc::MESSAGE_COUNT,
        imc::SPEC_MD5,
        std::mem::size_of::<imc::Message>(),
        std::mem::size_of::<Packet>()
    );
    case("EstimatedState", estimated_state(), secs);
    case("TrexPlan", trex_plan(), secs);
    let data: Vec<u8> = (0..1 << 20).map(|i: u32| (i.wrapping_mul(2_654_435_761) >> 13) as u8).collect();
    let ns = time(secs, || {
        black_box(crc16(black_box(&data)));
    });
    println!("CRC-16/ARC over 1 MiB: {:.2} GB/s", data.len() as f64 / ns);
}
