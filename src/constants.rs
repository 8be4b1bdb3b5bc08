//! Standards' constants that users may correct without a code change: ISO 2631-5:2018's (whose values here
//! come from public secondary sources) are read from a JSON file given to `analyze` or `serve`, and
//! `spinedose constants-2018` prints the built-in set as a starting point.

use spinedose_core::iso2631_5_2018::Constants2018;
use std::path::Path;

/// Reads and validates a constants file; the error names the file and, for a bad value, its JSON path.
pub fn load_2018(path: &Path) -> Result<Constants2018, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// The built-in constants as pretty JSON.
pub fn default_2018_json() -> Result<String, String> {
    serde_json::to_string_pretty(&Constants2018::default()).map_err(|e| e.to_string())
}
