//! The 2D ANCF cable beam (paper §2.1).
//!
//! Nodal coordinates per node: [x, z, x_x, z_x] (position and slope in the x–z
//! plane); the global vector e stacks the nodes from root (x = 0) to tip.

pub mod shape;
