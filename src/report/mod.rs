//! Exporters, one per format. Each turns an [`crate::Analysis`] into text; none computes.

pub mod json;
pub mod terminal;
