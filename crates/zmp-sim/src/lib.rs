//! The paper's two rigs as a rapier3d-f64 simulation (issue 3: not yet built).
