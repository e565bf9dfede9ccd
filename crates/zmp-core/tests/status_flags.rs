//! The status flags (`zmp_core::Status`) as a set of eight named flags: each flag is its own
//! bit, the set operations agree with the sets of names, and the text and serde forms.

use std::collections::BTreeSet;
use zmp_core::Status;

/// The eight flags in bit order with their names.
const FLAGS: [(Status, &str); 8] = [
    (Status::CLAMPED, "clamped"),
    (Status::SATURATED, "saturated"),
    (Status::UNLOADED, "unloaded"),
    (Status::INVALID_JOINT, "invalid_joint"),
    (Status::INVALID_FORCE, "invalid_force"),
    (Status::INVALID_REFERENCE, "invalid_reference"),
    (Status::OVERFLOW, "overflow"),
    (Status::INVALID_TORQUE, "invalid_torque"),
];

/// The names of a status as a set.
fn set(s: Status) -> BTreeSet<&'static str> {
    s.names().collect()
}

/// Flag `k` is bit `k`; every bit of `from_bits` is a flag; `INVALID` is the three
/// `INVALID_*` flags of the inputs the law needs and `OVERFLOW` (not `INVALID_TORQUE`, which
/// only degrades the estimator); a single flag's names are its own name.
#[test]
fn each_flag_is_its_own_bit() {
    assert_eq!(Status::OK.bits(), 0);
    for (k, (flag, name)) in FLAGS.iter().enumerate() {
        assert_eq!(flag.bits(), 1 << k, "{name}");
        assert_eq!(Status::from_bits(1 << k), *flag);
        assert_eq!(flag.names().collect::<Vec<_>>(), [*name]);
    }
    assert_eq!(Status::from_bits(0xff).bits(), 0xff);
    assert_eq!(Status::from_bits(0xff).names().count(), 8);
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
/// a number past `u32` (or negative, or fractional) is refused.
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
