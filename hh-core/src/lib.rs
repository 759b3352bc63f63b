//! hh-core
