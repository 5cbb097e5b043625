//! How the controller's demand reaches the plant.

use serde::{Deserialize, Serialize};

/// The actuation mode of a run.
///
/// - `paper`: the paper's Sec. V — the 6-DOF $\tau_d$ applied as an ideal generalised force in
///   every DOF (heave, roll and pitch included, which no thruster of the Fòlaga produces) and
///   the ε-subsystem moved by the PI depth and pitch loops. Kept as the default so Figs. 3–8
///   reproduce the paper's setting; it is an idealisation.
/// - `allocation`: the real vehicle — the jets' $B u$ and the ballast and battery rates chosen
///   by the QP of `hauv-alloc`; nothing else reaches the plant.
/// - `ideal`: $\tau_d$ only, ε frozen (no ballast or battery motion): a baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Actuation {
    /// Ideal 6-DOF τ and PI ε-loops (the paper's simulation).
    #[default]
    Paper,
    /// Jets + ballast + battery through the allocation QP.
    Allocation,
    /// Ideal 6-DOF τ, ε frozen.
    Ideal,
}

impl Actuation {
    /// Every mode, in the order reports list them.
    pub const ALL: [Actuation; 3] = [Actuation::Paper, Actuation::Allocation, Actuation::Ideal];

    /// The mode's name as in JSON and on the command line.
    ///
    /// # Example
    /// ```
    /// assert_eq!(hauv_sim::Actuation::Allocation.name(), "allocation");
    /// ```
    pub fn name(&self) -> &'static str {
        match self {
            Actuation::Paper => "paper",
            Actuation::Allocation => "allocation",
            Actuation::Ideal => "ideal",
        }
    }
}

impl std::str::FromStr for Actuation {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "paper" => Ok(Actuation::Paper),
            "allocation" => Ok(Actuation::Allocation),
            "ideal" => Ok(Actuation::Ideal),
            _ => Err(format!("expected paper, allocation or ideal, found `{s}`")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Actuation;

    /// Each mode's name is the one its JSON uses, and parses back to the mode (`--actuation`
    /// on the command line, `actuation` in missions and campaign specs); anything else is an
    /// error that lists the three names.
    #[test]
    fn each_mode_parses_from_the_name_it_serialises_to() {
        for a in Actuation::ALL {
            assert_eq!(serde_json::to_value(a).unwrap(), a.name());
            assert_eq!(a.name().parse::<Actuation>(), Ok(a));
        }
        assert_eq!(
            Actuation::ALL.map(|a| a.name()),
            ["paper", "allocation", "ideal"]
        );
        let e = "Paper".parse::<Actuation>().unwrap_err();
        assert!(
            e.contains("paper, allocation or ideal") && e.contains("`Paper`"),
            "{e}"
        );
    }
}
