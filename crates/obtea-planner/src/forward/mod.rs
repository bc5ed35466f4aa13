//! The forward A* family: A* with LM-cut from the start state (`astar`), with a store of the
//! landmarks it computes per state (`landmarks`) so re-opened states are not cut again, over
//! states packed by groups of mutually exclusive atoms (`packing`).

mod astar;
mod landmarks;
mod packing;

pub(crate) use astar::{forward_astar, ForwardSearch};
