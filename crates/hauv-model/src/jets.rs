//! The Fòlaga's jet pumps: positions, directions, thrust bounds and slew rates, and the
//! configuration matrix $B$ that maps their thrusts to the generalised force.
//!
//! The paper: "jet-pump propulsion along the surge and sway axes" (Sec. I). A stern jet pushes
//! along $x$; a fore and an aft lateral jet push along $y$, together a sway force and, in
//! opposition, a yaw moment. All lie on the centre line ($y = z = 0$), so no jet produces heave,
//! roll or pitch: those are left to the ballast tank and the battery (through $g(\eta,\epsilon)$),
//! and roll to the metacentric height alone (Assumption 3).

use nalgebra::{SMatrix, Vector3};
use serde::{Deserialize, Serialize};

/// Number of jet pumps of the vehicle model (stern, fore lateral, aft lateral).
pub const N_JETS: usize = 3;

/// The configuration matrix $B \in \mathbb R^{6\times 3}$: $\tau = B u$.
pub type ConfigMatrix = SMatrix<f64, 6, N_JETS>;

/// One jet pump.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JetPump {
    /// Name (`stern`, `fore`, `aft`).
    pub name: String,
    /// Nozzle position in the body frame \[m\].
    #[serde(deserialize_with = "crate::input::fixed_len::array")]
    pub position: [f64; 3],
    /// Unit direction of positive thrust in the body frame.
    #[serde(deserialize_with = "crate::input::fixed_len::array")]
    pub direction: [f64; 3],
    /// Least thrust \[N\] (negative: the pump is reversible; 0: it pushes one way only).
    pub thrust_min: f64,
    /// Largest thrust \[N\].
    pub thrust_max: f64,
    /// Largest rate of change of thrust \[N/s\] (impeller spin-up).
    pub slew_rate: f64,
}

impl JetPump {
    /// The column of $B$: $(d,\ r \wedge d)$, force and moment about the COB of unit thrust.
    ///
    /// # Example
    /// ```
    /// use hauv_model::folaga_jets;
    /// let [stern, fore, _aft] = folaga_jets(2.0);
    /// assert_eq!(stern.column().as_slice(), &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]); // on the axis: no moment
    /// let c = fore.column(); // sideways at x = +0.7 m: sway and a yaw moment 0.7 N·m per N
    /// assert!((c[1] - 1.0).abs() < 1e-15 && (c[5] - 0.7).abs() < 1e-15);
    /// ```
    pub fn column(&self) -> nalgebra::Vector6<f64> {
        let d = Vector3::from(self.direction);
        let m = Vector3::from(self.position).cross(&d);
        nalgebra::Vector6::new(d.x, d.y, d.z, m.x, m.y, m.z)
    }
}

/// The Fòlaga's three jet pumps (estimated, see `VehicleParams::provenance["jets"]`):
///
/// - `stern`: at $x = -L/2$, along $+x$, $-8 \ldots 20$ N. Reversible, since a jet pump
///   reverses by running its impeller backward, at about 40 % of the forward thrust (the
///   impeller and nozzle are shaped for forward flow); 20 N beats the 18.6 N of drag at 2 m/s.
/// - `fore`, `aft`: lateral tunnel jets at $x = \pm 0.7$ m, along $+y$, $\pm 4$ N each,
///   symmetric (a tunnel pump is built to push both ways): 8 N of sway together, $\pm 5.6$ N·m of
///   yaw in opposition.
/// - slew rate 20 N/s for the stern jet and 10 N/s for the lateral ones: about 1 s and 0.4 s
///   from rest to full thrust (small brushless pumps).
///
/// # Example
/// ```
/// use hauv_model::folaga_jets;
/// let jets = folaga_jets(2.0);
/// assert_eq!(jets.each_ref().map(|j| j.name.as_str()), ["stern", "fore", "aft"]);
/// assert_eq!((jets[0].thrust_min, jets[0].thrust_max), (-8.0, 20.0));
/// ```
pub fn folaga_jets(length: f64) -> [JetPump; N_JETS] {
    let lateral = |name: &str, x: f64| JetPump {
        name: name.into(),
        position: [x, 0.0, 0.0],
        direction: [0.0, 1.0, 0.0],
        thrust_min: -4.0,
        thrust_max: 4.0,
        slew_rate: 10.0,
    };
    [
        JetPump {
            name: "stern".into(),
            position: [-length / 2.0, 0.0, 0.0],
            direction: [1.0, 0.0, 0.0],
            thrust_min: -8.0,
            thrust_max: 20.0,
            slew_rate: 20.0,
        },
        lateral("fore", 0.7),
        lateral("aft", -0.7),
    ]
}

/// $B = [\,b_1\ b_2\ b_3\,]$, $b_j = (d_j,\ r_j \wedge d_j)$ (Fossen 2021, §11.2).
///
/// # Example
/// ```
/// let b = hauv_model::configuration_matrix(&hauv_model::folaga_jets(2.0));
/// // no jet acts in heave, roll or pitch
/// assert!(b.row(2).iter().chain(b.row(3).iter()).chain(b.row(4).iter()).all(|x| *x == 0.0));
/// assert_eq!(b[(5, 1)], 0.7); // the fore jet turns the bow to starboard
/// ```
pub fn configuration_matrix(jets: &[JetPump; N_JETS]) -> ConfigMatrix {
    ConfigMatrix::from_fn(|r, c| jets[c].column()[r])
}
