//! Canonical JSON (feature `serde`): the representation every imcgen backend
//! shares, through `serde_json`. Integers are JSON integers; floats are JSON
//! numbers of the exact value of their width, or "NaN", "Infinity",
//! "-Infinity"; rawdata is lowercase hex; plaintext is its bytes read as
//! Latin-1. Missing keys take defaults; unknown keys are `bad_value`.

use alloc::borrow::ToOwned;
use alloc::boxed::Box;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

pub use serde_json::{Map as JsonMap, Value};

use crate::error::{Error, ErrorKind};
use crate::packet::{Header, MessageType, Packet, DEFAULT_MAX_DEPTH};
use crate::text::Text;
use crate::Message;

/// A JSON object.
pub type Map = JsonMap<String, Value>;

fn bad(detail: impl Into<alloc::borrow::Cow<'static, str>>) -> Error {
    Error::new(ErrorKind::BadValue, detail)
}

/// An integer of type `T` from a JSON integer.
#[inline(never)]
pub fn int<T: TryFrom<i64> + TryFrom<u64>>(v: &Value) -> Result<T, Error> {
    let range = || {
        Error::new(
            ErrorKind::OutOfRange,
            format!("{v} is outside the field's type"),
        )
    };
    if let Some(u) = v.as_u64() {
        T::try_from(u).map_err(|_| range())
    } else if let Some(i) = v.as_i64() {
        T::try_from(i).map_err(|_| range())
    } else if v.as_f64().is_some_and(|x| !(-9.2e18..9.2e18).contains(&x)) {
        // serde_json reads an integer past 64 bits as a float: out of every range
        // (a float of that size is a whole number; no `fract` in no_std's core)
        Err(range())
    } else {
        Err(bad(format!("{v} is not an integer")))
    }
}

fn float(v: &Value) -> Result<f64, Error> {
    match v {
        Value::Number(n) => n.as_f64().ok_or_else(|| bad("not a number")),
        Value::String(s) => match s.as_str() {
            "NaN" => Ok(f64::NAN),
            "Infinity" => Ok(f64::INFINITY),
            "-Infinity" => Ok(f64::NEG_INFINITY),
            _ => Err(bad(format!("{s:?} is not a number"))),
        },
        _ => Err(bad(format!("{v} is not a number"))),
    }
}

/// An fp64 from a JSON number or one of "NaN", "Infinity", "-Infinity".
#[inline(never)]
pub fn fp64(v: &Value) -> Result<f64, Error> {
    float(v)
}

/// An fp32 from a JSON number or one of "NaN", "Infinity", "-Infinity".
#[inline(never)]
pub fn fp32(v: &Value) -> Result<f32, Error> {
    let x = float(v)?;
    #[allow(clippy::cast_possible_truncation)]
    let y = x as f32;
    if x.is_finite() && !y.is_finite() {
        return Err(Error::new(
            ErrorKind::OutOfRange,
            format!("{v} is outside fp32"),
        ));
    }
    Ok(y)
}

/// The JSON of an fp64.
#[inline(never)]
pub fn from_fp64(x: f64) -> Value {
    if x.is_nan() {
        Value::String("NaN".to_owned())
    } else if x.is_infinite() {
        Value::String(if x > 0.0 { "Infinity" } else { "-Infinity" }.to_owned())
    } else {
        Value::from(x)
    }
}

/// The JSON of an fp32: the exact value widened to fp64, so it reads back
/// to the same fp32.
#[inline(never)]
pub fn from_fp32(x: f32) -> Value {
    from_fp64(f64::from(x))
}

/// The JSON of an integer.
pub fn from_int(x: impl Into<Value>) -> Value {
    x.into()
}

const HEX: &[u8; 16] = b"0123456789abcdef";

/// Lowercase hex of bytes.
pub fn to_hex(b: &[u8]) -> String {
    let mut s = String::with_capacity(b.len() * 2);
    for &x in b {
        s.push(char::from(HEX[usize::from(x >> 4)]));
        s.push(char::from(HEX[usize::from(x & 15)]));
    }
    s
}

