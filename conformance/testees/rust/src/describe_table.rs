// Written by conformance/backends/rust.py from the generated crate: every
// message type's constants, for the testee's describe request.
use imc::MessageType;

/// One message type's public constants.
pub struct Row {
    pub id: u16,
    pub abbrev: &'static str,
    pub fixed_size: Option<usize>,
    pub min_size: usize,
    pub flags: &'static [&'static str],
    pub deprecated: bool,
}

macro_rules! row {
    ($t:ident) => {
        Row {
            id: imc::$t::ID,
            abbrev: imc::$t::ABBREV,
            fixed_size: imc::$t::FIXED_SIZE,
            min_size: imc::$t::MIN_SIZE,
            flags: imc::$t::FLAGS,
            deprecated: imc::$t::DEPRECATED,
        }
    };
}

/// The constants of every message type.
pub fn describe_rows() -> Vec<Row> {
    vec![
        row!(TrexObservation),
        row!(TrexCommand),
        row!(TrexOperation),
        row!(TrexAttribute),
        row!(TrexToken),
        row!(TrexPlan),
        row!(Event),
    ]
}
