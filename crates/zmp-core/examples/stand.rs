//! Quick start: the momentum controller balancing the desktop leg on the analytic rig.
//!
//! The leg stands on a fixed foot (`dynamics::FixedFootRig`, four RK4 substeps per 1 ms tick).
//! The knee follows a 0.5 Hz sinusoid on a PD servo; the ankle torque comes only from the
//! controller, fed the joint encoders and the four corner forces. `K_ref` is 0 for the first
//! second (Fig. 10), then 0.005 N m s (Fig. 13). Run with
//! `cargo run --release -p zmp-core --example stand`.

use zmp_core::{
    ControllerConfig, MomentumController, TickInput, dynamics::FixedFootRig, forward_kinematics,
    momentum, reference::DESKTOP_LEG,
};

fn main() {
    let chain = DESKTOP_LEG;
    let config = ControllerConfig::for_chain(&chain);
    let mut ctl = MomentumController::new(chain, config).expect("the reference leg is valid");
    let mut rig = FixedFootRig::at_rest(chain, [0.0, 0.0]);
    let (dt, seconds) = (1e-3, 2.0);
    let (mut max_k_error_before, mut peak_torque) = (0.0f64, 0.0f64);
    println!(
        "{:>6} {:>9} {:>9} {:>11} {:>9} {:>9} {:>9} {:>9}",
        "t s", "ankle rad", "knee rad", "K N m s", "Kref", "ZMPcmd m", "CoP m", "tau N m"
    );
    for n in 0..(seconds / dt) as usize {
        let t = n as f64 * dt;
        let reading = rig.read().expect("the reference leg is not degenerate");
        let k_ref = if t < 1.0 { 0.0 } else { 0.005 };
        let (q, qd) = (rig.q, rig.qd);
        let out = ctl.tick(&TickInput {
            q,
            qd,
            corner_forces: reading.corner_forces,
            k_ref,
            torques: rig.tau,
        });
        let knee_ref = 0.3 * (1.0 - (-t / 0.1f64).exp()) * (std::f64::consts::PI * t).sin();
        let knee = 8.0 * (knee_ref - q[1]) - 0.3 * qd[1];
        let state = forward_kinematics(&chain, &reading.joints);
        let k_true = momentum::angular_momentum_psi(&chain, &state, config.phi1);
        if t < 1.0 {
            max_k_error_before = max_k_error_before.max(k_true.abs());
        }
        peak_torque = peak_torque.max(out.ankle_torque.abs());
        if n % 100 == 0 {
            println!(
                "{t:6.2} {:9.4} {:9.4} {k_true:11.3e} {k_ref:9.4} {:9.4} {:9.4} {:9.4}",
                q[0], q[1], out.zmp_command, out.cop_x, out.ankle_torque
            );
        }
        rig.advance([out.ankle_torque, knee], dt, 4);
    }
    let state = forward_kinematics(&chain, &rig.read().expect("valid").joints);
    let k_end = momentum::angular_momentum_psi(&chain, &state, config.phi1);
    println!("\nk = {} /s, phi1 = {} m", config.gain, config.phi1);
    println!("max |K| while K_ref = 0:      {max_k_error_before:.3e} N m s");
    println!("K at the end (K_ref = 0.005): {k_end:.6} N m s");
    println!("peak |ankle torque|:          {peak_torque:.4} N m");
}
