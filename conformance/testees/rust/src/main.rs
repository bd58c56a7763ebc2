//! imc-testee: one JSON request per line on stdin, one JSON reply per line on
//! stdout (see ../shared/ARCHITECTURE.md). A malformed request gets a
//! `bad_value` reply; nothing a request holds can stop the testee.

use std::io::{self, BufRead, Read, Write};

use imc::framer::{Event, Framer};
use imc::json::{from_hex, to_hex, Value};
use imc::{decode_with, encode, encode_into, ByteOrder, DecodeOptions, Error, ErrorKind, Packet};
use serde_json::json;

/// `describe_rows()`: every message type's constants (written by
/// conformance/backends/rust.py for the crate the testee is built with; the copy
/// here is for generated/rust).
mod describe_table;

/// Longer request lines are refused (a 65535-byte packet needs ~131 KB of hex).
const MAX_LINE: usize = 1 << 22;

fn error(kind: &str, detail: &str) -> Value {
    json!({"ok": false, "error": kind, "detail": detail})
}

fn failed(e: &Error) -> Value {
    error(e.kind().as_str(), e.detail())
}

/// The events of `imc::framer::Framer` for the stream `hex`, fed `chunk`
/// bytes at a time (all at once without `chunk`).
fn frame(req: &serde_json::Map<String, Value>) -> Value {
    let Some(text) = req.get("hex").and_then(Value::as_str) else {
        return error("bad_value", "frame needs 'hex' (string)");
    };
    let chunk = match req.get("chunk") {
        None => None,
        Some(v) => match v.as_u64() {
            Some(n) if n > 0 => Some(usize::try_from(n).unwrap_or(usize::MAX)),
            _ => return error("bad_value", "'chunk' must be an integer > 0"),
        },
    };
    let bytes = match from_hex(text) {
        Ok(b) => b,
        Err(e) => return failed(&e),
    };
    let mut framer = Framer::new();
    let mut found = Vec::new();
    for part in bytes.chunks(chunk.unwrap_or(bytes.len()).max(1)) {
        framer.feed(part, &mut found);
    }
    framer.finish(&mut found);
    let events: Vec<Value> = found
        .iter()
        .map(|e| match e {
            Event::Packet { offset, data } => json!({
                "offset": offset, "length": data.len(), "kind": "packet", "hex": to_hex(data),
            }),
            Event::Skipped {
                offset,
                length,
                reason,
            } => json!({
                "offset": offset, "length": length, "kind": "skipped", "reason": reason.as_str(),
            }),
        })
        .collect();
    json!({"ok": true, "events": events})
}

/// The packet read through `imc::view::parse`: the same reply as decode's (the
/// message made by `to_owned()`), or, when the view and the decoder disagree
/// (error kind, fields read in place, the owning message, its bytes
/// re-encoded), a bad_value reply that says so.
fn view(req: &serde_json::Map<String, Value>) -> Value {
    let Some(text) = req.get("hex").and_then(Value::as_str) else {
        return error("bad_value", "view needs 'hex' (string)");
    };
    let strict = match req.get("strict") {
        None => false,
        Some(Value::Bool(b)) => *b,
        Some(_) => return error("bad_value", "'strict' must be a boolean"),
    };
    let bytes = match from_hex(text) {
        Ok(b) => b,
        Err(e) => return failed(&e),
    };
    let opts = DecodeOptions {
        strict,
        ..DecodeOptions::default()
    };
    let decoded = decode_with(&bytes, &opts);
    let packet = match (imc::view::parse_with(&bytes, &opts), &decoded) {
        (Ok(v), Ok(_)) => v,
        (Err(e), Err(d)) if e.kind() == d.kind() => return failed(&e),
        _ => return error("bad_value", "testee: the view and the decoder disagree"),
    };
    let Ok(decoded) = decoded else {
        return error("bad_value", "testee: unreachable");
    };
    if packet.message != decoded.message {
        return error(
            "bad_value",
            "testee: the view's fields differ from decode's",
        );
    }
    let owned = packet.to_owned();
    // as text: a NaN (a timestamp may be one) is not equal to itself
    if owned.to_json_text() != decoded.to_json_text() {
        return error("bad_value", "testee: to_owned() differs from decode");
    }
    let order = if packet.big_endian {
        ByteOrder::Big
    } else {
        ByteOrder::Little
    };
    let size =
        imc::HEADER_SIZE + packet.message.bytes().len() + packet.extra.len() + imc::FOOTER_SIZE;
    match encode(&owned, order) {
        Ok(again) if bytes.get(..size) == Some(&again[..]) => {}
        _ => return error("bad_value", "testee: to_owned() re-encodes to other bytes"),
    }
    json!({"ok": true, "message": owned.to_json(), "json": owned.to_json_text()})
}