/// Bytes from hex (either case).
pub fn from_hex(s: &str) -> Result<Vec<u8>, Error> {
    fn nibble(c: u8) -> Option<u8> {
        match c {
            b'0'..=b'9' => Some(c - b'0'),
            b'a'..=b'f' => Some(c - b'a' + 10),
            b'A'..=b'F' => Some(c - b'A' + 10),
            _ => None,
        }
    }
    let b = s.as_bytes();
    if !b.len().is_multiple_of(2) {
        return Err(bad("hex of odd length"));
    }
    b.chunks_exact(2)
        .map(|p| match (nibble(p[0]), nibble(p[1])) {
            (Some(h), Some(l)) => Ok(h << 4 | l),
            _ => Err(bad("not a hex string")),
        })
        .collect()
}

/// rawdata from a hex string.
#[inline(never)]
pub fn rawdata(v: &Value) -> Result<Vec<u8>, Error> {
    match v {
        Value::String(s) => from_hex(s),
        _ => Err(bad(format!("{v} is not a hex string"))),
    }
}

/// The JSON of rawdata.
#[inline(never)]
pub fn from_rawdata(b: &[u8]) -> Value {
    Value::String(to_hex(b))
}

/// plaintext from a string of code points U+0000..U+00FF (one byte each).
#[inline(never)]
pub fn plaintext(v: &Value) -> Result<Text, Error> {
    match v {
        Value::String(s) => s
            .chars()
            .map(|c| u8::try_from(c).map_err(|_| bad(format!("{c:?} is not a Latin-1 character"))))
            .collect::<Result<Vec<u8>, Error>>()
            .map(Text::from),
        _ => Err(bad(format!("{v} is not a string"))),
    }
}

/// The JSON of plaintext.
#[inline(never)]
pub fn from_plaintext(t: &Text) -> Value {
    Value::String(t.to_latin1())
}

fn object(v: &Value) -> Result<&Map, Error> {
    v.as_object()
        .ok_or_else(|| bad(format!("{v} is not an object")))
}

fn check_depth(depth: usize) -> Result<(), Error> {
    crate::codec::check_depth(depth, DEFAULT_MAX_DEPTH)
}

/// The abbrev and fields of `{"abbrev":..,"fields":{..}}`.
fn parts(v: &Value) -> Result<(&str, Option<&Map>), Error> {
    let o = object(v)?;
    let mut abbrev = None;
    let mut fields = None;
    for (k, x) in o {
        match k.as_str() {
            "abbrev" => abbrev = Some(x.as_str().ok_or_else(|| bad("abbrev is not a string"))?),
            "fields" => fields = Some(object(x)?),
            _ => return Err(bad(format!("unknown key {k:?} in an inline message"))),
        }
    }
    let abbrev = abbrev.ok_or_else(|| bad("an inline message without abbrev"))?;
    Ok((abbrev, fields))
}

/// An inline message `{"abbrev":..,"fields":{..}}` as a Message, at `depth`.
fn inline_message(v: &Value, depth: usize) -> Result<Message, Error> {
    let (abbrev, fields) = parts(v)?;
    let empty = Map::new();
    match Message::from_json_fields_at(abbrev, fields.unwrap_or(&empty), depth)? {
        Some(m) => Ok(m),
        None => Err(Error::new(
            ErrorKind::BadInline,
            format!("{abbrev:?} is not a message of this spec"),
        )),
    }
}

fn allows(allowed: Option<&[u16]>, id: u16) -> Result<(), Error> {
    if allowed.is_none_or(|ids| ids.contains(&id)) {
        Ok(())
    } else {
        Err(Error::new(
            ErrorKind::BadInline,
            "an inline message of a type the field does not allow",
        ))
    }
}

fn one<T: MessageType>(v: &Value, depth: usize) -> Result<T, Error> {
    check_depth(depth + 1)?;
    let (abbrev, fields) = parts(v)?;
    if abbrev != T::ABBREV {
        return Err(Error::new(
            ErrorKind::BadInline,
            format!("the field holds only {}, not {abbrev:?}", T::ABBREV),
        ));
    }
    T::from_json_fields(fields.unwrap_or(&Map::new()), depth + 1)
}

/// An inline message of one type (or null).
#[inline(never)]
pub fn inline<T: MessageType>(v: &Value, depth: usize) -> Result<Option<Box<T>>, Error> {
    if v.is_null() {
        return Ok(None);
    }
    one(v, depth).map(|m| Some(Box::new(m)))
}

