//! Time-dependent finite-volume solver of Eq. 6.
