//! The hand-written part of the compiled `imc` module: the `Message` base
//! class, value conversion between Python and the Rust codec's types, the
//! packet-level `decode` and `encode`, and errors.
//!
//! The Python API is python-pure's, exactly: the enumeration and error classes
//! *are* python-pure's (imported from `imc._pure`), and so are `to_json`,
//! `to_dict`, `from_json`, `from_dict`, `__eq__` and `__repr__`, which only read
//! attributes. What is compiled is storage and the codec: `Message` is the one
//! compiled class of a message, and the spec's message and group classes are
//! Python subclasses of it made at import; a message object holds the Rust
//! crate's `Message` enum; decoding is the Rust crate's `decode`; encoding
//! writes from the Rust message (or, for what Python code has replaced, from
//! the Python values). Per message, only plain functions are generated: read,
//! set and write a field by index.
//!
//! Python-pure keeps any value assigned to an attribute and checks it only when
//! encoding. So do we: a value that converts losslessly to the Rust field is
//! stored there; any other value (a `bool`, an `IntEnum` member, an int out of
//! range, an fp32 value that would round, a `bytearray`, a wrong type) is kept
//! as given in the object's `Overrides` and checked and written at encode time.
//!
//! Inline messages and message-lists stay Rust values until Python reads them;
//! the first read turns them into Python objects (a real `list` for a
//! message-list), which from then on are the field's value, so changes made
//! through them are what `encode` writes.
//!
//! Its modules, from the bottom up: [`errors`] (python-pure's exception classes
//! raised from the codec's error kinds), [`enums`] (python-pure's enumeration and
//! bitfield members, cached, for reading those fields), [`info`] (what the
//! generic code knows of each message class: wire types, `Info`, the `Field`
//! descriptor, the making of the class, `Allowed`),
//! [`overrides`] (values kept as Python gave them), [`values`] (setting fields
//! from Python and reading them into Python), [`message`] (the `Message` base
//! class, the objects made from Rust messages, the `Registry` of classes), [`writers`] (writing what Python
//! holds, inline messages and message-lists included) and [`packet`] (the
//! packet-level `decode` and `encode`). The generated code uses them through
//! the names re-exported here.

mod enums;
mod errors;
mod info;
mod message;
mod overrides;
mod packet;
mod values;
mod writers;

// what the generated code and lib.rs use; the runtime serves every spec, and a
// spec's code uses only some of it
#[allow(unused_imports)]
pub use self::{
    enums::{init_values, values_to_py},
    errors::{codec_error, error, init_errors, ok},
    info::{
        get_none, make_class, make_classes, no_field, set_none, share_class_attributes, write_none,
        Allowed, Classes, Field, GetFn, Info, SetFn, Wire, WriteFn,
    },
    message::{init_infos, restore, wrap, wrap_inline, Body, Message, Registry},
    overrides::Overrides,
    packet::{decode_packet, encode_packet},
    values::{
        float_to_py, inline_to_py, int_to_py, list_to_py, raw_to_py, set_f32, set_f64, set_int,
        set_raw, set_text, text_bytes, text_to_py,
    },
    writers::{
        check_depth, check_inline, write_body, write_inline_any_rs, write_inline_py,
        write_inline_rs, write_kept, write_list_any_rs, write_list_py, write_list_rs,
    },
};

/// The nesting limit python-pure uses: a top-level message is at depth 1.
pub const DEFAULT_MAX_DEPTH: usize = 32;
