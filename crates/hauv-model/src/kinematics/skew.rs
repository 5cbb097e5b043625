//! The cross-product operator $S(\cdot)$ of Section II.

use crate::scalar::{Scalar, lift};
use nalgebra::{Matrix3, Vector3};

/// The cross-product matrix: $S(x)\,y = x \wedge y$ (Section II).
///
/// $$ S(x) = \begin{pmatrix} 0 & -x_3 & x_2 \\ x_3 & 0 & -x_1 \\ -x_2 & x_1 & 0 \end{pmatrix} $$
///
/// This is the operator the paper's text defines ("$x \wedge y = S(x)y$") and uses in every later
/// equation. The matrix *printed* in Section II swaps $x_1$ and $x_3$ (see [`skew_as_printed`]);
/// the verification claim `S.cross` shows that the printed matrix does not give $x \wedge y$.
///
/// # Example
/// ```
/// use hauv_model::skew;
/// use nalgebra::Vector3;
/// let (x, y) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-0.5, 0.25, 4.0));
/// assert!((skew(&x) * y - x.cross(&y)).norm() < 1e-15);
/// ```
#[inline]
pub fn skew<T: Scalar>(x: &Vector3<T>) -> Matrix3<T> {
    let z = lift::<T>(0.0);
    Matrix3::new(z, -x.z, x.y, x.z, z, -x.x, -x.y, x.x, z)
}

/// The matrix of $S(x)$ exactly as Section II prints it:
///
/// $$ S(x) = \begin{pmatrix} 0 & -x_1 & x_2 \\ x_1 & 0 & -x_3 \\ -x_2 & x_3 & 0 \end{pmatrix} $$
///
/// It is skew-symmetric but is **not** the cross-product matrix ($x_1$ and $x_3$ are swapped), so
/// $S(x)y \ne x \wedge y$ in general. Kept only so that the verifier can check it (claim `S.cross`);
/// the model uses [`skew`].
///
/// # Example
/// ```
/// use hauv_model::{skew, skew_as_printed};
/// use nalgebra::Vector3;
/// let (x, y) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-1.0, 0.5, 2.0));
/// assert_eq!(skew(&x) * y, x.cross(&y));
/// assert_ne!(skew_as_printed(&x) * y, x.cross(&y)); // the printed matrix is not the cross product
/// let s = skew_as_printed(&x);
/// assert_eq!(s, -s.transpose()); // though it is skew-symmetric
/// ```
pub fn skew_as_printed<T: Scalar>(x: &Vector3<T>) -> Matrix3<T> {
    let z = lift::<T>(0.0);
    Matrix3::new(z, -x.x, x.y, x.x, z, -x.z, -x.y, x.z, z)
}