/// An inline message of a group or of any type (or null).
#[inline(never)]
pub fn inline_any(
    v: &Value,
    allowed: Option<&[u16]>,
    depth: usize,
) -> Result<Option<Box<Message>>, Error> {
    if v.is_null() {
        return Ok(None);
    }
    check_depth(depth + 1)?;
    let m = inline_message(v, depth + 1)?;
    allows(allowed, m.id())?;
    Ok(Some(Box::new(m)))
}

fn array(v: &Value) -> Result<&Vec<Value>, Error> {
    v.as_array()
        .ok_or_else(|| bad(format!("{v} is not an array")))
}

/// A message-list of one type; `null` is a null element.
#[inline(never)]
pub fn list<T: MessageType>(v: &Value, depth: usize) -> Result<Vec<Option<T>>, Error> {
    array(v)?
        .iter()
        .map(|x| {
            if x.is_null() {
                Ok(None)
            } else {
                one(x, depth).map(Some)
            }
        })
        .collect()
}

/// A message-list of a group or of any type; `null` is a null element.
#[inline(never)]
pub fn list_any(
    v: &Value,
    allowed: Option<&[u16]>,
    depth: usize,
) -> Result<Vec<Option<Message>>, Error> {
    array(v)?
        .iter()
        .map(|x| {
            if x.is_null() {
                return Ok(None);
            }
            check_depth(depth + 1)?;
            let m = inline_message(x, depth + 1)?;
            allows(allowed, m.id())?;
            Ok(Some(m))
        })
        .collect()
}

/// The JSON of an inline message of one type.
#[inline(never)]
pub fn from_inline<T: MessageType>(v: &Option<Box<T>>) -> Value {
    match v {
        None => Value::Null,
        Some(m) => inline_json(T::ABBREV, m.to_json_fields()),
    }
}

/// The JSON of an inline message of a group or any type.
#[inline(never)]
pub fn from_inline_any(v: &Option<Box<Message>>) -> Value {
    match v {
        None => Value::Null,
        Some(m) => m.to_json(),
    }
}

/// The JSON of a message-list of one type.
#[inline(never)]
pub fn from_list<T: MessageType>(v: &[Option<T>]) -> Value {
    Value::Array(
        v.iter()
            .map(|e| match e {
                None => Value::Null,
                Some(m) => inline_json(T::ABBREV, m.to_json_fields()),
            })
            .collect(),
    )
}

/// The JSON of a message-list of a group or any type.
#[inline(never)]
pub fn from_list_any(v: &[Option<Message>]) -> Value {
    Value::Array(
        v.iter()
            .map(|e| e.as_ref().map_or(Value::Null, Message::to_json))
            .collect(),
    )
}

fn inline_json(abbrev: &str, fields: Map) -> Value {
    let mut o = Map::new();
    o.insert("abbrev".to_owned(), Value::String(abbrev.to_owned()));
    o.insert("fields".to_owned(), Value::Object(fields));
    Value::Object(o)
}

/// Insert `key: v` into a fields object (out of line: every message's
/// `to_json_fields` calls it once per field).
#[inline(never)]
pub fn put(o: &mut Map, key: &str, v: Value) {
    o.insert(key.to_owned(), v);
}

/// Insert `key:` the JSON of an integer (of an enumeration, of a bitfield's bits).
#[inline(never)]
pub fn put_int(o: &mut Map, key: &str, x: impl Into<Value>) {
    put(o, key, x.into());
}

/// Insert `key:` the JSON of an fp32.
#[inline(never)]
pub fn put_fp32(o: &mut Map, key: &str, x: f32) {
    put(o, key, from_fp32(x));
}

/// Insert `key:` the JSON of an fp64.
#[inline(never)]
pub fn put_fp64(o: &mut Map, key: &str, x: f64) {
    put(o, key, from_fp64(x));
}

/// Insert `key:` the JSON of plaintext.
#[inline(never)]
pub fn put_plaintext(o: &mut Map, key: &str, t: &Text) {
    put(o, key, from_plaintext(t));
}

/// Insert `key:` the JSON of rawdata.
#[inline(never)]
pub fn put_rawdata(o: &mut Map, key: &str, b: &[u8]) {
    put(o, key, from_rawdata(b));
}

// The setters: a field from its JSON value. Each message's `from_json_fields`
// calls one per field, in a match on the field's index whose every arm is one
// such call (no `?` of its own to compile).

