//! `#[serde(with = "zmp_core::serde_array")]` for a const-generic array `[T; N]` (serde's
//! derive supports only literal lengths up to 32): written as a sequence of `N` elements, read
//! back from a sequence of exactly `N` elements (a shorter or longer one is an
//! `invalid_length` error naming both lengths). No allocation, so it works without `std`.
//!
//! The elements must be `Copy` (the chain's [`Link`](crate::Link)s are): the array is filled
//! from its first element and then overwritten, which needs no `unsafe` and no `Default`.

use core::fmt;
use core::marker::PhantomData;
use serde::de::{Deserialize, Deserializer, Error, IgnoredAny, SeqAccess, Visitor};
use serde::ser::{Serialize, SerializeSeq, Serializer};

/// Writes `array` as a sequence of its `N` elements.
pub fn serialize<S, T, const N: usize>(array: &[T; N], serializer: S) -> Result<S::Ok, S::Error>
where
    S: Serializer,
    T: Serialize,
{
    let mut seq = serializer.serialize_seq(Some(N))?;
    for item in array {
        seq.serialize_element(item)?;
    }
    seq.end()
}

/// Reads a sequence of exactly `N` elements.
pub fn deserialize<'de, D, T, const N: usize>(deserializer: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de> + Copy,
{
    deserializer.deserialize_seq(ArrayVisitor(PhantomData))
}

struct ArrayVisitor<T, const N: usize>(PhantomData<T>);

impl<'de, T, const N: usize> Visitor<'de> for ArrayVisitor<T, N>
where
    T: Deserialize<'de> + Copy,
{
    type Value = [T; N];

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a sequence of {N} elements")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[T; N], A::Error> {
        let Some(first) = seq.next_element::<T>()? else {
            // Empty: right only for N = 0 (the conversion of an empty slice fails otherwise).
            return <[T; N]>::try_from(&[][..]).map_err(|_| A::Error::invalid_length(0, &self));
        };
        let mut out = [first; N];
        let mut len = 1;
        for slot in out.iter_mut().skip(1) {
            *slot = seq
                .next_element()?
                .ok_or_else(|| A::Error::invalid_length(len, &self))?;
            len += 1;
        }
        while seq.next_element::<IgnoredAny>()?.is_some() {
            len += 1;
        }
        if len != N {
            return Err(A::Error::invalid_length(len, &self));
        }
        Ok(out)
    }
}

/// `#[serde(with = "zmp_core::serde_array::padded")]` for a `[T; N]` of numbers given per
/// joint: written as all `N` elements, read from a sequence of at most `N` (the joints
/// beyond it take zero; a longer one is an `invalid_length` error).
pub mod padded {
    use super::{Deserialize, Deserializer, Error, PhantomData, SeqAccess, Visitor, fmt};
    use crate::Real;

    pub use super::serialize;

    /// Reads a sequence of at most `N` elements, the rest zero.
    pub fn deserialize<'de, D, T, const N: usize>(deserializer: D) -> Result<[T; N], D::Error>
    where
        D: Deserializer<'de>,
        T: Deserialize<'de> + Real,
    {
        deserializer.deserialize_seq(Padded(PhantomData))
    }

    struct Padded<T, const N: usize>(PhantomData<T>);

    impl<'de, T, const N: usize> Visitor<'de> for Padded<T, N>
    where
        T: Deserialize<'de> + Real,
    {
        type Value = [T; N];

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "a sequence of at most {N} elements")
        }

        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[T; N], A::Error> {
            let mut out = [T::zero(); N];
            let mut len = 0;
            while let Some(value) = seq.next_element::<T>()? {
                match out.get_mut(len) {
                    Some(slot) => *slot = value,
                    None => return Err(A::Error::invalid_length(len + 1, &self)),
                }
                len += 1;
            }
            Ok(out)
        }
    }
}
