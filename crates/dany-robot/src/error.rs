//! The one error type of dany-robot.

/// Everything that can go wrong between the host and the robot. Each variant says where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An error of the simulator or its models (a controller, the default robot, ...).
    #[error(transparent)]
    Sim(#[from] dany_sim::Error),
    /// An error from the core math (a parameter out of range, ...).
    #[error(transparent)]
    Core(#[from] dany_core::Error),
    /// The robot file is malformed or a value in it is out of range.
    #[error("{file}: {key}: {message}")]
    File {
        /// The robot file (its path, or `<string>`).
        file: String,
        /// The key or line at fault, e.g. `joint[2].id` or `line 12`.
        key: String,
        /// What is wrong, and what would have been accepted.
        message: String,
    },
    /// A serial port could not be opened, read or written.
    #[error("{port}: {message}")]
    Port {
        /// The port's path.
        port: String,
        /// The operating system's or the protocol library's message.
        message: String,
    },
    /// A servo did not answer or answered with an error.
    #[error("servo {id} ({joint}): {message}")]
    Servo {
        /// The servo's bus id.
        id: u8,
        /// The joint it drives.
        joint: String,
        /// What happened.
        message: String,
    },
    /// A value given by a caller is out of its range.
    #[error("{parameter} = {value}: accepted {accepted}")]
    Value {
        /// What was given.
        parameter: String,
        /// The value given, with its unit.
        value: String,
        /// The accepted range or form.
        accepted: String,
    },
}

/// A result whose error is [`Error`].
pub type Result<T, E = Error> = core::result::Result<T, E>;

impl Error {
    /// A port error from anything displayable.
    pub fn port(port: &str, e: impl core::fmt::Display) -> Self {
        Self::Port {
            port: port.to_string(),
            message: e.to_string(),
        }
    }
}
