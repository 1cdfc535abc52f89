//! The one error type of the library. Every variant names where the problem is (the file, the
//! element) and what is wrong, so the command-line tool can print it as it is.

use std::path::PathBuf;

/// Everything that can go wrong, from reading a robot to stepping it.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("{path}: cannot read the file: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The URDF text is not well-formed XML, or does not have URDF's shape.
    #[error("{source_name}: malformed URDF: {message}")]
    UrdfSyntax {
        source_name: String,
        message: String,
    },
    /// The URDF is well-formed but describes something this tool cannot model.
    #[error("{source_name}: {element}: {message}")]
    Model {
        source_name: String,
        /// The element at fault, e.g. `joint "joint_a"` or `link "member2"`.
        element: String,
        message: String,
    },
    /// A motion law or load expression is not valid.
    #[error("expression {expression:?} ({context}): {message}")]
    Expression {
        expression: String,
        context: String,
        message: String,
    },
    /// A scenario setting (time step, duration, joint or link name, ...) is not valid.
    #[error("{context}: {message}")]
    Scenario { context: String, message: String },
    /// A run log could not be written.
    #[error("{path}: cannot write the run log: {message}")]
    Log { path: PathBuf, message: String },
    /// A run file (MCAP) could not be read.
    #[error("{path}: cannot read the run file: {message}")]
    ReadLog { path: PathBuf, message: String },
    /// A plot or a results file could not be written.
    #[error("{path}: cannot write {what}: {message}")]
    Output {
        path: PathBuf,
        what: &'static str,
        message: String,
    },
    /// `--check-limits`: a run exceeded a joint's URDF rating (or a sweep run failed).
    #[error("{what} (--check-limits); see the report")]
    LimitsExceeded { what: String },
    /// The run was interrupted (Ctrl-C).
    #[error("interrupted at t = {} s", crate::text::short(*.time))]
    Interrupted { time: f64 },
    /// The simulation produced a non-finite state.
    #[error("the simulation diverged at step {step} (t = {} s): {message}", crate::text::short(*.time))]
    Diverged {
        step: usize,
        time: f64,
        message: String,
    },
}

/// The library's result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub(crate) fn model(
        source_name: &str,
        element: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Error::Model {
            source_name: source_name.to_string(),
            element: element.into(),
            message: message.into(),
        }
    }

    /// A scenario error with its context.
    pub fn scenario(context: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Scenario {
            context: context.into(),
            message: message.into(),
        }
    }
}
