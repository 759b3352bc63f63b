//! hh-swarm: a physics simulation of self-assembling swarm robots on a building facade.

pub mod controller;
