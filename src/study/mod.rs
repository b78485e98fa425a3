//! Convergence and work-precision studies (STUB: being written).
pub mod convergence;
pub mod quantity;
pub mod workprecision;
