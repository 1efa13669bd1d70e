//! Files written whole or not at all.

use std::path::Path;

/// Writes `contents` to `path` whole or not at all, keeping what the path names (see
/// [`dea_scene::files::write_whole`]).
pub fn write_atomically(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    dea_scene::files::write_whole(path, contents)
}