/// Set an integer field (or an enumeration's value) from a JSON integer.
#[inline(never)]
pub fn set_int<T: TryFrom<i64> + TryFrom<u64>>(x: &mut T, v: &Value) -> Result<(), Error> {
    *x = int(v)?;
    Ok(())
}

/// Set a bitfield from a JSON integer, unknown bits kept.
#[inline(never)]
pub fn set_bits<F: bitflags::Flags>(x: &mut F, v: &Value) -> Result<(), Error>
where
    F::Bits: TryFrom<i64> + TryFrom<u64>,
{
    *x = F::from_bits_retain(int(v)?);
    Ok(())
}

/// Set an fp32 field.
#[inline(never)]
pub fn set_fp32(x: &mut f32, v: &Value) -> Result<(), Error> {
    *x = fp32(v)?;
    Ok(())
}

/// Set an fp64 field.
#[inline(never)]
pub fn set_fp64(x: &mut f64, v: &Value) -> Result<(), Error> {
    *x = fp64(v)?;
    Ok(())
}

/// Set a plaintext field.
#[inline(never)]
pub fn set_plaintext(x: &mut Text, v: &Value) -> Result<(), Error> {
    *x = plaintext(v)?;
    Ok(())
}

/// Set a rawdata field.
#[inline(never)]
pub fn set_rawdata(x: &mut Vec<u8>, v: &Value) -> Result<(), Error> {
    *x = rawdata(v)?;
    Ok(())
}

/// Set an inline message field of one type.
#[inline(never)]
pub fn set_inline<T: MessageType>(
    x: &mut Option<Box<T>>,
    v: &Value,
    depth: usize,
) -> Result<(), Error> {
    *x = inline(v, depth)?;
    Ok(())
}

/// Set an inline message field of a group (`allowed`) or of any type.
#[inline(never)]
pub fn set_inline_any(
    x: &mut Option<Box<Message>>,
    v: &Value,
    allowed: Option<&[u16]>,
    depth: usize,
) -> Result<(), Error> {
    *x = inline_any(v, allowed, depth)?;
    Ok(())
}

/// Set a message-list field of one type.
#[inline(never)]
pub fn set_list<T: MessageType>(
    x: &mut Vec<Option<T>>,
    v: &Value,
    depth: usize,
) -> Result<(), Error> {
    *x = list(v, depth)?;
    Ok(())
}

/// Set a message-list field of a group (`allowed`) or of any type.
#[inline(never)]
pub fn set_list_any(
    x: &mut Vec<Option<Message>>,
    v: &Value,
    allowed: Option<&[u16]>,
    depth: usize,
) -> Result<(), Error> {
    *x = list_any(v, allowed, depth)?;
    Ok(())
}

/// The error for a key a message does not have.
#[inline(never)]
pub fn unknown_field(abbrev: &str, key: &str) -> Error {
    bad(format!("{abbrev} has no field {key:?}"))
}

/// Call `set` with each member of `fields` in the map's order, given the
/// index of its key in `names` (a message's `FIELD_NAMES`); a key not there
/// is an error. Not generic, so each message's `from_json_fields` holds only
/// a match on the index: the map's iteration and the key comparisons are
/// compiled once here instead of once per message.
#[inline(never)]
pub fn each_field(
    fields: &Map,
    abbrev: &str,
    names: &[&str],
    set: &mut dyn FnMut(usize, &Value) -> Result<(), Error>,
) -> Result<(), Error> {
    for (key, v) in fields {
        match names.iter().position(|n| *n == key) {
            Some(i) => set(i, v)?,
            None => return Err(unknown_field(abbrev, key)),
        }
    }
    Ok(())
}

impl Message {
    /// `{"abbrev":..,"fields":{..}}`, the canonical JSON of an inline message.
    pub fn to_json(&self) -> Value {
        inline_json(self.abbrev(), self.to_json_fields())
    }

    /// A message from `{"abbrev":..,"fields":{..}}`.
    pub fn from_json(v: &Value) -> Result<Self, Error> {
        inline_message(v, 1)
    }
}

