//! Where the benches leave what criterion does not record (counts, scaling,
//! skipped configurations): small JSON files that
//! mrbd_validation.bench.table (validation/src/mrbd_validation/bench/table.py) reads.

use std::path::{Path, PathBuf};

/// `$CARGO_TARGET_DIR`, or the workspace's `target/`.
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .parent()
                .unwrap_or(Path::new(".."))
                .join("target")
        })
}

/// `$MRBD_BENCH_OUT`, or `target/bench`.
pub fn results_dir() -> PathBuf {
    std::env::var_os("MRBD_BENCH_OUT")
        .map(PathBuf::from)
        .unwrap_or_else(|| target_dir().join("bench"))
}

/// A JSON string literal (the texts here are labels and messages).
pub fn quoted(text: &str) -> String {
    let escaped: String = text
        .chars()
        .flat_map(|c| match c {
            '"' => vec!['\\', '"'],
            '\\' => vec!['\\', '\\'],
            c if (c as u32) < 0x20 => format!("\\u{:04x}", c as u32).chars().collect(),
            c => vec![c],
        })
        .collect();
    format!("\"{escaped}\"")
}

/// A JSON object from keys and already-encoded values.
pub fn object(fields: &[(&str, String)]) -> String {
    let body: Vec<String> = fields.iter().map(|(k, v)| format!("{}: {v}", quoted(k))).collect();
    format!("{{{}}}", body.join(", "))
}

/// A JSON array from already-encoded values.
pub fn array(items: &[String]) -> String {
    format!("[{}]", items.join(", "))
}

/// A finite number as JSON (`{:e}` keeps the exponent form the table parses).
pub fn number(x: f64) -> String {
    assert!(x.is_finite(), "cannot write {x} as JSON");
    format!("{x:e}")
}

/// Writes `results_dir()/name`, and says where.
pub fn write(name: &str, json: &str) {
    let dir = results_dir();
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("cannot create {}: {e}", dir.display()));
    let path = dir.join(name);
    std::fs::write(&path, format!("{json}\n")).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    println!("wrote {}", path.display());
}
