//! Holonomy for metrosy: the discrete connection of a metric, dual loops, homology generators
//! by tree-cotree, holonomy (rotation) and general holonomy (rigid motion by development).

mod connection;

pub use connection::Connection;
