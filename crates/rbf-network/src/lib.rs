//! rbf-network (under construction in this change).
