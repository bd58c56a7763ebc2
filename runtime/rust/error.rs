//! The errors of decoding and encoding: one closed set of kinds, shared by
//! every imcgen backend, and a detail for people.

use alloc::borrow::Cow;
use alloc::boxed::Box;
use core::fmt;

/// What went wrong. The set is closed and the same in every imcgen backend;
/// [`ErrorKind::as_str`] gives the name the conformance suite uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The first two bytes are not the IMC synchronisation number.
    BadSync,
    /// The buffer is shorter than the header, or than the packet its size announces.
    Truncated,
    /// The CRC-16 does not match the header and payload.
    BadCrc,
    /// A top-level message id or abbreviation the spec does not define.
    UnknownMessage,
    /// A length, count or inline id runs past the payload, or leftover bytes in strict mode.
    BadPayload,
    /// An inline message of an unknown id, or of a type the field does not allow.
    BadInline,
    /// Inline messages nested deeper than the limit.
    TooDeep,
    /// An integer outside the range of its wire type.
    OutOfRange,
    /// The packet, a length or a count would not fit its 16-bit field or the buffer.
    TooLong,
    /// A value of the wrong type or an unknown key (JSON).
    BadValue,
}

impl ErrorKind {
    /// The kind's name as the conformance suite spells it, e.g. `"bad_crc"`.
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::BadSync => "bad_sync",
            Self::Truncated => "truncated",
            Self::BadCrc => "bad_crc",
            Self::UnknownMessage => "unknown_message",
            Self::BadPayload => "bad_payload",
            Self::BadInline => "bad_inline",
            Self::TooDeep => "too_deep",
            Self::OutOfRange => "out_of_range",
            Self::TooLong => "too_long",
            Self::BadValue => "bad_value",
        }
    }
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An error of a known kind with a detail for people.
///
/// One pointer wide, so a `Result` of a small value stays in registers on
/// the decoder's hot path; the box is only made when something fails.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error(Box<Inner>);

#[derive(Debug, Clone, PartialEq, Eq)]
struct Inner {
    kind: ErrorKind,
    detail: Cow<'static, str>,
}

impl Error {
    /// An error of `kind` with a detail.
    #[cold]
    pub fn new(kind: ErrorKind, detail: impl Into<Cow<'static, str>>) -> Self {
        Self(Box::new(Inner {
            kind,
            detail: detail.into(),
        }))
    }

    /// The kind of error.
    pub fn kind(&self) -> ErrorKind {
        self.0.kind
    }

    /// What happened, for people.
    pub fn detail(&self) -> &str {
        &self.0.detail
    }

    // The errors that the decoders, the views and the wire reader all raise,
    // made here once. Cold: each is off its caller's hot path.

    /// A field whose bytes run past the payload's end.
    #[cold]
    pub(crate) fn past_end() -> Self {
        Self::new(
            ErrorKind::BadPayload,
            "a field runs past the end of the payload",
        )
    }

    /// An inline message of a type its field does not allow.
    #[cold]
    pub(crate) fn not_allowed() -> Self {
        Self::new(
            ErrorKind::BadInline,
            "an inline message of a type the field does not allow",
        )
    }

    /// An inline message of an id the spec does not have.
    #[cold]
    pub(crate) fn unknown_id() -> Self {
        Self::new(ErrorKind::BadInline, "an inline message of an unknown id")
    }

    /// Inline messages nested past the decode options' limit.
    #[cold]
    pub(crate) fn too_deep() -> Self {
        Self::new(ErrorKind::TooDeep, "inline messages nest past the limit")
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.0.kind, self.0.detail)
    }
}

/// The same trait as `std::error::Error`, so `?` into `Box<dyn Error>` works.
impl core::error::Error for Error {}
