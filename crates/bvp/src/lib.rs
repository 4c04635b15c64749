//! Collocation BVP solver (placeholder).
