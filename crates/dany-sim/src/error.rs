//! The one error type of dany-sim.

/// Everything that can go wrong in the simulator. Each variant says where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An error from the core math (a parameter out of range, not finite, ...).
    #[error(transparent)]
    Core(#[from] dany_core::Error),
    /// A robot model file is malformed or inconsistent.
    #[error("{file}: {element}: {message}")]
    Model {
        /// The model file (its path, or `<embedded dany_walker.urdf>`).
        file: String,
        /// The element at fault, e.g. `joint "left_knee"` or `line 12`.
        element: String,
        /// What is wrong, and what would have been accepted.
        message: String,
    },
    /// A joint, link or sensor name that the model does not define.
    #[error("unknown {kind} `{name}`; known: {known}")]
    Unknown {
        /// What kind of name ("joint", "link", "sensor").
        kind: &'static str,
        /// The name given.
        name: String,
        /// The names that would have been valid, comma separated.
        known: String,
    },
    /// The simulation became numerically unstable (a NaN or a runaway value).
    #[error("numerical blow-up at t = {time} s (step {step}) in {location}: {message}")]
    Unstable {
        /// Simulated time of the step that failed \[s\].
        time: f64,
        /// Index of the physics step that failed.
        step: u64,
        /// Where: a body, a joint or a sensor name.
        location: String,
        /// What was found.
        message: String,
    },
    /// A user-supplied controller failed (for example a Python callable raised).
    #[error("controller failed at t = {time} s: {message}")]
    Controller {
        /// Simulated time of the controller tick \[s\].
        time: f64,
        /// The controller's message.
        message: String,
    },
    /// A value given for a named part of the state or the model is out of its range.
    #[error("{parameter} = {value}: accepted {accepted}")]
    Value {
        /// What was given, e.g. `joint_positions["left_knee"]`.
        parameter: String,
        /// The value given, with its unit.
        value: String,
        /// The accepted range or form.
        accepted: String,
    },
    /// Reading a file failed.
    #[error("{path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The operating system's message.
        message: String,
    },
}

/// A result whose error is [`Error`].
pub type Result<T, E = Error> = core::result::Result<T, E>;
