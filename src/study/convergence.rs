//! Convergence analysis of a resolution ladder (STUB: being written).
