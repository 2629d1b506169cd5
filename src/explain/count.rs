//! Exact counts of covers: a machine integer while the count fits one, arbitrary precision
//! beyond (a sequence of 80 short repeated actions already has more than 2^128 top-level
//! covers). JSON writes either as an integer.

use std::fmt;

use num_bigint::BigUint;

/// A non-negative count.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Count {
    /// Fits in 128 bits (nearly always: kept off the heap).
    Small(u128),
    /// Does not.
    Big(Box<BigUint>),
}

impl Count {
    /// Nothing.
    pub const ZERO: Count = Count::Small(0);
    /// One.
    pub const ONE: Count = Count::Small(1);

    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        *self == Count::ZERO
    }

    /// Adds `other` exactly.
    pub fn add(&mut self, other: &Count) {
        match (&mut *self, other) {
            (Count::Small(a), Count::Small(b)) => match a.checked_add(*b) {
                Some(s) => *a = s,
                None => *self = Count::Big(Box::new(BigUint::from(*a) + *b)),
            },
            (Count::Big(a), Count::Small(b)) => **a += *b,
            (Count::Small(a), Count::Big(b)) => *self = Count::Big(Box::new(b.as_ref() + *a)),
            (Count::Big(a), Count::Big(b)) => **a += b.as_ref(),
        }
    }

    /// The sum of two counts.
    pub fn plus(mut self, other: &Count) -> Count {
        self.add(other);
        self
    }

    /// Whether the count is greater than `n`.
    pub fn exceeds(&self, n: usize) -> bool {
        match self {
            Count::Small(c) => *c > n as u128,
            Count::Big(_) => true,
        }
    }

    /// The number of bits it takes (0 for zero): the count lies in `[2^(bits-1), 2^bits)`.
    pub fn bits(&self) -> u64 {
        match self {
            Count::Small(c) => u64::from(128 - c.leading_zeros()),
            Count::Big(b) => b.bits(),
        }
    }

    /// One less (zero stays zero).
    pub fn decremented(&self) -> Count {
        match self {
            Count::Small(c) => Count::Small(c.saturating_sub(1)),
            Count::Big(b) => {
                let less = b.as_ref() - 1u8;
                u128::try_from(&less).map_or_else(|_| Count::Big(Box::new(less.clone())), Count::Small)
            }
        }
    }

    /// 2 to the power `k`.
    pub fn power_of_two(k: u64) -> Count {
        if k < 128 { Count::Small(1 << k) } else { Count::Big(Box::new(BigUint::from(1u8) << k)) }
    }
}

impl From<u128> for Count {
    fn from(n: u128) -> Count {
        Count::Small(n)
    }
}

impl From<usize> for Count {
    fn from(n: usize) -> Count {
        Count::Small(n as u128)
    }
}

impl fmt::Display for Count {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Count::Small(c) => write!(f, "{c}"),
            Count::Big(b) => write!(f, "{b}"),
        }
    }
}

impl serde::Serialize for Count {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Count::Small(c) => s.serialize_u128(*c),
            // The digits as a JSON number, not a string: counts stay integers in JSON.
            Count::Big(b) => {
                serde_json::value::RawValue::from_string(b.to_string()).map_err(serde::ser::Error::custom)?.serialize(s)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_stay_exact_past_128_bits() {
        let mut c = Count::Small(u128::MAX);
        c.add(&Count::ONE);
        assert_eq!(c, Count::power_of_two(128));
        assert_eq!(c.to_string(), "340282366920938463463374607431768211456");
        assert_eq!(c.bits(), 129);
        assert!(c.exceeds(usize::MAX));
        assert_eq!(serde_json::to_string(&c).expect("JSON"), "340282366920938463463374607431768211456");
        assert_eq!(Count::ZERO.bits(), 0);
        assert_eq!(Count::Small(8).bits(), 4);
    }
}
