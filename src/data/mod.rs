//! Data files exchanged with other durability tools: bytes in, values out.
//!
//! Each submodule reads and writes one file format as a pure function over byte slices, with
//! a typed error whose messages say where in the bytes the problem is. This module does not
//! open files, print, or know what the channels mean to a scenario: `cli` reads the bytes and
//! `motion` decides which channel drives what.

pub mod rpc3;
