//! hauv-suite: integration tests live in tests/.
