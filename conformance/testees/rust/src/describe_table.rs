// Written by conformance/backends/rust.py from the generated crate: every
// message type's constants, for the testee's describe request.
use imc::MessageType;

macro_rules! row {
    ($t:ident) => {
        (imc::$t::ID, imc::$t::ABBREV, imc::$t::FIXED_SIZE)
    };
}

/// (id, abbrev, fixed payload size) of every message type.
pub fn describe_rows() -> Vec<(u16, &'static str, Option<usize>)> {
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
