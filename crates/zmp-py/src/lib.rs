//! Python bindings of zmp (issue 5: not yet built).
