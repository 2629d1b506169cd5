//! The output stage: text, JSON and DOT renderings of compiled tables and results.

pub mod explanation;
pub mod imitation;
pub mod plan;
pub mod tables;
pub mod trees;
