//! One error type for every fallible operation of glint-core.
//!
//! Each variant carries enough context for a one-line message that names the file (when
//! there is one) and the fault; the CLI prints it and exits with status 2.

use std::path::{Path, PathBuf};

/// Errors from decoding, layout detection, SH work and writing.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The operating system refused a read or a write.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not a valid image of the format it claims to be.
    #[error("{path}: {msg}")]
    Decode {
        /// The file.
        path: PathBuf,
        /// What is wrong, in words.
        msg: String,
    },
    /// The file declares dimensions beyond the documented limits.
    #[error("{path}: image of {width}x{height} exceeds the limit ({limit})")]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Width it declares.
        width: u64,
        /// Height it declares.
        height: u64,
        /// The limit it exceeds, in words.
        limit: String,
    },
    /// The image does not fit the requested or any auto-detected layout.
    #[error("{path}: {msg}")]
    Layout {
        /// The file.
        path: PathBuf,
        /// What is wrong, in words.
        msg: String,
    },
    /// An argument is out of its valid range.
    #[error("{0}")]
    Invalid(String),
    /// A settings field is out of its valid range: the field's name (in the settings
    /// struct that holds it) and what is wrong. A front end that set the field from
    /// elsewhere names that instead (the CLI: the flag, `--` + the field with `-` for `_`,
    /// where no other flag sets it).
    #[error("{field}: {message}")]
    Setting {
        /// The field.
        field: &'static str,
        /// What is wrong, with the value.
        message: String,
    },
    /// The GPU (wgpu) failed at run time: a validation error, out of memory, a lost
    /// device. A runtime failure, not bad input (the CLI exits with status 1).
    #[error("GPU error: {0}")]
    Gpu(String),
}

/// Result with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// A [`Error::Setting`] of `field`.
    pub fn setting(field: &'static str, message: impl Into<String>) -> Error {
        Error::Setting {
            field,
            message: message.into(),
        }
    }

    /// A decode error for `path`.
    pub fn decode(path: &Path, msg: impl Into<String>) -> Self {
        Error::Decode {
            path: path.to_path_buf(),
            msg: msg.into(),
        }
    }
    /// A layout error for `path`.
    pub fn layout(path: &Path, msg: impl Into<String>) -> Self {
        Error::Layout {
            path: path.to_path_buf(),
            msg: msg.into(),
        }
    }
    /// An I/O error for `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        Error::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
