//! Matrices read from data (deserialisation): the declared shape checked against the data
//! before any matrix is built.
//!
//! nalgebra's own deserialisation multiplies the declared rows and columns without checking
//! for overflow, so a matrix declaring `2³² × 2³²` entries over an empty array passes its
//! storage check (`2⁶⁴` wraps to 0) and is read out of bounds (a segfault in release builds).
//! [`RawMatrix`] has the same serialised form — `[data, rows, columns]`, data column-major —
//! and refuses every shape whose entry count is not the length of the data.

use nalgebra::DMatrix;

use crate::error::{Error, Result};

/// A matrix as serialised by nalgebra: column-major data, rows, columns.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
pub(crate) struct RawMatrix(Vec<f64>, usize, usize);

#[cfg(feature = "serde")]
impl RawMatrix {
    /// The matrix, after checking `rows · columns` (without overflow) against the data.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] naming `what` when the shape does not fit the data.
    pub(crate) fn into_matrix(self, what: &str) -> Result<DMatrix<f64>> {
        let RawMatrix(data, rows, cols) = self;
        from_column_major(what, data, rows, cols)
    }
}

/// `rows × cols` from column-major `data`, after checking the entry count (without
/// overflow).
///
/// # Errors
/// [`Error::DimensionMismatch`] naming `what` when `rows · cols` is not `data.len()`.
#[cfg_attr(not(feature = "serde"), allow(dead_code))]
pub(crate) fn from_column_major(
    what: &str,
    data: Vec<f64>,
    rows: usize,
    cols: usize,
) -> Result<DMatrix<f64>> {
    if rows.checked_mul(cols) != Some(data.len()) {
        return Err(Error::DimensionMismatch {
            what: format!(
                "{what}: the declared shape does not fit its {} entries",
                data.len()
            ),
            expected: (rows, cols),
            found: (data.len(), 1),
        });
    }
    Ok(DMatrix::from_vec(rows, cols, data))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_are_checked_without_overflow() {
        let big = 1usize << 32;
        assert!(from_column_major("A", vec![], big, big).is_err());
        assert!(from_column_major("A", vec![1.0; 3], 2, 2).is_err());
        let m = from_column_major("A", vec![1.0, 2.0, 3.0, 4.0], 2, 2).unwrap();
        assert_eq!(m[(0, 1)], 3.0);
        assert_eq!(
            from_column_major("A", vec![], 0, 5).unwrap().shape(),
            (0, 5)
        );
    }
}
