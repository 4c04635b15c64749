//! Shell simulator (issue 6): meshes, discrete shell energy, pressure, indenter, Newton solver.
