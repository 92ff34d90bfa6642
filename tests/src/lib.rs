//! Cross-crate tests of kane-vbi (unpublished). The integration tests live in `tests/`; the
//! tutorial below is `docs/tutorial.md`, whose code blocks run as doc tests.

#[doc = include_str!("../../docs/tutorial.md")]
pub mod tutorial {}
