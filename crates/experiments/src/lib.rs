//! Closed loops and studies (being built).
