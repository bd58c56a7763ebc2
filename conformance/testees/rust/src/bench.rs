//! imc-bench: decode and encode throughput of the generated crate beside a
//! floor measured in the same run (copy the packet's bytes and CRC-16 them
//! with the runtime's CRC), and the CRC's own speed.
//!
//!     imc-bench --cases DIR [--seconds S]
//!
//! Decode is measured twice: `decode` (a new `Packet` each time) and
//! `decode_into` (one `Packet` reused, as a receive loop would). For TrexPlan,
//! a last row makes and drops a new packet of the same shape without decoding
//! (`objects_alone`): what `decode` pays besides decoding. The borrowing
//! view (feature `view`): `view::parse` alone, parse and `to_owned()`, and for
//! TrexPlan parse and walk every field, and `view::walk`, the walk that checks
//! each field as it visits it in one pass (its sum checked against parse and
//! walk's); and the lengths' chain alone
//! (`lengths`), the one sequence of dependent loads every decoder of that
//! packet follows, set beside the decode goals in nanoseconds. The last row of each message is the
//! floor the goals of issue 32 were set with: the same copy, and the CRC by
//! the table method (the one before carry-less multiplication, still the
//! fallback); each goal against the floor is printed against both. The figures
//! of a message are measured interleaved, in rounds of one short batch each;
//! a figure is the median over the rounds and a ratio the median of the
//! rounds' own ratios, with the spread of the middle half of them.
//!
//! Cases (benches/cases/*.json, the C++ bench's too): EstimatedState (fixed
//! size) and a 1015-byte TrexPlan (10 tokens of 5 attributes); a case whose
//! message the spec lacks is skipped. Messages are built through canonical
//! JSON, so the bench compiles against any spec.

use std::hint::black_box;
use std::time::Instant;

use imc::{crc16, crc16_table, decode, decode_into, encode, encode_into, ByteOrder, Packet};

/// Nanoseconds since the bench started, by the monotonic wall clock. (The
/// thread CPU time Linux shows in /proc/thread-self/schedstat, used before,
/// moves in scheduler ticks: too coarse for 20 ms batches. A round slowed by
/// other work is one of many, and the median leaves it out.)
fn clock() -> impl Fn() -> u64 {
    let start = Instant::now();
    move || start.elapsed().as_nanos() as u64
}

/// How many calls of `f` take about `secs` of CPU time (after a warm-up).
fn calls_for(secs: f64, f: &mut impl FnMut(), now: &impl Fn() -> u64) -> u64 {
    for _ in 0..1000 {
        f();
    }
    let mut calls: u64 = 1000;
    loop {
        let start = now();
        for _ in 0..calls {
            f();
        }
        let spent = (now() - start).max(1) as f64;
        if spent >= secs * 1e9 / 4.0 {
            return ((calls as f64 * secs * 1e9 / spent) as u64).max(1);
        }
        calls = calls.saturating_mul(2);
    }
}

/// Nanoseconds per call of `f` over one batch of `calls`.
fn batch_ns(f: &mut impl FnMut(), calls: u64, now: &impl Fn() -> u64) -> f64 {
    let start = now();
    for _ in 0..calls {
        f();
    }
    (now() - start) as f64 / calls as f64
}

/// The value at fraction `q` (0 to 1) of the values.
fn quantile(v: &[f64], q: f64) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v[(q * (v.len() - 1) as f64).round() as usize]
}

/// Seconds per batch: the figures of a message are measured in rounds of one
/// batch each, interleaved, so that the machine's speed (which drifts) is the
/// same for the floor and for what is compared with it.
const BATCH_SECS: f64 = 0.02;

/// Calls one batch of `$f` in each of `$rounds` rounds, in turn: nanoseconds
/// per call, per figure and round. (A macro, so that every closure keeps its
/// own type and its calls stay direct.)
macro_rules! interleaved {
    ($rounds:expr, $now:expr, $($f:ident),+) => {{
        let calls = [$(calls_for(BATCH_SECS, &mut $f, &$now)),+];
        let mut ns: Vec<Vec<f64>> = vec![Vec::new(); calls.len()];
        for _ in 0..$rounds {
            let mut i = 0;
            $(
                ns[i].push(batch_ns(&mut $f, calls[i], &$now));
                i += 1;
            )+
            let _ = i;
        }
        ns
    }};
}

