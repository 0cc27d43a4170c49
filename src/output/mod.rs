//! Files a person or another program reads: pictures, curves, VTK.

pub mod csv;
pub mod picture;
pub mod vtk;
