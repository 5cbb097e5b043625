//! One module per subcommand.

pub mod campaign;
pub mod linearize;
pub mod model;
pub mod simulate;
pub mod trim;
pub mod verify;

use thiserror::Error;

/// Why a command failed. Each kind has its own exit code (docs/exit-codes.md).
#[derive(Debug, Error)]
pub enum CliError {
    /// A run or computation failed (numerical failure, a result that is not finite): exit 1.
    #[error("{0}")]
    Failed(String),
    /// Bad input file or flag, or a limit exceeded: exit code 2.
    #[error("{0}")]
    Input(String),
    /// An output could not be written (permissions, disk full, a claimed directory): exit 3.
    #[error("{0}")]
    Output(String),
    /// Stopped by SIGINT or SIGTERM: exit 130.
    #[error("{0}")]
    Interrupted(String),
}

impl CliError {
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Failed(_) => 1,
            CliError::Input(_) => 2,
            CliError::Output(_) => 3,
            CliError::Interrupted(_) => 130,
        }
    }
}

/// The JSON path of the first `null` in `v` (serde_json writes NaN and ±∞ as `null`, so an
/// output that contains one carries a number that is not finite).
pub fn first_null(v: &serde_json::Value) -> Option<String> {
    hauv_report::first_null(v)
}

/// Every input error (a file unreadable or unparsable, a field breaking a rule) is the user's
/// input: exit 2 with the message, which names the file and the field.
macro_rules! input_errors {
    ($($t:ty),*) => {$(
        impl From<$t> for CliError {
            fn from(e: $t) -> Self {
                CliError::Input(e.to_string())
            }
        }
    )*};
}
input_errors!(
    hauv_model::InputError,
    hauv_model::ParamError,
    hauv_model::StateError,
    hauv_sim::MissionError,
    hauv_campaign::SpecError
);

/// Refuses outputs that name an input or each other (exit 2, naming both flags): the output
/// would destroy the input it was computed from. Absent (`None`) paths are left out.
pub fn distinct(
    inputs: &[(&str, Option<&std::path::Path>)],
    outputs: &[(&str, Option<&std::path::Path>)],
) -> Result<(), CliError> {
    let present = |v: &[(&str, Option<&std::path::Path>)]| {
        v.iter()
            .filter_map(|(f, p)| p.map(|p| (f.to_string(), p.to_path_buf())))
            .collect::<Vec<_>>()
    };
    let (i, o) = (present(inputs), present(outputs));
    fn view(v: &[(String, std::path::PathBuf)]) -> Vec<(&str, &std::path::Path)> {
        v.iter().map(|(f, p)| (f.as_str(), p.as_path())).collect()
    }
    hauv_report::check_distinct(&view(&i), &view(&o)).map_err(CliError::Input)
}

/// Parameters from `--params FILE`, or the built-in Fòlaga set.
pub fn load_params(path: Option<&std::path::Path>) -> Result<hauv_model::ValidParams, CliError> {
    Ok(match path {
        Some(p) => hauv_model::VehicleParams::from_file(p)?,
        None => hauv_model::ValidParams::folaga(),
    })
}

/// Writes to stdout; a closed pipe (`hauv … | head`) is not an error.
pub fn print_stdout(text: &str) -> Result<(), CliError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}") {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(CliError::Output(format!("stdout: {e}")))
        }
        _ => Ok(()),
    }
}

/// Pretty JSON with every vector, and every matrix row, on one line.
pub fn render_json(v: &serde_json::Value) -> String {
    let mut s = String::new();
    render(v, 0, &mut s);
    s
}

fn is_flat(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Array(a) => a.iter().all(|x| !x.is_array() && !x.is_object()),
        serde_json::Value::Object(_) => false,
        _ => true,
    }
}

fn render(v: &serde_json::Value, depth: usize, s: &mut String) {
    use serde_json::Value;
    let pad = |d: usize| "  ".repeat(d);
    match v {
        Value::Object(map) if !map.is_empty() => {
            s.push_str("{\n");
            for (i, (k, x)) in map.iter().enumerate() {
                s.push_str(&pad(depth + 1));
                s.push_str(&Value::String(k.clone()).to_string());
                s.push_str(": ");
                render(x, depth + 1, s);
                s.push_str(if i + 1 < map.len() { ",\n" } else { "\n" });
            }
            s.push_str(&pad(depth));
            s.push('}');
        }
        Value::Array(a) if !is_flat(v) => {
            s.push_str("[\n");
            for (i, x) in a.iter().enumerate() {
                s.push_str(&pad(depth + 1));
                render(x, depth + 1, s);
                s.push_str(if i + 1 < a.len() { ",\n" } else { "\n" });
            }
            s.push_str(&pad(depth));
            s.push(']');
        }
        Value::Array(a) => {
            let items: Vec<String> = a.iter().map(|x| x.to_string()).collect();
            s.push('[');
            s.push_str(&items.join(", "));
            s.push(']');
        }
        other => s.push_str(&other.to_string()),
    }
}
