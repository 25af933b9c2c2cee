//! The hot loops of loading (mip levels, texel conversion, OBJ parsing) and of the
//! exercise check (comparing frames). They are
//! plain arithmetic over millions of items, which runs many times slower unoptimised,
//! so the workspace's dev profile optimises this crate (and only this one of ours):
//! `cargo run` then loads a big cube map or model about as fast as a release build,
//! while `common` and the steps keep building quickly. Nothing here knows about GL.

pub mod compare;
pub mod mipmap;
pub mod obj;
pub mod texels;
