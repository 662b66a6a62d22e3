//! What a plugin did wrong in one call, as the host reports it.

/// Something a plugin did wrong in one call: an error it returned, a panic it
/// caught, or an output the host refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Fault {
    /// The plugin returned an error (a caught panic included) from `call`.
    #[error("{}", plugin_message(call, message))]
    Plugin {
        /// The entry point: build, step, draw, fitness or head.
        call: &'static str,
        /// The plugin's message.
        message: String,
    },
    /// The plugin returned a value the host does not accept.
    #[error("{call} returned bad output: {problem}")]
    BadOutput {
        /// The entry point.
        call: &'static str,
        /// What was wrong.
        problem: String,
    },
    /// The plugin's process (see [`crate::parent`]) crashed, exited or
    /// hung and was stopped.
    #[error("{what}")]
    Process {
        /// What happened, as a sentence.
        what: String,
    },
}

/// The SDK's messages already start with the call ("step panicked: ...");
/// other plugins' may not.
fn plugin_message(call: &str, message: &str) -> String {
    if message.starts_with(call) {
        message.to_owned()
    } else {
        format!("{call}: {message}")
    }
}
