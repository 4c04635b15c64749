//! Large-indentation asymptotics (placeholder).
