//! vtol-sim: being built (see the crate table in README.md).