/// For scale, not a codec: what `decode` of a TrexPlan must do besides
/// decoding. It makes a packet of the same shape (as many tokens, each with as
/// many attributes) with every field at its default, and drops it. Its types
/// are named, so it is built only with the feature `trex-plan-objects`, which
/// benches/rust/run turns on for a spec that has them; elsewhere, `None`.
#[cfg(feature = "trex-plan-objects")]
fn objects_alone(packet: &Packet) -> Option<impl FnMut()> {
    let imc::Message::TrexPlan(plan) = &packet.message else {
        return None;
    };
    let shape: Vec<Option<Vec<bool>>> = plan
        .tokens
        .iter()
        .map(|t| {
            t.as_ref()
                .map(|t| t.attributes.iter().map(Option::is_some).collect())
        })
        .collect();
    // Made as `decode` makes them: each element pushed empty, then filled in
    // place (a value built first and pushed costs more: it is moved in).
    Some(move || {
        let mut packet = Packet {
            message: imc::Message::TrexPlan(imc::TrexPlan::default()),
            ..Default::default()
        };
        let imc::Message::TrexPlan(plan) = &mut packet.message else {
            return;
        };
        plan.tokens.reserve_exact(shape.len());
        for attributes in &shape {
            plan.tokens.push(None);
            let (Some(slot), Some(attributes)) = (plan.tokens.last_mut(), attributes) else {
                continue;
            };
            let token = slot.get_or_insert_with(imc::TrexToken::default);
            token.attributes.reserve_exact(attributes.len());
            for &some in attributes {
                token.attributes.push(None);
                if let (Some(slot), true) = (token.attributes.last_mut(), some) {
                    slot.get_or_insert_with(imc::TrexAttribute::default);
                }
            }
        }
        black_box(packet);
    })
}

#[cfg(not(feature = "trex-plan-objects"))]
fn objects_alone(_: &Packet) -> Option<fn()> {
    None
}

/// Every field of a TrexPlan read through its view, as a user walks it: each
/// number, and each string's length and first byte. (Built with the feature
/// `trex-plan-objects`, as `objects_alone`; elsewhere `None`.)
#[cfg(feature = "trex-plan-objects")]
fn walk(bytes: &[u8]) -> Option<impl FnMut() + '_> {
    imc::view::parse(bytes).ok()?.get::<imc::view::TrexPlan>()?;
    Some(move || {
        let p = imc::view::parse(black_box(bytes)).expect("parses");
        black_box(walk_sum(&p));
    })
}

/// What `walk`'s user reads of a string: its length and first byte.
fn text(s: &[u8]) -> u32 {
    s.len() as u32 + u32::from(s.first().copied().unwrap_or(0))
}

/// The sum `walk` makes of a parsed TrexPlan.
#[cfg(feature = "trex-plan-objects")]
fn walk_sum(p: &imc::view::Packet<'_>) -> u32 {
    let Some(plan) = p.get::<imc::view::TrexPlan>() else {
        return 0;
    };
    let mut sum = text(plan.reactor());
    for token in plan.tokens().iter().flatten() {
        sum += text(token.timeline()) + text(token.predicate());
        for a in token.attributes().iter().flatten() {
            sum += text(a.name()) + u32::from(a.attr_type().0) + text(a.min()) + text(a.max());
        }
    }
    sum
}

#[cfg(not(feature = "trex-plan-objects"))]
fn walk(_: &[u8]) -> Option<fn()> {
    None
}

/// The same sum through `view::walk`, the one-pass checked walk: every
/// plaintext's length and first byte and every uint8_t (in a TrexPlan, the
/// attributes' `attr_type`), as its visitor sees them. (The visitor holds its
/// sum itself: a closure adding to a variable of its caller's makes the walk
/// reload the variable's address after each store, and add in memory.)
fn one_pass_sum(bytes: &[u8]) -> Result<u32, imc::Error> {
    struct Sum(u32);
    impl<'a> imc::view::Visit<'a> for Sum {
        #[inline(always)]
        fn field(&mut self, _: &'static str, v: imc::view::Value<'a>) {
            match v {
                imc::view::Value::Text(s) => self.0 += text(s),
                imc::view::Value::U8(x) => self.0 += u32::from(x),
                _ => {}
            }
        }
    }
    let mut sum = Sum(0);
    imc::view::walk(bytes, &mut sum)?;
    Ok(sum.0)
}

