//! How long the closed loop takes to forget its start: the slowest pole of the linearised
//! $z_1$–$z_2$–$\tilde\beta$ loop, per DOF, computed from the gains, the rule base and the
//! plant's inertia, not typed in.
//!
//! Near $z = 0$, level, at rest and with $J = I$, each DOF of Sec. IV's closed loop is
//!
//! $$ \dot z_1 = -k_1 z_1 + z_2,\qquad
//!    m\,\dot z_2 = -k_2 z_2 - z_1 + Q(0)^T\tilde\beta,\qquad
//!    \dot{\tilde\beta} = -\Gamma\,(Q(0)\,z_2 + \sigma_m\tilde\beta) $$
//!
//! ($m = M_{ii}$ of the plant at neutral ε, $\sigma_m$ the σ-modification, 0 in the paper's
//! law). Only $s = Q(0)^T\tilde\beta$ is excited ($\dot s = -\Gamma(\|Q(0)\|^2 z_2 + \sigma_m s)$;
//! the $L - 1$ directions of β̃ orthogonal to $Q(0)$ neither move nor act on $z$), so the loop
//! is the 3 × 3 system in $(z_1, z_2, s)$. Its slowest eigenvalue $\lambda$ gives the time
//! constant $1/|\mathrm{Re}\,\lambda|$. The integral state $\int\tilde\eta$ adds a pole at
//! $-\kappa_i$ to $\tilde\eta$ but none to $z$, whose decay is what the bound is about.
//!
//! Left out, and said where the windows are used: the fuzzy slope $Q'(0)^T\beta$ once β has
//! adapted (it adds to $k_2$), the coupling of the DOFs through $M$'s off-diagonal terms and
//! $J(\eta)$, and the sampling (a 20 Hz zero-order hold).

use hauv_control::ControllerSettings;
use hauv_model::{Epsilon, ModelForm, VehicleParams, model_terms};
use nalgebra::{Matrix3, Vector3, Vector6};

/// The slowest time constant per DOF of the linearised $z_1$–$z_2$–$\tilde\beta$ loop
/// \[s\]: $1/\min|\mathrm{Re}\,\lambda|$ over the three eigenvalues of the DOF's loop, with
/// `inertia` the plant's $M_{ii}$.
///
/// # Example
/// ```
/// use hauv_campaign::settling::time_constants;
/// let c = hauv_control::ControllerSettings::default();
/// // a 1 kg DOF with k₁ = 0.1, k₂ = 20 and no adaptation (Γ = 0): λ² + 20.1 λ + 3 = 0,
/// // whose slow root is −0.1496 (the −z₁ coupling speeds the position loop up)
/// let mut c0 = c.clone();
/// c0.fuzzy.gamma = [0.0; 6];
/// let tc = time_constants(&c0, &[1.0; 6]).unwrap();
/// let slow = (20.1 - (20.1f64 * 20.1 - 12.0).sqrt()) / 2.0;
/// assert!((tc[0] - 1.0 / slow).abs() < 1e-9 * tc[0]);
/// ```
pub fn time_constants(c: &ControllerSettings, inertia: &[f64; 6]) -> Result<[f64; 6], String> {
    let l = c.fuzzy.rules();
    let mut q = vec![0.0; l];
    c.fuzzy.q(0.0, &mut q);
    let q2: f64 = q.iter().map(|x| x * x).sum();
    let mut out = [0.0; 6];
    for i in 0..6 {
        let m = inertia[i];
        if !(m.is_finite() && m > 0.0) {
            return Err(format!("M[{i}][{i}] = {m} is not a positive inertia"));
        }
        let g = c.fuzzy.gamma[i];
        let a = Matrix3::new(
            -c.k1[i],
            1.0,
            0.0,
            -1.0 / m,
            -c.k2[i] / m,
            1.0 / m,
            0.0,
            -g * q2,
            -g * c.fuzzy.sigma_mod,
        );
        // with Γ = 0 the s row is zero: s is constant and does not feed back; the z-loop is
        // the upper 2 × 2 block (a pole at 0 that z never sees would say "never settles")
        let slowest = if g == 0.0 {
            let b = a.fixed_view::<2, 2>(0, 0).into_owned();
            b.complex_eigenvalues()
                .iter()
                .map(|e| -e.re)
                .fold(f64::INFINITY, f64::min)
        } else {
            a.complex_eigenvalues()
                .iter()
                .map(|e| -e.re)
                .fold(f64::INFINITY, f64::min)
        };
        if !(slowest.is_finite() && slowest > 0.0) {
            return Err(format!(
                "the linearised loop of DOF {} is not asymptotically stable (slowest Re λ = {})",
                i + 1,
                hauv_model::fmt_num(-slowest)
            ));
        }
        out[i] = 1.0 / slowest;
    }
    Ok(out)
}

/// The diagonal of the plant's mass matrix $M = M_{RB} + M_A$ at rest, level, with the
/// battery at mid-travel and the ballast at its neutral fill.
///
/// # Example
/// ```
/// let m = hauv_campaign::settling::plant_inertia(&hauv_model::VehicleParams::folaga()).unwrap();
/// assert!(m[0] > 30.0 && m[3] < 0.1); // surge: the hull's mass and more; roll: 0.07 kg·m²
/// ```
pub fn plant_inertia(p: &VehicleParams) -> Result<[f64; 6], String> {
    let eps = Epsilon::new(
        Vector3::from(p.eps_p_mid),
        p.eps_b_neutral().clamp(0.0, p.eps_b_max),
    );
    let t = model_terms(
        p,
        ModelForm::Corrected,
        &Vector6::zeros(),
        &Vector6::zeros(),
        &eps,
    )
    .map_err(|e| format!("the plant's mass matrix: {e}"))?;
    let mm = t.mass_matrix();
    Ok(std::array::from_fn(|i| mm[(i, i)]))
}

/// The slowest closed-loop time constant $\tau^*$ of a mission's controller on a plant \[s\],
/// and the DOF (0-based) it belongs to, over the DOF the mission's actuation serves. For the
/// slow DOF (heave, pitch through ballast and battery) the linearisation leaves out the force
/// servo's lag of the allocation, $\approx H(1 + \lambda_r) = 3.8$ s, short against τ*.
///
/// # Example
/// ```
/// let (tau, dof) = hauv_campaign::settling::slowest(&hauv_sim::Mission::sampling(),
///                                                   &hauv_model::VehicleParams::folaga()).unwrap();
/// assert!(tau > 30.0, "slower than 3/min K₁ = 30 s: {tau}");
/// assert!(dof < 6);
/// ```
pub fn slowest(mission: &hauv_sim::Mission, plant: &VehicleParams) -> Result<(f64, usize), String> {
    let tc = time_constants(&mission.controller, &plant_inertia(plant)?)?;
    // with the real actuators the passive DOF (the Fòlaga's roll) has no integral action and
    // no adaptation and is outside the argument: the settling of z is that of the others
    let services = match mission.actuation {
        hauv_sim::Actuation::Allocation => hauv_model::dof_services(plant),
        _ => hauv_model::IDEAL_SERVICES,
    };
    let act: Vec<usize> = (0..6).filter(|i| services[*i].is_actuated()).collect();
    let first = *act.first().ok_or("no DOF is actuated")?;
    let dof = act
        .iter()
        .copied()
        .fold(first, |k, i| if tc[i] > tc[k] { i } else { k });
    Ok((tc[dof], dof))
}
