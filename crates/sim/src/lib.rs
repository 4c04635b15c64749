//! Shell simulator (issue 6): meshes, discrete shell energy, pressure, indenter, Newton solver.
pub mod jet;
pub mod mesh;
pub mod shell;
pub mod model;
pub mod solver;
