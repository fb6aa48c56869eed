//! Reading and writing packings.
