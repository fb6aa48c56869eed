//! observables layer.
