//! Array helpers.
