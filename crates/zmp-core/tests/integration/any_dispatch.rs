//! The run-time link count (`zmp_core::any`): for every `N` in 1..=6 the `AnyChain`,
//! `AnyController` and `AnyRig` wrappers give what the `N`-typed values they wrap give, and
//! slices of the wrong length are NaN-padded, not a panic.

use crate::offset_chain;
use offset_chain::offset_chain;
use zmp_core::any::{AnyChain, AnyController, AnyRig, MAX_LINKS, array_from};
use zmp_core::{
    ControllerConfig, Link, ModelError, MomentumController, Sagittal, TickInput, TickOutput, any_n,
};

/// Six links: the offset chain's three, then three more with joints on the parent's top.
fn six_links() -> [Link<f64>; 6] {
    let base = offset_chain().links;
    core::array::from_fn(|i| {
        let mut l = base[i % 3];
        if i == 3 {
            l.joint = Sagittal::new(0.005, 0.2);
        }
        l.mass *= 1.0 + 0.1 * i as f64;
        l
    })
}

/// `AnyChain::new` keeps foot, gravity and links for 1..=6 links and reports `n`, the total
/// mass, validity and the cast of the chain it wraps; 0 or 7 links are `LinkCount`, and a
/// bad link is refused with its number. Chains of different lengths are never equal.
#[test]
fn any_chain_is_the_chain_it_wraps() {
    let base = offset_chain();
    let links = six_links();
    let mut previous: Option<AnyChain<f64>> = None;
    for n in 1..=MAX_LINKS {
        let any = AnyChain::new(base.gravity, base.foot, &links[..n]).unwrap();
        assert_eq!(any.n(), n);
        assert_eq!(any.links(), &links[..n]);
        assert_eq!(*any.foot(), base.foot);
        assert_eq!(any.gravity(), base.gravity);
        let mass = base.foot.mass + links[..n].iter().map(|l| l.mass).sum::<f64>();
        assert!((any.total_mass() - mass).abs() < 1e-12, "{n} links");
        assert_eq!(any.validate(), Ok(()));
        let back = any.cast::<f32>().cast::<f64>();
        assert_eq!(back.n(), n);
        assert!((back.total_mass() - mass).abs() < 1e-6);
        assert_eq!(any.clone(), any);
        assert!(format!("{any:?}").starts_with("Chain"), "{any:?}");
        if let Some(p) = previous {
            assert_ne!(p, any, "{} vs {n} links", p.n());
        }
        let mut heavier = links;
        heavier[n - 1].mass += 0.1;
        assert_ne!(
            AnyChain::new(base.gravity, base.foot, &heavier[..n]).unwrap(),
            any
        );
        let mut bad = links;
        bad[n - 1].mass = 0.0;
        assert_eq!(
            AnyChain::new(base.gravity, base.foot, &bad[..n]),
            Err(ModelError::NonPositiveMass { link: n })
        );
        previous = Some(any);
    }
    for n in [0, MAX_LINKS + 1] {
        let many = [links[0]; MAX_LINKS + 1];
        assert_eq!(
            AnyChain::new(base.gravity, base.foot, &many[..n]),
            Err(ModelError::LinkCount { links: n })
        );
    }
}

/// `array_from` copies the given entries, ignores extra ones and pads with NaN.
#[test]
fn array_from_pads_with_nan() {
    let a: [f64; 3] = array_from(&[1.0, 2.0]);
    assert_eq!(a[..2], [1.0, 2.0]);
    assert!(a[2].is_nan());
    let b: [f64; 2] = array_from(&[1.0, 2.0, 3.0]);
    assert_eq!(b, [1.0, 2.0]);
}

/// For every link count, the dispatched controller ticks exactly as the direct one (same
/// outputs over several ticks, so the `F_T` filter state carries the same way), reports its
/// chain, configuration and filter state, and `set_config`, `set_filter_state` and `reset`
/// act on the wrapped controller.
#[test]
fn any_controller_is_the_controller_it_wraps() {
    let base = offset_chain();
    let links = six_links();
    for n in 1..=MAX_LINKS {
        let chain = AnyChain::new(base.gravity, base.foot, &links[..n]).unwrap();
        let config = any_n!(&chain, c => ControllerConfig::for_chain(c));
        let mut any = AnyController::new(chain, config).unwrap();
        assert_eq!(any.n(), n);
        assert_eq!(any.chain(), chain);
        assert_eq!(*any.config(), config);
        let weight = chain.total_mass() * base.gravity;
        let q: Vec<f64> = (0..n).map(|i| 0.03 * i as f64 - 0.02).collect();
        let step = |k: usize| -> Vec<f64> { (0..n).map(|i| 0.1 * (k + i) as f64).collect() };
        let forces = [0.2 * weight, 0.3 * weight, 0.25 * weight, 0.25 * weight];
        let direct: Vec<TickOutput<f64>> = any_n!(&chain, c => {
            let mut d = MomentumController::new(*c, config).unwrap();
            (0..4)
                .map(|k| {
                    d.tick(&TickInput {
                        q: array_from(&q),
                        qd: array_from(&step(k)),
                        corner_forces: forces,
                        k_ref: 0.001,
                        torques: array_from(&step(k + 1)),
                    })
                })
                .collect()
        });
        for (k, want) in direct.iter().enumerate() {
            assert_eq!(
                any.tick(&q, &step(k), &step(k + 1), forces, 0.001),
                *want,
                "{n} links, tick {k}"
            );
        }
        let state = any.filter_state();
        assert!(state.previous_momentum.is_some());
        any.reset();
        assert_eq!(any.filter_state().previous_momentum, None);
        any.set_filter_state(state);
        assert_eq!(any.filter_state(), state);
        let mut other = config;
        other.gain = config.gain * 2.0;
        any.set_config(other).unwrap();
        assert_eq!(any.config().gain, config.gain * 2.0);
        other.gain = -1.0;
        assert!(any.set_config(other).is_err());
        assert_eq!(any.config().gain, config.gain * 2.0);
    }
}

/// The dispatched rig starts at rest at the given angles with no torques, its slices read
/// and write the wrapped rig's arrays, and it keeps its chain.
#[test]
fn any_rig_is_the_rig_it_wraps() {
    let base = offset_chain();
    let links = six_links();
    for n in 1..=MAX_LINKS {
        let chain = AnyChain::new(base.gravity, base.foot, &links[..n]).unwrap();
        let q: Vec<f64> = (0..n).map(|i| 0.05 * (i as f64 + 1.0)).collect();
        let mut rig = AnyRig::at_rest(chain, &q);
        assert_eq!(rig.n(), n);
        assert_eq!(rig.chain(), chain);
        assert_eq!(rig.q(), &q[..]);
        assert_eq!(rig.qd(), &vec![0.0; n][..]);
        assert_eq!(rig.tau(), &vec![0.0; n][..]);
        rig.q_mut()[n - 1] = -0.4;
        rig.qd_mut()[0] = 0.7;
        rig.tau_mut()[n - 1] = 0.2;
        assert_eq!(rig.q()[n - 1], -0.4);
        assert_eq!(rig.qd()[0], 0.7);
        assert_eq!(rig.tau()[n - 1], 0.2);
        let read = any_n!(&rig, r => (r.q[n - 1], r.qd[0], r.tau[n - 1]));
        assert_eq!(read, (-0.4, 0.7, 0.2));
    }
    let short = AnyRig::at_rest(AnyChain::N2(zmp_core::reference::DESKTOP_LEG), &[0.1]);
    assert!(short.q()[1].is_nan());
}
