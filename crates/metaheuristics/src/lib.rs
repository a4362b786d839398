//! metaheuristics (under construction in this change).
