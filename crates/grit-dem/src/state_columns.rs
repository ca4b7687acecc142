//! A bag of named arrays for checkpoints: every value a solver carries from one step to the next,
//! as flat `f64` or `u64` columns, so a checkpoint can be written as plain datasets (HDF5, h5py)
//! and read back bit for bit. Serde writes `f64` columns as their IEEE-754 bit patterns (`u64`),
//! so even a text format (RON) round-trips every value exactly, NaN payloads and -0.0 included.
//!
//! Encoding conventions (documented once, used by every state module): a `DVec3` array is an
//! `f64` column of `3 n` values (x, y, z per element); `bool`, `u16`, `u32` and `u8` widen to
//! `u64`; an `Option<u32>` is `u64` with `u64::MAX` for `None`; an `i128` is two `u64` words
//! (low, high) of its two's-complement bits.

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Why a column could not be read back.
#[derive(Debug, Clone, PartialEq)]
pub enum StateError {
    /// The checkpoint lacks column `name`: it was written by an older format or is truncated;
    /// resume from another checkpoint or start the run again.
    Missing {
        /// Column name.
        name: String,
    },
    /// Column `name` holds the other element type: the checkpoint is corrupt or from another
    /// grit version.
    WrongType {
        /// Column name.
        name: String,
        /// The type expected (`f64` or `u64`).
        expected: &'static str,
    },
    /// Column `name` has `found` values where `expected` were needed: the checkpoint is corrupt
    /// or does not belong to this scene.
    Length {
        /// Column name.
        name: String,
        /// Values expected.
        expected: usize,
        /// Values found.
        found: usize,
    },
    /// Value `index` of column `name` is out of range (`value`): the checkpoint is corrupt.
    Value {
        /// Column name.
        name: String,
        /// Element index.
        index: usize,
        /// The raw value.
        value: u64,
    },
}

impl std::fmt::Display for StateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StateError::Missing { name } => write!(f, "checkpoint column `{name}` is missing"),
            StateError::WrongType { name, expected } => {
                write!(f, "checkpoint column `{name}` is not of type {expected}")
            }
            StateError::Length {
                name,
                expected,
                found,
            } => write!(
                f,
                "checkpoint column `{name}` has {found} values, expected {expected}"
            ),
            StateError::Value { name, index, value } => {
                write!(
                    f,
                    "checkpoint column `{name}`[{index}] = {value} is out of range"
                )
            }
        }
    }
}

impl std::error::Error for StateError {}

/// The values of one column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ColumnData {
    /// Real values (serialised as their bit patterns).
    F64(#[serde(with = "f64_bits")] Vec<f64>),
    /// Integers, counters, flags and indices.
    U64(Vec<u64>),
}

/// One named column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StateColumn {
    /// Name, `/`-separated (e.g. `dem/pairs/state/xi`).
    pub name: String,
    /// Values.
    pub data: ColumnData,
}

/// Named columns in insertion order.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StateColumns {
    /// The columns.
    pub columns: Vec<StateColumn>,
}

mod f64_bits {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        v.iter()
            .map(|x| x.to_bits())
            .collect::<Vec<u64>>()
            .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Ok(Vec::<u64>::deserialize(d)?
            .into_iter()
            .map(f64::from_bits)
            .collect())
    }
}

/// Flattens vectors to x, y, z per element.
pub fn flatten(v: &[DVec3]) -> Vec<f64> {
    v.iter().flat_map(|p| [p.x, p.y, p.z]).collect()
}

impl StateColumns {
    /// An empty bag.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds an `f64` column.
    pub fn put_f64(&mut self, name: impl Into<String>, values: Vec<f64>) {
        self.columns.push(StateColumn {
            name: name.into(),
            data: ColumnData::F64(values),
        });
    }

    /// Adds a `u64` column.
    pub fn put_u64(&mut self, name: impl Into<String>, values: Vec<u64>) {
        self.columns.push(StateColumn {
            name: name.into(),
            data: ColumnData::U64(values),
        });
    }

    /// Adds a vector column (3 values per element).
    pub fn put_vec3(&mut self, name: impl Into<String>, values: &[DVec3]) {
        self.put_f64(name, flatten(values));
    }

    /// Adds a flag column (0/1).
    pub fn put_bool(&mut self, name: impl Into<String>, values: &[bool]) {
        self.put_u64(name, values.iter().map(|b| u64::from(*b)).collect());
    }

    /// Adds every column of `other` under `prefix/`.
    pub fn put_all(&mut self, prefix: &str, other: StateColumns) {
        for c in other.columns {
            self.columns.push(StateColumn {
                name: format!("{prefix}/{}", c.name),
                data: c.data,
            });
        }
    }

    /// The columns under `prefix/`, with the prefix stripped.
    pub fn under(&self, prefix: &str) -> StateColumns {
        let p = format!("{prefix}/");
        StateColumns {
            columns: self
                .columns
                .iter()
                .filter_map(|c| {
                    c.name.strip_prefix(&p).map(|rest| StateColumn {
                        name: rest.to_string(),
                        data: c.data.clone(),
                    })
                })
                .collect(),
        }
    }

    /// Whether column `name` exists.
    pub fn has(&self, name: &str) -> bool {
        self.columns.iter().any(|c| c.name == name)
    }

    fn get(&self, name: &str) -> Result<&ColumnData, StateError> {
        self.columns
            .iter()
            .find(|c| c.name == name)
            .map(|c| &c.data)
            .ok_or_else(|| StateError::Missing {
                name: name.to_string(),
            })
    }