/// The walk in one pass as a row, once its sum is seen to equal `walk`'s (for
/// a TrexPlan).
#[cfg(feature = "trex-plan-objects")]
fn walk_one_pass(bytes: &[u8]) -> Option<impl FnMut() + '_> {
    let parsed = walk_sum(&imc::view::parse(bytes).ok()?);
    assert_eq!(
        one_pass_sum(bytes).expect("walks"),
        parsed,
        "the walk in one pass agrees with parse + walk"
    );
    Some(move || {
        black_box(one_pass_sum(black_box(bytes)).expect("walks"));
    })
}

#[cfg(not(feature = "trex-plan-objects"))]
fn walk_one_pass(_: &[u8]) -> Option<fn()> {
    None
}

/// The one chain every decoder of a TrexPlan packet follows, and no more: each
/// string's length says where the next field starts, so the walk is a
/// sequence of loads, each waiting for the one before. No copy, no message,
/// no check but the slices' bounds: a lower bound of any decoder (and view
/// walk) that reads the lengths in order. The sum of the attributes' `attr_type`, and the offset
/// the walk ends at (the footer's, which `case` checks).
fn lengths(packet: &[u8]) -> (usize, usize) {
    // One 16-bit load a length (two byte loads and a shift would lengthen the chain).
    let next = |at: usize| {
        let two: [u8; 2] = packet[at..at + 2].try_into().expect("in the packet");
        usize::from(u16::from_le_bytes(two))
    };
    let mut p = 20;
    let mut sum = 0;
    p += 2 + next(p); // reactor
    let tokens = next(p);
    p += 2;
    for _ in 0..tokens {
        p += 2; // the token's id
        p += 2 + next(p); // timeline
        p += 2 + next(p); // predicate
        let attributes = next(p);
        p += 2;
        for _ in 0..attributes {
            p += 2; // the attribute's id
            p += 2 + next(p); // name
            sum += usize::from(packet[p]); // attr_type
            p += 1;
            p += 2 + next(p); // min
            p += 2 + next(p); // max
        }
    }
    (sum, p)
}

/// The row of `walk_one_pass`.
const ONE_PASS_ROW: &str = "view: walk in one pass (checks as it goes)";

/// The row of `lengths`, set beside the goals by `report_chain`.
const LENGTHS_ROW: &str = "lengths alone (no copy)";

/// Each decode goal against the floor in nanoseconds, beside the lengths'
/// chain: a goal under it is out of reach of any decoder that reads each
/// length before it knows where the next field starts. (An encoder knows
/// every length before it writes: its goals are left out.)
fn report_chain(names: &[&str], ns: &[Vec<f64>], goals: &[(&str, f64, &str)]) {
    let Some(row) = names.iter().position(|n| *n == LENGTHS_ROW) else {
        return;
    };
    let chain = quantile(&ns[row], 0.5);
    let today = quantile(&ns[0], 0.5);
    let then = quantile(&ns[ns.len() - 1], 0.5);
    println!(
        "  the lengths' chain, {chain:.1} ns, beside each decode goal against the floor, in ns:"
    );
    let side = |goal: f64| {
        if goal < chain {
            "under the chain"
        } else {
            "above it"
        }
    };
    for &(what, goal, of) in goals {
        if of != names[0] || what.contains("encode") {
            continue;
        }
        let (a, b) = (goal * today, goal * then);
        println!(
            "    {what:<24} {a:>7.1} (today's floor: {}), {b:>7.1} (the goals' floor: {})",
            side(a),
            side(b)
        );
    }
}