/// The encode reply: the bytes of `encode`, once `encode_into` is seen to give
/// the same (so every corpus vector checks both): the same bytes into a buffer
/// of exactly their size and into one of 65536 bytes, where no byte past the
/// packet's end plus 30 is written (its docs), or the same error kind.
fn encoded(packet: &Packet, order: ByteOrder) -> Value {
    const FILL: u8 = 0xA5;
    let mut buf = vec![FILL; imc::MAX_PACKET_SIZE + 1];
    match (encode(packet, order), encode_into(packet, order, &mut buf)) {
        (Ok(b), Ok(n)) => {
            let untouched = buf.get(n + 30..).unwrap_or(&[]).iter().all(|&x| x == FILL);
            let mut exact = vec![0u8; b.len()];
            let exactly = encode_into(packet, order, &mut exact) == Ok(b.len()) && exact == b;
            if buf[..n] != b[..] || !untouched || !exactly {
                return error(
                    "bad_value",
                    "testee: encode_into writes other bytes than encode",
                );
            }
            json!({"ok": true, "hex": to_hex(&b)})
        }
        (Err(e), Err(f)) if e.kind() == f.kind() => failed(&e),
        _ => error("bad_value", "testee: encode_into and encode disagree"),
    }
}

fn handle(line: &[u8]) -> Value {
    if line.len() > MAX_LINE {
        return error("bad_value", "request line too long");
    }
    let req: Value = match serde_json::from_slice(line) {
        Ok(v) => v,
        // serde_json stops at 128 levels; only inline messages nest in a
        // canonical message, so a deeper request is one nested too deep.
        Err(e) if e.to_string().contains("recursion limit") => {
            return error("too_deep", "nested too deep")
        }
        Err(e) => return error("bad_value", &format!("not a JSON request: {e}")),
    };
    let Some(req) = req.as_object() else {
        return error("bad_value", "a request must be a JSON object");
    };
    match req.get("op").and_then(Value::as_str) {
        Some("info") => json!({
            "ok": true,
            "backend": "rust",
            "spec_md5": imc::SPEC_MD5,
            "messages": imc::MESSAGE_COUNT,
        }),
        Some("describe") => describe(),
        Some("decode") => {
            let Some(text) = req.get("hex").and_then(Value::as_str) else {
                return error("bad_value", "decode needs 'hex' (string)");
            };
            let strict = match req.get("strict") {
                None => false,
                Some(Value::Bool(b)) => *b,
                Some(_) => return error("bad_value", "'strict' must be a boolean"),
            };
            let bytes = match from_hex(text) {
                Ok(b) => b,
                Err(e) => return failed(&e),
            };
            let opts = DecodeOptions {
                strict,
                ..DecodeOptions::default()
            };
            match decode_with(&bytes, &opts) {
                Ok(p) => json!({"ok": true, "message": p.to_json(), "json": p.to_json_text()}),
                Err(e) => failed(&e),
            }
        }
        Some("view") => view(req),
        Some("encode") => {
            let order = match req.get("byte_order").map(|v| v.as_str()) {
                None | Some(Some("little")) => ByteOrder::Little,
                Some(Some("big")) => ByteOrder::Big,
                Some(_) => return error("bad_value", "'byte_order' must be 'little' or 'big'"),
            };
            let Some(message) = req.get("message") else {
                return error("bad_value", "encode needs 'message'");
            };
            match Packet::from_json(message) {
                Ok(p) => encoded(&p, order),
                Err(e) => failed(&e),
            }
        }
        Some("frame") => frame(req),
        _ => error(ErrorKind::BadValue.as_str(), "unknown op"),
    }
}

/// The describe reply, from each message type's own constants. The generated
/// crate has no constants for the minimum size, the flags or deprecation: those
/// keys are left out.
fn describe() -> Value {
    let messages: Vec<Value> = describe_table::describe_rows()
        .into_iter()
        .map(|row| {
            let print = imc::WIRE_FINGERPRINTS
                .iter()
                .find(|(i, _)| *i == row.id)
                .map(|(_, f)| *f);
            json!({
                "id": row.id,
                "abbrev": row.abbrev,
                "fixed_size": row.fixed_size,
                "min_size": row.min_size,
                "flags": row.flags,
                "deprecated": row.deprecated,
                "fingerprint": print,
            })
        })
        .collect();
    json!({"ok": true, "messages": messages})
}

fn main() -> io::Result<()> {
    let stdin = io::stdin();
    let mut input = stdin.lock();
    let stdout = io::stdout();
    let mut out = io::BufWriter::new(stdout.lock());
    let mut line = Vec::new();
    loop {
        line.clear();
        // Read at most MAX_LINE + 1 bytes of a line; skip the rest of a longer one.
        let n = (&mut input)
            .take(MAX_LINE as u64 + 1)
            .read_until(b'\n', &mut line)?;
        if n == 0 {
            return Ok(());
        }
        if line.len() > MAX_LINE && line.last() != Some(&b'\n') {
            let mut rest = Vec::new();
            loop {
                rest.clear();
                let m = (&mut input)
                    .take(MAX_LINE as u64)
                    .read_until(b'\n', &mut rest)?;
                if m == 0 || rest.last() == Some(&b'\n') {
                    break;
                }
            }
        }
        let trimmed = line.trim_ascii();
        let reply = std::panic::catch_unwind(|| handle(trimmed))
            .unwrap_or_else(|_| error("internal", "the testee panicked (a bug)"));
        serde_json::to_writer(&mut out, &reply)?;
        out.write_all(b"\n")?;
        out.flush()?;
    }
}
