//! vtol-control: being built (see the crate table in README.md).
