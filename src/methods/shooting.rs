//! Shooting (STUB: being written).
use super::{Convergence, Method, Tracked};
use crate::problem::{Error, Result};
use crate::spectrum::Spectrum;
use num_complex::Complex64 as C64;

#[derive(Debug, Clone, Default)]
pub struct Shooting {}

impl Method for Shooting {
    fn name(&self) -> &'static str {
        "shoot"
    }
    fn resolution(&self) -> Option<usize> {
        None
    }
    fn convergence(&self) -> Convergence {
        Convergence::Exact
    }
    fn spectrum(&self, _sigma: f64, _count: usize) -> Result<Spectrum> {
        Err(Error::LinearAlgebra("shoot not yet implemented".into()))
    }
    fn eigenvalue_near(&self, _sigma: f64, _guess: C64) -> Result<Tracked> {
        Err(Error::LinearAlgebra("shoot not yet implemented".into()))
    }
    fn with_resolution(&self, _n: usize) -> Result<Box<dyn Method>> {
        Ok(Box::new(self.clone()))
    }
}
