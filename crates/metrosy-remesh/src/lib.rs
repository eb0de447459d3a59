//! Remeshing for metrosy (the paper's §3.5 Theorem 3.5, §4.1.3 "metric compensation", §5):
//! [`compensation`] makes the rotational holonomy of a flat cone metric lie in a lattice's
//! rotation group; [`locate`] says where a point of an intrinsic triangulation lies on the input
//! surface.

// Unit-test builds see the dev-dependencies too, which the library does not use: lint the library alone.
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

pub mod compensation;
pub mod locate;
