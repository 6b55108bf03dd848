//! pkgBSDF (placeholder until written).
