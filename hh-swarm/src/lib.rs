//! hh-swarm: a physics simulation of self-assembling swarm robots on a building facade.

mod angle;
mod assembly;
pub mod avoidance;
pub mod behaviours;
pub mod controller;
pub mod facade;
pub mod hyper;
mod physics;
pub mod radio;
pub mod range;
pub mod robot;
mod sensing;
pub mod sim;
pub mod swarm;
pub mod trace;
pub mod vote;
pub mod wander;
