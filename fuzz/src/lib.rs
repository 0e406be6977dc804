//! The fuzz harnesses live in `harness.rs`, which `crate/tests/fuzz_regressions.rs` also
//! includes (by `#[path]`) so that the regression inputs run on stable with `cargo test`.
#[path = "harness.rs"]
pub mod harness;
