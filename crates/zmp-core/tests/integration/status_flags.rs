//! The status flags (`zmp_core::Status`) as a set of named flags: each flag is its own bit,
//! the set operations agree with the sets of names, and the text and serde forms.

use std::collections::BTreeSet;
use zmp_core::Status;

/// Every flag with its bit and name, in bit order (bit 15 and bits 26-31 are free).
const FLAGS: [(Status, u32, &str); 25] = [
    (Status::CLAMPED, 0, "clamped"),
    (Status::SATURATED, 1, "saturated"),
    (Status::UNLOADED, 2, "unloaded"),
    (Status::INVALID_JOINT, 3, "invalid_joint"),
    (Status::INVALID_FORCE, 4, "invalid_force"),
    (Status::INVALID_REFERENCE, 5, "invalid_reference"),
    (Status::OVERFLOW, 6, "overflow"),
    (Status::INVALID_TORQUE, 7, "invalid_torque"),
    (Status::CELL_STUCK, 8, "cell_stuck"),
    (Status::CELL_IMPLAUSIBLE, 9, "cell_implausible"),
    (Status::ENCODER_JUMP, 10, "encoder_jump"),
    (Status::ENCODER_STALE, 11, "encoder_stale"),
    (Status::INPUT_REPEATED, 12, "input_repeated"),
    (Status::CELLS_DEGRADED, 13, "cells_degraded"),
    (Status::SAFE_MODE, 14, "safe_mode"),
    (Status::cell(0), 16, "cell0_excluded"),
    (Status::cell(1), 17, "cell1_excluded"),
    (Status::cell(2), 18, "cell2_excluded"),
    (Status::cell(3), 19, "cell3_excluded"),
    (Status::encoder(0), 20, "encoder0_distrusted"),
    (Status::encoder(1), 21, "encoder1_distrusted"),
    (Status::encoder(2), 22, "encoder2_distrusted"),
    (Status::encoder(3), 23, "encoder3_distrusted"),
    (Status::encoder(4), 24, "encoder4_distrusted"),
    (Status::encoder(5), 25, "encoder5_distrusted"),
];

/// The names of a status as a set.
fn set(s: Status) -> BTreeSet<&'static str> {
    s.names().collect()
}

/// Each flag is its bit; `names` names exactly the flags set (an unnamed bit names nothing);
/// `FAULTS` is the fault flags and per-sensor bits; `cell`/`encoder` past the sensors are
/// empty; `INVALID` is the three
/// `INVALID_*` flags of the inputs the law needs and `OVERFLOW` (not `INVALID_TORQUE`, which
/// only degrades the estimator); a single flag's names are its own name.
#[test]
fn each_flag_is_its_own_bit() {
    assert_eq!(Status::OK.bits(), 0);
    for (flag, bit, name) in FLAGS {
        assert_eq!(flag.bits(), 1 << bit, "{name}");
        assert_eq!(Status::from_bits(1 << bit), flag);
        assert_eq!(flag.names().collect::<Vec<_>>(), [name]);
    }
    assert_eq!(Status::from_bits(u32::MAX).bits(), u32::MAX);
    assert_eq!(Status::from_bits(u32::MAX).names().count(), FLAGS.len());
    for free in [15, 26, 31] {
        assert_eq!(Status::from_bits(1 << free).names().count(), 0);
    }
    let faults: BTreeSet<_> = FLAGS.iter().filter(|f| f.1 >= 8).map(|f| f.2).collect();
    assert_eq!(set(Status::FAULTS), faults);
    assert_eq!(Status::FAULTS.bits().count_ones() as usize, faults.len());
    assert_eq!(Status::cell(4), Status::OK);
    assert_eq!(Status::encoder(6), Status::OK);
    assert_eq!(
        set(Status::INVALID),
        BTreeSet::from([
            "invalid_joint",
            "invalid_force",
            "invalid_reference",
            "overflow"
        ])
    );
}

/// Over all 256 × 256 pairs: `contains` is set inclusion, `intersects` a non-empty
/// intersection, `|` and `insert` the union, `remove` the difference, `is_ok` emptiness,
/// and `law_applied` holds exactly when none of the `INVALID` flags nor `UNLOADED` is set.
#[test]
fn operations_are_those_of_sets() {
    let stop = BTreeSet::from([
        "unloaded",
        "invalid_joint",
        "invalid_force",
        "invalid_reference",
        "overflow",
    ]);
    for a in 0..=255u32 {
        let sa = Status::from_bits(a);
        let na = set(sa);
        assert_eq!(na.len(), a.count_ones() as usize);
        assert_eq!(sa.is_ok(), na.is_empty());
        assert_eq!(sa.law_applied(), na.is_disjoint(&stop), "{sa:?}");
        for b in 0..=255u32 {
            let sb = Status::from_bits(b);
            let nb = set(sb);
            assert_eq!(sa.contains(sb), nb.is_subset(&na), "{sa:?} contains {sb:?}");
            assert_eq!(sa.intersects(sb), !na.is_disjoint(&nb));
            let union: BTreeSet<_> = na.union(&nb).copied().collect();
            assert_eq!(set(sa | sb), union);
            let mut ins = sa;
            ins.insert(sb);
            assert_eq!(set(ins), union);
            let mut rem = sa;
            rem.remove(sb);
            assert_eq!(
                set(rem),
                na.difference(&nb).copied().collect::<BTreeSet<_>>()
            );
        }
    }
}

/// `Debug` names the flags in bit order joined by ` | `, or `OK`.
#[test]
fn debug_lists_the_names() {
    assert_eq!(format!("{:?}", Status::OK), "Status(OK)");
    assert_eq!(format!("{:?}", Status::SATURATED), "Status(saturated)");
    assert_eq!(
        format!(
            "{:?}",
            Status::OVERFLOW | Status::CLAMPED | Status::UNLOADED
        ),
        "Status(clamped | unloaded | overflow)"
    );
}

/// With serde a status is its bits, a `u32`: the flag bytes and the widest value round-trip,
/// a number past `u32` (or negative, or fractional) is refused. (Needs the `serde` feature:
/// `cargo test -p zmp-core --features serde`; the workspace's test run enables it.)
#[cfg(feature = "serde")]
#[test]
fn serde_is_the_bits() {
    for bits in (0..=255u32).chain([1 << 31, u32::MAX]) {
        let text = bits.to_string();
        let s = serde_json::from_str::<Status>(&text).unwrap();
        assert_eq!(s.bits(), bits);
        assert_eq!(serde_json::to_string(&s).unwrap(), text);
    }
    for text in ["4294967296", "-1", "1.5"] {
        assert!(serde_json::from_str::<Status>(text).is_err(), "{text}");
    }
}
