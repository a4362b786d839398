//! disturbances (under construction in this change).
