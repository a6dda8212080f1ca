//! What can go wrong turning a system into native code. None of it depends on the model text
//! (every well-formed system compiles): these are a host cranelift does not support, or a
//! failure inside cranelift (running out of executable memory, or a bug this crate would
//! want reported).

use std::fmt;

/// A failure to generate native code for a system.
#[derive(Debug)]
pub enum JitError {
    /// Cranelift cannot generate code for this processor.
    UnsupportedHost {
        /// Cranelift's reason.
        reason: &'static str,
    },
    /// Cranelift rejected a code-generation setting.
    Setting {
        /// The setting.
        name: &'static str,
        /// Cranelift's message.
        message: String,
    },
    /// Cranelift could not build the instruction-set description for this host.
    Isa {
        /// Cranelift's message.
        message: String,
    },
    /// Cranelift failed to declare, compile or link one of the system's functions.
    Module {
        /// The function: `rhs`, `guards`, `touchdown_0`, `outputs`.
        function: String,
        /// Cranelift's error.
        source: Box<cranelift_module::ModuleError>,
    },
}

impl fmt::Display for JitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            JitError::UnsupportedHost { reason } => {
                write!(f, "the JIT cannot generate code for this processor: {reason}")
            }
            JitError::Setting { name, message } => {
                write!(f, "the JIT rejected its code-generation setting `{name}`: {message}")
            }
            JitError::Isa { message } => write!(f, "the JIT could not set up code generation: {message}"),
            JitError::Module { function, source } => {
                write!(f, "the JIT failed to compile the system's function `{function}`: {source}")
            }
        }
    }
}

impl std::error::Error for JitError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            JitError::Module { source, .. } => Some(source.as_ref()),
            _ => None,
        }
    }
}
