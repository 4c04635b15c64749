//! Onset of wrinkling (placeholder).