/// The bench's cases: canonical JSON files in the folder --cases names
/// (benches/cases/, shared with the C++ and Python benches, so that their
/// figures compare).
const CASES: [(&str, &str); 2] = [
    ("EstimatedState", "estimated_state.json"),
    ("TrexPlan", "trex_plan.json"),
];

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
    let mut floor = || {
        copy.copy_from_slice(black_box(&bytes));
        black_box(crc16(&copy));
    };
    let mut dec = || {
        black_box(decode(black_box(&bytes)).expect("decodes"));
    };
    // For a profiler or `perf stat`: IMC_BENCH_PROFILE=TrexPlan:decode runs
    // that case's new-message decode alone, `secs` million times (so counted
    // events divide by the count; `:decode_into` is the reused one, `:walk` the
    // view's walk in one pass, `:parse_walk` parse + walk), and skips every
    // other row and case.
    if let Ok(only) = std::env::var("IMC_BENCH_PROFILE") {
        let Some(row) = only.strip_prefix(name).and_then(|r| r.strip_prefix(':')) else {
            return;
        };
        let mut reused = Packet::default();
        let mut parse_walk = walk(&bytes);
        for _ in 0..(secs * 1e6) as u64 {
            if row == "decode" {
                dec();
            } else if row == "walk" {
                black_box(one_pass_sum(black_box(&bytes)).expect("walks"));
            } else if row == "parse_walk" {
                if let Some(f) = parse_walk.as_mut() {
                    f();
                }
            } else {
                decode_into(black_box(&bytes), &mut reused).expect("decodes");
            }
        }
        return;
    }
    if name != "TrexPlan" && std::env::var_os("IMC_BENCH_WALK").is_some() {
        return;
    }
    // A stream decoded into one packet: its storage (lists, boxes) is reused.
    let mut reused = Packet::default();
    let mut dec_into = || {
        decode_into(black_box(&bytes), &mut reused).expect("decodes");
        black_box(&reused);
    };
    let mut buf = vec![0u8; n];
    let mut enc = || {
        black_box(encode_into(black_box(&packet), ByteOrder::Little, &mut buf).expect("encodes"));
    };
    let mut enc_vec = || {
        black_box(encode(black_box(&packet), ByteOrder::Little).expect("encodes"));
    };
    // The same packet big-endian (every number swapped).
    let big = encode(&packet, ByteOrder::Big).expect("encodes");
    let mut reused_big = Packet::default();
    let mut dec_into_big = || {
        decode_into(black_box(&big), &mut reused_big).expect("decodes");
        black_box(&reused_big);
    };
    let mut buf_big = vec![0u8; n];
    let mut enc_big = || {
        black_box(encode_into(black_box(&packet), ByteOrder::Big, &mut buf_big).expect("encodes"));
    };
    // The view: parse alone, and parse then to_owned (a new packet).
    let viewed = imc::view::parse(&bytes).expect("parses").to_owned();
    assert_eq!(
        viewed.to_json_text(),
        packet.to_json_text(),
        "the view agrees"
    );
    let mut view_parse = || {
        black_box(imc::view::parse(black_box(&bytes)).expect("parses"));
    };
    let mut view_owned = || {
        black_box(
            imc::view::parse(black_box(&bytes))
                .expect("parses")
                .to_owned(),
        );
    };
    let mut table_copy = vec![0u8; n];
    let mut table_floor = || {
        table_copy.copy_from_slice(black_box(&bytes));
        black_box(crc16_table(0, &table_copy));
    };
    let rounds = ((secs / BATCH_SECS) as usize).max(5);
    let now = clock();
    let mut names = vec![
        "floor (copy+CRC)",
        "decode",
        "decode_into (reused)",
        "encode_into",
        "encode (Vec)",
        "big-endian decode_into",
        "big-endian encode_into",
    ];
    let mut chain = || {
        black_box(lengths(black_box(&bytes)));
    };
    let trex_plan = name == "TrexPlan";
    if trex_plan {
        assert_eq!(
            lengths(&bytes).1,
            n - 2,
            "the lengths' walk ends at the footer"
        );
    }
    // For quick pairs while working on the walk: IMC_BENCH_WALK=1 measures
    // only the goals' floor, the walk in one pass and the lengths' chain, in
    // rounds of short batches (100 calls each, so that few are cut by another
    // process on a busy machine), and prints each figure's fastest tenth and
    // the walk's time against the others.
    if trex_plan && std::env::var_os("IMC_BENCH_WALK").is_some() {
        if let Some(mut one_pass) = walk_one_pass(&bytes) {
            let mut crc_alone = || {
                black_box(crc16(&black_box(&bytes)[..n - 2]));
            };
            // the CRC, then the lengths' chain, which does not wait for it: how
            // much of the one the processor runs beside the other
            let mut crc_chain = || {
                black_box(crc16(&black_box(&bytes)[..n - 2]));
                black_box(lengths(black_box(&bytes)));
            };
            let mut ns = [(); 5].map(|_| Vec::new());
            for _ in 0..(secs * 2000.0) as usize {
                ns[0].push(batch_ns(&mut table_floor, 100, &now));
                ns[1].push(batch_ns(&mut one_pass, 100, &now));
                ns[2].push(batch_ns(&mut chain, 100, &now));
                ns[3].push(batch_ns(&mut crc_alone, 100, &now));
                ns[4].push(batch_ns(&mut crc_chain, 100, &now));
            }
            let rounds = ns[0].len();
            let [floor_, walk_, chain_, crc_, both] = ns.map(|v| quantile(&v, 0.1));
            println!(
                "{name}, fastest tenth of {} rounds: {ONE_PASS_ROW} {walk_:.1} ns, the goals' floor {floor_:.1} ns ({:.3}x), the lengths' chain {chain_:.1} ns ({:.3}x); the packet's CRC alone {crc_:.1} ns, the CRC then the chain {both:.1} ns",
                rounds,
                walk_ / floor_,
                walk_ / chain_,
            );
        }
        return;
    }
    let ns = match (objects_alone(&packet), walk(&bytes), walk_one_pass(&bytes)) {
        (Some(mut objects), Some(mut view_walk), Some(mut one_pass)) if trex_plan => {
            names.extend([
                "new packet, no decode",
                "view: parse alone",
                "view: parse + walk",
                ONE_PASS_ROW,
            ]);
            interleaved!(
                rounds,
                now,
                floor,
                dec,
                dec_into,
                enc,
                enc_vec,
                dec_into_big,
                enc_big,
                objects,
                view_parse,
                view_walk,
                one_pass,
                view_owned,
                chain,
                table_floor
            )
        }
        _ => {
            names.push("view: parse alone");
            interleaved!(
                rounds,
                now,
                floor,
                dec,
                dec_into,
                enc,
                enc_vec,
                dec_into_big,
                enc_big,
                view_parse,
                view_owned,
                table_floor
            )
        }
    };
    names.push("view: parse + to_owned");
    if names.contains(&"view: parse + walk") {
        names.push(LENGTHS_ROW);
    }
    names.push("floor, table CRC (goals')");
    // Issue 32's goals: (row, at most this many times the time of row `of`).
    let goals: &[(&str, f64, &str)] = if name == "TrexPlan" {
        &[
            ("decode", 2.0, "floor (copy+CRC)"),
            ("decode_into (reused)", 1.5, "floor (copy+CRC)"),
            ("encode_into", 2.0, "floor (copy+CRC)"),
            ("big-endian decode_into", 2.0, "decode_into (reused)"),
            ("big-endian encode_into", 2.0, "encode_into"),
            ("view: parse + walk", 1.3, "floor (copy+CRC)"),
            (ONE_PASS_ROW, 1.3, "floor (copy+CRC)"),
            ("view: parse + to_owned", 2.0, "floor (copy+CRC)"),
        ]
    } else {
        &[
            ("decode", 1.3, "floor (copy+CRC)"),
            ("big-endian decode_into", 1.3, "decode_into (reused)"),
            ("big-endian encode_into", 1.3, "encode_into"),
        ]
    };
    let row = |what: &str| names.iter().position(|n| *n == what).unwrap_or(0);
    println!("{name}: {n} bytes; {rounds} rounds");
    for (i, (what, series)) in names.iter().zip(&ns).enumerate() {
        let (ratio, low, high) = ratio_of(series, &ns[0]);
        let median = quantile(series, 0.5);
        print!(
            "{name:<15} {what:<22} {median:>9.1} ns  {:>12.0} /s  {:>8.1} MB/s  {ratio:>5.2}x floor (middle half {low:.2}-{high:.2})",
            1e9 / median,
            n as f64 * 1e3 / median,
        );
        if let Some(&(_, goal, of)) = goals.iter().find(|g| row(g.0) == i) {
            let of = row(of);
            let (ratio, low, high) = ratio_of(series, &ns[of]);
            let verdict = if ratio <= goal { "met" } else { "MISSED" };
            if of == 0 {
                let (table, _, _) = ratio_of(series, &ns[ns.len() - 1]);
                let then = if table <= goal { "met" } else { "MISSED" };
                print!("  goal {goal:.2}x floor: {verdict}; {table:.2}x the goals' floor: {then}");
            } else {
                print!(
                    "  {ratio:.2}x of \"{}\" (middle half {low:.2}-{high:.2}), goal {goal:.2}x: {verdict}",
                    names[of]
                );
            }
        }
        println!();
    }
    report_chain(&names, &ns, goals);
}

