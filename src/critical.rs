//! Hopf points, exceptional points and d eta/d sigma (STUB: being written).
