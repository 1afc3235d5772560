//! Shared helpers of the examples: where output goes and fast mode. The plots themselves are
//! the library's (`dynsys::plot`, feature `plot`).
#![allow(dead_code)]

use std::path::PathBuf;

/// True when `DYNSYS_FAST` is set (CI runs the examples with short settings).
pub fn fast() -> bool {
    std::env::var_os("DYNSYS_FAST").is_some()
}

/// The folder an example writes into: `$DYNSYS_OUT/<name>` or `<temp dir>/dynsys/<name>`.
/// Created if needed; never inside the source tree unless DYNSYS_OUT points there.
pub fn out_dir(name: &str) -> PathBuf {
    let base = std::env::var_os("DYNSYS_OUT")
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("dynsys"));
    let dir = base.join(name);
    std::fs::create_dir_all(&dir).expect("cannot create the example's output folder");
    dir
}

/// Prints where a picture went.
pub fn wrote(path: &std::path::Path) {
    println!("wrote {}", path.display());
}
