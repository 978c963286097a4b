//! Small numerics shared by the physics modules: 3-vectors, the matrix exponential and
//! Gauss-Legendre quadrature.

pub mod expm;
pub mod quadrature;
pub mod vec3;

pub use quadrature::gauss_legendre;
