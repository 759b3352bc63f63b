//! domain-cleaning