impl Packet {
    /// The canonical JSON of the packet.
    pub fn to_json(&self) -> Value {
        let h = &self.header;
        let mut o = Map::new();
        o.insert(
            "abbrev".to_owned(),
            Value::String(self.message.abbrev().to_owned()),
        );
        o.insert("timestamp".to_owned(), from_fp64(h.timestamp));
        o.insert("src".to_owned(), Value::from(h.src));
        o.insert("src_ent".to_owned(), Value::from(h.src_ent));
        o.insert("dst".to_owned(), Value::from(h.dst));
        o.insert("dst_ent".to_owned(), Value::from(h.dst_ent));
        o.insert(
            "fields".to_owned(),
            Value::Object(self.message.to_json_fields()),
        );
        if !self.extra.is_empty() {
            o.insert("extra".to_owned(), Value::String(to_hex(&self.extra)));
        }
        Value::Object(o)
    }

    /// A packet from its canonical JSON. Missing header values take DUNE's
    /// defaults; an unknown abbrev is `unknown_message`.
    pub fn from_json(v: &Value) -> Result<Self, Error> {
        let o = object(v)?;
        let mut header = Header::default();
        let mut abbrev = None;
        let mut fields = None;
        let mut extra = Vec::new();
        for (k, x) in o {
            match k.as_str() {
                "abbrev" => abbrev = Some(x.as_str().ok_or_else(|| bad("abbrev is not a string"))?),
                "timestamp" => header.timestamp = fp64(x)?,
                "src" => header.src = int(x)?,
                "src_ent" => header.src_ent = int(x)?,
                "dst" => header.dst = int(x)?,
                "dst_ent" => header.dst_ent = int(x)?,
                "fields" => fields = Some(object(x)?),
                "extra" => extra = rawdata(x)?,
                _ => return Err(bad(format!("unknown key {k:?} in a message"))),
            }
        }
        let abbrev = abbrev.ok_or_else(|| bad("a message without abbrev"))?;
        let empty = Map::new();
        let Some(message) = Message::from_json_fields_at(abbrev, fields.unwrap_or(&empty), 1)?
        else {
            return Err(Error::new(
                ErrorKind::UnknownMessage,
                format!("{abbrev:?} is not a message of this spec"),
            ));
        };
        Ok(Self {
            header,
            message,
            extra,
        })
    }
}

impl Packet {
    /// The canonical JSON text of the packet: the one text every imcgen backend
    /// writes for it (see [`text`]).
    pub fn to_json_text(&self) -> String {
        text(&self.to_json())
    }
}

impl Message {
    /// The canonical JSON text of `{"abbrev":..,"fields":{..}}` (see [`text`]).
    pub fn to_json_text(&self) -> String {
        text(&self.to_json())
    }
}

/// The keys of a message object in the order of the canonical text.
const MESSAGE_KEYS: [&str; 8] = [
    "abbrev",
    "timestamp",
    "src",
    "src_ent",
    "dst",
    "dst_ent",
    "fields",
    "extra",
];

/// The canonical JSON text of a value of canonical JSON, byte for byte what every
/// imcgen backend writes: compact; a message's keys in the order abbrev,
/// timestamp, src, src_ent, dst, dst_ent, fields (in spec order), extra; integers
/// in decimal; floats as Python's `repr` writes them (the shortest digits that read
/// back to the same fp64, positional for decimal exponents -4 to 15, else
/// `d.ddde+XX`, always with a `.` or an exponent); every code point outside
/// U+0020..U+007E escaped (`\n`, `\"`, ..., else `\u00xx`).
pub fn text(v: &Value) -> String {
    let mut out = String::new();
    write_value(&mut out, v);
    out
}

fn write_value(out: &mut String, v: &Value) {
    match v {
        Value::Null => out.push_str("null"),
        Value::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Value::Number(n) => {
            if let Some(u) = n.as_u64() {
                out.push_str(&format!("{u}"));
            } else if let Some(i) = n.as_i64() {
                out.push_str(&format!("{i}"));
            } else {
                write_float(out, n.as_f64().unwrap_or(f64::NAN));
            }
        }
        Value::String(s) => write_string(out, s),
        Value::Array(a) => {
            out.push('[');
            for (i, x) in a.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_value(out, x);
            }
            out.push(']');
        }
        Value::Object(o) => match o.get("abbrev").and_then(Value::as_str) {
            Some(abbrev) => write_message(out, abbrev, o),
            None => write_object(out, o.iter().map(|(k, x)| (k.as_str(), x))),
        },
    }
}

fn write_object<'a>(out: &mut String, items: impl Iterator<Item = (&'a str, &'a Value)>) {
    out.push('{');
    for (i, (k, x)) in items.enumerate() {
        if i > 0 {
            out.push(',');
        }
        write_string(out, k);
        out.push(':');
        write_value(out, x);
    }
    out.push('}');
}

