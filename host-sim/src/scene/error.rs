//! Why a scene, or a part of its world (camera, shape, mesh, bump map, cube map), cannot be
//! built.

use std::fmt::Display;
use std::path::{Path, PathBuf};

/// A scene that cannot be loaded or built: every error names the file, table or part.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// A file or folder cannot be opened or read.
    #[error("{}: cannot read: {source}", path.display())]
    Read {
        /// The file or folder.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// An image file (cube face, panorama, height map) cannot be decoded.
    #[error("{}: not a readable image: {source}", path.display())]
    Image {
        /// The file.
        path: PathBuf,
        /// What the decoder said.
        source: image::ImageError,
    },
    /// A mesh file is not OBJ that `tobj` reads.
    #[error("{}: {source}", path.display())]
    Obj {
        /// The file.
        path: PathBuf,
        /// What `tobj` said.
        source: tobj::LoadError,
    },
    /// The scene file is not TOML of a scene's shape: bad syntax, an unknown or missing key,
    /// a wrong type, or a value outside its type's range (`Positive`, `FaceSize`, ...).
    #[error("{}: {message}", located(path, *at))]
    Syntax {
        /// The scene file.
        path: PathBuf,
        /// Line and column (from 1), when TOML tells.
        at: Option<(usize, usize)>,
        /// TOML's message.
        message: String,
    },
    /// A value the world refuses: `part` says where it is (`scenes/t.toml: [camera] up`,
    /// `bump map`, a mesh file), `problem` what is wrong with it.
    #[error("{part}: {problem}")]
    Invalid {
        /// Where the value is.
        part: String,
        /// What is wrong with it.
        problem: String,
    },
}

impl SceneError {
    /// [`SceneError::Invalid`].
    pub fn invalid(part: impl Display, problem: impl Display) -> Self {
        SceneError::Invalid { part: part.to_string(), problem: problem.to_string() }
    }

    /// The error, with `context` (a scene file or name) before the part of an
    /// [`SceneError::Invalid`]; the other kinds already name their file.
    pub fn within(self, context: impl Display) -> Self {
        match self {
            SceneError::Invalid { part, problem } => {
                SceneError::Invalid { part: format!("{context}: {part}"), problem }
            }
            other => other,
        }
    }

    /// [`SceneError::Read`] of `path`.
    pub fn read(path: &Path) -> impl FnOnce(std::io::Error) -> Self + '_ {
        |source| SceneError::Read { path: path.to_path_buf(), source }
    }
}

/// `file:line:column`, or `file` when the position is unknown.
fn located(path: &Path, at: Option<(usize, usize)>) -> String {
    match at {
        Some((line, column)) => format!("{}:{line}:{column}", path.display()),
        None => path.display().to_string(),
    }
}
