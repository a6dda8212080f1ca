//! Data files exchanged with other durability tools: bytes in, values out.
//!
//! `csv` holds the conventions every CSV reader shares (headers with units, column lookup,
//! line numbers, separator hints, one error type); `modal` reads a structure's modal data
//! file (its modes from a finite-element run); `number` is the one number formatter of
//! the crate (files and messages); `rpc3` reads and writes MTS RPC III files. Each is a pure
//! function over byte slices, with a typed error whose messages say where in the bytes the
//! problem is. This module does not
//! open files, print, or know what the channels mean to a scenario: `cli` reads the bytes and
//! `motion` decides which channel drives what.

pub mod csv;
pub mod modal;
pub mod number;
pub mod rpc3;
