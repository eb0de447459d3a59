//! metrosy-metric (work in progress).
