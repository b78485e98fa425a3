//! Centred finite differences of order 2 and 4 on a uniform grid (STUB: being written).
use super::{Convergence, Method, Tracked};
use crate::problem::{Error, Result};
use crate::spectrum::Spectrum;
use num_complex::Complex64 as C64;

pub const DEFAULT_N_FD2: usize = 2000;
pub const DEFAULT_N_FD4: usize = 400;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    Second,
    Fourth,
}

#[derive(Debug, Clone)]
pub struct FiniteDifference {
    order: Order,
    n: usize,
}

impl FiniteDifference {
    pub fn new(order: Order, n: usize) -> Result<Self> {
        Ok(FiniteDifference { order, n })
    }
}

impl Method for FiniteDifference {
    fn name(&self) -> &'static str {
        match self.order {
            Order::Second => "fd2",
            Order::Fourth => "fd4",
        }
    }
    fn resolution(&self) -> Option<usize> {
        Some(self.n)
    }
    fn convergence(&self) -> Convergence {
        Convergence::Algebraic {
            order: match self.order {
                Order::Second => 2.0,
                Order::Fourth => 4.0,
            },
        }
    }
    fn spectrum(&self, _sigma: f64, _count: usize) -> Result<Spectrum> {
        Err(Error::LinearAlgebra("fd not yet implemented".into()))
    }
    fn eigenvalue_near(&self, _sigma: f64, _guess: C64) -> Result<Tracked> {
        Err(Error::LinearAlgebra("fd not yet implemented".into()))
    }
    fn with_resolution(&self, n: usize) -> Result<Box<dyn Method>> {
        Ok(Box::new(FiniteDifference::new(self.order, n)?))
    }
}