/// A message object: its keys in the canonical order, its fields in spec order
/// (keys the message does not have, in a value not made by this crate, after them).
fn write_message(out: &mut String, abbrev: &str, o: &Map) {
    let names = Message::default_for_abbrev(abbrev).map_or(&[][..], |m| m.field_names());
    let fields = o.get("fields").and_then(Value::as_object);
    let known = MESSAGE_KEYS.iter().filter_map(|k| o.get_key_value(*k));
    let others = o
        .iter()
        .filter(|(k, _)| !MESSAGE_KEYS.contains(&k.as_str()));
    let ordered = known.chain(others).map(|(k, x)| (k.as_str(), x));
    out.push('{');
    for (i, (k, x)) in ordered.enumerate() {
        if i > 0 {
            out.push(',');
        }
        write_string(out, k);
        out.push(':');
        match (k, fields) {
            ("fields", Some(f)) => write_object(
                out,
                names
                    .iter()
                    .filter_map(|n| f.get_key_value(*n))
                    .chain(f.iter().filter(|(n, _)| !names.contains(&n.as_str())))
                    .map(|(n, y)| (n.as_str(), y)),
            ),
            _ => write_value(out, x),
        }
    }
    out.push('}');
}

fn write_string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '\u{8}' => out.push_str("\\b"),
            '\u{c}' => out.push_str("\\f"),
            ' '..='~' => out.push(c),
            _ => {
                let mut units = [0u16; 2];
                for u in c.encode_utf16(&mut units) {
                    out.push_str(&format!("\\u{u:04x}"));
                }
            }
        }
    }
    out.push('"');
}

/// A finite float as Python's `repr` writes it, from the shortest digits that
/// read back to it; NaN and the infinities as strings.
fn write_float(out: &mut String, x: f64) {
    if x.is_nan() {
        out.push_str("\"NaN\"");
        return;
    }
    if x.is_infinite() {
        out.push_str(if x > 0.0 {
            "\"Infinity\""
        } else {
            "\"-Infinity\""
        });
        return;
    }
    // the shortest digits' count, then the value correctly rounded to that many
    // digits (ties to even, as Python's repr: `{:e}` alone breaks a tie upwards)
    let shortest = format!("{x:e}");
    let count = shortest
        .split('e')
        .next()
        .map_or(1, |m| m.bytes().filter(u8::is_ascii_digit).count());
    let sci = format!("{x:.*e}", count.saturating_sub(1));
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let (negative, mantissa) = match mantissa.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mantissa),
    };
    let digits: String = mantissa.chars().filter(|c| *c != '.').collect();
    if negative {
        out.push('-');
    }
    // the decimal point's place: x = 0.DIGITS * 10^point
    let point = exp + 1;
    let n = i32::try_from(digits.len()).unwrap_or(i32::MAX);
    if -4 < point && point <= 16 {
        if point <= 0 {
            out.push_str("0.");
            out.extend(core::iter::repeat_n('0', point.unsigned_abs() as usize));
            out.push_str(&digits);
        } else if point < n {
            let (int, frac) = digits.split_at(point.unsigned_abs() as usize);
            out.push_str(int);
            out.push('.');
            out.push_str(frac);
        } else {
            out.push_str(&digits);
            out.extend(core::iter::repeat_n(
                '0',
                (point - n).unsigned_abs() as usize,
            ));
            out.push_str(".0");
        }
    } else {
        let (first, rest) = digits.split_at(1);
        out.push_str(first);
        if !rest.is_empty() {
            out.push('.');
            out.push_str(rest);
        }
        let e = point - 1;
        out.push_str(&format!(
            "e{}{:02}",
            if e < 0 { '-' } else { '+' },
            e.unsigned_abs()
        ));
    }
}

macro_rules! serde_via_json {
    ($ty:ty) => {
        impl serde::Serialize for $ty {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                serde::Serialize::serialize(&self.to_json(), s)
            }
        }

        impl<'de> serde::Deserialize<'de> for $ty {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let v = <Value as serde::Deserialize>::deserialize(d)?;
                Self::from_json(&v).map_err(serde::de::Error::custom)
            }
        }
    };
}

serde_via_json!(Packet);
serde_via_json!(Message);
