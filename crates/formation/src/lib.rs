//! vtol-formation: being built (see the crate table in README.md).
