//! The characteristic equation in arbitrary precision (STUB: being written).
