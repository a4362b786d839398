//! The one error type of the crate: every message names the file, the field and, for a
//! missing result, the `auvlab study` command that makes it.

use std::path::PathBuf;

/// Why a figure, table or report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A result file is not there.
    #[error("{} is missing: it is made by `{command}`", file.display())]
    Missing {
        /// The file expected.
        file: PathBuf,
        /// The command that writes it.
        command: String,
    },
    /// A result file is there but does not hold what its study writes (a missing column,
    /// a value that is not a number, another study's manifest, an unfinished study).
    #[error("{}: {message}", file.display())]
    Data {
        /// The file.
        file: PathBuf,
        /// What is wrong, naming the field (and row) when there is one.
        message: String,
    },
    /// A bathymetry file that does not parse or does not cover the path.
    #[error("bathymetry {}: {message}", file.display())]
    Bathymetry {
        /// The file (or `synthetic` for the built-in seafloor).
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An option that is not valid (names the option).
    #[error("{0}")]
    Input(String),
    /// Reading or writing a file failed; the operating system's error is shown in the
    /// message.
    #[error("{}: {cause}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The operating system's error.
        cause: std::io::Error,
    },
    /// The drawing library failed (its error type is generic over the drawing backend, so
    /// its message is kept).
    #[error("drawing {figure}: {message}")]
    Draw {
        /// The figure.
        figure: String,
        /// The library's message.
        message: String,
    },
}

impl PlotError {
    /// Whether the error is the user's input (missing or malformed result files, a bad
    /// bathymetry file or option): the command line exits with code 2 for these.
    pub fn is_input(&self) -> bool {
        !matches!(self, PlotError::Io { .. } | PlotError::Draw { .. })
    }

    /// A data error on `file`.
    pub fn data(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        PlotError::Data {
            file: file.into(),
            message: message.into(),
        }
    }

    /// An I/O error on `path` (a [`csv::Error`] converts into one).
    pub fn io(path: impl Into<PathBuf>, e: impl Into<std::io::Error>) -> Self {
        PlotError::Io {
            path: path.into(),
            cause: e.into(),
        }
    }
}

/// The crate's error under the name every auvlab crate gives it.
pub type Error = PlotError;

/// `Result` with this crate's [`Error`] as the default error type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A drawing-library error as a [`PlotError::Draw`] (the figure is named by the caller).
pub(crate) fn draw_err(e: impl std::fmt::Display) -> PlotError {
    PlotError::Draw {
        figure: String::new(),
        message: e.to_string(),
    }
}
