//! contact layer.
