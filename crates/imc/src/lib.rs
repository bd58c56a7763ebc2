//! The IMC codec of the spec named by `IMC_SPEC`, generated at build time by
//! imcgen (see build.rs): typed message structs, `decode` and `encode` in both
//! byte orders, the framer; canonical JSON with feature `serde`, LSF logs with
//! `lsf`. The API is that of the crate `imcgen generate --backend rust` writes;
//! its documentation is that crate's.

#![no_std]
#![deny(unsafe_code)]

include!(concat!(env!("OUT_DIR"), "/imcgen/rust/src/crate_items.rs"));
