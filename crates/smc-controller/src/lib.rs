//! The ANS controller (being built).
