//! Chebyshev collocation on Lobatto points (STUB: being written).
use super::{Convergence, Method, Tracked};
use crate::problem::{Error, Result};
use crate::spectrum::Spectrum;
use num_complex::Complex64 as C64;

pub const DEFAULT_N: usize = 40;

#[derive(Debug, Clone)]
pub struct Chebyshev {
    n: usize,
}

impl Chebyshev {
    pub fn new(n: usize) -> Result<Self> {
        Ok(Chebyshev { n })
    }
}

impl Method for Chebyshev {
    fn name(&self) -> &'static str {
        "cheb"
    }
    fn resolution(&self) -> Option<usize> {
        Some(self.n)
    }
    fn convergence(&self) -> Convergence {
        Convergence::Geometric
    }
    fn spectrum(&self, _sigma: f64, _count: usize) -> Result<Spectrum> {
        Err(Error::LinearAlgebra("cheb not yet implemented".into()))
    }
    fn eigenvalue_near(&self, _sigma: f64, _guess: C64) -> Result<Tracked> {
        Err(Error::LinearAlgebra("cheb not yet implemented".into()))
    }
    fn with_resolution(&self, n: usize) -> Result<Box<dyn Method>> {
        Ok(Box::new(Chebyshev::new(n)?))
    }
}
