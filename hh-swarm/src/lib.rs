//! hh-swarm