/// The median over the rounds of `a`'s time over `b`'s, and the middle half's spread.
fn ratio_of(a: &[f64], b: &[f64]) -> (f64, f64, f64) {
    let ratio: Vec<f64> = a.iter().zip(b).map(|(x, y)| x / y).collect();
    (
        quantile(&ratio, 0.5),
        quantile(&ratio, 0.25),
        quantile(&ratio, 0.75),
    )
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let value = |flag: &str| {
        let i = args.iter().position(|a| a == flag)?;
        args.get(i + 1).cloned()
    };
    let secs = value("--seconds")
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    let Some(cases) = value("--cases") else {
        eprintln!("usage: imc-bench --cases DIR [--seconds S]");
        std::process::exit(2);
    };
    println!(
        "imc {} ({} messages, spec MD5 {}); size_of Message {} bytes, Packet {} bytes",
        imc::SPEC_VERSION,
        imc::MESSAGE_COUNT,
        imc::SPEC_MD5,
        std::mem::size_of::<imc::Message>(),
        std::mem::size_of::<Packet>()
    );
    for (name, file) in CASES {
        let path = std::path::Path::new(&cases).join(file);
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        let message = serde_json::from_str(&text)
            .unwrap_or_else(|e| panic!("{} is not JSON: {e}", path.display()));
        case(name, message, secs);
    }
    if std::env::var_os("IMC_BENCH_PROFILE").is_some()
        || std::env::var_os("IMC_BENCH_WALK").is_some()
    {
        return;
    }
    // The CRC-16 at 128 B, 1 KiB, 64 KiB and 1 MiB: crc16 (the method it picks
    // by length and CPU) beside the table method alone, in the same rounds.
    // Goals: at least 15 GB/s from 1 KiB on; at 128 B, no slower than the table.
    let data: Vec<u8> = (0..1 << 20)
        .map(|i: u32| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    println!("CRC-16/ARC (check value 0x{:04X})", crc16(b"123456789"));
    for n in [128, 1024, 64 * 1024, 1 << 20] {
        let bytes = &data[..n];
        let mut fast = || {
            black_box(crc16(black_box(bytes)));
        };
        let mut table = || {
            black_box(crc16_table(0, black_box(bytes)));
        };
        let now = clock();
        let ns = interleaved!(
            ((secs / 2.0 / BATCH_SECS) as usize).max(5),
            now,
            fast,
            table
        );
        let (ratio, low, high) = ratio_of(&ns[0], &ns[1]);
        let gbs = n as f64 / quantile(&ns[0], 0.5);
        print!(
            "  {n:>8} B: {gbs:>6.2} GB/s (table method {:>5.2} GB/s; {ratio:.2}x its time, middle half {low:.2}-{high:.2})",
            n as f64 / quantile(&ns[1], 0.5)
        );
        if n >= 1024 {
            println!(
                "  goal 15 GB/s: {}",
                if gbs >= 15.0 { "met" } else { "MISSED" }
            );
        } else {
            println!(
                "  goal no slower than the table: {}",
                if ratio <= 1.0 { "met" } else { "MISSED" }
            );
        }
    }
}
