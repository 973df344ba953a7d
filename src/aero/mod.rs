//! The 3D unsteady vortex lattice with a free wake (paper §2.2).
