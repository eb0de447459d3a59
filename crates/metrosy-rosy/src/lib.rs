//! metrosy-rosy (work in progress).
