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
    } else if v
        .as_f64()
        .is_some_and(|x| x.fract() == 0.0 && x.abs() >= 9.2e18)
    {
        // serde_json reads an integer past 64 bits as a float: out of every range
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

/// The error for a key a message does not have.
#[inline(never)]
pub fn unknown_field(abbrev: &str, key: &str) -> Error {
    bad(format!("{abbrev} has no field {key:?}"))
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
