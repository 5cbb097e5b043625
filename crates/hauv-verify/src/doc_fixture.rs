//! The report the doctests of [`crate::report`] read, in one place (issue 28: setup copied
//! into every example hides what the example shows). Not part of the checker's API.
//!
//! Two claims over two vectors $x, y \in [-2, 2]^3$: `S.cross`, a skew matrix printed with
//! $x_1$ and $x_3$ swapped (it fails, and its corrected form holds), and `jacobi`, the
//! triple-product identity $x \wedge (y \wedge x) = (x^\top x)\,y - (x^\top y)\,x$ (it holds):
//!
//! ```text
//! symbol x : vec3 in [-2, 2]
//! symbol y : vec3 in [-2, 2]
//! let Sp(a) = [0, -a[1], a[2]; a[1], 0, -a[3]; -a[2], a[3], 0]
//! claim S.cross "x∧y = S(x)y": Sp(x) * y = x ^ y
//!   evidence independent "the printed matrix against the cross product"
//!   corrected: S(x) * y = x ^ y
//!   because "the printed matrix swaps x1 and x3"
//! claim jacobi "a triple product": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
//! ```

use crate::check::Settings;
use crate::program::{Program, load_texts};
use crate::report::{Report, run};

/// The transcription above.
pub const SRC: &str = "
symbol x : vec3 in [-2, 2]
symbol y : vec3 in [-2, 2]
let Sp(a) = [0, -a[1], a[2]; a[1], 0, -a[3]; -a[2], a[3], 0]
claim S.cross \"x∧y = S(x)y\": Sp(x) * y = x ^ y
  evidence independent \"the printed matrix against the cross product\"
  corrected: S(x) * y = x ^ y
  because \"the printed matrix swaps x1 and x3\"
claim jacobi \"a triple product\": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
";

/// The program of [`SRC`] and its report at 200 samples (`claims[0]` fails as printed,
/// `claims[1]` holds).
pub fn cross_and_jacobi() -> (Program, Report) {
    let prog = load_texts(&[("t.hauv", SRC)]).expect("the fixture parses");
    let report = run(
        &prog,
        &Settings {
            samples: 200,
            ..Default::default()
        },
        &[],
    );
    (prog, report)
}
