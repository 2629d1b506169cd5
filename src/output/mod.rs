//! The output stage: text, JSON, DOT and IPC renderings of compiled tables and results, and
//! domains exported to HDDL.

pub mod explanation;
pub mod hddl;
pub mod imitation;
pub mod ipc;
pub mod plan;
pub mod pretty;
pub mod recognition;
pub mod tables;
pub mod trees;
