//! domain-rendezvous