    /// The `f64` column `name`, of `len` values when given.
    pub fn f64(&self, name: &str, len: Option<usize>) -> Result<Vec<f64>, StateError> {
        match self.get(name)? {
            ColumnData::F64(v) => {
                check_len(name, len, v.len())?;
                Ok(v.clone())
            }
            ColumnData::U64(_) => Err(StateError::WrongType {
                name: name.to_string(),
                expected: "f64",
            }),
        }
    }

    /// The `u64` column `name`, of `len` values when given.
    pub fn u64(&self, name: &str, len: Option<usize>) -> Result<Vec<u64>, StateError> {
        match self.get(name)? {
            ColumnData::U64(v) => {
                check_len(name, len, v.len())?;
                Ok(v.clone())
            }
            ColumnData::F64(_) => Err(StateError::WrongType {
                name: name.to_string(),
                expected: "u64",
            }),
        }
    }

    /// The vector column `name`, of `len` vectors when given.
    pub fn vec3(&self, name: &str, len: Option<usize>) -> Result<Vec<DVec3>, StateError> {
        let v = self.f64(name, len.map(|n| 3 * n))?;
        if v.len() % 3 != 0 {
            return Err(StateError::Length {
                name: name.to_string(),
                expected: v.len() / 3 * 3,
                found: v.len(),
            });
        }
        Ok(v.chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]))
            .collect())
    }

    /// The flag column `name` (values 0 or 1).
    pub fn bools(&self, name: &str, len: Option<usize>) -> Result<Vec<bool>, StateError> {
        self.u64(name, len)?
            .into_iter()
            .enumerate()
            .map(|(index, v)| match v {
                0 => Ok(false),
                1 => Ok(true),
                _ => Err(StateError::Value {
                    name: name.to_string(),
                    index,
                    value: v,
                }),
            })
            .collect()
    }

    /// The `u64` column `name` narrowed to `T` (u32, u16, u8), each value checked.
    pub fn narrow<T: TryFrom<u64>>(
        &self,
        name: &str,
        len: Option<usize>,
    ) -> Result<Vec<T>, StateError> {
        self.u64(name, len)?
            .into_iter()
            .enumerate()
            .map(|(index, v)| {
                T::try_from(v).map_err(|_| StateError::Value {
                    name: name.to_string(),
                    index,
                    value: v,
                })
            })
            .collect()
    }

    /// The single `f64` of column `name`.
    pub fn scalar_f64(&self, name: &str) -> Result<f64, StateError> {
        Ok(self.f64(name, Some(1))?[0])
    }

    /// The single `u64` of column `name`.
    pub fn scalar_u64(&self, name: &str) -> Result<u64, StateError> {
        Ok(self.u64(name, Some(1))?[0])
    }

    /// Whether both bags hold the same names, types and bit patterns (f64 compared with
    /// `to_bits`, so NaN equals NaN of the same payload and 0.0 differs from -0.0).
    pub fn bit_equal(&self, other: &StateColumns) -> bool {
        self.columns.len() == other.columns.len()
            && self.columns.iter().zip(&other.columns).all(|(a, b)| {
                a.name == b.name
                    && match (&a.data, &b.data) {
                        (ColumnData::F64(x), ColumnData::F64(y)) => {
                            x.len() == y.len()
                                && x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits())
                        }
                        (ColumnData::U64(x), ColumnData::U64(y)) => x == y,
                        _ => false,
                    }
            })
    }

    /// The name of the first column that differs between the bags (bitwise), if any.
    pub fn first_difference(&self, other: &StateColumns) -> Option<String> {
        for (a, b) in self.columns.iter().zip(&other.columns) {
            let one = StateColumns {
                columns: vec![a.clone()],
            };
            let two = StateColumns {
                columns: vec![b.clone()],
            };
            if !one.bit_equal(&two) {
                return Some(a.name.clone());
            }
        }
        if self.columns.len() != other.columns.len() {
            return Some(format!(
                "column count {} vs {}",
                self.columns.len(),
                other.columns.len()
            ));
        }
        None
    }
}

fn check_len(name: &str, expected: Option<usize>, found: usize) -> Result<(), StateError> {
    match expected {
        Some(e) if e != found => Err(StateError::Length {
            name: name.to_string(),
            expected: e,
            found,
        }),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// bit_equal compares bit patterns: -0.0 differs from 0.0, a NaN equals itself.
    #[test]
    fn bit_equal_compares_bit_patterns() {
        let nan = f64::from_bits(0x7ff8_0000_0000_1234);
        let mut a = StateColumns::new();
        a.put_f64("x", vec![-0.0, nan, f64::MIN_POSITIVE / 3.0]);
        let mut b = StateColumns::new();
        b.put_f64("x", vec![0.0, nan, f64::MIN_POSITIVE / 3.0]);
        assert!(a.bit_equal(&a.clone()));
        assert!(!a.bit_equal(&b));
        assert_eq!(a.first_difference(&b).as_deref(), Some("x"));
    }

    #[test]
    fn missing_wrong_type_and_length_are_reported_by_name() {
        let mut c = StateColumns::new();
        c.put_u64("n", vec![1, 2]);
        c.put_vec3("p", &[DVec3::X]);
        assert!(matches!(c.f64("m", None), Err(StateError::Missing { .. })));
        assert!(matches!(
            c.f64("n", None),
            Err(StateError::WrongType { .. })
        ));
        assert!(matches!(
            c.vec3("p", Some(2)),
            Err(StateError::Length {
                expected: 6,
                found: 3,
                ..
            })
        ));
        assert!(matches!(
            c.narrow::<u8>("n", None),
            Ok(v) if v == vec![1u8, 2]
        ));
        c.put_u64("b", vec![2]);
        assert!(matches!(c.bools("b", None), Err(StateError::Value { .. })));
    }
}
