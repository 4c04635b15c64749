//! Theory of the indented pressurized shell (see `../shared/paper`).

pub mod bending;
